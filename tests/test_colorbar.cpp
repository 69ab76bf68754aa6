#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <OpenImageIO/imagebuf.h>
#include <gtest/gtest.h>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "annotate/colorbar.h"
#include "materials/colormap.h"
#include "tracer/colorbar.h"
#include "tracer/film.h"
#include "tracer/image_output.h"

namespace gt::tracer {
namespace {

namespace fs = std::filesystem;
using namespace annotate;
using materials::Colormap;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kDefaultTarget = 6;
const char* const kMinus = "\xE2\x88\x92";  // U+2212

const Colormap& viridis() {
  return Colormap::byName("viridis");
}

// ---- Helpers for tick properties

// The nice step 1, 2 or 5 × 10^k nearest to `d`, or 0 if `d` is not within `rel` of one.
double niceStepNear(double d, double rel) {
  if (!(d > 0.0)) return 0.0;
  const double e = std::floor(std::log10(d));
  for (double k : {e - 1, e, e + 1}) {
    for (double m : {1.0, 2.0, 5.0}) {
      const double s = m * std::pow(10.0, k);
      if (std::fabs(d - s) <= rel * s) return s;
    }
  }
  return 0.0;
}

// Every property the header promises for a non-degenerate range.
void expectNiceTicks(double lo, double hi, const std::vector<double>& ticks,
                     const std::string& what) {
  ASSERT_GE(ticks.size(), 3u) << what;
  ASSERT_LE(ticks.size(), 9u) << what;
  const double step = niceStepNear(ticks[1] - ticks[0], 1e-6);
  ASSERT_GT(step, 0.0) << what << ": spacing " << ticks[1] - ticks[0] << " is not 1, 2, 5 x 10^k";
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    EXPECT_GE(ticks[i], std::min(lo, hi)) << what << " tick " << i;
    EXPECT_LE(ticks[i], std::max(lo, hi)) << what << " tick " << i;
    const double multiple = ticks[i] / step;
    EXPECT_NEAR(multiple, std::round(multiple), 1e-6 * std::max(1.0, std::fabs(multiple)))
        << what << " tick " << ticks[i] << " is not a multiple of " << step;
    if (i > 0) {
      EXPECT_GT(ticks[i], ticks[i - 1]) << what;
      EXPECT_NEAR(ticks[i] - ticks[i - 1], step, 1e-6 * step) << what << " unequal spacing";
    }
  }
  // No multiple of the step just outside the ticks is still inside the range.
  EXPECT_LT(ticks.front() - step, std::min(lo, hi) + 1e-9 * step) << what;
  EXPECT_GT(ticks.back() + step, std::max(lo, hi) - 1e-9 * step) << what;
}

// Each label, times 10^exponent, reads back as exactly its tick.
void expectExactLabels(const std::vector<double>& ticks, const TickLabels& labels,
                       const std::string& what) {
  ASSERT_EQ(labels.labels.size(), ticks.size()) << what;
  std::set<std::string> distinct(labels.labels.begin(), labels.labels.end());
  EXPECT_EQ(distinct.size(), labels.labels.size()) << what << ": labels repeat";
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    const std::string& s = labels.labels[i];
    const std::string scaled = s + "e" + std::to_string(labels.exponent);
    EXPECT_EQ(std::strtod(scaled.c_str(), nullptr), ticks[i]) << what << ": label " << s;
    EXPECT_EQ(s.find('e'), std::string::npos) << what << ": " << s;
    if (s.find('.') != std::string::npos) {
      EXPECT_NE(s.back(), '0') << what << ": trailing zero in " << s;
    }
  }
}

TEST(NiceTicks, ZeroToOneIsTenthsByTwo) {
  const std::vector<double> ticks = niceTicks(0.0, 1.0, kDefaultTarget);
  // Exactly the doubles of the decimals: 0.6, not 3 × 0.2 = 0.6000000000000001.
  EXPECT_EQ(ticks, (std::vector<double>{0.0, 0.2, 0.4, 0.6, 0.8, 1.0}));
  const TickLabels labels = formatTicks(ticks, "auto");
  EXPECT_EQ(labels.labels, (std::vector<std::string>{"0", "0.2", "0.4", "0.6", "0.8", "1"}));
  EXPECT_EQ(labels.exponent, 0);
}

TEST(NiceTicks, TenthsAreExactDecimals) {
  const std::vector<double> ticks = niceTicks(0.1, 0.7, 7);
  EXPECT_EQ(ticks, (std::vector<double>{0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7}));
  EXPECT_EQ(tickLabels(ticks, "auto"),
            (std::vector<std::string>{"0.1", "0.2", "0.3", "0.4", "0.5", "0.6", "0.7"}));
}

TEST(NiceTicks, TinySymmetricRangeSharesAPowerOfTen) {
  const double lo = -3.2e-4, hi = 3.2e-4;
  const std::vector<double> ticks = niceTicks(lo, hi, kDefaultTarget);
  EXPECT_EQ(ticks, (std::vector<double>{-3e-4, -2e-4, -1e-4, 0.0, 1e-4, 2e-4, 3e-4}));
  expectNiceTicks(lo, hi, ticks, "[-3.2e-4, 3.2e-4]");
  const TickLabels labels = formatTicks(ticks, "auto");
  EXPECT_EQ(labels.labels, (std::vector<std::string>{"-3", "-2", "-1", "0", "1", "2", "3"}));
  EXPECT_EQ(labels.exponent, -4);
  expectExactLabels(ticks, labels, "[-3.2e-4, 3.2e-4]");

  ColorbarSpec spec;
  spec.title = "|v|";
  spec.units = "m/s";
  EXPECT_EQ(colorbarTitle(spec, labels.exponent),
            "|v| (10\xE2\x81\xBB\xE2\x81\xB4 m/s)");  // "|v| (10⁻⁴ m/s)"
}

TEST(NiceTicks, WideRangeTakesTheLargerStepOnATie) {
  const double lo = 12.0, hi = 1870.0;
  const std::vector<double> ticks = niceTicks(lo, hi, kDefaultTarget);
  // 200 would give 9 ticks, 500 gives 3: equally far from 6, and the larger step wins.
  EXPECT_EQ(ticks, (std::vector<double>{500.0, 1000.0, 1500.0}));
  expectNiceTicks(lo, hi, ticks, "[12, 1870]");
  EXPECT_EQ(tickLabels(ticks, "auto"), (std::vector<std::string>{"500", "1000", "1500"}));
  // With 8 wanted, 200 is nearer.
  const std::vector<double> eight = niceTicks(lo, hi, 8);
  EXPECT_EQ(eight.front(), 200.0);
  EXPECT_EQ(eight.size(), 9u);
  expectNiceTicks(lo, hi, eight, "[12, 1870] target 8");
}

TEST(NiceTicks, NegativeAndOffsetRanges) {
  expectNiceTicks(-5.0, -1.0, niceTicks(-5.0, -1.0, kDefaultTarget), "[-5, -1]");
  EXPECT_EQ(tickLabels(niceTicks(-5.0, -1.0, kDefaultTarget), "auto").front(), "-5");
  const std::vector<double> offset = niceTicks(1000.1, 1000.5, kDefaultTarget);
  expectNiceTicks(1000.1, 1000.5, offset, "[1000.1, 1000.5]");
  // No additive offset: every label carries the full value.
  const TickLabels labels = formatTicks(offset, "auto");
  EXPECT_EQ(labels.exponent, 0);
  EXPECT_EQ(labels.labels.front(), "1000.1");
  expectExactLabels(offset, labels, "[1000.1, 1000.5]");
}

