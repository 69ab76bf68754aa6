// bench_load: how long and how much memory it takes to load a TeraShake 2.1-size grid
// (750 × 375 × 100, 28.1M points) and turn it into glyphs, against the floor of a bare fread of
// the same bytes and NumPy's readers. docs/performance.md records the figures.
//
//   bench_load [--dims NX,NY,NZ] [--reps N] [--stage-reps N] [--only ID,...] [--no-thp]
//              [--dir D] [--keep] [--threads T] [--evict] [--python PATH] [--no-python]
//              [--quick]
//
// It writes, itself, a raw float32 little-endian file with the three components interleaved and
// three timesteps back to back (a travelling wave packet on a slowly travelling background wave,
// with a few NaN samples), and timestep 1 again as a NumPy (nz, ny, nx, 3) .npy file, streamed a
// z-slice at a time so the benchmark itself stays small. Then, for timestep 1 (so the temporal
// filters have a timestep on either side):
//
//   fread        fopen + fread of timestep 1's bytes into a float buffer: the floor
//   read         FieldReader::read (scene/raw_reader.h)
//   npy          FieldReader::read of the .npy (scene/npy_reader.h)
//   prepare      frame::FrameSequence(scene).prepare(): read, filters, defaults, buildGlyphs,
//                with the default filters (orientation "velocity") and scale = "log"
//   temporal     the same with orientation = "acceleration" and displace > 0
//   bvh          prepare, then the EmbreeScene a render builds on it (the render's peak memory),
//                for either filter set
//   stages       prepare and temporal again, one public call at a time, to see where time goes
//   numpy.fromfile + reshape of the raw file and numpy.load of the .npy, timed inside Python
//   ... THP      read and prepare (and, on request, temporal) again with glibc's malloc asking
//                for transparent huge pages: what page faults cost (see kThpTunable)
//
// Every run of every configuration is a fresh child process (this program, exec'd with
// --measure=NAME): VmHWM cannot be reset, and a fresh process is also what `glyphtrace render`
// starts from. The files are in the page cache when the children read them (they were just
// written), so the figures are warm-cache ones unless --evict asks the kernel to drop the two
// files' pages before every run (posix_fadvise; no root needed, but a virtual machine's host may
// still cache the disk).
//
// The run fails (exit status 3) when anything disagrees: a checksum of the values read back
// against the one of the values written (every reader and peer), the glyph vectors against the
// data (velocity) or the acceleration computed from the written timesteps, a glyph count between
// runs or between the configurations that build the same glyphs, or the count of skipped points
// against the NaN samples written.
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "scene/data_source.h"
#include "scene/field_reader.h"
#include "scene/field_stats.h"
#include "scene/filter_chain.h"
#include "scene/glyph_builder.h"
#include "scene/glyph_set.h"
#include "scene/scene.h"
#include "scene/scene_defaults.h"
#include "scene/time_series.h"
#include "scene/vector_field.h"
#include "tracer/embree_scene.h"
#include "tracer/pipeline.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using gt::scene::Scene;

// ---------------------------------------------------------------------------------------------
// The benchmark's grid and field

constexpr std::array<int, 3> kFullDims = {750, 375, 100};  // the issue's TeraShake 2.1 size
constexpr std::array<int, 3> kQuickDims = {60, 30, 10};    // CI: a fraction of a second a run
// 750 × 375 × 100 points 800 m apart span TeraShake's 600 km × 300 km × 80 km. Only the default
// glyph size and the camera depend on it.
constexpr double kSpacing = 800.0;
constexpr int kTimesteps = 3;
constexpr std::int64_t kMeasuredStep = 1;  // a timestep on either side for the temporal filters
constexpr double kTimeStep = 1.0;          // data.time_step: files count timesteps by default
constexpr int kComponents = 3;

// The packet, in fractions of the grid so the quick grid holds the same picture.
constexpr double kPacketAmplitude = 1.0;         // m/s at the packet's centre
constexpr double kPacketStartX = 0.25;           // centre at timestep 0, fraction of nx
constexpr double kPacketSpeedX = 1.0 / 40.0;     // fraction of nx per timestep
constexpr double kPacketCentreY = 0.5;           // fraction of ny
constexpr double kPacketCentreZ = 0.3;           // fraction of nz
constexpr double kPacketWidthX = 1.0 / 8.0;      // Gaussian sigma, fraction of nx
constexpr double kPacketWidthY = 1.0 / 6.0;      // fraction of ny
constexpr double kPacketWidthZ = 1.0 / 4.0;      // fraction of nz
constexpr double kWavelengthX = 1.0 / 30.0;      // carrier wavelength, fraction of nx
constexpr double kPolarisationX = 0.3;           // x and z parts of the (mostly y) polarisation,
constexpr double kPolarisationZ = 0.5;           // so directions turn across the packet
constexpr double kBackgroundAmplitude = 0.01;    // of the packet's: every point moves a little,
constexpr double kBackgroundPhasePerStep = 0.7;  // and differently at every timestep, so no
                                                 // vector or acceleration is exactly zero
// About this many NaN samples per timestep (one component each), on the same points in every
// timestep, so every configuration skips exactly these points.
constexpr std::size_t kNanPoints = 32;

// displace × displacement moves the packet's glyphs by about this fraction of a grid spacing.
constexpr double kDisplaceFractionOfSpacing = 0.5;
constexpr double kDisplaceGain =
    kDisplaceFractionOfSpacing * kSpacing / (kPacketAmplitude * kTimeStep);

constexpr std::size_t kBytesPerSample = sizeof(float);  // float32 files

// The issue's budget: the full grid must load in this much memory with room left to render.
constexpr double kMemoryBudgetGiB = 24.0;
constexpr double kBytesPerGiB = 1024.0 * 1024.0 * 1024.0;
constexpr double kBytesPerKiB = 1024.0;
constexpr double kSecondsPerMicrosecond = 1e-6;
constexpr double kPointsPerMillion = 1e6;

// Checksums weight every sample's bits by its index modulo a prime, so a moved sample shows, and
// NaNs count as one canonical pattern (arithmetic may hand any NaN payload on).
constexpr std::uint64_t kChecksumModulus = 65521;
constexpr std::uint32_t kCanonicalNan = 0x7fc00000u;

// glibc's malloc (2.35 on) madvises the chunks it maps for transparent huge pages with this
// tunable; NumPy madvises its own large arrays. Where the kernel's THP mode is "madvise", that is
// one page fault per 2 MiB instead of one per 4 KiB of every fresh array: the what-if rows.
const char* const kThpTunable = "GLIBC_TUNABLES=glibc.malloc.hugetlb=1";

constexpr int kExitMismatch = 3;
constexpr int kExitUsage = 2;
constexpr int kExitExecFailed = 127;

const char* const kRawName = "field.raw";
const char* const kNpyName = "field.npy";

struct Dims {
  int nx = kFullDims[0], ny = kFullDims[1], nz = kFullDims[2];
  std::size_t points() const {
    return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) *
           static_cast<std::size_t>(nz);
  }
  std::uint64_t stepBytes() const { return points() * kComponents * kBytesPerSample; }
};

