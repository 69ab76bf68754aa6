// The one parallel loop of the tracer (the renderer's tiles, an MPI rank's workers): oneTBB's
// parallel_for in a task_arena of the requested size, in the spirit of pbrt-v4's ParallelFor.
// Threads that are not a parallel loop stay plain threads, each saying why: the image writer's
// encoder (tracer/image_output.h) and the local render beside MPI rank 0's server loop
// (tracer/render_job.cpp), since MPI is only called from the main thread.
#pragma once

#include <cstddef>
#include <functional>

namespace gt::tracer {

// `requested` threads, or all hardware threads (TBB's default concurrency) for 0 or fewer.
int resolveThreads(int requested);

// Calls body(i) for every i in [0, count) on at most `threads` threads at once (0 = all), the
// calling thread among them, and returns when every call has returned. Iterations go out one at
// a time, in no set order: the callers' iterations are tiles of very different cost. A thread
// count above the hardware's is honoured (TBB's pool is raised while the loop runs). The first
// exception a call throws is rethrown here once the calls already running have returned; calls
// not yet started are not made.
//
// A call may block on a thread outside this loop (a worker waits in the tile queue for the
// image writer to catch up), never on another iteration, which may not have started: TBB does
// not promise that `threads` iterations run at once.
void parallelFor(std::size_t count, int threads, const std::function<void(std::size_t)>& body);

}  // namespace gt::tracer
