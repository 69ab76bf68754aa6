#include "tracer/colorbar.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <optional>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/strutil.h>

namespace gt::tracer {
namespace {

// ---- Limits of the spec (the ranges the header's table documents)
constexpr double kMaxThickness = 0.5;
constexpr double kMaxFontSize = 0.2;
constexpr double kMaxMargin = 0.5;
constexpr int kMinTickCount = 2;
constexpr int kMaxTickCount = 20;
constexpr int kMaxTargetTicks = 50;  // niceTicks' own clamp, looser than the spec's

// ---- Tick selection
constexpr std::array<int, 3> kNiceMantissas = {5, 2, 1};  // tried largest step first
// Steps from 10^(top) down to 10^(top - kDecadesSearched) cover 1 to ~1000 ticks of any span.
constexpr int kDecadesSearched = 3;
// A step finer than this fraction of the largest |end| would need more than double's ~16
// significant digits to tell its ticks apart (and indices beyond int64's exact range).
constexpr double kMaxTicksPerMagnitude = 1e15;
// Ticks beyond this many are never useful and bound the work for absurd targets.
constexpr std::int64_t kMaxTicksGenerated = 1000;

// ---- Labels
// Plain notation while the largest |tick| has a decimal exponent in this closed range.
constexpr int kPlainMinExponent = -3;
constexpr int kPlainMaxExponent = 4;
constexpr int kMaxPrintfField = 60;  // width or precision: beyond this a label is nonsense
constexpr std::size_t kLabelBuffer = 128;

// ---- Geometry, in ems of the label font (matplotlib's proportions for 10 pt text)
constexpr double kOutlineEm = 0.08;    // axes linewidth 0.8 pt
constexpr double kTickEm = 0.35;       // major tick length 3.5 pt
constexpr double kLabelGapEm = 0.25;   // tick to label
constexpr double kTitleGapEm = 0.45;   // title to the bar or the labels
constexpr double kPaddingEm = 0.5;     // background box around the content
constexpr double kLabelClearEm = 0.4;  // the least gap between neighbouring labels
constexpr double kSuperscriptScale = 0.7;
constexpr double kSuperscriptRiseEm = 0.36;
constexpr int kMinFontPixels = 10;  // DejaVu Sans stays readable down to about here
constexpr int kMinThicknessPixels = 6;
constexpr int kMinLengthPixels = 40;
constexpr int kMinTickPixels = 2;

constexpr int kSvgGradientStops = 256;

constexpr const char* kDejaVuPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
constexpr const char* kDejaVuName = "DejaVuSans";

constexpr char32_t kMinusSign = U'\u2212';
constexpr char32_t kReplacement = U'\uFFFD';

bool isVertical(const ColorbarSpec& s) {
  return s.orientation == ColorbarOrientation::Vertical;
}

int roundPx(double v) {
  return static_cast<int>(std::lround(v));
}

TileRect unite(const TileRect& a, const TileRect& b) {
  if (a.area() <= 0) return b;
  if (b.area() <= 0) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

TileRect intersect(const TileRect& a, const TileRect& b) {
  TileRect r{std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1),
             std::min(a.y1, b.y1)};
  if (r.x1 < r.x0) r.x1 = r.x0;
  if (r.y1 < r.y0) r.y1 = r.y0;
  return r;
}

TileRect offset(const TileRect& r, int dx, int dy) {
  return {r.x0 + dx, r.y0 + dy, r.x1 + dx, r.y1 + dy};
}

// ---- UTF-8

std::u32string decodeUtf8(std::string_view s) {
  std::u32string out;
  std::size_t i = 0;
  while (i < s.size()) {
    const auto b0 = static_cast<unsigned char>(s[i]);
    int extra = 0;
    char32_t cp = 0;
    if (b0 < 0x80) {
      cp = b0;
    } else if ((b0 & 0xE0) == 0xC0) {
      extra = 1;
      cp = b0 & 0x1F;
    } else if ((b0 & 0xF0) == 0xE0) {
      extra = 2;
      cp = b0 & 0x0F;
    } else if ((b0 & 0xF8) == 0xF0) {
      extra = 3;
      cp = b0 & 0x07;
    } else {
      out.push_back(kReplacement);
      ++i;
      continue;
    }
    bool ok = true;
    for (int k = 1; ok && k <= extra; ++k) {
      if (i + k >= s.size()) {
        ok = false;
        break;
      }
      const auto b = static_cast<unsigned char>(s[i + k]);
      if ((b & 0xC0) != 0x80) {
        ok = false;
        break;
      }
      cp = (cp << 6) | (b & 0x3F);
    }
    if (!ok || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) {
      out.push_back(kReplacement);
      ++i;
      continue;
    }
    out.push_back(cp);
    i += static_cast<std::size_t>(extra) + 1;
  }
  return out;
}

void appendUtf8(std::string& out, char32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// The ASCII character a superscript code point raises, or 0.
char superscriptBase(char32_t cp) {
  switch (cp) {
    case U'\u00B9':
      return '1';
    case U'\u00B2':
      return '2';
    case U'\u00B3':
      return '3';
    case U'\u2070':
      return '0';
    case U'\u207A':
      return '+';
    case U'\u207B':
      return '-';
    default:
      break;
  }
  if (cp >= U'\u2074' && cp <= U'\u2079') return static_cast<char>('4' + (cp - U'\u2074'));
  return 0;
}

char32_t superscriptOf(char c) {
  switch (c) {
    case '1':
      return U'\u00B9';
    case '2':
      return U'\u00B2';
    case '3':
      return U'\u00B3';
    case '-':
      return U'\u207B';
    case '+':
      return U'\u207A';
    default:
      return U'\u2070' + static_cast<char32_t>(c - '0');
  }
}

// ---- Text as runs

// OIIO 2.4 draws ASCII only (see the header), so text is split into runs it can draw: plain text,
// superscripts (drawn smaller and raised) and minus signs (built from the '+' glyph, which in
// DejaVu Sans is the minus sign crossed by a stem).
struct Run {
  std::string text;  // UTF-8; ASCII unless the renderer decodes UTF-8
  bool superscript = false;
  bool minus = false;  // one minus sign; `text` unused
};
using Runs = std::vector<Run>;

struct TypesetOptions {
  bool hyphenIsMinus = false;  // labels: '-' is arithmetic
  bool asciiOnly = false;      // the raster, when OIIO mangles multi-byte characters
};

Runs typeset(std::string_view utf8, const TypesetOptions& options, bool* replaced) {
  Runs runs;
  auto push = [&](std::string_view piece, bool super, bool minus) {
    if (!minus && !runs.empty() && !runs.back().minus && runs.back().superscript == super) {
      runs.back().text += piece;
      return;
    }
    runs.push_back({std::string(piece), super, minus});
  };
  for (char32_t cp : decodeUtf8(utf8)) {
    if (cp == kMinusSign || (options.hyphenIsMinus && cp == U'-')) {
      push("", false, true);
      continue;
    }
    if (const char base = superscriptBase(cp)) {
      if (base == '-') {
        push("", true, true);
      } else {
        push(std::string(1, base), true, false);
      }
      continue;
    }
    if (cp < 0x20 || cp == 0x7F) {  // a newline would start a second line in render_text
      push(" ", false, false);
      continue;
    }
    if (cp < 0x80) {
      push(std::string(1, static_cast<char>(cp)), false, false);
      continue;
    }
    if (options.asciiOnly) {
      if (replaced) *replaced = true;
      push("?", false, false);
      continue;
    }
    std::string bytes;
    appendUtf8(bytes, cp);
    push(bytes, false, false);
  }
  return runs;
}

// ---- Text engines

// An ink box relative to the pen origin on the baseline (y grows downward), plus the advance.
struct Ink {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int advance = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
};

Ink uniteInk(const Ink& a, const Ink& b) {
  if (a.empty()) return {b.x0, b.y0, b.x1, b.y1, a.advance};
  if (b.empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1),
          a.advance};
}

struct SizedRun {
  const Run* run;
  int px;
  int penX;  // relative to the text's origin
  int rise;  // baseline shift, negative = up
};

class TextEngine {
 public:
  virtual ~TextEngine() = default;
  // Ink and advance of one run at `px` pixels per em, pen at 0.
  virtual Ink measureRun(const Run& run, int px) = 0;