TEST(NiceTicks, LargeValuesShareAPowerOfTenFromOneHundredThousand) {
  const std::vector<double> plain = niceTicks(1e4, 2e4, kDefaultTarget);
  EXPECT_EQ(formatTicks(plain, "auto").exponent, 0);
  EXPECT_EQ(tickLabels(plain, "auto").back(), "20000");
  const std::vector<double> big = niceTicks(0.0, 2.5e6, kDefaultTarget);
  const TickLabels labels = formatTicks(big, "auto");
  EXPECT_EQ(labels.exponent, 6);
  EXPECT_EQ(labels.labels, (std::vector<std::string>{"0", "0.5", "1", "1.5", "2", "2.5"}));
  expectExactLabels(big, labels, "[0, 2.5e6]");
  // At 1e-3 labels stay plain.
  const TickLabels milli = formatTicks(niceTicks(0.0, 1e-3, kDefaultTarget), "auto");
  EXPECT_EQ(milli.exponent, 0);
  EXPECT_EQ(milli.labels.back(), "0.001");
}

TEST(NiceTicks, RandomRangesKeepEveryPromise) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> logSpan(-12.0, 12.0);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 5000; ++trial) {
    const double span = std::pow(10.0, logSpan(rng));
    // Offsets up to 1000 spans: narrow windows far from zero, the hard case for exactness.
    const double centre = unit(rng) * span * std::pow(10.0, 3.0 * std::fabs(unit(rng)));
    const double lo = centre - 0.5 * span * (1.0 + unit(rng) * 0.5);
    const double hi = centre + 0.5 * span * (1.0 + unit(rng) * 0.5);
    const int want = kDefaultTarget;
    const std::vector<double> ticks = niceTicks(lo, hi, want);
    std::ostringstream what;
    what.precision(17);
    what << "[" << lo << ", " << hi << "] target " << want;
    expectNiceTicks(lo, hi, ticks, what.str());
    expectExactLabels(ticks, formatTicks(ticks, "auto"), what.str());
    // Reversed ends give the same ticks.
    ASSERT_EQ(niceTicks(hi, lo, want), ticks) << what.str();
    if (::testing::Test::HasFailure()) break;
  }
}

// Multiples of `step` inside [lo, hi], counted independently of niceTicks.
long long multiplesInside(double lo, double hi, double step) {
  return static_cast<long long>(std::floor(hi / step) - std::ceil(lo / step)) + 1;
}

TEST(NiceTicks, RandomTargetsGetTheNearestCount) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> logSpan(-6.0, 6.0);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> target(2, 12);
  for (int trial = 0; trial < 3000; ++trial) {
    const double span = std::pow(10.0, logSpan(rng));
    const double lo = unit(rng) * 10.0 * span;
    const double hi = lo + span;
    const int want = target(rng);
    const std::vector<double> ticks = niceTicks(lo, hi, want);
    ASSERT_GE(ticks.size(), 2u);
    const double step = niceStepNear(ticks[1] - ticks[0], 1e-6);
    ASSERT_GT(step, 0.0);
    // The neighbouring nice steps: 1 -> 2 -> 5 -> 10 and back.
    const double e = std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    const double m = std::round(step / e);
    const double larger = m == 1 ? 2 * e : m == 2 ? 5 * e : 10 * e;
    const double smaller = m == 1 ? 0.5 * e : m == 2 ? e : 2 * e;
    const long long n = static_cast<long long>(ticks.size());
    const long long nLarger = multiplesInside(lo, hi, larger);
    const long long nSmaller = multiplesInside(lo, hi, smaller);
    std::ostringstream describe;  // not a "[" + ... chain: GCC 12's -Wrestrict false positive
    describe << "[" << lo << ", " << hi << "] target " << want;
    const std::string what = describe.str();
    EXPECT_EQ(n, multiplesInside(lo, hi, step)) << what;
    // Strictly nearer than a larger step (which would win a tie) that gives two or more.
    if (nLarger >= 2) {
      EXPECT_LT(std::llabs(n - want), std::llabs(nLarger - want)) << what;
    }
    EXPECT_LE(std::llabs(n - want), std::llabs(nSmaller - want)) << what;
    if (::testing::Test::HasFailure()) break;
  }
}

TEST(NiceTicks, DegenerateInputHasDefinedResults) {
  EXPECT_TRUE(niceTicks(kNaN, 1.0, kDefaultTarget).empty());
  EXPECT_TRUE(niceTicks(0.0, kNaN, kDefaultTarget).empty());
  EXPECT_TRUE(niceTicks(0.0, kInf, kDefaultTarget).empty());
  EXPECT_TRUE(niceTicks(-kInf, kInf, kDefaultTarget).empty());
  EXPECT_EQ(niceTicks(0.37, 0.37, kDefaultTarget), std::vector<double>{0.37});
  EXPECT_EQ(tickLabels(niceTicks(0.37, 0.37, kDefaultTarget), "auto"),
            std::vector<std::string>{"0.37"});
  EXPECT_EQ(niceTicks(1.0, 0.0, kDefaultTarget), niceTicks(0.0, 1.0, kDefaultTarget));
  // Absurd targets are clamped, not obeyed.
  EXPECT_EQ(niceTicks(0.0, 1.0, 0), niceTicks(0.0, 1.0, 2));
  EXPECT_EQ(niceTicks(0.0, 1.0, -7), niceTicks(0.0, 1.0, 2));
  EXPECT_LE(niceTicks(0.0, 1.0, 1 << 30).size(), 101u);

  const double big = std::numeric_limits<double>::max();
  const std::vector<double> huge = niceTicks(-big, big, kDefaultTarget);
  expectNiceTicks(-big, big, huge, "[-max, max]");
  expectExactLabels(huge, formatTicks(huge, "auto"), "[-max, max]");

  const std::vector<double> subnormal = niceTicks(0.0, 1e-320, kDefaultTarget);
  ASSERT_FALSE(subnormal.empty());
  for (double t : subnormal) {
    EXPECT_GE(t, 0.0);
    EXPECT_LE(t, 1e-320);
  }

  // A window too narrow for any nice step in double precision: its two ends.
  const double one = 1.0, next = std::nextafter(1.0, 2.0);
  const std::vector<double> ends = niceTicks(one, next, kDefaultTarget);
  EXPECT_EQ(ends, (std::vector<double>{one, next}));
  const TickLabels endLabels = formatTicks(ends, "auto");
  expectExactLabels(ends, endLabels, "[1, 1 + ulp]");
}

TEST(TickFormat, PrintfFormatsApplyAsGiven) {
  const std::vector<double> ticks{-3e-4, 0.0, 3e-4};
  EXPECT_EQ(tickLabels(ticks, "%.3g"), (std::vector<std::string>{"-0.0003", "0", "0.0003"}));
  EXPECT_EQ(tickLabels(ticks, "%.0e"), (std::vector<std::string>{"-3e-04", "0e+00", "3e-04"}));
  EXPECT_EQ(tickLabels(std::vector<double>{273.15}, "%.1f K"), std::vector<std::string>{"273.1 K"});
  EXPECT_EQ(tickLabels(std::vector<double>{50.0}, "%.0f%%"), std::vector<std::string>{"50%"});
  EXPECT_EQ(formatTicks(ticks, "%.3g").exponent, 0);
}

TEST(TickFormat, UnsafeOrMalformedFormatsAreRejected) {
  for (const char* bad : {"%d", "%s", "%n", "%.2f %.2f", "%*.2f", "%.*f", "%Lf", "%lf", "plain", "",
                          "%", "%.2", "%500f", "%.99f"}) {
    EXPECT_THROW(validateTickFormat(bad), std::invalid_argument) << bad;
    EXPECT_THROW(tickLabels(std::vector<double>{1.0}, bad), std::invalid_argument) << bad;
  }
  for (const char* good : {"auto", "%g", "%.3g", "%+08.2f", "%#.3e", "x = %G s", "%a", "100%% %f"})
    EXPECT_NO_THROW(validateTickFormat(good)) << good;
}

