#include "scene/field_stats.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

namespace gt::scene {

void forEachPointChunk(std::size_t n,
                       const std::function<void(std::size_t, std::size_t, std::size_t)>& body) {
  const std::size_t chunks = (n + kPointChunk - 1) / kPointChunk;
  if (chunks == 1) {
    body(0, 0, n);
    return;
  }
  // One chunk per task (grain 1, no auto-partitioning): the split never depends on the threads.
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, chunks, 1),
      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t c = r.begin(); c != r.end(); ++c)
          body(c, c * kPointChunk, std::min(n, (c + 1) * kPointChunk));
      },
      tbb::simple_partitioner());
}

namespace {

// A float's bits as an unsigned key whose order is the numbers' order (−0 just below +0; the
// callers keep no NaN): flip every bit of a negative, the sign bit of a positive.
std::uint32_t orderKey(float f) {
  const auto b = std::bit_cast<std::uint32_t>(f);
  return (b & 0x80000000u) != 0 ? ~b : (b | 0x80000000u);
}
float fromOrderKey(std::uint32_t k) {
  return std::bit_cast<float>((k & 0x80000000u) != 0 ? (k & 0x7fffffffu) : ~k);
}

constexpr int kDigitBits = 16;
constexpr std::size_t kDigits = std::size_t{1} << kDigitBits;
constexpr std::uint32_t kLowMask = kDigits - 1;
// Below this many points one serial nth_element on the keys beats zeroing the histograms.
constexpr std::size_t kSerialSelect = std::size_t{1} << 15;

// The value of rank ⌊q·(count − 1)⌋ among the values keep(i, value) yields for i in [0, n).
// Large inputs: a histogram of the keys' high 16 bits finds the bucket holding that rank, a
// second one of the low 16 bits within it the key itself. Histograms are integer counts summed
// over threads, so the answer is exact and does not depend on the thread count.
template <class Keep>
std::optional<float> selectQuantile(std::size_t n, double q, const Keep& keep) {
  const auto rankOf = [q](std::size_t count) {
    return static_cast<std::size_t>(std::floor(q * static_cast<double>(count - 1)));
  };
  if (n < kSerialSelect) {
    std::vector<std::uint32_t> keys;
    keys.reserve(n);
    float v = 0.0f;
    for (std::size_t i = 0; i < n; ++i)
      if (keep(i, v)) keys.push_back(orderKey(v));
    if (keys.empty()) return std::nullopt;
    const auto k = static_cast<std::ptrdiff_t>(rankOf(keys.size()));
    std::nth_element(keys.begin(), keys.begin() + k, keys.end());
    return fromOrderKey(keys[static_cast<std::size_t>(k)]);
  }
  using Histogram = std::vector<std::uint64_t>;
  // The histogram of digit(key) over the kept keys for which inBucket(key) holds.
  const auto histogram = [&](const auto& inBucket, const auto& digit) {
    tbb::enumerable_thread_specific<Histogram> local([] { return Histogram(kDigits, 0); });
    forEachPointChunk(n, [&](std::size_t, std::size_t begin, std::size_t end) {
      Histogram& h = local.local();
      float v = 0.0f;
      for (std::size_t i = begin; i < end; ++i) {
        if (!keep(i, v)) continue;
        const std::uint32_t key = orderKey(v);
        if (inBucket(key)) ++h[digit(key)];
      }
    });
    Histogram total(kDigits, 0);
    for (const Histogram& h : local)
      for (std::size_t d = 0; d < kDigits; ++d) total[d] += h[d];
    return total;
  };
  // The digit holding rank `rank` of the histogram, and the rank left within it.
  const auto find = [](const Histogram& h, std::size_t rank) {
    std::size_t d = 0;
    while (rank >= h[d]) rank -= h[d++];
    return std::pair{static_cast<std::uint32_t>(d), rank};
  };
  const Histogram high = histogram([](std::uint32_t) { return true; },
                                   [](std::uint32_t key) { return key >> kDigitBits; });
  std::size_t count = 0;
  for (const std::uint64_t c : high) count += c;
  if (count == 0) return std::nullopt;
  const auto [highDigit, rest] = find(high, rankOf(count));
  // A plain copy: clang 14 cannot capture a structured binding (C++20's P1091).
  const std::uint32_t bucket = highDigit;
  const Histogram low =
      histogram([bucket](std::uint32_t key) { return key >> kDigitBits == bucket; },
                [](std::uint32_t key) { return key & kLowMask; });
  const std::uint32_t digit = find(low, rest).first;
  return fromOrderKey(bucket << kDigitBits | digit);
}

// What computeStats gathers per chunk, combined in chunk order.
struct ChunkStats {
  std::size_t nonFinite = 0;
  std::size_t zero = 0;
  float lo = std::numeric_limits<float>::infinity();
  float hi = 0.0f;
  glm::vec3 lower{std::numeric_limits<float>::infinity()};
  glm::vec3 upper{-std::numeric_limits<float>::infinity()};
};

}  // namespace

