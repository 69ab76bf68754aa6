#include "tools/figure_command.h"

#include <cstdio>
#include <exception>

#include "tracer/figure.h"

namespace gt::tools {

int runFigure(const FigureOptions& o) {
  try {
    const scene::FigureSpec spec = scene::loadFigure(o.figure);
    const std::filesystem::path output =
        o.output.empty() ? spec.output : std::filesystem::path(o.output);
    if (output.empty()) {
      std::fprintf(stderr,
                   "glyphtrace: error: %s: no output; give -o FILE or figure.output "
                   "(.png, .tif, .tiff, .pdf, .svg)\n",
                   o.figure.c_str());
      return 1;
    }
    const tracer::FigureResult r = tracer::renderFigure(spec, output, o.threads, o.quiet);
    for (const std::string& w : r.warnings)
      std::fprintf(stderr, "glyphtrace: warning: %s\n", w.c_str());
    if (!o.quiet)
      std::fprintf(stderr, "glyphtrace: wrote %s (%d × %d pixels, %zu panels of %d × %d)\n",
                   output.c_str(), r.layout.width, r.layout.height, r.layout.panels.size(),
                   r.layout.panelWidth, r.layout.panelHeight);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace gt::tools