  std::vector<SizedRun> place(const Runs& runs, int px) {
    std::vector<SizedRun> placed;
    int pen = 0;
    const int superPx = std::max(1, roundPx(kSuperscriptScale * px));
    const int rise = -roundPx(kSuperscriptRiseEm * px);
    for (const Run& r : runs) {
      const int size = r.superscript ? superPx : px;
      placed.push_back({&r, size, pen, r.superscript ? rise : 0});
      pen += measureRun(r, size).advance;
    }
    return placed;
  }

  Ink measure(const Runs& runs, int px) {
    Ink total;
    for (const SizedRun& s : place(runs, px)) {
      const Ink ink = measureRun(*s.run, s.px);
      total =
          uniteInk(total, {ink.x0 + s.penX, ink.y0 + s.rise, ink.x1 + s.penX, ink.y1 + s.rise, 0});
      total.advance = s.penX + ink.advance;
    }
    return total;
  }
};

// DejaVu Sans's advance widths for printable ASCII (' ' to '~'), in font units, measured
// through OIIO at 2048 pixels per em (one pixel per unit, so hinting cannot round them). The SVG
// is laid out with these and no font file: the viewer sets the text itself, and only the size
// of the legend box depends on them.
constexpr int kDejaVuUnitsPerEm = 2048;
constexpr std::array<int, 95> kDejaVuAdvances = {
    651,  821,  942,  1716, 1303, 1946, 1597, 563,  799,  799,  1024, 1716, 651,  739,  651,  690,
    1303, 1303, 1303, 1303, 1303, 1303, 1303, 1303, 1303, 1303, 690,  690,  1716, 1716, 1716, 1087,
    2048, 1401, 1405, 1430, 1577, 1294, 1178, 1587, 1540, 604,  604,  1343, 1141, 1767, 1532, 1612,
    1235, 1612, 1423, 1300, 1251, 1499, 1401, 2025, 1403, 1251, 1403, 799,  690,  799,  1716, 1024,
    1024, 1255, 1300, 1126, 1300, 1260, 721,  1300, 1298, 569,  569,  1186, 569,  1995, 1298, 1253,
    1300, 1300, 842,  1067, 803,  1298, 1212, 1675, 1212, 1212, 1075, 1303, 690,  1303, 1716};
constexpr int kDejaVuTypicalAdvance = 1260;  // 'e': for characters outside the table
constexpr int kDejaVuMinusAdvance = 1716;    // U+2212, as wide as '+'
constexpr double kDejaVuAscentEm = 0.76;     // 'd', 'l', '|'
constexpr double kDejaVuDescentEm = 0.236;   // 'p', '|', '('

class DejaVuMetricsEngine final : public TextEngine {
 public:
  Ink measureRun(const Run& run, int px) override {
    long units = 0;
    bool descender = false;
    if (run.minus) {
      units = kDejaVuMinusAdvance;
    } else {
      for (char32_t cp : decodeUtf8(run.text)) {
        const bool ascii = cp >= U' ' && cp <= U'~';
        units += ascii ? kDejaVuAdvances[cp - U' '] : kDejaVuTypicalAdvance;
        descender = descender ||
                    std::u32string_view(U"|()[]{}/,;gjpqy").find(cp) != std::u32string_view::npos;
      }
    }
    const int width = roundPx(static_cast<double>(units) * px / kDejaVuUnitsPerEm);
    return {0, -roundPx(kDejaVuAscentEm * px), width,
            descender ? roundPx(kDejaVuDescentEm * px) : 0, width};
  }
};

// Whether this OIIO decodes multi-byte UTF-8 (2.4's decoder keeps only the last byte's bits).
bool oiioDecodesUtf8() {
  static const bool works = [] {
    std::vector<std::uint32_t> cps;
    OIIO::Strutil::utf8_to_unicode("\xC3\x97", cps);  // U+00D7
    return cps.size() == 1 && cps[0] == 0xD7;
  }();
  return works;
}

class OiioTextEngine final : public TextEngine {
 public:
  explicit OiioTextEngine(std::string font) : font_(std::move(font)) {}

  Ink measureRun(const Run& run, int px) override {
    const auto key = std::make_pair(run.minus ? std::string("\x01minus") : run.text, px);
    if (auto it = cache_.find(key); it != cache_.end()) return it->second;
    Ink ink = run.minus ? measureMinus(px) : measureText(run.text, px);
    cache_.emplace(key, ink);
    return ink;
  }

  void draw(OIIO::ImageBuf& coverage, int x, int baseline, const Runs& runs, int px) {
    for (const SizedRun& s : place(runs, px)) {
      const int penX = x + s.penX;
      const int y = baseline + s.rise;
      if (s.run->minus) {
        drawMinus(coverage, penX, y, s.px);
      } else {
        // render_text trips an assertion in OIIO's iterators when the text misses the image
        // entirely, and has nothing to draw for blank text: both are skipped. Its own box is
        // one pixel larger than the ink (measureText), hence the widening.
        const Ink ink = measureRun(*s.run, s.px);
        const OIIO::ROI dst = coverage.roi();
        const bool visible = !ink.empty() && penX + ink.x1 + 1 > dst.xbegin &&
                             penX + ink.x0 < dst.xend && y + ink.y1 + 1 > dst.ybegin &&
                             y + ink.y0 < dst.yend;
        if (!visible) continue;
        const float white = 1.0f;
        if (!OIIO::ImageBufAlgo::render_text(coverage, penX, y, s.run->text, s.px, font_,
                                             {&white, 1})) {
          throw ColorbarError("colorbar: cannot draw text '" + s.run->text +
                              "': " + coverage.geterror());
        }
      }
    }
  }

