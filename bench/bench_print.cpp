// bench_print: wall prints (tracer/render_job.h): what a gigapixel render streamed to a tiled file
// costs in memory and time, what its checkpoint adds, what the tile pipeline adds per tile over
// writing a whole film, and whether the TeraShake print fits its time target. Every figure comes
// with its peer measured in the same run; docs/performance.md records them ("Wall prints").
//
//   bench_print [--only PART[,PART...]] [--sizes N[,N...]] [--checkpoint on|off|both] [--reps R]
//               [--threads T] [--overhead-size N] [--overhead-tiles T[,T...]] [--dims NX,NY,NZ]
//               [--sample-tiles K] [--glyphtrace PATH] [--dir DIR] [--quick]
//
// | option           | default          | meaning                                              |
// |------------------|------------------|------------------------------------------------------|
// | --only           | rss,overhead     | parts to run: rss, overhead, terashake (or all)      |
// | --sizes          | 2048,8192        | rss: square image edges rendered by the child        |
// | --checkpoint     | both             | rss: with the checkpoint, without, or alternating    |
// | --reps           | 1 (overhead: 5)  | rounds of every measurement                          |
// | --threads        | all              | render threads (children and in-process)             |
// | --overhead-size  | 2048             | overhead: the square image whose tiles are fed       |
// | --overhead-tiles | 32,64            | overhead: tile edges                                 |
// | --dims           | 750,375,100      | terashake: the quake grid (TeraShake's size)         |
// | --sample-tiles   | 1000             | terashake: tiles rendered to extrapolate from (3 %)  |
// | --glyphtrace     | the build's      | the binary the rss part runs                         |
// | --dir            | $TMPDIR or /tmp  | where the images are written (a fresh folder in it)  |
// | --quick          |                  | CI size: 1024² + 2048² rss, 1024² overhead, a tiny   |
// |                  |                  | terashake (75 × 38 × 10 at 714 × 476)               |
//
// rss: `glyphtrace render SCENE -o DIR/print.tif -q --threads T` as a child, with and without
// --no-checkpoint in alternation; wait4()'s rusage gives the child's peak resident set
// (ru_maxrss) and CPU time, the wall clock its time. The children are forked by a small spawner
// process (see Spawner), so that no child's ru_maxrss counts the benchmark's own memory. The
// scene: the analytic quake on an 8 × 8 × 4 grid (256 glyphs), 1 sample per pixel with a box
// filter of radius 0.5, AO off, a tiled 16-bit TIFF of 64-pixel tiles: a print whose cost is the
// pipeline and the file, not shading. The memory estimate is tracer::estimateMemory for the same
// frame and layout (what renderToFile checks against the available memory); `glyphtrace
// --version` gives the binary's start-up RSS (its libraries), the floor under every render, and
// /bin/true the floor of the measurement itself (the spawner's memory).
//
// overhead: the cost the tile pipeline adds per tile beyond rendering. The pixels of one render
// of the rss scene (mostly background) are cut into TileBuffers before the clock starts; then,
// in alternation:
//   whole film   writeImage(ImageFilm): the in-memory path (one thread feeds the writer)
//   streamed     a TileQueue with renderToFile's window (tracer::layoutFor) handing the tiles to
//                T threads that pass them to an ImageWriter (encoding on the taker's thread,
//                compression and writes on the writer's), the window following onRetire
//   + checkpoint the same with Checkpoint::store of every encoded tile (writer.onEncoded), as
//                renderToFile does, the checkpoint created before and discarded after
// each timed from the writer's construction to finish() (the file renamed into place), in wall
// time and in the process's CPU time (every thread's, the writer's included).
//
// terashake: the target, a 34-megapixel print (7140 × 4760) of a 28M-glyph field
// (750 × 375 × 100, TeraShake's grid) at 64 AO rays per pixel in at most 5 minutes. The frame is
// prepared (prepareFrame) and the Embree scene built (FrameRenderer) in full, timed. Every data
// point gives a full-size glyph: glyphs.scale = "uniform", and a source pulse long enough that
// every point moves (everyPointMoves). The camera looks from the default direction but as close
// as the grid allows (fillingView). Then a seeded random sample of the 32-pixel tiles is rendered
// (Renderer::renderTile on T threads) and the render time extrapolated to every tile: the
// sample's wall time × tiles / sampled tiles, with a 95 % interval from the spread of the
// per-tile times, and the same from thread CPU time (what T unshared cores would take). The
// total is prepare + build + render.
//
// The run fails (exit 3) when a child render fails or writes a file of the wrong layout, when a
// child's peak RSS exceeds the memory estimate, when it grows from one size to the next by more
// than a quarter of the added image (the print held in memory), when a streamed
// file's pixels differ from the whole film's (renders of up to kWholeFilmCheckMaxPixels, and
// every overhead run), when a TeraShake data point gives no glyph, or when its sampled tiles
// differ between T threads and one; so --quick is a test as well as a timing.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <glm/vec3.hpp>

#include "scene/quake_source.h"
#include "scene/scene.h"
#include "scene/scene_defaults.h"
#include "scene/scene_parser.h"
#include "tracer/checkpoint.h"
#include "tracer/film.h"
#include "tracer/image_output.h"
#include "tracer/memory_estimate.h"
#include "tracer/pipeline.h"
#include "tracer/render_job.h"
#include "tracer/tile_queue.h"

#ifndef GT_GLYPHTRACE_BINARY
#define GT_GLYPHTRACE_BINARY "glyphtrace"
#endif

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using gt::tracer::TileBuffer;
using gt::tracer::TileRect;

constexpr double kKiB = 1024.0;
constexpr double kMiB = kKiB * kKiB;
constexpr double kMegapixel = 1e6;  // pixels
constexpr double kMillion = 1e6;    // rays, for Mrays/s
constexpr double kMicrosecondsPerSecond = 1e6;
constexpr double kMillisecondsPerSecond = 1e3;
constexpr double kSecondsPerMinute = 60.0;

// The rss and overhead scene: few glyphs (the analytic quake's grid) and no shading work.
constexpr int kFewGlyphsX = 8, kFewGlyphsY = 8, kFewGlyphsZ = 4;
constexpr int kPrintTileSize = 64;        // the tiled TIFF's tiles (a multiple of 16)
constexpr double kBoxFilterRadius = 0.5;  // one pixel wide: each sample stays in its pixel
// 16-bit RGB: what a tiled .tif holds per pixel, uncompressed.
constexpr std::size_t kPrintFileBytesPerPixel = 3 * sizeof(std::uint16_t);
// From one print size to a larger one, the peak RSS may grow by at most this fraction of the
// added image's bytes (file encoding, uncompressed). A render that held its image would grow by
// more than the whole of it; the measured growth is under 1 % of it (docs/performance.md).
constexpr double kMaxRssGrowthPerImageByte = 0.25;
// Streamed files are compared with a whole film only up to this size: the film holds 40 bytes
// (a PixelResult) per pixel, 160 MiB here.
constexpr std::size_t kWholeFilmCheckMaxPixels = std::size_t{2048} * 2048;

