#include "materials/colormap.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

#include <glm/common.hpp>

namespace gt::materials {
namespace {

const std::vector<Colormap>& registry() {
  static const std::vector<Colormap> maps = detail::builtinColormaps();
  return maps;
}

std::string allowedNames() {
  std::string list;
  for (const Colormap& map : registry()) {
    if (!list.empty()) list += ", ";
    list += map.name();
  }
  return list;
}

}  // namespace

float srgbToLinear(float c) {
  if (c <= 0.04045f) return c / 12.92f;
  return std::pow((c + 0.055f) / 1.055f, 2.4f);
}

float linearToSrgb(float c) {
  // 0.0031308 is the standard's linear-side knee, 0.04045 / 12.92 to the digits it gives.
  if (c <= 0.0031308f) return c * 12.92f;
  return 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

glm::vec3 srgbToLinear(const glm::vec3& c) {
  return {srgbToLinear(c.r), srgbToLinear(c.g), srgbToLinear(c.b)};
}

Colormap::Colormap(std::string name, std::vector<glm::vec3> srgbTable)
    : name_(std::move(name)), table_(std::move(srgbTable)) {
  if (table_.size() < 2) {
    throw std::invalid_argument("colormap '" + name_ + "' needs at least two entries");
  }
  linearTable_.reserve(table_.size());
  for (const glm::vec3& c : table_) linearTable_.push_back(srgbToLinear(c));
}

glm::vec3 Colormap::operator()(float x) const {
  // Written so that NaN fails the first test and lands on 0.
  x = x > 0.0f ? std::min(x, 1.0f) : 0.0f;
  const std::size_t last = linearTable_.size() - 1;
  const float t = x * static_cast<float>(last);
  // At x = 1 take the last segment with weight 1, so the endpoint is the entry exactly.
  const std::size_t i = std::min(static_cast<std::size_t>(t), last - 1);
  const float f = t - static_cast<float>(i);
  return glm::mix(linearTable_[i], linearTable_[i + 1], f);
}

const Colormap& Colormap::byName(std::string_view name) {
  for (const Colormap& map : registry()) {
    if (map.name() == name) return map;
  }
  throw std::invalid_argument("unknown colormap '" + std::string(name) +
                              "'; allowed: " + allowedNames());
}

std::vector<std::string> Colormap::names() {
  std::vector<std::string> out;
  out.reserve(registry().size());
  for (const Colormap& map : registry()) out.emplace_back(map.name());
  return out;
}

}  // namespace gt::materials
