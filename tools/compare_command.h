// `glyphtrace compare`: the preview's SSAO against the tracer's true AO on one scene, as a
// report page (tools/occlusion_compare.h: PNG, TIFF, EXR, PDF or SVG by each -o's extension)
// and metrics (stdout, and JSON with --json).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tools/preview_command.h"  // kMaxSupersample

namespace gt::tools {

inline constexpr int kMaxDepthBins = 1000;  // --bins

struct CompareOptions {
  std::string scene;
  std::vector<std::string> outputs;  // the report, once per file (-o, repeatable)
  std::string json;                  // the metrics, when given
  std::optional<int> width, height;
  int supersample = 2;
  int bins = 8;
  int threads = 0;
  std::vector<std::string> sets;
  bool times = true;  // the renderers' seconds on the page (--no-times: same scene, same bytes)
  bool quiet = false;
};

// Exit codes: 0 success, 1 bad input (scene, output paths, AO off) or a failed render.
int runCompare(const CompareOptions& options);

}  // namespace gt::tools
