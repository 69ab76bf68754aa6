// What the preview window (preview/window.h) runs off its UI thread: FramePreparer prepares
// frames (frame::FrameSequence) as the scene is edited, and a BackgroundRender is one
// ray-traced image (WindowOptions::trace) shown beside the preview. Neither touches GL or GLFW:
// each reports through a `wake` callback, with which the window wakes its event loop to poll them.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "frame/prepared_frame.h"
#include "preview/window.h"
#include "scene/scene.h"

namespace gt::preview {

// Frames prepared in a thread of their own: the latest request wins (a slider dragged over ten
// values prepares the last, not all ten). Stepping through time reuses one FrameSequence, so
// its caches (recent timesteps, the running displacement) carry from frame to frame.
class FramePreparer {
 public:
  struct Request {
    std::uint64_t id = 0;
    scene::Scene scene;
    std::optional<std::int64_t> timestep;
    bool newSequence = true;  // a new FrameSequence (an edit that is not only the time)
  };
  struct Result {
    std::uint64_t id = 0;
    std::shared_ptr<const frame::PreparedFrame> frame;  // null on failure
    bool countKnown = false;  // timestepCount is the data's (a new sequence)
    std::optional<std::size_t> timestepCount;
    std::string error;
    double seconds = 0.0;
  };

  // `wake` is called from the worker after each result.
  explicit FramePreparer(std::function<void()> wake);
  ~FramePreparer();
  FramePreparer(const FramePreparer&) = delete;
  FramePreparer& operator=(const FramePreparer&) = delete;

  void submit(Request request);  // replaces any request not yet started
  std::optional<Result> take();  // the latest result, once
  bool busy() const;             // a request pending or being prepared

 private:
  void loop();

  std::function<void()> wake_;
  mutable std::mutex mutex_;
  std::condition_variable wakeWorker_;
  std::optional<Request> pending_;
  std::optional<Result> result_;
  bool working_ = false;
  bool stop_ = false;
  std::thread thread_;  // last: starts after everything it uses
};

// The state of one tracer render in a background thread, shared with the window, which polls it.
struct BackgroundRender {
  std::atomic<std::size_t> tilesDone{0}, tilesTotal{0};
  std::atomic<bool> cancel{false}, finished{false};
  std::mutex mutex;  // guards what follows until `finished` is set
  std::optional<TracedImage> image;
  std::string error;
  int width = 0, height = 0, samples = 0;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
};

// Starts `trace` of `frame` on `threads` threads, filling in `state` (`wake` after each tile and
// at the end); join the thread once state->finished is set.
std::thread startBackgroundRender(TraceFrame trace,
                                  std::shared_ptr<const frame::PreparedFrame> frame,
                                  std::shared_ptr<BackgroundRender> state, int threads,
                                  std::function<void()> wake);

}  // namespace gt::preview
