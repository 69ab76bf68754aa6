#include "geometry/lattice.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace gt::geometry {
namespace {

constexpr int kAxisCount = 3;

// "a minimum of two sampling points per dimension that would construct a bounding box" (§3.1).
constexpr double kMinSamples = 2.0;

// Every vertex and grid index must be addressable by Embree's RTC_FORMAT_UINT index buffer.
constexpr std::uint64_t kMaxIndexable =
    std::uint64_t{std::numeric_limits<std::uint32_t>::max()} + 1;

// The two axes across a line along axis a, slower-varying last: the loop order of the output.
constexpr std::array<std::array<std::size_t, 2>, kAxisCount> kCrossAxes{{{1, 2}, {0, 2}, {0, 1}}};

const char* axisName(int axis) {
  constexpr std::array<const char*, kAxisCount> kNames{"x", "y", "z"};
  return kNames[static_cast<std::size_t>(axis)];
}

bool isFinite(const glm::vec3& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

// Appends one grid line, split into polylines at non-finite positions.
class LineWriter {
 public:
  explicit LineWriter(LatticeLines& out) : out_(out) {}

  void add(std::span<const glm::vec3> positions, std::uint64_t gridIndex, int axis) {
    const glm::vec3& p = positions[static_cast<std::size_t>(gridIndex)];
    if (!isFinite(p)) {
      close();
      return;
    }
    if (runLength_ == 0) {
      runAxis_ = axis;
      runFirst_ = static_cast<std::uint32_t>(out_.vertices.size());
    } else {
      out_.segmentStarts.push_back(static_cast<std::uint32_t>(out_.vertices.size() - 1));
    }
    out_.vertices.push_back(p);
    out_.gridIndex.push_back(static_cast<std::uint32_t>(gridIndex));
    ++runLength_;
  }

  // Ends the current run; a lone vertex has no segment to carry, so it is withdrawn.
  void close() {
    if (runLength_ == 1) {
      out_.vertices.pop_back();
      out_.gridIndex.pop_back();
    } else if (runLength_ > 1) {
      out_.polylines.push_back({runFirst_, runLength_, runAxis_});
    }
    runLength_ = 0;
  }

 private:
  LatticeLines& out_;
  std::uint32_t runFirst_ = 0;
  std::uint32_t runLength_ = 0;
  int runAxis_ = 0;
};

}  // namespace

int latticeSamples(int dim, int maxDim, double density) {
  if (dim < 1 || maxDim < dim) {
    throw std::invalid_argument("lattice: need 1 <= dim <= maxDim, got dim " + std::to_string(dim) +
                                ", maxDim " + std::to_string(maxDim));
  }
  if (!std::isfinite(density) || density <= 0.0) {
    throw std::invalid_argument("lattice: density must be finite and > 0, got " +
                                std::to_string(density));
  }
  // In double so that a huge density saturates (to Inf at worst) instead of overflowing an int.
  const double proportional =
      std::floor(density * static_cast<double>(dim) / static_cast<double>(maxDim));
  const double samples = std::min(std::max(proportional, kMinSamples), static_cast<double>(dim));
  return static_cast<int>(samples);
}

std::vector<int> latticeSampleIndices(int dim, int samples) {
  if (samples < 1 || samples > dim) {
    throw std::invalid_argument("lattice: need 1 <= samples <= dim, got samples " +
                                std::to_string(samples) + ", dim " + std::to_string(dim));
  }
  if (samples == 1) return {0};
  // round(k * span / steps) with halves up, split into quotient and remainder so that
  // k * span (< 2^62) is the largest intermediate.
  const std::int64_t span = dim - 1;
  const std::int64_t steps = samples - 1;
  std::vector<int> indices;
  indices.reserve(static_cast<std::size_t>(samples));
  for (std::int64_t k = 0; k < samples; ++k) {
    const std::int64_t scaled = k * span;
    const std::int64_t quotient = scaled / steps;
    const std::int64_t remainder = scaled % steps;
    indices.push_back(static_cast<int>(quotient + (2 * remainder >= steps ? 1 : 0)));
  }
  return indices;
}

LatticeLines buildLattice(glm::ivec3 dims, std::span<const glm::vec3> positions,
                          const LatticeOptions& options) {
  std::uint64_t pointCount = 1;
  for (int a = 0; a < kAxisCount; ++a) {
    if (dims[a] < 1) {
      throw std::invalid_argument(std::string("lattice: dims.") + axisName(a) +
                                  " must be >= 1, got " + std::to_string(dims[a]));
    }
    pointCount *= static_cast<std::uint64_t>(dims[a]);
  }
  if (positions.size() != pointCount) {
    throw std::invalid_argument("lattice: " + std::to_string(positions.size()) +
                                " positions for a grid of " + std::to_string(pointCount) +
                                " points");
  }
  if (pointCount > kMaxIndexable) {
    throw std::length_error("lattice: grid of " + std::to_string(pointCount) +
                            " points exceeds 32-bit grid indices");
  }
  if (options.verticalAxis < 0 || options.verticalAxis >= kAxisCount) {
    throw std::invalid_argument("lattice: verticalAxis must be 0, 1 or 2, got " +
                                std::to_string(options.verticalAxis));
  }

  std::array<bool, kAxisCount> drawn{};
  switch (options.kind) {
    case LatticeKind::Full:
      drawn = {true, true, true};
      break;
    case LatticeKind::Kelp:
      drawn[static_cast<std::size_t>(options.verticalAxis)] = true;
      break;
    default:
      throw std::invalid_argument("lattice: unknown kind");
  }

  const int maxDim = std::max({dims.x, dims.y, dims.z});
  std::array<std::vector<int>, kAxisCount> sampled;
  for (int a = 0; a < kAxisCount; ++a) {
    sampled[static_cast<std::size_t>(a)] =
        latticeSampleIndices(dims[a], latticeSamples(dims[a], maxDim, options.density));
  }
  const std::array<std::uint64_t, kAxisCount> stride{
      1, static_cast<std::uint64_t>(dims.x),
      static_cast<std::uint64_t>(dims.x) * static_cast<std::uint64_t>(dims.y)};

  // An axis of one grid point has nothing to connect along it.
  const auto hasLines = [&](int a) { return drawn[static_cast<std::size_t>(a)] && dims[a] >= 2; };

  std::uint64_t vertexBound = 0;
  std::uint64_t segmentBound = 0;
  for (int a = 0; a < kAxisCount; ++a) {
    if (!hasLines(a)) continue;
    const auto [b, c] = kCrossAxes[static_cast<std::size_t>(a)];
    const std::uint64_t lines = sampled[b].size() * sampled[c].size();
    vertexBound += lines * static_cast<std::uint64_t>(dims[a]);
    segmentBound += lines * static_cast<std::uint64_t>(dims[a] - 1);
  }
  if (vertexBound > kMaxIndexable) {
    throw std::length_error("lattice: " + std::to_string(vertexBound) +
                            " vertices exceed a 32-bit index buffer; lower the density");
  }

  LatticeLines out;
  out.vertices.reserve(static_cast<std::size_t>(vertexBound));
  out.gridIndex.reserve(static_cast<std::size_t>(vertexBound));
  out.segmentStarts.reserve(static_cast<std::size_t>(segmentBound));
  LineWriter writer(out);
  for (int a = 0; a < kAxisCount; ++a) {
    if (!hasLines(a)) continue;
    const auto [b, c] = kCrossAxes[static_cast<std::size_t>(a)];
    for (const int ic : sampled[c]) {
      for (const int ib : sampled[b]) {
        const std::uint64_t base =
            static_cast<std::uint64_t>(ib) * stride[b] + static_cast<std::uint64_t>(ic) * stride[c];
        for (std::uint64_t t = 0; t < static_cast<std::uint64_t>(dims[a]); ++t) {
          writer.add(positions, base + t * stride[static_cast<std::size_t>(a)], a);
        }
        writer.close();
      }
    }
  }
  return out;
}

}  // namespace gt::geometry