std::uint64_t sampleBits(float v) {
  return std::isnan(v) ? kCanonicalNan : std::bit_cast<std::uint32_t>(v);
}

// Adds samples [first, first + n) of a stream to `sum`.
void addChecksum(std::uint64_t& sum, const float* v, std::size_t n, std::size_t first) {
  for (std::size_t i = 0; i < n; ++i)
    sum += sampleBits(v[i]) * ((first + i) % kChecksumModulus + 1);
}

std::uint64_t checksumOf(const float* v, std::size_t n) {
  std::uint64_t sum = 0;
  addChecksum(sum, v, n, 0);
  return sum;
}

std::uint64_t checksumOf(const std::vector<glm::vec3>& v) {
  static_assert(sizeof(glm::vec3) == kComponents * sizeof(float));
  return checksumOf(reinterpret_cast<const float*>(v.data()), v.size() * kComponents);
}

// The velocity field at timestep t: separable, so a slice costs a few multiplies a point.
class WaveField {
 public:
  WaveField(const Dims& d, int t) : d_(d) {
    const double twoPi = 2.0 * std::numbers::pi;
    const double background = kBackgroundAmplitude * kPacketAmplitude;
    const double phase = kBackgroundPhasePerStep * t;
    const double centreX = (kPacketStartX + kPacketSpeedX * t) * d.nx;
    for (int i = 0; i < d.nx; ++i) {
      const double x = (i - centreX) / (kPacketWidthX * d.nx);
      const double carrier = twoPi * (i - centreX) / (kWavelengthX * d.nx);
      envX_.push_back(kPacketAmplitude * std::exp(-0.5 * x * x));
      cosX_.push_back(std::cos(carrier));
      sinX_.push_back(std::sin(carrier));
      backZ_.push_back(background * std::cos(twoPi * i / d.nx - phase));
    }
    for (int j = 0; j < d.ny; ++j) {
      const double y = (j - kPacketCentreY * d.ny) / (kPacketWidthY * d.ny);
      envY_.push_back(std::exp(-0.5 * y * y));
      backX_.push_back(background * std::cos(twoPi * j / d.ny - phase));
    }
    for (int k = 0; k < d.nz; ++k) {
      const double z = (k - kPacketCentreZ * d.nz) / (kPacketWidthZ * d.nz);
      envZ_.push_back(std::exp(-0.5 * z * z));
      backY_.push_back(background * std::sin(twoPi * k / d.nz - phase));
    }
    nanStride_ = std::max<std::size_t>(1, d.points() / kNanPoints);
  }

  bool isNan(std::size_t point) const { return point % nanStride_ == nanStride_ / 2; }

  glm::vec3 at(int i, int j, int k) const {
    const double a = envX_[i] * envY_[j] * envZ_[k];
    glm::vec3 v(a * kPolarisationX * cosX_[i] + backX_[j], a * cosX_[i] + backY_[k],
                a * kPolarisationZ * sinX_[i] + backZ_[i]);
    const std::size_t point =
        static_cast<std::size_t>(i) +
        static_cast<std::size_t>(d_.nx) *
            (static_cast<std::size_t>(j) + static_cast<std::size_t>(d_.ny) * k);
    if (isNan(point)) v.y = std::numeric_limits<float>::quiet_NaN();
    return v;
  }

  // Timestep t's z-slice k, point-major, components interleaved.
  void slice(int k, std::vector<float>& out) const {
    out.resize(static_cast<std::size_t>(d_.nx) * d_.ny * kComponents);
    std::size_t o = 0;
    for (int j = 0; j < d_.ny; ++j)
      for (int i = 0; i < d_.nx; ++i) {
        const glm::vec3 v = at(i, j, k);
        out[o++] = v.x;
        out[o++] = v.y;
        out[o++] = v.z;
      }
  }

 private:
  Dims d_;
  std::vector<double> envX_, cosX_, sinX_, backZ_, envY_, backX_, envZ_, backY_;
  std::size_t nanStride_ = 1;
};

struct Expected {
  std::uint64_t values = 0;        // timestep kMeasuredStep as written
  std::uint64_t acceleration = 0;  // the central difference the temporal filter computes there
  std::size_t nanPoints = 0;
};

// The acceleration the filter computes: in double, (v(t+1) − v(t−1)) / (2 Δt), rounded to float.
// (A float subtraction rounds the same way, and halving is exact: the check is not fragile.)
std::uint64_t expectedAcceleration(const Dims& d) {
  const WaveField before(d, kMeasuredStep - 1), after(d, kMeasuredStep + 1);
  const double inverse = 1.0 / (2.0 * kTimeStep);
  std::uint64_t sum = 0;
  std::size_t n = 0;
  std::array<float, kComponents> a{};
  for (int k = 0; k < d.nz; ++k)
    for (int j = 0; j < d.ny; ++j)
      for (int i = 0; i < d.nx; ++i) {
        const glm::vec3 p = before.at(i, j, k), q = after.at(i, j, k);
        for (int c = 0; c < kComponents; ++c)
          a[c] =
              static_cast<float>((static_cast<double>(q[c]) - static_cast<double>(p[c])) * inverse);
        addChecksum(sum, a.data(), a.size(), n);
        n += a.size();
      }
  return sum;
}

// The .npy header NumPy writes: magic, version 1.0, a dict padded with spaces to a multiple of
// 64 bytes (so the data is aligned) and ended by a newline.
std::string npyHeader(const Dims& d) {
  constexpr std::size_t kAlignment = 64;
  const std::string magicAndVersion("\x93NUMPY\x01\x00", 8);  // has a NUL: length given
  const std::size_t preamble = magicAndVersion.size() + sizeof(std::uint16_t);  // + dict length
  std::string dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::to_string(d.nz) +
                     ", " + std::to_string(d.ny) + ", " + std::to_string(d.nx) + ", " +
                     std::to_string(kComponents) + "), }";
  const std::size_t total = (preamble + dict.size() + 1 + kAlignment - 1) / kAlignment * kAlignment;
  dict.append(total - preamble - dict.size() - 1, ' ');
  dict.push_back('\n');
  const auto length = static_cast<std::uint16_t>(dict.size());
  std::string out = magicAndVersion;
  out.push_back(static_cast<char>(length & 0xffu));  // little-endian, as the format says
  out.push_back(static_cast<char>(length >> 8));
  return out + dict;
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

void writeAll(std::FILE* f, const void* data, std::size_t bytes, const fs::path& path) {
  if (std::fwrite(data, 1, bytes, f) != bytes)
    throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(errno));
}

// Flushed to the disk, so no write-back runs under the measurements and the pages are clean
// (posix_fadvise can then drop them).
void closeSynced(File f, const fs::path& path) {
  const bool ok = std::fflush(f.get()) == 0 && ::fsync(::fileno(f.get())) == 0;
  if (std::fclose(f.release()) != 0 || !ok)
    throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(errno));
}

