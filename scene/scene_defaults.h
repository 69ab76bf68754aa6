// The defaults that depend on the data, resolved once per frame: the glyph size, magnitude_max,
// the colour range, the twigs' length scale, the AO distance, the camera's framing and the
// depth cues' extent. The resolved scene written into each image reproduces them exactly.
#pragma once

#include "scene/field_stats.h"
#include "scene/filter_chain.h"
#include "scene/scene.h"
#include "scene/vector_field.h"

namespace gt::scene {

// Default glyph size: half the smallest grid spacing, so neighbours at full size just touch.
inline constexpr double kDefaultSizePerSpacing = 0.5;
// Default AO distance, in glyph sizes: a few neighbours' worth of occluders.
inline constexpr double kDefaultAoDistancePerSize = 4.0;

// Fills every data-dependent default of `scene` (those left unset in the file).
void resolveDefaults(Scene& scene, const FilteredField& frame, const FieldStats& stats,
                     const QuantityRanges& ranges);
// Same, for a bare field: scale_by and color_by are both its magnitude.
void resolveDefaults(Scene& scene, const VectorField& field, const FieldStats& stats);

}  // namespace gt::scene
