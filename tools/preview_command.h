// `glyphtrace preview`: the scene in the GL preview. With --offscreen it renders one frame
// headless (EGL, tests and scripts) and writes it like `render` does (same formats, metadata
// and atomic write); without it, it opens the interactive window.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace gt::tools {

// The largest --supersample of `preview --offscreen` and `compare` (and glyphtrace.preview's
// and compare's supersample): K × K samples per pixel, so 64 at most.
inline constexpr int kMaxSupersample = 8;

struct PreviewOptions {
  std::string scene;
  std::string offscreen;  // the image to write; empty: the window
  std::optional<int> width, height;
  int supersample = 2;
  std::vector<std::string> sets;
  bool quiet = false;
};

// Exit codes: 0 success, 1 bad input or a GL failure (named), 2 bad usage.
int runPreview(const PreviewOptions& options);

}  // namespace gt::tools
