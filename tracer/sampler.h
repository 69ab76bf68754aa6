// Low-discrepancy samples that are a pure function of (pixel, sample index, dimension, seed).
//
// Each "dimension" here is a 2-D pair of sample dimensions (pixel filter, AO direction, light).
// Points come from the first two Sobol' dimensions (0,2)-sequence, Owen-scrambled with the hash
// of Burley, "Practical Hash-based Owen Scrambling" (JCGT 2020), and the sample index itself is
// Owen-shuffled per (pixel, dimension, seed) so that dimensions are decorrelated from each
// other and pixels from their neighbours. Nothing depends on the thread that asks, which is
// what makes images bit-identical for any thread count or tile size.
#pragma once

#include <cstdint>

#include <glm/vec2.hpp>

namespace gt::tracer {

// The 2-D dimensions that the integrator draws; each gets its own scramble.
enum class SampleDimension : std::uint32_t {
  PixelFilter = 0,
  AmbientOcclusion = 1,
  Light = 2,
  // Adaptive AO's pilot rays: a scramble of their own, so they are independent of the AO rays
  // that make the estimate (tracer/integrator.h says why that keeps it unbiased).
  AmbientOcclusionPilot = 3,
};

enum class SamplerKind {
  Sobol,        // Owen-scrambled Sobol' (the renderer's sampler)
  Independent,  // hashed uniform random numbers, for comparison in tests
};

// The samples of one (pixel, dimension) pair: the hashing that keys them is done once, so
// drawing many points (AO directions) costs only the scrambles.
class SampleSequence {
 public:
  glm::vec2 at(std::uint32_t index) const;

 private:
  friend class Sampler;
  std::uint64_t key_ = 0;
  std::uint32_t shuffleSeed_ = 0, seedX_ = 0, seedY_ = 0;
  SamplerKind kind_ = SamplerKind::Sobol;
};

class Sampler {
 public:
  Sampler(std::uint64_t seed, SamplerKind kind = SamplerKind::Sobol) : seed_(seed), kind_(kind) {}

  // A point in [0, 1)². `pixel` is a linear pixel index (y · width + x); `index` counts the
  // samples of that pixel in that dimension.
  glm::vec2 get2D(std::uint64_t pixel, std::uint32_t index, SampleDimension dimension) const {
    return sequence(pixel, dimension).at(index);
  }

  SampleSequence sequence(std::uint64_t pixel, SampleDimension dimension) const;
  std::uint64_t seed() const { return seed_; }

 private:
  std::uint64_t seed_;
  SamplerKind kind_;
};

// Exposed for tests.
std::uint32_t reverseBits(std::uint32_t x);
std::uint32_t sobolDimension0(std::uint32_t index);
std::uint32_t sobolDimension1(std::uint32_t index);
std::uint32_t owenScramble(std::uint32_t x, std::uint32_t seed);
std::uint64_t hashCombine(std::uint64_t a, std::uint64_t b);

}  // namespace gt::tracer
