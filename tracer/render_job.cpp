#include "tracer/render_job.h"

#include "tracer/annotations.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstdio>
#include <thread>

#include "glyphtrace/version.h"
#include "tracer/parallel.h"
#include "tracer/sha256.h"

namespace gt::tracer {
namespace {

// Workers need a tile or two each in flight to stay busy while the writer catches up.
constexpr std::size_t kMinWindowTilesPerThread = 2;

}  // namespace

const std::string& binaryIdentity() {
  static const std::string identity = [] {
    // The file that holds this code: the commands module under `glyphtrace`, the executable
    // itself where the tracer is linked in (tests, benchmarks).
    Dl_info info{};
    const bool found = dladdr(reinterpret_cast<const void*>(&binaryIdentity), &info) != 0 &&
                       info.dli_fname != nullptr && info.dli_fname[0] != '\0';
    const std::string file = found ? info.dli_fname : "/proc/self/exe";
    try {
      return sha256FileHex(file);
    } catch (const std::exception& e) {
      // A weaker identity, said out loud: a checkpoint of another build with the same version
      // would now be accepted.
      std::fprintf(stderr,
                   "glyphtrace: warning: cannot hash the renderer's binary (%s); checkpoints "
                   "are identified by the version %s alone\n",
                   e.what(), kVersion);
      return std::string(kVersion);
    }
  }();
  return identity;
}

CheckpointIdentity checkpointIdentityFor(const frame::PreparedFrame& frame,
                                         const ImageMetadata& metadata, int tileSize,
                                         const std::string& extra) {
  CheckpointIdentity id;
  std::string what = metadata.version + "\n" + extra + "\n" + std::to_string(metadata.seed) + "\n";
  for (const auto& [k, v] : metadata.extra) what += k + " = " + v + "\n";
  what += metadata.resolvedScene;
  id.digest = sha256Hex(what);
  id.width = frame.resolved.output.width;
  id.height = frame.resolved.output.height;
  id.tileSize = tileSize;
  return id;
}

ImageLayout layoutFor(const frame::PreparedFrame& frame, const RenderControl& control,
                      const FileRenderOptions& options, const std::filesystem::path& output) {
  const scene::Scene& s = frame.resolved;
  ImageLayout l;
  l.width = s.output.width;
  l.height = s.output.height;
  l.tileSize = control.tileSize.value_or(s.output.tileSize);
  const OutputOptions out = outputOptionsFor(s, l.tileSize);
  l.tiled = out.tiled;
  l.filePixelBytes = pixelLayoutFor(output, out).pixelBytes;
  l.threads = resolveThreads(control.threads);
  l.checkpoint = options.checkpoint;
  const std::size_t tileBytes =
      static_cast<std::size_t>(l.tileSize) * l.tileSize * l.filePixelBytes;
  const std::size_t busy = kMinWindowTilesPerThread * static_cast<std::size_t>(l.threads);
  const std::size_t tilesX = static_cast<std::size_t>((l.width + l.tileSize - 1) / l.tileSize);
  // A scanline file cannot write a strip until all its tiles are in: the window holds one.
  const std::size_t minimum = l.tiled ? busy : tilesX + busy;
  l.windowTiles = std::max(options.tileCacheBytes / std::max<std::size_t>(tileBytes, 1), minimum);
  return l;
}

FileRenderResult renderToFile(const frame::PreparedFrame& frame, const RenderControl& control,
                              const std::filesystem::path& output, const FileRenderOptions& options,
                              TileServer* server) {
  if (isVectorFigurePath(output)) return renderVectorFigure(frame, control, output);
  const scene::Scene& s = frame.resolved;
  FileRenderResult result;
  const ImageLayout layout = layoutFor(frame, control, options, output);
  result.estimate = estimateMemory(frame, layout);
  checkMemory(result.estimate, frame, layout, options.maxMemory);

  // A checkpoint that cannot be resumed fails before the BVH is built.
  std::unique_ptr<Checkpoint> checkpoint;
  // Hashes every data file once, for the image's provenance and the checkpoint's identity.
  const ImageMetadata metadata = metadataFor(frame);
  const CheckpointIdentity identity =
      checkpointIdentityFor(frame, metadata, layout.tileSize, options.identity);
  result.checkpoint = Checkpoint::pathFor(output);
  if (options.resume)
    checkpoint = Checkpoint::resume(result.checkpoint, identity);
  else if (options.checkpoint)
    checkpoint = Checkpoint::create(result.checkpoint, identity);
  if (checkpoint) result.resumedTiles = checkpoint->storedTiles();

  RenderControl renderControl = control;
  renderControl.aovs = formatForPath(output) == ImageFormat::Exr;
  FrameRenderer parts(frame, renderControl);
  result.bvhSeconds = parts.bvhSeconds();
  result.warnings = parts.warnings();
  const Renderer& renderer = parts.renderer();
  const std::vector<TileRect> rects = renderer.tiles();
  result.tiles = rects.size();

  ImageWriter writer(output, s.output.width, s.output.height, layout.tileSize,
                     outputOptionsFor(s, layout.tileSize), metadata);
  TileQueue queue(rects.size(), layout.windowTiles);
  writer.onRetire([&queue](std::size_t firstNeeded) { queue.retireBelow(firstNeeded); });

  // The checkpoint keeps tiles as the file encodes them, after the legend: a resumed tile goes
  // straight to the writer, exactly the bytes it had.
  if (checkpoint) {
    writer.onEncoded([&checkpoint](const TileRect& rect, const std::vector<unsigned char>& bytes) {
      checkpoint->store(rect, bytes);
    });
  }
  RenderJob job;
  job.sink = &parts.sinkFor(writer);
  job.queue = &queue;
  job.progress = control.progress;
  job.cancel = control.cancel;
  if (checkpoint && result.resumedTiles > 0) {
    job.skip = [&](std::size_t tile) {
      std::vector<unsigned char> bytes = checkpoint->load(tile);
      if (bytes.empty()) return false;
      if (bytes.size() != static_cast<std::size_t>(rects[tile].area()) * writer.pixelBytes())
        throw CheckpointError(checkpoint->path().string() + ": tile " + std::to_string(tile) +
                              " has the wrong size; delete the checkpoint and render without "
                              "--resume");
      writer.consumeEncoded(rects[tile], std::move(bytes));
      return true;
    };
  }
  const auto flushCheckpoint = [&] {
    if (checkpoint) checkpoint->flush();
  };
  if (server == nullptr) {
    try {
      result.stats = renderer.render(job);
    } catch (...) {
      flushCheckpoint();
      throw;
    }
  } else {
    // Local workers beside this thread, which serves the other ranks: a plain thread, not a
    // parallelFor iteration, because MPI is called from the main thread only (FUNNELED).
    std::exception_ptr localFailure;
    std::thread local([&] {
      try {
        result.stats = renderer.render(job);
      } catch (...) {
        localFailure = std::current_exception();
        queue.close();
      }
    });
    const auto deliver = [&](std::size_t tile, std::vector<unsigned char> bytes) {
      if (bytes.size() != static_cast<std::size_t>(rects[tile].area()) * writer.pixelBytes())
        throw OutputError(output.string() + ": a rank sent tile " + std::to_string(tile) +
                          " with the wrong size");
      if (checkpoint) checkpoint->store(rects[tile], bytes);
      writer.consumeEncoded(rects[tile], std::move(bytes));
    };
    const std::function<bool(std::size_t)> noSkip = [](std::size_t) { return false; };
    try {
      server->serve(queue, job.skip ? job.skip : noSkip, deliver, control.cancel);
    } catch (...) {
      queue.close();
      local.join();
      flushCheckpoint();
      throw;
    }
    local.join();
    if (localFailure) {
      flushCheckpoint();
      std::rethrow_exception(localFailure);
    }
  }
  if (result.stats.cancelled) {
    if (checkpoint) checkpoint->flush();
    return result;  // the writer's destructor removes the temporary image
  }
  writer.finish();
  result.peakImageBufferBytes = writer.peakBufferedBytes();
  if (checkpoint) checkpoint->discard();
  return result;
}

}  // namespace gt::tracer
