#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/strutil.h>
#include <gtest/gtest.h>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "materials/colormap.h"
#include "tracer/colorbar.h"
#include "tracer/film.h"
#include "tracer/image_output.h"

namespace gt::tracer {
namespace {

namespace fs = std::filesystem;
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

  EXPECT_EQ(colorbarCornerFromString("bottom-left"), ColorbarCorner::BottomLeft);
  EXPECT_EQ(colorbarOrientationFromString("horizontal"), ColorbarOrientation::Horizontal);
  EXPECT_THROW(colorbarCornerFromString("top"), std::invalid_argument);
  EXPECT_THROW(colorbarOrientationFromString("diagonal"), std::invalid_argument);
}

// ---- SVG

// A small XML 1.0 well-formedness check: one root, balanced and properly nested tags, quoted
// attributes, no raw '<' in text or attributes, and '&' only in the predefined entities or
// character references. Returns "" when well-formed, else what is wrong.
std::string xmlProblem(const std::string& xml) {
  std::vector<std::string> stack;
  int roots = 0;
  std::size_t i = 0;
  auto checkText = [&](std::size_t from, std::size_t to) -> std::string {
    for (std::size_t k = from; k < to; ++k) {
      if (xml[k] == '<') return "raw '<' at " + std::to_string(k);
      if (xml[k] == '&') {
        const std::size_t semi = xml.find(';', k);
        if (semi == std::string::npos || semi > to)
          return "unterminated '&' at " + std::to_string(k);
        const std::string ref = xml.substr(k + 1, semi - k - 1);
        const bool named =
            ref == "amp" || ref == "lt" || ref == "gt" || ref == "quot" || ref == "apos";
        const bool numeric = ref.size() > 1 && ref[0] == '#';
        if (!named && !numeric) return "unknown entity &" + ref + ";";
      }
      const auto c = static_cast<unsigned char>(xml[k]);
      if (c < 0x20 && c != '\n' && c != '\r' && c != '\t') return "control character";
    }
    return "";
  };
  if (xml.rfind("<?xml", 0) == 0) i = xml.find("?>") + 2;
  while (i < xml.size()) {
    const std::size_t lt = xml.find('<', i);
    const std::size_t textEnd = lt == std::string::npos ? xml.size() : lt;
    if (std::string p = checkText(i, textEnd); !p.empty()) return p;
    if (stack.empty() && xml.find_first_not_of(" \n\r\t", i) < textEnd) return "text outside root";
    if (lt == std::string::npos) break;
    // Find the tag's end, skipping quoted attribute values.
    std::size_t k = lt + 1;
    char quote = 0;
    for (; k < xml.size(); ++k) {
      if (quote) {
        if (xml[k] == quote)
          quote = 0;
        else if (xml[k] == '<')
          return "'<' inside an attribute";
      } else if (xml[k] == '"' || xml[k] == '\'') {
        quote = xml[k];
      } else if (xml[k] == '>') {
        break;
      }
    }
    if (k >= xml.size()) return "unterminated tag";
    std::string tag = xml.substr(lt + 1, k - lt - 1);
    if (tag.empty()) return "empty tag";
    if (tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (stack.empty() || stack.back() != name) return "mismatched </" + name + ">";
      stack.pop_back();
    } else {
      const bool selfClosing = tag.back() == '/';
      if (selfClosing) tag.pop_back();
      const std::string name = tag.substr(0, tag.find_first_of(" \n\t"));
      // Attributes: name="value" pairs.
      std::size_t a = name.size();
      while (true) {
        a = tag.find_first_not_of(" \n\t", a);
        if (a == std::string::npos) break;
        const std::size_t eq = tag.find('=', a);
        if (eq == std::string::npos || eq + 1 >= tag.size() ||
            (tag[eq + 1] != '"' && tag[eq + 1] != '\''))
          return "unquoted attribute in <" + name + ">";
        const std::size_t close = tag.find(tag[eq + 1], eq + 2);
        if (close == std::string::npos) return "unterminated attribute in <" + name + ">";
        if (std::string p = checkText(lt + 1 + eq + 2, lt + 1 + close); !p.empty())
          return p + " in an attribute of <" + name + ">";
        a = close + 1;
      }
      if (stack.empty()) ++roots;
      if (!selfClosing) stack.push_back(name);
    }
    i = k + 1;
  }
  if (!stack.empty()) return "unclosed <" + stack.back() + ">";
  if (roots != 1) return std::to_string(roots) + " root elements";
  return "";
}

TEST(XmlChecker, CatchesTheMistakesItLooksFor) {
  EXPECT_EQ(xmlProblem("<a x=\"1\"><b/>t &amp; u</a>"), "");
  EXPECT_NE(xmlProblem("<a><b></a></b>"), "");
  EXPECT_NE(xmlProblem("<a>x & y</a>"), "");
  EXPECT_NE(xmlProblem("<a>x < y</a>"), "");
  EXPECT_NE(xmlProblem("<a x=\"<\"/>"), "");
  EXPECT_NE(xmlProblem("<a x=1/>"), "");
  EXPECT_NE(xmlProblem("<a/><b/>"), "");
  EXPECT_NE(xmlProblem("<a>"), "");
}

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

std::size_t count(const std::string& haystack, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t at = haystack.find(needle); at != std::string::npos;
       at = haystack.find(needle, at + 1))
    ++n;
  return n;
}