// The TeraShake target (the issue): a 34-megapixel print at 64 AO rays per pixel in 5 minutes.
constexpr int kTeraShakeDims[3] = {750, 375, 100};
constexpr int kTeraShakeWidth = 7140, kTeraShakeHeight = 4760;
constexpr int kTeraShakeAoSamples = 64;
constexpr int kTeraShakeTileSize = 32;
constexpr double kTeraShakeTargetSeconds = 300.0;
constexpr std::uint64_t kSampleSeed = 20261213;  // the tile sample: fixed, so runs compare
constexpr double kNormal95 = 1.96;               // two-sided 95 % quantile of the normal
// --quick: a grid and a print a tenth as large each way, rendered from a few tiles.
constexpr int kQuickTeraShakeDims[3] = {75, 38, 10};
constexpr int kQuickTeraShakeWidth = 714, kQuickTeraShakeHeight = 476;
constexpr int kQuickSampleTiles = 8;
// --quick rss: two sizes, so that the growth of the peak with the image is checked.
constexpr int kQuickSmallSize = 1024, kQuickLargeSize = 2048;
// 3 % of the print's 33,376 tiles: a 95 % interval of about ±4 % on the render time, for 8 s of
// rendering.
constexpr int kDefaultSampleTiles = 1000;
// The print's camera: from the default framing's direction (scene/scene_defaults.cpp,
// kDefaultViewFrom), with its margin, but fitted to the grid's box rather than to the box's
// bounding sphere.
const glm::dvec3 kViewFrom{-1.0, -2.0, 1.2};
constexpr double kFramingMargin = 1.08;
constexpr int kFitIterations = 100;  // bisection steps for the camera distance (to rounding)
// A child that does nothing: its peak RSS is what the spawner's own memory adds to every child's.
constexpr const char* kTrueBinary = "/bin/true";
// Tiles of the sample re-rendered on one thread to check the parallel ones.
constexpr std::size_t kDeterminismTiles = 2;

struct Options {
  bool rss = true, overhead = true, terashake = false;
  std::vector<int> sizes{2048, 8192};
  bool withCheckpoint = true, withoutCheckpoint = true;  // rss: which children to run
  int reps = 0;                                          // 0: each part's default
  int rssReps = 0;                                       // --reps, or 0
  int threads = 0;
  int overheadSize = 2048;
  std::vector<int> overheadTiles{32, 64};
  int dims[3] = {kTeraShakeDims[0], kTeraShakeDims[1], kTeraShakeDims[2]};
  int width = kTeraShakeWidth, height = kTeraShakeHeight;
  int sampleTiles = kDefaultSampleTiles;
  std::string glyphtrace = GT_GLYPHTRACE_BINARY;
  std::string dir;
  bool quick = false;
};

constexpr int kDefaultRssReps = 1;       // a gigapixel child takes minutes
constexpr int kDefaultOverheadReps = 5;  // a few seconds each
constexpr int kQuickReps = 2;            // two: enough to see a result change between runs

[[noreturn]] void usage(const char* message) {
  std::FILE* out = message != nullptr ? stderr : stdout;
  if (message != nullptr) std::fprintf(out, "bench_print: %s\n", message);
  std::fprintf(out,
               "usage: bench_print [options]\n"
               "  --only PART[,PART]  rss, overhead, terashake or all (default rss,overhead)\n"
               "  --sizes N[,N]       rss: square image edges (default 2048,8192)\n"
               "  --checkpoint on|off|both  rss: children with / without it (default both)\n"
               "  --reps R            rounds of every measurement (default rss 1, overhead 5)\n"
               "  --threads T         render threads (default: all)\n"
               "  --overhead-size N   overhead: square image edge (default 2048)\n"
               "  --overhead-tiles T[,T]  overhead: tile edges (default 32,64)\n"
               "  --dims NX,NY,NZ     terashake: quake grid (default 750,375,100)\n"
               "  --sample-tiles K    terashake: tiles rendered (default 1000)\n"
               "  --glyphtrace PATH   the binary the rss part runs (default %s)\n"
               "  --dir DIR           where to write (a fresh folder in it; default $TMPDIR)\n"
               "  --quick             CI size: rss 1024,2048, overhead 1024, a tiny terashake\n",
               GT_GLYPHTRACE_BINARY);
  std::exit(message != nullptr ? 2 : 0);
}

int positive(const std::string& flag, const std::string& value) {
  std::size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != value.size() || v <= 0) usage((flag + " needs positive integers").c_str());
  return v;
}

std::vector<std::string> splitCommas(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) parts.push_back(part);
  return parts;
}

std::vector<int> positives(const std::string& flag, const std::string& value) {
  std::vector<int> v;
  for (const std::string& p : splitCommas(value)) v.push_back(positive(flag, p));
  if (v.empty()) usage((flag + " needs a value").c_str());
  return v;
}

Options parseOptions(int argc, char** argv) {
  Options o;
  bool sizesGiven = false, overheadGiven = false, dimsGiven = false, samplesGiven = false,
       onlyGiven = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) usage(("missing value after " + a).c_str());
      return argv[++i];
    };
    if (a == "--only") {
      o.rss = o.overhead = o.terashake = false;
      onlyGiven = true;
      for (const std::string& p : splitCommas(next())) {
        if (p == "rss") {
          o.rss = true;
        } else if (p == "overhead") {
          o.overhead = true;
        } else if (p == "terashake") {
          o.terashake = true;
        } else if (p == "all") {
          o.rss = o.overhead = o.terashake = true;
        } else {
          usage(
              ("--only: unknown part '" + p + "'; allowed: rss, overhead, terashake, all").c_str());
        }
      }
    } else if (a == "--sizes") {
      o.sizes = positives(a, next());
      sizesGiven = true;
    } else if (a == "--checkpoint") {
      const std::string v = next();
      if (v != "on" && v != "off" && v != "both") usage("--checkpoint: on, off or both");
      o.withCheckpoint = v != "off";
      o.withoutCheckpoint = v != "on";
    } else if (a == "--reps" || a == "--repeats") {
      o.reps = o.rssReps = positive(a, next());
    } else if (a == "--threads") {
      o.threads = positive(a, next());
    } else if (a == "--overhead-size") {
      o.overheadSize = positive(a, next());
      overheadGiven = true;
    } else if (a == "--overhead-tiles") {
      o.overheadTiles = positives(a, next());
    } else if (a == "--dims") {
      const std::vector<int> d = positives(a, next());
      if (d.size() != 3) usage("--dims needs NX,NY,NZ");
      std::copy(d.begin(), d.end(), o.dims);
      dimsGiven = true;
    } else if (a == "--sample-tiles") {
      o.sampleTiles = positive(a, next());
      samplesGiven = true;
    } else if (a == "--glyphtrace") {
      o.glyphtrace = next();
    } else if (a == "--dir") {
      o.dir = next();
    } else if (a == "--quick") {
      o.quick = true;
    } else if (a == "-h" || a == "--help") {
      usage(nullptr);
    } else {
      usage(("unknown option " + a).c_str());
    }
  }
  if (o.quick) {
    if (!onlyGiven) o.terashake = true;
    if (!sizesGiven) o.sizes = {kQuickSmallSize, kQuickLargeSize};
    if (!overheadGiven) o.overheadSize = 1024;
    if (!dimsGiven)
      std::copy(std::begin(kQuickTeraShakeDims), std::end(kQuickTeraShakeDims), o.dims);
    o.width = kQuickTeraShakeWidth;
    o.height = kQuickTeraShakeHeight;
    if (!samplesGiven) o.sampleTiles = kQuickSampleTiles;
    if (o.reps == 0) o.reps = kQuickReps;
  }
  for (const int t : o.overheadTiles)
    if (t % gt::tracer::kTiffTileMultiple != 0)
      usage("--overhead-tiles: tiled TIFF tiles must be multiples of 16");
  if (o.threads <= 0)
    o.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return o;
}

