#include "tools/render_command.h"

#include <atomic>
#include <charconv>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <OpenImageIO/imageio.h>
#include <CLI/CLI.hpp>

#include "scene/camera_path.h"
#include "scene/field_reader.h"
#include "scene/file_series.h"
#include "scene/scene_parser.h"
#include "tools/progress.h"
#include "tracer/annotations.h"
#include "tracer/distributed.h"
#include "tracer/image_output.h"
#include "tracer/pipeline.h"
#include "tracer/render_job.h"
#include "tracer/sha256.h"
#include "tracer/video_writer.h"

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

// What frame number k of a --frames run or a movie shows ([animation], scene/camera_path.h).
frame::FrameRequest requestFor(const scene::Scene& scene, std::int64_t k) {
  const scene::AnimationTime at = scene::animationTime(scene.animation, k);
  frame::FrameRequest request;
  request.timestep = at.timestep;
  request.dataTime = at.data;
  request.cameraTime = at.camera;
  return request;
}

// A kept movie frame, read back as the encoder takes it: 8-bit sRGB RGB.
std::vector<unsigned char> readRgb8(const fs::path& png, int width, int height) {
  auto in = OIIO::ImageInput::open(png.string());
  if (!in) throw tracer::VideoError(png.string() + ": cannot read the kept frame");
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width != width || spec.height != height || spec.nchannels < 3)
    throw tracer::VideoError(png.string() + ": the kept frame is not " + std::to_string(width) +
                             "x" + std::to_string(height) + " RGB; render without --resume");
  std::vector<unsigned char> rgb(static_cast<std::size_t>(width) * height * 3);
  if (!in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, rgb.data()))
    throw tracer::VideoError(png.string() + ": cannot read the kept frame: " + in->geterror());
  return rgb;
}

