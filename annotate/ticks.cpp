#include "annotate/ticks.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <stdexcept>

#include "scene/tick_format.h"

namespace gt::annotate {
namespace {

// ---- Tick selection
constexpr int kMinTickCount = 2;
constexpr int kMaxTargetTicks = 50;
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
constexpr std::size_t kLabelBuffer = 128;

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

}  // namespace

void validateTickFormat(std::string_view format) {
  if (const std::optional<std::string> problem = scene::tickFormatProblem(format))
    throw std::invalid_argument("colorbar.format: " + *problem);
}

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

}  // namespace gt::annotate
