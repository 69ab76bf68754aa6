// The temporal filters of thesis §1.2 and §5.2 (AccelerationF4D, DisplacementF4D): what a
// frame needs from the timesteps around it.
//
// Time runs on the axis t(k) = time_start + k * time_step. The data (velocity, for seismic
// output) is read a timestep at a time and a few recent timesteps are kept, so stepping through
// a series reads each timestep once.
//
// | filter       | at the frame's time t                                   | error            |
// |--------------|---------------------------------------------------------|------------------|
// | acceleration | (v(t+Δ) − v(t−Δ)) / 2Δ, central; one-sided first-order | O(Δ²) inside,    |
// |              | (v(t) − v(t∓Δ)) / Δ at a file series' first/last step  | O(Δ) at the ends |
// | displacement | ∫ v from time_start to t, trapezoid rule on the steps,  | O(Δ²)            |
// |              | plus a last partial step when t falls between two       |                  |
//
// Δ is data.time_step. The displacement is accumulated from timestep 0 and cached: the next
// frame of a forward sequence costs one step, not k; a frame before the cached one starts over.
// A non-finite vector makes that point's displacement non-finite from then on: it is skipped
// (and counted) like any other bad sample, rather than silently restarted.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include <glm/vec3.hpp>

#include "scene/data_source.h"
#include "scene/vector_field.h"

namespace gt::scene {

class TimeSeries {
 public:
  // `source` must outlive the series.
  TimeSeries(const DataSource& source, const DataSettings& settings);

  // The data at the frame's time: timestep k for files, the exact time for the analytic source.
  std::shared_ptr<const VectorField> data(const FrameTime& frame);
  // The data `back` timesteps (of time_step) before the frame; before a file series' first
  // timestep, the first timestep (history then sees no change).
  std::shared_ptr<const VectorField> before(const FrameTime& frame, int back);

  std::vector<glm::vec3> acceleration(const FrameTime& frame);
  std::vector<glm::vec3> displacement(const FrameTime& frame);

  // How many timesteps have been read so far (tests check the cache with it).
  std::size_t reads() const { return reads_; }

 private:
  // The data at step position u = (t − time_start) / time_step: a timestep when u is whole.
  std::shared_ptr<const VectorField> at(double stepPosition);
  std::shared_ptr<const VectorField> step(std::int64_t k);
  double stepPosition(const FrameTime& frame) const;

  const DataSource& source_;
  double timeStart_;
  double timeStep_;
  std::optional<std::size_t> count_;

  // The few most recent timesteps: a frame's history (k−2, k−1), itself and k+1.
  static constexpr std::size_t kKeptTimesteps = 4;
  std::map<std::int64_t, std::shared_ptr<const VectorField>> kept_;
  std::vector<std::int64_t> keptOrder_;  // least recently used first
  std::size_t reads_ = 0;

  // Displacement at timestep cachedStep_ (the trapezoid sum up to it).
  std::int64_t cachedStep_ = -1;
  std::vector<glm::dvec3> cachedDisplacement_;
};

}  // namespace gt::scene