// ---------------------------------------------------------------------------------------------
// Statistics, clocks, the machine

struct Stat {
  double best = 0.0, median = 0.0;
};

// Best = smallest; the median of an even count is the upper middle value.
Stat smallest(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v.front(), v[v.size() / 2]};
}

double since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double seconds(const timeval& t) {
  return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
}

std::string loadAverage() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

std::string cpuModel() {
  std::ifstream cpu("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpu, line)) {
    if (line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  }
  return "unknown CPU";
}

// This process's peak resident set so far.
double selfPeakRssMiB() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) * kKiB / kMiB;
}

double mib(std::size_t bytes) {
  return static_cast<double>(bytes) / kMiB;
}

// ---------------------------------------------------------------------------------------------
// Children

struct ChildRun {
  bool ok = false;
  double wall = 0.0;  // spawn to reaped
  double cpu = 0.0;   // user + system
  long peakRssKiB = 0;
  std::string failure;  // exit status and the end of stderr, when not ok
};

std::string tailOf(const fs::path& file) {
  constexpr std::size_t kTailBytes = 2000;  // enough for glyphtrace's error lines
  std::ifstream in(file, std::ios::binary);
  const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return all.size() > kTailBytes ? all.substr(all.size() - kTailBytes) : all;
}

// The children are started by a spawner: a process forked at the start of main, while this one
// is small, that forks and execs each child and reports wait4()'s rusage. Linux records the
// pre-exec memory's high-water mark in the child's ru_maxrss: all of it for posix_spawn (which
// shares the parent's memory until exec), the anonymous pages present at fork() otherwise. A child
// started from this process after it has rendered a film would report the film as its own.
class Spawner {
 public:
  // Everything the spawner reads and writes lives in fixed buffers: it may have been forked
  // while another thread held malloc's lock.
  static constexpr std::size_t kRequestBytes = 64 * 1024;
  static constexpr std::size_t kMaxArgs = 64;

  Spawner() {
    int request[2], reply[2];
    if (pipe(request) != 0 || pipe(reply) != 0)
      throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    std::fflush(nullptr);  // nothing buffered may be written twice
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid_ == 0) {
      close(request[1]);
      close(reply[0]);
      serve(request[0], reply[1]);
    }
    close(request[0]);
    close(reply[1]);
    toSpawner_ = request[1];
    fromSpawner_ = reply[0];
  }
  ~Spawner() {
    close(toSpawner_);  // end of requests: the spawner exits
    close(fromSpawner_);
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  Spawner(const Spawner&) = delete;
  Spawner& operator=(const Spawner&) = delete;

  // Runs `args` (args[0] the binary) with stdout discarded and stderr in `errLog`. glyphtrace
  // starts no processes of its own, so ru_maxrss is the child's own peak (or the spawner's
  // anonymous memory, if larger: /bin/true's figure says how much that is).
  ChildRun run(const std::vector<std::string>& args, const fs::path& errLog) const {
    std::string request = errLog.string() + '\0';
    for (const std::string& a : args) request += a + '\0';
    if (request.size() > kRequestBytes || args.size() + 1 > kMaxArgs)
      throw std::runtime_error("spawner: command line too long");
    const auto size = static_cast<std::uint32_t>(request.size());
    Reply reply{};
    if (!writeAll(toSpawner_, &size, sizeof size) ||
        !writeAll(toSpawner_, request.data(), request.size()) ||
        !readAll(fromSpawner_, &reply, sizeof reply))
      throw std::runtime_error("spawner: lost");
    if (reply.spawnErrno != 0)
      throw std::runtime_error("cannot start " + args[0] + ": " + std::strerror(reply.spawnErrno));
    ChildRun r;
    r.wall = reply.wall;
    r.cpu = reply.cpu;
    r.peakRssKiB = reply.maxRssKiB;
    const int status = reply.status;
    r.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!r.ok) {
      r.failure = (WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                     : "killed by signal " + std::to_string(WTERMSIG(status))) +
                  ": " + tailOf(errLog);
    }
    return r;
  }

 private:
  struct Reply {
    int status;
    int spawnErrno;  // the exec's errno, 0 when it started
    long maxRssKiB;
    double wall, cpu;
  };

  static bool writeAll(int fd, const void* data, std::size_t n) {
    const auto* p = static_cast<const char*>(data);
    while (n > 0) {
      const ssize_t w = write(fd, p, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) return false;
      p += w;
      n -= static_cast<std::size_t>(w);
    }
    return true;
  }
  static bool readAll(int fd, void* data, std::size_t n) {
    auto* p = static_cast<char*>(data);
    while (n > 0) {
      const ssize_t r = read(fd, p, n);
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) return false;
      p += r;
      n -= static_cast<std::size_t>(r);
    }
    return true;
  }

  [[noreturn]] static void serve(int in, int out) {
    static char request[kRequestBytes + 1];
    static char* argv[kMaxArgs + 1];
    std::uint32_t size = 0;
    while (readAll(in, &size, sizeof size) && size <= kRequestBytes && readAll(in, request, size)) {
      request[size] = '\0';
      const char* errLog = request;
      std::size_t argc = 0;
      for (char* p = request + std::strlen(request) + 1; p < request + size && argc < kMaxArgs;
           p += std::strlen(p) + 1)
        argv[argc++] = p;
      argv[argc] = nullptr;
      int status[2];  // the exec's errno, through a close-on-exec pipe
      Reply reply{};
      if (pipe2(status, O_CLOEXEC) != 0) _exit(1);
      timespec t0{}, t1{};
      clock_gettime(CLOCK_MONOTONIC, &t0);
      const pid_t pid = fork();
      if (pid == 0) {
        // The child keeps only stdin, stdout (discarded), stderr (the log) and the errno pipe.
        close(status[0]);
        close(in);
        close(out);
        const int devNull = open("/dev/null", O_WRONLY | O_CLOEXEC);
        const int err = open(errLog, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        if (devNull >= 0) dup2(devNull, STDOUT_FILENO);
        if (err >= 0) dup2(err, STDERR_FILENO);
        execv(argv[0], argv);
        const int e = errno;
        writeAll(status[1], &e, sizeof e);
        _exit(127);
      }
      if (pid < 0) reply.spawnErrno = errno;
      close(status[1]);
      // EOF (the exec closed the pipe) leaves spawnErrno 0; a failed exec sends its errno.
      if (pid > 0) readAll(status[0], &reply.spawnErrno, sizeof reply.spawnErrno);
      close(status[0]);
      rusage ru{};
      if (pid > 0) {
        while (wait4(pid, &reply.status, 0, &ru) < 0 && errno == EINTR) {
        }
      }
      clock_gettime(CLOCK_MONOTONIC, &t1);
      reply.wall = static_cast<double>(t1.tv_sec - t0.tv_sec) +
                   1e-9 * static_cast<double>(t1.tv_nsec - t0.tv_nsec);
      reply.cpu = seconds(ru.ru_utime) + seconds(ru.ru_stime);
      reply.maxRssKiB = ru.ru_maxrss;
      if (!writeAll(out, &reply, sizeof reply)) break;
    }
    _exit(0);
  }

  pid_t pid_ = -1;
  int toSpawner_ = -1, fromSpawner_ = -1;
};