 private:
  // text_size's box is one pixel wider and taller than the ink: its xend and yend lie one past
  // the ink's exclusive ends (the glyphs render inside the box less that pixel).
  Ink measureText(const std::string& text, int px) {
    Ink ink;
    if (text.find_first_not_of(' ') != std::string::npos) {
      const OIIO::ROI r = OIIO::ImageBufAlgo::text_size(text, px, font_);
      if (r.defined()) ink = {r.xbegin, r.ybegin, r.xend - 1, r.yend - 1, 0};
    }
    ink.advance = advance(text, px);
    return ink;
  }

  // text_size reports no advance: it is where a following glyph moves to.
  int advance(const std::string& text, int px) {
    static constexpr const char* kProbe = "|";
    const OIIO::ROI withProbe = OIIO::ImageBufAlgo::text_size(text + kProbe, px, font_);
    const OIIO::ROI probe = OIIO::ImageBufAlgo::text_size(kProbe, px, font_);
    if (!withProbe.defined() || !probe.defined()) return 0;
    return withProbe.xend - probe.xend;
  }

  // The minus sign as the '+' glyph's bar: each row of the middle half, where the stem is, takes
  // the coverage the row has in the bar's left arm, so the stem vanishes and the bar's
  // anti-aliased edges stay.
  const std::vector<float>& minusBitmap(int px, Ink& ink) {
    auto it = minus_.find(px);
    if (it == minus_.end()) {
      Ink plus = measureText("+", px);
      MinusGlyph glyph{plus, {}};
      const int w = plus.x1 - plus.x0;
      const int h = plus.y1 - plus.y0;
      if (w > 0 && h > 0) {
        OIIO::ImageBuf buf(OIIO::ImageSpec(
            OIIO::ROI(plus.x0, plus.x1, plus.y0, plus.y1, 0, 1, 0, 1), OIIO::TypeDesc::FLOAT));
        OIIO::ImageBufAlgo::zero(buf);
        const float white = 1.0f;
        OIIO::ImageBufAlgo::render_text(buf, 0, 0, "+", px, font_, {&white, 1});
        glyph.coverage.assign(static_cast<std::size_t>(w) * h, 0.0f);
        const int armColumn = w / 4;
        bool any = false;
        int rowMin = h, rowMax = -1;
        for (int j = 0; j < h; ++j) {
          float arm = 0.0f;
          buf.getpixel(plus.x0 + armColumn, plus.y0 + j, &arm, 1);
          for (int i = 0; i < w; ++i) {
            float v = 0.0f;
            buf.getpixel(plus.x0 + i, plus.y0 + j, &v, 1);
            const bool middle = i >= armColumn && i < w - armColumn;
            const float out = middle ? arm : v;
            glyph.coverage[static_cast<std::size_t>(j) * w + i] = out;
            if (out > 0.0f) {
              any = true;
              rowMin = std::min(rowMin, j);
              rowMax = std::max(rowMax, j);
            }
          }
        }
        if (any) {
          glyph.ink.y0 = plus.y0 + rowMin;
          glyph.ink.y1 = plus.y0 + rowMax + 1;
        }
      }
      it = minus_.emplace(px, std::move(glyph)).first;
    }
    ink = it->second.ink;
    return it->second.coverage;
  }

  Ink measureMinus(int px) {
    Ink ink;
    minusBitmap(px, ink);
    return ink;
  }

  void drawMinus(OIIO::ImageBuf& coverage, int x, int y, int px) {
    Ink ink;
    const std::vector<float>& bitmap = minusBitmap(px, ink);
    const Ink plus = measureText("+", px);
    const int w = plus.x1 - plus.x0;
    const OIIO::ROI dst = coverage.roi();
    for (int j = 0; j < plus.y1 - plus.y0; ++j) {
      const int yy = y + plus.y0 + j;
      if (yy < dst.ybegin || yy >= dst.yend) continue;
      for (int i = 0; i < w; ++i) {
        const int xx = x + plus.x0 + i;
        if (xx < dst.xbegin || xx >= dst.xend) continue;
        const float a = bitmap[static_cast<std::size_t>(j) * w + i];
        if (a <= 0.0f) continue;
        float c = 0.0f;
        coverage.getpixel(xx, yy, &c, 1);
        c = a + c * (1.0f - a);
        coverage.setpixel(xx, yy, &c, 1);
      }
    }
  }

