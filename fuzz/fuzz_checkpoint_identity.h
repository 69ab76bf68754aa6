// The identity fuzz_checkpoint resumes with, and fuzz/seed_checkpoint.cpp writes its seeds for:
// a 40 × 24 image in tiles of 16 (6 tiles, the last row and column cut short).
#pragma once

#include <string>

#include "tracer/checkpoint.h"

namespace gt::fuzz {

inline tracer::CheckpointIdentity checkpointIdentity() {
  return {.digest = std::string(64, 'f'), .width = 40, .height = 24, .tileSize = 16};
}

}  // namespace gt::fuzz
