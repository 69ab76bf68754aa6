#include "annotate/overlay.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <glib.h>

#include "annotate/colorbar.h"
#include "annotate/drawing.h"
#include "annotate/text.h"

namespace gt::annotate {
namespace {

using detail::TextInk;
using detail::TextSetter;

// Proportions in ems of the label font (the colorbar's, annotate/colorbar.cpp).
constexpr double kPaddingEm = 0.3;     // background box around the ink
constexpr double kLabelGapEm = 0.35;   // scale bar to its label; arrow tip to its label
constexpr double kLineEm = 0.08;       // leader and arrow line width
constexpr double kHeadPerSize = 0.16;  // arrowhead length, of the arrow's full length
constexpr double kBackgroundOpacity = 0.8;

void setSource(cairo_t* cr, const glm::dvec3& srgb, double alpha = 1.0) {
  cairo_set_source_rgba(cr, srgb.r, srgb.g, srgb.b, alpha);
}

PixelRect roundedOut(double x0, double y0, double x1, double y1) {
  return {static_cast<int>(std::floor(x0)), static_cast<int>(std::floor(y0)),
          static_cast<int>(std::ceil(x1)), static_cast<int>(std::ceil(y1))};
}

PixelRect unite(const PixelRect& a, const PixelRect& b) {
  if (a.area() <= 0) return b;
  if (b.area() <= 0) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

bool isLeft(scene::Corner c) {
  return c == scene::Corner::TopLeft || c == scene::Corner::BottomLeft;
}
bool isTop(scene::Corner c) {
  return c == scene::Corner::TopLeft || c == scene::Corner::TopRight;
}

// One line of text whose ink box is placed by the caller; the pen is on whole pixels.
struct SetText {
  std::string text;
  TextInk ink;
  double x = 0.0, baseline = 0.0;
  // Places the ink box's top-left corner at (left, top).
  void placeInk(double left, double top) {
    x = std::round(left - ink.x0);
    baseline = std::round(top - ink.y0);
  }
  double inkWidth() const { return ink.x1 - ink.x0; }
  double inkHeight() const { return ink.y1 - ink.y0; }
  // The ink box in image pixels.
  double left() const { return x + ink.x0; }
  double top() const { return baseline + ink.y0; }
  double right() const { return x + ink.x1; }
  double bottom() const { return baseline + ink.y1; }
};

void fillBox(cairo_t* cr, double x0, double y0, double x1, double y1) {
  setSource(cr, glm::dvec3(1.0), kBackgroundOpacity);
  cairo_rectangle(cr, x0, y0, x1 - x0, y1 - y0);
  cairo_fill(cr);
}

// ---- Text

class TextOverlay final : public Overlay {
 public:
  TextOverlay(const TextSpec& spec, int width, int height)
      : spec_(spec), setter_("", std::max(1, spec.pixels)) {
    set_.text = detail::printableText(spec.text);
    set_.ink = setter_.measure(set_.text);
    pad_ = std::ceil(kPaddingEm * spec.pixels);
    if (spec.corner) {
      const double inset = spec.margin + (spec.background ? pad_ : 0.0);
      const double left = isLeft(*spec.corner) ? inset : width - inset - set_.inkWidth();
      const double top = isTop(*spec.corner) ? inset : height - inset - set_.inkHeight();
      set_.placeInk(left, top);
    } else {
      set_.placeInk(spec.center.x - set_.inkWidth() / 2.0, spec.center.y - set_.inkHeight() / 2.0);
    }
  }
  PixelRect bounds() const override {
    const double pad = spec_.background ? pad_ : 0.0;
    PixelRect r =
        roundedOut(set_.left() - pad, set_.top() - pad, set_.right() + pad, set_.bottom() + pad);
    if (const std::optional<glm::dvec2> end = leaderEnd()) {
      const double w = lineWidth();
      r = unite(r, roundedOut(std::min(end->x, spec_.leaderTo->x) - w,
                              std::min(end->y, spec_.leaderTo->y) - w,
                              std::max(end->x, spec_.leaderTo->x) + w,
                              std::max(end->y, spec_.leaderTo->y) + w));
    }
    return r;
  }
  void draw(cairo_t* cr) const override {
    if (spec_.background)
      fillBox(cr, set_.left() - pad_, set_.top() - pad_, set_.right() + pad_, set_.bottom() + pad_);
    setSource(cr, spec_.color);
    if (const std::optional<glm::dvec2> end = leaderEnd()) {
      cairo_set_line_width(cr, lineWidth());
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      cairo_move_to(cr, end->x, end->y);
      cairo_line_to(cr, spec_.leaderTo->x, spec_.leaderTo->y);
      cairo_stroke(cr);
    }
    setter_.draw(cr, set_.text, set_.x, set_.baseline);
  }
  std::vector<PlacedString> strings() const override {
    return {{set_.text, set_.x, set_.baseline, setter_.pixelsPerEm()}};
  }
  std::vector<std::string> warnings() const override {
    if (!setter_.missingGlyphs()) return {};
    return {"annotate.text: " + setter_.family() + " has no glyph for some characters of \"" +
            set_.text + "\"; they are drawn as boxes"};
  }

 private:
  double lineWidth() const { return std::max(1.0, kLineEm * spec_.pixels); }
  // Where the leader leaves the label's box (padded) on the way to its point; none when the
  // point is inside the box.
  std::optional<glm::dvec2> leaderEnd() const {
    if (!spec_.leaderTo) return std::nullopt;
    const glm::dvec2 c{(set_.left() + set_.right()) / 2.0, (set_.top() + set_.bottom()) / 2.0};
    const glm::dvec2 half{(set_.right() - set_.left()) / 2.0 + pad_,
                          (set_.bottom() - set_.top()) / 2.0 + pad_};
    const glm::dvec2 d = *spec_.leaderTo - c;
    const double tx = d.x != 0.0 ? half.x / std::abs(d.x) : INFINITY;
    const double ty = d.y != 0.0 ? half.y / std::abs(d.y) : INFINITY;
    const double t = std::min(tx, ty);
    if (!(t < 1.0)) return std::nullopt;
    return c + t * d;
  }

  TextSpec spec_;
  mutable TextSetter setter_;  // caches layouts as it draws
  SetText set_;
  double pad_ = 0.0;
};

// ---- Scale bar

class ScalebarOverlay final : public Overlay {
 public:
  ScalebarOverlay(const ScalebarSpec& spec, int width, int height)
      : spec_(spec), setter_("", std::max(1, spec.pixels)) {
    set_.text = detail::printableText(spec.label);
    set_.ink = setter_.measure(set_.text);
    pad_ = std::ceil(kPaddingEm * spec.pixels);
    const double inset = spec.margin + (spec.background ? pad_ : 0.0);
    const double gap = set_.text.empty() ? 0.0 : std::round(kLabelGapEm * spec.pixels);
    const double labelHeight = set_.text.empty() ? 0.0 : set_.inkHeight();
    const double block = std::max(spec.barPixels, set_.inkWidth());
    const double blockLeft = isLeft(spec.corner) ? inset : width - inset - block;
    barX0_ = blockLeft + (block - spec.barPixels) / 2.0;
    if (isTop(spec.corner)) {
      barY0_ = inset;
      set_.placeInk(blockLeft + (block - set_.inkWidth()) / 2.0, barY0_ + spec.thickness + gap);
    } else {
      barY0_ = height - inset - spec.thickness;
      set_.placeInk(blockLeft + (block - set_.inkWidth()) / 2.0, barY0_ - gap - labelHeight);
    }
  }
  PixelRect bounds() const override {
    PixelRect r = roundedOut(barX0_, barY0_, barX0_ + spec_.barPixels, barY0_ + spec_.thickness);
    if (!set_.text.empty())
      r = unite(r, roundedOut(set_.left(), set_.top(), set_.right(), set_.bottom()));
    const int pad = spec_.background ? static_cast<int>(pad_) : 0;
    return {r.x0 - pad, r.y0 - pad, r.x1 + pad, r.y1 + pad};
  }
  void draw(cairo_t* cr) const override {
    if (spec_.background) {
      const PixelRect b = bounds();
      fillBox(cr, b.x0, b.y0, b.x1, b.y1);
    }
    setSource(cr, spec_.color);
    cairo_rectangle(cr, barX0_, barY0_, spec_.barPixels, spec_.thickness);
    cairo_fill(cr);
    setter_.draw(cr, set_.text, set_.x, set_.baseline);
  }
  std::vector<PlacedString> strings() const override {
    if (set_.text.empty()) return {};
    return {{set_.text, set_.x, set_.baseline, setter_.pixelsPerEm()}};
  }

 private:
  ScalebarSpec spec_;
  mutable TextSetter setter_;
  SetText set_;
  double pad_ = 0.0, barX0_ = 0.0, barY0_ = 0.0;
};

// ---- Orientation

class OrientationOverlay final : public Overlay {
 public:
  OrientationOverlay(const OrientationSpec& spec, int width, int height)
      : spec_(spec), setter_("", std::max(1, spec.pixels)) {
    // Room for a full-length arrow and its label on every side of the origin.
    const double reach = spec.size + (kLabelGapEm + 1.0) * spec.pixels;
    origin_.x = isLeft(spec.corner) ? spec.margin + reach : width - spec.margin - reach;
    origin_.y = isTop(spec.corner) ? spec.margin + reach : height - spec.margin - reach;
    reach_ = reach;
    std::stable_sort(spec_.arrows.begin(), spec_.arrows.end(),
                     [](const OrientationArrow& a, const OrientationArrow& b) {
                       return a.depth > b.depth;  // far ones first
                     });
    for (const OrientationArrow& a : spec_.arrows) {
      SetText t;
      t.text = detail::printableText(a.label);
      t.ink = setter_.measure(t.text);
      // The label's centre beyond the tip, along the arrow (at the origin for an arrow seen
      // end-on, which has no direction on the image).
      const double len = std::hypot(a.direction.x, a.direction.y);
      const glm::dvec2 unit = len > 1e-9 ? a.direction / len : glm::dvec2(0.0);
      const double beyond = kLabelGapEm * spec.pixels + std::max(t.inkWidth(), t.inkHeight()) / 2.0;
      const glm::dvec2 c = origin_ + a.direction * spec.size + unit * beyond;
      t.placeInk(c.x - t.inkWidth() / 2.0, c.y - t.inkHeight() / 2.0);
      labels_.push_back(std::move(t));
    }
  }
  PixelRect bounds() const override {
    return roundedOut(origin_.x - reach_, origin_.y - reach_, origin_.x + reach_,
                      origin_.y + reach_);
  }
  void draw(cairo_t* cr) const override {
    const double line = std::max(1.0, kLineEm * spec_.pixels);
    const double head = kHeadPerSize * spec_.size;
    for (std::size_t i = 0; i < spec_.arrows.size(); ++i) {
      const OrientationArrow& a = spec_.arrows[i];
      const glm::dvec2 tip = origin_ + a.direction * spec_.size;
      const double len = std::hypot(tip.x - origin_.x, tip.y - origin_.y);
      setSource(cr, a.color);
      if (len > head) {
        const glm::dvec2 u = (tip - origin_) / len;
        const glm::dvec2 n{-u.y, u.x};
        const glm::dvec2 base = tip - u * head;
        cairo_set_line_width(cr, line);
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
        cairo_move_to(cr, origin_.x, origin_.y);
        cairo_line_to(cr, base.x, base.y);
        cairo_stroke(cr);
        const glm::dvec2 l = base + n * (head * 0.4), r = base - n * (head * 0.4);
        cairo_move_to(cr, tip.x, tip.y);
        cairo_line_to(cr, l.x, l.y);
        cairo_line_to(cr, r.x, r.y);
        cairo_close_path(cr);
        cairo_fill(cr);
      } else {
        cairo_arc(cr, origin_.x, origin_.y, line * 1.5, 0.0, 2.0 * M_PI);  // end-on: a dot
        cairo_fill(cr);
      }
      setSource(cr, spec_.labelColor);
      setter_.draw(cr, labels_[i].text, labels_[i].x, labels_[i].baseline);
    }
  }
  std::vector<PlacedString> strings() const override {
    std::vector<PlacedString> out;
    for (const SetText& t : labels_)
      out.push_back({t.text, t.x, t.baseline, setter_.pixelsPerEm()});
    return out;
  }

 private:
  OrientationSpec spec_;
  mutable TextSetter setter_;
  std::vector<SetText> labels_;
  glm::dvec2 origin_{0.0};
  double reach_ = 0.0;
};

using detail::intersect;

void check(cairo_status_t status, const char* what) {
  detail::checkCairo(status, "annotate", what);
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

std::unique_ptr<const Overlay> textOverlay(const TextSpec& spec, int width, int height) {
  return std::make_unique<TextOverlay>(spec, width, height);
}
std::unique_ptr<const Overlay> scalebarOverlay(const ScalebarSpec& spec, int width, int height) {
  return std::make_unique<ScalebarOverlay>(spec, width, height);
}
std::unique_ptr<const Overlay> orientationOverlay(const OrientationSpec& spec, int width,
                                                  int height) {
  return std::make_unique<OrientationOverlay>(spec, width, height);
}

namespace {
class PlacedOverlay final : public Overlay {
 public:
  PlacedOverlay(std::unique_ptr<const Overlay> inner, PixelRect box)
      : inner_(std::move(inner)), box_(box) {}
  PixelRect bounds() const override {
    const PixelRect b = inner_->bounds();
    return {std::max(box_.x0, b.x0 + box_.x0), std::max(box_.y0, b.y0 + box_.y0),
            std::min(box_.x1, b.x1 + box_.x0), std::min(box_.y1, b.y1 + box_.y0)};
  }
  void draw(cairo_t* cr) const override {
    cairo_save(cr);
    cairo_rectangle(cr, box_.x0, box_.y0, box_.width(), box_.height());
    cairo_clip(cr);
    cairo_translate(cr, box_.x0, box_.y0);
    inner_->draw(cr);
    cairo_restore(cr);
  }
  std::vector<PlacedString> strings() const override {
    std::vector<PlacedString> out = inner_->strings();
    for (PlacedString& p : out) {
      p.x += box_.x0;
      p.baseline += box_.y0;
    }
    return out;
  }
  std::vector<std::string> warnings() const override { return inner_->warnings(); }

 private:
  std::unique_ptr<const Overlay> inner_;
  PixelRect box_;
};
}  // namespace

std::unique_ptr<const Overlay> placedOverlay(std::unique_ptr<const Overlay> inner, PixelRect box) {
  return std::make_unique<PlacedOverlay>(std::move(inner), box);
}

OverlayRaster rasterizeOverlay(const Overlay& overlay, int width, int height) {
  OverlayRaster raster;
  raster.rect = intersect(overlay.bounds(), PixelRect{0, 0, width, height});
  if (raster.rect.area() <= 0) return raster;
  raster.rgba = detail::rasterizeDrawing(
      raster.rect, [&](cairo_t* cr) { overlay.draw(cr); }, "annotate", "cannot draw an overlay");
  return raster;
}

std::string vectorFigure(VectorFormat format, int width, int height,
                         const std::vector<std::uint8_t>& rgba, const OverlayList& overlays,
                         std::optional<double> dpi, const std::string& date) {
  if (width <= 0 || height <= 0 ||
      rgba.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4)
    throw std::invalid_argument("vectorFigure: the image is not width x height x 4 bytes");
  // The render as Cairo's premultiplied ARGB32 (opaque images as RGB24: no soft mask).
  bool opaque = true;
  for (std::size_t i = 3; i < rgba.size() && opaque; i += 4) opaque = rgba[i] == 255;
  cairo_surface_t* image =
      cairo_image_surface_create(opaque ? CAIRO_FORMAT_RGB24 : CAIRO_FORMAT_ARGB32, width, height);
  check(cairo_surface_status(image), "cannot hold the image");
  cairo_surface_flush(image);
  unsigned char* data = cairo_image_surface_get_data(image);
  const int stride = cairo_image_surface_get_stride(image);
  for (int y = 0; y < height; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < width; ++x) {
      const std::uint8_t* p = &rgba[(static_cast<std::size_t>(y) * width + x) * 4];
      const unsigned a = p[3];
      const auto pre = [a](unsigned c) { return (c * a + 127) / 255; };
      row[x] = (a << 24) | (pre(p[0]) << 16) | (pre(p[1]) << 8) | pre(p[2]);
    }
  }
  cairo_surface_mark_dirty(image);

  const double scale = dpi ? scene::kPointsPerInch / *dpi : 1.0;  // pt per pixel
  std::string out;
  cairo_surface_t* surface = nullptr;
  if (format == VectorFormat::Pdf) {
    surface = cairo_pdf_surface_create_for_stream(detail::appendToString, &out, width * scale,
                                                  height * scale);
    cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATOR, "glyphtrace");
    if (!date.empty()) {
      cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATE_DATE, date.c_str());
      cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_MOD_DATE, date.c_str());
    }
  } else {
    surface = cairo_svg_surface_create_for_stream(detail::appendToString, &out, width * scale,
                                                  height * scale);
    cairo_svg_surface_restrict_to_version(surface, CAIRO_SVG_VERSION_1_1);
    cairo_svg_surface_set_document_unit(surface, CAIRO_SVG_UNIT_PT);
  }
  cairo_t* cr = cairo_create(surface);
  cairo_scale(cr, scale, scale);
  cairo_set_source_surface(cr, image, 0.0, 0.0);
  // Pixels stay pixels when a viewer zooms in: the render is data, not a photograph.
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_paint(cr);
  for (const auto& o : overlays) {
    cairo_save(cr);
    o->draw(cr);
    cairo_restore(cr);
  }
  const cairo_status_t drawn = cairo_status(cr);
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  const cairo_status_t written = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  cairo_surface_destroy(image);
  check(drawn, "cannot draw the figure");
  check(written, "cannot write the figure");
  if (format == VectorFormat::Pdf) return out;

