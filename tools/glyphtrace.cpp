// glyphtrace: publication-quality ray-traced pictures of vector fields drawn as glyphs.
#include <cstdio>

#include <CLI/CLI.hpp>

#include "glyphtrace/version.h"
#include "tools/compare_command.h"
#include "tools/gallery_command.h"
#include "tools/preview_command.h"
#include "tools/render_command.h"
#include "tools/verify_command.h"

int main(int argc, char** argv) {
  CLI::App app{"glyphtrace: ray-traced glyph renderings of vector fields"};
  app.set_version_flag("--version", std::string("glyphtrace ") + gt::kVersion);
  app.require_subcommand(1);
  gt::tools::RenderOptions render;
  gt::tools::addRenderCommand(app, render);
  gt::tools::GalleryOptions gallery;
  gt::tools::addGalleryCommand(app, gallery);
  gt::tools::PreviewOptions preview;
  gt::tools::addPreviewCommand(app, preview);
  gt::tools::CompareOptions compare;
  gt::tools::addCompareCommand(app, compare);
  gt::tools::VerifyOptions verify;
  gt::tools::addVerifyCommand(app, verify);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    // Help and version are successes; every other parse failure is bad usage.
    return code == 0 ? 0 : 2;
  }
  if (app.got_subcommand("render")) return gt::tools::runRender(render);
  if (app.got_subcommand("gallery")) return gt::tools::runGallery(gallery);
  if (app.got_subcommand("preview")) return gt::tools::runPreview(preview);
  if (app.got_subcommand("compare")) return gt::tools::runCompare(compare);
  if (app.got_subcommand("verify")) return gt::tools::runVerify(verify);
  return 2;
}
