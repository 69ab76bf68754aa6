#include "scene/memory_source.h"

#include <stdexcept>
#include <utility>

namespace gt::scene {
namespace {

constexpr std::size_t kVectorFloats = 3;

void checkCount(const MemoryArray& a, std::size_t expected, const std::string& what) {
  if (a.count != expected || (expected > 0 && a.data == nullptr))
    throw std::invalid_argument("MemoryField: " + what + " holds " + std::to_string(a.count) +
                                " floats; expected " + std::to_string(expected));
}

void checkTimestep(const MemoryTimestep& t, std::size_t points, std::size_t k) {
  const std::string step = "timestep " + std::to_string(k);
  checkCount(t.vectors, points * kVectorFloats, step + " vectors");
  for (const MemoryScalar& s : t.scalars) checkCount(s.values, points, step + " scalar " + s.name);
}

class MemoryReader final : public FieldReader {
 public:
  MemoryReader(std::shared_ptr<const MemoryField> field, const MemorySettings& settings)
      : field_(std::move(field)), settings_(settings) {}
  std::size_t timestepCount() const override { return field_->timestepCount(); }
  FieldFrame read(std::size_t k) const override { return field_->read(k, settings_); }

 private:
  std::shared_ptr<const MemoryField> field_;
  MemorySettings settings_;
};

}  // namespace

MemoryArray MemoryArray::owning(std::vector<float> values) {
  auto held = std::make_shared<const std::vector<float>>(std::move(values));
  return {held->data(), held->size(), held};
}

std::shared_ptr<const MemoryField> MemoryField::grid(glm::ivec3 dims,
                                                     std::vector<MemoryTimestep> timesteps) {
  if (timesteps.empty() || dims.x < 1 || dims.y < 1 || dims.z < 1)
    throw std::invalid_argument("MemoryField: a grid needs at least one point and one timestep");
  const std::size_t points = static_cast<std::size_t>(dims.x) * static_cast<std::size_t>(dims.y) *
                             static_cast<std::size_t>(dims.z);
  for (std::size_t k = 0; k < timesteps.size(); ++k) {
    checkTimestep(timesteps[k], points, k);
    checkCount(timesteps[k].positions, 0, "a grid's timestep " + std::to_string(k) + " positions");
  }
  auto field = std::shared_ptr<MemoryField>(new MemoryField());
  field->isGrid_ = true;
  field->dims_ = dims;
  field->timesteps_ = std::move(timesteps);
  return field;
}

std::shared_ptr<const MemoryField> MemoryField::points(std::vector<MemoryTimestep> timesteps) {
  if (timesteps.empty()) throw std::invalid_argument("MemoryField: no timesteps");
  for (std::size_t k = 0; k < timesteps.size(); ++k) {
    const std::size_t points = timesteps[k].positions.count / kVectorFloats;
    checkCount(timesteps[k].positions, points * kVectorFloats,
               "timestep " + std::to_string(k) + " positions");
    checkTimestep(timesteps[k], points, k);
  }
  auto field = std::shared_ptr<MemoryField>(new MemoryField());
  field->timesteps_ = std::move(timesteps);
  return field;
}

FieldFrame MemoryField::read(std::size_t k, const MemorySettings& settings) const {
  if (k >= timesteps_.size())
    throw DataError("data (memory): timestep " + std::to_string(k) +
                    " requested; the arrays hold timesteps 0 to " +
                    std::to_string(timesteps_.size() - 1));
  const MemoryTimestep& t = timesteps_[k];
  FieldFrame frame;
  if (isGrid_) frame.grid = GridGeometry{dims_, settings.origin, settings.spacing};
  frame.values.assign(t.vectors.data, t.vectors.data + t.vectors.count);
  const std::size_t points = t.vectors.count / kVectorFloats;
  if (!isGrid_) {
    frame.positions.resize(points);
    for (std::size_t i = 0; i < points; ++i)
      frame.positions[i] =
          glm::vec3(t.positions.data[kVectorFloats * i], t.positions.data[kVectorFloats * i + 1],
                    t.positions.data[kVectorFloats * i + 2]);
  }
  for (const MemoryScalar& s : t.scalars)
    frame.scalars.push_back(
        NamedScalar{s.name, std::vector<float>(s.values.data, s.values.data + s.values.count)});
  return frame;
}

std::string MemoryField::description() const {
  const std::string steps =
      std::to_string(timesteps_.size()) + (timesteps_.size() == 1 ? " timestep" : " timesteps");
  if (isGrid_)
    return "a " + std::to_string(dims_.x) + " x " + std::to_string(dims_.y) + " x " +
           std::to_string(dims_.z) + " grid (nx x ny x nz), " + steps;
  return std::to_string(timesteps_.front().positions.count / kVectorFloats) +
         " scattered points (in timestep 0), " + steps;
}

std::unique_ptr<FieldReader> openMemoryReader(const MemorySettings& settings) {
  if (!settings.field)
    throw DataError(
        "data.source = \"memory\": no arrays are attached; the data of such a scene lives in "
        "the Python session that made it (glyphtrace.Scene.set_grid / set_points) and is not in "
        "the scene file. Save the arrays with numpy.save and use source = \"npy\" instead");
  return std::make_unique<MemoryReader>(settings.field, settings);
}

}  // namespace gt::scene
