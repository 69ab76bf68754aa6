#include "tracer/sampler.h"

namespace gt::tracer {
namespace {

// 2^-32: maps a 32-bit integer to [0, 1) exactly representable in float after rounding down.
constexpr float kToUnit = 0x1p-32f;
constexpr float kOneMinusEpsilon = 0x1.fffffep-1f;

// SplitMix64's finaliser (Steele et al. 2014): a full-avalanche 64-bit mix.
std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

float toUnit(std::uint32_t x) {
  const float f = static_cast<float>(x) * kToUnit;
  return f < kOneMinusEpsilon ? f : kOneMinusEpsilon;
}

}  // namespace

std::uint64_t hashCombine(std::uint64_t a, std::uint64_t b) {
  return mix64(a ^ (mix64(b) + 0x9e3779b97f4a7c15ULL + (a << 6) + (a >> 2)));
}

std::uint32_t reverseBits(std::uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
  return (x >> 16) | (x << 16);
}

// Sobol' dimension 0 is the van der Corput sequence in base 2.
std::uint32_t sobolDimension0(std::uint32_t index) {
  return reverseBits(index);
}

// Sobol' dimension 1: generator matrix with direction numbers v_k = v_{k-1} ^ (v_{k-1} >> 1)
// (primitive polynomial x + 1), the Pascal matrix mod 2. Applied a byte at a time through
// tables of the XOR of the matrix columns each byte value selects: four lookups per point
// instead of a 32-step loop (the sampler is on the path of every ray).
namespace {
struct SobolDimension1Tables {
  std::uint32_t table[4][256];
  SobolDimension1Tables() {
    std::uint32_t columns[32];
    std::uint32_t v = 1u << 31;
    for (auto& c : columns) {
      c = v;
      v ^= v >> 1;
    }
    for (int byte = 0; byte < 4; ++byte) {
      for (int value = 0; value < 256; ++value) {
        std::uint32_t x = 0;
        for (int bit = 0; bit < 8; ++bit) {
          if (value & (1 << bit)) x ^= columns[8 * byte + bit];
        }
        table[byte][value] = x;
      }
    }
  }
};
const SobolDimension1Tables kSobol1;
}  // namespace

std::uint32_t sobolDimension1(std::uint32_t index) {
  return kSobol1.table[0][index & 0xffu] ^ kSobol1.table[1][(index >> 8) & 0xffu] ^
         kSobol1.table[2][(index >> 16) & 0xffu] ^ kSobol1.table[3][index >> 24];
}

// Nested uniform (Owen) scrambling: a hash that only lets each bit depend on the bits above it
// (Laine-Karras form on reversed bits), with Burley's improved constants.
std::uint32_t owenScramble(std::uint32_t x, std::uint32_t seed) {
  x = reverseBits(x);
  x ^= x * 0x3d20adeau;
  x += seed;
  x *= (seed >> 16) | 1u;
  x ^= x * 0x05526c56u;
  x ^= x * 0x53a22864u;
  return reverseBits(x);
}

SampleSequence Sampler::sequence(std::uint64_t pixel, SampleDimension dimension) const {
  SampleSequence seq;
  seq.kind_ = kind_;
  seq.key_ = hashCombine(hashCombine(seed_, pixel), static_cast<std::uint64_t>(dimension));
  const std::uint64_t seeds = mix64(seq.key_);
  seq.shuffleSeed_ = static_cast<std::uint32_t>(seeds);
  seq.seedX_ = static_cast<std::uint32_t>(seeds >> 32);
  seq.seedY_ = static_cast<std::uint32_t>(mix64(seeds));
  return seq;
}

glm::vec2 SampleSequence::at(std::uint32_t index) const {
  if (kind_ == SamplerKind::Independent) {
    const std::uint64_t h = hashCombine(key_, index);
    return {toUnit(static_cast<std::uint32_t>(h)), toUnit(static_cast<std::uint32_t>(h >> 32))};
  }
  const std::uint32_t shuffled = owenScramble(index, shuffleSeed_);
  return {toUnit(owenScramble(sobolDimension0(shuffled), seedX_)),
          toUnit(owenScramble(sobolDimension1(shuffled), seedY_))};
}

}  // namespace gt::tracer
