// `glyphtrace gallery`: every glyph shape × every texture in one figure, with halos and AO, in
// the spirit of the thesis's Table 6.1.
#pragma once

#include <optional>
#include <string>

namespace gt::tools {

struct GalleryOptions {
  std::string output = "docs/gallery.png";
  int cell = 240;  // pixels per cell side
  int samples = 16;
  int aoSamples = 16;
  int threads = 0;
  bool quiet = false;
};

int runGallery(const GalleryOptions& options);

}  // namespace gt::tools
