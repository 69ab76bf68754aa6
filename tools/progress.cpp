#include "tools/progress.h"

#include <unistd.h>

#include <cmath>
#include <string>

namespace gt::tools {
namespace {
// How often a non-terminal stream gets a line: often enough to show life, rare enough for logs.
constexpr std::chrono::seconds kPlainInterval{5};
// A terminal bar redraws at most this often, so redrawing never costs render time.
constexpr std::chrono::milliseconds kBarInterval{100};
constexpr int kBarWidth = 30;
}  // namespace

std::string formatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--";
  const auto total = static_cast<long>(std::lround(seconds));
  char buf[32];
  if (total >= 3600) {
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", total / 3600, (total / 60) % 60, total % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ld:%02ld", total / 60, total % 60);
  }
  return buf;
}

std::string formatRate(double raysPerSecond) {
  char buf[32];
  if (raysPerSecond >= 1e6) {
    std::snprintf(buf, sizeof buf, "%.2f Mrays/s", raysPerSecond / 1e6);
  } else {
    std::snprintf(buf, sizeof buf, "%.1f krays/s", raysPerSecond / 1e3);
  }
  return buf;
}

ProgressReporter::ProgressReporter(bool quiet, std::FILE* stream)
    : quiet_(quiet),
      terminal_(::isatty(::fileno(stream)) != 0),
      stream_(stream),
      start_(std::chrono::steady_clock::now()),
      lastPrint_(start_) {}

void ProgressReporter::update(const tracer::RenderProgress& p) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const bool last = p.tilesDone == p.tilesTotal;
  if (!last &&
      now - lastPrint_ <
          (terminal_ ? std::chrono::duration_cast<std::chrono::milliseconds>(kBarInterval)
                     : std::chrono::duration_cast<std::chrono::milliseconds>(kPlainInterval))) {
    return;
  }
  lastPrint_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double fraction =
      p.tilesTotal > 0 ? static_cast<double>(p.tilesDone) / static_cast<double>(p.tilesTotal) : 1.0;
  const double rate = elapsed > 0 ? static_cast<double>(p.rays) / elapsed : 0.0;
  const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : NAN;
  if (terminal_) {
    const int filled = static_cast<int>(fraction * kBarWidth);
    std::string bar(static_cast<std::size_t>(filled), '=');
    if (filled < kBarWidth) bar += '>';
    bar.resize(kBarWidth, ' ');
    std::fprintf(stream_, "\r[%s] %5.1f%%  %s  ETA %s ", bar.c_str(), 100.0 * fraction,
                 formatRate(rate).c_str(), formatDuration(eta).c_str());
  } else {
    std::fprintf(stream_, "render: %5.1f%% (%zu/%zu tiles), %s, ETA %s\n", 100.0 * fraction,
                 p.tilesDone, p.tilesTotal, formatRate(rate).c_str(), formatDuration(eta).c_str());
  }
  std::fflush(stream_);
}

void ProgressReporter::finish(const tracer::RenderStats& stats) {
  if (quiet_) return;
  if (terminal_) std::fputc('\n', stream_);
  std::fprintf(stream_, "render: done in %s, %s\n", formatDuration(stats.seconds).c_str(),
               formatRate(stats.seconds > 0 ? static_cast<double>(stats.rays) / stats.seconds : 0.0)
                   .c_str());
  std::fflush(stream_);
}

}  // namespace gt::tools