Expected writeFiles(const Dims& d, const fs::path& raw, const fs::path& npy) {
  File r(std::fopen(raw.c_str(), "wb"));
  if (!r) throw std::runtime_error("cannot create " + raw.string());
  File n(std::fopen(npy.c_str(), "wb"));
  if (!n) throw std::runtime_error("cannot create " + npy.string());
  const std::string header = npyHeader(d);
  writeAll(n.get(), header.data(), header.size(), npy);
  Expected e;
  std::vector<float> slice;
  for (int t = 0; t < kTimesteps; ++t) {
    const WaveField field(d, t);
    std::size_t written = 0;
    for (int k = 0; k < d.nz; ++k) {
      field.slice(k, slice);
      writeAll(r.get(), slice.data(), slice.size() * sizeof(float), raw);
      if (t == kMeasuredStep) {
        writeAll(n.get(), slice.data(), slice.size() * sizeof(float), npy);
        addChecksum(e.values, slice.data(), slice.size(), written);
      }
      written += slice.size();
    }
  }
  closeSynced(std::move(r), raw);
  closeSynced(std::move(n), npy);
  const WaveField probe(d, kMeasuredStep);
  for (std::size_t p = 0; p < d.points(); ++p) e.nanPoints += probe.isNan(p);
  e.acceleration = expectedAcceleration(d);
  return e;
}

// ---------------------------------------------------------------------------------------------
// Process bookkeeping

double since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A field of /proc/self/status in KiB (VmRSS, VmHWM), or 0.
std::uint64_t statusKiB(const std::string& key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line)) {
    if (line.compare(0, key.size() + 1, key + ":") == 0)
      return std::strtoull(line.c_str() + key.size() + 1, nullptr, 10);
  }
  return 0;
}

std::string loadAverage() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

double memTotalGiB() {
  std::ifstream f("/proc/meminfo");
  std::string key;
  std::uint64_t kib = 0;
  f >> key >> kib;
  return static_cast<double>(kib) * kBytesPerKiB / kBytesPerGiB;
}

struct CpuTimes {
  double user = 0.0, sys = 0.0;
  long minorFaults = 0;
};

CpuTimes cpuTimes() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  const auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + kSecondsPerMicrosecond * static_cast<double>(t.tv_usec);
  };
  return {seconds(u.ru_utime), seconds(u.ru_stime), u.ru_minflt};
}

// The fraction of a file's pages in the page cache (mincore over a read-only mapping).
double residentFraction(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0.0;
  struct stat st {};
  double fraction = 0.0;
  if (::fstat(fd, &st) == 0 && st.st_size > 0) {
    const auto size = static_cast<std::size_t>(st.st_size);
    void* map = ::mmap(nullptr, size, PROT_READ, MAP_SHARED, fd, 0);
    if (map != MAP_FAILED) {
      const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGE_SIZE));
      std::vector<unsigned char> in((size + page - 1) / page);
      if (::mincore(map, size, in.data()) == 0) {
        const auto resident =
            std::count_if(in.begin(), in.end(), [](unsigned char c) { return (c & 1u) != 0; });
        fraction = static_cast<double>(resident) / static_cast<double>(in.size());
      }
      ::munmap(map, size);
    }
  }
  ::close(fd);
  return fraction;
}

// Asks the kernel to drop a file's (clean) pages from the page cache.
void evict(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;
  ::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED);
  ::close(fd);
}

using Values = std::map<std::string, std::string>;