// ---------------------------------------------------------------------------------------------
// Scenes and images

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

// The print scene: the analytic quake on a few points, one box-filtered sample per pixel, no AO,
// a tiled 16-bit TIFF.
std::string printScene(int width, int height, int tileSize) {
  std::ostringstream s;
  s << "format = 1\n[data]\ndims = [" << kFewGlyphsX << ", " << kFewGlyphsY << ", " << kFewGlyphsZ
    << "]\n[output]\nfile = \"print.tif\"\nwidth = " << width << "\nheight = " << height
    << "\nsamples = 1\ntiled = true\ntile_size = " << tileSize
    << "\nfilter = \"box\"\nfilter_radius = " << kBoxFilterRadius
    << "\n[lighting.ao]\nsamples = 0\n";
  return s.str();
}

// The scene file as `glyphtrace render SCENE -o OUT` resolves it.
gt::frame::PreparedFrame frameFor(const fs::path& sceneFile, const fs::path& output) {
  gt::scene::Scene scene = gt::scene::loadScene(sceneFile);
  scene.output.file = fs::absolute(output);
  return gt::frame::prepareFrame(scene);
}

struct FileImage {
  int width = 0, height = 0, channels = 0;
  std::vector<unsigned char> pixels;  // native type
};

// Every pixel of `path` in the file's own type (no conversion, so equal means equal bits).
std::optional<FileImage> readImage(const fs::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) return std::nullopt;
  const OIIO::ImageSpec& spec = in->spec();
  FileImage img;
  img.width = spec.width;
  img.height = spec.height;
  img.channels = spec.nchannels;
  img.pixels.resize(spec.image_bytes(true));
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UNKNOWN, img.pixels.data()))
    return std::nullopt;
  return img;
}

std::string readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// nullopt when the two files' pixels are equal, else where they first differ.
std::optional<std::string> comparePixels(const fs::path& got, const fs::path& want) {
  const std::optional<FileImage> a = readImage(got), b = readImage(want);
  if (!a || !b) return "cannot read " + (a ? want : got).string();
  if (a->width != b->width || a->height != b->height || a->channels != b->channels)
    return got.string() + " and " + want.string() + " differ in size";
  if (a->pixels != b->pixels) {
    const auto m = std::mismatch(a->pixels.begin(), a->pixels.end(), b->pixels.begin());
    return got.string() + ": pixels differ from " + want.string() + " from byte " +
           std::to_string(m.first - a->pixels.begin());
  }
  return std::nullopt;
}

std::vector<TileBuffer> tilesOf(const gt::tracer::ImageFilm& film, int tileSize) {
  std::vector<TileBuffer> tiles;
  for (const TileRect& r : gt::tracer::makeTiles(film.width(), film.height(), tileSize)) {
    TileBuffer t{r, {}};
    t.pixels.reserve(static_cast<std::size_t>(r.area()));
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x) t.pixels.push_back(film.at(x, y));
    tiles.push_back(std::move(t));
  }
  return tiles;
}

// ---------------------------------------------------------------------------------------------
// rss: peak memory and time of the child render, with and without the checkpoint

struct Problems {
  std::vector<std::string> list;
  void add(const std::string& p) { list.push_back(p); }
};

