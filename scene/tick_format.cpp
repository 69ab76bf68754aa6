#include "scene/tick_format.h"

#include <algorithm>
#include <cctype>

namespace gt::scene {
namespace {

constexpr int kMaxPrintfField = 60;  // width or precision: beyond this a label is nonsense

bool validConversion(char c) {
  return std::string_view("fFeEgGaA").find(c) != std::string_view::npos;
}

}  // namespace

std::optional<std::string> tickFormatProblem(std::string_view format) {
  if (format == "auto") return std::nullopt;
  const std::string quoted = "\"" + std::string(format) + "\"";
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
    if (width > kMaxPrintfField || precision > kMaxPrintfField)
      return quoted + ": width and precision must be at most " + std::to_string(kMaxPrintfField);
    if (i >= format.size() || !validConversion(format[i]))
      return quoted +
             " is not \"auto\" or a printf format with one conversion "
             "%[flags][width][.precision] of f, F, e, E, g, G, a or A (e.g. \"%.3g\"); "
             "'*', length modifiers and other conversions are not allowed";
    ++conversions;
  }
  if (conversions != 1)
    return quoted + " must hold exactly one conversion such as %.3g (found " +
           std::to_string(conversions) + ")";
  return std::nullopt;
}

}  // namespace gt::scene
