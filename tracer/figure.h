// Panel figures (`glyphtrace figure FIGURE.toml`): a grid of renders on one page the width of a
// journal column, each panel a scene file with overrides, lettered (a), (b), (c) …, with
// optional titles and one shared colour legend. docs/figures.md ("Panels") documents the file.
//
// Every panel is an ordinary render: its scene is loadScene(panel scene, overrides) where the
// overrides are the figure's `set`, the panel's `set` (or its `vary` value), then those the
// figure itself sets: output.width, output.height and output.dpi from the layout (so pt and mm
// sizes inside the panel come out at the figure's scale), colorbar.enabled = false under a
// shared legend, and glyphs.color_range under share_color_range. So each panel's pixels are
// exactly those of `glyphtrace render` of that scene with those overrides (tests/test_figure).
//
// Layout, in pixels at the figure's dpi, px(l mm) = round(l / 25.4 × dpi):
//   W = px(width), m = px(margin), g = px(gap), L = px(colorbar_width) with a legend, else 0
//   panel width  w = floor((W − 2m − L − (columns − 1) g) / columns)
//   panel height h = round(w × aspect)      (aspect: the first panel's output height / width)
//   header       t = round(1.6 × font_size pt × dpi / 72) with letters or titles, else 0
//   height       H = 2m + rows (t + h) + (rows − 1) g
//   panel (r, c) at x = m + c (w + g), y = m + r (t + h + g) + t; its letter and title are in
//   the header band above it; the legend in [W − m − L, W − m) × [m + t, H − m).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "annotate/overlay.h"
#include "scene/figure_file.h"

namespace gt::tracer {

using scene::FigureSpec;

// px(l mm) above.
int mmToPixels(double mm, double dpi);

struct FigureLayout {
  int width = 0, height = 0;
  int panelWidth = 0, panelHeight = 0, header = 0;
  std::vector<annotate::PixelRect> panels;   // the renders, in panel order
  std::vector<annotate::PixelRect> headers;  // the band above each, for its letter and title
  std::optional<annotate::PixelRect> legend;
};
// Throws scene::SceneError when the panels would be under 16 pixels wide or high.
FigureLayout layoutFigure(const FigureSpec& spec, int panelCount, double aspect);

// The overrides that make panel `i`'s scene (the order above); `colorRange` under
// share_color_range.
std::vector<scene::Override> panelOverrides(const FigureSpec& spec, std::size_t i,
                                            const FigureLayout& layout,
                                            const std::optional<glm::dvec2>& colorRange);

// The union of the panels' resolved glyphs.color_range (their scenes with the layout's
// overrides, before the shared range), i.e. [min lo, max hi].
glm::dvec2 sharedColorRange(const FigureSpec& spec, const FigureLayout& layout);

struct FigureResult {
  FigureLayout layout;
  std::optional<glm::dvec2> colorRange;  // the shared one, if any
  std::vector<std::string> warnings;
};

// Renders every panel, one after another, each on `threads` threads (0: all cores), and writes
// the page atomically: .png, .tif or .tiff (everything rasterised; the figure file and each
// panel's resolved scene in the metadata) or .pdf, .svg (the panels as embedded rasters; the
// letters, titles, legend and the panels' annotations as vector content). Throws
// scene::SceneError, scene::OutputError or annotate::ColorbarError; nothing is written then.
FigureResult renderFigure(const FigureSpec& spec, const std::filesystem::path& output,
                          int threads = 0, bool quiet = true);

}  // namespace gt::tracer