// Runs args[0] with `args` and this process's environment plus `extraEnv` (NAME=value, or
// empty), its stdout captured; returns its key=value lines, or nothing when it failed (its
// stderr went to ours).
std::optional<Values> runChild(const std::vector<std::string>& args,
                               const std::string& extraEnv = {}) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::vector<char*> envp;
  for (char** e = environ; *e != nullptr; ++e) envp.push_back(*e);
  if (!extraEnv.empty()) envp.push_back(const_cast<char*>(extraEnv.c_str()));
  envp.push_back(nullptr);
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::dup2(fds[1], STDOUT_FILENO);
    ::execve(argv[0], argv.data(), envp.data());
    ::_exit(kExitExecFailed);
  }
  ::close(fds[1]);
  std::string out;
  std::array<char, 4096> buf{};
  for (;;) {
    const ssize_t n = ::read(fds[0], buf.data(), buf.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    out.append(buf.data(), static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return std::nullopt;
  Values v;
  std::size_t at = 0;
  while (at < out.size()) {
    const std::size_t end = std::min(out.find('\n', at), out.size());
    const std::string line = out.substr(at, end - at);
    if (const std::size_t eq = line.find('='); eq != std::string::npos)
      v[line.substr(0, eq)] = line.substr(eq + 1);
    at = end + 1;
  }
  return v;
}

// ---------------------------------------------------------------------------------------------
// Child side: one measured configuration, results as key=value lines on stdout

struct Paths {
  fs::path raw, npy;
};

// A file series pattern treats '%' as a conversion; a directory name may hold one.
std::string literalPattern(const fs::path& p) {
  std::string out;
  for (const char c : p.string()) {
    out.push_back(c);
    if (c == '%') out.push_back('%');
  }
  return out;
}

gt::scene::DataSettings rawData(const Paths& paths, const Dims& d) {
  gt::scene::DataSettings data;
  data.source = gt::scene::DataSourceKind::Raw;
  data.timeStep = kTimeStep;
  data.timestep = kMeasuredStep;
  gt::scene::FileSeriesSettings file;
  file.pattern = literalPattern(paths.raw);
  data.raw.files = {file};
  data.raw.dims = {d.nx, d.ny, d.nz};
  data.raw.spacing = glm::dvec3(kSpacing);
  return data;
}

Scene sceneFor(const Paths& paths, const Dims& d, bool temporal) {
  Scene s;
  s.data = rawData(paths, d);
  s.glyphs.scale = gt::scene::ScaleMapping::Log;
  if (temporal) {
    s.filters.orientation = gt::scene::OrientationSource::Acceleration;
    s.filters.displace = kDisplaceGain;
  }
  return s;
}

void print(const char* key, double v) {
  std::printf("%s=%.6f\n", key, v);
}
void print(const char* key, std::uint64_t v) {
  std::printf("%s=%llu\n", key, static_cast<unsigned long long>(v));
}

// Times `body`, then prints its wall and CPU time and the process's memory high-water mark
// while what `body` built is still alive (`body` returns it).
template <class Body>
auto measured(Body&& body) {
  const std::uint64_t rssBefore = statusKiB("VmRSS");
  const CpuTimes cpu0 = cpuTimes();
  const auto start = Clock::now();
  auto result = body();
  const double wall = since(start);
  const CpuTimes cpu1 = cpuTimes();
  print("seconds", wall);
  print("user_seconds", cpu1.user - cpu0.user);
  print("sys_seconds", cpu1.sys - cpu0.sys);
  print("minor_faults", static_cast<std::uint64_t>(cpu1.minorFaults - cpu0.minorFaults));
  print("rss_before_kib", rssBefore);
  print("hwm_kib", statusKiB("VmHWM"));
  return result;
}

void printGlyphs(const gt::frame::PreparedFrame& f) {
  print("glyphs", static_cast<std::uint64_t>(f.glyphs.count()));
  print("glyph_bytes", static_cast<std::uint64_t>(f.glyphs.bytes()));
  print("points", static_cast<std::uint64_t>(f.stats.count));
  print("skipped_nonfinite", static_cast<std::uint64_t>(f.report.skippedNonFinite));
  print("hidden_zero", static_cast<std::uint64_t>(f.report.hiddenZero));
  print("culled_small", static_cast<std::uint64_t>(f.report.culledSmall));
  print("skipped_quantity", static_cast<std::uint64_t>(f.report.skippedNonFiniteQuantity));
  print("vectors_checksum", checksumOf(f.field.vectors));
}

void measureFread(const Paths& paths, const Dims& d) {
  const std::size_t n = d.points() * kComponents;
  const auto buffer = measured([&] {
    auto b = std::make_unique_for_overwrite<float[]>(n);
    std::FILE* f = std::fopen(paths.raw.c_str(), "rb");
    if (f == nullptr) throw std::runtime_error("cannot open " + paths.raw.string());
    const bool ok = ::fseeko(f, static_cast<off_t>(kMeasuredStep * d.stepBytes()), SEEK_SET) == 0 &&
                    std::fread(b.get(), sizeof(float), n, f) == n;
    std::fclose(f);
    if (!ok) throw std::runtime_error("short read from " + paths.raw.string());
    return b;
  });
  print("checksum", checksumOf(buffer.get(), n));
}

void measureRead(const gt::scene::DataSettings& data, std::size_t timestep) {
  const auto openStart = Clock::now();
  const std::unique_ptr<gt::scene::FieldReader> reader = gt::scene::makeFieldReader(data);
  print("open_seconds", since(openStart));
  const gt::scene::FieldFrame frame = measured([&] { return reader->read(timestep); });
  print("checksum", checksumOf(frame.values.data(), frame.values.size()));
}

void measurePrepare(const Scene& scene) {
  const gt::frame::PreparedFrame frame = measured([&] {
    gt::frame::FrameSequence sequence(scene);
    return sequence.prepare();
  });
  printGlyphs(frame);
}

// A still render's memory: the sequence and its frame stay alive while the BVH is built, as in
// `glyphtrace render`.
void measureBvh(const Scene& scene, int threads) {
  gt::frame::FrameSequence sequence(scene);
  const gt::frame::PreparedFrame frame = sequence.prepare();
  print("resident_after_prepare_kib", statusKiB("VmRSS"));
  const auto embree = measured([&] {
    return std::make_unique<gt::tracer::EmbreeScene>(
        frame.glyphs, gt::frame::geometryParamsFor(frame.resolved), threads);
  });
  print("embree_peak_bytes", static_cast<std::uint64_t>(embree->peakEmbreeBytes()));
  printGlyphs(frame);
}

// FrameSequence::prepare's steps one public call at a time (tracer/pipeline.cpp), after the
// reader and the data source on their own.
void measureStages(const Scene& scene, bool temporal) {
  using namespace gt::scene;
  const auto stage = [](const char* name, auto&& body) {
    const auto start = Clock::now();
    auto result = body();
    std::printf("stage_%s=%.6f\n", name, since(start));
    return result;
  };
  const auto stageVoid = [](const char* name, auto&& body) {
    const auto start = Clock::now();
    body();
    std::printf("stage_%s=%.6f\n", name, since(start));
  };
  const auto total = Clock::now();
  {
    const std::unique_ptr<FieldReader> reader = makeFieldReader(scene.data);
    stage("read", [&] { return reader->read(kMeasuredStep); });
  }
  {
    const std::unique_ptr<DataSource> source = makeDataSource(scene.data);
    stage("source_timestep", [&] { return source->timestep(kMeasuredStep); });
    if (temporal) {
      TimeSeries series(*source, scene.data);
      const FrameTime ft = resolveFrameTime(scene.data, *source);
      stage("series_data", [&] { return series.data(ft); });
      stage("acceleration", [&] { return series.acceleration(ft); });
      stage("displacement", [&] { return series.displacement(ft); });
    }
  }
  FilterChain chain(scene);
  const FilteredField filtered = stage("chain_run", [&] { return chain.run(); });
  const FieldStats stats = stage("compute_stats", [&] { return computeStats(filtered.field); });
  const QuantityRanges ranges = stage("ranges_of", [&] { return rangesOf(scene, filtered); });
  Scene resolved = scene;
  stageVoid("resolve_defaults", [&] { resolveDefaults(resolved, filtered, stats, ranges); });
  GlyphBuildReport report;
  const GlyphSet glyphs =
      stage("build_glyphs", [&] { return buildGlyphs(resolved, filtered, &report); });
  print("stage_total", since(total));
  print("seconds", since(total));  // so the best run is the fastest whole one
  print("glyphs", static_cast<std::uint64_t>(glyphs.count()));
  print("skipped_nonfinite", static_cast<std::uint64_t>(report.skippedNonFinite));
  print("vectors_checksum", checksumOf(filtered.field.vectors));
}

int runMeasurement(const std::string& config, const fs::path& dir, const Dims& d, int threads) {
  std::optional<tbb::global_control> limit;
  if (threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, threads);
  const Paths paths{dir / kRawName, dir / kNpyName};
  if (config == "fread") {
    measureFread(paths, d);
  } else if (config == "read") {
    measureRead(rawData(paths, d), kMeasuredStep);
  } else if (config == "npy") {
    gt::scene::DataSettings data;
    data.source = gt::scene::DataSourceKind::Npy;
    data.npy.file.pattern = literalPattern(paths.npy);
    data.npy.spacing = glm::dvec3(kSpacing);
    measureRead(data, 0);
  } else if (config == "prepare" || config == "temporal") {
    measurePrepare(sceneFor(paths, d, config == "temporal"));
  } else if (config == "bvh" || config == "temporal-bvh") {
    measureBvh(sceneFor(paths, d, config == "temporal-bvh"), threads);
  } else if (config == "stages" || config == "temporal-stages") {
    const bool temporal = config == "temporal-stages";
    measureStages(sceneFor(paths, d, temporal), temporal);
  } else {
    std::fprintf(stderr, "bench_load: unknown configuration %s\n", config.c_str());
    return kExitUsage;
  }
  return 0;
}

// ---------------------------------------------------------------------------------------------
// The NumPy peers, timed inside Python. The checksum (after the high-water mark is read) is the
// one addChecksum computes, in chunks so it adds little to the process.

const char* const kPythonScript = R"(
import sys, time
try:
    import numpy as np
except ImportError:
    print("numpy=missing"); sys.exit(0)
mode, path = sys.argv[1], sys.argv[2]
nx, ny, nz, offset, modulus, nan_bits = map(int, sys.argv[3:9])
def status(key):
    for line in open("/proc/self/status"):
        if line.startswith(key + ":"):
            return int(line.split()[1])
    return 0
rss = status("VmRSS")
t0 = time.perf_counter()
if mode == "fromfile":
    a = np.fromfile(path, dtype="<f4", count=nx * ny * nz * 3, offset=offset).reshape(nz, ny, nx, 3)
else:
    a = np.load(path)
seconds = time.perf_counter() - t0
hwm = status("VmHWM")
flat = a.reshape(-1)
chunk = 1 << 22
total = 0
for s in range(0, flat.size, chunk):
    c = flat[s:s + chunk]
    bits = c.view(np.uint32).astype(np.uint64)
    bits[np.isnan(c)] = nan_bits
    w = np.arange(s, s + c.size, dtype=np.uint64) % np.uint64(modulus) + np.uint64(1)
    total = (total + int((bits * w).sum(dtype=np.uint64))) % (1 << 64)
print("numpy=" + np.__version__)
print("shape=" + "x".join(map(str, a.shape)))
print("seconds=%.6f" % seconds)
print("rss_before_kib=%d" % rss)
print("hwm_kib=%d" % hwm)
print("checksum=%d" % total)
)";

// ---------------------------------------------------------------------------------------------
// Parent side

struct Options {
  Dims dims;
  int reps = 3;
  int stageReps = 1;  // the breakdown costs as much as prepare() itself; one run shows the split
  bool thp = true;    // the malloc-THP what-if rows
  int threads = 0;    // 0: TBB's default (every core)
  fs::path dir;       // empty: a fresh temporary directory
  bool keep = false;
  bool evict = false;
  bool quick = false;
  std::string python = "/usr/bin/python3";
  std::vector<std::string> only;  // configuration ids to run; empty: all
  std::string measure;            // child mode
};

// The ids --only takes, in the order they run.
constexpr const char* kConfigIds[] = {"fread",    "read",         "npy",     "fromfile",
                                      "load",     "read-thp",     "prepare", "prepare-thp",
                                      "temporal", "temporal-thp", "stages",  "temporal-stages",
                                      "bvh",      "temporal-bvh"};

[[noreturn]] void usage(const char* message) {
  std::FILE* out = message != nullptr ? stderr : stdout;
  if (message != nullptr) std::fprintf(out, "bench_load: %s\n", message);
  std::fprintf(
      out,
      "usage: bench_load [options]\n"
      "  --dims NX,NY,NZ  grid (default 750,375,100: 28.1M points, 1.0 GB raw + 0.34 GB npy)\n"
      "  --reps N         runs of every configuration, each a fresh process (default 3)\n"
      "  --stage-reps N   runs of the per-stage breakdowns (default 1)\n"
      "  --no-thp         skip the what-if rows with glibc's malloc on huge pages\n"
      "  --only ID,...    run only these: fread read npy fromfile load read-thp prepare\n"
      "                   prepare-thp temporal temporal-thp stages temporal-stages bvh\n"
      "                   temporal-bvh (temporal-thp runs only when named here)\n"
      "  --dir D          where the files go (default: a fresh temporary directory)\n"
      "  --keep           keep the files (and the directory) afterwards\n"
      "  --threads T      TBB threads in the children (default: all)\n"
      "  --evict          drop the files from the page cache before every run\n"
      "  --python PATH    the Python with NumPy for the peers (default /usr/bin/python3)\n"
      "  --no-python      skip the NumPy peers\n"
      "  --quick          CI size: 60x30x10, 2 runs of prepare(), 1 of the readers, no THP\n"
      "                   rows; fails on any inconsistency\n");
  std::exit(message != nullptr ? kExitUsage : 0);
}

Options parseOptions(int argc, char** argv) {
  Options o;
  bool dimsGiven = false, repsGiven = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) usage(("missing value after " + a).c_str());
      return argv[++i];
    };
    if (a == "--dims") {
      const std::string s = next();
      if (std::sscanf(s.c_str(), "%d,%d,%d", &o.dims.nx, &o.dims.ny, &o.dims.nz) != kComponents)
        usage("--dims takes NX,NY,NZ");
      dimsGiven = true;
    } else if (a == "--reps") {
      o.reps = std::stoi(next());
      repsGiven = true;
    } else if (a == "--stage-reps") {
      o.stageReps = std::stoi(next());
    } else if (a == "--no-thp") {
      o.thp = false;
    } else if (a == "--only") {
      const std::string list = next();
      for (std::size_t begin = 0; begin <= list.size();) {
        const std::size_t comma = std::min(list.find(',', begin), list.size());
        const std::string id = list.substr(begin, comma - begin);
        begin = comma + 1;
        if (std::find_if(std::begin(kConfigIds), std::end(kConfigIds),
                         [&](const char* k) { return id == k; }) == std::end(kConfigIds))
          usage(("--only: unknown configuration \"" + id + "\"").c_str());
        o.only.push_back(id);
      }
    } else if (a == "--threads") {
      o.threads = std::stoi(next());
    } else if (a == "--dir") {
      o.dir = next();
    } else if (a == "--keep") {
      o.keep = true;
    } else if (a == "--evict") {
      o.evict = true;
    } else if (a == "--python") {
      o.python = next();
    } else if (a == "--no-python") {
      o.python.clear();
    } else if (a == "--quick") {
      o.quick = true;
    } else if (a.rfind("--measure=", 0) == 0) {
      o.measure = a.substr(std::strlen("--measure="));
    } else if (a == "-h" || a == "--help") {
      usage(nullptr);
    } else {
      usage(("unknown option " + a).c_str());
    }
  }
  if (o.quick) {
    if (!dimsGiven) o.dims = {kQuickDims[0], kQuickDims[1], kQuickDims[2]};
    if (!repsGiven) o.reps = 2;  // two runs: enough to see a count change between runs
    o.thp = false;               // at this size the what-if says nothing
  }
  if (o.dims.nx < 1 || o.dims.ny < 1 || o.dims.nz < 1 || o.reps < 1 || o.stageReps < 1)
    usage("dims, reps and stage-reps must be positive");
  if (!o.measure.empty() && o.dir.empty()) usage("--measure needs --dir");
  return o;
}

