// `glyphtrace figure FIGURE.toml`: a grid of panels on one page (tracer/figure.h).
#pragma once

#include <string>

namespace gt::tools {

struct FigureOptions {
  std::string figure;
  std::string output;  // default: figure.output of the file
  int threads = 0;
  bool quiet = false;
};

// Exit codes: 0 success, 1 bad input (figure file, a panel's scene, the output path) or a failed
// render; nothing is written then.
int runFigure(const FigureOptions& options);

}  // namespace gt::tools