TEST(ColorbarSpecTest, TitlesAndValidation) {
  ColorbarSpec spec;
  EXPECT_EQ(colorbarTitle(spec, 0), "");
  spec.title = "|v|";
  EXPECT_EQ(colorbarTitle(spec, 0), "|v|");
  EXPECT_EQ(colorbarTitle(spec, 6), "|v| (10\xE2\x81\xB6)");
  spec.units = "m/s";
  EXPECT_EQ(colorbarTitle(spec, 0), "|v| (m/s)");
  EXPECT_EQ(colorbarTitle(spec, -12), "|v| (10\xE2\x81\xBB\xC2\xB9\xC2\xB2 m/s)");
  spec.title.clear();
  EXPECT_EQ(colorbarTitle(spec, 0), "(m/s)");

  EXPECT_NO_THROW(validateColorbarSpec(ColorbarSpec{}));
  auto rejects = [](auto mutate, const std::string& key) {
    ColorbarSpec s;
    mutate(s);
    try {
      validateColorbarSpec(s);
      ADD_FAILURE() << key << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("colorbar." + key), std::string::npos) << e.what();
    }
  };
  rejects([](ColorbarSpec& s) { s.length = 0.0; }, "length");
  rejects([](ColorbarSpec& s) { s.length = 1.5; }, "length");
  rejects([](ColorbarSpec& s) { s.length = kNaN; }, "length");
  rejects([](ColorbarSpec& s) { s.thickness = -0.1; }, "thickness");
  rejects([](ColorbarSpec& s) { s.fontSize = 0.0; }, "font_size");
  rejects([](ColorbarSpec& s) { s.margin = -1.0; }, "margin");
  rejects([](ColorbarSpec& s) { s.tickCount = 1; }, "tick_count");
  rejects([](ColorbarSpec& s) { s.backgroundOpacity = 2.0f; }, "background_opacity");
  rejects([](ColorbarSpec& s) { s.foreground = glm::vec3(-1.0f); }, "foreground");
  rejects([](ColorbarSpec& s) { s.format = "%d"; }, "format");
}

// ---- SVG, read back with Python's XML parser

std::string runCommand(const std::string& command) {
  std::string out;
  FILE* p = ::popen(command.c_str(), "r");
  if (!p) return "popen failed";
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = ::pclose(p);
  if (status != 0) out += "\n[exit status " + std::to_string(status) + "]";
  return out;
}

fs::path writeTemp(const std::string& name, const std::string& text) {
  const fs::path path = fs::path(::testing::TempDir()) / name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

ColorbarSpec legendSpec() {
  ColorbarSpec spec;
  spec.enabled = true;
  spec.title = "|v|";
  spec.units = "m/s";
  return spec;
}

// What an SVG shows, as Python's XML parser reads it: the glyphs (Cairo writes each as a <use>
// of a <symbol> holding its outline, at the pen position), the fills and gradient stops as
// 8-bit sRGB, and the metadata.
struct SvgGlyph {
  std::string id;
  double x = 0.0, y = 0.0;                        // pen position
  bool inked = false;                             // false for a blank glyph (a space)
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;  // outline's box, pen position added
};
struct SvgColor {
  int r = 0, g = 0, b = 0;
  double opacity = 1.0;
  double offset = 0.0;  // stops only
};
struct SvgFacts {
  std::string error;  // the parser's complaint, if any
  double width = 0.0, height = 0.0;
  std::string viewBox, title, desc;
  std::vector<SvgGlyph> glyphs;  // in document order
  std::vector<SvgColor> fills, stops;
};

SvgFacts readSvg(const std::string& svg) {
  static const char* const kScript = R"py(
import re, sys, xml.etree.ElementTree as ET
svg = '{http://www.w3.org/2000/svg}'
href = '{http://www.w3.org/1999/xlink}href'
try:
    root = ET.parse(sys.argv[1]).getroot()
except ET.ParseError as e:
    print('error', e); sys.exit(0)
assert root.tag == svg + 'svg', root.tag
print('size', root.get('width').removesuffix('px'), root.get('height').removesuffix('px'))
print('viewbox', root.get('viewBox'))
one = lambda tag: ''.join(root.find(svg + tag).itertext()).replace('\n', ' ')
print('title', one('title'))
print('desc', one('desc'))
def rgb(style, key):
    m = re.search(key + r':rgb\(([-\d.]+)%,([-\d.]+)%,([-\d.]+)%\)', style or '')
    return None if m is None else [round(float(v) * 2.55) for v in m.groups()]
boxes = {}
for sym in root.iter(svg + 'symbol'):
    nums = [float(v) for p in sym.iter(svg + 'path') for v in re.findall(r'[-\d.]+', p.get('d'))]
    xs, ys = nums[0::2], nums[1::2]
    boxes[sym.get('id')] = (min(xs), min(ys), max(xs), max(ys)) if xs else None
for e in root.iter():
    if e.tag == svg + 'use':
        b = boxes[e.get(href).lstrip('#')]
        x, y = float(e.get('x')), float(e.get('y'))
        box = 'blank' if b is None else '%r %r %r %r' % (x + b[0], y + b[1], x + b[2], y + b[3])
        print('glyph', e.get(href).lstrip('#'), repr(x), repr(y), box)
    elif e.tag == svg + 'stop':
        c = rgb(e.get('style'), 'stop-color')
        print('stop', *c, 1, e.get('offset'))
    else:
        c = rgb(e.get('style'), 'fill')
        if c is not None:
            m = re.search(r'fill-opacity:([\d.]+)', e.get('style'))
            print('fill', *c, m.group(1) if m else 1, 0)
)py";
  const fs::path script = writeTemp("read_svg.py", kScript);
  const fs::path file = writeTemp("legend.svg", svg);
  const std::string out =
      runCommand("/usr/bin/python3 " + script.string() + " " + file.string() + " 2>&1");
  SvgFacts facts;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string kind;
    words >> kind;
    std::string rest;
    std::getline(words >> std::ws, rest);
    if (kind == "error") {
      facts.error = rest;
    } else if (kind == "size") {
      std::istringstream(rest) >> facts.width >> facts.height;
    } else if (kind == "viewbox") {
      facts.viewBox = rest;
    } else if (kind == "title") {
      facts.title = rest;
    } else if (kind == "desc") {
      facts.desc = rest;
    } else if (kind == "glyph") {
      SvgGlyph g;
      std::istringstream f(rest);
      std::string first;
      f >> g.id >> g.x >> g.y >> first;
      g.inked = first != "blank";
      if (g.inked) {
        g.x0 = std::stod(first);
        f >> g.y0 >> g.x1 >> g.y1;
      }
      facts.glyphs.push_back(g);
    } else if (kind == "stop" || kind == "fill") {
      SvgColor c;
      std::istringstream(rest) >> c.r >> c.g >> c.b >> c.opacity >> c.offset;
      (kind == "stop" ? facts.stops : facts.fills).push_back(c);
    } else {
      facts.error += "unexpected output: " + line + "\n";
    }
  }
  return facts;
}

