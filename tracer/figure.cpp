#include "tracer/figure.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>

#include "annotate/colorbar.h"
#include "frame/prepared_frame.h"
#include "glyphtrace/version.h"
#include "materials/colormap.h"
#include "scene/output_file.h"
#include "tracer/annotations.h"
#include "tracer/colorbar.h"
#include "tracer/image_output.h"
#include "tracer/pipeline.h"
#include "tracer/sha256.h"

namespace gt::tracer {
namespace {

namespace fs = std::filesystem;
using annotate::PixelRect;

constexpr int kMinPanelPixels = 16;
constexpr double kHeaderEm = 1.6;      // the header band: 1.6 em of the letters' size
constexpr double kLegendBarMm = 3.0;   // the shared legend's bar thickness
constexpr double kLegendLength = 0.6;  // of the gutter's height, leaving room for the title
const glm::dvec3 kTextColor{0.1};

// A TOML float that reads back bit for bit (shortest round trip), never an integer.
std::string tomlFloat(double v) {
  char buf[64];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  std::string s(buf, end);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

std::string lowerExtension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string letterOf(std::size_t i) {
  // (a) … (z), then (aa), (ab) …: a figure rarely has more than 26 panels.
  std::string s;
  for (std::size_t n = i + 1; n > 0; n = (n - 1) / 26)
    s.insert(s.begin(), char('a' + (n - 1) % 26));
  return "(" + s + ")";
}

std::string isoDate(std::int64_t seconds) {
  const auto t = static_cast<std::time_t>(seconds);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%S", &tm);
  return date;
}

int fontPixelsOf(const FigureSpec& spec) {
  return std::max(1, static_cast<int>(std::lround(spec.fontSize / 72.0 * spec.dpi)));
}

}  // namespace

int mmToPixels(double mm, double dpi) {
  return static_cast<int>(std::lround(mm / 25.4 * dpi));
}

FigureLayout layoutFigure(const FigureSpec& spec, int panelCount, double aspect) {
  FigureLayout l;
  const int n = std::max(1, panelCount);
  const int columns = spec.columns > 0 ? std::min(spec.columns, n) : n;
  const int rows = (n + columns - 1) / columns;
  const int m = mmToPixels(spec.margin, spec.dpi);
  const int g = mmToPixels(spec.gap, spec.dpi);
  const int gutter = spec.colorbar ? mmToPixels(spec.colorbarWidth, spec.dpi) : 0;
  l.width = mmToPixels(spec.width, spec.dpi);
  l.panelWidth = (l.width - 2 * m - gutter - (columns - 1) * g) / columns;
  l.panelHeight = static_cast<int>(std::lround(l.panelWidth * aspect));
  const bool titles = std::ranges::any_of(spec.panels, [](auto& p) { return !p.title.empty(); });
  l.header =
      spec.letters || titles ? static_cast<int>(std::lround(kHeaderEm * fontPixelsOf(spec))) : 0;
  if (l.panelWidth < kMinPanelPixels || l.panelHeight < kMinPanelPixels)
    throw scene::SceneError(spec.file.string() + ": figure: the panels would be " +
                            std::to_string(l.panelWidth) + " × " + std::to_string(l.panelHeight) +
                            " pixels; allowed: at least " + std::to_string(kMinPanelPixels) +
                            " (a wider figure, a higher dpi, fewer columns or smaller margins)");
  l.height = 2 * m + rows * (l.header + l.panelHeight) + (rows - 1) * g;
  for (int i = 0; i < n; ++i) {
    const int r = i / columns, c = i % columns;
    const int x = m + c * (l.panelWidth + g);
    const int y = m + r * (l.header + l.panelHeight + g) + l.header;
    l.panels.push_back({x, y, x + l.panelWidth, y + l.panelHeight});
    l.headers.push_back({x, y - l.header, x + l.panelWidth, y});
  }
  if (spec.colorbar)
    l.legend = PixelRect{l.width - m - gutter, m + l.header, l.width - m, l.height - m};
  return l;
}

std::vector<scene::Override> panelOverrides(const FigureSpec& spec, std::size_t i,
                                            const FigureLayout& layout,
                                            const std::optional<glm::dvec2>& colorRange) {
  std::vector<scene::Override> o = spec.panels.at(i).sets;
  o.push_back({"output.width", std::to_string(layout.panelWidth)});
  o.push_back({"output.height", std::to_string(layout.panelHeight)});
  o.push_back({"output.dpi", tomlFloat(spec.dpi)});
  if (spec.colorbar) o.push_back({"colorbar.enabled", "false"});
  if (colorRange)
    o.push_back({"glyphs.color_range",
                 "[" + tomlFloat(colorRange->x) + ", " + tomlFloat(colorRange->y) + "]"});
  return o;
}

glm::dvec2 sharedColorRange(const FigureSpec& spec, const FigureLayout& layout) {
  glm::dvec2 range(std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < spec.panels.size(); ++i) {
    const frame::PreparedFrame f = frame::prepareFrame(
        scene::loadScene(spec.panels[i].scene, panelOverrides(spec, i, layout, std::nullopt)));
    const glm::dvec2 r = f.resolved.glyphs.colorRange.value_or(glm::dvec2(0.0, 1.0));
    range.x = std::min({range.x, r.x, r.y});
    range.y = std::max({range.y, r.x, r.y});
  }
  return range;
}

FigureResult renderFigure(const FigureSpec& spec, const fs::path& output, int threads, bool quiet) {
  if (spec.panels.empty()) throw scene::SceneError(spec.file.string() + ": figure: no panels");
  const std::string ext = lowerExtension(output);
  const bool vector = ext == ".pdf" || ext == ".svg";
  if (!vector && ext != ".png" && ext != ".tif" && ext != ".tiff")
    throw scene::OutputError(output.string() +
                             ": a figure is written as .png, .tif, .tiff, .pdf or .svg");
  scene::checkFileWritable(output);

  FigureResult result;
  // The panels' aspect: the first panel's scene as it would render alone.
  double aspect = 1.0;
  if (spec.aspect) {
    aspect = *spec.aspect;
  } else {
    // At the figure's dpi: a scene with pt or mm sizes needs one to load.
    std::vector<scene::Override> sets = spec.panels[0].sets;
    sets.push_back({"output.dpi", tomlFloat(spec.dpi)});
    const scene::Scene first = scene::loadScene(spec.panels[0].scene, sets);
    aspect = static_cast<double>(first.output.height) / first.output.width;
  }
  const FigureLayout layout = layoutFigure(spec, static_cast<int>(spec.panels.size()), aspect);
  result.layout = layout;
  if (spec.shareColorRange) result.colorRange = sharedColorRange(spec, layout);

  std::vector<frame::PreparedFrame> frames;
  std::vector<fs::path> inputs{spec.file};
  for (std::size_t i = 0; i < spec.panels.size(); ++i) {
    frames.push_back(frame::prepareFrame(scene::loadScene(
        spec.panels[i].scene, panelOverrides(spec, i, layout, result.colorRange))));
    inputs.push_back(spec.panels[i].scene);
  }

  // The page's own overlays first (a bad font or legend fails before any render).
  annotate::OverlayList page;
  const int fontPx = fontPixelsOf(spec);
  for (std::size_t i = 0; i < spec.panels.size() && layout.header > 0; ++i) {
    const PixelRect band = layout.headers[i];
    int letterRight = 0;  // the letter's ink, which a long title moves right to clear
    if (spec.letters) {
      annotate::TextSpec t;
      t.text = letterOf(i);
      t.pixels = fontPx;
      t.color = kTextColor;
      t.corner = scene::Corner::TopLeft;
      auto letter = annotate::textOverlay(t, band.width(), band.height());
      letterRight = letter->bounds().x1;
      page.push_back(annotate::placedOverlay(std::move(letter), band));
    }
    if (!spec.panels[i].title.empty()) {
      annotate::TextSpec t;
      t.text = spec.panels[i].title;
      t.pixels = fontPx;
      t.color = kTextColor;
      t.center = glm::dvec2(band.width() / 2.0, band.height() / 2.0);
      auto title = annotate::textOverlay(t, band.width(), band.height());
      if (spec.letters && title->bounds().x0 < letterRight + fontPx / 2) {
        t.center.x += letterRight + fontPx / 2 - title->bounds().x0;
        title = annotate::textOverlay(t, band.width(), band.height());
      }
      page.push_back(annotate::placedOverlay(std::move(title), band));
    }
  }
  if (layout.legend) {
    scene::Scene s = frames[0].resolved;
    s.colorbar.enabled = true;
    std::optional<annotate::ColorbarSpec> legend = colorbarSpecFor(s);
    const PixelRect box = *layout.legend;
    const double shortSide = std::min(box.width(), box.height());
    legend->corner = scene::Corner::TopLeft;
    legend->orientation = scene::BarOrientation::Vertical;
    legend->margin = 0.0;
    legend->background = false;
    legend->length = kLegendLength;
    legend->thickness = std::clamp(mmToPixels(kLegendBarMm, spec.dpi) / shortSide, 1e-3, 0.5);
    legend->fontSize = std::clamp(fontPx / shortSide, 1e-3, 0.2);
    const glm::dvec2 range =
        result.colorRange.value_or(s.glyphs.colorRange.value_or(glm::dvec2(0.0, 1.0)));
    page.push_back(annotate::placedOverlay(
        annotate::colorbarOverlay(*legend, materials::Colormap::byName(s.glyphs.colormap), range.x,
                                  range.y, box.width(), box.height()),
        box));
  }

  RenderControl control;
  control.threads = threads;
  const int W = layout.width, H = layout.height;
  std::vector<std::uint8_t> rgba;  // the vector page's raster
  TileBuffer tile{{0, 0, W, H}, {}};
  if (vector) {
    rgba.assign(static_cast<std::size_t>(W) * H * 4, 255);
  } else {
    const PixelResult white{glm::vec4(1.0f), std::numeric_limits<float>::infinity(),
                            glm::vec3(0.0f), 1.0f, kBackgroundId};
    tile.pixels.assign(static_cast<std::size_t>(W) * H, white);
  }
  // One panel after another, each on every thread: a panel is one render like any other.
  annotate::OverlayList panelOverlays;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (!quiet) std::fprintf(stderr, "figure: panel %zu/%zu\n", i + 1, frames.size());
    const PixelRect at = layout.panels[i];
    if (vector) {
      VectorFigureParts parts = renderVectorFigureParts(frames[i], control);
      for (auto& w : parts.result.warnings) result.warnings.push_back(w);
      for (int y = 0; y < parts.height; ++y)
        std::copy_n(parts.rgba.begin() + static_cast<std::ptrdiff_t>(y) * parts.width * 4,
                    parts.width * 4,
                    rgba.begin() + (static_cast<std::ptrdiff_t>(at.y0 + y) * W + at.x0) * 4);
      for (auto& o : parts.overlays)
        panelOverlays.push_back(annotate::placedOverlay(std::move(o), at));
    } else {
      RenderResult r = renderFrame(frames[i], control);
      for (auto& w : r.warnings) result.warnings.push_back(w);
      for (int y = 0; y < r.film->height(); ++y)
        for (int x = 0; x < r.film->width(); ++x)
          tile.pixels[static_cast<std::size_t>(at.y0 + y) * W + at.x0 + x] = r.film->at(x, y);
    }
  }
  for (const auto& o : page)
    for (const std::string& w : o->warnings()) result.warnings.push_back(w);