  struct MinusGlyph {
    Ink ink;
    std::vector<float> coverage;  // over the '+' ink box, row-major
  };
  std::string font_;
  std::map<std::pair<std::string, int>, Ink> cache_;
  std::map<int, MinusGlyph> minus_;
};

// The first font OIIO can open: spec.font if given (no fallback: the user asked for it), else
// DejaVu Sans by path, then by name.
std::string resolveFont(const std::string& requested) {
  static std::mutex mutex;
  static std::map<std::string, std::string> resolved;
  const std::lock_guard lock(mutex);
  if (auto it = resolved.find(requested); it != resolved.end()) return it->second;

  std::vector<std::string> candidates;
  if (!requested.empty()) {
    candidates.push_back(requested);
  } else {
    std::error_code ec;
    if (std::filesystem::is_regular_file(kDejaVuPath, ec)) candidates.emplace_back(kDejaVuPath);
    candidates.emplace_back(kDejaVuName);
  }
  constexpr int kProbePixels = 16;
  for (const std::string& c : candidates) {
    if (OIIO::ImageBufAlgo::text_size("0", kProbePixels, c).defined()) {
      resolved.emplace(requested, c);
      return c;
    }
  }
  std::string tried;
  if (requested.empty()) tried = std::string(kDejaVuPath) + " (";
  if (requested.empty()) {
    std::error_code ec;
    tried += std::filesystem::exists(kDejaVuPath, ec) ? "not loadable" : "missing";
    tried += "), then the font named '" + std::string(kDejaVuName) + "'";
  } else {
    tried = "'" + requested + "'";
  }
  throw ColorbarError("colorbar: no usable font: tried " + tried +
                      " on OpenImageIO's font path; install fonts-dejavu-core or set "
                      "colorbar.font to a .ttf file");
}

// ---- Decimal strings

// value = (negative ? -1 : 1) · digits · 10^exponent, digits without trailing zeros.
struct Decimal {
  bool negative = false;
  std::string digits = "0";
  int exponent = 0;
  bool zero() const { return digits == "0"; }
  // The power of ten of the leading digit.
  int magnitude() const { return static_cast<int>(digits.size()) - 1 + exponent; }
};

// The shortest decimal that reads back as `v` (exact for a tick made by niceTicks).
Decimal shortestDecimal(double v) {
  std::array<char, kLabelBuffer> buf{};
  const auto res =
      std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::scientific);
  const std::string_view s(buf.data(), static_cast<std::size_t>(res.ptr - buf.data()));
  Decimal d;
  std::size_t i = 0;
  if (i < s.size() && s[i] == '-') {
    d.negative = true;
    ++i;
  }
  std::string digits;
  for (; i < s.size() && s[i] != 'e'; ++i) {
    if (s[i] != '.') digits += s[i];
  }
  int exp10 = 0;
  if (i < s.size()) {
    std::string_view e = s.substr(i + 1);
    if (!e.empty() && e.front() == '+') e.remove_prefix(1);
    std::from_chars(e.data(), e.data() + e.size(), exp10);
  }
  exp10 -= static_cast<int>(digits.size()) - 1;
  while (digits.size() > 1 && digits.back() == '0') {
    digits.pop_back();
    ++exp10;
  }
  if (digits == "0" || digits.empty()) return Decimal{};
  d.digits = digits;
  d.exponent = exp10;
  return d;
}

// `d` divided by 10^shift, in plain notation.
std::string plainString(const Decimal& d, int shift) {
  if (d.zero()) return "0";
  const int q = d.exponent - shift;
  std::string out = d.negative ? "-" : "";
  if (q >= 0) {
    out += d.digits;
    out.append(static_cast<std::size_t>(q), '0');
    return out;
  }
  const int point = static_cast<int>(d.digits.size()) + q;  // digits before the point
  if (point > 0) {
    out += d.digits.substr(0, static_cast<std::size_t>(point));
    out += '.';
    out += d.digits.substr(static_cast<std::size_t>(point));
  } else {
    out += "0.";
    out.append(static_cast<std::size_t>(-point), '0');
    out += d.digits;
  }
  return out;
}

// The double nearest to n · 10^e.
std::optional<double> decimalValue(std::int64_t n, int e) {
  std::array<char, kLabelBuffer> buf{};
  const int len = std::snprintf(buf.data(), buf.size(), "%llde%d", static_cast<long long>(n), e);
  if (len <= 0 || static_cast<std::size_t>(len) >= buf.size()) return std::nullopt;
  double v = 0.0;
  const auto res = std::from_chars(buf.data(), buf.data() + len, v);
  if (res.ec != std::errc() || !std::isfinite(v)) return std::nullopt;
  return v;
}

struct StepChoice {
  int mantissa = 0;
  int exponent = 0;
  std::int64_t first = 0, last = -1;  // tick indices: tick i = i · mantissa · 10^exponent
  std::int64_t count() const { return last - first + 1; }
};

// The indices of the multiples of the step inside [lo, hi], corrected for rounding in lo / step
// against the exact tick values.
std::optional<StepChoice> ticksForStep(double lo, double hi, int mantissa, int exponent) {
  const std::optional<double> step = decimalValue(mantissa, exponent);
  if (!step || *step <= 0.0) return std::nullopt;
  const double magnitude = std::max(std::fabs(lo), std::fabs(hi));
  if (magnitude / *step > kMaxTicksPerMagnitude) return std::nullopt;
  StepChoice c{mantissa, exponent, 0, -1};
  auto value = [&](std::int64_t i) { return decimalValue(i * mantissa, exponent); };
  c.first = static_cast<std::int64_t>(std::ceil(lo / *step));
  c.last = static_cast<std::int64_t>(std::floor(hi / *step));
  // lo / step is within an ulp or two of exact, so at most a couple of corrections happen.
  constexpr int kMaxCorrections = 4;
  for (int k = 0; k < kMaxCorrections; ++k) {
    const auto v = value(c.first);
    if (!v) return std::nullopt;
    if (*v < lo) {
      ++c.first;
      continue;
    }
    const auto below = value(c.first - 1);
    if (below && *below >= lo) {
      --c.first;
      continue;
    }
    break;
  }
  for (int k = 0; k < kMaxCorrections; ++k) {
    const auto v = value(c.last);
    if (!v) return std::nullopt;
    if (*v > hi) {
      --c.last;
      continue;
    }
    const auto above = value(c.last + 1);
    if (above && *above <= hi) {
      ++c.last;
      continue;
    }
    break;
  }
  return c;
}

bool validConversion(char c) {
  return c == 'f' || c == 'F' || c == 'e' || c == 'E' || c == 'g' || c == 'G' || c == 'a' ||
         c == 'A';
}

std::string formatPrintf(const std::string& format, double v) {
  std::array<char, kLabelBuffer> buf{};
  // The format was validated to hold exactly one double conversion.
  const int len = std::snprintf(buf.data(), buf.size(), format.c_str(), v);
  if (len < 0) return "?";
  if (static_cast<std::size_t>(len) < buf.size()) return std::string(buf.data(), len);
  std::string big(static_cast<std::size_t>(len) + 1, '\0');
  std::snprintf(big.data(), big.size(), format.c_str(), v);
  big.resize(static_cast<std::size_t>(len));
  return big;
}

void checkRange(const char* key, double v, double lo, double hi, bool loOpen) {
  const bool ok = std::isfinite(v) && (loOpen ? v > lo : v >= lo) && v <= hi;
  if (!ok) {
    throw std::invalid_argument(std::string("colorbar.") + key + ": must be in " +
                                (loOpen ? "(" : "[") + std::to_string(lo) + ", " +
                                std::to_string(hi) + "], got " + std::to_string(v));
  }
}

void checkColor(const char* key, const glm::vec3& c) {
  for (int i = 0; i < 3; ++i) {
    if (!(c[i] >= 0.0f && c[i] <= 1.0f)) {
      throw std::invalid_argument(std::string("colorbar.") + key +
                                  ": each component must be in [0, 1], got " +
                                  std::to_string(c[i]));
    }
  }
}

void checkFiniteRange(double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    throw ColorbarError("colorbar: the colour range [" + std::to_string(lo) + ", " +
                        std::to_string(hi) + "] is not finite");
  }
}

// Rec. 709 / sRGB primaries, D65: relative luminance of linear RGB.
float luminance(const glm::vec3& c) {
  return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}

// ---- Layout

struct PlacedText {
  Runs runs;
  int x = 0, baseline = 0;  // pen origin
  int px = 0;
  TileRect ink{0, 0, 0, 0};
  bool centred = false;  // horizontal labels and title (the SVG anchors them in the middle)
  double anchorX = 0.0;  // the centre, for the SVG
};

struct Geometry {
  ColorbarLayout layout;
  TileRect outline{0, 0, 0, 0};
  std::vector<TileRect> tickMarks;
  std::vector<PlacedText> texts;  // labels, then the title if any
  bool degenerate = false;        // lo == hi: one colour
  bool replacedCharacters = false;
};

TileRect inkRect(const Ink& ink, int x, int baseline) {
  return {x + ink.x0, baseline + ink.y0, x + ink.x1, baseline + ink.y1};
}

