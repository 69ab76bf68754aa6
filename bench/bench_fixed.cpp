// bench_fixed: the fixed cost of a render, what it spends before its first ray and after its
// last, stage by stage, on a point table (CSV) of 128k spheres with AO off: the scene of issue
// 18's target 3 (≤ 0.3 s). Peers in the same run: Tachyon's whole render of the same spheres,
// and, with --baseline, another build's `glyphtrace render` of the same scene (the previous
// code path). docs/performance.md ("Fixed costs") records the figures.
//
//   bench_fixed [--points N] [--width W] [--height H] [--reps R] [--threads T] [--dir DIR]
//               [--glyphtrace PATH] [--baseline PATH] [--no-tachyon] [--keep] [--quick]
//
// | option       | default       | meaning                                                 |
// |--------------|---------------|---------------------------------------------------------|
// | --points     | 131072        | rows of the table: the first N points of an n³ lattice  |
// | --width/-height | 800 × 600  | the image                                               |
// | --reps       | 3             | rounds; every stage reports best / median               |
// | --threads    | all           | TBB threads in-process, --threads of the children       |
// | --dir        | $TMPDIR, /tmp | where the table, scene and images go (a fresh folder)   |
// | --glyphtrace | the build's   | the binary timed as a child                             |
// | --baseline   |               | a second glyphtrace binary, timed alternately with it   |
// | --no-tachyon |               | leave Tachyon out (also when /usr/bin/tachyon is absent)|
// | --keep       |               | keep the folder (for a profile of the child's render)   |
// | --quick      |               | CI size: 4096 points, 160 × 120, 1 round                |
//
// In-process stages, in the order `glyphtrace render` runs them (each round from a fresh
// scene): loadScene; the filter chain's construction (opening the table: its head); chain.run
// (reading the table, the filters); computeStats; rangesOf; resolveDefaults; buildGlyphs; then
// FrameRenderer (the Embree BVH, camera, integrator); Renderer::render into an ImageFilm (the
// rays: the part that is not fixed); metadataFor (the data files' SHA-256); writeImage as EXR
// and as PNG; binaryIdentity (the checkpoint's SHA-256 of the binary, once per process); and
// the whole renderToFile (BVH + render + streamed EXR + checkpoint), as the command calls it.
// Children: `glyphtrace render SCENE -o DIR/child.exr -q --threads T` of each binary, their
// `--version` (the process start-up alone), and `tachyon scene.dat` of the same spheres,
// camera and image (a point light at the eye, no AO), alternating round by round.
//
// The run fails (exit 3) when a child fails, when the glyph count is not the point count, or
// when the image of the stages differs from renderToFile's (the same pixels either way).
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <tbb/global_control.h>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "frame/prepared_frame.h"
#include "scene/field_stats.h"
#include "scene/filter_chain.h"
#include "scene/glyph_builder.h"
#include "scene/scene_defaults.h"
#include "scene/scene_parser.h"
#include "tracer/film.h"
#include "tracer/image_output.h"
#include "tracer/pipeline.h"
#include "tracer/render_job.h"

extern char** environ;

#ifndef GT_GLYPHTRACE_BINARY
#define GT_GLYPHTRACE_BINARY "glyphtrace"
#endif

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kDefaultPoints = 131072;
constexpr double kJitter = 0.25;       // lattice jitter per axis, in spacings
constexpr double kMinMagnitude = 0.5;  // vector magnitudes uniform in [0.5, 1]
constexpr std::uint64_t kSeed = 18;
constexpr const char* kTachyon = "/usr/bin/tachyon";

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Options {
  std::size_t points = kDefaultPoints;
  int width = 800;
  int height = 600;
  int reps = 3;
  int threads = 0;
  std::string dir;
  std::string glyphtrace = GT_GLYPHTRACE_BINARY;
  std::string baseline;
  bool tachyon = true;
  bool keep = false;
};

Options parseOptions(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--points") {
      o.points = std::stoul(next());
    } else if (a == "--width") {
      o.width = std::stoi(next());
    } else if (a == "--height") {
      o.height = std::stoi(next());
    } else if (a == "--reps") {
      o.reps = std::max(1, std::stoi(next()));
    } else if (a == "--threads") {
      o.threads = std::stoi(next());
    } else if (a == "--dir") {
      o.dir = next();
    } else if (a == "--glyphtrace") {
      o.glyphtrace = next();
    } else if (a == "--baseline") {
      o.baseline = next();
    } else if (a == "--keep") {
      o.keep = true;
    } else if (a == "--no-tachyon") {
      o.tachyon = false;
    } else if (a == "--quick") {
      o.points = 4096;
      o.width = 160;
      o.height = 120;
      o.reps = 1;
    } else if (a == "--help" || a == "-h") {
      std::printf(
          "bench_fixed [--points N] [--width W] [--height H] [--reps R] [--threads T] [--dir D]\n"
          "            [--glyphtrace PATH] [--baseline PATH] [--no-tachyon] [--keep] [--quick]\n");
      std::exit(0);
    } else {
      throw std::invalid_argument("unknown option " + a);
    }
  }
  if (o.points == 0) throw std::invalid_argument("--points must be positive");
  if (access(kTachyon, X_OK) != 0) o.tachyon = false;
  return o;
}