// A movie: each frame rendered through a lossless PNG kept in a folder beside the movie (the
// movie's checkpoint: --resume renders only the frames missing there, and the frame being
// rendered resumes from its own tile checkpoint), then read back and handed to the encoder at
// once. The folder goes once the movie is in place; with --no-checkpoint each PNG goes as soon
// as it is encoded.
int renderMovie(const RenderOptions& o, const scene::Scene& scene, const FrameRange& frames,
                tracer::RenderControl control, const tracer::FileRenderOptions& base, bool quiet) {
  const fs::path movie = scene.output.file;
  const int width = scene.output.width;
  const int height = scene.output.height;
  if (scene.output.transparent)
    throw std::invalid_argument(movie.string() +
                                ": output.transparent: movies have no alpha; allowed: "
                                "transparent = false, or --frames into PNG files");
  // Built by appending: GCC 12 warns (-Wrestrict, a false positive) on the "." + ... chain.
  std::string keptName = ".";
  keptName += movie.filename().string();
  keptName += ".frames";
  const fs::path kept = movie.parent_path() / keptName;
  const fs::path idFile = kept / "identity";
  // The folder's frames belong to this scene, build and frame range, or are not used.
  const std::string identity =
      tracer::sha256Hex(tracer::binaryIdentity() + "\n" + o.frames + "\n" + scene::toToml(scene));
  removeStaleTemporaries(movie);
  const double fps = scene.output.video.fps.value_or(scene.animation.fps);
  // Opened before the first frame: a bad codec, CRF or size fails before any rendering.
  tracer::VideoWriter writer(movie, width, height, scene.output.video, fps);
  std::error_code ec;
  if (o.resume) {
    if (!fs::exists(idFile))
      throw tracer::CheckpointError(movie.string() + ": --resume: no kept frames in " +
                                    kept.string() + "; render without --resume");
    std::ifstream in(idFile);
    std::string stored;
    std::getline(in, stored);
    if (stored != identity)
      throw tracer::CheckpointError(
          kept.string() +
          ": its frames belong to another scene, build or --frames range; delete "
          "it or render without --resume");
  } else {
    fs::remove_all(kept, ec);
    fs::create_directories(kept);
    scene::writeTextFile(idFile, identity);
  }
  frame::FrameSequence sequence(scene);
  const std::size_t count = frames.count();
  for (std::size_t index = 0; index < count; ++index) {
    const std::int64_t k = frames.first + static_cast<std::int64_t>(index) * frames.step;
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06lld.png", static_cast<long long>(k));
    const fs::path png = kept / name;
    const fs::path tiles = tracer::Checkpoint::pathFor(png);
    if (o.resume && fs::exists(png) && !fs::exists(tiles)) {
      if (!quiet) std::fprintf(stderr, "glyphtrace: frame %zu of %zu: kept\n", index + 1, count);
    } else {
      if (!quiet)
        std::fprintf(stderr, "glyphtrace: frame %zu of %zu: frame %lld\n", index + 1, count,
                     static_cast<long long>(k));
      frame::PreparedFrame frame = sequence.prepare(requestFor(scene, k));
      frame.frameNumber = k;
      frame.resolved.output.file = png;
      frame.resolved.output.pixelType = scene::PixelType::UInt8;  // what the encoder takes
      tracer::FileRenderOptions fileOptions = base;
      fileOptions.checkpoint = true;  // the frame's tiles, for a kill mid-frame
      fileOptions.resume = o.resume && fs::exists(tiles);
      ProgressReporter reporter(quiet, stderr);
      control.progress = [&](const tracer::RenderProgress& p) { reporter.update(p); };
      control.cancel = &gCancel;
      removeStaleTemporaries(png);
      const tracer::FileRenderResult result =
          tracer::renderToFile(frame, control, png, fileOptions);
      if (result.stats.cancelled) {
        std::fprintf(stderr,
                     "glyphtrace: interrupted; no movie written; the finished frames are kept in "
                     "%s\nglyphtrace: continue with: glyphtrace render %s --resume (and the same "
                     "options)\n",
                     kept.c_str(), o.scene.c_str());
        return 130;
      }
      reporter.finish(result.stats);
    }
    writer.add(index, readRgb8(png, width, height));
    if (o.noCheckpoint) fs::remove(png, ec);
  }
  writer.finish();
  fs::remove_all(kept, ec);
  if (!quiet)
    std::fprintf(stderr, "glyphtrace: wrote %s (%zu frames, %s, %g fps)\n", movie.c_str(), count,
                 writer.codec().c_str(), fps);
  return 0;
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
    if (tracer::isMovieFile(outputPath)) {
      scene::checkFileWritable(outputPath);
      if (ranks > 1)
        throw std::invalid_argument(
            "a movie under mpirun is not supported yet; allowed: one process, or --frames into "
            "numbered PNG files");
      if (!o.pixel.empty()) throw std::invalid_argument("--pixel renders one still, not a movie");
      FrameRange range;
      if (!o.frames.empty()) {
        range = parseFrameRange(o.frames);
      } else if (const auto n = scene::animationFrameCount(scene.animation)) {
        range.last = *n - 1;
      } else {
        throw std::invalid_argument(outputPath.string() +
                                    ": a movie needs its frames; allowed: --frames A:B, or "
                                    "animation.duration in the scene");
      }
      if (o.resume && o.noCheckpoint)
        throw std::invalid_argument(
            "--resume needs the kept frames that --no-checkpoint turns off");
      tracer::RenderControl control;
      control.threads = o.threads;
      control.tileSize = o.tileSize;
      tracer::FileRenderOptions base;
      base.identity = tracer::binaryIdentity();
      if (!o.tileCache.empty())
        base.tileCacheBytes = tracer::parseByteSize(o.tileCache, "--tile-cache");
      if (!o.maxMemory.empty()) base.maxMemory = tracer::parseByteSize(o.maxMemory, "--max-memory");
      std::signal(SIGINT, onSignal);
      std::signal(SIGTERM, onSignal);
      return renderMovie(o, scene, range, control, base, quiet);
    }
    tracer::checkOutputWritable(outputPath);
    if (scene.colorbar.enabled && scene.colorbar.svg) scene::checkFileWritable(*scene.colorbar.svg);
    if (scene.colorbar.enabled && scene.colorbar.pdf) scene::checkFileWritable(*scene.colorbar.pdf);
    if (!tracer::isVectorFigurePath(outputPath))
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
        frame = sequence.prepare(requestFor(scene, timestep));
        frame.frameNumber = timestep;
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
        std::fprintf(stderr, "glyphtrace: warning: %s\n", w.c_str());  // each names its overlay
      for (const fs::path& legend : tracer::writeColorbarFiles(frame))
        if (!quiet) std::fprintf(stderr, "glyphtrace: wrote %s\n", legend.c_str());
      if (!quiet) std::fprintf(stderr, "glyphtrace: wrote %s\n", framePath.c_str());
    }
    return 0;
  } catch (const scene::SceneError& e) {
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
  } catch (const scene::DataError& e) {
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
  } catch (const tracer::CheckpointError& e) {
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
  } catch (const tracer::VideoError& e) {
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
  } catch (const tracer::OutputError& e) {
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
  }
  return 1;
}

}  // namespace gt::tools
