// HDF5 datasets (scene/hdf5_reader.h). Opening checks every file of the series (the shapes of
// every dataset named, a Gadget snapshot's Header/Time); read(k) opens the file of timestep k
// and reads that timestep's block of each dataset, nothing else.
#include "scene/hdf5_reader.h"

#include <climits>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "scene/file_series.h"
#include "scene/hdf5_file.h"

namespace gt::scene {
namespace {

constexpr std::uint64_t kVectorAxis = 3;
constexpr std::size_t kGridAxes = 3;

// One checked file of the series.
struct Hdf5File {
  std::uint64_t steps = 1;            // nt, or 1 without a time axis
  bool vectorsHaveTime = false;       // the vectors (or components) have the nt axis
  std::vector<std::uint64_t> extent;  // one timestep of one component: (N) or (nz, ny, nx)
  bool positionsHaveTime = false;
  std::vector<bool> scalarHasTime;
  double time = 0.0;  // gadget: Header/Time
};

class Hdf5Reader final : public FieldReader {
 public:
  explicit Hdf5Reader(const Hdf5Settings& settings);
  std::size_t timestepCount() const override { return count_; }
  FieldFrame read(std::size_t timestep) const override;
  std::vector<double> recordedTimes() const override { return times_; }

 private:
  Hdf5File check(const std::filesystem::path& path) const;
  std::string resolve(const std::string& path) const {
    return path.empty() || path.front() == '/' ? path : base_ + "/" + path;
  }
  glm::dvec3 geometry(const h5::File& f, const std::string& attribute, glm::dvec3 value) const;

