#include "scene/file_series.h"

#include <array>
#include <cstdio>
#include <optional>
#include <system_error>
#include <vector>

#include "scene/field_reader.h"

namespace gt::scene {
namespace {

// A series longer than this is a pattern typo, not a simulation (a million timesteps).
constexpr std::int64_t kMaxSeriesLength = 1'000'000;
// "%-020d" and the like: longer is a typo, and the number must fit its buffer.
constexpr std::size_t kMaxConversionLength = 8;
constexpr std::size_t kFormattedNumberBytes = 64;

bool isFlag(char c) {
  return c == '-' || c == '+' || c == ' ' || c == '0' || c == '#';
}
bool isDigit(char c) {
  return c >= '0' && c <= '9';
}

// The number a file name in the series carries, if `name` is prefix + digits + suffix.
std::optional<std::int64_t> numberIn(const std::string& name, const std::string& prefix,
                                     const std::string& suffix) {
  if (name.size() <= prefix.size() + suffix.size()) return std::nullopt;
  if (name.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
  if (name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) return std::nullopt;
  const std::string digits =
      name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  if (digits.empty() || digits.size() > 18) return std::nullopt;
  for (const char c : digits)
    if (!isDigit(c)) return std::nullopt;
  return std::stoll(digits);
}

bool isRegularFile(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec);
}

}  // namespace

SeriesPattern SeriesPattern::parse(const std::string& pattern) {
  SeriesPattern out;
  std::string* part = &out.prefix;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    const char c = pattern[i];
    if (c != '%') {
      *part += c;
      continue;
    }
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      *part += '%';
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    while (j < pattern.size() && isFlag(pattern[j])) ++j;
    while (j < pattern.size() && isDigit(pattern[j])) ++j;
    const bool known =
        j < pattern.size() && (pattern[j] == 'd' || pattern[j] == 'i' || pattern[j] == 'u');
    if (!known || out.hasConversion || j - i > kMaxConversionLength)
      throw DataError(pattern + ": " +
                      (out.hasConversion ? "more than one % conversion"
                                         : "'" + pattern.substr(i, j - i + 1) +
                                               "' is not an integer conversion") +
                      "; allowed: one %d, %i or %u (flags and width allowed, as in %05d), and "
                      "%% for a literal percent sign");
    out.hasConversion = true;
    out.conversion = pattern.substr(i, j - i) + "lld";
    part = &out.suffix;
    i = j;
  }
  return out;
}

std::string SeriesPattern::format(std::int64_t number) const {
  if (!hasConversion) return prefix;
  std::array<char, kFormattedNumberBytes> buf{};
  std::snprintf(buf.data(), buf.size(), conversion.c_str(), static_cast<long long>(number));
  return prefix + buf.data() + suffix;
}

FileSeries::FileSeries(const FileSeriesSettings& settings)
    : settings_(settings), pattern_(SeriesPattern::parse(settings.pattern.string())) {
  const std::string pattern = settings.pattern.string();
  if (pattern.empty()) throw DataError("data file: no file given");
  if (!pattern_.hasConversion) {
    // The file's name is the pattern with "%%" read as "%".
    if (!isRegularFile(pattern_.prefix)) throw DataError(pattern + ": no such file");
    count_ = 1;
    return;
  }
  if (settings.stride == 0) throw DataError(pattern + ": stride 0; allowed: any non-zero integer");

  if (settings.count) {
    if (*settings.count < 1 || *settings.count > kMaxSeriesLength)
      throw DataError(pattern + ": count " + std::to_string(*settings.count) + "; allowed: 1 to " +
                      std::to_string(kMaxSeriesLength));
    count_ = static_cast<std::size_t>(*settings.count);
    // Numbers advance monotonically, so if the last one is an integer, all of them are.
    static_cast<void>(path(count_ - 1));
    for (std::size_t k = 0; k < count_; ++k)
      if (!isRegularFile(path(k)))
        throw DataError(pattern + ": timestep " + std::to_string(k) + " (" + path(k).string() +
                        ") is missing; the series has count = " + std::to_string(count_));
    return;
  }

  std::size_t n = 0;
  while (static_cast<std::int64_t>(n) < kMaxSeriesLength && isRegularFile(path(n))) ++n;
  if (n == 0) throw DataError(pattern + ": no file for timestep 0 (" + path(0).string() + ")");
  count_ = n;
  // A hole: a later member of the series exists past the first missing one. Only the file name
  // can be scanned for; a conversion in a folder name is trusted as it stands.
  const std::filesystem::path first = path(0);
  const std::filesystem::path dir = first.parent_path().empty() ? "." : first.parent_path();
  const std::string filePattern = settings.pattern.filename().string();
  if (filePattern.find('%') == std::string::npos) return;
  std::filesystem::path prefixPath(pattern_.prefix);
  const std::string namePrefix = prefixPath.filename().string();
  std::error_code ec;
  std::optional<std::int64_t> laterMember;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const auto number = numberIn(entry.path().filename().string(), namePrefix, pattern_.suffix);
    if (!number) continue;
    std::int64_t offset = 0;
    if (__builtin_sub_overflow(*number, settings.first, &offset)) continue;
    if (offset % settings.stride != 0) continue;
    const std::int64_t k = offset / settings.stride;
    if (k > static_cast<std::int64_t>(n) && (!laterMember || *number > *laterMember))
      laterMember = *number;
  }
  if (laterMember)
    throw DataError(pattern + ": timestep " + std::to_string(n) + " (" + path(n).string() +
                    ") is missing, but the series goes on to file number " +
                    std::to_string(*laterMember) +
                    "; fill the gap, or set count to read only the first " + std::to_string(n));
}

std::filesystem::path FileSeries::path(std::size_t timestep) const {
  // first and stride come straight from the scene file: a huge pair must be an error, not a
  // signed overflow.
  std::int64_t step = 0, number = 0;
  if (__builtin_mul_overflow(static_cast<std::int64_t>(timestep), settings_.stride, &step) ||
      __builtin_add_overflow(settings_.first, step, &number))
    throw DataError(settings_.pattern.string() + ": the file number of timestep " +
                    std::to_string(timestep) + " (first = " + std::to_string(settings_.first) +
                    ", stride = " + std::to_string(settings_.stride) +
                    ") overflows a 64-bit integer");
  return pattern_.format(number);
}

}  // namespace gt::scene
