// The data-source factory: one place that maps [data] source = "..." to a reader, and the
// frame selection that turns [data] time / timestep into a timestep of the source.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include "scene/scene.h"
#include "scene/vector_field.h"

namespace gt::scene {

std::unique_ptr<DataSource> makeDataSource(const DataSettings& settings);

// Which instant a frame shows. File sources always land on a timestep: `time` picks the
// nearest one (ties to the earlier), on the times the files record where they record them
// (DataSource::recordedTimes), else on the clock time_start + k * time_step. The analytic quake
// takes `time` as it stands, or time_start + timestep * time_step when a timestep is given.
struct FrameTime {
  std::optional<std::int64_t> timestep;  // set for file sources and whenever one was asked for
  double time = 0.0;
};

// The timestep nearest `time` on the clock time_start + k · time_step (ties to the earlier),
// unbounded: callers clamp or reject.
std::int64_t nearestTimestep(double time, double timeStart, double timeStep);

// Throws DataError (scene/field_reader.h) for a timestep or time outside a file series.
FrameTime resolveFrameTime(const DataSettings& settings, const DataSource& source);

}  // namespace gt::scene
