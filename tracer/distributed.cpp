#include "tracer/distributed.h"

#include <mpi.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <list>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "tracer/image_output.h"
#include "tracer/parallel.h"

namespace gt::tracer {
namespace {

// Message tags between rank 0 and the others.
enum Tag : int {
  kRequest = 1,   // rank → 0: one more tile, please (no payload)
  kAssign = 2,    // 0 → rank: render this tile (u64 index)
  kNoMore = 3,    // 0 → rank: no tile left for that request
  kResult = 4,    // rank → 0: u64 index, then the tile's encoded bytes
  kFinished = 5,  // rank → 0: every result sent; this rank is done
};

// How long an idle poll sleeps: short against a tile's milliseconds, long enough not to spin.
constexpr std::chrono::microseconds kPollInterval{200};

void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string("MPI error in ") + what);
}

class MpiTileServer final : public TileServer {
 public:
  explicit MpiTileServer(const MpiSession& session) : session_(session) {}

  void serve(TileQueue& queue, const std::function<bool(std::size_t)>& skip,
             const std::function<void(std::size_t, std::vector<unsigned char>)>& deliver,
             const std::atomic<bool>* cancel) override {
    const int remotes = session_.size() - 1;
    int finished = 0;
    std::deque<int> waiting;  // ranks whose request has no answer yet
    std::vector<unsigned char> buffer;
    while (finished < remotes) {
      bool progressed = false;
      int flag = 0;
      MPI_Status status;
      check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status), "Iprobe");
      if (flag != 0) {
        progressed = true;
        int count = 0;
        MPI_Get_count(&status, MPI_BYTE, &count);
        buffer.resize(static_cast<std::size_t>(count));
        check(MPI_Recv(buffer.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG,
                       MPI_COMM_WORLD, MPI_STATUS_IGNORE),
              "Recv");
        if (status.MPI_TAG == kRequest) {
          waiting.push_back(status.MPI_SOURCE);
        } else if (status.MPI_TAG == kResult) {
          std::uint64_t tile = 0;
          if (buffer.size() < sizeof tile) throw std::runtime_error("MPI: a short tile result");
          std::memcpy(&tile, buffer.data(), sizeof tile);
          deliver(static_cast<std::size_t>(tile),
                  std::vector<unsigned char>(buffer.begin() + sizeof tile, buffer.end()));
        } else if (status.MPI_TAG == kFinished) {
          ++finished;
        }
      }
      if (cancel != nullptr && cancel->load()) queue.close();
      while (!waiting.empty()) {
        std::optional<std::size_t> tile = queue.tryNext();
        while (tile && skip(*tile)) tile = queue.tryNext();
        const int rank = waiting.front();
        if (tile) {
          const auto index = static_cast<std::uint64_t>(*tile);
          check(MPI_Send(&index, sizeof index, MPI_BYTE, rank, kAssign, MPI_COMM_WORLD), "Send");
        } else if (queue.exhausted()) {
          check(MPI_Send(nullptr, 0, MPI_BYTE, rank, kNoMore, MPI_COMM_WORLD), "Send");
        } else {
          break;  // the window is full: ask again once the writer has caught up
        }
        waiting.pop_front();
        progressed = true;
      }
      if (!progressed) std::this_thread::sleep_for(kPollInterval);
    }
  }

 private:
  const MpiSession& session_;
};

}  // namespace

bool mpiAvailable() {
  return true;
}

bool launchedByMpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}

MpiSession::MpiSession(int* argc, char*** argv) {
  int provided = 0;
  check(MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided), "Init_thread");
  if (provided < MPI_THREAD_FUNNELED)
    throw std::runtime_error("MPI: this MPI does not allow threads beside MPI (FUNNELED)");
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  MPI_Finalize();
}

void MpiSession::barrier() const {
  MPI_Request request;
  check(MPI_Ibarrier(MPI_COMM_WORLD, &request), "Ibarrier");
  int done = 0;
  while (true) {
    check(MPI_Test(&request, &done, MPI_STATUS_IGNORE), "Test");
    if (done != 0) return;
    std::this_thread::sleep_for(kPollInterval);
  }
}

void MpiSession::abort(int code) const {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::abort();  // MPI_Abort does not return; this keeps [[noreturn]] honest
}

std::unique_ptr<TileServer> makeMpiTileServer(const MpiSession& session) {
  return std::make_unique<MpiTileServer>(session);
}

