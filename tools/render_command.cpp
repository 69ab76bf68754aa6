#include "tools/render_command.h"

#include <atomic>
#include <charconv>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "scene/field_reader.h"
#include "scene/file_series.h"
#include "scene/scene_parser.h"
#include "tools/progress.h"
#include "tracer/image_output.h"
#include "tracer/pipeline.h"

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

}  // namespace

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

void addRenderCommand(CLI::App& app, RenderOptions& o) {
  CLI::App* render = app.add_subcommand("render", "Ray-trace a scene file to an image");
  render->add_option("SCENE", o.scene, "Scene file (TOML)")->required();
  render->add_option("-o,--output", o.output,
                     "Output image (.png, .tif, .tiff, .exr); default: output.file of the scene");
  render->add_option("--width", o.width, "Image width in pixels (output.width)")
      ->check(CLI::Range(1, 65536));
  render->add_option("--height", o.height, "Image height in pixels (output.height)")
      ->check(CLI::Range(1, 65536));
  render->add_option("--samples", o.samples, "Camera samples per pixel (output.samples)")
      ->check(CLI::Range(1, 65536));
  render
      ->add_option("--threads", o.threads,
                   "Worker threads; 0 = all cores (never changes the image)")
      ->check(CLI::Range(0, 4096));
  render->add_option("--tile-size", o.tileSize, "Tile edge in pixels (never changes the image)")
      ->check(CLI::Range(1, 4096));
  render->add_option("--set", o.sets, "Override a scene key: --set camera.fov=30 (repeatable)")
      ->type_name("KEY=VALUE");
  render
      ->add_option("--frames", o.frames,
                   "Render timesteps A to B (every STEP-th) to -o out_%04d.png; each frame is "
                   "the still of its timestep")
      ->type_name("A:B[:STEP]");
  render->add_flag("-q,--quiet", o.quiet, "No progress output");
  render->add_option("--pixel", o.pixel, "Debug: render only pixel X,Y (others stay empty)")
      ->type_name("X,Y");
  render->add_option("--sample", o.sample, "Debug: with --pixel, render only this sample index")
      ->check(CLI::NonNegativeNumber);
}

int runRender(const RenderOptions& o) {
  try {
    scene::Scene scene = scene::loadScene(o.scene, overridesFrom(o));
    if (!o.output.empty()) scene.output.file = fs::absolute(o.output);
    const fs::path outputPath = scene.output.file;
    tracer::checkOutputWritable(outputPath);
    if (scene.colorbar.enabled && scene.colorbar.svg)
      tracer::checkFileWritable(*scene.colorbar.svg);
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

    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    tracer::FrameSequence sequence(scene);
    const std::size_t count = frames ? frames->count() : 1;
    for (std::size_t index = 0; index < count; ++index) {
      fs::path framePath = outputPath;
      tracer::PreparedFrame frame;
      if (frames) {
        const std::int64_t timestep =
            frames->first + static_cast<std::int64_t>(index) * frames->step;
        framePath = frameFileName(outputPath.string(), timestep);
        tracer::checkOutputWritable(framePath);
        frame = sequence.prepare(timestep);
        // The frame's own file, so its provenance is exactly that of the still rendered there.
        frame.resolved.output.file = framePath;
        if (!o.quiet)
          std::fprintf(stderr, "glyphtrace: frame %zu of %zu: timestep %lld\n", index + 1, count,
                       static_cast<long long>(timestep));
      } else {
        frame = sequence.prepare();
      }
      if (!o.quiet) {
        std::fprintf(stderr, "glyphtrace: %zu glyphs from %zu data points at t = %g\n",
                     frame.glyphs.count(), frame.stats.count, frame.resolved.data.time);
      }
      if (frame.report.skippedNonFinite > 0) {
        std::fprintf(stderr,
                     "glyphtrace: warning: skipped %zu data points with NaN or Inf values\n",
                     frame.report.skippedNonFinite);
      }

      ProgressReporter reporter(o.quiet, stderr);
      control.progress = [&](const tracer::RenderProgress& p) { reporter.update(p); };
      control.cancel = &gCancel;
      const tracer::RenderResult result = tracer::renderFrame(frame, control);
      if (result.stats.cancelled) {
        std::fprintf(stderr, "glyphtrace: interrupted; no image written for this frame\n");
        return 130;
      }
      reporter.finish(result.stats);
      for (const std::string& w : result.warnings)
        std::fprintf(stderr, "glyphtrace: warning: colorbar: %s\n", w.c_str());
      if (frame.resolved.colorbar.svg) {
        tracer::writeTextFile(*frame.resolved.colorbar.svg, tracer::colorbarSvgFor(frame));
        if (!o.quiet)
          std::fprintf(stderr, "glyphtrace: wrote %s\n", frame.resolved.colorbar.svg->c_str());
      }
      tracer::writeImage(framePath, *result.film,
                         {frame.resolved.output.pixelType, frame.resolved.output.transparent},
                         tracer::metadataFor(frame));
      if (!o.quiet) std::fprintf(stderr, "glyphtrace: wrote %s\n", framePath.c_str());
    }
    return 0;
  } catch (const scene::SceneError& e) {
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
  } catch (const scene::DataError& e) {
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
  } catch (const tracer::OutputError& e) {
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
  }
  return 1;
}

}  // namespace gt::tools