Geometry layoutColorbar(const ColorbarSpec& spec, double lo, double hi, int width, int height,
                        TextEngine& engine, bool asciiOnly) {
  validateColorbarSpec(spec);
  checkFiniteRange(lo, hi);
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("colorbar: image size " + std::to_string(width) + " x " +
                                std::to_string(height) + " is not positive");
  }
  const bool vertical = isVertical(spec);
  const double shortSide = std::min(width, height);
  const int font = std::max(kMinFontPixels, roundPx(spec.fontSize * shortSide));
  const int thick = std::max(kMinThicknessPixels, roundPx(spec.thickness * shortSide));
  const int len = std::max(kMinLengthPixels, roundPx(spec.length * (vertical ? height : width)));
  const int line = std::max(1, roundPx(kOutlineEm * font));
  const int tickLen = std::max(kMinTickPixels, roundPx(kTickEm * font));
  const int labelGap = std::max(1, roundPx(kLabelGapEm * font));
  const int titleGap = std::max(1, roundPx(kTitleGapEm * font));
  const int pad = std::max(1, roundPx(kPaddingEm * font));
  const int margin = roundPx(spec.margin * shortSide);
  const double labelClear = kLabelClearEm * font;

  Geometry g;
  g.degenerate = lo == hi;
  TypesetOptions labelOptions{true, asciiOnly};

  // Bar coordinates: the bar is [0, thick) across and [0, len) along; the value end (hi) is at
  // the top (vertical) or the right (horizontal).
  auto positionOf = [&](double v) {
    const double t = g.degenerate ? 0.5 : (v - lo) / (hi - lo);
    return vertical ? len * (1.0 - t) : len * t;
  };
  const TileRect bar = vertical ? TileRect{0, 0, thick, len} : TileRect{0, 0, len, thick};
  g.outline = {bar.x0 - line, bar.y0 - line, bar.x1 + line, bar.y1 + line};
  const Ink zero = engine.measureRun(Run{"0", false, false}, font);
  const double zeroMiddle = 0.5 * (zero.y0 + zero.y1);

  // Fewer ticks until the labels clear each other (narrow horizontal bars, tiny images).
  std::vector<double> ticks;
  TickLabels labels;
  std::vector<PlacedText> placed;
  for (int target = spec.tickCount; target >= kMinTickCount; --target) {
    ticks = niceTicks(lo, hi, target);
    labels = formatTicks(ticks, spec.format);
    placed.clear();
    std::vector<Ink> inks;
    int maxAscent = 0;
    for (const std::string& label : labels.labels) {
      PlacedText t;
      t.runs = typeset(label, labelOptions, &g.replacedCharacters);
      t.px = font;
      inks.push_back(engine.measure(t.runs, font));
      maxAscent = std::max(maxAscent, -inks.back().y0);
      placed.push_back(std::move(t));
    }
    const int labelStart = thick + line + tickLen + labelGap;
    for (std::size_t i = 0; i < placed.size(); ++i) {
      const double p = positionOf(ticks[i]);
      PlacedText& t = placed[i];
      if (vertical) {
        t.x = labelStart;
        t.baseline = roundPx(p - zeroMiddle);
      } else {
        t.x = roundPx(p - 0.5 * (inks[i].x0 + inks[i].x1));
        t.baseline = labelStart + maxAscent;
        t.centred = true;
        t.anchorX = p;
      }
      t.ink = inkRect(inks[i], t.x, t.baseline);
    }
    bool clear = true;
    for (std::size_t i = 1; i < placed.size() && clear; ++i) {
      // Ticks increase, so along a vertical bar they go up and along a horizontal one right.
      const TileRect& a = placed[i - 1].ink;
      const TileRect& b = placed[i].ink;
      const double gap =
          vertical ? std::max(a.y0 - b.y1, b.y0 - a.y1) : std::max(b.x0 - a.x1, a.x0 - b.x1);
      clear = gap >= labelClear;
    }
    if (clear) break;
  }

  g.layout.ticks = ticks;
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    const double p = positionOf(ticks[i]);
    const int start = roundPx(p - 0.5 * line);
    // Clamped so an end tick never sticks out past the outline.
    if (vertical) {
      const int y0 = std::clamp(start, g.outline.y0, g.outline.y1 - line);
      g.tickMarks.push_back({bar.x1, y0, bar.x1 + line + tickLen, y0 + line});
    } else {
      const int x0 = std::clamp(start, g.outline.x0, g.outline.x1 - line);
      g.tickMarks.push_back({x0, bar.y1, x0 + line, bar.y1 + line + tickLen});
    }
  }

  TileRect content = g.outline;
  for (const TileRect& t : g.tickMarks) content = unite(content, t);
  for (const PlacedText& t : placed) content = unite(content, t.ink);

  const std::string title = colorbarTitle(spec, labels.exponent);
  std::optional<PlacedText> titleText;
  if (!title.empty()) {
    PlacedText t;
    t.runs = typeset(title, TypesetOptions{false, asciiOnly}, &g.replacedCharacters);
    t.px = font;
    const Ink ink = engine.measure(t.runs, font);
    if (vertical) {
      t.x = g.outline.x0 - ink.x0;
      t.baseline = content.y0 - titleGap - ink.y1;
    } else {
      t.x = roundPx(0.5 * len - 0.5 * (ink.x0 + ink.x1));
      t.baseline = g.outline.y0 - titleGap - ink.y1;
      t.centred = true;
      t.anchorX = 0.5 * len;
    }
    t.ink = inkRect(ink, t.x, t.baseline);
    content = unite(content, t.ink);
    titleText = std::move(t);
  }

  const TileRect local{content.x0 - pad, content.y0 - pad, content.x1 + pad, content.y1 + pad};
  const bool left =
      spec.corner == ColorbarCorner::TopLeft || spec.corner == ColorbarCorner::BottomLeft;
  const bool top =
      spec.corner == ColorbarCorner::TopLeft || spec.corner == ColorbarCorner::TopRight;
  const int dx = left ? margin - local.x0 : width - margin - local.x1;
  const int dy = top ? margin - local.y0 : height - margin - local.y1;

  g.layout.box = offset(local, dx, dy);
  g.layout.bar = offset(bar, dx, dy);
  g.layout.outlineWidth = line;
  g.layout.fontPixels = font;
  g.outline = offset(g.outline, dx, dy);
  for (TileRect& t : g.tickMarks) t = offset(t, dx, dy);
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    g.layout.tickPositions.push_back(positionOf(ticks[i]) + (vertical ? dy : dx));
  }
  auto finish = [&](PlacedText& t) {
    t.x += dx;
    t.baseline += dy;
    t.ink = offset(t.ink, dx, dy);
    t.anchorX += dx;
  };
  for (std::size_t i = 0; i < placed.size(); ++i) {
    finish(placed[i]);
    g.layout.labels.push_back(labels.labels[i]);
    g.layout.labelBoxes.push_back(placed[i].ink);
  }
  // The labels as drawn, with the minus sign.
  for (std::string& s : g.layout.labels) {
    std::string drawn;
    for (char c : s) {
      if (c == '-') {
        appendUtf8(drawn, kMinusSign);
      } else {
        drawn += c;
      }
    }
    s = drawn;
  }
  g.texts = std::move(placed);
  if (titleText) {
    finish(*titleText);
    g.layout.title = title;
    g.layout.titleBox = titleText->ink;
    g.texts.push_back(std::move(*titleText));
  }
  return g;
}

