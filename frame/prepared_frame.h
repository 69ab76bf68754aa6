// One frame prepared from a scene (data at time t → filters → glyph set, context objects): what
// the tracer and the preview both draw. Neither renderer's types appear here.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "frame/context.h"
#include "scene/field_stats.h"
#include "scene/filter_chain.h"
#include "scene/glyph_builder.h"
#include "scene/glyph_set.h"
#include "scene/scene.h"
#include "scene/vector_field.h"

namespace gt::frame {

struct PreparedFrame {
  scene::Scene resolved;                           // every data-dependent default filled in
  scene::VectorField field;                        // after the filters (displaced, oriented)
  std::shared_ptr<const scene::VectorField> data;  // as read, for context objects
  scene::FieldStats stats;
  scene::GlyphSet glyphs;
  scene::GlyphBuildReport report;
  std::vector<ContextObject> context;  // the scene's [context] objects at this frame
  std::int64_t frameNumber = 0;        // the --frames number, for labels' {frame}; 0: a still
};

// The frames of one scene: one data source and one filter chain, whose caches (recent timesteps,
// the running displacement) carry from frame to frame. Each frame is exactly the still of its
// timestep: the caches change what is read, never what is computed.
// One frame of a movie or a --frames series: the data at a timestep or a data time (neither:
// the scene's [data] time / timestep) seen by the camera path at a camera time
// (scene/camera_path.h's animationTime gives all three for frame k).
struct FrameRequest {
  std::optional<std::int64_t> timestep;
  std::optional<double> dataTime;
  double cameraTime = 0.0;
};

class FrameSequence {
 public:
  explicit FrameSequence(const scene::Scene& scene);
  // The frame at `timestep`, or at the scene's [data] time / timestep, at camera time 0.
  PreparedFrame prepare(std::optional<std::int64_t> timestep = std::nullopt);
  // The frame a request names. Its resolved scene holds the camera the path gives at that time
  // (the path itself cleared), so it is exactly the still of that camera and data time.
  PreparedFrame prepare(const FrameRequest& request);

 private:
  scene::Scene scene_;
  scene::FilterChain chain_;
  std::optional<scene::QuantityRanges> seriesRanges_;  // auto_range = "series", once computed
};

// Samples the data at the scene's time, resolves defaults and builds the glyph set.
PreparedFrame prepareFrame(const scene::Scene& scene);

}  // namespace gt::frame
