// `glyphtrace render`: scene file in, image out.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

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
  std::string frames;   // "A:B[:STEP]": render timesteps A to B (inclusive) into a numbered series
  bool resume = false;  // continue from the checkpoint beside the output
  bool noCheckpoint = false;  // keep no checkpoint (short renders, read-only folders)
  std::string tileCache;      // "256MiB": finished tiles waiting to be written
  std::string maxMemory;      // "8GiB": refuse renders estimated to need more
};

// A parsed --frames A:B[:STEP]: timesteps first, first + step, ... up to last.
struct FrameRange {
  std::int64_t first = 0;
  std::int64_t last = 0;
  std::int64_t step = 1;
  std::size_t count() const { return static_cast<std::size_t>((last - first) / step) + 1; }
};
// Throws CLI::ValidationError naming --frames and what is allowed.
FrameRange parseFrameRange(const std::string& text);
// `pattern` with its one printf integer conversion filled in by `timestep`; throws
// std::invalid_argument when the pattern has no conversion or more than one.
std::string frameFileName(const std::string& pattern, std::int64_t timestep);

// Exit codes: 0 success, 1 bad input (scene, data, output path) or failed render, 130 cancelled.
int runRender(const RenderOptions& options);

}  // namespace gt::tools