// Removes what the benchmark wrote, whatever way it ends.
class Workspace {
 public:
  explicit Workspace(const Options& o) : keep_(o.keep) {
    if (o.dir.empty()) {
      const char* tmp = std::getenv("TMPDIR");
      std::string templ =
          (fs::path(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") / "glyphtrace-bench-load-XXXXXX")
              .string();
      if (::mkdtemp(templ.data()) == nullptr)
        throw std::runtime_error("cannot create a temporary directory in " + templ);
      dir_ = templ;
      ownsDir_ = true;
    } else {
      dir_ = o.dir;
      fs::create_directories(dir_);
    }
    dir_ = fs::absolute(dir_);
  }
  ~Workspace() {
    if (keep_) return;
    std::error_code ec;
    fs::remove(raw(), ec);
    fs::remove(npy(), ec);
    if (ownsDir_) fs::remove(dir_, ec);
  }
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;

  const fs::path& dir() const { return dir_; }
  fs::path raw() const { return dir_ / kRawName; }
  fs::path npy() const { return dir_ / kNpyName; }

 private:
  fs::path dir_;
  bool ownsDir_ = false;
  bool keep_;
};

struct Run {
  Values v;
  double resident = 0.0;  // page-cache fraction of the file it reads, just before it ran

  double number(const std::string& key) const {
    const auto it = v.find(key);
    return it == v.end() ? std::nan("") : std::strtod(it->second.c_str(), nullptr);
  }
  std::uint64_t integer(const std::string& key) const {
    const auto it = v.find(key);
    return it == v.end() ? 0 : std::strtoull(it->second.c_str(), nullptr, 10);
  }
};

struct Config {
  Config(std::string n, std::string l, bool py = false, bool npy = false, std::string e = {})
      : name(std::move(n)), label(std::move(l)), python(py), readsNpy(npy), env(std::move(e)) {}

  std::string name;   // --measure name, or a peer
  std::string label;  // for the tables
  bool python;        // a NumPy peer, not this program
  bool readsNpy;      // which file's page-cache residency to check
  std::string env;    // NAME=value added to the child's environment, or empty
  std::vector<Run> runs;

  const Run& bestRun() const {
    return *std::min_element(runs.begin(), runs.end(), [](const Run& a, const Run& b) {
      return a.number("seconds") < b.number("seconds");
    });
  }
  double best() const { return runs.empty() ? std::nan("") : bestRun().number("seconds"); }
  double median() const {
    std::vector<double> t;
    for (const Run& r : runs) t.push_back(r.number("seconds"));
    std::sort(t.begin(), t.end());
    return t.empty() ? std::nan("") : t[t.size() / 2];  // upper middle for an even count
  }
  double maxOf(const std::string& key) const {
    double m = 0.0;
    for (const Run& r : runs) m = std::max(m, r.number(key));
    return m;
  }
};

class Bench {
 public:
  Bench(const Options& o, const Workspace& w) : o_(o), w_(w) {
    char self[PATH_MAX];
    const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0) throw std::runtime_error("cannot find this program (/proc/self/exe)");
    self_.assign(self, static_cast<std::size_t>(n));
  }

  // Runs a configuration once more; false when the run failed.
  bool run(Config& c) {
    {
      const fs::path file = c.readsNpy ? w_.npy() : w_.raw();
      if (o_.evict) {
        evict(w_.raw());
        evict(w_.npy());
      }
      Run run;
      run.resident = residentFraction(file);
      std::optional<Values> v;
      if (c.python) {
        v = runChild(
            {o_.python, "-c", kPythonScript, c.name, file.string(), std::to_string(o_.dims.nx),
             std::to_string(o_.dims.ny), std::to_string(o_.dims.nz),
             std::to_string(c.name == "fromfile" ? kMeasuredStep * o_.dims.stepBytes() : 0),
             std::to_string(kChecksumModulus), std::to_string(kCanonicalNan)},
            c.env);
        if (v && v->count("numpy") && v->at("numpy") == "missing") {
          std::printf("  %s: skipped (no numpy in %s)\n", c.label.c_str(), o_.python.c_str());
          return true;
        }
      } else {
        v = runChild({self_, "--measure=" + c.name, "--dir", w_.dir().string(), "--dims",
                      std::to_string(o_.dims.nx) + "," + std::to_string(o_.dims.ny) + "," +
                          std::to_string(o_.dims.nz),
                      "--threads", std::to_string(o_.threads)},
                     c.env);
      }
      if (!v) {
        std::fprintf(stderr, "bench_load: the %s run failed\n", c.label.c_str());
        return false;
      }
      run.v = std::move(*v);
      c.runs.push_back(std::move(run));
    }
    return true;
  }

 private:
  const Options& o_;
  const Workspace& w_;
  std::string self_;
};

// The checks of the header comment; prints each failure and returns whether all passed.
class Checks {
 public:
  void expect(bool ok, const std::string& what) {
    if (ok) return;
    std::printf("  MISMATCH: %s\n", what.c_str());
    ok_ = false;
  }
  bool ok() const { return ok_; }