// The code points of valid UTF-8 text (the layout's is).
std::vector<std::uint32_t> codePoints(const std::string& utf8) {
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < utf8.size();) {
    const auto b = static_cast<unsigned char>(utf8[i]);
    const int extra = b < 0x80 ? 0 : b < 0xE0 ? 1 : b < 0xF0 ? 2 : 3;
    std::uint32_t cp = extra == 0 ? b : b & (0x3F >> extra);
    for (int k = 1; k <= extra; ++k)
      cp = (cp << 6) | (static_cast<unsigned char>(utf8[i + k]) & 0x3F);
    out.push_back(cp);
    i += static_cast<std::size_t>(extra) + 1;
  }
  return out;
}

// ---- Raster

float luminance(const glm::vec4& c) {
  return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}

// A film whose every pixel (colour and AOVs) is a distinct function of its position.
PixelResult blankPixel() {
  return {glm::vec4(0.0f), std::numeric_limits<float>::infinity(), glm::vec3(0.0f), 1.0f,
          kBackgroundId};
}

PixelResult pattern(int x, int y) {
  PixelResult p;
  const float fx = static_cast<float>(x % 97) / 97.0f;
  const float fy = static_cast<float>(y % 89) / 89.0f;
  p.rgba = glm::vec4(fx * 0.5f, fy * 0.5f, 0.25f, 0.5f + 0.5f * fx);
  p.depth = static_cast<float>(x + y) + 0.5f;
  p.normal = glm::vec3(fx, fy, 1.0f);
  p.ao = fy;
  p.id = static_cast<std::uint32_t>(y * 100003 + x);
  return p;
}

bool sameBits(const PixelResult& a, const PixelResult& b) {
  return std::memcmp(&a.rgba, &b.rgba, sizeof a.rgba) == 0 &&
         std::memcmp(&a.depth, &b.depth, sizeof a.depth) == 0 &&
         std::memcmp(&a.normal, &b.normal, sizeof a.normal) == 0 &&
         std::memcmp(&a.ao, &b.ao, sizeof a.ao) == 0 && a.id == b.id;
}

void fillFilm(ImageFilm& film, bool blank) {
  for (const TileRect& r : makeTiles(film.width(), film.height(), 64)) {
    TileBuffer t{r, {}};
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x) t.pixels.push_back(blank ? blankPixel() : pattern(x, y));
    film.consume(t);
  }
}

bool inside(const PixelRect& r, int x, int y) {
  return x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1;
}

TEST(ColorbarRaster, DisabledDrawsNothing) {
  ColorbarSpec spec = legendSpec();
  spec.enabled = false;
  EXPECT_TRUE(rasterizeColorbar(spec, viridis(), 0.0, 1.0, 800, 600).empty());
  ImageFilm film(64, 48);
  fillFilm(film, false);
  EXPECT_TRUE(drawColorbar(film, spec, viridis(), 0.0, 1.0).empty());
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) ASSERT_TRUE(sameBits(film.at(x, y), pattern(x, y)));
}

TEST(ColorbarRaster, TopRightVerticalOnAPatternedFilm) {
  constexpr int kW = 800, kH = 600;
  const ColorbarSpec spec = legendSpec();
  const double lo = 0.0, hi = 2.5;
  ImageFilm film(kW, kH);
  fillFilm(film, false);
  const std::vector<std::string> warnings = drawColorbar(film, spec, viridis(), lo, hi);
  EXPECT_TRUE(warnings.empty());
  const ColorbarRaster raster = rasterizeColorbar(spec, viridis(), lo, hi, kW, kH);
  const ColorbarLayout& L = raster.layout;
  const PixelRect& box = L.box;

  // In the top-right corner, the margin away from both edges, within the image.
  const int margin = static_cast<int>(std::lround(spec.margin * kH));
  EXPECT_EQ(box.x1, kW - margin);
  EXPECT_EQ(box.y0, margin);
  EXPECT_GT(box.x0, kW / 2);
  EXPECT_LT(box.y1, kH * 3 / 4);
  EXPECT_EQ(L.bar.height(), static_cast<int>(std::lround(spec.length * kH)));
  EXPECT_EQ(L.bar.width(), static_cast<int>(std::lround(spec.thickness * kH)));

  // Outside the box: bit-identical, AOVs included; inside: the AOVs too.
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const PixelResult& p = film.at(x, y);
      const PixelResult want = pattern(x, y);
      if (!inside(box, x, y)) {
        ASSERT_TRUE(sameBits(p, want)) << x << "," << y;
      } else {
        ASSERT_EQ(p.id, want.id);
        ASSERT_EQ(p.depth, want.depth);
      }
    }
  }

  // The bar: each row is the colormap at that row's value, lo at the bottom, opaque.
  const PixelRect& bar = L.bar;
  for (int y = bar.y0; y < bar.y1; ++y) {
    const float t = static_cast<float>((bar.y1 - y - 0.5) / bar.height());
    const glm::vec3 want = viridis()(t);
    for (int x : {bar.x0, (bar.x0 + bar.x1) / 2, bar.x1 - 1}) {
      const glm::vec4 got = film.at(x, y).rgba;
      ASSERT_NEAR(got.r, want.r, 1e-6f) << x << "," << y;
      ASSERT_NEAR(got.g, want.g, 1e-6f);
      ASSERT_NEAR(got.b, want.b, 1e-6f);
      ASSERT_EQ(got.a, 1.0f);
    }
  }

  // Tick marks: runs of dark pixels just outside the outline, one per tick, each centred on
  // the row where the bar shows the tick's own colour.
  const int column = bar.x1 + L.outlineWidth + 1;
  std::vector<double> runs;
  int start = -1;
  for (int y = bar.y0 - L.outlineWidth; y <= bar.y1 + L.outlineWidth; ++y) {
    const bool dark = y < bar.y1 + L.outlineWidth && luminance(film.at(column, y).rgba) < 0.05f;
    if (dark && start < 0) start = y;
    if (!dark && start >= 0) {
      runs.push_back(0.5 * (start + y));
      start = -1;
    }
  }
  ASSERT_EQ(L.ticks, niceTicks(lo, hi, spec.tickCount));
  ASSERT_EQ(runs.size(), L.ticks.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const double where = bar.y1 - (L.ticks[i] - lo) / (hi - lo) * bar.height();
    EXPECT_NEAR(runs[runs.size() - 1 - i], where, 1.0) << "tick " << L.ticks[i];
    const int row = std::clamp(static_cast<int>(std::floor(where)), bar.y0, bar.y1 - 1);
    const glm::vec3 want = viridis()(static_cast<float>((L.ticks[i] - lo) / (hi - lo)));
    const glm::vec4 got = film.at((bar.x0 + bar.x1) / 2, row).rgba;
    EXPECT_NEAR(got.g, want.g, 0.01f) << "bar colour at tick " << L.ticks[i];
  }

  // Text: dark pixels in every label's box and the title's; none in the gaps between labels.
  auto darkPixels = [&](const PixelRect& r) {
    int n = 0;
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x) n += luminance(film.at(x, y).rgba) < 0.1f;
    return n;
  };
  ASSERT_EQ(L.labelBoxes.size(), L.ticks.size());
  EXPECT_EQ(L.labels.front(), "0");
  EXPECT_EQ(L.labels.back(), "2.5");
  for (std::size_t i = 0; i < L.labelBoxes.size(); ++i) {
    const PixelRect& b = L.labelBoxes[i];
    EXPECT_GT(b.x0, bar.x1 + L.outlineWidth) << "label right of the ticks";
    EXPECT_TRUE(inside(box, b.x0, b.y0) && inside(box, b.x1 - 1, b.y1 - 1));
    EXPECT_GE(darkPixels(b), L.fontPixels) << L.labels[i];
    EXPECT_NEAR(0.5 * (b.y0 + b.y1), L.tickPositions[i], 0.15 * L.fontPixels + 1.0);
    if (i > 0) {
      const PixelRect gap{b.x0, L.labelBoxes[i].y1, b.x1, L.labelBoxes[i - 1].y0};
      EXPECT_EQ(darkPixels(gap), 0) << "between " << L.labels[i - 1] << " and " << L.labels[i];
    }
  }
  EXPECT_EQ(L.title, "|v| (m/s)");
  EXPECT_LT(L.titleBox.y1, bar.y0);
  EXPECT_GE(darkPixels(L.titleBox), 4 * L.fontPixels);

  // The background: premultiplied 80 % white over the film, in a corner of the box.
  const glm::vec4 under = pattern(box.x0, box.y1 - 1).rgba;
  const glm::vec4 got = film.at(box.x0, box.y1 - 1).rgba;
  EXPECT_NEAR(got.r, 0.8f + under.r * 0.2f, 1e-6f);
  EXPECT_NEAR(got.a, 0.8f + under.a * 0.2f, 1e-6f);
}

