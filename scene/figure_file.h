// Figure files (`glyphtrace figure FIGURE.toml`, tracer/figure.h renders them): the [figure]
// table and its [[figure.panel]]s, read and checked here, where the scene files' TOML reader is
// (toml++ stays inside scene/: scene/CMakeLists.txt says why). docs/figures.md ("Panels")
// documents every key.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "scene/scene_parser.h"

namespace gt::scene {

struct FigurePanel {
  std::filesystem::path scene;  // absolute, or relative to the working folder
  std::string title;
  std::vector<Override> sets;  // the figure's `set`, then the panel's own
};

struct FigureSpec {
  std::filesystem::path file;  // the figure file ("" for one parsed from memory)
  std::string text;            // its text, kept for the image's provenance
  double width = 183.0;        // mm
  double dpi = 300.0;
  double margin = 2.0;  // mm, around the page
  double gap = 3.0;     // mm, between panels
  int columns = 0;      // 0: every panel in one row
  bool letters = true;
  double fontSize = 9.0;  // pt, letters and titles
  bool shareColorRange = false;
  bool colorbar = false;         // one shared legend in a gutter at the right
  double colorbarWidth = 22.0;   // mm, the gutter
  std::optional<double> aspect;  // panel height / width; default: the first panel's scene
  std::filesystem::path output;  // "" if the file names none
  std::vector<FigurePanel> panels;
};

// Reads a figure file; relative scene and output paths are taken from its folder. Throws
// scene::SceneError naming file:line:col and the key, with "did you mean" for unknown keys.
FigureSpec loadFigure(const std::filesystem::path& file);
FigureSpec parseFigure(const std::string& text, const std::filesystem::path& file);

}  // namespace gt::scene
