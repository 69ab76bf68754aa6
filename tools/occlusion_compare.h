// SSAO against true AO, for `glyphtrace compare`, glyphtrace.compare (python/) and the tests: the
// one place, with the commands and the Python module, that links both renderers
// (docs/architecture.md). The preview (SSAO, through preview/ssao_pass.h) and the tracer
// (ray-traced AO, tracer::renderFrame) render the same frame with the same camera, and their
// occlusion terms are compared pixel by pixel.
//
// The two terms are on one scale: VISIBILITY in [0, 1], 1 = open, before lighting (neither
// lighting.ao.strength nor mode touches it). The tracer's is its film's AO AOV: the
// cosine-weighted fraction of the hemisphere open up to lighting.ao.distance, estimated with
// lighting.ao.samples rays per camera sample and filtered over the pixel's samples by the pixel
// filter. The preview's is SSAO's visibility, box-filtered over its supersample² samples.
// Both are 1 on the background and on unlit surfaces.
//
// | metric            | over the pixels both renderers cover (finite depth in both)          |
// |-------------------|-----------------------------------------------------------------------|
// | rmse              | sqrt(mean((ssao − true)²))                                            |
// | meanSignedError   | mean(ssao − true): > 0, SSAO leaves more open than the tracer          |
// | ssim              | image_metrics.h ssim of the two visibility images, windows on covered  |
// | correlation       | Pearson's r of the two                                                |
// | bins              | the same errors in `depthBins` equal bins of the tracer's depth, from  |
// |                   | the nearest covered pixel to the farthest                             |
//
//   const preview::HeadlessContext gl;
//   const tools::OcclusionRenders r = tools::renderOcclusionPair(frame, 2, control);
//   const tools::OcclusionMetrics m = tools::compareOcclusion(r);
//   tracer::writeImage("report.png", *tools::comparisonFigure(r, m).film, {}, metadata);
//   scene::writeTextFile("metrics.json", tools::toJson(m));
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "preview/gl_context.h"
#include "scene/scene_parser.h"
#include "tracer/film.h"
#include "tracer/image_output.h"
#include "tracer/pipeline.h"

namespace gt::tools {

// What `glyphtrace compare` sets before the user's --set, which still win: both renderers
// box-filter, so what differs is the occlusion, not the pixel filters.
std::vector<scene::Override> compareOverrides();
// Throws std::invalid_argument when `resolved` has no true AO to compare with
// (lighting.ao.samples = 0).
void checkTrueAo(const scene::Scene& resolved);
// The report's file: default options, the format's default pixel type (not output.pixel_type:
// the figure is a picture of the comparison, not the scene's image).
tracer::OutputOptions reportOutputOptions(const std::filesystem::path& figure);
// The report's metadata "renderer".
std::string reportRenderer(const preview::HeadlessContext& gl);

struct OcclusionRenders {
  int width = 0, height = 0;
  std::string method;  // "thesis", "hemisphere", or "off" (SSAO disabled: the term is 1)
  std::vector<glm::vec4> previewRgba, tracedRgba;  // linear, premultiplied, top row first
  std::vector<float> ssao, trueAo;                 // visibility, 1 = open
  std::vector<float> previewDepth, tracedDepth;    // along the view axis; +inf for background
  double previewSeconds = 0.0, traceSeconds = 0.0;
};

// Renders `frame` at its output size with both renderers; the preview supersamples
// `supersample` × `supersample` and box-filters. Needs a current GL context.
OcclusionRenders renderOcclusionPair(const frame::PreparedFrame& frame, int supersample,
                                     const tracer::RenderControl& control);

struct DepthBin {
  double nearDepth = 0.0, farDepth = 0.0;    // the bin's depth range
  std::size_t count = 0;                     // covered pixels in it
  double meanSignedError = 0.0, rmse = 0.0;  // NaN when the bin is empty
};

struct OcclusionMetrics {
  std::string scene;   // the scene file, for the report; set by the caller
  std::string method;  // as OcclusionRenders::method
  int width = 0, height = 0;
  std::size_t pixels = 0;  // covered in both
  double rmse = 0.0, meanSignedError = 0.0, ssim = 1.0, correlation = 0.0;
  double meanSsao = 1.0, meanTrue = 1.0;   // mean visibility over the covered pixels
  double nearDepth = 0.0, farDepth = 0.0;  // the covered pixels' depth range (tracer's)
  std::vector<DepthBin> bins;
  double previewSeconds = 0.0, traceSeconds = 0.0;
};

inline constexpr int kDefaultDepthBins = 8;

// Throws std::invalid_argument when the renders differ in size or depthBins < 1.
OcclusionMetrics compareOcclusion(const OcclusionRenders& renders,
                                  int depthBins = kDefaultDepthBins);

// The metrics as a JSON object (every field of OcclusionMetrics; empty bins' errors are null).
std::string toJson(const OcclusionMetrics& metrics);
// A few lines for a terminal.
std::string summaryText(const OcclusionMetrics& metrics);

struct ComparisonFigure {
  std::unique_ptr<tracer::ImageFilm> film;
  std::vector<std::string> warnings;  // e.g. labels the font could not draw
};

// One image, left to right: preview shaded | traced shaded | SSAO term | true AO term | signed
// difference SSAO − true as a diverging heatmap (coolwarm; red: SSAO more open) over the covered
// pixels, with its colorbar; a row of labels above. The AO terms are grey, sRGB value =
// visibility.
ComparisonFigure comparisonFigure(const OcclusionRenders& renders, const OcclusionMetrics& metrics);

}  // namespace gt::tools