TEST(ColorbarRaster, WrittenPngHasTheColormapsSrgbValues) {
  constexpr int kW = 400, kH = 300;
  ImageFilm film(kW, kH);
  fillFilm(film, true);
  ColorbarSpec spec = legendSpec();
  spec.orientation = scene::BarOrientation::Horizontal;
  spec.corner = scene::Corner::BottomLeft;
  drawColorbar(film, spec, viridis(), -1.0, 1.0);
  const PixelRect bar = rasterizeColorbar(spec, viridis(), -1.0, 1.0, kW, kH).layout.bar;
  const fs::path png = fs::path(::testing::TempDir()) / "colorbar_test.png";
  ImageMetadata meta;
  meta.version = "test";
  writeImage(png, film, {}, meta);
  OIIO::ImageBuf read(png.string());
  ASSERT_TRUE(read.read(0, 0, true, OIIO::TypeDesc::UINT8)) << read.geterror();
  for (int x = bar.x0; x < bar.x1; ++x) {
    const float t = static_cast<float>((x - bar.x0 + 0.5) / bar.width());
    const glm::vec3 linear = viridis()(t);
    float px[3];
    read.getpixel(x, (bar.y0 + bar.y1) / 2, px, 3);
    for (int c = 0; c < 3; ++c) {
      const float want = std::round(materials::linearToSrgb(linear[c]) * 255.0f);
      ASSERT_NEAR(px[c] * 255.0f, want, 1.0f) << "x " << x << " channel " << c;
    }
  }
  fs::remove(png);
}

constexpr PixelRect kNoBounds{std::numeric_limits<int>::max(), std::numeric_limits<int>::max(),
                              std::numeric_limits<int>::min(), std::numeric_limits<int>::min()};

bool transparentBlack(const glm::vec4& c) {
  return c.r == 0.0f && c.g == 0.0f && c.b == 0.0f && c.a == 0.0f;
}

void grow(PixelRect& bounds, int x, int y) {
  bounds = {std::min(bounds.x0, x), std::min(bounds.y0, y), std::max(bounds.x1, x + 1),
            std::max(bounds.y1, y + 1)};
}

// The pixels a raster changes (compositing skips its transparent black ones).
PixelRect touchedBounds(const ColorbarRaster& r) {
  PixelRect bounds = kNoBounds;
  for (int y = r.rect.y0; y < r.rect.y1; ++y)
    for (int x = r.rect.x0; x < r.rect.x1; ++x)
      if (!transparentBlack(
              r.rgba[static_cast<std::size_t>(y - r.rect.y0) * r.rect.width() + (x - r.rect.x0)]))
        grow(bounds, x, y);
  return bounds;
}

// The bounding box of the non-blank pixels of every tile it is given.
class BoundsSink final : public TileSink {
 public:
  void consume(const TileBuffer& tile) override {
    ++tiles;
    for (int y = tile.rect.y0; y < tile.rect.y1; ++y)
      for (int x = tile.rect.x0; x < tile.rect.x1; ++x)
        if (!transparentBlack(tile.at(x, y).rgba)) grow(bounds, x, y);
  }
  PixelRect bounds = kNoBounds;
  int tiles = 0;
};

TEST(ColorbarRaster, StreamedTilesChangeOnlyTheLegend) {
  // The path of wall-size prints: blank tiles through a ColorbarSink, no image-sized buffer.
  constexpr int kW = 4000, kH = 3000, kTile = 256;
  const ColorbarRaster raster = rasterizeColorbar(legendSpec(), viridis(), 0.0, 1.0, kW, kH);
  BoundsSink bounds;
  ColorbarSink sink(bounds, raster);
  const std::vector<TileRect> tiles = makeTiles(kW, kH, kTile);
  for (const TileRect& r : tiles) {
    sink.consume(
        TileBuffer{r, std::vector<PixelResult>(static_cast<std::size_t>(r.area()), blankPixel())});
  }
  EXPECT_EQ(bounds.tiles, static_cast<int>(tiles.size()));
  const PixelRect want = touchedBounds(raster);
  EXPECT_EQ(bounds.bounds.x0, want.x0);
  EXPECT_EQ(bounds.bounds.y0, want.y0);
  EXPECT_EQ(bounds.bounds.x1, want.x1);
  EXPECT_EQ(bounds.bounds.y1, want.y1);
  // With its background the legend fills its box.
  EXPECT_EQ(want.x0, raster.layout.box.x0);
  EXPECT_EQ(want.y1, raster.layout.box.y1);
}

TEST(ColorbarRaster, ScalesWithTheResolution) {
  constexpr int kScale = 10;
  constexpr int kW = 800, kH = 600;
  // Tolerance at the small size: glyph advances are whole pixels at each size (hinting).
  constexpr double kTolerance = 3.0;
  for (const scene::BarOrientation o :
       {scene::BarOrientation::Vertical, scene::BarOrientation::Horizontal}) {
    for (const bool background : {true, false}) {
      ColorbarSpec spec = legendSpec();
      spec.orientation = o;
      spec.background = background;
      spec.corner = scene::Corner::BottomRight;
      const ColorbarRaster small = rasterizeColorbar(spec, viridis(), 12.0, 1870.0, kW, kH);
      const ColorbarRaster big =
          rasterizeColorbar(spec, viridis(), 12.0, 1870.0, kW * kScale, kH * kScale);
      const PixelRect s = touchedBounds(small);
      const PixelRect b = touchedBounds(big);
      const std::string what =
          std::string(o == scene::BarOrientation::Vertical ? "vertical" : "horizontal") +
          (background ? " with box" : " bare");
      EXPECT_NEAR(b.x0 / double(kScale), s.x0, kTolerance) << what;
      EXPECT_NEAR(b.y0 / double(kScale), s.y0, kTolerance) << what;
      EXPECT_NEAR(b.x1 / double(kScale), s.x1, kTolerance) << what;
      EXPECT_NEAR(b.y1 / double(kScale), s.y1, kTolerance) << what;
      EXPECT_EQ(big.layout.bar.width(), kScale * small.layout.bar.width()) << what;
      EXPECT_EQ(big.layout.bar.height(), kScale * small.layout.bar.height()) << what;
      EXPECT_EQ(big.layout.ticks, small.layout.ticks) << what;
      // Touched pixels stay within the reported box (equal to it with a background).
      const PixelRect& box = big.layout.box;
      EXPECT_TRUE(b.x0 >= box.x0 && b.y0 >= box.y0 && b.x1 <= box.x1 && b.y1 <= box.y1) << what;
      if (background) {
        EXPECT_TRUE(b.x0 == box.x0 && b.y0 == box.y0 && b.x1 == box.x1 && b.y1 == box.y1) << what;
      }
    }
  }
}

