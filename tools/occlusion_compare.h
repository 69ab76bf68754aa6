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
//   tools::writeReport("report.pdf", tools::comparisonFigure(r, m), metadata);
//   scene::writeTextFile("metrics.json", tools::toJson(m));
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "annotate/report_page.h"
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
  annotate::ReportPage page;                // what the PDF and SVG draw
  std::unique_ptr<tracer::ImageFilm> film;  // the page's raster
  std::vector<std::string> warnings;        // e.g. labels the font could not draw
};

// The plot's series colours (sRGB; matplotlib's first two, tab:blue and tab:orange).
inline const glm::vec3 kSignedErrorColor{31 / 255.0f, 119 / 255.0f, 180 / 255.0f};
inline const glm::vec3 kRmseColor{255 / 255.0f, 127 / 255.0f, 14 / 255.0f};

// The report: one page (annotate/report_page.h) in a 2 × 3 grid of panel-sized cells:
//   preview shaded (SSAO)  | tracer shaded (true AO) | SSAO − true, with its colorbar
//   SSAO visibility        | true AO visibility      | the error against depth
// under a title (method, scene, size, pixels covered) and the headline numbers (RMSE, mean
// signed error, SSIM, correlation; with `times`, the seconds each renderer took). The AO terms
// are grey, sRGB value = visibility; the difference is a diverging heatmap (coolwarm; red: SSAO
// more open) over the covered pixels, light grey elsewhere, symmetric about 0 (± the largest
// |difference| rounded up to 0.05). The plot: each depth bin's mean SSAO − true and RMSE at the
// bin's centre (binCentre), an empty bin a gap, over the covered depth range.
ComparisonFigure comparisonFigure(const OcclusionRenders& renders, const OcclusionMetrics& metrics,
                                  bool times = true);
// Where the plot puts a bin: the middle of its depth range.
double binCentre(const DepthBin& bin);

// The report's file by extension (any case): .png, .tif, .tiff, .exr are images (as `render`
// writes them: tracer/image_output.h, with metadata); .pdf and .svg the vector page. Throws
// OutputError naming the path and the extensions.
enum class ReportFormat { Image, Pdf, Svg };
ReportFormat reportFormatForPath(const std::filesystem::path& path);
// Throws OutputError unless the report could be written to `path` (before any rendering).
void checkReportWritable(const std::filesystem::path& path);
// Writes the report atomically (a temporary, then a rename); `metadata` goes into images only.
void writeReport(const std::filesystem::path& path, const ComparisonFigure& figure,
                 const tracer::ImageMetadata& metadata);

}  // namespace gt::tools
