#include "tools/occlusion_compare.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <span>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "annotate/colorbar.h"
#include "annotate/report_page.h"
#include "materials/colormap.h"
#include "preview/image_metrics.h"
#include "preview/preview_renderer.h"
#include "preview/ssao_pass.h"

namespace gt::tools {
// The preview's renderer, SSAO and image metrics, compared here against the tracer.
using namespace gt::preview;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The heatmap's range: ±(the largest |error|, rounded up to this step), at least one step, so
// that figures of similar scenes share a scale.
constexpr double kHeatmapStep = 0.05;
constexpr double kHeatmapMax = 1.0;
// Pixels outside the covered ones, on the heatmap: a light grey (sRGB).
constexpr float kUncoveredGrey = 0.9f;
const char* const kMinus = "\xE2\x88\x92";  // U+2212, as the page's tick labels
// The page's cells (annotate/report_page.h): preview and SSAO in the first column, the tracer
// and its AO in the second, the difference above its plot against depth in the third.
constexpr std::size_t kPreviewPanel = 0, kTracedPanel = 1, kDifferencePanel = 2, kSsaoPanel = 3,
                      kTrueAoPanel = 4;

// printf of one number; "-" for a missing one (NaN), U+2212 for a negative sign.
std::string decimal(double v, const char* format) {
  if (!std::isfinite(v)) return "-";
  char text[64];
  std::snprintf(text, sizeof text, format, v);
  std::string out;
  for (const char* c = text; *c != '\0'; ++c) {
    if (*c == '-') {
      out += kMinus;
    } else {
      out += *c;
    }
  }
  return out;
}

std::string methodName(const scene::Scene& resolved, const PreviewView& view) {
  if (!ssaoParametersFor(resolved, view).enabled) return "off";
  return resolved.preview.ssao.method == scene::SsaoMethod::Thesis ? "thesis" : "hemisphere";
}

double seconds(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

// JSON has no NaN or infinity: a metric without a value (an empty bin's) is null.
nlohmann::ordered_json number(double v) {
  if (!std::isfinite(v)) return nullptr;
  return v;
}

glm::vec4 grey(float srgb) {
  const float v = materials::srgbToLinear(std::clamp(srgb, 0.0f, 1.0f));
  return {v, v, v, 1.0f};
}

// Straight "over" onto an opaque canvas pixel (both premultiplied, linear).
glm::vec4 opaqueOver(const glm::vec4& top, const glm::vec4& bottom) {
  return top + (1.0f - top.a) * bottom;
}

}  // namespace

std::vector<scene::Override> compareOverrides() {
  return {{"output.filter", "\"box\""}, {"output.filter_radius", "0.5"}};
}

void checkTrueAo(const scene::Scene& resolved) {
  if (resolved.lighting.ao.samples == 0)
    throw std::invalid_argument(
        "compare: lighting.ao.samples = 0 turns AO off, so there is no true AO to compare "
        "with; allowed: lighting.ao.samples >= 1, e.g. --set lighting.ao.samples=16");
}

tracer::OutputOptions reportOutputOptions(const std::filesystem::path& figure) {
  tracer::OutputOptions output;
  output.pixelType =
      tracer::resolvePixelType(tracer::formatForPath(figure), scene::PixelType::Auto);
  return output;
}

std::string reportRenderer(const preview::HeadlessContext& gl) {
  return "compare: preview (" + gl.description() + ") against the tracer";
}

OcclusionRenders renderOcclusionPair(const frame::PreparedFrame& frame, int supersample,
                                     const tracer::RenderControl& control) {
  const scene::Scene& s = frame.resolved;
  OcclusionRenders out;
  out.width = s.output.width;
  out.height = s.output.height;
  const auto n = static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height);

  PreviewRenderer renderer;
  renderer.setFrame(frame);
  const auto start = std::chrono::steady_clock::now();
  renderer.render(s, out.width, out.height, supersample);
  PreviewImage image = renderer.read();
  out.previewSeconds = seconds(std::chrono::steady_clock::now() - start);
  out.method = methodName(s, renderer.view());
  out.previewRgba = std::move(image.rgba);
  out.ssao = std::move(image.visibility);
  out.previewDepth = std::move(image.depth);

