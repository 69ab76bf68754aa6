// fuzz_scene_render: the whole pipeline on a fuzzed scene, so that fuzzed glyph sizes, shapes,
// cameras, filters, lights and context objects reach the geometry and the tracer. The scene
// file is parsed as a user's; then its data is replaced by a small built-in field (a 3 × 3 × 3
// grid in memory, every magnitude from 0 up, and one NaN), and the frame is rendered at 8 × 8
// pixels, one camera sample and one AO ray, on one thread, after the memory check that
// `glyphtrace render` makes. Scenes that name other files (map and fault planes) are skipped:
// reading a user's files is the readers' targets' business. A refusal must be a SceneError,
// DataError, ColorbarError or the memory check's OutputError, with a message.
#include <cmath>
#include <limits>

#include "annotate/colorbar.h"
#include "frame/prepared_frame.h"
#include "fuzz/fuzz_support.h"
#include "scene/memory_source.h"
#include "scene/output_file.h"
#include "tracer/memory_estimate.h"
#include "tracer/pipeline.h"

namespace {

std::shared_ptr<const gt::scene::MemoryField> builtInField() {
  static const std::shared_ptr<const gt::scene::MemoryField> field = [] {
    std::vector<float> v;
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) {
          // A source at the centre (zero there), its sign turning across the grid.
          v.push_back(static_cast<float>(i - 1) * 0.7f + 0.1f * static_cast<float>(k));
          v.push_back(static_cast<float>(j - 1));
          v.push_back(static_cast<float>(k - 1) * 1.5f);
        }
    v[3 * 26] = std::numeric_limits<float>::quiet_NaN();
    std::vector<gt::scene::MemoryTimestep> steps(1);
    steps[0].vectors = gt::scene::MemoryArray::owning(std::move(v));
    return gt::scene::MemoryField::grid({3, 3, 3}, std::move(steps));
  }();
  return field;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gt;
  try {
    scene::Scene s = scene::parseScene(std::string(fuzz::textOf(data, size)), "fuzz.toml");
    for (const scene::PlaneSettings& plane : s.context.planes)
      if (plane.kind != scene::PlaneKind::Color) return 0;
    s.data.source = scene::DataSourceKind::Memory;
    s.data.memory.field = builtInField();
    s.data.memory.given = s.data.memory.field->description();
    s.data.timestep = 0;
    s.output.width = 8;
    s.output.height = 8;
    s.output.samples = 1;
    s.output.tileSize = 8;
    s.lighting.ao.samples = 1;
    s.lighting.ao.minSamples = 1;
    s.lighting.ao.error.reset();

    const frame::PreparedFrame frame = frame::prepareFrame(s);
    tracer::ImageLayout layout;
    layout.width = layout.height = layout.tileSize = 8;
    layout.filePixelBytes = 16;
    layout.windowTiles = 1;
    tracer::checkMemory(tracer::estimateMemory(frame, layout), frame, layout, std::size_t{1} << 30);
    tracer::RenderControl control;
    control.threads = 1;
    const tracer::RenderResult result = tracer::renderFrame(frame, control);
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x)
        for (int c = 0; c < 4; ++c)
          if (!std::isfinite(result.film->at(x, y).rgba[c])) std::abort();  // NaN or Inf
  } catch (const scene::SceneError& e) {
    fuzz::refused(e);
  } catch (const scene::DataError& e) {
    fuzz::refused(e);
  } catch (const annotate::ColorbarError& e) {
    fuzz::refused(e);
  } catch (const scene::OutputError& e) {
    fuzz::refused(e);
  }
  return 0;
}
