// `glyphtrace verify IMAGE`: is this image still what its recorded scene and data make?
//
// It reads the image's provenance (tracer/image_output.h: the resolved scene and the SHA-256
// of each data file), reports any data file that is missing or changed (and stops there: a
// changed input cannot give the same image), then re-renders every tile, or `--sample K` tiles
// drawn with `--seed S`, and compares the bytes with the file's pixels, one row of tiles at a
// time so that a wall-size print never has to fit in memory. It prints "identical", or the
// first differing tile (row-major) and its largest difference.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace gt::tools {

struct VerifyOptions {
  std::string image;
  std::optional<std::size_t> sample;  // tiles to re-render; all when unset
  std::optional<std::uint64_t> seed;  // draws the sampled tiles; random (and printed) when unset
  int threads = 0;
  bool quiet = false;
};

// Exit codes: 0 identical; 1 differs (pixels, image size or format, a data file missing or
// changed), or bad input (not a glyphtrace image, unreadable file, a scene that does not parse).
int runVerify(const VerifyOptions& options);

}  // namespace gt::tools
