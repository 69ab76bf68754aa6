#include "tools/occlusion_compare.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <span>
#include <stdexcept>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <nlohmann/json.hpp>

#include "annotate/colorbar.h"
#include "materials/colormap.h"
#include "preview/image_metrics.h"
#include "preview/preview_renderer.h"
#include "preview/ssao_pass.h"
#include "tracer/colorbar.h"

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
constexpr float kLabelGrey = 0.1f;  // sRGB
constexpr const char* kFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
constexpr const char* kFontName = "DejaVuSans";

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

ComparisonFigure comparisonFigure(const OcclusionRenders& r, const OcclusionMetrics& m) {
  const int w = r.width, h = r.height;
  const auto n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  if (r.ssao.size() != n || r.previewRgba.size() != n || r.tracedRgba.size() != n)
    throw std::invalid_argument("comparisonFigure: the renders differ in size");
  constexpr int kPanels = 5;
  const int labelHeight = std::max(18, h / 14);
  const int barWidth = std::max(90, w / 3);
  const int width = kPanels * w + barWidth, height = labelHeight + h;
  std::vector<glm::vec4> canvas(static_cast<std::size_t>(width) * height, grey(1.0f));
  const auto put = [&](int panel, int x, int y, const glm::vec4& c) {
    canvas[static_cast<std::size_t>(labelHeight + y) * width + panel * w + x] = c;
  };

  // The heatmap's symmetric range.
  double largest = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (std::isfinite(r.previewDepth[i]) && std::isfinite(r.tracedDepth[i]))
      largest = std::max(largest, std::abs(static_cast<double>(r.ssao[i]) - r.trueAo[i]));
  const double range = std::clamp(std::ceil(largest / kHeatmapStep - 1e-9) * kHeatmapStep,
                                  kHeatmapStep, kHeatmapMax);
  const materials::Colormap& diverging = materials::Colormap::byName("coolwarm");

  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      // Shaded images may be transparent: show them over white, as a viewer would.
      put(0, x, y, opaqueOver(r.previewRgba[i], grey(1.0f)));
      put(1, x, y, opaqueOver(r.tracedRgba[i], grey(1.0f)));
      put(2, x, y, grey(r.ssao[i]));
      put(3, x, y, grey(r.trueAo[i]));
      const bool covered = std::isfinite(r.previewDepth[i]) && std::isfinite(r.tracedDepth[i]);
      const double e = static_cast<double>(r.ssao[i]) - r.trueAo[i];
      put(4, x, y,
          covered ? glm::vec4(diverging(static_cast<float>(0.5 + 0.5 * e / range)), 1.0f)
                  : grey(kUncoveredGrey));
    }
  }

  ComparisonFigure figure;
  // The colorbar, laid out for a strip of barWidth × h to the right of the heatmap.
  annotate::ColorbarSpec spec;
  spec.enabled = true;
  spec.title = "SSAO - true";
  spec.corner = scene::Corner::TopLeft;
  spec.orientation = scene::BarOrientation::Vertical;
  spec.length = 0.8;
  spec.thickness = 0.15;
  spec.fontSize = 0.12;
  spec.margin = 0.08;
  spec.tickCount = 5;
  spec.background = false;
  try {
    const annotate::ColorbarRaster bar =
        annotate::rasterizeColorbar(spec, diverging, -range, range, barWidth, h);
    figure.warnings = bar.warnings;
    tracer::TileBuffer strip;
    strip.rect = {0, 0, barWidth, h};
    strip.pixels.assign(static_cast<std::size_t>(barWidth) * h,
                        {grey(1.0f), 0.0f, glm::vec3(0.0f), 1.0f, tracer::kBackgroundId});
    tracer::compositeColorbar(bar, strip);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < barWidth; ++x)
        canvas[static_cast<std::size_t>(labelHeight + y) * width + kPanels * w + x] =
            strip.at(x, y).rgba;
  } catch (const annotate::ColorbarError& e) {
    figure.warnings.push_back(std::string("the heatmap's colorbar is left out: ") + e.what());
  }

  // Labels above the panels, through OpenImageIO's text (DejaVu Sans, as the legends).
  OIIO::ImageBuf buffer(OIIO::ImageSpec(width, height, 4, OIIO::TypeDesc::FLOAT), canvas.data());
  const std::string font =
      std::filesystem::exists(kFontPath) ? std::string(kFontPath) : std::string(kFontName);
  const int fontPixels = std::max(10, labelHeight * 2 / 3);
  char error[64];
  std::snprintf(error, sizeof error, "SSAO - true (rmse %.3f)", m.rmse);
  const std::string labels[kPanels] = {"preview (SSAO: " + r.method + ")", "tracer (true AO)",
                                       "SSAO visibility", "true AO visibility", error};
  const float ink = materials::srgbToLinear(kLabelGrey);
  const float inkColor[] = {ink, ink, ink, 1.0f};
  bool textFailed = false;
  for (int p = 0; p < kPanels; ++p) {
    if (!OIIO::ImageBufAlgo::render_text(buffer, p * w + 4, labelHeight - labelHeight / 4,
                                         labels[p], fontPixels, font, inkColor))
      textFailed = true;
  }
  if (textFailed)
    figure.warnings.push_back("the panel labels could not be drawn (font " + font + ")");

  figure.film = std::make_unique<tracer::ImageFilm>(width, height);
  tracer::TileBuffer tile;
  tile.rect = {0, 0, width, height};
  tile.pixels.resize(canvas.size());
  for (std::size_t i = 0; i < canvas.size(); ++i)
    tile.pixels[i] = {canvas[i], 0.0f, glm::vec3(0.0f), 1.0f, tracer::kBackgroundId};
  figure.film->consume(tile);
  return figure;
}

}  // namespace gt::tools