void rssPart(const Options& o, const Spawner& spawner, const fs::path& dir, Problems& problems) {
  const int reps = o.rssReps > 0 ? o.rssReps : kDefaultRssReps;
  const fs::path errLog = dir / "child.err";
  const ChildRun floor = spawner.run({kTrueBinary}, errLog);
  const ChildRun startup = spawner.run({o.glyphtrace, "--version"}, errLog);
  if (!startup.ok || !floor.ok) {
    problems.add("glyphtrace --version / true: " + startup.failure + floor.failure);
    return;
  }
  const double startupMiB = static_cast<double>(startup.peakRssKiB) * kKiB / kMiB;
  std::printf(
      "\n== rss: glyphtrace render as a child, %d threads, tiled 16-bit TIFF of %d-pixel tiles,\n"
      "   %d glyphs, 1 box-filtered sample per pixel, AO off; %d round(s) alternating checkpoint\n"
      "   on / off; start-up RSS of the binary (glyphtrace --version): %.1f MiB; the "
      "measurement's\n"
      "   floor (%s, forked by the same spawner): %.1f MiB\n\n",
      o.threads, kPrintTileSize, kFewGlyphsX * kFewGlyphsY * kFewGlyphsZ, reps, startupMiB,
      kTrueBinary, static_cast<double>(floor.peakRssKiB) * kKiB / kMiB);
  std::printf(
      "| image | megapixels | checkpoint | wall s (best / median) | CPU / wall | peak RSS MiB | "
      "RSS - start-up MiB | estimate MiB | RSS / estimate | file MiB | image uncompressed MiB "
      "|\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  std::fflush(stdout);

  struct Row {
    std::vector<double> wall;
    double cpuShare = 0.0;
    long peakKiB = 0;
    std::uintmax_t fileBytes = 0;
    std::size_t estimate = 0;
    std::string describe;
  };
  std::vector<std::pair<int, std::array<double, 2>>> ratios;  // size, best / median
  struct Peak {
    std::size_t imageBytes = 0;
    long peakKiB = 0;
  };
  Peak previous[2];  // per checkpoint mode, the last size's
  std::vector<int> sizes = o.sizes;
  std::sort(sizes.begin(), sizes.end());
  for (const int size : sizes) {
    const fs::path sceneFile = dir / "print.toml";
    const fs::path out = dir / "print.tif";
    writeText(sceneFile, printScene(size, size, kPrintTileSize));
    const std::size_t pixels = static_cast<std::size_t>(size) * size;
    const std::size_t imageBytes = pixels * kPrintFileBytesPerPixel;
    Row rows[2];  // [0]: checkpoint on, [1]: off
    {
      const gt::frame::PreparedFrame frame = frameFor(sceneFile, out);
      gt::tracer::RenderControl control;
      control.threads = o.threads;
      for (int c = 0; c < 2; ++c) {
        gt::tracer::FileRenderOptions fo;
        fo.checkpoint = c == 0;
        const gt::tracer::MemoryEstimate e =
            gt::tracer::estimateMemory(frame, gt::tracer::layoutFor(frame, control, fo, out));
        rows[c].estimate = e.total();
        rows[c].describe = e.describe();
      }
    }
    const bool runs[2] = {o.withCheckpoint, o.withoutCheckpoint};
    bool failed = false, compared = false;
    for (int r = 0; r < reps && !failed; ++r) {
      for (int c = 0; c < 2 && !failed; ++c) {
        if (!runs[c]) continue;
        std::vector<std::string> args = {
            o.glyphtrace, "render", sceneFile.string(), "-o",
            out.string(), "-q",     "--threads",        std::to_string(o.threads)};
        if (c == 1) args.push_back("--no-checkpoint");
        const ChildRun run = spawner.run(args, errLog);
        const std::string what =
            std::to_string(size) + "² " + (c == 0 ? "with" : "without") + " checkpoint";
        if (!run.ok) {
          problems.add(what + ": " + run.failure);
          failed = true;
          break;
        }
        Row& row = rows[c];
        row.wall.push_back(run.wall);
        row.cpuShare = std::max(row.cpuShare, run.cpu / run.wall);
        row.peakKiB = std::max(row.peakKiB, run.peakRssKiB);
        row.fileBytes = fs::file_size(out);
        const double peakMiB = static_cast<double>(run.peakRssKiB) * kKiB / kMiB;
        if (peakMiB > mib(row.estimate))
          problems.add(what + ": peak RSS " + std::to_string(peakMiB) +
                       " MiB above the memory estimate " + row.describe);
        if (r == 0) {
          auto in = OIIO::ImageInput::open(out.string());
          if (!in || in->spec().width != size || in->spec().height != size ||
              in->spec().tile_width != kPrintTileSize)
            problems.add(what + ": " + out.string() + " is not a " + std::to_string(size) + "² " +
                         "TIFF of " + std::to_string(kPrintTileSize) + "-pixel tiles");
        }
        if (!compared && pixels <= kWholeFilmCheckMaxPixels) {
          compared = true;
          // The same frame rendered into memory and written whole: the same pixels.
          const fs::path whole = dir / "whole.tif";
          const gt::frame::PreparedFrame frame = frameFor(sceneFile, out);
          gt::tracer::RenderControl control;
          control.threads = o.threads;
          const gt::tracer::RenderResult film = gt::tracer::renderFrame(frame, control);
          gt::tracer::writeImage(whole, *film.film,
                                 gt::tracer::outputOptionsFor(frame.resolved, kPrintTileSize),
                                 gt::tracer::metadataFor(frame));
          const std::optional<std::string> diff = comparePixels(out, whole);
          if (diff) problems.add(what + ": " + *diff);
          std::printf("  (%d²: the streamed file's pixels %s the whole film's; bytes %s)\n", size,
                      diff ? "DIFFER from" : "equal",
                      readBytes(out) == readBytes(whole) ? "identical" : "differ");
          fs::remove(whole);
        }
        fs::remove(out);
      }
    }
    if (failed) continue;
    for (int c = 0; c < 2; ++c) {
      if (!runs[c]) continue;
      const Row& row = rows[c];
      // The render must not hold the print: from one size to the next, the peak grows by less
      // than a fraction of the added image.
      Peak& before = previous[c];
      if (before.imageBytes > 0 && imageBytes > before.imageBytes &&
          static_cast<double>(row.peakKiB - before.peakKiB) * kKiB >
              kMaxRssGrowthPerImageByte * static_cast<double>(imageBytes - before.imageBytes))
        problems.add(std::to_string(size) + "² " + (c == 0 ? "with" : "without") +
                     " checkpoint: peak RSS grew by " +
                     std::to_string(static_cast<double>(row.peakKiB - before.peakKiB) / kKiB) +
                     " MiB for " + std::to_string(mib(imageBytes - before.imageBytes)) +
                     " MiB more image: the render holds the image");
      before = {imageBytes, row.peakKiB};
      const Stat w = smallest(row.wall);
      const double peakMiB = static_cast<double>(row.peakKiB) * kKiB / kMiB;
      std::printf(
          "| %d² | %.0f | %s | %.2f / %.2f | %.2f | %.1f | %.1f | %.1f | %.2f | %.2f | %.1f |\n",
          size, static_cast<double>(pixels) / kMegapixel, c == 0 ? "on" : "off", w.best, w.median,
          row.cpuShare, peakMiB, peakMiB - startupMiB, mib(row.estimate),
          peakMiB / mib(row.estimate), static_cast<double>(row.fileBytes) / kMiB, mib(imageBytes));
    }
    std::printf("  estimate, checkpoint %s: %s\n", runs[0] ? "on" : "off",
                rows[runs[0] ? 0 : 1].describe.c_str());
    std::fflush(stdout);
    if (!runs[0] || !runs[1]) continue;
    std::vector<double> perRound;
    for (std::size_t r = 0; r < rows[0].wall.size(); ++r)
      perRound.push_back(rows[0].wall[r] / rows[1].wall[r]);
    const Stat ratio = smallest(perRound);
    ratios.push_back(
        {size, {smallest(rows[0].wall).best / smallest(rows[1].wall).best, ratio.median}});
  }
  if (ratios.empty()) return;
  std::printf("\ncheckpoint cost: wall with / without (best vs best / median of the rounds)\n");
  for (const auto& [size, r] : ratios) std::printf("  %6d²: %.3f / %.3f\n", size, r[0], r[1]);
}

// ---------------------------------------------------------------------------------------------
// overhead: the tile pipeline per tile, against writing a whole film

struct StreamResult {
  double seconds = 0.0;
  double cpu = 0.0;  // the process's, every thread's
  std::size_t peakBuffered = 0;
};

// Pre-made tiles through renderToFile's plumbing (no rendering): queue, T takers, writer,
// optionally the checkpoint.
StreamResult streamTiles(const fs::path& path, int width, int height, int tileSize,
                         const gt::tracer::OutputOptions& options,
                         const gt::tracer::ImageMetadata& metadata,
                         const std::vector<TileBuffer>& tiles, std::size_t window, int threads,
                         const gt::tracer::CheckpointIdentity* checkpointIdentity) {
  const double cpu0 = processCpuSeconds();
  const auto start = Clock::now();
  std::unique_ptr<gt::tracer::Checkpoint> checkpoint;
  if (checkpointIdentity != nullptr)
    checkpoint =
        gt::tracer::Checkpoint::create(gt::tracer::Checkpoint::pathFor(path), *checkpointIdentity);
  gt::tracer::ImageWriter writer(path, width, height, tileSize, options, metadata);
  gt::tracer::TileQueue queue(tiles.size(), window);
  writer.onRetire([&queue](std::size_t firstNeeded) { queue.retireBelow(firstNeeded); });
  if (checkpoint)
    writer.onEncoded([&checkpoint](const TileRect& r, const std::vector<unsigned char>& bytes) {
      checkpoint->store(r, bytes);
    });
  std::mutex failureMutex;
  std::string failure;
  const auto take = [&] {
    try {
      while (const std::optional<std::size_t> t = queue.next()) writer.consume(tiles[*t]);
    } catch (const std::exception& e) {
      std::lock_guard lock(failureMutex);
      failure = e.what();
      queue.close();
    }
  };
  std::vector<std::thread> takers;
  for (int i = 1; i < threads; ++i) takers.emplace_back(take);
  take();
  for (std::thread& t : takers) t.join();
  if (!failure.empty()) throw std::runtime_error(failure);
  writer.finish();
  if (checkpoint) checkpoint->discard();
  const double wall = since(start);
  return {wall, processCpuSeconds() - cpu0, writer.peakBufferedBytes()};
}

void overheadPart(const Options& o, const fs::path& dir, Problems& problems) {
  const int reps = o.reps > 0 ? o.reps : kDefaultOverheadReps;
  const int size = o.overheadSize;
  const fs::path sceneFile = dir / "overhead.toml";
  const fs::path out = dir / "streamed.tif";
  const fs::path whole = dir / "whole.tif";
  writeText(sceneFile, printScene(size, size, o.overheadTiles.front()));
  const gt::frame::PreparedFrame frame = frameFor(sceneFile, out);
  gt::tracer::RenderControl control;
  control.threads = o.threads;
  const gt::tracer::RenderResult rendered = gt::tracer::renderFrame(frame, control);
  const gt::tracer::ImageFilm& film = *rendered.film;
  const gt::tracer::ImageMetadata metadata = gt::tracer::metadataFor(frame);
  const double megapixels = static_cast<double>(size) * size / kMegapixel;

  std::printf(
      "\n== overhead: %d² (%.1f MP) of pre-rendered pixels (the rss scene: mostly background),\n"
      "   tiled 16-bit TIFF; whole film = writeImage(ImageFilm) on one thread; streamed = a\n"
      "   TileQueue with renderToFile's window feeding %d threads into an ImageWriter;\n"
      "   + checkpoint = the same with Checkpoint::store of every tile; %d rounds, alternating\n\n",
      size, megapixels, o.threads, reps);
  std::printf(
      "Wall: best / median; CPU: the process's (all threads), best; ratios: best vs best / median "
      "of the\nper-round ratios (CPU: best vs best); added: (path - whole film) / tiles, best vs "
      "best\n\n");
  std::printf(
      "| tile | tiles | window | path | wall s | wall µs / tile | wall ms / MP | CPU µs / tile | "
      "wall vs whole film | CPU vs whole film | added wall µs / tile | added CPU µs / tile | peak "
      "buffered KiB |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (const int tileSize : o.overheadTiles) {
    const std::vector<TileBuffer> tiles = tilesOf(film, tileSize);
    gt::tracer::RenderControl tiled = control;
    tiled.tileSize = tileSize;
    const std::size_t window =
        gt::tracer::layoutFor(frame, tiled, gt::tracer::FileRenderOptions{}, out).windowTiles;
    const gt::tracer::OutputOptions options =
        gt::tracer::outputOptionsFor(frame.resolved, tileSize);
    const gt::tracer::CheckpointIdentity identity =
        gt::tracer::checkpointIdentityFor(frame, metadata, tileSize, "bench_print");
    constexpr int kPaths = 3;  // whole film, streamed, streamed + checkpoint
    std::vector<double> times[kPaths], cpu[kPaths];
    std::size_t peak[kPaths] = {0, 0, 0};
    for (int r = 0; r < reps; ++r) {
      const double cpu0 = processCpuSeconds();
      const auto t0 = Clock::now();
      gt::tracer::writeImage(whole, film, options, metadata);
      times[0].push_back(since(t0));
      cpu[0].push_back(processCpuSeconds() - cpu0);
      for (int p = 1; p < kPaths; ++p) {
        const StreamResult s = streamTiles(out, size, size, tileSize, options, metadata, tiles,
                                           window, o.threads, p == 2 ? &identity : nullptr);
        times[p].push_back(s.seconds);
        cpu[p].push_back(s.cpu);
        peak[p] = std::max(peak[p], s.peakBuffered);
        if (r == 0) {
          if (const auto diff = comparePixels(out, whole))
            problems.add("overhead, tile " + std::to_string(tileSize) + ": " + *diff);
        }
      }
    }
    const char* names[kPaths] = {"whole film", "streamed", "+ checkpoint"};
    const Stat base = smallest(times[0]);
    const double baseCpu = smallest(cpu[0]).best;
    const double n = static_cast<double>(tiles.size());
    for (int p = 0; p < kPaths; ++p) {
      const Stat s = smallest(times[p]);
      const double c = smallest(cpu[p]).best;
      std::vector<double> perRound;
      for (int r = 0; r < reps; ++r) perRound.push_back(times[p][r] / times[0][r]);
      const Stat ratio = smallest(perRound);
      char vs[32] = "1", vsCpu[32] = "1", added[32] = "", addedCpu[32] = "", peakText[32] = "";
      if (p > 0) {
        std::snprintf(vs, sizeof vs, "%.2f / %.2f", s.best / base.best, ratio.median);
        std::snprintf(vsCpu, sizeof vsCpu, "%.2f", c / baseCpu);
        std::snprintf(added, sizeof added, "%+.1f",
                      kMicrosecondsPerSecond * (s.best - base.best) / n);
        std::snprintf(addedCpu, sizeof addedCpu, "%+.1f",
                      kMicrosecondsPerSecond * (c - baseCpu) / n);
        std::snprintf(peakText, sizeof peakText, "%.0f", static_cast<double>(peak[p]) / kKiB);
      }
      std::printf(
          "| %d | %zu | %zu | %s | %.3f / %.3f | %.1f | %.1f | %.1f | %s | %s | %s | %s | %s |\n",
          tileSize, tiles.size(), window, names[p], s.best, s.median,
          kMicrosecondsPerSecond * s.best / n, kMillisecondsPerSecond * s.best / megapixels,
          kMicrosecondsPerSecond * c / n, vs, vsCpu, added, addedCpu, peakText);
    }
    std::printf("  (tile %d: the streamed file's bytes %s the whole film's)\n", tileSize,
                readBytes(out) == readBytes(whole) ? "are identical to" : "differ from");
    std::fflush(stdout);
  }
  fs::remove(out);
  fs::remove(whole);
}

// ---------------------------------------------------------------------------------------------
// terashake: prepare and build in full, render a sample of tiles, extrapolate

struct SampledTile {
  std::size_t index = 0;
  double wall = 0.0, cpu = 0.0;
  std::uint64_t rays = 0;
  TileBuffer pixels;  // the first kDeterminismTiles only
};

bool samePixels(const TileBuffer& a, const TileBuffer& b) {
  if (a.pixels.size() != b.pixels.size()) return false;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const gt::tracer::PixelResult &p = a.pixels[i], &q = b.pixels[i];
    if (p.rgba != q.rgba || p.ao != q.ao) return false;
  }
  return true;
}

