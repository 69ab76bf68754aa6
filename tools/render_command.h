// `glyphtrace render`: scene file in, image out.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace gt::tools {

struct RenderOptions {
  std::string scene;
  std::string output;
  std::optional<int> width, height, samples;
  int threads = 0;
  std::optional<int> tileSize;
  std::vector<std::string> sets;
  bool quiet = false;
  std::string pixel;  // "X,Y": render only this pixel (debugging)
  std::optional<int> sample;
};

void addRenderCommand(CLI::App& app, RenderOptions& options);

// Exit codes: 0 success, 1 bad input (scene, data, output path) or failed render, 130 cancelled.
int runRender(const RenderOptions& options);

}  // namespace gt::tools
