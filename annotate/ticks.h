// Tick values and their labels for a colour legend (annotate/colorbar.h), free of any drawing.
//
// Ticks (niceTicks): integer multiples of a step 1, 2 or 5 × 10^k, all inside [lo, hi], their
// count closest to the target (a tie goes to the larger step, as matplotlib's MaxNLocator, which
// never exceeds its bin count, would choose). The ends appear only when they are such multiples:
// [0, 1] → 0, 0.2, …, 1; [-3.2e-4, 3.2e-4] → -3e-4 … 3e-4 by 1e-4; [12, 1870] → 500, 1000, 1500.
// Each tick is the double nearest to its exact decimal (0.3, never 0.30000000000000004).
// A NaN or infinite end gives no ticks; lo > hi gives the ticks of [hi, lo]; lo == hi the one
// tick lo; a window too narrow for any nice step in double precision its two ends.
//
// Labels, format "auto": each tick's exact decimal with no trailing zeros ("0", "0.2", "1").
// When the largest |tick| is below 1e-3 or at least 1e5, the labels share a power of ten, as
// matplotlib's ScalarFormatter does with power limits (-4, 5) (its default (-5, 6) is for wide
// axes; a legend's label column is narrow): [-3.2e-4, 3.2e-4] is labelled "-3" … "3" with
// exponent -4. No additive offset is ever used (a reader should not have to add 1000 to every
// label). A printf format (scene/tick_format.h) is applied to the value as it is, with no common
// factor. Labels use ASCII '-' so the strings stay machine-readable; the legend draws U+2212.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace gt::annotate {

// Nice tick values in increasing order. targetCount is clamped to [2, 50].
std::vector<double> niceTicks(double lo, double hi, int targetCount);

struct TickLabels {
  std::vector<std::string> labels;  // one per tick, already divided by 10^exponent
  int exponent = 0;                 // the shared power of ten; 0 for printf formats
};
// Throws std::invalid_argument for a bad format (validateTickFormat).
TickLabels formatTicks(std::span<const double> ticks, std::string_view format);
std::vector<std::string> tickLabels(std::span<const double> ticks, std::string_view format);

// Throws std::invalid_argument ("colorbar.format: ...") unless scene::tickFormatProblem accepts
// `format`.
void validateTickFormat(std::string_view format);

}  // namespace gt::annotate
