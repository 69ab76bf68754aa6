// A render to a file that never loses work and never outgrows memory: the estimate first, then
// tiles streamed to the image (tracer/image_output.h) through a checkpoint (tracer/checkpoint.h)
// as they finish, in the order a bounded tile window allows (tracer/tile_queue.h).
//
//   renderer tiles → checkpoint (new tiles only) → legend → ImageWriter → temporary file
//                                                                 ↓ finish()
//                                                            renamed into place
//
// Interrupted (the cancel flag: SIGINT, SIGTERM), the checkpoint is flushed and the temporary
// image removed; `resume` continues from the checkpoint, reading its tiles instead of rendering
// them, and gives the same bytes as a render never interrupted.
#pragma once

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tracer/checkpoint.h"
#include "tracer/memory_estimate.h"
#include "tracer/pipeline.h"

namespace gt::tracer {

// Default tile cache: the finished tiles waiting for an earlier one to be written.
inline constexpr std::size_t kDefaultTileCacheBytes = std::size_t{256} << 20;

struct FileRenderOptions {
  bool checkpoint = true;
  bool resume = false;
  // Folded into the checkpoint's identity with the resolved scene: the binary (see
  // binaryIdentity) and the data files' hashes.
  std::string identity;
  std::size_t tileCacheBytes = kDefaultTileCacheBytes;
  std::optional<std::size_t> maxMemory;  // --max-memory; the machine's available memory anyway
};

// Another source of finished tiles beside this process's worker threads: the other MPI ranks
// (tracer/distributed.h). renderToFile runs serve() on its own (the calling) thread while the
// local workers render.
class TileServer {
 public:
  virtual ~TileServer() = default;
  // Hands tiles from `queue` out (never blocking on it: tryNext), first offering each to `skip`
  // (true: delivered from the checkpoint already), and passes every finished tile's encoded
  // bytes to `deliver`. Returns once the queue is exhausted (or closed) and every tile handed
  // out has been delivered.
  virtual void serve(TileQueue& queue, const std::function<bool(std::size_t)>& skip,
                     const std::function<void(std::size_t, std::vector<unsigned char>)>& deliver,
                     const std::atomic<bool>* cancel) = 0;
};

struct FileRenderResult {
  RenderStats stats;
  double bvhSeconds = 0.0;
  std::vector<std::string> warnings;
  std::size_t resumedTiles = 0;  // read from the checkpoint instead of rendered
  std::size_t tiles = 0;
  std::size_t peakImageBufferBytes = 0;
  MemoryEstimate estimate;
  std::filesystem::path checkpoint;  // where the tiles are kept (interrupted renders)
};

// Throws OutputError (the file, the memory estimate), CheckpointError (resume) and what
// rendering throws. A cancelled render returns with stats.cancelled and no image.
FileRenderResult renderToFile(const frame::PreparedFrame& frame, const RenderControl& control,
                              const std::filesystem::path& output, const FileRenderOptions& options,
                              TileServer* server = nullptr);

// The image layout renderToFile will use (also for the estimate alone).
ImageLayout layoutFor(const frame::PreparedFrame& frame, const RenderControl& control,
                      const FileRenderOptions& options, const std::filesystem::path& output);

// SHA-256 of the binary that holds the renderer (the commands module, or the executable the
// tracer is linked into), computed once: a checkpoint of another build is refused. If the file
// cannot be read it warns and falls back to the version string.
const std::string& binaryIdentity();

// The checkpoint identity of this frame: its provenance (the resolved scene, seed and data
// files' hashes, as written into the image), `extra` (the binary) and the image grid.
CheckpointIdentity checkpointIdentityFor(const frame::PreparedFrame& frame,
                                         const ImageMetadata& metadata, int tileSize,
                                         const std::string& extra);

}  // namespace gt::tracer