  const std::int64_t timestamp = inputTimestamp(frames[0].resolved, inputs);
  if (vector) {
    for (auto& o : page) panelOverlays.push_back(std::move(o));
    const annotate::VectorFormat format =
        ext == ".svg" ? annotate::VectorFormat::Svg : annotate::VectorFormat::Pdf;
    scene::writeTextFile(output, annotate::vectorFigure(format, W, H, rgba, panelOverlays, spec.dpi,
                                                        isoDate(timestamp)));
    return result;
  }
  for (const auto& o : page) compositeOverlay(annotate::rasterizeOverlay(*o, W, H), tile);
  ImageFilm film(W, H);
  film.consume(tile);
  // Provenance: the figure file as the scene, each panel's resolved scene beside it.
  ImageMetadata meta;
  meta.version = kVersion;
  meta.sceneSha256 = sha256Hex(spec.text);
  meta.resolvedScene = spec.text;
  meta.seed = frames[0].resolved.seed;
  meta.timestamp = timestamp;
  meta.extra.push_back({kRendererKey, "figure"});
  for (std::size_t i = 0; i < frames.size(); ++i)
    meta.extra.push_back({"panel_" + letterOf(i).substr(1, letterOf(i).size() - 2),
                          scene::toToml(frames[i].resolved)});
  OutputOptions options;
  options.dpi = spec.dpi;
  writeImage(output, film, options, meta);
  return result;
}

}  // namespace gt::tracer