 private:
  bool ok_ = true;
};

std::string u64(std::uint64_t v) {
  return std::to_string(v);
}

void checkChecksums(Checks& k, const Config& c, const std::string& key, std::uint64_t expected,
                    const char* what) {
  for (std::size_t r = 0; r < c.runs.size(); ++r) {
    const std::uint64_t got = c.runs[r].integer(key);
    k.expect(got == expected, c.label + " run " + std::to_string(r + 1) + ": " + what +
                                  " checksum " + u64(got) + ", expected " + u64(expected));
  }
}

// Every run of every config in `group` builds the same glyphs; returns their count, if any ran.
std::optional<std::uint64_t> checkGlyphs(Checks& k, const std::vector<const Config*>& group,
                                         const Expected& e, std::size_t points) {
  std::optional<std::uint64_t> first;
  for (const Config* c : group) {
    for (std::size_t r = 0; r < c->runs.size(); ++r) {
      const Run& run = c->runs[r];
      const std::string who = c->label + " run " + std::to_string(r + 1);
      const std::uint64_t glyphs = run.integer("glyphs");
      if (!first) first = glyphs;
      k.expect(glyphs == *first,
               who + ": " + u64(glyphs) + " glyphs, the first run built " + u64(*first));
      const std::uint64_t nan = run.integer("skipped_nonfinite");
      k.expect(nan == e.nanPoints, who + ": skipped " + u64(nan) + " non-finite points, " +
                                       u64(e.nanPoints) + " NaN samples were written");
      if (run.v.count("points")) {
        const std::uint64_t accounted = glyphs + nan + run.integer("hidden_zero") +
                                        run.integer("culled_small") +
                                        run.integer("skipped_quantity");
        k.expect(run.integer("points") == points && accounted == points,
                 who + ": " + u64(run.integer("points")) + " points, " + u64(accounted) +
                     " accounted for; the grid has " + u64(points));
      }
    }
  }
  return first;
}

double ratio(double a, double b) {
  return b > 0.0 ? a / b : std::nan("");
}

void printRow(const Config& c, std::size_t points) {
  if (c.runs.empty()) return;
  const Run& best = c.bestRun();
  const double seconds = best.number("seconds");
  const double hwm = c.maxOf("hwm_kib") * kBytesPerKiB;
  const double cpu = best.number("user_seconds") + best.number("sys_seconds");
  std::string cpuText = "-";
  if (!std::isnan(cpu) && cpu > 0.0) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f (%.0f%% sys)", cpu / seconds,
                  100.0 * best.number("sys_seconds") / cpu);
    cpuText = buf;
  }
  std::string glyphText = "-";
  if (best.v.count("glyph_bytes")) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.1f", best.number("glyph_bytes") / best.number("glyphs"));
    glyphText = buf;
  }
  std::string faultText = "-";
  if (best.v.count("minor_faults")) faultText = std::to_string(best.integer("minor_faults"));
  double cached = 1.0;
  for (const Run& r : c.runs) cached = std::min(cached, r.resident);
  std::printf("| %s | %.3f / %.3f | %.2f | %s | %s | %.2f | %.1f | %s | %.0f |\n", c.label.c_str(),
              seconds, c.median(), static_cast<double>(points) / seconds / kPointsPerMillion,
              cpuText.c_str(), faultText.c_str(), hwm / kBytesPerGiB,
              hwm / static_cast<double>(points), glyphText.c_str(), 100.0 * cached);
}