struct View {
  glm::dvec3 position{0.0}, lookAt{0.0};
};

// The grid's corners, glyph radius included (as the default framing takes them).
std::pair<glm::dvec3, glm::dvec3> gridBox(const int dims[3]) {
  const gt::scene::QuakeSettings quake;
  const glm::dvec3 spacing = quake.spacing;
  const double radius =
      gt::scene::kDefaultSizePerSpacing * std::min({spacing.x, spacing.y, spacing.z});
  return {quake.origin - radius,
          quake.origin + glm::dvec3(dims[0] - 1, dims[1] - 1, dims[2] - 1) * spacing + radius};
}

struct Pulse {
  double duration = 0.0, time = 0.0;
};

// A source pulse and an instant at which every grid point moves: the quake's default pulse
// (0.05 s) has crossed 2 km of a 75 km grid at the default time and leaves every other point at
// rest (a zero vector, no glyph), unlike a TeraShake frame. A Gaussian moment rate a quarter of the
// S wave's travel time to the farthest corner wide, seen when the P pulse's centre is halfway
// there: every point is within a few half-widths of a wave (no underflow to zero).
Pulse everyPointMoves(const int dims[3]) {
  const gt::scene::QuakeSettings quake;
  const auto [lower, upper] = gridBox(dims);
  const double farthest = 0.5 * glm::length(upper - lower);  // the source is at the centre
  constexpr double kPulsesPerSTravel = 4.0;
  Pulse p;
  p.duration = farthest / quake.vs / kPulsesPerSTravel;
  const gt::scene::SourceTimeFunction1D stf(gt::scene::SourceTimeFunction::Gaussian, p.duration);
  p.time = stf.onset() + 0.5 * farthest / quake.vp;
  return p;
}