  Hdf5Settings settings_;
  FileSeries series_;
  std::string base_;  // gadget: "/PartTypeN"
  bool points_ = false;
  std::vector<Hdf5File> files_;
  std::uint64_t perFile_ = 1;
  std::size_t count_ = 0;
  std::vector<double> times_;
};

std::vector<std::uint64_t> withoutTime(const std::vector<std::uint64_t>& shape, bool time) {
  return time ? std::vector<std::uint64_t>(shape.begin() + 1, shape.end()) : shape;
}

Hdf5Reader::Hdf5Reader(const Hdf5Settings& settings) : settings_(settings), series_(settings.file) {
  if (settings_.preset == Hdf5Preset::Gadget) {
    base_ = "/PartType" + std::to_string(settings_.particles);
    if (settings_.positions.empty()) settings_.positions = "Coordinates";
    if (settings_.vectors.empty() && settings_.components.empty()) settings_.vectors = "Velocities";
  }
  if (settings_.vectors.empty() == settings_.components.empty())
    throw DataError(series_.name() +
                    (settings_.vectors.empty()
                         ? ": no vectors named; allowed: vectors = \"/dataset\" or components = "
                           "[\"/x\", \"/y\", \"/z\"]"
                         : ": both vectors and components are given; allowed: one of them"));
  if (!settings_.components.empty() && settings_.components.size() != kVectorAxis)
    throw DataError(series_.name() + ": components names " +
                    std::to_string(settings_.components.size()) +
                    " datasets; allowed: three, [x, y, z]");
  settings_.vectors = resolve(settings_.vectors);
  for (std::string& c : settings_.components) c = resolve(c);
  settings_.positions = resolve(settings_.positions);
  for (ScalarSource& s : settings_.scalars) s.path = resolve(s.path);
  points_ = !settings_.positions.empty();

  for (std::size_t k = 0; k < series_.count(); ++k) {
    Hdf5File file = check(series_.path(k));
    if (!files_.empty()) {
      const Hdf5File& first = files_.front();
      if (file.steps != first.steps)
        throw DataError(series_.path(k).string() + ": " + std::to_string(file.steps) +
                        " timesteps, but " + series_.path(0).string() + " has " +
                        std::to_string(first.steps) +
                        "; every file of the series must hold as many");
      if (!points_ && file.extent != first.extent)
        throw DataError(series_.path(k).string() + ": grid " + h5::shapeText(file.extent) +
                        ", but " + series_.path(0).string() + " has " +
                        h5::shapeText(first.extent) +
                        "; every file of the series must have the same grid");
    }
    files_.push_back(std::move(file));
  }
  perFile_ = files_.front().steps;
  if (perFile_ * files_.size() > SIZE_MAX / 2)
    throw DataError(series_.name() + ": too many timesteps");
  count_ = static_cast<std::size_t>(perFile_ * files_.size());
  if (settings_.preset == Hdf5Preset::Gadget)
    for (const Hdf5File& f : files_) times_.push_back(f.time);
}

Hdf5File Hdf5Reader::check(const std::filesystem::path& path) const {
  const h5::File f(path);
  const std::string& name = f.name();
  Hdf5File out;
  const std::string where = points_ ? "points (positions given)" : "a grid (no positions given)";
  if (!settings_.vectors.empty()) {
    const std::vector<std::uint64_t> shape = f.shape(settings_.vectors);
    const std::size_t rank = points_ ? 2 : kGridAxes + 1;
    if ((shape.size() != rank && shape.size() != rank + 1) || shape.back() != kVectorAxis)
      throw DataError(name + ": dataset " + settings_.vectors + " has shape " +
                      h5::shapeText(shape) + "; expected for " + where + ": " +
                      (points_ ? "(N, 3), or (nt, N, 3) for nt timesteps"
                               : "(nz, ny, nx, 3), or (nt, nz, ny, nx, 3) for nt timesteps"));
    out.vectorsHaveTime = shape.size() == rank + 1;
    out.steps = out.vectorsHaveTime ? shape.front() : 1;
    out.extent = withoutTime(shape, out.vectorsHaveTime);
    out.extent.pop_back();
  } else {
    std::vector<std::uint64_t> firstShape;
    for (const std::string& c : settings_.components) {
      const std::vector<std::uint64_t> shape = f.shape(c);
      const std::size_t rank = points_ ? 1 : kGridAxes;
      if (shape.size() != rank && shape.size() != rank + 1)
        throw DataError(name + ": dataset " + c + " has shape " + h5::shapeText(shape) +
                        "; expected for " + where + ": " +
                        (points_ ? "(N,), or (nt, N) for nt timesteps"
                                 : "(nz, ny, nx), or (nt, nz, ny, nx) for nt timesteps"));
      if (!firstShape.empty() && shape != firstShape)
        throw DataError(name + ": dataset " + c + " has shape " + h5::shapeText(shape) + ", but " +
                        settings_.components.front() + " has " + h5::shapeText(firstShape) +
                        "; the three components must have the same shape");
      firstShape = shape;
    }
    out.vectorsHaveTime = firstShape.size() == (points_ ? 2 : kGridAxes + 1);
    out.steps = out.vectorsHaveTime ? firstShape.front() : 1;
    out.extent = withoutTime(firstShape, out.vectorsHaveTime);
  }
  for (const std::uint64_t e : out.extent)
    if (e == 0 || e > INT_MAX)
      throw DataError(name + ": the data's extent " + h5::shapeText(out.extent) +
                      " has an axis of 0 or more than " + std::to_string(INT_MAX) + " points");
  if (out.steps == 0) throw DataError(name + ": the time axis has no timesteps");

  if (points_) {
    const std::vector<std::uint64_t> shape = f.shape(settings_.positions);
    const std::vector<std::uint64_t> still{out.extent[0], kVectorAxis};
    const std::vector<std::uint64_t> moving{out.steps, out.extent[0], kVectorAxis};
    if (shape != still && shape != moving)
      throw DataError(name + ": dataset " + settings_.positions + " has shape " +
                      h5::shapeText(shape) + "; expected " + h5::shapeText(still) +
                      (out.steps > 1 ? " or " + h5::shapeText(moving) : std::string()) +
                      ", one position per vector");
    out.positionsHaveTime = shape.size() == 3;
  }
  std::vector<std::uint64_t> moving = out.extent;
  moving.insert(moving.begin(), out.steps);
  for (const ScalarSource& s : settings_.scalars) {
    const std::vector<std::uint64_t> shape = f.shape(s.path);
    if (shape != out.extent && shape != moving)
      throw DataError(name + ": scalar " + s.name + " (dataset " + s.path + ") has shape " +
                      h5::shapeText(shape) + "; expected " + h5::shapeText(out.extent) +
                      (out.steps > 1 ? " or " + h5::shapeText(moving) : std::string()) +
                      ", one value per " + (points_ ? "point" : "grid point"));
    out.scalarHasTime.push_back(shape.size() != out.extent.size());
  }
  if (settings_.preset == Hdf5Preset::Gadget) {
    if (out.steps != 1)
      throw DataError(name + ": a Gadget snapshot holds one timestep, but " + settings_.vectors +
                      " has a time axis of " + std::to_string(out.steps));
    const std::vector<double> time = f.attribute("/Header", "Time");
    if (time.size() != 1)
      throw DataError(name + ": /Header@Time holds " + std::to_string(time.size()) +
                      " values; expected one, the snapshot's time");
    out.time = time.front();
  }
  if (!points_) {
    (void)geometry(f, settings_.spacingAttribute, settings_.spacing);
    (void)geometry(f, settings_.originAttribute, settings_.origin);
  }
  return out;
}

glm::dvec3 Hdf5Reader::geometry(const h5::File& f, const std::string& attribute,
                                glm::dvec3 value) const {
  if (attribute.empty()) return value;
  const std::size_t at = attribute.find('@');
  const std::string object =
      at == std::string::npos
          ? (settings_.vectors.empty() ? settings_.components.front() : settings_.vectors)
          : resolve(attribute.substr(0, at));
  const std::string name = at == std::string::npos ? attribute : attribute.substr(at + 1);
  const std::vector<double> v = f.attribute(object.empty() ? "/" : object, name);
  if (v.size() != kVectorAxis)
    throw DataError(f.name() + ": attribute " + object + "@" + name + " holds " +
                    std::to_string(v.size()) + " values; expected 3 (x, y, z)");
  return {v[0], v[1], v[2]};
}

FieldFrame Hdf5Reader::read(std::size_t timestep) const {
  if (timestep >= count_)
    throw DataError(series_.name() + ": timestep " + std::to_string(timestep) +
                    " requested; the data has timesteps 0 to " + std::to_string(count_ - 1));
  const std::size_t fileIndex = static_cast<std::size_t>(timestep / perFile_);
  const std::uint64_t slot = timestep % perFile_;
  const Hdf5File& meta = files_[fileIndex];
  const h5::File f(series_.path(fileIndex));
  const bool time = meta.vectorsHaveTime;

  // The block of one timestep: the slot along the time axis (if any), all of the rest.
  auto block = [&](bool hasTime, std::vector<std::uint64_t> rest) {
    std::pair<std::vector<std::uint64_t>, std::vector<std::uint64_t>> b;
    if (hasTime) {
      b.first.push_back(slot);
      b.second.push_back(1);
    }
    for (const std::uint64_t e : rest) {
      b.first.push_back(0);
      b.second.push_back(e);
    }
    return b;
  };

  FieldFrame frame;
  std::size_t n = 1;
  for (const std::uint64_t e : meta.extent) n *= static_cast<std::size_t>(e);
  frame.values.resize(n * kVectorAxis);
  if (!settings_.vectors.empty()) {
    std::vector<std::uint64_t> rest = meta.extent;
    rest.push_back(kVectorAxis);
    const auto [start, count] = block(time, rest);
    f.readFloats(settings_.vectors, start, count, {}, frame.values.data());
  } else {
    for (std::size_t c = 0; c < kVectorAxis; ++c) {
      const auto [start, count] = block(time, meta.extent);
      f.readFloats(settings_.components[c], start, count, {}, frame.values.data() + c, kVectorAxis);
    }
  }
  if (points_) {
    frame.positions.resize(n);
    std::vector<float> xyz(n * kVectorAxis);
    const auto [start, count] = block(meta.positionsHaveTime, {meta.extent[0], kVectorAxis});
    f.readFloats(settings_.positions, start, count, {}, xyz.data());
    for (std::size_t i = 0; i < n; ++i)
      frame.positions[i] = glm::vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  } else {
    frame.grid =
        GridGeometry{glm::ivec3(static_cast<int>(meta.extent[2]), static_cast<int>(meta.extent[1]),
                                static_cast<int>(meta.extent[0])),
                     geometry(f, settings_.originAttribute, settings_.origin),
                     geometry(f, settings_.spacingAttribute, settings_.spacing)};
  }
  for (std::size_t s = 0; s < settings_.scalars.size(); ++s) {
    NamedScalar scalar{settings_.scalars[s].name, std::vector<float>(n)};
    const auto [start, count] = block(meta.scalarHasTime[s], meta.extent);
    f.readFloats(settings_.scalars[s].path, start, count, {}, scalar.values.data());
    frame.scalars.push_back(std::move(scalar));
  }
  return frame;
}

}  // namespace

std::unique_ptr<FieldReader> openHdf5Reader(const Hdf5Settings& settings) {
  return std::make_unique<Hdf5Reader>(settings);
}

}  // namespace gt::scene