// The colormap coordinate of the bar pixel `i` (0 at the start, lo) of `len`.
float barCoordinate(int i, int len) {
  return static_cast<float>((i + 0.5) / len);
}

glm::vec3 barColor(const materials::Colormap& colormap, float t, bool degenerate) {
  // lo == hi: every glyph got the colour of 0 / 0, which the colormap maps to its start.
  return degenerate ? colormap(0.0f) : colormap(t);
}

// ---- SVG

// Shortest round-trip text of a float (an opacity reads "0.8", not its double's expansion).
std::string svgNumber(float v) {
  std::array<char, kLabelBuffer> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}

std::string svgNumber(double v) {
  std::array<char, kLabelBuffer> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}

// Text anchors to 1/100 unit: finer than any renderer places glyphs.
std::string svgCoordinate(double v) {
  constexpr double kHundredths = 100.0;
  return svgNumber(std::round(v * kHundredths) / kHundredths);
}

std::string hexColor(const glm::vec3& linear) {
  std::array<char, 8> buf{};
  constexpr float kMax = 255.0f;
  auto channel = [&](float c) {
    return static_cast<int>(std::lround(
        std::clamp(materials::linearToSrgb(std::clamp(c, 0.0f, 1.0f)), 0.0f, 1.0f) * kMax));
  };
  std::snprintf(buf.data(), buf.size(), "#%02x%02x%02x", channel(linear.r), channel(linear.g),
                channel(linear.b));
  return buf.data();
}

std::string svgSrgbColor(const glm::vec3& srgb) {
  return hexColor(materials::srgbToLinear(srgb));
}

// Character data or an attribute value, ASCII-only: XML's five specials as entities, other
// non-ASCII as character references, and the control characters XML 1.0 forbids dropped.
std::string xmlEscape(std::string_view utf8) {
  std::string out;
  for (char32_t cp : decodeUtf8(utf8)) {
    switch (cp) {
      case U'&':
        out += "&amp;";
        break;
      case U'<':
        out += "&lt;";
        break;
      case U'>':
        out += "&gt;";
        break;
      case U'"':
        out += "&quot;";
        break;
      case U'\'':
        out += "&apos;";
        break;
      default:
        if (cp < 0x20 || cp == 0x7F) {
          out += ' ';
        } else if (cp < 0x80) {
          out += static_cast<char>(cp);
        } else {
          std::array<char, 16> buf{};
          std::snprintf(buf.data(), buf.size(), "&#x%X;", static_cast<unsigned>(cp));
          out += buf.data();
        }
    }
  }
  return out;
}

std::string svgRect(const TileRect& r, const std::string& attributes) {
  return "<rect x=\"" + std::to_string(r.x0) + "\" y=\"" + std::to_string(r.y0) + "\" width=\"" +
         std::to_string(r.width()) + "\" height=\"" + std::to_string(r.height()) + "\" " +
         attributes + "/>\n";
}

std::string svgText(const PlacedText& t, int superPx, int rise, int originX, int originY) {
  std::string out = "<text x=\"" + svgCoordinate(t.centred ? t.anchorX - originX : t.x - originX) +
                    "\" y=\"" + std::to_string(t.baseline - originY) + "\"";
  if (t.centred) out += " text-anchor=\"middle\"";
  // Spaces next to a superscript sit at tspan edges, which SVG's default whitespace handling
  // may drop (librsvg does).
  out += " xml:space=\"preserve\"";
  out += ">";
  int shift = 0;
  for (const Run& r : t.runs) {
    const std::string body = r.minus ? "&#x2212;" : xmlEscape(r.text);
    const int want = r.superscript ? rise : 0;
    if (want == shift && !r.superscript) {
      out += body;
      continue;
    }
    out += "<tspan";
    if (want != shift) out += " dy=\"" + std::to_string(want - shift) + "\"";
    if (r.superscript) out += " font-size=\"" + std::to_string(superPx) + "\"";
    out += ">" + body + "</tspan>";
    shift = want;
  }
  out += "</text>\n";
  return out;
}

}  // namespace

// ---- Public: validation

void validateTickFormat(std::string_view format) {
  if (format == "auto") return;
  int conversions = 0;
  for (std::size_t i = 0; i < format.size(); ++i) {
    if (format[i] != '%') continue;
    ++i;
    if (i < format.size() && format[i] == '%') continue;
    while (i < format.size() && std::string_view("-+ #0").find(format[i]) != std::string::npos) ++i;
    int width = 0;
    while (i < format.size() && std::isdigit(static_cast<unsigned char>(format[i]))) {
      width = std::min(width * 10 + (format[i] - '0'), kMaxPrintfField + 1);
      ++i;
    }
    int precision = 0;
    if (i < format.size() && format[i] == '.') {
      ++i;
      while (i < format.size() && std::isdigit(static_cast<unsigned char>(format[i]))) {
        precision = std::min(precision * 10 + (format[i] - '0'), kMaxPrintfField + 1);
        ++i;
      }
    }
    if (width > kMaxPrintfField || precision > kMaxPrintfField) {
      throw std::invalid_argument("colorbar.format: '" + std::string(format) +
                                  "': width and precision must be at most " +
                                  std::to_string(kMaxPrintfField));
    }
    if (i >= format.size() || !validConversion(format[i])) {
      throw std::invalid_argument(
          "colorbar.format: '" + std::string(format) +
          "' is not \"auto\" or a printf format with one conversion "
          "%[flags][width][.precision] of f, F, e, E, g, G, a or A (e.g. \"%.3g\"); "
          "'*', length modifiers and other conversions are not allowed");
    }
    ++conversions;
  }
  if (conversions != 1) {
    throw std::invalid_argument("colorbar.format: '" + std::string(format) +
                                "' must hold exactly one conversion such as %.3g (found " +
                                std::to_string(conversions) + ")");
  }
}

void validateColorbarSpec(const ColorbarSpec& spec) {
  checkRange("length", spec.length, 0.0, 1.0, true);
  checkRange("thickness", spec.thickness, 0.0, kMaxThickness, true);
  checkRange("font_size", spec.fontSize, 0.0, kMaxFontSize, true);
  checkRange("margin", spec.margin, 0.0, kMaxMargin, false);
  checkRange("background_opacity", spec.backgroundOpacity, 0.0, 1.0, false);
  if (spec.tickCount < kMinTickCount || spec.tickCount > kMaxTickCount) {
    throw std::invalid_argument(
        "colorbar.tick_count: must be in [" + std::to_string(kMinTickCount) + ", " +
        std::to_string(kMaxTickCount) + "], got " + std::to_string(spec.tickCount));
  }
  checkColor("background_color", spec.backgroundColor);
  checkColor("foreground", spec.foreground);
  validateTickFormat(spec.format);
}