  const auto traceStart = std::chrono::steady_clock::now();
  const tracer::RenderResult traced = tracer::renderFrame(frame, control);
  out.traceSeconds = seconds(std::chrono::steady_clock::now() - traceStart);
  out.tracedRgba.resize(n);
  out.trueAo.resize(n);
  out.tracedDepth.resize(n);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * out.width + x;
      const tracer::PixelResult& p = traced.film->at(x, y);
      out.tracedRgba[i] = p.rgba;
      out.trueAo[i] = p.ao;
      out.tracedDepth[i] = p.depth;
    }
  }
  return out;
}

OcclusionMetrics compareOcclusion(const OcclusionRenders& r, int depthBins) {
  const auto n = static_cast<std::size_t>(r.width) * static_cast<std::size_t>(r.height);
  if (r.ssao.size() != n || r.trueAo.size() != n || r.previewDepth.size() != n ||
      r.tracedDepth.size() != n)
    throw std::invalid_argument("compareOcclusion: the renders differ in size");
  if (depthBins < 1) throw std::invalid_argument("compareOcclusion: depthBins must be >= 1");
  OcclusionMetrics m;
  m.method = r.method;
  m.width = r.width;
  m.height = r.height;
  m.previewSeconds = r.previewSeconds;
  m.traceSeconds = r.traceSeconds;

  std::vector<float> mask(n, 0.0f);
  m.nearDepth = std::numeric_limits<double>::infinity();
  m.farDepth = -m.nearDepth;
  double sumSsao = 0.0, sumTrue = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(r.previewDepth[i]) || !std::isfinite(r.tracedDepth[i])) continue;
    mask[i] = 1.0f;
    ++m.pixels;
    sumSsao += r.ssao[i];
    sumTrue += r.trueAo[i];
    m.nearDepth = std::min(m.nearDepth, static_cast<double>(r.tracedDepth[i]));
    m.farDepth = std::max(m.farDepth, static_cast<double>(r.tracedDepth[i]));
  }
  if (m.pixels == 0) {
    m.nearDepth = m.farDepth = 0.0;
  } else {
    m.meanSsao = sumSsao / static_cast<double>(m.pixels);
    m.meanTrue = sumTrue / static_cast<double>(m.pixels);
  }
  m.rmse = rmse(r.ssao, r.trueAo, mask);
  m.meanSignedError = meanSignedError(r.ssao, r.trueAo, mask);
  m.correlation = correlation(r.ssao, r.trueAo, mask);
  m.ssim = ssim({r.width, r.height, r.ssao}, {r.width, r.height, r.trueAo}, mask);

  m.bins.resize(static_cast<std::size_t>(depthBins));
  const double span = m.farDepth - m.nearDepth;
  for (int b = 0; b < depthBins; ++b) {
    DepthBin& bin = m.bins[static_cast<std::size_t>(b)];
    bin.nearDepth = m.nearDepth + span * b / depthBins;
    bin.farDepth = m.nearDepth + span * (b + 1) / depthBins;
  }
  std::vector<double> sum(m.bins.size(), 0.0), squares(m.bins.size(), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (mask[i] == 0.0f) continue;
    const double t = span > 0.0 ? (r.tracedDepth[i] - m.nearDepth) / span : 0.0;
    const auto b =
        static_cast<std::size_t>(std::clamp(static_cast<int>(t * depthBins), 0, depthBins - 1));
    const double e = static_cast<double>(r.ssao[i]) - r.trueAo[i];
    ++m.bins[b].count;
    sum[b] += e;
    squares[b] += e * e;
  }
  for (std::size_t b = 0; b < m.bins.size(); ++b) {
    DepthBin& bin = m.bins[b];
    const auto count = static_cast<double>(bin.count);
    bin.meanSignedError = bin.count > 0 ? sum[b] / count : kNaN;
    bin.rmse = bin.count > 0 ? std::sqrt(squares[b] / count) : kNaN;
  }
  return m;
}

