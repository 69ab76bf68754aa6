#include "tools/render_command.h"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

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

}  // namespace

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

    const tracer::PreparedFrame frame = tracer::prepareFrame(scene);
    if (!o.quiet) {
      std::fprintf(stderr, "glyphtrace: %zu glyphs from %zu data points at t = %g s\n",
                   frame.glyphs.count(), frame.stats.count, frame.resolved.data.time);
    }
    if (frame.report.skippedNonFinite > 0) {
      std::fprintf(stderr, "glyphtrace: warning: skipped %zu vectors with NaN or Inf values\n",
                   frame.report.skippedNonFinite);
    }

    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    ProgressReporter reporter(o.quiet, stderr);
    control.progress = [&](const tracer::RenderProgress& p) { reporter.update(p); };
    control.cancel = &gCancel;
    const tracer::RenderResult result = tracer::renderFrame(frame, control);
    if (result.stats.cancelled) {
      std::fprintf(stderr, "glyphtrace: interrupted; no image written\n");
      return 130;
    }
    reporter.finish(result.stats);
    tracer::writeImage(outputPath, *result.film,
                       {frame.resolved.output.pixelType, frame.resolved.output.transparent},
                       tracer::metadataFor(frame));
    if (!o.quiet) std::fprintf(stderr, "glyphtrace: wrote %s\n", outputPath.c_str());
    return 0;
  } catch (const scene::SceneError& e) {
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
  } catch (const tracer::OutputError& e) {
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
  }
  return 1;
}

}  // namespace gt::tools