// The camera of the print: as close as lets every corner of the grid (glyph radius included) into
// the frame. The default framing fits the box's bounding sphere instead, in which a flat box like
// TeraShake's (7.5 : 3.75 : 1) fills under half of the picture; a print shows the field.
View fillingView(const int dims[3], double aspect) {
  const gt::scene::CameraSettings camera;
  const auto [lower, upper] = gridBox(dims);
  View v;
  v.lookAt = 0.5 * (lower + upper);
  const glm::dvec3 back = glm::normalize(kViewFrom);
  const glm::dvec3 forward = -back;
  const glm::dvec3 right = glm::normalize(glm::cross(forward, camera.up));
  const glm::dvec3 up = glm::cross(right, forward);
  const double tanV = std::tan(0.5 * glm::radians(camera.fov));
  const double tanH = tanV * aspect;
  const auto fits = [&](double distance) {
    const glm::dvec3 eye = v.lookAt + back * distance;
    for (int c = 0; c < 8; ++c) {
      const glm::dvec3 corner((c & 1) ? upper.x : lower.x, (c & 2) ? upper.y : lower.y,
                              (c & 4) ? upper.z : lower.z);
      const glm::dvec3 d = corner - eye;
      const double depth = glm::dot(d, forward);
      if (depth <= 0.0) return false;
      if (kFramingMargin * std::abs(glm::dot(d, right)) > tanH * depth) return false;
      if (kFramingMargin * std::abs(glm::dot(d, up)) > tanV * depth) return false;
    }
    return true;
  };
  double near = 0.0, far = glm::length(upper - lower);
  while (!fits(far)) far *= 2.0;
  for (int i = 0; i < kFitIterations; ++i) {
    const double mid = 0.5 * (near + far);
    (fits(mid) ? far : near) = mid;
  }
  v.position = v.lookAt + back * far;
  return v;
}

