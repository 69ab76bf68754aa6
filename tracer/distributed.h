// Distributed rendering on MPI (OpenMPI from Debian): one image's tiles shared by every rank, or
// an animation's frames split between them. Built when CMake finds MPI (GLYPHTRACE_MPI);
// without it `mpiAvailable()` is false and everything renders in one process.
//
// Stills. Rank 0 prepares the frame, renders tiles with its own threads and serves the rest to
// the other ranks by dynamic scheduling: a rank asks for a tile whenever it has a worker free
// (keeping `kTilesAheadPerThread` per thread in hand so that none waits on the network), renders
// it with the legend composited, encodes it as the file stores it and sends the bytes back. Rank
// 0 alone writes the file and the checkpoint: its main thread only receives and hands out tiles,
// while the writer thread (tracer/image_output.h) compresses and writes, so writing never
// stalls the ranks. Tiles go out in increasing order through the same bounded window as the
// local workers', and every pixel is a function of (scene, pixel, seed) only, so the file is
// byte-identical to a single-process render.
//
// Animations (--frames). Rank r renders the frames r, r + N, r + 2N, ... of the range, each a
// complete single-process render of its own file.
//
// Only the main thread calls MPI (MPI_THREAD_FUNNELED). Waiting polls with MPI_Iprobe and a
// short sleep rather than blocking, because OpenMPI's blocking calls spin a core, which on an
// oversubscribed node would be taken from the renderers.
#pragma once

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <memory>

#include "tracer/render_job.h"

namespace gt::tracer {

// Tiles a remote rank keeps requested ahead of its workers, per worker thread.
inline constexpr std::size_t kTilesAheadPerThread = 2;

bool mpiAvailable();
// True when this process was started by mpirun / mpiexec (OpenMPI's or a PMI launcher's
// environment), whether or not this build has MPI.
bool launchedByMpi();

// MPI_Init_thread on construction, MPI_Finalize on destruction; one per process.
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  // Every rank waits here (a barrier that polls, see above).
  void barrier() const;
  // Ends every rank at once (a rank failed; the others would wait for it forever).
  [[noreturn]] void abort(int code) const;

 private:
  int rank_ = 0;
  int size_ = 1;
};

// Rank 0's side of a still: serves tiles to ranks 1 .. size-1 (pass it to renderToFile).
std::unique_ptr<TileServer> makeMpiTileServer(const MpiSession& session);

// Ranks 1 .. size-1: render the tiles rank 0 hands out until it says there are none left.
// `output` is the image rank 0 writes (its format decides the encoding).
void renderTilesForRankZero(const frame::PreparedFrame& frame, const RenderControl& control,
                            const std::filesystem::path& output, const MpiSession& session);

}  // namespace gt::tracer
