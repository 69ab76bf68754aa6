// The glyphtrace command line: every subcommand's flags, their checks and their help. It is
// compiled into the small `glyphtrace` executable, which parses, prints help and versions and
// rejects bad usage without loading the rendering stack (tools/glyphtrace.cpp).
#include "tools/command_line.h"

#include <CLI/CLI.hpp>

#include "glyphtrace/version.h"

namespace gt::tools {
namespace {

constexpr int kMaxThreads = 4096;  // for every subcommand that takes --threads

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
      ->check(CLI::Range(0, kMaxThreads));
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
  render->add_flag("--resume", o.resume,
                   "Continue an interrupted render from its checkpoint (OUT.gtcheckpoint); the "
                   "image is byte-identical to an uninterrupted one. With --frames, frames "
                   "already written are skipped");
  render->add_flag("--no-checkpoint", o.noCheckpoint,
                   "Keep no checkpoint of finished tiles (an interrupted render starts over)");
  render
      ->add_option("--tile-cache", o.tileCache,
                   "Memory for finished tiles waiting to be written (default 256MiB)")
      ->type_name("SIZE");
  render
      ->add_option("--max-memory", o.maxMemory,
                   "Refuse a render estimated to need more than this (default: the memory "
                   "available)")
      ->type_name("SIZE");
}

void addGalleryCommand(CLI::App& app, GalleryOptions& o) {
  CLI::App* g = app.add_subcommand(
      "gallery", "Render every glyph shape (rows) x every texture (columns), with halos and AO");
  g->add_option("-o,--output", o.output, "Output image")->capture_default_str();
  g->add_option("--cell", o.cell, "Cell size in pixels")->check(CLI::Range(16, 4096));
  g->add_option("--samples", o.samples, "Camera samples per pixel")->check(CLI::Range(1, 4096));
  g->add_option("--ao-samples", o.aoSamples, "AO rays per camera sample")
      ->check(CLI::Range(0, 4096));
  g->add_option("--threads", o.threads, "Worker threads; 0 = all cores")
      ->check(CLI::Range(0, kMaxThreads));
  g->add_flag("-q,--quiet", o.quiet, "No progress output");
}

void addFigureCommand(CLI::App& app, FigureOptions& o) {
  CLI::App* f = app.add_subcommand(
      "figure",
      "Render a grid of panels (scene files or one scene with per-panel overrides) "
      "onto one page in mm at a dpi, lettered, with a shared legend");
  f->add_option("FIGURE", o.figure, "Figure file (TOML, docs/figures.md)")
      ->required()
      ->check(CLI::ExistingFile);
  f->add_option("-o,--output", o.output,
                "Output (.png, .tif, .tiff, .pdf, .svg); default: figure.output of the file");
  f->add_option("--threads", o.threads,
                "Worker threads for each panel; 0 = all cores (never changes the image)")
      ->check(CLI::Range(0, kMaxThreads));
  f->add_flag("-q,--quiet", o.quiet, "No progress output");
}

void addPreviewCommand(CLI::App& app, PreviewOptions& o) {
  CLI::App* preview = app.add_subcommand(
      "preview", "Show a scene in the OpenGL preview (ray-cast glyph impostors, SSAO)");
  preview->add_option("scene", o.scene, "Scene file (TOML)")->required()->check(CLI::ExistingFile);
  preview->add_option("--offscreen", o.offscreen,
                      "Render one frame headless (EGL) to this image instead of opening a window");
  preview->add_option("--width", o.width, "Shorthand for --set output.width=W")
      ->check(CLI::PositiveNumber);
  preview->add_option("--height", o.height, "Shorthand for --set output.height=H")
      ->check(CLI::PositiveNumber);
  preview
      ->add_option("--supersample", o.supersample,
                   "Offscreen: render K × K samples per pixel and box-filter them (default 2)")
      ->check(CLI::Range(1, kMaxSupersample));
  preview->add_option("--set", o.sets, "Override a scene key: --set camera.fov=30 (repeatable)");
  preview->add_flag("--quiet", o.quiet, "No progress or summary on stderr");
}

void addCompareCommand(CLI::App& app, CompareOptions& o) {
  CLI::App* compare = app.add_subcommand(
      "compare", "Compare the preview's SSAO with the tracer's true AO: one figure and metrics");
  compare->add_option("scene", o.scene, "Scene file (TOML)")->required()->check(CLI::ExistingFile);
  compare
      ->add_option("-o,--output", o.outputs,
                   "The report page, by extension: .png, .tif, .exr (images), .pdf, .svg "
                   "(vector); repeat -o for several files of one run")
      ->required();
  compare->add_option("--json", o.json, "Also write the metrics to this JSON file");
  compare->add_option("--width", o.width, "Shorthand for --set output.width=W")
      ->check(CLI::PositiveNumber);
  compare->add_option("--height", o.height, "Shorthand for --set output.height=H")
      ->check(CLI::PositiveNumber);
  compare
      ->add_option("--supersample", o.supersample,
                   "The preview's K x K samples per pixel, box-filtered (default 2)")
      ->check(CLI::Range(1, kMaxSupersample));
  compare->add_option("--bins", o.bins, "Depth bins of the error (default 8)")
      ->check(CLI::Range(1, kMaxDepthBins));
  compare->add_option("--threads", o.threads, "Tracer threads (0 = all cores)")
      ->check(CLI::NonNegativeNumber);
  compare->add_option("--set", o.sets,
                      "Override a scene key: --set preview.ssao.method=thesis (repeatable)");
  compare->add_flag("!--no-times", o.times,
                    "Leave the renderers' seconds off the page, so that the same scene gives the "
                    "same files (the JSON keeps them)");
  compare->add_flag("--quiet", o.quiet, "No metrics on stdout, no summary on stderr");
}

void addVerifyCommand(CLI::App& app, VerifyOptions& o) {
  CLI::App* verify = app.add_subcommand(
      "verify",
      "Check an image against its provenance: the SHA-256 of its data files, then a re-render "
      "of every tile (or --sample K of them) compared byte for byte with the file");
  verify->footer(
      "Exit status: 0 identical; 1 differs (a pixel, the image size or format, a data file "
      "missing or changed) or bad input (not a glyphtrace image, unreadable); 2 bad usage.");
  verify->add_option("IMAGE", o.image, "An image glyphtrace render wrote (.png, .tif, .tiff, .exr)")
      ->required()
      ->check(CLI::ExistingFile);
  CLI::Option* sample =
      verify
          ->add_option("--sample", o.sample,
                       "Re-render only K tiles, drawn at random (default: every tile)")
          ->type_name("K")
          ->check(CLI::PositiveNumber);
  verify
      ->add_option("--seed", o.seed,
                   "Seed that draws the --sample tiles (default: random, and printed)")
      ->type_name("S")
      ->needs(sample);
  verify
      ->add_option("--threads", o.threads,
                   "Worker threads; 0 = all cores (never changes the image)")
      ->check(CLI::Range(0, kMaxThreads));
  verify->add_flag("-q,--quiet", o.quiet, "Print only the verdict, no progress");
}

}  // namespace