ColorbarCorner colorbarCornerFromString(std::string_view name) {
  if (name == "top-left") return ColorbarCorner::TopLeft;
  if (name == "top-right") return ColorbarCorner::TopRight;
  if (name == "bottom-left") return ColorbarCorner::BottomLeft;
  if (name == "bottom-right") return ColorbarCorner::BottomRight;
  throw std::invalid_argument("colorbar.corner: '" + std::string(name) +
                              "' is not one of top-left, top-right, bottom-left, bottom-right");
}

ColorbarOrientation colorbarOrientationFromString(std::string_view name) {
  if (name == "vertical") return ColorbarOrientation::Vertical;
  if (name == "horizontal") return ColorbarOrientation::Horizontal;
  throw std::invalid_argument("colorbar.orientation: '" + std::string(name) +
                              "' is not one of vertical, horizontal");
}

// ---- Public: ticks and labels

std::vector<double> niceTicks(double lo, double hi, int targetCount) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (lo > hi) std::swap(lo, hi);
  if (lo == hi) return {lo};
  const int target = std::clamp(targetCount, kMinTickCount, kMaxTargetTicks);
  // Half the span cannot overflow; its log is the span's less log10(2).
  const double halfSpan = 0.5 * hi - 0.5 * lo;
  const int top = static_cast<int>(std::floor(std::log10(halfSpan) + std::log10(2.0))) + 1;

  std::optional<StepChoice> best;
  for (int e = top; e >= top - kDecadesSearched; --e) {
    for (int m : kNiceMantissas) {
      const std::optional<StepChoice> c = ticksForStep(lo, hi, m, e);
      if (!c || c->count() < kMinTickCount) continue;
      // Strictly better only: on a tie the larger step, found first, stays.
      if (!best || std::llabs(c->count() - target) < std::llabs(best->count() - target)) {
        best = c;
      }
    }
  }
  if (!best || best->count() < kMinTickCount) {
    // No nice step resolves the range in double precision: its ends, exactly as given.
    return {lo, hi};
  }
  std::vector<double> ticks;
  const std::int64_t last = std::min(best->last, best->first + kMaxTicksGenerated - 1);
  for (std::int64_t i = best->first; i <= last; ++i) {
    if (const auto v = decimalValue(i * best->mantissa, best->exponent)) ticks.push_back(*v);
  }
  return ticks;
}

TickLabels formatTicks(std::span<const double> ticks, std::string_view format) {
  validateTickFormat(format);
  TickLabels out;
  if (format != "auto") {
    const std::string f(format);
    for (double t : ticks) out.labels.push_back(formatPrintf(f, t));
    return out;
  }
  std::vector<Decimal> decimals;
  std::optional<int> largest;
  for (double t : ticks) {
    decimals.push_back(std::isfinite(t) ? shortestDecimal(t) : Decimal{});
    if (std::isfinite(t) && !decimals.back().zero()) {
      largest =
          std::max(largest.value_or(std::numeric_limits<int>::min()), decimals.back().magnitude());
    }
  }
  if (largest && (*largest < kPlainMinExponent || *largest > kPlainMaxExponent)) {
    out.exponent = *largest;
  }
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    if (std::isnan(ticks[i])) {
      out.labels.emplace_back("nan");
    } else if (std::isinf(ticks[i])) {
      out.labels.emplace_back(ticks[i] > 0 ? "inf" : "-inf");
    } else {
      out.labels.push_back(plainString(decimals[i], out.exponent));
    }
  }
  return out;
}

std::vector<std::string> tickLabels(std::span<const double> ticks, std::string_view format) {
  return formatTicks(ticks, format).labels;
}

std::string colorbarTitle(const ColorbarSpec& spec, int exponent) {
  std::string inner;
  if (exponent != 0) {
    inner = "10";
    for (char c : std::to_string(exponent)) appendUtf8(inner, superscriptOf(c));
  }
  if (!spec.units.empty()) {
    if (!inner.empty()) inner += ' ';
    inner += spec.units;
  }
  std::string title = spec.title;
  if (!inner.empty()) {
    if (!title.empty()) title += ' ';
    title += "(" + inner + ")";
  }
  return title;
}

// ---- Public: raster

ColorbarRaster rasterizeColorbar(const ColorbarSpec& spec, const materials::Colormap& colormap,
                                 double lo, double hi, int width, int height) {
  ColorbarRaster raster;
  if (!spec.enabled) return raster;
  validateColorbarSpec(spec);
  checkFiniteRange(lo, hi);
  OiioTextEngine engine(resolveFont(spec.font));
  const bool asciiOnly = !oiioDecodesUtf8();
  const Geometry g = layoutColorbar(spec, lo, hi, width, height, engine, asciiOnly);
  raster.layout = g.layout;
  if (g.replacedCharacters) {
    raster.warnings.push_back(
        "colorbar: this OpenImageIO cannot draw non-ASCII characters other than the minus sign "
        "and superscripts; they are drawn as '?' (the SVG legend keeps them)");
  }

  const TileRect rect = intersect(g.layout.box, TileRect{0, 0, width, height});
  raster.rect = rect;
  if (rect.area() <= 0) return raster;
  const int w = rect.width();
  auto at = [&](int x, int y) -> glm::vec4& {
    return raster.rgba[static_cast<std::size_t>(y - rect.y0) * w + (x - rect.x0)];
  };
  auto fill = [&](const TileRect& r, const glm::vec4& c) {
    const TileRect clipped = intersect(r, rect);
    for (int y = clipped.y0; y < clipped.y1; ++y)
      for (int x = clipped.x0; x < clipped.x1; ++x) at(x, y) = c;
  };

  const glm::vec3 fg = materials::srgbToLinear(spec.foreground);
  const glm::vec3 bg = materials::srgbToLinear(spec.backgroundColor);
  const glm::vec4 ink(fg, 1.0f);
  // Filled as it is allocated: on a poster the box is tens of megapixels.
  raster.rgba.assign(static_cast<std::size_t>(rect.area()),
                     spec.background
                         ? glm::vec4(bg * spec.backgroundOpacity, spec.backgroundOpacity)
                         : glm::vec4(0.0f));
  fill(g.outline, ink);

  const TileRect& bar = g.layout.bar;
  const bool vertical = isVertical(spec);
  const int len = vertical ? bar.height() : bar.width();
  for (int i = 0; i < len; ++i) {
    // The start (lo) is the bottom row or the left column.
    const glm::vec4 c(barColor(colormap, barCoordinate(i, len), g.degenerate), 1.0f);
    if (vertical) {
      fill({bar.x0, bar.y1 - 1 - i, bar.x1, bar.y1 - i}, c);
    } else {
      fill({bar.x0 + i, bar.y0, bar.x0 + i + 1, bar.y1}, c);
    }
  }
  for (const TileRect& t : g.tickMarks) fill(t, ink);

  // Glyph coverage is meant to blend in display (sRGB) space, the way fonts are hinted and
  // proofed; blended in linear light, dark text on a light box comes out visibly thin. So the
  // coverage is remapped to give, over the box colour, the luminance an sRGB blend would.
  const float lt = luminance(fg);
  const float lb = luminance(bg);
  constexpr float kMinContrast = 1e-3f;
  const bool remap = std::fabs(lt - lb) > kMinContrast;
  const float st = materials::linearToSrgb(lt);
  const float sb = materials::linearToSrgb(lb);
  // One coverage buffer per text, over its ink (plus the pixel render_text's box adds): a
  // poster's legend box is tens of megapixels, its text a few.
  for (const PlacedText& t : g.texts) {
    const TileRect area = intersect({t.ink.x0, t.ink.y0, t.ink.x1 + 1, t.ink.y1 + 1}, rect);
    if (area.area() <= 0) continue;
    OIIO::ImageBuf coverage(OIIO::ImageSpec(
        OIIO::ROI(area.x0, area.x1, area.y0, area.y1, 0, 1, 0, 1), OIIO::TypeDesc::FLOAT));
    OIIO::ImageBufAlgo::zero(coverage);
    engine.draw(coverage, t.x, t.baseline, t.runs, t.px);
    std::vector<float> values(static_cast<std::size_t>(area.area()));
    coverage.get_pixels(coverage.roi(), OIIO::TypeDesc::FLOAT, values.data());
    for (int y = area.y0; y < area.y1; ++y) {
      for (int x = area.x0; x < area.x1; ++x) {
        float a =
            std::clamp(values[static_cast<std::size_t>(y - area.y0) * area.width() + (x - area.x0)],
                       0.0f, 1.0f);
        if (a <= 0.0f) continue;
        if (remap) {
          const float l = materials::srgbToLinear(a * st + (1.0f - a) * sb);
          a = std::clamp((l - lb) / (lt - lb), 0.0f, 1.0f);
        }
        glm::vec4& p = at(x, y);
        p = ink * a + p * (1.0f - a);
      }
    }
  }
  return raster;
}