std::string toJson(const OcclusionMetrics& m) {
  nlohmann::ordered_json j;  // ordered: the fields in the order of the struct
  j["scene"] = m.scene;
  j["method"] = m.method;
  j["width"] = m.width;
  j["height"] = m.height;
  j["pixels"] = m.pixels;
  j["rmse"] = number(m.rmse);
  j["mean_signed_error"] = number(m.meanSignedError);
  j["ssim"] = number(m.ssim);
  j["correlation"] = number(m.correlation);
  j["mean_ssao_visibility"] = number(m.meanSsao);
  j["mean_true_visibility"] = number(m.meanTrue);
  j["near_depth"] = number(m.nearDepth);
  j["far_depth"] = number(m.farDepth);
  j["preview_seconds"] = number(m.previewSeconds);
  j["trace_seconds"] = number(m.traceSeconds);
  j["depth_bins"] = nlohmann::ordered_json::array();
  for (const DepthBin& bin : m.bins) {
    j["depth_bins"].push_back({{"near", number(bin.nearDepth)},
                               {"far", number(bin.farDepth)},
                               {"count", bin.count},
                               {"mean_signed_error", number(bin.meanSignedError)},
                               {"rmse", number(bin.rmse)}});
  }
  // Scene paths need not be UTF-8: replace what is not, rather than throw.
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

std::string summaryText(const OcclusionMetrics& m) {
  char line[256];
  std::string out;
  std::snprintf(line, sizeof line,
                "SSAO (%s) against true AO, %d x %d, %zu pixels covered in both\n",
                m.method.c_str(), m.width, m.height, m.pixels);
  out += line;
  std::snprintf(line, sizeof line,
                "  rmse %.4f  mean signed error %+.4f  ssim %.4f  correlation %.4f\n", m.rmse,
                m.meanSignedError, m.ssim, m.correlation);
  out += line;
  std::snprintf(line, sizeof line, "  mean visibility: SSAO %.4f, true %.4f\n", m.meanSsao,
                m.meanTrue);
  out += line;
  out += "  depth from - to           pixels  mean signed error     rmse\n";
  for (const DepthBin& bin : m.bins) {
    if (bin.count > 0)
      std::snprintf(line, sizeof line, "  %10.4g - %-10.4g  %7zu  %+17.4f  %7.4f\n", bin.nearDepth,
                    bin.farDepth, bin.count, bin.meanSignedError, bin.rmse);
    else
      std::snprintf(line, sizeof line, "  %10.4g - %-10.4g  %7zu  %17s  %7s\n", bin.nearDepth,
                    bin.farDepth, bin.count, "-", "-");
    out += line;
  }
  return out;
}

ComparisonFigure comparisonFigure(const OcclusionRenders& r, const OcclusionMetrics& m,
                                  bool times) {
  const int w = r.width, h = r.height;
  const auto n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  if (r.ssao.size() != n || r.previewRgba.size() != n || r.tracedRgba.size() != n)
    throw std::invalid_argument("comparisonFigure: the renders differ in size");

  // The heatmap's symmetric range.
  double largest = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (std::isfinite(r.previewDepth[i]) && std::isfinite(r.tracedDepth[i]))
      largest = std::max(largest, std::abs(static_cast<double>(r.ssao[i]) - r.trueAo[i]));
  const double range = std::clamp(std::ceil(largest / kHeatmapStep - 1e-9) * kHeatmapStep,
                                  kHeatmapStep, kHeatmapMax);
  const materials::Colormap& diverging = materials::Colormap::byName("coolwarm");

  ComparisonFigure figure;
  annotate::ReportPage& page = figure.page;
  page.panelWidth = w;
  page.panelHeight = h;
  for (annotate::ReportPanel& p : page.panels) p.rgba.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    // Shaded images may be transparent: show them over white, as a viewer would.
    page.panels[kPreviewPanel].rgba[i] = opaqueOver(r.previewRgba[i], grey(1.0f));
    page.panels[kTracedPanel].rgba[i] = opaqueOver(r.tracedRgba[i], grey(1.0f));
    page.panels[kSsaoPanel].rgba[i] = grey(r.ssao[i]);
    page.panels[kTrueAoPanel].rgba[i] = grey(r.trueAo[i]);
    const bool covered = std::isfinite(r.previewDepth[i]) && std::isfinite(r.tracedDepth[i]);
    const double e = static_cast<double>(r.ssao[i]) - r.trueAo[i];
    page.panels[kDifferencePanel].rgba[i] =
        covered ? glm::vec4(diverging(static_cast<float>(0.5 + 0.5 * e / range)), 1.0f)
                : grey(kUncoveredGrey);
  }
  page.panels[kPreviewPanel].caption = "preview (SSAO: " + r.method + ")";
  page.panels[kTracedPanel].caption = "tracer (true AO)";
  page.panels[kSsaoPanel].caption = "SSAO visibility";
  page.panels[kTrueAoPanel].caption = "true AO visibility";
  page.panels[kDifferencePanel].caption =
      std::string("SSAO ") + kMinus + " true (RMSE " + decimal(m.rmse, "%.3f") + ")";
  page.colormap = &diverging;
  page.colorLo = -range;
  page.colorHi = range;

  char line[256];
  std::snprintf(line, sizeof line,
                "SSAO (%s) against true AO: %s, %d \xC3\x97 %d, %zu pixels covered",
                m.method.c_str(), std::filesystem::path(m.scene).filename().string().c_str(),
                m.width, m.height, m.pixels);
  page.title = line;
  page.headline.push_back("RMSE " + decimal(m.rmse, "%.4f") + "   mean SSAO " + kMinus + " true " +
                          decimal(m.meanSignedError, "%+.4f") + "   SSIM " +
                          decimal(m.ssim, "%.4f") + "   correlation " +
                          decimal(m.correlation, "%.4f"));
  if (times)
    page.headline.push_back("time: preview (SSAO) " + decimal(m.previewSeconds, "%.3g") +
                            " s   tracer (true AO) " + decimal(m.traceSeconds, "%.3g") + " s");

  annotate::LinePlot& plot = page.plot;
  plot.xTitle = "depth along the view axis";
  plot.yTitle = "visibility error";
  plot.xlo = m.nearDepth;
  plot.xhi = m.farDepth;
  plot.series = {{std::string("mean SSAO ") + kMinus + " true", kSignedErrorColor, {}, {}},
                 {"RMSE", kRmseColor, {}, {}}};
  for (const DepthBin& bin : m.bins) {
    const double x = binCentre(bin);
    plot.series[0].x.push_back(x);
    plot.series[0].y.push_back(bin.meanSignedError);
    plot.series[1].x.push_back(x);
    plot.series[1].y.push_back(bin.rmse);
  }

  annotate::ReportRaster raster = annotate::rasterizeReport(page);
  figure.warnings = std::move(raster.warnings);
  const int width = raster.layout.width, height = raster.layout.height;
  figure.film = std::make_unique<tracer::ImageFilm>(width, height);
  tracer::TileBuffer tile;
  tile.rect = {0, 0, width, height};
  tile.pixels.resize(raster.rgba.size());
  for (std::size_t i = 0; i < raster.rgba.size(); ++i)
    tile.pixels[i] = {raster.rgba[i], 0.0f, glm::vec3(0.0f), 1.0f, tracer::kBackgroundId};
  figure.film->consume(tile);
  return figure;
}

