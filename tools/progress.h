// Render progress on stderr: a live bar (percent, rays/s, ETA) on a terminal, a plain line
// every few seconds otherwise (logs, CI), nothing with --quiet.
#pragma once

#include <chrono>
#include <cstdio>

#include "tracer/renderer.h"

namespace gt::tools {

class ProgressReporter {
 public:
  ProgressReporter(bool quiet, std::FILE* stream);
  void update(const tracer::RenderProgress& progress);
  void finish(const tracer::RenderStats& stats);

 private:
  bool quiet_;
  bool terminal_;
  std::FILE* stream_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point lastPrint_;
};

std::string formatDuration(double seconds);
std::string formatRate(double raysPerSecond);

}  // namespace gt::tools