// The table: the first N points of an n³ lattice (spacing 1), jittered, with vectors of
// magnitude in [0.5, 1] in uniform directions; 9 significant digits, so floats round-trip.
void writeTable(const fs::path& path, std::size_t points) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot write " + path.string());
  const auto n = static_cast<std::size_t>(std::ceil(std::cbrt(static_cast<double>(points))));
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::fprintf(f, "x,y,z,vx,vy,vz\n");
  for (std::size_t i = 0; i < points; ++i) {
    const glm::dvec3 lattice(static_cast<double>(i % n), static_cast<double>(i / n % n),
                             static_cast<double>(i / (n * n)));
    const glm::dvec3 jitter(u(rng), u(rng), u(rng));
    const glm::dvec3 p = lattice + (2.0 * jitter - 1.0) * kJitter;
    const double z = 2.0 * u(rng) - 1.0;
    const double phi = 2.0 * 3.14159265358979323846 * u(rng);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double m = kMinMagnitude + (1.0 - kMinMagnitude) * u(rng);
    std::fprintf(f, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", p.x, p.y, p.z, m * r * std::cos(phi),
                 m * r * std::sin(phi), m * z);
  }
  if (std::fclose(f) != 0) throw std::runtime_error("cannot write " + path.string());
}

void writeScene(const fs::path& path, const fs::path& table, const fs::path& image,
                const Options& o) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot write " + path.string());
  std::fprintf(f,
               "format = 1\n[output]\nfile = \"%s\"\nwidth = %d\nheight = %d\nsamples = 1\n"
               "[data]\nsource = \"table\"\nfile = \"%s\"\n"
               "[glyphs]\nshape = \"sphere\"\n[lighting.ao]\nsamples = 0\n",
               image.c_str(), o.width, o.height, table.c_str());
  if (std::fclose(f) != 0) throw std::runtime_error("cannot write " + path.string());
}

// The same spheres, camera and image for Tachyon, lit by a point light at the eye. Tachyon's
// camera is left-handed, so the world is mirrored in x (as in bench_glyphs --tachyon).
void writeTachyonScene(const fs::path& path, const gt::frame::PreparedFrame& frame) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot write " + path.string());
  const gt::scene::Scene& s = frame.resolved;
  const glm::dvec3 mirror(-1.0, 1.0, 1.0);
  const glm::dvec3 eye = s.camera.position.value_or(glm::dvec3(0.0)) * mirror;
  const glm::dvec3 view = glm::normalize(s.camera.lookAt.value_or(glm::dvec3(0.0, 0.0, -1.0)) -
                                         s.camera.position.value_or(glm::dvec3(0.0))) *
                          mirror;
  const glm::dvec3 up = s.camera.up * mirror;
  const double zoom = 0.5 / std::tan(s.camera.fov * 0.5 * 3.14159265358979323846 / 180.0);
  std::fprintf(f,
               "BEGIN_SCENE\nRESOLUTION %d %d\nCAMERA\n  PROJECTION PERSPECTIVE\n  ZOOM %.9g\n"
               "  ASPECTRATIO 1\n  ANTIALIASING 0\n  RAYDEPTH 6\n  CENTER %.9g %.9g %.9g\n"
               "  VIEWDIR %.9g %.9g %.9g\n  UPDIR %.9g %.9g %.9g\nEND_CAMERA\n"
               "BACKGROUND 1 1 1\nLIGHT CENTER %.9g %.9g %.9g RAD 0.01 COLOR 1 1 1\n"
               "TEXDEF glyph AMBIENT 0.1 DIFFUSE 0.9 SPECULAR 0 OPACITY 1 COLOR 0.8 0.8 0.8 "
               "TEXFUNC 0\n",
               s.output.width, s.output.height, zoom, eye.x, eye.y, eye.z, view.x, view.y, view.z,
               up.x, up.y, up.z, eye.x, eye.y, eye.z);
  const gt::scene::GlyphSet& g = frame.glyphs;
  for (std::size_t i = 0; i < g.count(); ++i) {
    const glm::dvec3 c = glm::dvec3(g.center[i]) * mirror;
    std::fprintf(f, "SPHERE CENTER %.9g %.9g %.9g RAD %.9g glyph\n", c.x, c.y, c.z, g.size[i]);
  }
  std::fprintf(f, "END_SCENE\n");
  if (std::fclose(f) != 0) throw std::runtime_error("cannot write " + path.string());
}

