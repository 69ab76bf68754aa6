#include "preview/window_background.h"

#include <exception>
#include <utility>

#include "scene/data_source.h"

namespace gt::preview {

FramePreparer::FramePreparer(std::function<void()> wake) : wake_(std::move(wake)) {
  thread_ = std::thread([this] { loop(); });
}

FramePreparer::~FramePreparer() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wakeWorker_.notify_all();
  thread_.join();
}

void FramePreparer::submit(Request request) {
  {
    const std::lock_guard lock(mutex_);
    pending_ = std::move(request);
  }
  wakeWorker_.notify_all();
}

std::optional<FramePreparer::Result> FramePreparer::take() {
  const std::lock_guard lock(mutex_);
  std::optional<Result> out = std::move(result_);
  result_.reset();
  return out;
}

bool FramePreparer::busy() const {
  const std::lock_guard lock(mutex_);
  return pending_.has_value() || working_;
}

void FramePreparer::loop() {
  std::unique_ptr<frame::FrameSequence> sequence;
  while (true) {
    Request request;
    {
      std::unique_lock lock(mutex_);
      wakeWorker_.wait(lock, [this] { return stop_ || pending_.has_value(); });
      if (stop_) return;
      request = std::move(*pending_);
      pending_.reset();
      working_ = true;
    }
    Result out;
    out.id = request.id;
    const auto start = std::chrono::steady_clock::now();
    try {
      if (request.newSequence || !sequence) {
        sequence.reset();
        out.countKnown = true;
        out.timestepCount = scene::makeDataSource(request.scene.data)->timestepCount();
        sequence = std::make_unique<frame::FrameSequence>(request.scene);
      }
      out.frame = std::make_shared<const frame::PreparedFrame>(sequence->prepare(request.timestep));
    } catch (const std::exception& e) {
      out.error = e.what();
      out.frame.reset();
      sequence.reset();
    }
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    {
      const std::lock_guard lock(mutex_);
      result_ = std::move(out);
      working_ = false;
    }
    wake_();
  }
}
std::thread startBackgroundRender(TraceFrame trace,
                                  std::shared_ptr<const frame::PreparedFrame> frame,
                                  std::shared_ptr<BackgroundRender> state, int threads,
                                  std::function<void()> wake) {
  return std::thread([trace = std::move(trace), frame = std::move(frame), state = std::move(state),
                      threads, wake = std::move(wake)] {
    try {
      TracedImage image = trace(*frame, threads, state->cancel,
                                [&state, &wake](std::size_t done, std::size_t total) {
                                  state->tilesTotal = total;
                                  state->tilesDone = done;
                                  wake();
                                });
      const std::lock_guard lock(state->mutex);
      state->image = std::move(image);
    } catch (const std::exception& e) {
      const std::lock_guard lock(state->mutex);
      state->error = e.what();
    }
    state->finished = true;
    wake();
  });
}

}  // namespace gt::preview