void renderTilesForRankZero(const frame::PreparedFrame& frame, const RenderControl& control,
                            const std::filesystem::path& output, const MpiSession& /*session*/) {
  RenderControl renderControl = control;
  renderControl.aovs = formatForPath(output) == ImageFormat::Exr;
  FrameRenderer parts(frame, renderControl);
  const Renderer& renderer = parts.renderer();
  const std::vector<TileRect> rects = renderer.tiles();
  const OutputOptions options = outputOptionsFor(frame.resolved, parts.tileSize());

  std::mutex mutex;
  std::condition_variable changed;
  std::deque<std::size_t> assigned;
  std::deque<std::pair<std::size_t, std::vector<unsigned char>>> results;
  bool noMore = false;
  int busy = 0;
  std::exception_ptr failure;

  // The legend goes on before encoding, as on rank 0, so the bytes are the file's.
  class Collect final : public TileSink {
   public:
    Collect(const std::filesystem::path& path, const OutputOptions& o,
            const std::vector<TileRect>& rects, std::mutex& m,
            std::deque<std::pair<std::size_t, std::vector<unsigned char>>>& out)
        : path_(path), options_(o), rects_(rects), mutex_(m), out_(out) {}
    void consume(const TileBuffer& tile) override {
      std::vector<unsigned char> bytes = encodeForFile(path_, options_, tile);
      const int tilesX = (rects_.back().x1 + rects_.front().width() - 1) / rects_.front().width();
      const std::size_t index =
          static_cast<std::size_t>(tile.rect.y0 / rects_.front().height()) * tilesX +
          static_cast<std::size_t>(tile.rect.x0 / rects_.front().width());
      std::lock_guard lock(mutex_);
      out_.emplace_back(index, std::move(bytes));
    }

   private:
    const std::filesystem::path& path_;
    const OutputOptions& options_;
    const std::vector<TileRect>& rects_;
    std::mutex& mutex_;
    std::deque<std::pair<std::size_t, std::vector<unsigned char>>>& out_;
  } collect(output, options, rects, mutex, results);
  TileSink& sink = parts.sinkFor(collect);

  const int threads = renderer.workerCount();
  bool stopping = false;  // a worker failed: the others stop waiting for tiles
  const auto work = [&](std::size_t) {
    while (true) {
      std::size_t tile = 0;
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return !assigned.empty() || noMore || stopping; });
        if (assigned.empty() || stopping) return;
        tile = assigned.front();
        assigned.pop_front();
        ++busy;
      }
      try {
        sink.consume(renderer.renderTile(rects[tile]));
      } catch (...) {
        {
          std::lock_guard lock(mutex);
          stopping = true;
          --busy;
        }
        changed.notify_all();
        throw;
      }
      std::lock_guard lock(mutex);
      --busy;
    }
  };
  // The workers are one parallelFor, each iteration a worker taking assigned tiles; it runs on
  // a plain thread of its own because this (the main) thread must stay in the MPI loop below:
  // MPI is called from the main thread only (FUNNELED). Its first exception ends the loop.
  std::thread pool([&] {
    try {
      parallelFor(static_cast<std::size_t>(threads), threads, work);
    } catch (...) {
      std::lock_guard lock(mutex);
      if (!failure) failure = std::current_exception();
    }
  });
  const auto joinPool = [&](bool failed) {
    {
      std::lock_guard lock(mutex);
      noMore = true;
      stopping = stopping || failed;  // a failure here drops the tiles still assigned
    }
    changed.notify_all();
    pool.join();
  };

  // The main thread talks to rank 0: it keeps requests ahead of the workers and sends results.
  const std::size_t ahead = kTilesAheadPerThread * static_cast<std::size_t>(threads);
  std::size_t requested = 0;  // requests not yet answered
  struct Send {
    std::vector<unsigned char> bytes;
    MPI_Request request;
  };
  std::list<Send> sends;
  bool stopAsking = false;
  try {
    while (true) {
      bool progressed = false;
      std::vector<std::pair<std::size_t, std::vector<unsigned char>>> ready;
      std::size_t held = 0;
      bool idle = false;
      {
        std::lock_guard lock(mutex);
        if (failure) std::rethrow_exception(failure);
        while (!results.empty()) {
          ready.push_back(std::move(results.front()));
          results.pop_front();
        }
        held = assigned.size() + static_cast<std::size_t>(busy);
        idle = assigned.empty() && busy == 0;
      }
      for (auto& [tile, bytes] : ready) {
        Send& s = sends.emplace_back();
        const auto index = static_cast<std::uint64_t>(tile);
        s.bytes.resize(sizeof index + bytes.size());
        std::memcpy(s.bytes.data(), &index, sizeof index);
        std::memcpy(s.bytes.data() + sizeof index, bytes.data(), bytes.size());
        check(MPI_Isend(s.bytes.data(), static_cast<int>(s.bytes.size()), MPI_BYTE, 0, kResult,
                        MPI_COMM_WORLD, &s.request),
              "Isend");
        progressed = true;
      }
      for (auto it = sends.begin(); it != sends.end();) {
        int done = 0;
        check(MPI_Test(&it->request, &done, MPI_STATUS_IGNORE), "Test");
        it = done != 0 ? sends.erase(it) : std::next(it);
      }
      if (control.cancel != nullptr && control.cancel->load()) stopAsking = true;
      while (!stopAsking && held + requested < ahead) {
        check(MPI_Send(nullptr, 0, MPI_BYTE, 0, kRequest, MPI_COMM_WORLD), "Send");
        ++requested;
        progressed = true;
      }
      int flag = 0;
      MPI_Status status;
      check(MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status), "Iprobe");
      if (flag != 0) {
        std::uint64_t index = 0;
        const int count = status.MPI_TAG == kAssign ? static_cast<int>(sizeof index) : 0;
        check(
            MPI_Recv(&index, count, MPI_BYTE, 0, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
            "Recv");
        --requested;
        progressed = true;
        std::lock_guard lock(mutex);
        if (status.MPI_TAG == kAssign && index < rects.size()) {
          assigned.push_back(static_cast<std::size_t>(index));
        } else {
          stopAsking = true;
        }
        changed.notify_all();
      }
      if (stopAsking && requested == 0 && idle && ready.empty() && sends.empty()) {
        bool empty = false;
        {
          std::lock_guard lock(mutex);
          empty = results.empty() && assigned.empty() && busy == 0;
          if (empty) noMore = true;
        }
        if (empty) break;
      }
      if (!progressed) std::this_thread::sleep_for(kPollInterval);
    }
  } catch (...) {
    joinPool(true);
    throw;
  }
  joinPool(false);
  {
    std::lock_guard lock(mutex);
    if (failure) std::rethrow_exception(failure);
  }
  check(MPI_Send(nullptr, 0, MPI_BYTE, 0, kFinished, MPI_COMM_WORLD), "Send");
}

}  // namespace gt::tracer