int runBenchmark(const Options& o) {
  const auto programStart = Clock::now();
  const Workspace w(o);
  const Dims& d = o.dims;
  const std::size_t points = d.points();
  std::printf(
      "bench_load: %d x %d x %d grid (%zu points), %d timesteps, float32 little-endian,\n"
      "            components interleaved; spacing %.0f; %d runs of everything, each a\n"
      "            fresh process; threads %s\n",
      d.nx, d.ny, d.nz, points, kTimesteps, kSpacing, o.reps,
      o.threads > 0 ? std::to_string(o.threads).c_str() : "all");
  std::printf("machine: %u hardware threads, %.1f GiB memory; load average at the start %s\n",
              std::thread::hardware_concurrency(), memTotalGiB(), loadAverage().c_str());
  std::fflush(stdout);

  const auto writeStart = Clock::now();
  const Expected e = writeFiles(d, w.raw(), w.npy());
  const double writeSeconds = since(writeStart);
  std::printf("files: %s (%llu bytes) and %s (%llu bytes), written and fsync'd in %.1f s\n",
              w.raw().c_str(), static_cast<unsigned long long>(fs::file_size(w.raw())),
              w.npy().c_str(), static_cast<unsigned long long>(fs::file_size(w.npy())),
              writeSeconds);
  std::printf("field: %zu NaN points per timestep; timestep %lld is measured\n", e.nanPoints,
              static_cast<long long>(kMeasuredStep));
  std::printf("page cache: %s\n",
              o.evict ? "each run starts with the files evicted (posix_fadvise DONTNEED)"
                      : "warm: the files were just written and stay cached (the resident "
                        "fraction before each run is checked)");
  std::fflush(stdout);

  Bench bench(o, w);
  const bool python = !o.python.empty() && ::access(o.python.c_str(), X_OK) == 0;
  if (!o.python.empty() && !python)
    std::printf("NumPy peers: skipped (%s is not executable)\n", o.python.c_str());
  Config freadPeer{"fread", "fread (floor)"};
  Config fromfile{"fromfile", "numpy.fromfile + reshape", true};
  Config npyLoad{"load", "numpy.load (.npy)", true, true};
  Config rawRead{"read", "FieldReader::read, raw"};
  Config npy{"npy", "FieldReader::read, npy", false, true};
  Config rawReadThp{"read", "FieldReader::read, raw, malloc THP", false, false, kThpTunable};
  Config prepare{"prepare", "prepare(), velocity, log"};
  Config prepareThp{"prepare", "prepare(), velocity, log, malloc THP", false, false, kThpTunable};
  Config temporal{"temporal", "prepare(), acceleration + displace"};
  Config temporalThp{"temporal", "prepare(), acceleration + displace, malloc THP", false, false,
                     kThpTunable};
  Config bvh{"bvh", "prepare(), velocity + EmbreeScene"};
  Config temporalBvh{"temporal-bvh", "prepare(), acceleration + displace + EmbreeScene"};
  Config stages{"stages", "stages, velocity"};
  Config temporalStages{"temporal-stages", "stages, acceleration + displace"};

  // Run r of every configuration, then run r + 1: a burst of load from elsewhere then spoils one
  // run of each rather than every run of one.
  // Every child loads the 260-odd shared libraries OpenImageIO brings (a third of a second): the
  // quick run reads once, which the checksums need, and builds glyphs twice, which the glyph
  // count check needs.
  const int readReps = o.quick ? 1 : o.reps;
  const auto named = [&](const char* id) {
    return std::find(o.only.begin(), o.only.end(), std::string(id)) != o.only.end();
  };
  struct Step {
    const char* id;  // as --only names it
    Config* config;
    int reps;
    bool wanted;
  };
  const std::vector<Step> steps = {
      {"fread", &freadPeer, readReps, true},
      {"read", &rawRead, readReps, true},
      {"npy", &npy, readReps, true},
      {"fromfile", &fromfile, readReps, python},
      {"load", &npyLoad, readReps, python},
      {"read-thp", &rawReadThp, readReps, o.thp},
      {"prepare", &prepare, o.reps, true},
      {"prepare-thp", &prepareThp, o.reps, o.thp},
      {"temporal", &temporal, o.reps, true},
      // Another minute and a half at full size: only when --only names it.
      {"temporal-thp", &temporalThp, o.reps, named("temporal-thp")},
      {"stages", &stages, o.stageReps, true},
      {"temporal-stages", &temporalStages, o.stageReps, true},
      // Their time is Embree's build (bench_glyphs measures that); the point is the render's
      // memory.
      {"bvh", &bvh, 1, true},
      {"temporal-bvh", &temporalBvh, 1, true},
  };
  const int rounds = std::max(o.reps, o.stageReps);
  for (int round = 0; round < rounds; ++round) {
    for (const Step& step : steps) {
      const bool chosen = o.only.empty() || named(step.id);
      if (!step.wanted || !chosen || round >= step.reps) continue;
      Config* config = step.config;
      if (!bench.run(*config)) return 1;
    }
    std::printf("  ... round %d of %d done (load average %s)\n", round + 1, rounds,
                loadAverage().c_str());
    std::fflush(stdout);
  }

  // ---- tables
  double childStartKiB = 0.0;
  for (const Config* c : {&rawRead, &npy, &prepare, &temporal})
    if (!c->runs.empty()) childStartKiB = c->runs.front().number("rss_before_kib");
  std::printf(
      "\nbest of %d runs (readers %d; wall clock; median after the slash); Mpoints/s = %zu points "
      "/ best time;\nCPU = (user + sys) / wall of the best run; faults = its minor page faults; "
      "peak = VmHWM of\nthe process (largest run; a child starts at about %.0f MiB); cached = "
      "the smallest page-cache\nfraction of the file read before a run\n\n",
      o.reps, readReps, points, childStartKiB / kBytesPerKiB);
  std::printf(
      "| configuration | s, best / median | Mpoints/s | CPU / wall | faults | peak GiB | peak "
      "B/point | GlyphSet B/glyph | cached %% |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (const Config* c : {&freadPeer, &fromfile, &npyLoad, &rawRead, &rawReadThp, &npy, &prepare,
                          &prepareThp, &temporal, &temporalThp, &bvh, &temporalBvh})
    printRow(*c, points);

  std::printf("\nratios (best vs best; > 1: glyphtrace is slower):\n");
  const auto ratioLine = [](const char* what, const Config& a, const Config& b) {
    if (a.runs.empty() || b.runs.empty()) return;
    std::printf("  %-56s %.2f\n", what, ratio(a.best(), b.best()));
  };
  ratioLine("FieldReader::read raw / fread", rawRead, freadPeer);
  ratioLine("FieldReader::read raw / numpy.fromfile", rawRead, fromfile);
  ratioLine("FieldReader::read npy / numpy.load", npy, npyLoad);
  ratioLine("FieldReader::read npy / fread", npy, freadPeer);
  ratioLine("numpy.fromfile / fread", fromfile, freadPeer);
  ratioLine("FieldReader::read raw, malloc THP / numpy.fromfile", rawReadThp, fromfile);
  ratioLine("FieldReader::read raw, malloc THP / default malloc", rawReadThp, rawRead);
  ratioLine("prepare(), velocity / FieldReader::read raw", prepare, rawRead);
  ratioLine("prepare(), velocity / fread", prepare, freadPeer);
  ratioLine("prepare(), velocity / numpy.fromfile", prepare, fromfile);
  ratioLine("prepare(), velocity, malloc THP / default malloc", prepareThp, prepare);
  ratioLine("prepare(), acceleration + displace / velocity", temporal, prepare);
  ratioLine("prepare(), acceleration + displace, malloc THP / default", temporalThp, temporal);
  ratioLine("prepare(), acceleration + displace / fread", temporal, freadPeer);

  // ---- stages
  const auto stageTable = [&](const Config& c, const Config& whole) {
    if (c.runs.empty()) return;
    const auto best = [&](const std::string& key) {
      double m = std::numeric_limits<double>::infinity();
      for (const Run& run : c.runs) m = std::min(m, run.number(key));
      return m;
    };
    std::printf("\n%s: seconds per public call, best of %d\n", c.label.c_str(),
                static_cast<int>(c.runs.size()));
    for (const char* key :
         {"stage_read", "stage_source_timestep", "stage_series_data", "stage_acceleration",
          "stage_displacement", "stage_chain_run", "stage_compute_stats", "stage_ranges_of",
          "stage_resolve_defaults", "stage_build_glyphs"}) {
      if (!c.runs.front().v.count(key)) continue;
      std::printf("  %-24s %.3f\n", key + std::strlen("stage_"), best(key));
    }
    const double pipeline = best("stage_chain_run") + best("stage_compute_stats") +
                            best("stage_ranges_of") + best("stage_resolve_defaults") +
                            best("stage_build_glyphs");
    std::printf("  %-24s %.3f (prepare() best: %.3f)\n", "chain .. build_glyphs", pipeline,
                whole.best());
  };
  stageTable(stages, prepare);
  stageTable(temporalStages, temporal);

  // ---- memory against the budget
  double worst = 0.0;
  std::string worstName;
  for (const Config* c : {&rawRead, &rawReadThp, &npy, &prepare, &prepareThp, &temporal,
                          &temporalThp, &bvh, &temporalBvh}) {
    if (c->maxOf("hwm_kib") * kBytesPerKiB > worst) {
      worst = c->maxOf("hwm_kib") * kBytesPerKiB;
      worstName = c->label;
    }
  }
  if (!worstName.empty())
    std::printf(
        "\nmemory: the largest peak is %s, %.2f GiB (%.1f B/point) of the %.0f GiB "
        "budget\n",
        worstName.c_str(), worst / kBytesPerGiB, worst / static_cast<double>(points),
        kMemoryBudgetGiB);
  for (const Config* c : {&bvh, &temporalBvh}) {
    if (c->runs.empty()) continue;
    const Run& b = c->runs.front();
    std::printf(
        "        %s: %.2f GiB resident entering the BVH build, Embree's own peak %.2f "
        "GiB,\n        process peak %.2f GiB, %.1f GiB of the budget left\n",
        c->label.c_str(), b.number("resident_after_prepare_kib") * kBytesPerKiB / kBytesPerGiB,
        b.number("embree_peak_bytes") / kBytesPerGiB,
        b.number("hwm_kib") * kBytesPerKiB / kBytesPerGiB,
        kMemoryBudgetGiB - b.number("hwm_kib") * kBytesPerKiB / kBytesPerGiB);
  }

  // ---- page cache
  double minResident = 1.0, maxResident = 0.0;
  for (const Config* c :
       {&freadPeer, &fromfile, &npyLoad, &rawRead, &rawReadThp, &npy, &prepare, &prepareThp,
        &temporal, &temporalThp, &bvh, &temporalBvh, &stages, &temporalStages})
    for (const Run& r : c->runs) {
      minResident = std::min(minResident, r.resident);
      maxResident = std::max(maxResident, r.resident);
    }
  std::printf("page cache: %.1f%% to %.1f%% of the file read was resident before each run\n",
              100.0 * minResident, 100.0 * maxResident);

  // ---- checks
  std::printf("\nsanity:\n");
  Checks k;
  for (const Config* c : {&freadPeer, &rawRead, &rawReadThp, &npy, &fromfile, &npyLoad})
    checkChecksums(k, *c, "checksum", e.values, "values");
  for (const Config* c : {&prepare, &prepareThp, &stages, &bvh})
    checkChecksums(k, *c, "vectors_checksum", e.values, "glyph vectors (velocity)");
  for (const Config* c : {&temporal, &temporalThp, &temporalStages, &temporalBvh})
    checkChecksums(k, *c, "vectors_checksum", e.acceleration, "glyph vectors (acceleration)");
  for (const Config* c : {&fromfile, &npyLoad}) {
    for (const Run& r : c->runs) {
      const std::string want = std::to_string(d.nz) + "x" + std::to_string(d.ny) + "x" +
                               std::to_string(d.nx) + "x" + std::to_string(kComponents);
      k.expect(r.v.count("shape") && r.v.at("shape") == want,
               c->label + ": shape " + (r.v.count("shape") ? r.v.at("shape") : "?") +
                   ", expected " + want);
    }
  }
  const std::optional<std::uint64_t> stillGlyphs =
      checkGlyphs(k, {&prepare, &prepareThp, &stages, &bvh}, e, points);
  const std::optional<std::uint64_t> temporalGlyphs =
      checkGlyphs(k, {&temporal, &temporalThp, &temporalStages, &temporalBvh}, e, points);
  std::printf("  values checksum %llu and acceleration checksum %llu as written: %s\n",
              static_cast<unsigned long long>(e.values),
              static_cast<unsigned long long>(e.acceleration), k.ok() ? "all match" : "see above");
  std::printf("  glyphs: velocity %s, acceleration %s (of %zu points, %zu NaN written)\n",
              stillGlyphs ? std::to_string(*stillGlyphs).c_str() : "not run",
              temporalGlyphs ? std::to_string(*temporalGlyphs).c_str() : "not run", points,
              e.nanPoints);

  std::printf(
      "\ntotal wall time %.1f s; load average at the end %s; this process's own peak "
      "%.0f MiB\n",
      since(programStart), loadAverage().c_str(),
      static_cast<double>(statusKiB("VmHWM")) / kBytesPerKiB);
  if (!k.ok()) std::fprintf(stderr, "bench_load: sanity check failed (see above)\n");
  return k.ok() ? 0 : kExitMismatch;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parseOptions(argc, argv);
    if (!o.measure.empty()) return runMeasurement(o.measure, o.dir, o.dims, o.threads);
    return runBenchmark(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_load: %s\n", e.what());
    return 1;
  }
}
