// Colormaps as data: 256-entry tables sampled from matplotlib's definitions (see
// materials/colormaps/README.md for how they were generated), interpolated linearly.
//
// | name      | kind       |
// |-----------|------------|
// | viridis   | sequential |
// | magma     | sequential |
// | inferno   | sequential |
// | plasma    | sequential |
// | cividis   | sequential |
// | coolwarm  | diverging (Moreland), centre at 0.5 |
//
//   [glyphs]
//   colormap = "magma"
//   color_range = [0.0, 2.5e-3]
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace gt::materials {

class Colormap {
 public:
  // Throws std::invalid_argument naming the allowed maps when `name` is unknown. The maps are
  // built once, on first use (thread-safe), and live for the rest of the program.
  static const Colormap& byName(std::string_view name);
  // In the order of the table above.
  static std::vector<std::string> names();

  // x in [0, 1] (clamped; NaN maps to 0); returns linear RGB. Interpolation happens in linear
  // light, so a colour halfway between two entries is their physical average, which is what
  // the renderer's linear pipeline expects; entry i sits at x = i / (size - 1).
  glm::vec3 operator()(float x) const;
  std::string_view name() const { return name_; }
  std::span<const glm::vec3> table() const { return table_; }  // sRGB-encoded entries

  // Throws std::invalid_argument if the table has fewer than two entries.
  Colormap(std::string name, std::vector<glm::vec3> srgbTable);

 private:
  std::string name_;
  std::vector<glm::vec3> table_;        // as published (sRGB)
  std::vector<glm::vec3> linearTable_;  // decoded once, interpolated in linear light
};

// How a glyph's scalar (its magnitude) becomes a colour: a colormap over [lo, hi] (clamped), or
// one constant colour. Applied at shading time, so the glyph set stores only the scalar.
struct ColorMapping {
  const Colormap* colormap = nullptr;  // null: every glyph gets `constant`
  float lo = 0.0f;
  float hi = 1.0f;
  glm::vec3 constant{1.0f};  // linear RGB

  glm::vec3 operator()(float value) const {
    if (colormap == nullptr) return constant;
    return (*colormap)((value - lo) / (hi - lo));
  }
};

// sRGB transfer functions (IEC 61966-2-1). Pure transfer curves: no clamping, so values outside
// [0, 1] follow the extended curve (the linear segment below the knee, the power law above
// one) and NaN stays NaN; clamp first if the value is bound for an 8-bit image.
float srgbToLinear(float c);
float linearToSrgb(float c);
glm::vec3 srgbToLinear(const glm::vec3& c);

namespace detail {
// The built-in maps, in names() order; defined in the generated colormap_tables.cpp.
std::vector<Colormap> builtinColormaps();
}  // namespace detail

}  // namespace gt::materials
