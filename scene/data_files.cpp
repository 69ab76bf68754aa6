#include "scene/data_files.h"

#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include "scene/data_source.h"
#include "scene/field_reader.h"
#include "scene/file_series.h"
#include "scene/vtk_xml_reader.h"

namespace gt::scene {
namespace fs = std::filesystem;
namespace {

// The series a file source's timesteps are spread over: one per raw component file, else one.
std::vector<FileSeriesSettings> seriesOf(const DataSettings& d) {
  switch (d.source) {
    case DataSourceKind::Raw:
      return d.raw.files;
    case DataSourceKind::Npy:
      return {d.npy.file};
    case DataSourceKind::Vtk:
      return {d.vtk.file};
    case DataSourceKind::Table:
      return {d.table.file};
    case DataSourceKind::Hdf5:
      return {d.hdf5.file};
    case DataSourceKind::Xdmf:
      return {d.xdmf.file};  // the .xmf files; not the .h5 files they name
    case DataSourceKind::Quake:
    case DataSourceKind::Memory:
      break;
  }
  return {};
}

// The timesteps the filter chain (scene/filter_chain.cpp, scene/time_series.cpp) reads for the
// frame at timestep k of a `count`-timestep series, clamped to it as TimeSeries::step clamps.
std::set<std::int64_t> timestepsRead(const Scene& s, std::int64_t k, std::int64_t count) {
  const auto clamped = [count](std::int64_t t) {
    return std::clamp<std::int64_t>(t, 0, count - 1);
  };
  std::set<std::int64_t> steps{clamped(k)};
  if (s.glyphs.autoRange == AutoRange::Series) {
    // prepare() ranges over every timestep of the series.
    for (std::int64_t t = 0; t < count; ++t) steps.insert(t);
    return steps;
  }
  if (s.filters.orientation == OrientationSource::Acceleration) {
    steps.insert(clamped(k - 1));
    steps.insert(clamped(k + 1));
  }
  if (s.filters.orientation == OrientationSource::Displacement || s.filters.displace > 0.0) {
    // The trapezoid sum runs from timestep 0 up to the frame.
    for (std::int64_t t = 0; t <= clamped(k); ++t) steps.insert(t);
  }
  if (s.glyphs.scale == ScaleMapping::LinearHistory) {
    steps.insert(clamped(k - 2));
    steps.insert(clamped(k - 1));
  }
  if (s.glyphs.scale == ScaleMapping::OrientationDifference) steps.insert(clamped(k - 1));
  return steps;
}

// Appends the files holding `steps` of a file source with `count` timesteps in all. The readers
// require every file of a series to hold the same number of timesteps, so timestep t lies in
// file t / (count / files).
void addFilesOf(const DataSettings& d, std::size_t count, const std::set<std::int64_t>& steps,
                std::vector<fs::path>& out) {
  if (d.source == DataSourceKind::Vtk && isPvdFile(d.vtk.file.pattern)) {
    // A .pvd names one file per timestep; the collection itself decides their order.
    const std::vector<PvdEntry> entries = readPvd(d.vtk.file.pattern);
    out.push_back(d.vtk.file.pattern);
    for (const std::int64_t t : steps) out.push_back(entries.at(static_cast<std::size_t>(t)).file);
    return;
  }
  for (const FileSeriesSettings& settings : seriesOf(d)) {
    const FileSeries series(settings);
    const std::size_t perFile = std::max<std::size_t>(count / series.count(), 1);
    for (const std::int64_t t : steps)
      out.push_back(series.path(static_cast<std::size_t>(t) / perFile));
  }
}

}  // namespace

std::vector<fs::path> dataFilesOf(const Scene& resolved) {
  std::vector<fs::path> files;
  const DataSettings& data = resolved.data;
  // The frame's instant as the render picks it (the resolved scene names its timestep; a scene
  // not yet resolved has it picked from data.time here the same way). Arrays in memory are no
  // file; an image of them may outlive them (the Python module's Image drops them), and then
  // its resolved scene's timestep gives the instant.
  FrameTime frame;
  if (data.source == DataSourceKind::Memory && !data.memory.field) {
    frame.timestep = data.timestep.value_or(0);
    frame.time = data.timeStart + static_cast<double>(*frame.timestep) * data.timeStep;
  } else {
    const std::unique_ptr<DataSource> source = makeDataSource(data);
    frame = resolveFrameTime(data, *source);
    if (const std::optional<std::size_t> count = source->timestepCount(); count && frame.timestep) {
      addFilesOf(data, *count,
                 timestepsRead(resolved, *frame.timestep, static_cast<std::int64_t>(*count)),
                 files);
    }
  }

  for (const PlaneSettings& plane : resolved.context.planes) {
    if (plane.kind == PlaneKind::Map) {
      files.push_back(plane.image);
    } else if (plane.kind == PlaneKind::Fault) {
      // The fault's own series at the timestep nearest the frame's time, held at its ends
      // (frame/context.cpp).
      const std::unique_ptr<FieldReader> reader = makeFieldReader(plane.data);
      const auto count = static_cast<std::int64_t>(reader->timestepCount());
      const std::int64_t k = std::clamp<std::int64_t>(
          nearestTimestep(frame.time, plane.data.timeStart, plane.data.timeStep), 0, count - 1);
      addFilesOf(plane.data, reader->timestepCount(), {k}, files);
    }
  }

  std::vector<fs::path> unique;
  std::set<fs::path> seen;
  for (const fs::path& f : files) {
    const fs::path absolute = fs::absolute(f).lexically_normal();
    if (seen.insert(absolute).second) unique.push_back(absolute);
  }
  return unique;
}

}  // namespace gt::scene