struct ChildRun {
  double wall = 0.0;
  double cpu = 0.0;
  int status = 0;
};

// `argv` run to its end, its output discarded; wall clock and user + system CPU (wait4).
ChildRun runChild(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  const auto t0 = Clock::now();
  pid_t pid = 0;
  const int err = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) throw std::runtime_error("cannot run " + args[0] + ": " + std::strerror(err));
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  ChildRun r;
  r.wall = since(t0);
  r.cpu = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
          1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

// Best and median of each named series, in first-seen order.
class Series {
 public:
  void add(const std::string& name, double value) {
    if (!values_.count(name)) order_.push_back(name);
    values_[name].push_back(value);
  }
  double best(const std::string& name) const {
    const auto& v = values_.at(name);
    return *std::min_element(v.begin(), v.end());
  }
  double median(const std::string& name) const {
    std::vector<double> v = values_.at(name);
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  }
  bool has(const std::string& name) const { return values_.count(name) > 0; }
  const std::vector<std::string>& names() const { return order_; }

 private:
  std::vector<std::string> order_;
  std::map<std::string, std::vector<double>> values_;
};

bool samePixels(const gt::tracer::ImageFilm& a, const gt::tracer::ImageFilm& b) {
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      if (std::memcmp(&a.at(x, y).rgba, &b.at(x, y).rgba, sizeof(a.at(x, y).rgba)) != 0)
        return false;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parseOptions(argc, argv);
    std::optional<tbb::global_control> limit;
    if (o.threads > 0)
      limit.emplace(tbb::global_control::max_allowed_parallelism,
                    static_cast<std::size_t>(o.threads));
    const char* tmp = std::getenv("TMPDIR");
    const fs::path parent =
        !o.dir.empty() ? fs::path(o.dir) : fs::path(tmp != nullptr ? tmp : "/tmp");
    std::string pattern = (parent / "bench_fixed-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr)
      throw std::runtime_error("cannot make a folder in " + parent.string());
    const fs::path dir(pattern);
    const fs::path table = dir / "points.csv";
    const fs::path scenePath = dir / "scene.toml";
    writeTable(table, o.points);
    writeScene(scenePath, table, dir / "stages.exr", o);
    std::printf(
        "bench_fixed: %zu points from %s (%.1f MB), %d x %d, spheres, AO off, %d rounds, "
        "threads %s\n",
        o.points, table.c_str(), static_cast<double>(fs::file_size(table)) / 1e6, o.width, o.height,
        o.reps, o.threads > 0 ? std::to_string(o.threads).c_str() : "all");
    std::fflush(stdout);

    std::vector<std::string> problems;
    Series s;
    gt::tracer::RenderControl control;
    control.threads = o.threads;
    bool tachyonWritten = false;
    for (int rep = 0; rep < o.reps; ++rep) {
      const auto stage = [&](const char* name, auto&& body) {
        const auto t0 = Clock::now();
        auto result = body();
        s.add(name, since(t0));
        return result;
      };
      const auto total = Clock::now();
      const gt::scene::Scene scene =
          stage("loadScene", [&] { return gt::scene::loadScene(scenePath); });
      std::optional<gt::scene::FilterChain> chain;
      stage("FilterChain (open the table)", [&] { return &chain.emplace(scene); });
      gt::scene::FilteredField filtered =
          stage("FilterChain::run (read the table)", [&] { return chain->run(); });
      gt::frame::PreparedFrame frame;
      frame.resolved = scene;
      frame.stats = stage("computeStats", [&] { return gt::scene::computeStats(filtered.field); });
      const gt::scene::QuantityRanges ranges =
          stage("rangesOf", [&] { return gt::scene::rangesOf(scene, filtered); });
      stage("resolveDefaults", [&] {
        gt::scene::resolveDefaults(frame.resolved, filtered, frame.stats, ranges);
        return 0;
      });
      frame.glyphs = stage("buildGlyphs", [&] {
        return gt::scene::buildGlyphs(frame.resolved, filtered, &frame.report);
      });
      frame.field = std::move(filtered.field);
      frame.data = std::move(filtered.data);
      const double prepare = since(total);
      s.add("= prepare (the stages above)", prepare);
      if (frame.glyphs.count() != o.points)
        problems.push_back(std::to_string(frame.glyphs.count()) + " glyphs from " +
                           std::to_string(o.points) + " points");
      const auto parts = stage("FrameRenderer (BVH build)", [&] {
        return std::make_unique<gt::tracer::FrameRenderer>(frame, control);
      });
      auto film = std::make_unique<gt::tracer::ImageFilm>(o.width, o.height);
      stage("Renderer::render (the rays: not fixed)",
            [&] { return parts->renderer().render(*film); });
      const gt::tracer::ImageMetadata metadata =
          stage("metadataFor (hashes the table)", [&] { return gt::tracer::metadataFor(frame); });
      const gt::tracer::OutputOptions out =
          gt::tracer::outputOptionsFor(frame.resolved, parts->tileSize());
      stage("writeImage EXR", [&] {
        gt::tracer::writeImage(dir / "stages.exr", *film, out, metadata);
        return 0;
      });
      stage("writeImage PNG", [&] {
        gt::tracer::writeImage(dir / "stages.png", *film, out, metadata);
        return 0;
      });
      if (rep == 0)
        stage("binaryIdentity (once per process)",
              [&] { return gt::tracer::binaryIdentity().size(); });

      gt::tracer::FileRenderOptions fo;
      fo.identity = gt::tracer::binaryIdentity();
      stage("renderToFile EXR (BVH, rays, file, checkpoint)",
            [&] { return gt::tracer::renderToFile(frame, control, dir / "file.exr", fo).tiles; });
      const gt::tracer::RenderResult again = gt::tracer::renderFrame(frame, control);
      if (!samePixels(*film, *again.film))
        problems.push_back("renderFrame's pixels differ from the stages' render");

      if (o.tachyon && !tachyonWritten) {
        writeTachyonScene(dir / "scene.dat", frame);
        tachyonWritten = true;
      }
      // The children, alternating.
      const std::string threads = std::to_string(o.threads > 0 ? o.threads : 0);
      const auto child = [&](const std::string& name, const std::vector<std::string>& args) {
        const ChildRun r = runChild(args);
        if (r.status != 0) problems.push_back(name + ": exit status " + std::to_string(r.status));
        s.add(name + ", wall", r.wall);
        s.add(name + ", CPU", r.cpu);
      };
      const auto renderArgs = [&](const std::string& binary) {
        return std::vector<std::string>{
            binary,      "render", scenePath.string(), "-o", (dir / "child.exr").string(), "-q",
            "--threads", threads};
      };
      child("child: glyphtrace --version", {o.glyphtrace, "--version"});
      child("child: glyphtrace render", renderArgs(o.glyphtrace));
      if (!o.baseline.empty()) child("child: baseline render", renderArgs(o.baseline));
      if (o.tachyon)
        child("child: tachyon", {kTachyon, (dir / "scene.dat").string(), "-numthreads",
                                 o.threads > 0 ? threads : std::to_string(2), "-aasamples", "0",
                                 "-format", "TARGA", "-o", (dir / "tachyon.tga").string()});
    }

    std::printf("\n%-52s %10s %10s\n", "stage", "best s", "median s");
    double fixedBest = 0.0;
    for (const std::string& name : s.names()) {
      std::printf("%-52s %10.4f %10.4f\n", name.c_str(), s.best(name), s.median(name));
      const bool inProcess = name.rfind("child", 0) != 0 && name.rfind("=", 0) != 0 &&
                             name.rfind("renderToFile", 0) != 0 &&
                             name.rfind("Renderer::render", 0) != 0 &&
                             name.rfind("writeImage PNG", 0) != 0;
      if (inProcess) fixedBest += s.best(name);
    }
    std::printf(
        "\nfixed cost in-process (loadScene .. BVH, metadata, EXR, binary hash; best of each): "
        "%.4f s\n",
        fixedBest);
    const auto ratio = [&](const char* what, const std::string& a, const std::string& b) {
      if (s.has(a) && s.has(b))
        std::printf("%s: %.3f (best vs best), %.3f (medians)\n", what, s.best(a) / s.best(b),
                    s.median(a) / s.median(b));
    };
    ratio("glyphtrace render / tachyon, wall", "child: glyphtrace render, wall",
          "child: tachyon, wall");
    ratio("glyphtrace render / baseline render, wall", "child: glyphtrace render, wall",
          "child: baseline render, wall");
    ratio("glyphtrace render / baseline render, CPU", "child: glyphtrace render, CPU",
          "child: baseline render, CPU");
    if (o.keep)
      std::printf("\nkept %s\n", dir.c_str());
    else
      fs::remove_all(dir);
    if (!problems.empty()) {
      std::printf("\nchecks: FAILED\n");
      for (const std::string& p : problems) std::printf("  %s\n", p.c_str());
      return 3;
    }
    std::printf(
        "\nchecks: every child succeeded; one glyph per point; renderFrame's pixels equal the "
        "stages'\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_fixed: %s\n", e.what());
    return 1;
  }
}
