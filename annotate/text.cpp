#include "annotate/text.h"

#include <filesystem>
#include <mutex>

#include <cairo.h>
#include <fontconfig/fontconfig.h>
#include <glib.h>
#include <pango/pangocairo.h>
#include <pango/pangofc-fontmap.h>

#include "annotate/colorbar.h"

namespace gt::annotate::detail {
namespace {

constexpr const char* kDejaVuSans = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

struct FontSource {
  FcConfig* config = nullptr;  // kept for the process: Pango font maps reference it
  std::string family;
};

// The private configuration of one font file (see the header), made once per file.
const FontSource& fontSource(const std::string& requested) {
  static std::mutex mutex;
  static std::map<std::string, FontSource> sources;
  const std::string file = requested.empty() ? std::string(kDejaVuSans) : requested;
  const std::lock_guard lock(mutex);
  if (auto it = sources.find(file); it != sources.end()) return it->second;

  const std::string advice = requested.empty()
                                 ? "install fonts-dejavu-core (scripts/install-deps.sh)"
                                 : "give a TrueType or OpenType font file";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw ColorbarError("colorbar: the font " + file + " is missing; " + advice);
  FcConfig* config = FcConfigCreate();
  FcChar8* family = nullptr;
  const FcFontSet* fonts = nullptr;
  const bool loaded =
      config != nullptr &&
      FcConfigAppFontAddFile(config, reinterpret_cast<const FcChar8*>(file.c_str())) &&
      (fonts = FcConfigGetFonts(config, FcSetApplication)) != nullptr && fonts->nfont > 0 &&
      FcPatternGetString(fonts->fonts[0], FC_FAMILY, 0, &family) == FcResultMatch;
  if (!loaded) {
    if (config != nullptr) FcConfigDestroy(config);
    throw ColorbarError("colorbar: the font " + file + " cannot be loaded; " + advice);
  }
  return sources.emplace(file, FontSource{config, reinterpret_cast<const char*>(family)})
      .first->second;
}

}  // namespace

std::string printableText(std::string_view utf8) {
  gchar* valid = g_utf8_make_valid(utf8.data(), static_cast<gssize>(utf8.size()));
  std::string out;
  for (const gchar* p = valid; *p != '\0'; p = g_utf8_next_char(p)) {
    const gunichar c = g_utf8_get_char(p);
    const GUnicodeType type = g_unichar_type(c);
    if (type == G_UNICODE_CONTROL || type == G_UNICODE_LINE_SEPARATOR ||
        type == G_UNICODE_PARAGRAPH_SEPARATOR) {
      out += ' ';
    } else {
      out.append(p, static_cast<std::size_t>(g_utf8_next_char(p) - p));
    }
  }
  g_free(valid);
  return out;
}

TextSetter::TextSetter(const std::string& fontFile, int pixelsPerEm) : pixelsPerEm_(pixelsPerEm) {
  const FontSource& source = fontSource(fontFile);
  family_ = source.family;
  fontMap_ = pango_cairo_font_map_new_for_font_type(CAIRO_FONT_TYPE_FT);
  if (fontMap_ == nullptr || !PANGO_IS_FC_FONT_MAP(fontMap_)) {
    if (fontMap_ != nullptr) g_object_unref(fontMap_);
    throw ColorbarError("colorbar: this Pango has no FreeType font map");
  }
  pango_fc_font_map_set_config(PANGO_FC_FONT_MAP(fontMap_), source.config);
  // Pango 1.50 starts a thread ("[pango] FcInit") that loads the system font configuration
  // when its first font map is made, and nothing we call later waits for it. A process that
  // exits while it runs (a small render is done in less time) can crash in libc, or in
  // LeakSanitizer's stop-the-world, after its image is written. Listing the families waits for
  // that thread (ensure_families), so it is over before any legend is drawn.
  PangoFontFamily** families = nullptr;
  int familyCount = 0;
  pango_font_map_list_families(fontMap_, &families, &familyCount);
  g_free(families);
  context_ = pango_font_map_create_context(fontMap_);

  cairo_font_options_t* options = cairo_font_options_create();
  cairo_font_options_set_antialias(options, CAIRO_ANTIALIAS_GRAY);
  cairo_font_options_set_subpixel_order(options, CAIRO_SUBPIXEL_ORDER_RGB);  // unused in grey
  cairo_font_options_set_hint_style(options, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_hint_metrics(options, CAIRO_HINT_METRICS_OFF);
  pango_cairo_context_set_font_options(context_, options);
  cairo_font_options_destroy(options);
  pango_context_set_round_glyph_positions(context_, TRUE);
  pango_context_set_language(context_, pango_language_from_string("en"));
  pango_context_set_base_dir(context_, PANGO_DIRECTION_LTR);

  PangoFontDescription* font = pango_font_description_new();
  pango_font_description_set_family(font, family_.c_str());
  pango_font_description_set_style(font, PANGO_STYLE_NORMAL);
  pango_font_description_set_weight(font, PANGO_WEIGHT_NORMAL);
  pango_font_description_set_stretch(font, PANGO_STRETCH_NORMAL);
  pango_font_description_set_absolute_size(font, static_cast<double>(pixelsPerEm) * PANGO_SCALE);
  pango_context_set_font_description(context_, font);
  pango_font_description_free(font);
}

TextSetter::~TextSetter() {
  for (auto& [text, layout] : layouts_) g_object_unref(layout);
  if (context_ != nullptr) g_object_unref(context_);
  if (fontMap_ != nullptr) g_object_unref(fontMap_);
}

PangoLayout* TextSetter::layoutOf(const std::string& text) {
  if (auto it = layouts_.find(text); it != layouts_.end()) return it->second;
  PangoLayout* layout = pango_layout_new(context_);
  pango_layout_set_text(layout, text.c_str(), static_cast<int>(text.size()));
  if (pango_layout_get_unknown_glyphs_count(layout) > 0) missingGlyphs_ = true;
  return layouts_.emplace(text, layout).first->second;
}

TextInk TextSetter::measure(const std::string& text) {
  if (text.empty()) return {};
  PangoRectangle ink, logical;
  pango_layout_line_get_extents(pango_layout_get_line_readonly(layoutOf(text), 0), &ink, &logical);
  constexpr double kScale = PANGO_SCALE;
  TextInk out{ink.x / kScale, ink.y / kScale, (ink.x + ink.width) / kScale,
              (ink.y + ink.height) / kScale, logical.width / kScale};
  if (ink.width <= 0 || ink.height <= 0) out.x0 = out.y0 = out.x1 = out.y1 = 0.0;  // blank
  return out;
}

void TextSetter::draw(cairo_t* cr, const std::string& text, double x, double baseline) {
  if (text.empty()) return;
  cairo_move_to(cr, x, baseline);
  pango_cairo_show_layout_line(cr, pango_layout_get_line_readonly(layoutOf(text), 0));
}

}  // namespace gt::annotate::detail