FieldStats computeStats(const VectorField& field) {
  FieldStats s;
  const std::size_t n = field.vectors.size();
  s.count = n;
  std::vector<ChunkStats> chunks((n + kPointChunk - 1) / kPointChunk);
  forEachPointChunk(n, [&](std::size_t c, std::size_t begin, std::size_t end) {
    ChunkStats t;
    for (std::size_t i = begin; i < end; ++i) {
      const glm::vec3& v = field.vectors[i];
      const glm::vec3& p = field.positions[i];
      if (!finite3(v) || !finite3(p)) {
        ++t.nonFinite;
        continue;
      }
      t.lower = glm::min(t.lower, p);
      t.upper = glm::max(t.upper, p);
      const float m = static_cast<float>(magnitudeOf(v));
      if (m == 0.0f) {
        ++t.zero;
        continue;
      }
      t.lo = std::min(t.lo, m);
      t.hi = std::max(t.hi, m);
    }
    chunks[c] = t;
  });
  // In chunk order, with the serial loop's min and max: where −0 and +0 tie, the first wins.
  ChunkStats all;
  for (const ChunkStats& t : chunks) {
    all.nonFinite += t.nonFinite;
    all.zero += t.zero;
    all.lo = std::min(all.lo, t.lo);
    all.hi = std::max(all.hi, t.hi);
    all.lower = glm::min(all.lower, t.lower);
    all.upper = glm::max(all.upper, t.upper);
  }
  s.nonFinite = all.nonFinite;
  s.zero = all.zero;
  if (all.hi > 0.0f) {
    s.minMagnitude = all.lo;
    s.maxMagnitude = all.hi;
    s.robustMaxMagnitude =
        *selectQuantile(n, kRobustMagnitudeQuantile, [&](std::size_t i, float& m) {
          const glm::vec3& v = field.vectors[i];
          if (!finite3(v) || !finite3(field.positions[i])) return false;
          m = static_cast<float>(magnitudeOf(v));
          return m != 0.0f;
        });
  }
  if (all.lower.x <= all.upper.x) {
    s.lower = all.lower;
    s.upper = all.upper;
  }
  return s;
}

std::optional<float> quantileOf(const std::vector<float>& values, double q, bool absolute) {
  return selectQuantile(values.size(), q, [&](std::size_t i, float& out) {
    const float v = values[i];
    if (!std::isfinite(v) || (absolute && v == 0.0f)) return false;
    out = absolute ? std::abs(v) : v;
    return true;
  });
}

namespace {

bool isBuiltInQuantity(const std::string& name) {
  return name == "magnitude" || name == "x" || name == "y" || name == "z" || name == "divergence" ||
         name == "curl" || name == "gradient";
}

}  // namespace

void QuantityRanges::merge(const QuantityRanges& other) {
  scaleMax = std::max(scaleMax, other.scaleMax);
  color = {std::min(color.x, other.color.x), std::max(color.y, other.color.y)};
}

QuantityRanges rangesOf(const Scene& scene, const FilteredField& frame) {
  constexpr double kHigh = kRobustMagnitudeQuantile;
  constexpr double kLow = 1.0 - kRobustMagnitudeQuantile;
  QuantityRanges r;
  const std::optional<float> scaleTop = quantileOf(frame.scaleInput, kHigh, /*absolute=*/true);
  r.scaleMax = scaleTop.value_or(1.0);
  const std::string& by = scene.glyphs.colorBy;
  if (!isBuiltInQuantity(by)) {
    const auto lo = quantileOf(frame.colorValue, kLow, false);
    const auto hi = quantileOf(frame.colorValue, kHigh, false);
    r.color = lo && hi && *lo < *hi ? glm::dvec2(*lo, *hi)
                                    : glm::dvec2(lo.value_or(0.0), lo.value_or(0.0) + 1.0);
  } else {
    // color_by and scale_by are often the same quantity (the magnitude, twice): one pass to see
    // so is cheaper than two more to find the same quantile.
    const bool same =
        frame.colorValue.size() == frame.scaleInput.size() &&
        (frame.scaleInput.empty() || std::memcmp(frame.colorValue.data(), frame.scaleInput.data(),
                                                 frame.scaleInput.size() * sizeof(float)) == 0);
    const double top = (same ? scaleTop : quantileOf(frame.colorValue, kHigh, true)).value_or(1.0);
    r.color = isSignedQuantity(by) ? glm::dvec2(-top, top) : glm::dvec2(0.0, top);
  }
  return r;
}

FilteredField magnitudesOf(const VectorField& field) {
  FilteredField f;
  f.field = field;
  f.scaleInput.resize(field.vectors.size());
  forEachPointChunk(field.vectors.size(), [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i)
      f.scaleInput[i] = static_cast<float>(magnitudeOf(field.vectors[i]));
  });
  f.colorValue = f.scaleInput;
  return f;
}

}  // namespace gt::scene
