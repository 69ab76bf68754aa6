// The filter chain of thesis §5.2: data source → (time series) → orientation, displaced
// positions, quantities for scale and colour, temporal visibility → what buildGlyphs takes.
//
// | [filters] key | default    | allowed                                          | thesis  |
// |---------------|------------|--------------------------------------------------|---------|
// | orientation   | "velocity" | "velocity" (the data as read), "acceleration",   | §5.2,   |
// |               |            | "displacement", "curl", "magnitude_gradient"     | §1.2    |
// | displace      | 0          | >= 0: positions + displace × displacement        | §2.4    |
//
// Quantities (for [glyphs] scale_by and color_by): "magnitude" (|glyph vector|), "x", "y", "z"
// (its components), "divergence", "curl" (|∇ × v|), "gradient" (|∇|v||) of the data's vectors
// (grids only), or the name of a scalar that the data file carries (a table column, a VTK
// SCALARS array).
//
// The temporal visibility functions read the data's vectors at earlier timesteps: linear
// history (§2.5.3) their magnitudes two and one steps back, normalised like scale_by;
// orientation difference (§2.5.4) the previous step's directions against the glyph's own.
//
//   [filters]
//   orientation = "displacement"
//   displace = 20.0
//
//   [glyphs]
//   scale = "linear_history"
//   history = { p = 1.0, s = 8.0, c = 0.0 }
//   color_by = "divergence"
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scene/data_source.h"
#include "scene/scene.h"
#include "scene/time_series.h"
#include "scene/vector_field.h"

namespace gt::scene {

// The frame after the filters: one entry per data point, in the source's order.
struct FilteredField {
  VectorField field;              // positions (displaced) and the glyphs' vectors
  std::vector<float> scaleInput;  // the scale_by quantity (magnitude functions and Bézier)
  std::vector<float> history;     // temporal visibility in [0, 1]; empty for other functions
  // For linear history: the scale_by quantity two and one timesteps back (normalised later,
  // with magnitude_max); empty otherwise.
  std::vector<float> twoBack, oneBack;
  std::vector<float> colorValue;  // the color_by quantity
  FrameTime time;
  // The data as read at the frame (shared with the chain's cache, not copied): context objects
  // evaluate their own quantities on it.
  std::shared_ptr<const VectorField> data;
  // [glyphs] stride and subsample (scene/glyph_subset.h): one flag per point, 1 where the point
  // gets a glyph; empty when all do. The chain chooses it once and shares it with every frame.
  std::shared_ptr<const std::vector<std::uint8_t>> subset;
};

// A quantity (kQuantityNames) per point: of the glyphs' vectors (`glyphs`: magnitude,
// components) or of the data (derived fields, named scalars). Throws DataError for an unknown
// name (listing the data's scalars) and for a derived field without a grid.
std::vector<float> evaluateQuantity(const std::string& name, const VectorField& glyphs,
                                    const VectorField& data);

// The quantities a scene can name, for the parser's messages.
inline constexpr std::string_view kQuantityNames =
    "\"magnitude\", \"x\", \"y\", \"z\", \"divergence\", \"curl\", \"gradient\", or the name of "
    "a scalar in the data file";
// Whether the quantity can be negative (so its default colour range is symmetric about 0).
bool isSignedQuantity(const std::string& name);

class FilterChain {
 public:
  explicit FilterChain(const Scene& scene);

  // The frame at the scene's [data] time / timestep, or at `timestep` when given.
  FilteredField run(std::optional<std::int64_t> timestep = std::nullopt);
  // The frame at `time` (file sources: its nearest timestep), ignoring [data] timestep.
  FilteredField runAtTime(double time);
  FrameTime frameTime(std::optional<std::int64_t> timestep) const;

  const DataSource& source() const { return *source_; }
  TimeSeries& series() { return series_; }

 private:
  FilteredField runAt(const FrameTime& ft);

  Scene scene_;
  std::unique_ptr<DataSource> source_;
  TimeSeries series_;
  std::shared_ptr<const std::vector<std::uint8_t>> subset_;  // chosen at the first frame
};

}  // namespace gt::scene