ColorbarSpec legendSpec() {
  ColorbarSpec spec;
  spec.enabled = true;
  spec.title = "|v|";
  spec.units = "m/s";
  return spec;
}

TEST(ColorbarSvg, IsWellFormedWithAFullGradient) {
  ColorbarSpec spec = legendSpec();
  spec.title = "a < b & \"c\" > 'd'\x01";
  spec.units = "\xC2\xB5m/s\xC2\xB2";  // µm/s²
  const std::string svg = colorbarSvg(spec, viridis(), -3.2e-4, 3.2e-4);
  EXPECT_EQ(xmlProblem(svg), "");
  EXPECT_EQ(count(svg, "<stop "), 256u);
  EXPECT_NE(svg.find("font-family=\"DejaVu Sans\""), std::string::npos);
  EXPECT_NE(svg.find("<linearGradient"), std::string::npos);
  EXPECT_NE(svg.find("a &lt; b &amp; &quot;c&quot; &gt; &apos;d&apos;"), std::string::npos);
  EXPECT_NE(svg.find("&#xB5;m/s"), std::string::npos);  // µ kept, as a reference
  for (char c : svg) EXPECT_LT(static_cast<unsigned char>(c), 0x80u) << "non-ASCII byte";
  // The gradient's ends are the colormap's ends, as 8-bit sRGB.
  EXPECT_NE(svg.find("offset=\"0\" stop-color=\"#440154\""), std::string::npos);
  EXPECT_NE(svg.find("offset=\"1\" stop-color=\"#fde725\""), std::string::npos);
}

TEST(ColorbarSvg, ParsesWithPythonsXmlParser) {
  ASSERT_TRUE(fs::exists("/usr/bin/python3"))
      << "/usr/bin/python3 not installed (Debian: python3); run scripts/install-deps.sh";
  for (const ColorbarOrientation o :
       {ColorbarOrientation::Vertical, ColorbarOrientation::Horizontal}) {
    ColorbarSpec spec = legendSpec();
    spec.orientation = o;
    spec.title = "<&>\"";
    spec.units = "m/s\xC2\xB2";
    const fs::path path = writeTemp("legend.svg", colorbarSvg(spec, viridis(), -3.2e-4, 3.2e-4));
    // Prints the number of stops, then each <text>'s full text, one a line.
    const std::string script =
        "import sys, xml.etree.ElementTree as ET\n"
        "root = ET.parse(sys.argv[1]).getroot()\n"
        "ns = '{http://www.w3.org/2000/svg}'\n"
        "assert root.tag == ns + 'svg', root.tag\n"
        "print(len(root.findall('.//' + ns + 'stop')))\n"
        "for t in root.iter(ns + 'text'): print(''.join(t.itertext()))\n";
    const fs::path scriptPath = writeTemp("check_svg.py", script);
    const std::string out =
        runCommand("/usr/bin/python3 " + scriptPath.string() + " " + path.string() + " 2>&1");
    std::vector<std::string> lines;
    std::istringstream in(out);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    ASSERT_EQ(lines.size(), 1u + 7u + 1u) << out;
    EXPECT_EQ(lines[0], "256");
    const std::vector<std::string> labels = {std::string(kMinus) + "3",
                                             std::string(kMinus) + "2",
                                             std::string(kMinus) + "1",
                                             "0",
                                             "1",
                                             "2",
                                             "3"};
    for (std::size_t i = 0; i < labels.size(); ++i) EXPECT_EQ(lines[1 + i], labels[i]);
    // The exponent and the ² are superscript tspans: their text follows on.
    EXPECT_EQ(lines[8], "<&>\" (10" + std::string(kMinus) + "4 m/s2)");
  }
}

