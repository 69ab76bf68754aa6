#include "frame/prepared_frame.h"

#include <utility>

#include <glm/common.hpp>

#include "scene/camera_path.h"
#include "scene/scene_defaults.h"

namespace gt::frame {

FrameSequence::FrameSequence(const scene::Scene& scene) : scene_(scene), chain_(scene) {}

PreparedFrame FrameSequence::prepare(std::optional<std::int64_t> timestep) {
  FrameRequest request;
  request.timestep = timestep;
  return prepare(request);
}

PreparedFrame FrameSequence::prepare(const FrameRequest& request) {
  PreparedFrame frame;
  frame.resolved = scene_;
  scene::FilteredField filtered =
      request.dataTime ? chain_.runAtTime(*request.dataTime) : chain_.run(request.timestep);
  // The timestep actually shown, so the resolved scene in the image names it whether it came
  // from --frames, [data] timestep or the nearest timestep to [data] time.
  if (filtered.time.timestep) frame.resolved.data.timestep = filtered.time.timestep;
  frame.resolved.data.time = filtered.time.time;
  frame.stats = scene::computeStats(filtered.field);
  if (const auto& grid = filtered.field.grid; grid && grid->pointCount() > 0) {
    // Frame the grid itself, not the displaced points: the default camera must hold still
    // while the glyphs move.
    frame.stats.lower = glm::vec3(grid->origin);
    frame.stats.upper =
        glm::vec3(grid->position(grid->dims.x - 1, grid->dims.y - 1, grid->dims.z - 1));
    const glm::vec3 lo = glm::min(frame.stats.lower, frame.stats.upper);
    frame.stats.upper = glm::max(frame.stats.lower, frame.stats.upper);
    frame.stats.lower = lo;
  }
  scene::QuantityRanges ranges;
  if (scene_.glyphs.autoRange == scene::AutoRange::Series) {
    if (!seriesRanges_) {
      // A chain of its own, stepping forward through every timestep (its displacement cache
      // makes that one step each), leaves this chain's caches for the frames.
      scene::FilterChain all(scene_);
      const std::size_t count = all.source().timestepCount().value_or(1);
      for (std::size_t k = 0; k < count; ++k) {
        const scene::QuantityRanges r =
            scene::rangesOf(scene_, all.run(static_cast<std::int64_t>(k)));
        if (k == 0)
          seriesRanges_ = r;
        else
          seriesRanges_->merge(r);
      }
    }
    ranges = *seriesRanges_;
  } else {
    ranges = scene::rangesOf(scene_, filtered);
  }
  if (scene::hasCameraPath(frame.resolved.camera)) {
    scene::CameraSettings& camera = frame.resolved.camera;
    // An orbit turns the camera the data frames when the file gives none: resolve that one
    // first, on a copy, and turn it.
    if (camera.keyframes.empty() && (!camera.position || !camera.lookAt)) {
      scene::Scene framed = frame.resolved;
      framed.camera.orbit = scene::CameraOrbit{};
      scene::resolveDefaults(framed, filtered, frame.stats, ranges);
      camera.position = framed.camera.position;
      camera.lookAt = framed.camera.lookAt;
    }
    camera = scene::cameraAt(camera, request.cameraTime);
  }
  scene::resolveDefaults(frame.resolved, filtered, frame.stats, ranges);
  frame.glyphs = scene::buildGlyphs(frame.resolved, filtered, &frame.report);
  frame.field = std::move(filtered.field);
  frame.data = std::move(filtered.data);
  if (frame.data) frame.context = buildContext(frame.resolved, *frame.data, frame.field);
  return frame;
}

PreparedFrame prepareFrame(const scene::Scene& scene) {
  return FrameSequence(scene).prepare();
}

}  // namespace gt::frame
