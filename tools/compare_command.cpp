#include "tools/compare_command.h"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "preview/gl_context.h"
#include "scene/scene_parser.h"
#include "tools/occlusion_compare.h"
#include "tracer/pipeline.h"

namespace gt::tools {
namespace fs = std::filesystem;

int runCompare(const CompareOptions& o) {
  try {
    std::vector<scene::Override> overrides = compareOverrides();
    for (const std::string& s : o.sets) overrides.push_back(scene::parseOverride(s));
    if (o.width) overrides.push_back({"output.width", std::to_string(*o.width)});
    if (o.height) overrides.push_back({"output.height", std::to_string(*o.height)});
    scene::Scene scene = scene::loadScene(o.scene, overrides);
    checkTrueAo(scene);
    std::vector<fs::path> reports;
    for (const std::string& path : o.outputs) {
      reports.push_back(fs::absolute(path));
      checkReportWritable(reports.back());
    }
    if (!o.json.empty()) scene::checkFileWritable(fs::absolute(o.json));
    scene.output.file = reports.front();

    const frame::PreparedFrame frame = frame::prepareFrame(scene);
    const preview::HeadlessContext gl;
    tracer::RenderControl control;
    control.threads = o.threads;
    const OcclusionRenders renders = renderOcclusionPair(frame, o.supersample, control);
    OcclusionMetrics metrics = compareOcclusion(renders, o.bins);
    metrics.scene = o.scene;
    const ComparisonFigure figure = comparisonFigure(renders, metrics, o.times);

    for (const fs::path& path : reports) {
      // An image's resolved scene names the file it is in, as render's do (one -o or several).
      frame::PreparedFrame named;
      named.resolved = frame.resolved;
      named.resolved.output.file = path;
      tracer::ImageMetadata metadata = tracer::metadataFor(named);
      metadata.extra.emplace_back("renderer", reportRenderer(gl));
      writeReport(path, figure, metadata);
    }
    if (!o.json.empty()) scene::writeTextFile(fs::absolute(o.json), toJson(metrics));
    if (!o.quiet) {
      std::fputs(summaryText(metrics).c_str(), stdout);
      for (const std::string& w : figure.warnings)
        std::fprintf(stderr, "glyphtrace: warning: %s\n", w.c_str());
      for (const fs::path& path : reports)
        std::fprintf(stderr, "glyphtrace: wrote %s\n", path.c_str());
      if (!o.json.empty()) std::fprintf(stderr, "glyphtrace: wrote %s\n", o.json.c_str());
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
  }
  return 1;
}

}  // namespace gt::tools