TEST(ColorbarRaster, EveryCornerAndOrientationFitsItsCorner) {
  constexpr int kW = 640, kH = 480;
  for (const scene::Corner c : {scene::Corner::TopLeft, scene::Corner::TopRight,
                                scene::Corner::BottomLeft, scene::Corner::BottomRight}) {
    for (const scene::BarOrientation o :
         {scene::BarOrientation::Vertical, scene::BarOrientation::Horizontal}) {
      ColorbarSpec spec = legendSpec();
      spec.corner = c;
      spec.orientation = o;
      const ColorbarRaster r = rasterizeColorbar(spec, viridis(), -3.2e-4, 3.2e-4, kW, kH);
      const PixelRect& box = r.layout.box;
      const std::string what = "corner " + std::to_string(static_cast<int>(c)) + " orientation " +
                               std::to_string(static_cast<int>(o));
      // Fits: nothing clipped.
      EXPECT_TRUE(r.rect.x0 == box.x0 && r.rect.y0 == box.y0 && r.rect.x1 == box.x1 &&
                  r.rect.y1 == box.y1)
          << what;
      const bool left = c == scene::Corner::TopLeft || c == scene::Corner::BottomLeft;
      const bool top = c == scene::Corner::TopLeft || c == scene::Corner::TopRight;
      const int margin = static_cast<int>(std::lround(spec.margin * kH));
      EXPECT_EQ(left ? box.x0 : kW - box.x1, margin) << what;
      EXPECT_EQ(top ? box.y0 : kH - box.y1, margin) << what;
      EXPECT_LT(left ? box.x1 : kW - box.x0, kW * 3 / 4) << what;
      EXPECT_LT(top ? box.y1 : kH - box.y0, kH * 3 / 4) << what;
      EXPECT_EQ(r.layout.title, "|v| (10\xE2\x81\xBB\xE2\x81\xB4 m/s)") << what;
      EXPECT_EQ(r.layout.labels.front(), std::string(kMinus) + "3") << what;
      // Labels never overlap each other or the title.
      for (std::size_t i = 0; i < r.layout.labelBoxes.size(); ++i) {
        for (std::size_t j = i + 1; j < r.layout.labelBoxes.size(); ++j) {
          const PixelRect& a = r.layout.labelBoxes[i];
          const PixelRect& b = r.layout.labelBoxes[j];
          EXPECT_TRUE(a.x1 <= b.x0 || b.x1 <= a.x0 || a.y1 <= b.y0 || b.y1 <= a.y0) << what;
        }
        const PixelRect& a = r.layout.labelBoxes[i];
        const PixelRect& t = r.layout.titleBox;
        EXPECT_TRUE(a.x1 <= t.x0 || t.x1 <= a.x0 || a.y1 <= t.y0 || t.y1 <= a.y0) << what;
      }
    }
  }
}

// Rows in the label's minus sign (left of its digits) that hold dark ink.
int minusInkRows(const ColorbarRaster& r, std::size_t label) {
  const PixelRect& b = r.layout.labelBoxes[label];
  const int w = r.rect.width();
  int rows = 0;
  const int minusWidth = r.layout.fontPixels / 2;
  for (int y = b.y0; y < b.y1; ++y) {
    bool dark = false;
    for (int x = b.x0; x < b.x0 + minusWidth; ++x) {
      const glm::vec4& p = r.rgba[static_cast<std::size_t>(y - r.rect.y0) * w + (x - r.rect.x0)];
      dark = dark || luminance(p) < 0.3f;
    }
    rows += dark;
  }
  return rows;
}

TEST(ColorbarRaster, MinusSignIsABarWithoutAStem) {
  ColorbarSpec spec = legendSpec();
  const ColorbarRaster r = rasterizeColorbar(spec, viridis(), -3.2e-4, 3.2e-4, 2000, 1500);
  ASSERT_EQ(r.layout.labels.front(), std::string(kMinus) + "3");
  const int rows = minusInkRows(r, 0);
  EXPECT_GE(rows, 1);
  // DejaVu's minus is about 0.09 em thick; a '+' would span about 0.6 em.
  EXPECT_LE(rows, static_cast<int>(0.2 * r.layout.fontPixels)) << rows << " dark rows";
  // And as wide as a '+' (0.84 em of advance, about 0.6 em of ink), where a hyphen's ink is
  // 0.3 em: the label "−3" is wider than "3" by more than a hyphen would add.
  const PixelRect& minus3 = r.layout.labelBoxes.front();
  const PixelRect& three = r.layout.labelBoxes.back();
  EXPECT_GT(minus3.width() - three.width(), 0.6 * r.layout.fontPixels);
}

TEST(ColorbarRaster, DegenerateRangesAndTinyImages) {
  const ColorbarSpec spec = legendSpec();
  EXPECT_THROW(rasterizeColorbar(spec, viridis(), kNaN, 1.0, 800, 600), ColorbarError);
  EXPECT_THROW(rasterizeColorbar(spec, viridis(), 0.0, -kInf, 800, 600), ColorbarError);
  EXPECT_THROW(rasterizeColorbar(spec, viridis(), 0.0, 1.0, 0, 600), std::invalid_argument);

  // lo == hi: one tick, mid-bar, and the bar all the colour the glyphs got.
  const ColorbarRaster one = rasterizeColorbar(spec, viridis(), 4.0, 4.0, 800, 600);
  ASSERT_EQ(one.layout.labels, std::vector<std::string>{"4"});
  const PixelRect& bar = one.layout.bar;
  EXPECT_NEAR(one.layout.tickPositions[0], 0.5 * (bar.y0 + bar.y1), 0.5);
  const int w = one.rect.width();
  for (int y = bar.y0; y < bar.y1; ++y) {
    const glm::vec4& p =
        one.rgba[static_cast<std::size_t>(y - one.rect.y0) * w + (bar.x0 - one.rect.x0)];
    ASSERT_EQ(glm::vec3(p), viridis()(0.0f));
  }

  // Reversed: lo at the bottom still, so the labels read downward.
  const ColorbarRaster reversed = rasterizeColorbar(spec, viridis(), 1.0, 0.0, 800, 600);
  EXPECT_EQ(reversed.layout.labels.front(), "0");
  EXPECT_LT(reversed.layout.tickPositions.front(), reversed.layout.tickPositions.back());

  // An image smaller than the legend: clipped, never out of bounds.
  for (const auto& [w2, h2] : {std::pair{1, 1}, std::pair{50, 40}, std::pair{3000, 20}}) {
    ImageFilm film(w2, h2);
    fillFilm(film, false);
    EXPECT_NO_THROW(drawColorbar(film, spec, viridis(), 0.0, 1.0)) << w2 << "x" << h2;
    const ColorbarRaster r = rasterizeColorbar(spec, viridis(), 0.0, 1.0, w2, h2);
    EXPECT_TRUE(r.rect.x0 >= 0 && r.rect.y0 >= 0 && r.rect.x1 <= w2 && r.rect.y1 <= h2);
    EXPECT_EQ(r.rgba.size(), static_cast<std::size_t>(r.rect.area()));
  }
}

TEST(ColorbarRaster, TransparentFilmGetsTheBoxAlpha) {
  ImageFilm film(320, 240);
  fillFilm(film, true);
  const ColorbarSpec spec = legendSpec();
  drawColorbar(film, spec, viridis(), 0.0, 1.0);
  const ColorbarRaster r = rasterizeColorbar(spec, viridis(), 0.0, 1.0, 320, 240);
  EXPECT_FLOAT_EQ(film.at(r.layout.box.x0, r.layout.box.y0).rgba.a, spec.backgroundOpacity);
  EXPECT_FLOAT_EQ(film.at(r.layout.bar.x0, r.layout.bar.y0).rgba.a, 1.0f);
  EXPECT_EQ(film.at(r.layout.box.x0 - 1, r.layout.box.y0).rgba, glm::vec4(0.0f));
}