ParsedCommandLine parseCommandLine(int argc, char** argv) {
  CLI::App app{"glyphtrace: ray-traced glyph renderings of vector fields"};
  app.set_version_flag("--version", std::string("glyphtrace ") + gt::kVersion);
  app.require_subcommand(1);
  RenderOptions render;
  addRenderCommand(app, render);
  GalleryOptions gallery;
  addGalleryCommand(app, gallery);
  FigureOptions figure;
  addFigureCommand(app, figure);
  PreviewOptions preview;
  addPreviewCommand(app, preview);
  CompareOptions compare;
  addCompareCommand(app, compare);
  VerifyOptions verify;
  addVerifyCommand(app, verify);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    // Help and version are successes; every other parse failure is bad usage.
    return {std::nullopt, code == 0 ? 0 : 2};
  }
  if (app.got_subcommand("render")) return {Command{render}, 0};
  if (app.got_subcommand("gallery")) return {Command{gallery}, 0};
  if (app.got_subcommand("figure")) return {Command{figure}, 0};
  if (app.got_subcommand("preview")) return {Command{preview}, 0};
  if (app.got_subcommand("compare")) return {Command{compare}, 0};
  if (app.got_subcommand("verify")) return {Command{verify}, 0};
  return {std::nullopt, 2};
}

}  // namespace gt::tools
