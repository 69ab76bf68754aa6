// The hash behind every per-point random choice of the scene layer (jitter, colour jitter, the
// glyph subsample): SplitMix64's finaliser (Steele, Lea & Flood 2014), a bijection of 64-bit
// words whose outputs pass BigCrush. A choice is then a pure function of (point index, seed):
// the same for any thread count, frame or view.
#pragma once

#include <cstdint>

namespace gt::scene {

constexpr std::uint64_t splitmix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace gt::scene
