#include "tools/render_command.h"

#include <atomic>
#include <charconv>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "scene/field_reader.h"
#include "scene/file_series.h"
#include "scene/scene_parser.h"
#include "tools/progress.h"
#include "tracer/distributed.h"
#include "tracer/image_output.h"
#include "tracer/pipeline.h"
#include "tracer/render_job.h"

namespace gt::tools {
namespace fs = std::filesystem;
namespace {

std::atomic<bool> gCancel{false};

extern "C" void onSignal(int /*signal*/) {
  gCancel.store(true);
}

// CLI flags that name scene keys become --set overrides, so they are validated exactly like the
// file and show up in the resolved scene written into the image.
std::vector<scene::Override> overridesFrom(const RenderOptions& o) {
  std::vector<scene::Override> out;
  for (const std::string& s : o.sets) out.push_back(scene::parseOverride(s));
  if (o.width) out.push_back({"output.width", std::to_string(*o.width)});
  if (o.height) out.push_back({"output.height", std::to_string(*o.height)});
  if (o.samples) out.push_back({"output.samples", std::to_string(*o.samples)});
  return out;
}

glm::ivec2 parsePixel(const std::string& text) {
  int x = -1;
  int y = -1;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%d,%d%c", &x, &y, &extra) != 2) {
    throw CLI::ValidationError("--pixel", "expected X,Y (two integers), got '" + text + "'");
  }
  return {x, y};
}

// The frame number that a parse of "A:B:STEP" part gives, or a validation error.
std::int64_t frameNumber(const std::string& text, const std::string& whole) {
  std::int64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end)
    throw CLI::ValidationError("--frames",
                               "expected A:B or A:B:STEP with whole numbers, got '" + whole + "'");
  return value;
}

// Running, not a zombie (a killed render whose parent has not reaped it writes nothing more).
bool processAlive(const std::string& pid) {
  std::ifstream stat(fs::path("/proc") / pid / "stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const std::size_t close = line.rfind(')');  // the command name may hold spaces and ')'
  return close != std::string::npos && close + 2 < line.size() && line[close + 2] != 'Z';
}

// A render killed outright (SIGKILL, OOM) leaves its temporary image behind: remove those whose
// process is gone, so a resumed render does not leave it lying beside the new one.
void removeStaleTemporaries(const fs::path& output) {
  const fs::path dir = output.parent_path().empty() ? fs::path(".") : output.parent_path();
  const std::string prefix = "." + output.stem().string() + ".tmp-";
  const std::string ext = output.extension().string();
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0 || e.path().extension().string() != ext) continue;
    const std::string pid = name.substr(prefix.size(), name.size() - prefix.size() - ext.size());
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    if (processAlive(pid)) continue;  // still being written
    fs::remove(e.path(), ec);
  }
}

}  // namespace

// One rank's share of a render (all of it without MPI); defined after runRender.
int renderOnRank(const RenderOptions& o, tracer::MpiSession* mpi, int rank, int ranks, bool quiet);

FrameRange parseFrameRange(const std::string& text) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  while (true) {
    const std::size_t colon = text.find(':', begin);
    parts.push_back(text.substr(begin, colon - begin));
    if (colon == std::string::npos) break;
    begin = colon + 1;
  }
  if (parts.size() != 2 && parts.size() != 3)
    throw CLI::ValidationError(
        "--frames", "expected A:B or A:B:STEP (timesteps, B included), got '" + text + "'");
  FrameRange r;
  r.first = frameNumber(parts[0], text);
  r.last = frameNumber(parts[1], text);
  if (parts.size() == 3) r.step = frameNumber(parts[2], text);
  if (r.first < 0 || r.last < r.first || r.step < 1)
    throw CLI::ValidationError("--frames", "'" + text +
                                               "': allowed: 0 <= A <= B and STEP >= 1 (timesteps "
                                               "A, A + STEP, ... up to B)");
  return r;
}

