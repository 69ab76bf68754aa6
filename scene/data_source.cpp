#include "scene/data_source.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "scene/field_reader.h"
#include "scene/hdf5_reader.h"
#include "scene/memory_source.h"
#include "scene/npy_reader.h"
#include "scene/quake_source.h"
#include "scene/raw_reader.h"
#include "scene/table_reader.h"
#include "scene/vtk_reader.h"
#include "scene/vtk_xml_reader.h"
#include "scene/xdmf_reader.h"

namespace gt::scene {
namespace {

std::string formatTime(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", t);
  return buf;
}

// A file reader's timesteps as a vector field: the glyphs need positions, so a grid's are
// spelled out here, once per timestep (12 bytes a point, as many as the vectors).
class FileSource final : public DataSource {
 public:
  FileSource(std::unique_ptr<FieldReader> reader, const DataSettings& settings)
      : reader_(std::move(reader)),
        times_(reader_->recordedTimes()),
        timeStart_(settings.timeStart),
        timeStep_(settings.timeStep) {}

  std::optional<std::size_t> timestepCount() const override { return reader_->timestepCount(); }
  std::vector<double> recordedTimes() const override { return times_; }

  VectorField timestep(std::int64_t k) const override {
    if (k < 0 || static_cast<std::size_t>(k) >= reader_->timestepCount())
      throw DataError("data: timestep " + std::to_string(k) + " does not exist; allowed: 0 to " +
                      std::to_string(reader_->timestepCount() - 1));
    FieldFrame frame = reader_->read(static_cast<std::size_t>(k));
    if (frame.components != 3)
      throw DataError(
          "data: the file holds a scalar volume (1 component); glyphs need vectors "
          "(components = 3)");
    VectorField out;
    const std::size_t n = frame.pointCount();
    out.vectors.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      out.vectors[i] =
          glm::vec3(frame.values[3 * i], frame.values[3 * i + 1], frame.values[3 * i + 2]);
    frame.values = {};  // release before the positions take their place
    if (frame.grid) {
      const GridGeometry& g = *frame.grid;
      out.positions.resize(n);
      for (std::size_t i = 0; i < n; ++i) {
        const glm::ivec3 ijk = g.index(i);
        out.positions[i] = glm::vec3(g.position(ijk.x, ijk.y, ijk.z));
      }
    } else {
      out.positions = std::move(frame.positions);
    }
    out.grid = frame.grid;
    out.scalars = std::move(frame.scalars);
    out.time = times_.empty() ? timeStart_ + static_cast<double>(k) * timeStep_
                              : times_[static_cast<std::size_t>(k)];
    return out;
  }

  VectorField sample(double /*time*/) const override {
    throw std::logic_error("a file source has only timesteps (resolveFrameTime picks one)");
  }

 private:
  std::unique_ptr<FieldReader> reader_;
  std::vector<double> times_;
  double timeStart_;
  double timeStep_;
};

// The frame of a source whose files record their times: `time` picks the timestep with the
// nearest recorded time (ties to the earlier), within half the neighbouring gap of either end.
FrameTime recordedFrameTime(const DataSettings& settings, const std::vector<double>& times) {
  const auto last = static_cast<std::int64_t>(times.size()) - 1;
  FrameTime frame;
  std::int64_t k = 0;
  if (settings.timestep) {
    k = *settings.timestep;
    if (k > last)
      throw DataError("data.timestep: " + std::to_string(k) +
                      " is past the last timestep; allowed: 0 to " + std::to_string(last));
  } else {
    const double t = settings.time;
    const double lo = times.size() > 1 ? times[0] - 0.5 * std::abs(times[1] - times[0]) : times[0];
    const double hi = times.size() > 1
                          ? times.back() + 0.5 * std::abs(times.back() - times[times.size() - 2])
                          : times.back();
    if (!(t >= std::min(lo, hi) && t <= std::max(lo, hi)) && times.size() > 1)
      throw DataError("data.time: " + formatTime(t) +
                      " is outside the series; the files record times " + formatTime(times[0]) +
                      " to " + formatTime(times.back()) + " (timesteps 0 to " +
                      std::to_string(last) + ")");
    for (std::int64_t i = 1; i <= last; ++i)
      if (std::abs(times[static_cast<std::size_t>(i)] - t) <
          std::abs(times[static_cast<std::size_t>(k)] - t))
        k = i;
  }
  frame.timestep = k;
  frame.time = times[static_cast<std::size_t>(k)];
  return frame;
}

}  // namespace

std::unique_ptr<FieldReader> makeFieldReader(const DataSettings& settings) {
  switch (settings.source) {
    case DataSourceKind::Raw:
      return openRawReader(settings.raw);
    case DataSourceKind::Npy:
      return openNpyReader(settings.npy);
    case DataSourceKind::Vtk:
      // The extension tells the XML formats from the legacy one.
      return isXmlVtkFile(settings.vtk.file.pattern) ? openVtkXmlReader(settings.vtk)
                                                     : openVtkReader(settings.vtk);
    case DataSourceKind::Table:
      return openTableReader(settings.table);
    case DataSourceKind::Memory:
      return openMemoryReader(settings.memory);
    case DataSourceKind::Hdf5:
      return openHdf5Reader(settings.hdf5);
    case DataSourceKind::Xdmf:
      return openXdmfReader(settings.xdmf);
    case DataSourceKind::Quake:
      break;
  }
  throw std::logic_error("makeFieldReader: not a file source");
}

std::unique_ptr<DataSource> makeDataSource(const DataSettings& settings) {
  if (settings.source == DataSourceKind::Quake)
    return std::make_unique<QuakeSource>(settings.quake, settings.timeStart, settings.timeStep);
  return std::make_unique<FileSource>(makeFieldReader(settings), settings);
}

std::int64_t nearestTimestep(double time, double timeStart, double timeStep) {
  return static_cast<std::int64_t>(std::ceil((time - timeStart) / timeStep - 0.5));
}

FrameTime resolveFrameTime(const DataSettings& settings, const DataSource& source) {
  const std::optional<std::size_t> count = source.timestepCount();
  FrameTime frame;
  if (!count) {
    frame.timestep = settings.timestep;
    frame.time = settings.timestep ? settings.timeStart +
                                         static_cast<double>(*settings.timestep) * settings.timeStep
                                   : settings.time;
    return frame;
  }
  const auto last = static_cast<std::int64_t>(*count) - 1;
  if (const std::vector<double> times = source.recordedTimes(); !times.empty())
    return recordedFrameTime(settings, times);
  const double lastTime = settings.timeStart + static_cast<double>(last) * settings.timeStep;
  std::int64_t k = 0;
  if (settings.timestep) {
    k = *settings.timestep;
    if (k > last)
      throw DataError("data.timestep: " + std::to_string(k) +
                      " is past the last timestep; "
                      "allowed: 0 to " +
                      std::to_string(last));
  } else {
    const double position = (settings.time - settings.timeStart) / settings.timeStep;
    // Half a step of slack at either end: a time that rounds to the first or last timestep.
    if (!(position >= -0.5 && position <= static_cast<double>(last) + 0.5))
      throw DataError("data.time: " + formatTime(settings.time) +
                      " is outside the series; allowed: " + formatTime(settings.timeStart) +
                      " to " + formatTime(lastTime) + " (time_start + k * time_step, k = 0 to " +
                      std::to_string(last) + ")");
    k = nearestTimestep(settings.time, settings.timeStart, settings.timeStep);
  }
  frame.timestep = k;
  frame.time = settings.timeStart + static_cast<double>(k) * settings.timeStep;
  return frame;
}

}  // namespace gt::scene