void compositeColorbar(const ColorbarRaster& raster, TileBuffer& tile) {
  const TileRect r = intersect(raster.rect, tile.rect);
  for (int y = r.y0; y < r.y1; ++y) {
    for (int x = r.x0; x < r.x1; ++x) {
      const glm::vec4& src =
          raster.rgba[static_cast<std::size_t>(y - raster.rect.y0) * raster.rect.width() +
                      (x - raster.rect.x0)];
      // Untouched legend pixels leave the image bit-identical (not merely equal in value).
      if (src == glm::vec4(0.0f)) continue;
      PixelResult& dst =
          tile.pixels[static_cast<std::size_t>(y - tile.rect.y0) * tile.rect.width() +
                      (x - tile.rect.x0)];
      dst.rgba = src + dst.rgba * (1.0f - src.a);
    }
  }
}

std::vector<std::string> drawColorbar(ImageFilm& film, const ColorbarSpec& spec,
                                      const materials::Colormap& colormap, double lo, double hi) {
  if (!spec.enabled) return {};
  const ColorbarRaster raster =
      rasterizeColorbar(spec, colormap, lo, hi, film.width(), film.height());
  if (raster.empty()) return raster.warnings;
  // ImageFilm is written through consume() only, so the legend goes in as one more tile.
  TileBuffer tile{raster.rect, {}};
  tile.pixels.reserve(static_cast<std::size_t>(raster.rect.area()));
  for (int y = raster.rect.y0; y < raster.rect.y1; ++y)
    for (int x = raster.rect.x0; x < raster.rect.x1; ++x) tile.pixels.push_back(film.at(x, y));
  compositeColorbar(raster, tile);
  film.consume(tile);
  return raster.warnings;
}

void ColorbarSink::consume(const TileBuffer& tile) {
  if (intersect(raster_.rect, tile.rect).area() <= 0) {
    next_.consume(tile);
    return;
  }
  TileBuffer copy = tile;
  compositeColorbar(raster_, copy);
  next_.consume(copy);
}

// ---- Public: SVG

std::string colorbarSvg(const ColorbarSpec& spec, const materials::Colormap& colormap, double lo,
                        double hi, int width, int height) {
  DejaVuMetricsEngine engine;
  const Geometry g = layoutColorbar(spec, lo, hi, width, height, engine, false);
  const TileRect& box = g.layout.box;
  const int ox = box.x0;
  const int oy = box.y0;
  auto local = [&](const TileRect& r) { return offset(r, -ox, -oy); };
  const bool vertical = isVertical(spec);
  const std::string fg = svgSrgbColor(spec.foreground);
  const std::string gradientId = "gt-colorbar-" + xmlEscape(colormap.name());

  std::string svg = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" +
         std::to_string(box.width()) + "\" height=\"" + std::to_string(box.height()) +
         "\" viewBox=\"0 0 " + std::to_string(box.width()) + " " + std::to_string(box.height()) +
         "\">\n";
  svg += "<desc>glyphtrace colour legend: " + xmlEscape(colormap.name()) + " over [" +
         svgNumber(lo) + ", " + svgNumber(hi) + "]</desc>\n";
  if (!g.degenerate) {
    // SVG interpolates stops in sRGB, the colormap in linear light; 256 stops keep the two
    // within 8-bit rounding of each other (and hit a 256-entry table's entries exactly).
    svg +=
        "<defs>\n<linearGradient id=\"" + gradientId + "\" " +
        (vertical ? "x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\"" : "x1=\"0\" y1=\"0\" x2=\"1\" y2=\"0\"") +
        ">\n";
    for (int i = 0; i < kSvgGradientStops; ++i) {
      const double t = static_cast<double>(i) / (kSvgGradientStops - 1);
      svg += "<stop offset=\"" + svgNumber(t) + "\" stop-color=\"" +
             hexColor(colormap(static_cast<float>(t))) + "\"/>\n";
    }
    svg += "</linearGradient>\n</defs>\n";
  }
  if (spec.background) {
    svg += svgRect(local(box), "fill=\"" + svgSrgbColor(spec.backgroundColor) +
                                   "\" fill-opacity=\"" + svgNumber(spec.backgroundOpacity) + "\"");
  }
  svg += svgRect(local(g.outline), "fill=\"" + fg + "\"");
  const std::string barFill =
      g.degenerate ? hexColor(barColor(colormap, 0.0f, true)) : "url(#" + gradientId + ")";
  svg += svgRect(local(g.layout.bar), "fill=\"" + barFill + "\"");
  svg += "<g fill=\"" + fg + "\">\n";
  for (const TileRect& t : g.tickMarks) svg += svgRect(local(t), "");
  svg += "</g>\n";
  const int font = g.layout.fontPixels;
  svg += "<g font-family=\"DejaVu Sans\" font-size=\"" + std::to_string(font) + "\" fill=\"" + fg +
         "\">\n";
  const int superPx = std::max(1, roundPx(kSuperscriptScale * font));
  const int rise = -roundPx(kSuperscriptRiseEm * font);
  for (const PlacedText& t : g.texts) svg += svgText(t, superPx, rise, ox, oy);
  svg += "</g>\n</svg>\n";
  return svg;
}

}  // namespace gt::tracer