TEST(ColorbarRaster, FontsAndCharacters) {
  ColorbarSpec spec = legendSpec();
  spec.font = "/nonexistent/NoSuchFont.ttf";
  try {
    rasterizeColorbar(spec, viridis(), 0.0, 1.0, 800, 600);
    ADD_FAILURE() << "a missing font was accepted";
  } catch (const ColorbarError& e) {
    EXPECT_NE(std::string(e.what()).find("NoSuchFont"), std::string::npos) << e.what();
  }
  spec.font = writeTemp("not-a-font.ttf", "plain text").string();
  EXPECT_THROW(rasterizeColorbar(spec, viridis(), 0.0, 1.0, 800, 600), ColorbarError);
  // The default is DejaVu Sans by its file: naming the file gives the same pixels.
  spec.font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  const ColorbarRaster named = rasterizeColorbar(spec, viridis(), 0.0, 1.0, 800, 600);
  spec.font.clear();
  EXPECT_EQ(named.rgba, rasterizeColorbar(spec, viridis(), 0.0, 1.0, 800, 600).rgba);
  // Another font file is another font.
  spec.font = "/usr/share/fonts/truetype/dejavu/DejaVuSerif.ttf";
  EXPECT_NE(named.rgba, rasterizeColorbar(spec, viridis(), 0.0, 1.0, 800, 600).rgba);
  spec.font.clear();

  // Superscripts, µ and the minus sign are in DejaVu Sans: no warning.
  spec.units = "\xC2\xB5m/s\xC2\xB2 \xE2\x88\x92";
  const ColorbarRaster latin = rasterizeColorbar(spec, viridis(), 0.0, 1.0, 800, 600);
  EXPECT_TRUE(latin.warnings.empty()) << latin.warnings.front();
  EXPECT_EQ(latin.layout.title, "|v| (\xC2\xB5m/s\xC2\xB2 \xE2\x88\x92)");
  // A CJK character is not: it is drawn as a box, and the warning says so.
  spec.units = "\xE6\xBC\xA2";
  const ColorbarRaster cjk = rasterizeColorbar(spec, viridis(), 0.0, 1.0, 800, 600);
  ASSERT_EQ(cjk.warnings.size(), 1u);
  EXPECT_NE(cjk.warnings[0].find("drawn as boxes"), std::string::npos) << cjk.warnings[0];
  // Control characters and bad UTF-8 do not break the line or the layout.
  spec.units =
      "a\nb\x01"
      "c\xFF";
  const ColorbarRaster odd = rasterizeColorbar(spec, viridis(), 0.0, 1.0, 800, 600);
  EXPECT_EQ(odd.layout.title, "|v| (a b c\xEF\xBF\xBD)");
  EXPECT_LT(odd.layout.titleBox.height(), 2 * odd.layout.fontPixels);
}

TEST(ColorbarRaster, SamePixelsEveryTime) {
  // A fresh font map and layout each call; the font options fix everything else.
  for (const scene::BarOrientation o :
       {scene::BarOrientation::Vertical, scene::BarOrientation::Horizontal}) {
    ColorbarSpec spec = legendSpec();
    spec.orientation = o;
    const ColorbarRaster a = rasterizeColorbar(spec, viridis(), -3.2e-4, 3.2e-4, 1024, 768);
    const ColorbarRaster b = rasterizeColorbar(spec, viridis(), -3.2e-4, 3.2e-4, 1024, 768);
    ASSERT_EQ(a.rgba.size(), b.rgba.size());
    EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(glm::vec4)), 0);
    EXPECT_EQ(colorbarSvg(spec, viridis(), -3.2e-4, 3.2e-4, 1024, 768),
              colorbarSvg(spec, viridis(), -3.2e-4, 3.2e-4, 1024, 768));
  }
}

TEST(ColorbarRaster, PosterSizeIsQuick) {
  constexpr int kW = 20000, kH = 15000;
  const ColorbarSpec spec = legendSpec();
  const auto start = std::chrono::steady_clock::now();
  const ColorbarRaster r = rasterizeColorbar(spec, viridis(), -3.2e-4, 3.2e-4, kW, kH);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("[ poster   ] %d x %d legend: %d x %d px, font %d px, %.0f ms\n", kW, kH,
              r.rect.width(), r.rect.height(), r.layout.fontPixels, seconds * 1e3);
  RecordProperty("poster_ms", static_cast<int>(seconds * 1e3));
  EXPECT_EQ(r.layout.fontPixels, static_cast<int>(std::lround(spec.fontSize * kH)));
  EXPECT_EQ(r.layout.bar.height(), static_cast<int>(std::lround(spec.length * kH)));
}

// ---- SVG

bool sameColor(const SvgColor& c, int r, int g, int b) {
  return c.r == r && c.g == g && c.b == b;
}

TEST(ColorbarSvg, IsWellFormedWithAFullGradient) {
  ColorbarSpec spec = legendSpec();
  spec.title = "a < b & \"c\" > 'd'\x01";
  spec.units = "\xC2\xB5m/s\xC2\xB2";  // µm/s²
  const std::string svg = colorbarSvg(spec, viridis(), -3.2e-4, 3.2e-4, 800, 600);
  const ColorbarRaster r = rasterizeColorbar(spec, viridis(), -3.2e-4, 3.2e-4, 800, 600);
  const SvgFacts f = readSvg(svg);
  ASSERT_EQ(f.error, "") << svg.substr(0, 2000);
  // One SVG unit per image pixel: the legend box's size.
  EXPECT_EQ(f.width, r.layout.box.width());
  EXPECT_EQ(f.height, r.layout.box.height());
  EXPECT_EQ(f.viewBox, "0 0 " + std::to_string(r.layout.box.width()) + " " +
                           std::to_string(r.layout.box.height()));
  // The metadata reads back as the drawn text (the control character became a space).
  EXPECT_EQ(f.title, "a < b & \"c\" > 'd'  (10\xE2\x81\xBB\xE2\x81\xB4 \xC2\xB5m/s\xC2\xB2)");
  EXPECT_EQ(f.title, r.layout.title);
  EXPECT_NE(f.desc.find("viridis over [-0.00032, 0.00032]"), std::string::npos) << f.desc;
  EXPECT_NE(f.desc.find(std::string(kMinus) + "3, " + kMinus + "2, " + kMinus + "1, 0, 1, 2, 3"),
            std::string::npos)
      << f.desc;
  // The gradient: 256 stops from the colormap's start to its end, as 8-bit sRGB.
  ASSERT_EQ(f.stops.size(), 256u);
  EXPECT_TRUE(sameColor(f.stops.front(), 0x44, 0x01, 0x54));
  EXPECT_TRUE(sameColor(f.stops.back(), 0xfd, 0xe7, 0x25));
  EXPECT_EQ(f.stops.front().offset, 0.0);
  EXPECT_EQ(f.stops.back().offset, 1.0);
  for (std::size_t i = 1; i < f.stops.size(); ++i)
    EXPECT_GT(f.stops[i].offset, f.stops[i - 1].offset);
  // The box: 80 % white.
  ASSERT_FALSE(f.fills.empty());
  EXPECT_TRUE(sameColor(f.fills.front(), 255, 255, 255));
  EXPECT_NEAR(f.fills.front().opacity, 0.8, 1e-6);
}