void terashakePart(const Options& o, const fs::path& dir, Problems& problems) {
  const std::size_t points = static_cast<std::size_t>(o.dims[0]) * o.dims[1] * o.dims[2];
  const View view = fillingView(o.dims, static_cast<double>(o.width) / o.height);
  const Pulse pulse = everyPointMoves(o.dims);
  std::ostringstream text;
  text.precision(17);
  text << "format = 1\n[camera]\nposition = [" << view.position.x << ", " << view.position.y << ", "
       << view.position.z << "]\nlook_at = [" << view.lookAt.x << ", " << view.lookAt.y << ", "
       << view.lookAt.z << "]\n[data]\ndims = [" << o.dims[0] << ", " << o.dims[1] << ", "
       << o.dims[2] << "]\nduration = " << pulse.duration << "\ntime = " << pulse.time
       << "\n[output]\nwidth = " << o.width << "\nheight = " << o.height
       << "\nsamples = 1\ntile_size = " << kTeraShakeTileSize
       << "\n[glyphs]\nscale = \"uniform\"\n[lighting.ao]\nsamples = " << kTeraShakeAoSamples
       << "\n";
  std::printf(
      "\n== terashake: %d x %d x %d quake grid (%zu points), %d x %d print (%.1f MP), 1 camera\n"
      "   sample and %d AO rays per pixel, %d-pixel tiles, %d threads; every point a full-size\n"
      "   glyph (scale = \"uniform\"), the source pulse long enough that every point moves (no\n"
      "   zero vector); the camera from the default direction, as close as lets the whole grid\n"
      "   into the frame\n\n",
      o.dims[0], o.dims[1], o.dims[2], points, o.width, o.height,
      static_cast<double>(o.width) * o.height / kMegapixel, kTeraShakeAoSamples, kTeraShakeTileSize,
      o.threads);
  std::printf("the scene:\n%s\n", text.str().c_str());
  std::fflush(stdout);
  const gt::scene::Scene scene =
      gt::scene::parseScene(text.str(), (dir / "terashake.toml").string());
  const auto prepStart = Clock::now();
  const gt::frame::PreparedFrame frame = gt::frame::prepareFrame(scene);
  const double prepSeconds = since(prepStart);
  const std::size_t glyphs = frame.glyphs.count();
  std::printf(
      "prepareFrame: %.2f s, %zu glyphs from %zu data points (hidden zero %zu, culled %zu,"
      " non-finite %zu); peak RSS so far %.0f MiB\n",
      prepSeconds, glyphs, frame.stats.count, frame.report.hiddenZero, frame.report.culledSmall,
      frame.report.skippedNonFinite, selfPeakRssMiB());
  std::fflush(stdout);
  if (glyphs != points)
    problems.add("terashake: " + std::to_string(glyphs) + " glyphs from " + std::to_string(points) +
                 " points: not every point gives a glyph");

  gt::tracer::RenderControl control;
  control.threads = o.threads;
  control.aovs = false;  // a TIFF print keeps no depth, normal or id
  const auto buildStart = Clock::now();
  const gt::tracer::FrameRenderer parts(frame, control);
  const double buildSeconds = since(buildStart);
  const gt::tracer::Renderer& renderer = parts.renderer();
  const std::vector<TileRect> rects = renderer.tiles();
  gt::tracer::FileRenderOptions fo;
  const gt::tracer::MemoryEstimate estimate = gt::tracer::estimateMemory(
      frame, gt::tracer::layoutFor(frame, control, fo, dir / "terashake.tif"));
  std::printf(
      "FrameRenderer (Embree BVH %.2f s): %.2f s; peak RSS so far %.0f MiB; renderToFile's"
      "\n  memory estimate for the print: %s\n",
      parts.bvhSeconds(), buildSeconds, selfPeakRssMiB(), estimate.describe().c_str());
  std::fflush(stdout);

  // A seeded sample of tiles, each rendered whole by one of T threads.
  const std::size_t k =
      std::min<std::size_t>(static_cast<std::size_t>(o.sampleTiles), rects.size());
  std::vector<std::size_t> order(rects.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::mt19937_64 rng(kSampleSeed);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<SampledTile> sample(k);
  for (std::size_t i = 0; i < k; ++i) sample[i].index = order[i];
  std::atomic<std::size_t> nextSample{0};
  const auto work = [&] {
    for (std::size_t i = nextSample++; i < k; i = nextSample++) {
      SampledTile& s = sample[i];
      const double cpu0 = threadCpuSeconds();
      const auto t0 = Clock::now();
      TileBuffer pixels = renderer.renderTile(rects[s.index], &s.rays);
      s.wall = since(t0);
      s.cpu = threadCpuSeconds() - cpu0;
      if (i < kDeterminismTiles) s.pixels = std::move(pixels);  // kept for the check below
    }
  };
  const auto sampleStart = Clock::now();
  std::vector<std::thread> workers;
  for (int i = 1; i < o.threads; ++i) workers.emplace_back(work);
  work();
  for (std::thread& w : workers) w.join();
  const double sampleWall = since(sampleStart);

  // The sampled tiles on one thread: the same pixels.
  for (std::size_t i = 0; i < std::min(kDeterminismTiles, k); ++i) {
    if (!samePixels(renderer.renderTile(rects[sample[i].index]), sample[i].pixels))
      problems.add("terashake: tile " + std::to_string(sample[i].index) +
                   " differs between 1 and " + std::to_string(o.threads) + " threads");
  }

  std::uint64_t rays = 0;
  std::size_t sampledPixels = 0;
  double meanWall = 0.0, meanCpu = 0.0;
  for (const SampledTile& s : sample) {
    rays += s.rays;
    sampledPixels += static_cast<std::size_t>(rects[s.index].area());
    meanWall += s.wall;
    meanCpu += s.cpu;
  }
  const double n = static_cast<double>(k);
  meanWall /= n;
  meanCpu /= n;
  double variance = 0.0;
  for (const SampledTile& s : sample) variance += (s.wall - meanWall) * (s.wall - meanWall);
  variance /= std::max(n - 1.0, 1.0);
  const double tiles = static_cast<double>(rects.size());
  const double threads = static_cast<double>(o.threads);
  // Extrapolated from the pass's wall time, and from the mean tile time on T threads (the latter
  // with its 95 % interval); CPU time gives the figure for an unloaded machine.
  const double renderFromWall = sampleWall * tiles / n;
  const double renderFromMean = meanWall * tiles / threads;
  const double renderHalfWidth = kNormal95 * std::sqrt(variance / n) * tiles / threads;
  const double renderFromCpu = meanCpu * tiles / threads;
  double cpuVariance = 0.0;
  for (const SampledTile& s : sample) cpuVariance += (s.cpu - meanCpu) * (s.cpu - meanCpu);
  cpuVariance /= std::max(n - 1.0, 1.0);
  const double cpuHalfWidth = kNormal95 * std::sqrt(cpuVariance / n) * tiles / threads;
  const double fixedSeconds = prepSeconds + buildSeconds;
  const double total = fixedSeconds + renderFromWall;
  const double totalCpu = fixedSeconds + renderFromCpu;
  const double share = meanCpu * n / (sampleWall * threads);
  std::printf(
      "\nsampled %zu of %zu tiles (%zu pixels, seed %llu) on %d threads in %.2f s: %.3g rays "
      "(%.1f per pixel), %.3f Mrays/s (%.3f per thread), CPU / (wall x threads) %.2f\n",
      k, rects.size(), sampledPixels, static_cast<unsigned long long>(kSampleSeed), o.threads,
      sampleWall, static_cast<double>(rays),
      static_cast<double>(rays) / static_cast<double>(sampledPixels),
      static_cast<double>(rays) / sampleWall / kMillion,
      static_cast<double>(rays) / sampleWall / kMillion / threads, share);
  std::printf(
      "render, extrapolated to every tile: %.1f s from the pass's wall time (%.1f ± %.1f s, 95 %%,"
      " from the mean tile wall time); %.1f ± %.1f s from thread CPU time (what %d unshared\n"
      "  cores would take)\n",
      renderFromWall, renderFromMean, renderHalfWidth, renderFromCpu, cpuHalfWidth, o.threads);
  std::printf(
      "peak RSS of this process %.0f MiB (with the parts run before it) against renderToFile's "
      "estimate %.0f MiB (%.2f)\n",
      selfPeakRssMiB(), mib(estimate.total()), selfPeakRssMiB() / mib(estimate.total()));
  const auto verdict = [](double t) { return t <= kTeraShakeTargetSeconds ? "met" : "not met"; };
  std::printf(
      "projected total, this run's wall time: prepare %.1f s + build %.1f s + render %.1f s = "
      "%.1f s (%.1f min; %.1f–%.1f s with the interval) against the target of %.0f s: %s\n",
      prepSeconds, buildSeconds, renderFromWall, total, total / kSecondsPerMinute,
      fixedSeconds + renderFromMean - renderHalfWidth,
      fixedSeconds + renderFromMean + renderHalfWidth, kTeraShakeTargetSeconds, verdict(total));
  std::printf(
      "projected total, render from CPU time (prepare and build as measured): %.1f s (%.1f min; "
      "%.1f–%.1f s): %s\n",
      totalCpu, totalCpu / kSecondsPerMinute, totalCpu - cpuHalfWidth, totalCpu + cpuHalfWidth,
      verdict(totalCpu));
  std::printf(
      "  (not counted: writing the file, which the writer thread overlaps with rendering; the\n"
      "   overhead part gives its per-tile cost)\n");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const auto programStart = Clock::now();
  const Options o = parseOptions(argc, argv);
  // Before anything is allocated: the spawner's memory is the floor of every child's ru_maxrss.
  std::unique_ptr<Spawner> spawner;
  try {
    if (o.rss) spawner = std::make_unique<Spawner>();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_print: %s\n", e.what());
    return 1;
  }
  fs::path dir;
  try {
    const char* tmp = std::getenv("TMPDIR");
    const fs::path parent =
        !o.dir.empty() ? fs::path(o.dir) : fs::path(tmp != nullptr ? tmp : "/tmp");
    std::string pattern = (parent / "bench_print-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr)
      throw std::runtime_error("cannot make a folder in " + parent.string());
    dir = fs::path(pattern);
    std::printf("bench_print%s: %s, %u hardware threads, load average %s; writing in %s\n",
                o.quick ? " --quick" : "", cpuModel().c_str(), std::thread::hardware_concurrency(),
                loadAverage().c_str(), dir.c_str());
    std::fflush(stdout);
    Problems problems;
    if (o.rss) rssPart(o, *spawner, dir, problems);
    if (o.overhead) overheadPart(o, dir, problems);
    if (o.terashake) terashakePart(o, dir, problems);
    fs::remove_all(dir);
    std::printf("\nchecks: ");
    if (problems.list.empty()) {
      std::printf(
          "every child render succeeded with the expected file layout; peak RSS within the "
          "memory estimate and growing by less than a quarter of the added image between sizes; "
          "streamed pixels equal the whole film's; every TeraShake point gives a glyph and its "
          "tiles are the same on 1 and %d threads (for the parts run)\n",
          o.threads);
    } else {
      std::printf("FAILED\n");
      for (const std::string& p : problems.list) std::printf("  %s\n", p.c_str());
    }
    std::printf("\ntotal wall time %.1f s; load average at the end %s\n", since(programStart),
                loadAverage().c_str());
    if (!problems.list.empty()) {
      std::fprintf(stderr, "bench_print: sanity check failed (see above)\n");
      return 3;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_print: %s\n", e.what());
    std::error_code ec;
    if (!dir.empty()) fs::remove_all(dir, ec);
    return 1;
  }
}