TEST(ColorbarSvg, DegenerateAndBadRanges) {
  const std::string one = colorbarSvg(legendSpec(), viridis(), 2.0, 2.0);
  EXPECT_EQ(xmlProblem(one), "");
  EXPECT_EQ(count(one, "<stop "), 0u);  // one colour, no gradient
  EXPECT_NE(one.find("fill=\"#440154\""), std::string::npos);
  EXPECT_THROW(colorbarSvg(legendSpec(), viridis(), kNaN, 1.0), ColorbarError);
  EXPECT_THROW(colorbarSvg(legendSpec(), viridis(), 0.0, kInf), ColorbarError);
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

bool inside(const TileRect& r, int x, int y) {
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
  const TileRect& box = L.box;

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
  const TileRect& bar = L.bar;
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
  auto darkPixels = [&](const TileRect& r) {
    int n = 0;
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x) n += luminance(film.at(x, y).rgba) < 0.1f;
    return n;
  };
  ASSERT_EQ(L.labelBoxes.size(), L.ticks.size());
  EXPECT_EQ(L.labels.front(), "0");
  EXPECT_EQ(L.labels.back(), "2.5");
  for (std::size_t i = 0; i < L.labelBoxes.size(); ++i) {
    const TileRect& b = L.labelBoxes[i];
    EXPECT_GT(b.x0, bar.x1 + L.outlineWidth) << "label right of the ticks";
    EXPECT_TRUE(inside(box, b.x0, b.y0) && inside(box, b.x1 - 1, b.y1 - 1));
    EXPECT_GE(darkPixels(b), L.fontPixels) << L.labels[i];
    EXPECT_NEAR(0.5 * (b.y0 + b.y1), L.tickPositions[i], 0.15 * L.fontPixels + 1.0);
    if (i > 0) {
      const TileRect gap{b.x0, L.labelBoxes[i].y1, b.x1, L.labelBoxes[i - 1].y0};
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
  spec.orientation = ColorbarOrientation::Horizontal;
  spec.corner = ColorbarCorner::BottomLeft;
  drawColorbar(film, spec, viridis(), -1.0, 1.0);
  const TileRect bar = rasterizeColorbar(spec, viridis(), -1.0, 1.0, kW, kH).layout.bar;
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

constexpr TileRect kNoBounds{std::numeric_limits<int>::max(), std::numeric_limits<int>::max(),
                             std::numeric_limits<int>::min(), std::numeric_limits<int>::min()};

bool transparentBlack(const glm::vec4& c) {
  return c.r == 0.0f && c.g == 0.0f && c.b == 0.0f && c.a == 0.0f;
}

void grow(TileRect& bounds, int x, int y) {
  bounds = {std::min(bounds.x0, x), std::min(bounds.y0, y), std::max(bounds.x1, x + 1),
            std::max(bounds.y1, y + 1)};
}

// The pixels a raster changes (compositing skips its transparent black ones).
TileRect touchedBounds(const ColorbarRaster& r) {
  TileRect bounds = kNoBounds;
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
  TileRect bounds = kNoBounds;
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
  const TileRect want = touchedBounds(raster);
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
  for (const ColorbarOrientation o :
       {ColorbarOrientation::Vertical, ColorbarOrientation::Horizontal}) {
    for (const bool background : {true, false}) {
      ColorbarSpec spec = legendSpec();
      spec.orientation = o;
      spec.background = background;
      spec.corner = ColorbarCorner::BottomRight;
      const ColorbarRaster small = rasterizeColorbar(spec, viridis(), 12.0, 1870.0, kW, kH);
      const ColorbarRaster big =
          rasterizeColorbar(spec, viridis(), 12.0, 1870.0, kW * kScale, kH * kScale);
      const TileRect s = touchedBounds(small);
      const TileRect b = touchedBounds(big);
      const std::string what =
          std::string(o == ColorbarOrientation::Vertical ? "vertical" : "horizontal") +
          (background ? " with box" : " bare");
      EXPECT_NEAR(b.x0 / double(kScale), s.x0, kTolerance) << what;
      EXPECT_NEAR(b.y0 / double(kScale), s.y0, kTolerance) << what;
      EXPECT_NEAR(b.x1 / double(kScale), s.x1, kTolerance) << what;
      EXPECT_NEAR(b.y1 / double(kScale), s.y1, kTolerance) << what;
      EXPECT_EQ(big.layout.bar.width(), kScale * small.layout.bar.width()) << what;
      EXPECT_EQ(big.layout.bar.height(), kScale * small.layout.bar.height()) << what;
      EXPECT_EQ(big.layout.ticks, small.layout.ticks) << what;
      // Touched pixels stay within the reported box (equal to it with a background).
      const TileRect& box = big.layout.box;
      EXPECT_TRUE(b.x0 >= box.x0 && b.y0 >= box.y0 && b.x1 <= box.x1 && b.y1 <= box.y1) << what;
      if (background) {
        EXPECT_TRUE(b.x0 == box.x0 && b.y0 == box.y0 && b.x1 == box.x1 && b.y1 == box.y1) << what;
      }
    }
  }
}

TEST(ColorbarRaster, EveryCornerAndOrientationFitsItsCorner) {
  constexpr int kW = 640, kH = 480;
  for (const ColorbarCorner c : {ColorbarCorner::TopLeft, ColorbarCorner::TopRight,
                                 ColorbarCorner::BottomLeft, ColorbarCorner::BottomRight}) {
    for (const ColorbarOrientation o :
         {ColorbarOrientation::Vertical, ColorbarOrientation::Horizontal}) {
      ColorbarSpec spec = legendSpec();
      spec.corner = c;
      spec.orientation = o;
      const ColorbarRaster r = rasterizeColorbar(spec, viridis(), -3.2e-4, 3.2e-4, kW, kH);
      const TileRect& box = r.layout.box;
      const std::string what = "corner " + std::to_string(static_cast<int>(c)) + " orientation " +
                               std::to_string(static_cast<int>(o));
      // Fits: nothing clipped.
      EXPECT_TRUE(r.rect.x0 == box.x0 && r.rect.y0 == box.y0 && r.rect.x1 == box.x1 &&
                  r.rect.y1 == box.y1)
          << what;
      const bool left = c == ColorbarCorner::TopLeft || c == ColorbarCorner::BottomLeft;
      const bool top = c == ColorbarCorner::TopLeft || c == ColorbarCorner::TopRight;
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
          const TileRect& a = r.layout.labelBoxes[i];
          const TileRect& b = r.layout.labelBoxes[j];
          EXPECT_TRUE(a.x1 <= b.x0 || b.x1 <= a.x0 || a.y1 <= b.y0 || b.y1 <= a.y0) << what;
        }
        const TileRect& a = r.layout.labelBoxes[i];
        const TileRect& t = r.layout.titleBox;
        EXPECT_TRUE(a.x1 <= t.x0 || t.x1 <= a.x0 || a.y1 <= t.y0 || t.y1 <= a.y0) << what;
      }
    }
  }
}

// Rows in the label's minus sign (left of its digits) that hold dark ink.
int minusInkRows(const ColorbarRaster& r, std::size_t label) {
  const TileRect& b = r.layout.labelBoxes[label];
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
}

TEST(ColorbarRaster, DegenerateRangesAndTinyImages) {
  const ColorbarSpec spec = legendSpec();
  EXPECT_THROW(rasterizeColorbar(spec, viridis(), kNaN, 1.0, 800, 600), ColorbarError);
  EXPECT_THROW(rasterizeColorbar(spec, viridis(), 0.0, -kInf, 800, 600), ColorbarError);
  EXPECT_THROW(rasterizeColorbar(spec, viridis(), 0.0, 1.0, 0, 600), std::invalid_argument);

  // lo == hi: one tick, mid-bar, and the bar all the colour the glyphs got.
  const ColorbarRaster one = rasterizeColorbar(spec, viridis(), 4.0, 4.0, 800, 600);
  ASSERT_EQ(one.layout.labels, std::vector<std::string>{"4"});
  const TileRect& bar = one.layout.bar;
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
  spec.font = "DejaVuSans";  // by name, on OIIO's font path
  EXPECT_NO_THROW(rasterizeColorbar(spec, viridis(), 0.0, 1.0, 800, 600));

  spec.font.clear();
  spec.units = "m/s\xC2\xB2";  // superscripts are set from ASCII digits: no loss
  EXPECT_TRUE(rasterizeColorbar(spec, viridis(), 0.0, 1.0, 800, 600).warnings.empty());
  spec.units = "\xC2\xB5m/s";  // µ
  const ColorbarRaster r = rasterizeColorbar(spec, viridis(), 0.0, 1.0, 800, 600);
  // Either this OIIO draws it, or the legend says it could not.
  std::vector<std::uint32_t> probe;
  OIIO::Strutil::utf8_to_unicode("\xC2\xB5", probe);
  const bool oiioDecodes = probe.size() == 1 && probe[0] == 0xB5;
  EXPECT_EQ(r.warnings.empty(), oiioDecodes);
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

}  // namespace
}  // namespace gt::tracer