  // Cairo 1.16 writes glyph outlines only: the strings go in as transparent <text> elements at
  // their pens (selectable, searchable; the outlines are what is seen), and into the <desc>.
  std::string texts, all;
  for (const auto& o : overlays) {
    for (const PlacedString& s : o->strings()) {
      if (s.text.empty()) continue;
      texts += "<text x=\"" + number(s.x * scale) + "\" y=\"" + number(s.baseline * scale) +
               "\" font-family=\"DejaVu Sans\" font-size=\"" + number(s.pixels * scale) + "\">" +
               detail::xmlEscaped(s.text) + "</text>\n";
      all += (all.empty() ? "" : "; ") + s.text;
    }
  }
  if (const std::size_t id = out.find("<g id=\"surface"); id != std::string::npos) {
    const std::size_t end = out.find('"', id + 7);
    if (end != std::string::npos) out.replace(id, end + 1 - id, "<g id=\"figure\"");
  }
  const std::size_t root = out.find("<svg");
  const std::size_t rootEnd = root == std::string::npos ? root : out.find('>', root);
  if (rootEnd == std::string::npos) throw ColorbarError("annotate: Cairo wrote no SVG element");
  out.insert(rootEnd + 1,
             "\n<desc>" + detail::xmlEscaped("glyphtrace figure; text: " + all) + "</desc>\n");
  const std::size_t close = out.rfind("</svg>");
  if (close == std::string::npos) throw ColorbarError("annotate: Cairo wrote no </svg>");
  out.insert(close, "<g id=\"text\" fill-opacity=\"0\">\n" + texts + "</g>\n");
  return out;
}

}  // namespace gt::annotate