std::string frameFileName(const std::string& pattern, std::int64_t timestep) {
  scene::SeriesPattern parsed;
  try {
    parsed = scene::SeriesPattern::parse(pattern);
  } catch (const scene::DataError& e) {
    throw std::invalid_argument(std::string("--frames output ") + e.what());
  }
  if (!parsed.hasConversion)
    throw std::invalid_argument("--frames: the output " + pattern +
                                " has no frame number; allowed: a printf pattern such as "
                                "out_%04d.png (the number is the timestep)");
  return parsed.format(timestep);
}

int runRender(const RenderOptions& o) {
  // Under mpirun every rank runs this; rank 0 alone prints, checkpoints and writes a still.
  std::optional<tracer::MpiSession> mpi;
  int rank = 0;
  int ranks = 1;
  try {
    if (tracer::launchedByMpi()) {
      mpi.emplace(nullptr, nullptr);
      rank = mpi->rank();
      ranks = mpi->size();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
    return 1;
  }
  const bool quiet = o.quiet || rank != 0;
  const int code = renderOnRank(o, mpi ? &*mpi : nullptr, rank, ranks, quiet);
  // A failed rank would leave the others waiting for it: end them all.
  if (code == 1 && ranks > 1) mpi->abort(code);
  return code;
}

int renderOnRank(const RenderOptions& o, tracer::MpiSession* mpi, int rank, int ranks, bool quiet) {
  try {
    scene::Scene scene = scene::loadScene(o.scene, overridesFrom(o));
    if (!o.output.empty()) scene.output.file = fs::absolute(o.output);
    const fs::path outputPath = scene.output.file;
    tracer::checkOutputWritable(outputPath);
    if (scene.colorbar.enabled && scene.colorbar.svg) scene::checkFileWritable(*scene.colorbar.svg);
    tracer::resolvePixelType(tracer::formatForPath(outputPath), scene.output.pixelType);

    tracer::RenderControl control;
    control.threads = o.threads;
    control.tileSize = o.tileSize;
    if (!o.pixel.empty()) {
      const glm::ivec2 p = parsePixel(o.pixel);
      if (p.x < 0 || p.y < 0 || p.x >= scene.output.width || p.y >= scene.output.height) {
        throw std::invalid_argument("--pixel " + o.pixel + ": outside the " +
                                    std::to_string(scene.output.width) + "x" +
                                    std::to_string(scene.output.height) + " image");
      }
      control.onlyPixel = p;
    }
    if (o.sample) {
      if (!control.onlyPixel) throw std::invalid_argument("--sample needs --pixel");
      if (*o.sample >= scene.output.samples) {
        throw std::invalid_argument("--sample " + std::to_string(*o.sample) +
                                    ": the scene has only " + std::to_string(scene.output.samples) +
                                    " samples per pixel");
      }
      control.onlySample = *o.sample;
    }

    std::optional<FrameRange> frames;
    if (!o.frames.empty()) {
      frames = parseFrameRange(o.frames);
      frameFileName(outputPath.string(), frames->first);  // checks the pattern up front
      if (control.onlyPixel) throw std::invalid_argument("--pixel renders one still, not --frames");
    }

    tracer::FileRenderOptions fileOptionsBase;
    fileOptionsBase.resume = o.resume;
    fileOptionsBase.checkpoint = !o.noCheckpoint && !control.onlyPixel;
    if (o.resume && o.noCheckpoint)
      throw std::invalid_argument("--resume needs the checkpoint that --no-checkpoint turns off");
    if (o.resume && control.onlyPixel)
      throw std::invalid_argument("--resume continues a whole image, not --pixel");
    fileOptionsBase.identity = tracer::binaryIdentity();
    if (!o.tileCache.empty())
      fileOptionsBase.tileCacheBytes = tracer::parseByteSize(o.tileCache, "--tile-cache");
    if (!o.maxMemory.empty())
      fileOptionsBase.maxMemory = tracer::parseByteSize(o.maxMemory, "--max-memory");

    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    frame::FrameSequence sequence(scene);
    const std::size_t count = frames ? frames->count() : 1;
    for (std::size_t index = 0; index < count; ++index) {
      // Animations: rank r renders frames r, r + N, ...; a still is shared tile by tile.
      if (frames && index % static_cast<std::size_t>(ranks) != static_cast<std::size_t>(rank))
        continue;
      fs::path framePath = outputPath;
      frame::PreparedFrame frame;
      if (frames) {
        const std::int64_t timestep =
            frames->first + static_cast<std::int64_t>(index) * frames->step;
        framePath = frameFileName(outputPath.string(), timestep);
        tracer::checkOutputWritable(framePath);
        frame = sequence.prepare(timestep);
        // The frame's own file, so its provenance is exactly that of the still rendered there.
        frame.resolved.output.file = framePath;
        if (!quiet)
          std::fprintf(stderr, "glyphtrace: frame %zu of %zu: timestep %lld\n", index + 1, count,
                       static_cast<long long>(timestep));
      } else {
        frame = sequence.prepare();
      }
      if (!quiet) {
        std::fprintf(stderr, "glyphtrace: %zu glyphs from %zu data points at t = %g\n",
                     frame.glyphs.count(), frame.stats.count, frame.resolved.data.time);
      }
      if (frame.report.skippedNonFinite > 0) {
        std::fprintf(stderr,
                     "glyphtrace: warning: skipped %zu data points with NaN or Inf values\n",
                     frame.report.skippedNonFinite);
      }

      if (!frames && ranks > 1 && rank != 0) {
        tracer::renderTilesForRankZero(frame, control, framePath, *mpi);
        continue;
      }
      std::unique_ptr<tracer::TileServer> server;
      if (!frames && ranks > 1) server = tracer::makeMpiTileServer(*mpi);

      ProgressReporter reporter(quiet, stderr);
      control.progress = [&](const tracer::RenderProgress& p) { reporter.update(p); };
      control.cancel = &gCancel;
      tracer::FileRenderOptions fileOptions = fileOptionsBase;
      const fs::path checkpointPath = tracer::Checkpoint::pathFor(framePath);
      if (o.resume && frames && !fs::exists(checkpointPath)) {
        if (fs::exists(framePath)) {
          if (!quiet)
            std::fprintf(stderr, "glyphtrace: %s is already rendered; skipped\n",
                         framePath.c_str());
          continue;
        }
        fileOptions.resume = false;  // this frame never started: render it afresh
      }
      removeStaleTemporaries(framePath);
      const tracer::FileRenderResult result =
          tracer::renderToFile(frame, control, framePath, fileOptions, server.get());
      if (result.resumedTiles > 0 && !quiet)
        std::fprintf(stderr, "glyphtrace: resumed: %zu of %zu tiles from %s\n", result.resumedTiles,
                     result.tiles, result.checkpoint.c_str());
      if (result.stats.cancelled) {
        if (fileOptions.checkpoint || fileOptions.resume) {
          std::fprintf(stderr,
                       "glyphtrace: interrupted; the finished tiles are kept in %s\n"
                       "glyphtrace: continue with: glyphtrace render %s --resume (and the same "
                       "options)\n",
                       result.checkpoint.c_str(), o.scene.c_str());
        } else {
          std::fprintf(stderr, "glyphtrace: interrupted; no image written for this frame\n");
        }
        return 130;
      }
      reporter.finish(result.stats);
      for (const std::string& w : result.warnings)
        std::fprintf(stderr, "glyphtrace: warning: colorbar: %s\n", w.c_str());
      if (frame.resolved.colorbar.svg) {
        scene::writeTextFile(*frame.resolved.colorbar.svg, tracer::colorbarSvgFor(frame));
        if (!quiet)
          std::fprintf(stderr, "glyphtrace: wrote %s\n", frame.resolved.colorbar.svg->c_str());
      }
      if (!quiet) std::fprintf(stderr, "glyphtrace: wrote %s\n", framePath.c_str());
    }
    return 0;
  } catch (const scene::SceneError& e) {
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
  } catch (const scene::DataError& e) {
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
  } catch (const tracer::CheckpointError& e) {
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
  } catch (const tracer::OutputError& e) {
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
  }
  return 1;
}

}  // namespace gt::tools
