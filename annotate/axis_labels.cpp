#include "annotate/axis_labels.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>

#include <glm/common.hpp>

#include "annotate/text.h"

namespace gt::annotate {

using detail::TextInk;
using detail::TextSetter;

glm::dvec2 labelPen(const AxisLabel& label, double inkX0, double inkY0, double inkX1,
                    double inkY1) {
  const glm::dvec2 d = label.anchorDirection;
  const double halfW = 0.5 * (inkX1 - inkX0);
  const double halfH = 0.5 * (inkY1 - inkY0);
  // The support distance of the box along d: the box then touches the anchor from d's side.
  const glm::dvec2 centre = label.pixel + d * (halfW * std::abs(d.x) + halfH * std::abs(d.y));
  return centre - glm::dvec2(0.5 * (inkX0 + inkX1), 0.5 * (inkY0 + inkY1));
}

namespace {

// Pens rounded to whole pixels, as text.h's glyph positions are: the ink boxes measured are then
// exactly the drawn ones.
glm::dvec2 roundedPen(TextSetter& text, const AxisLabel& label, TextInk* inkOut = nullptr) {
  const std::string printable = detail::printableText(label.text);
  const TextInk ink = text.measure(printable);
  if (inkOut != nullptr) *inkOut = ink;
  return glm::round(labelPen(label, ink.x0, ink.y0, ink.x1, ink.y1));
}

}  // namespace

namespace {

// One label: its pen rounded as roundedPen's, its ink box one pixel wider for antialiasing.
class AxisLabelOverlay final : public Overlay {
 public:
  AxisLabelOverlay(std::shared_ptr<TextSetter> text, const AxisLabel& label,
                   const AxisLabelStyle& style, bool reportsWarnings)
      : text_(std::move(text)),
        color_(style.color),
        printable_(detail::printableText(label.text)),
        reportsWarnings_(reportsWarnings) {
    pen_ = roundedPen(*text_, label, &ink_);
  }
  PixelRect bounds() const override {
    if (ink_.empty()) return {};
    return {static_cast<int>(std::floor(pen_.x + ink_.x0 - 1.0)),
            static_cast<int>(std::floor(pen_.y + ink_.y0 - 1.0)),
            static_cast<int>(std::ceil(pen_.x + ink_.x1 + 1.0)),
            static_cast<int>(std::ceil(pen_.y + ink_.y1 + 1.0))};
  }
  void draw(cairo_t* cr) const override {
    cairo_set_source_rgb(cr, color_.r, color_.g, color_.b);
    text_->draw(cr, printable_, pen_.x, pen_.y);
  }
  std::vector<PlacedString> strings() const override {
    return {{printable_, pen_.x, pen_.y, text_->pixelsPerEm()}};
  }
  std::vector<std::string> warnings() const override {
    if (!reportsWarnings_ || !text_->missingGlyphs()) return {};
    return {"context.axes: the font " + text_->family() +
            " lacks some characters of the labels; they are drawn as boxes"};
  }

 private:
  std::shared_ptr<TextSetter> text_;  // shared by the axes' labels: an overlay list is drawn
                                      // by one thread at a time
  glm::vec3 color_;
  std::string printable_;
  TextInk ink_;
  glm::dvec2 pen_{0.0};
  bool reportsWarnings_ = false;
};

}  // namespace

OverlayList axisLabelOverlays(const std::vector<AxisLabel>& labels, const AxisLabelStyle& style) {
  OverlayList out;
  if (labels.empty()) return out;
  const auto text = std::make_shared<TextSetter>(style.font, style.fontPixels);
  for (const AxisLabel& label : labels)
    out.push_back(std::make_unique<AxisLabelOverlay>(text, label, style, out.empty()));
  return out;
}

void drawAxisLabels(cairo_t* cr, const std::vector<AxisLabel>& labels,
                    const AxisLabelStyle& style) {
  for (const auto& overlay : axisLabelOverlays(labels, style)) overlay->draw(cr);
}

}  // namespace gt::annotate