double binCentre(const DepthBin& bin) {
  return 0.5 * (bin.nearDepth + bin.farDepth);
}

ReportFormat reportFormatForPath(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".pdf") return ReportFormat::Pdf;
  if (ext == ".svg") return ReportFormat::Svg;
  try {
    tracer::formatForPath(path);
  } catch (const tracer::OutputError& e) {
    throw tracer::OutputError(std::string(e.what()) + "; or, for the report, .pdf, .svg");
  }
  return ReportFormat::Image;
}

void checkReportWritable(const std::filesystem::path& path) {
  if (reportFormatForPath(path) == ReportFormat::Image) {
    tracer::checkOutputWritable(path);
  } else {
    scene::checkFileWritable(path);
  }
}

void writeReport(const std::filesystem::path& path, const ComparisonFigure& figure,
                 const tracer::ImageMetadata& metadata) {
  switch (reportFormatForPath(path)) {
    case ReportFormat::Image:
      tracer::writeImage(path, *figure.film, reportOutputOptions(path), metadata);
      break;
    case ReportFormat::Pdf:
      scene::writeTextFile(path, annotate::reportPdf(figure.page));
      break;
    case ReportFormat::Svg:
      scene::writeTextFile(path, annotate::reportSvg(figure.page));
      break;
  }
}

}  // namespace gt::tools