PixelRect unite(const PixelRect& a, const PixelRect& b) {
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

// The rounded-out ink box of the raster's pixels with any coverage inside `r`.
PixelRect inkIn(const ColorbarRaster& raster, const PixelRect& r) {
  PixelRect bounds = kNoBounds;
  const int w = raster.rect.width();
  for (int y = std::max(r.y0, raster.rect.y0); y < std::min(r.y1, raster.rect.y1); ++y)
    for (int x = std::max(r.x0, raster.rect.x0); x < std::min(r.x1, raster.rect.x1); ++x)
      if (raster.rgba[static_cast<std::size_t>(y - raster.rect.y0) * w + (x - raster.rect.x0)].a >
          0.0f)
        grow(bounds, x, y);
  return bounds;
}

::testing::AssertionResult within(const PixelRect& a, const PixelRect& b, int pixels) {
  if (std::abs(a.x0 - b.x0) <= pixels && std::abs(a.y0 - b.y0) <= pixels &&
      std::abs(a.x1 - b.x1) <= pixels && std::abs(a.y1 - b.y1) <= pixels)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "[" << a.x0 << ", " << a.x1 << ") x [" << a.y0 << ", " << a.y1 << ") against [" << b.x0
         << ", " << b.x1 << ") x [" << b.y0 << ", " << b.y1 << ")";
}

TEST(ColorbarSvg, ShowsTheTicksAndLabelsTheRasterDraws) {
  constexpr int kW = 1600, kH = 1200;
  const double lo = -3.2e-4, hi = 3.2e-4;
  for (const scene::BarOrientation o :
       {scene::BarOrientation::Vertical, scene::BarOrientation::Horizontal}) {
    const std::string what = o == scene::BarOrientation::Vertical ? "vertical" : "horizontal";
    ColorbarSpec spec = legendSpec();
    spec.orientation = o;
    spec.background = false;  // every pixel with coverage is then the legend's own ink
    spec.units = "m/s\xC2\xB2";
    const ColorbarRaster r = rasterizeColorbar(spec, viridis(), lo, hi, kW, kH);
    const SvgFacts f = readSvg(colorbarSvg(spec, viridis(), lo, hi, kW, kH));
    ASSERT_EQ(f.error, "") << what;
    const ColorbarLayout& L = r.layout;
    ASSERT_EQ(L.ticks, niceTicks(lo, hi, spec.tickCount));
    ASSERT_EQ(L.labels,
              (std::vector<std::string>{std::string(kMinus) + "3", std::string(kMinus) + "2",
                                        std::string(kMinus) + "1", "0", "1", "2", "3"}));
    ASSERT_EQ(L.title, "|v| (10\xE2\x81\xBB\xE2\x81\xB4 m/s\xC2\xB2)");

    // The texts as the layout placed them, in drawing order, in image pixels.
    struct Text {
      std::string text;
      Pen pen;
      PixelRect box;
    };
    std::vector<Text> texts;
    for (std::size_t i = 0; i < L.labels.size(); ++i)
      texts.push_back({L.labels[i], L.labelPens[i], L.labelBoxes[i]});
    texts.push_back({L.title, L.titlePen, L.titleBox});
    // The SVG's origin is the box's corner.
    const double ox = L.box.x0, oy = L.box.y0;

    // Each glyph belongs to the text whose baseline its pen is on, between the text's start
    // and the end of its ink.
    std::vector<std::vector<const SvgGlyph*>> glyphs(texts.size());
    for (const SvgGlyph& g : f.glyphs) {
      int owner = -1;
      for (std::size_t k = 0; k < texts.size(); ++k) {
        const Text& t = texts[k];
        if (std::abs(g.y + oy - t.pen.baseline) < 1e-6 && g.x + ox > t.pen.x - 1e-6 &&
            g.x + ox < t.box.x1)
          owner = static_cast<int>(k);
      }
      ASSERT_GE(owner, 0) << what << ": a glyph at " << g.x << ", " << g.y << " is in no text";
      glyphs[static_cast<std::size_t>(owner)].push_back(&g);
    }

    std::map<std::uint32_t, std::string> glyphOf;
    std::map<std::string, std::uint32_t> characterOf;
    for (std::size_t k = 0; k < texts.size(); ++k) {
      const Text& t = texts[k];
      const std::vector<std::uint32_t> cps = codePoints(t.text);
      const std::vector<const SvgGlyph*>& mine = glyphs[k];
      // One glyph per character, starting at the pen, left to right, and one glyph for each
      // character throughout: the SVG spells the layout's text.
      ASSERT_EQ(mine.size(), cps.size()) << what << ": " << t.text;
      EXPECT_NEAR(mine.front()->x + ox, t.pen.x, 1e-6) << what << ": " << t.text;
      PixelRect outline = kNoBounds;
      for (std::size_t i = 0; i < cps.size(); ++i) {
        if (i > 0) {
          EXPECT_GT(mine[i]->x, mine[i - 1]->x) << t.text;
        }
        const auto [g, newCharacter] = glyphOf.emplace(cps[i], mine[i]->id);
        EXPECT_EQ(g->second, mine[i]->id)
            << what << ": U+" << std::hex << cps[i] << " in " << t.text;
        const auto [c, newGlyph] = characterOf.emplace(mine[i]->id, cps[i]);
        EXPECT_EQ(c->second, cps[i]) << what << ": glyph " << mine[i]->id << " in " << t.text;
        if (!mine[i]->inked) continue;
        outline = unite(outline, {static_cast<int>(std::floor(mine[i]->x0 + ox)),
                                  static_cast<int>(std::floor(mine[i]->y0 + oy)),
                                  static_cast<int>(std::ceil(mine[i]->x1 + ox)),
                                  static_cast<int>(std::ceil(mine[i]->y1 + oy))});
      }
      // The ink: the SVG's outlines, the layout's box and the raster's pixels agree to a pixel
      // (an outline's box is that of its points, and curves' control points may lie outside
      // the curve); the raster's ink lies inside the layout's box.
      EXPECT_TRUE(within(outline, t.box, 1)) << what << ": " << t.text;
      const PixelRect around{t.box.x0 - 1, t.box.y0 - 1, t.box.x1 + 1, t.box.y1 + 1};
      const PixelRect ink = inkIn(r, around);
      ASSERT_LT(ink.x0, ink.x1) << what << ": no ink for " << t.text;
      EXPECT_TRUE(ink.x0 >= t.box.x0 && ink.y0 >= t.box.y0 && ink.x1 <= t.box.x1 &&
                  ink.y1 <= t.box.y1)
          << what << ": " << t.text << ": " << within(ink, t.box, 0).message();
      EXPECT_TRUE(within(ink, outline, 1)) << what << ": " << t.text;
    }
    // The labels' minus is U+2212, a glyph of its own; the exponent's is the superscript one.
    EXPECT_TRUE(glyphOf.contains(0x2212)) << what;
    EXPECT_TRUE(glyphOf.contains(0x207B)) << what;
    EXPECT_FALSE(glyphOf.contains('-')) << what;
  }
}

TEST(ColorbarSvg, DegenerateAndBadRanges) {
  const SvgFacts one = readSvg(colorbarSvg(legendSpec(), viridis(), 2.0, 2.0));
  ASSERT_EQ(one.error, "");
  EXPECT_TRUE(one.stops.empty());  // one colour, no gradient
  EXPECT_TRUE(std::any_of(one.fills.begin(), one.fills.end(),
                          [](const SvgColor& c) { return sameColor(c, 0x44, 0x01, 0x54); }));
  EXPECT_THROW(colorbarSvg(legendSpec(), viridis(), kNaN, 1.0), ColorbarError);
  EXPECT_THROW(colorbarSvg(legendSpec(), viridis(), 0.0, kInf), ColorbarError);
}

}  // namespace
}  // namespace gt::tracer
