// _glyphtrace: the C++ half of `import glyphtrace` (docs/python.md). python/glyphtrace/__init__.py
// is the half users see; this file holds what needs the C++ API:
//
// - _Scene: a scene as its TOML text plus an ordered list of --set overrides, re-validated by
//   scene::parseScene on every change, so a key set from Python is checked exactly as the CLI
//   checks `--set` and a bad one raises SceneError with the CLI's message;
// - _MemoryField: NumPy arrays as a scene/memory_source.h field (borrowed where the layout
//   allows, one copy otherwise);
// - render: the CLI's pipeline (frame::FrameSequence, tracer::renderFrame) on a worker thread
//   while this thread waits with the GIL released, waking every kPollInterval to look for a
//   pending signal (Ctrl-C) and to report progress; a signal sets the renderer's cancel flag;
// - preview and compare: `glyphtrace preview --offscreen` (tools/offscreen_preview.h) and
//   `glyphtrace compare` (tools/occlusion_compare.h, gt_compare), through the same functions;
// - Image: the film, and save() through the CLI's writer and metadata (tracer::writeImage,
//   tracer::metadataFor), so the file has the bytes the command that made it writes.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <toml++/toml.h>

#include <unistd.h>
#include <atomic>
#include <bit>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "frame/prepared_frame.h"
#include "glyphtrace/version.h"
#include "scene/field_reader.h"
#include "scene/memory_source.h"
#include "scene/output_file.h"
#include "scene/scene_parser.h"
#include "scene/scene_schema.h"
#include "tools/compare_command.h"  // its defaults and ranges
#include "tools/occlusion_compare.h"
#include "tools/offscreen_preview.h"
#include "tools/preview_command.h"  // its defaults and ranges
#include "tracer/image_output.h"
#include "tracer/pipeline.h"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace gt::python {
namespace {

// How often a waiting render() looks for Ctrl-C and reports progress: well inside the
// "stops within a second" promise, and cheap (a wake-up of one thread).
constexpr std::chrono::milliseconds kPollInterval{100};

// ------------------------------------------------------------------------------ errors

py::object gSceneErrorType;
py::object gDataErrorType;

py::object noneIfEmpty(const std::string& s) {
  return s.empty() ? py::object(py::none()) : py::object(py::str(s));
}
py::object noneIfZero(int v) {
  return v == 0 ? py::object(py::none()) : py::object(py::int_(v));
}

// glyphtrace.SceneError(message) with .file .line .column .key from the C++ error.
void raiseSceneError(const scene::SceneError& e) {
  const scene::SceneErrorLocation& at = e.where();
  py::object error = gSceneErrorType(py::str(e.what()));
  error.attr("file") = noneIfEmpty(at.file);
  error.attr("line") = noneIfZero(at.line);
  error.attr("column") = noneIfZero(at.column);
  error.attr("key") = noneIfEmpty(at.key);
  PyErr_SetObject(gSceneErrorType.ptr(), error.ptr());
}

// ------------------------------------------------------------------------------ scenes

// The text without its [data] table: set_grid / set_points replace the scene's data source, and
// the old source's keys would be keys the new one does not take. toml++ writes the rest back
// (comments go; positions in later messages are then those of this text, see docs/python.md).
std::string withoutDataTable(const std::string& text, const std::string& name) {
  toml::table root = toml::parse(std::string_view(text), std::string_view(name));
  if (!root.contains("data")) return text;
  root.erase("data");
  std::ostringstream out;
  out << root << '\n';
  return out.str();
}

struct MemoryFieldHandle {
  std::shared_ptr<const scene::MemoryField> field;
};

class PyScene {
 public:
  static PyScene load(const fs::path& path) {
    // loadScene reads and validates the file exactly as the CLI does (its errors are the CLI's).
    const scene::Scene parsed = scene::loadScene(path);
    PyScene s;
    s.text_ = parsed.sourceText;
    s.name_ = path.string();
    s.baseDir_ = fs::absolute(path).parent_path();
    s.sourcePath_ = path;
    return s;
  }
  static PyScene fromToml(const std::string& text, const std::string& name,
                          const fs::path& baseDir) {
    PyScene s;
    s.text_ = text;
    s.name_ = name;
    s.baseDir_ = baseDir;
    s.resolve();
    return s;
  }

  // The scene as the CLI would read `text` with these --set overrides, after `first` (what a
  // command sets before the user's --set, e.g. tools::compareOverrides()).
  scene::Scene resolve(const std::vector<scene::Override>& first = {}) const {
    std::vector<scene::Override> all = first;
    all.insert(all.end(), overrides_.begin(), overrides_.end());
    return resolveWith(all, dataReplaced_, memory_);
  }

  // Applies overrides in order, as repeated --set does; all or nothing.
  void set(const std::vector<std::pair<std::string, std::string>>& assignments) {
    std::vector<scene::Override> next = overrides_;
    for (const auto& [key, value] : assignments) add(next, {key, value});
    const scene::Scene resolved = resolveWith(next, dataReplaced_, memory_);
    overrides_ = std::move(next);
    // Another data source set by key replaces the arrays too: they are released, not kept
    // for a later data.source = "memory".
    if (resolved.data.source != scene::DataSourceKind::Memory) memory_.reset();
  }

  // set_grid / set_points: the arrays become the data, with `assignments` (source = "memory",
  // spacing, origin, time keys) replacing the text's [data] table and every data.* override.
  void replaceData(const MemoryFieldHandle& field,
                   const std::vector<std::pair<std::string, std::string>>& assignments) {
    std::vector<scene::Override> next;
    for (const scene::Override& o : overrides_)
      if (o.key.rfind("data.", 0) != 0) next.push_back(o);
    for (const auto& [key, value] : assignments) add(next, {key, value});
    resolveWith(next, true, field.field);
    overrides_ = std::move(next);
    dataReplaced_ = true;
    memory_ = field.field;
  }

  const std::vector<scene::Override>& overrides() const { return overrides_; }
  const std::string& name() const { return name_; }
  const std::shared_ptr<const scene::MemoryField>& memory() const { return memory_; }

 private:
  // A later override of a key replaces an earlier one (the parser would apply both in order
  // with the same result); the list stays as short as the keys set.
  static void add(std::vector<scene::Override>& list, scene::Override o) {
    std::erase_if(list, [&](const scene::Override& old) { return old.key == o.key; });
    list.push_back(std::move(o));
  }

  scene::Scene resolveWith(const std::vector<scene::Override>& overrides, bool dataReplaced,
                           const std::shared_ptr<const scene::MemoryField>& memory) const {
    const std::string text = dataReplaced ? withoutDataTable(text_, name_) : text_;
    scene::Scene s = scene::parseScene(text, name_, overrides, baseDir_);
    s.sourcePath = sourcePath_;
    if (memory && s.data.source == scene::DataSourceKind::Memory) {
      s.data.memory.field = memory;
      s.data.memory.given = memory->description();
    }
    return s;
  }

  std::string text_;
  std::string name_;
  fs::path baseDir_;
  fs::path sourcePath_;
  std::vector<scene::Override> overrides_;
  bool dataReplaced_ = false;
  std::shared_ptr<const scene::MemoryField> memory_;
};

// ------------------------------------------------------------------------------ arrays

// What one argument allows, for its checks and messages.
struct ArraySpec {
  std::string arg;       // "vectors", "scalars['p']"
  std::size_t stepRank;  // rank of one timestep's array
  bool vectorAxis;       // the last axis has 3 entries
  std::string allowed;   // "allowed: ..."
};

std::string shapeText(const std::vector<py::ssize_t>& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

[[noreturn]] void valueError(const std::string& message) {
  throw py::value_error(message);
}

// One argument, split into timesteps.
struct Steps {
  std::vector<scene::MemoryArray> steps;
  std::vector<py::ssize_t> stepShape;            // of timestep 0
  std::vector<std::vector<py::ssize_t>> shapes;  // each timestep's
  bool timed = false;                            // a time axis or a list: one entry per timestep
  std::vector<std::uintptr_t> addresses;         // where each step's floats are (tests: zero-copy)
};

// A timestep's elements as floats in C order: borrowed when they already are float32 in this
// machine's byte order, C-contiguous and aligned; otherwise gathered once, float64 narrowed
// with static_cast<float> as the file readers narrow it (NaN and Inf stay what they are).
scene::MemoryArray floatsOf(const py::array& a, const char* base,
                            const std::vector<py::ssize_t>& shape,
                            const std::vector<py::ssize_t>& strides,
                            const std::shared_ptr<const void>& owner) {
  const py::dtype dt = a.dtype();
  const bool f32 = dt.itemsize() == sizeof(float);
  const char order = dt.attr("byteorder").cast<std::string>().front();
  const bool swapped = order == (std::endian::native == std::endian::little ? '>' : '<');
  std::size_t count = 1;
  for (const py::ssize_t n : shape) count *= static_cast<std::size_t>(n);
  bool contiguous = true;
  py::ssize_t expect = static_cast<py::ssize_t>(sizeof(float));
  for (std::size_t i = shape.size(); i-- > 0;) {
    if (shape[i] != 1 && strides[i] != expect) contiguous = false;
    expect *= shape[i];
  }
  const bool aligned = reinterpret_cast<std::uintptr_t>(base) % alignof(float) == 0;
  if (f32 && !swapped && contiguous && aligned)
    return {reinterpret_cast<const float*>(base), count, owner};

  std::vector<float> out;
  out.reserve(count);
  std::vector<py::ssize_t> at(shape.size(), 0);
  const char* p = base;
  for (std::size_t n = 0; n < count; ++n) {
    if (f32) {
      std::uint32_t bits = 0;
      std::memcpy(&bits, p, sizeof bits);
      if (swapped) bits = __builtin_bswap32(bits);
      out.push_back(std::bit_cast<float>(bits));
    } else {
      std::uint64_t bits = 0;
      std::memcpy(&bits, p, sizeof bits);
      if (swapped) bits = __builtin_bswap64(bits);
      out.push_back(static_cast<float>(std::bit_cast<double>(bits)));
    }
    // Odometer over the indices, last axis fastest (C order).
    for (std::size_t i = shape.size(); i-- > 0;) {
      p += strides[i];
      if (++at[i] < shape[i]) break;
      p -= strides[i] * shape[i];
      at[i] = 0;
    }
  }
  return scene::MemoryArray::owning(std::move(out));
}

// A NumPy array of float32 / float64 (anything array-like is converted with numpy.asarray).
py::array asFloatArray(py::handle obj, const std::string& arg) {
  py::array a = py::module_::import("numpy").attr("asarray")(obj);
  const py::dtype dt = a.dtype();
  if (dt.kind() != 'f' || (dt.itemsize() != 4 && dt.itemsize() != 8))
    valueError(arg + ": dtype " + py::str(static_cast<const py::handle&>(dt)).cast<std::string>() +
               " " +
               "is not supported; allowed: float32 or float64 (either byte order); convert "
               "with .astype(numpy.float32)");
  return a;
}

// The references that keep borrowed arrays alive; released with the GIL held, from whichever
// thread drops the last one.
std::shared_ptr<const void> keepAlive(const py::array& a) {
  auto* held = new py::object(a);
  return std::shared_ptr<const void>(held, [](const void* p) {
    py::gil_scoped_acquire gil;
    delete static_cast<const py::object*>(p);
  });
}

void addStep(Steps& out, const py::array& a, const char* base, std::vector<py::ssize_t> shape,
             std::vector<py::ssize_t> strides, const std::shared_ptr<const void>& owner) {
  scene::MemoryArray m = floatsOf(a, base, shape, strides, owner);
  out.addresses.push_back(reinterpret_cast<std::uintptr_t>(m.data));
  out.steps.push_back(std::move(m));
  out.shapes.push_back(std::move(shape));
}

// `shape`: one timestep's; `whole`: the argument's, as the message names it.
void checkStepShape(const std::vector<py::ssize_t>& shape, const std::vector<py::ssize_t>& whole,
                    const ArraySpec& spec, const std::string& what) {
  const bool rankOk = shape.size() == spec.stepRank;
  const bool lastOk = !spec.vectorAxis || (!shape.empty() && shape.back() == 3);
  if (!rankOk || !lastOk) valueError(what + ": shape " + shapeText(whole) + "; " + spec.allowed);
  for (const py::ssize_t n : whole)
    if (n < 1)
      valueError(what + ": shape " + shapeText(whole) +
                 " is empty; every extent must be at least 1");
}

// `obj`: one timestep's array (rank stepRank), a time axis in front (rank stepRank + 1), or a
// list / tuple of NumPy arrays, one per timestep.
Steps stepsOf(py::handle obj, const ArraySpec& spec) {
  Steps out;
  const bool list =
      (py::isinstance<py::list>(obj) || py::isinstance<py::tuple>(obj)) && py::len(obj) > 0;
  bool allArrays = list;
  if (list)
    for (py::handle item : obj) allArrays = allArrays && py::isinstance<py::array>(item);
  if (allArrays) {
    out.timed = true;
    std::size_t k = 0;
    for (py::handle item : obj) {
      const std::string what = spec.arg + "[" + std::to_string(k++) + "]";
      const py::array a = asFloatArray(item, what);
      const std::vector<py::ssize_t> shape(a.shape(), a.shape() + a.ndim());
      checkStepShape(shape, shape, spec, what);
      addStep(out, a, static_cast<const char*>(a.data()), shape,
              std::vector<py::ssize_t>(a.strides(), a.strides() + a.ndim()), keepAlive(a));
    }
    out.stepShape = out.shapes.front();
    return out;
  }
  const py::array a = asFloatArray(obj, spec.arg);
  const std::vector<py::ssize_t> shape(a.shape(), a.shape() + a.ndim());
  const std::vector<py::ssize_t> strides(a.strides(), a.strides() + a.ndim());
  const std::shared_ptr<const void> owner = keepAlive(a);
  if (shape.size() == spec.stepRank + 1) {
    out.timed = true;
    const std::vector<py::ssize_t> step(shape.begin() + 1, shape.end());
    checkStepShape(step, shape, spec, spec.arg);
    for (py::ssize_t k = 0; k < shape[0]; ++k)
      addStep(out, a, static_cast<const char*>(a.data()) + k * strides[0], step,
              std::vector<py::ssize_t>(strides.begin() + 1, strides.end()), owner);
  } else {
    checkStepShape(shape, shape, spec, spec.arg);
    addStep(out, a, static_cast<const char*>(a.data()), shape, strides, owner);
  }
  out.stepShape = out.shapes.front();
  return out;
}

// The number of timesteps of the arguments that have one per timestep (1 when none has).
std::size_t timestepCount(const std::vector<std::pair<std::string, const Steps*>>& args) {
  std::size_t count = 1;
  std::string first;
  for (const auto& [name, steps] : args) {
    if (!steps->timed) continue;
    if (first.empty()) {
      count = steps->steps.size();
      first = name;
    } else if (steps->steps.size() != count) {
      valueError(name + ": " + std::to_string(steps->steps.size()) + " timesteps, but " + first +
                 " has " + std::to_string(count) +
                 "; allowed: the same number of timesteps, or one array for all of them");
    }
  }
  return count;
}

const scene::MemoryArray& stepAt(const Steps& s, std::size_t k) {
  return s.timed ? s.steps[k] : s.steps.front();
}
const std::vector<py::ssize_t>& shapeAt(const Steps& s, std::size_t k) {
  return s.timed ? s.shapes[k] : s.shapes.front();
}

struct NamedSteps {
  std::string name;
  Steps steps;
};

std::vector<NamedSteps> scalarSteps(const py::object& scalars, std::size_t stepRank,
                                    const std::string& allowed) {
  std::vector<NamedSteps> out;
  if (scalars.is_none()) return out;
  if (!py::isinstance<py::dict>(scalars))
    valueError("scalars: expected a dict of name: array, found " +
               py::str(py::type::of(scalars).attr("__name__")).cast<std::string>());
  for (auto [key, value] : scalars.cast<py::dict>()) {
    if (!py::isinstance<py::str>(key)) valueError("scalars: the names must be strings");
    const std::string name = key.cast<std::string>();
    if (name.empty()) valueError("scalars: a name is empty");
    out.push_back({name, stepsOf(value, {"scalars['" + name + "']", stepRank, false, allowed})});
  }
  return out;
}

py::dict addressesOf(const std::vector<std::pair<std::string, const Steps*>>& args) {
  py::dict d;
  for (const auto& [name, steps] : args) d[py::str(name)] = steps->addresses;
  return d;
}

struct BuiltField {
  MemoryFieldHandle handle;
  py::dict addresses;
};

BuiltField gridField(const py::object& vectors, const py::object& scalars) {
  const Steps v =
      stepsOf(vectors, {"vectors", 4, true,
                        "allowed: (nz, ny, nx, 3) for one timestep, (nt, nz, ny, nx, 3) for nt "
                        "timesteps, or a list of (nz, ny, nx, 3) arrays, one per timestep"});
  const std::vector<NamedSteps> s = scalarSteps(
      scalars, 3,
      "allowed: (nz, ny, nx) for every timestep, (nt, nz, ny, nx), or a list of (nz, ny, nx) "
      "arrays, one per timestep");
  std::vector<std::pair<std::string, const Steps*>> args{{"vectors", &v}};
  for (const NamedSteps& n : s) args.emplace_back("scalars['" + n.name + "']", &n.steps);
  const std::size_t count = timestepCount(args);
  const std::vector<py::ssize_t> grid(v.stepShape.begin(), v.stepShape.begin() + 3);
  for (std::size_t k = 0; k < v.shapes.size(); ++k)
    if (v.shapes[k] != v.stepShape)
      valueError("vectors[" + std::to_string(k) + "]: shape " + shapeText(v.shapes[k]) +
                 ", but vectors[0] has shape " + shapeText(v.stepShape) +
                 "; every timestep of a grid has the same shape");
  for (const NamedSteps& n : s)
    for (std::size_t k = 0; k < n.steps.shapes.size(); ++k)
      if (n.steps.shapes[k] != grid)
        valueError("scalars['" + n.name + "']: shape " + shapeText(n.steps.shapes[k]) +
                   " does not match the grid of vectors " + shapeText(grid) + " (nz, ny, nx)");
  std::vector<scene::MemoryTimestep> steps(count);
  for (std::size_t k = 0; k < count; ++k) {
    steps[k].vectors = stepAt(v, k);
    for (const NamedSteps& n : s) steps[k].scalars.push_back({n.name, stepAt(n.steps, k)});
  }
  const glm::ivec3 dims(static_cast<int>(grid[2]), static_cast<int>(grid[1]),
                        static_cast<int>(grid[0]));
  return {{scene::MemoryField::grid(dims, std::move(steps))}, addressesOf(args)};
}

BuiltField pointsField(const py::object& positions, const py::object& vectors,
                       const py::object& scalars) {
  const std::string allowed =
      "allowed: (N, 3) for one timestep (or for all of them), (nt, N, 3) for nt timesteps, or "
      "a list of (N, 3) arrays, one per timestep";
  const Steps p = stepsOf(positions, {"positions", 2, true, allowed});
  const Steps v = stepsOf(vectors, {"vectors", 2, true, allowed});
  const std::vector<NamedSteps> s = scalarSteps(
      scalars, 1,
      "allowed: (N,) for every timestep, (nt, N), or a list of (N,) arrays, one per timestep");
  std::vector<std::pair<std::string, const Steps*>> args{{"positions", &p}, {"vectors", &v}};
  for (const NamedSteps& n : s) args.emplace_back("scalars['" + n.name + "']", &n.steps);
  const std::size_t count = timestepCount(args);
  std::vector<scene::MemoryTimestep> steps(count);
  for (std::size_t k = 0; k < count; ++k) {
    const py::ssize_t n = shapeAt(p, k)[0];
    const std::string at = count > 1 ? " in timestep " + std::to_string(k) : "";
    if (shapeAt(v, k)[0] != n)
      valueError("vectors: " + std::to_string(shapeAt(v, k)[0]) + " points" + at +
                 ", but positions has " + std::to_string(n) + "; allowed: one vector per point");
    for (const NamedSteps& sc : s)
      if (shapeAt(sc.steps, k)[0] != n)
        valueError("scalars['" + sc.name + "']: " + std::to_string(shapeAt(sc.steps, k)[0]) +
                   " values" + at + ", but positions has " + std::to_string(n) +
                   " points; allowed: one value per point");
    steps[k].positions = stepAt(p, k);
    steps[k].vectors = stepAt(v, k);
    for (const NamedSteps& sc : s) steps[k].scalars.push_back({sc.name, stepAt(sc.steps, k)});
  }
  return {{scene::MemoryField::points(std::move(steps))}, addressesOf(args)};
}

// ------------------------------------------------------------------------------ rendering

// Which command's file an Image's save() writes.
enum class ImageKind { Render, Preview, Report };

struct PyImage {
  ImageKind kind = ImageKind::Render;
  std::shared_ptr<const tracer::ImageFilm> film;
  scene::Scene resolved;  // the arrays dropped: an image does not keep its data alive
  std::vector<std::pair<std::string, std::string>> extraMetadata;  // e.g. the preview's renderer
  tracer::RenderStats stats;
  double bvhSeconds = 0.0;
  std::vector<std::string> warnings;
  py::object rgb, alpha, aov;

  tracer::ImageMetadata metadataOf(const frame::PreparedFrame& frame) const {
    tracer::ImageMetadata m = tracer::metadataFor(frame);
    m.extra.insert(m.extra.end(), extraMetadata.begin(), extraMetadata.end());
    return m;
  }

  // Writes the image as the command that made it would (`glyphtrace render -o path`, `preview
  // --offscreen path`, `compare -o path`): the same pixels, writer, options and metadata (the
  // resolved scene names the file it was written to, as the CLI's does).
  void save(const std::optional<fs::path>& path) const {
    scene::Scene out = resolved;
    if (path) out.output.file = fs::absolute(*path);
    const fs::path target = out.output.file;
    py::gil_scoped_release nogil;
    tracer::checkOutputWritable(target);
    const bool legendFiles = kind == ImageKind::Render && out.colorbar.enabled;
    if (legendFiles && out.colorbar.svg) scene::checkFileWritable(*out.colorbar.svg);
    if (legendFiles && out.colorbar.pdf) scene::checkFileWritable(*out.colorbar.pdf);
    frame::PreparedFrame frame;
    frame.resolved = out;
    tracer::OutputOptions options;
    switch (kind) {
      case ImageKind::Render:
        tracer::resolvePixelType(tracer::formatForPath(target), out.output.pixelType);
        options = tracer::outputOptionsFor(out, out.output.tileSize);
        break;
      case ImageKind::Preview:
        tracer::resolvePixelType(tracer::formatForPath(target), out.output.pixelType);
        options = tools::previewOutputOptions(out);
        break;
      case ImageKind::Report:
        options = tools::reportOutputOptions(target);
        break;
    }
    tracer::writeImage(target, *film, options, metadataOf(frame));
    if (legendFiles) tracer::writeColorbarFiles(frame);
  }

  py::dict metadata() const {
    frame::PreparedFrame frame;
    frame.resolved = resolved;
    const tracer::ImageMetadata m = metadataOf(frame);
    py::dict d;
    d["version"] = m.version;
    d["scene_sha256"] = m.sceneSha256;
    d["scene"] = m.resolvedScene;
    d["seed"] = m.seed;
    if (m.timestamp) d["timestamp"] = *m.timestamp;
    for (const auto& [k, v] : m.extra) d[py::str(k)] = v;
    return d;
  }

  // PNG bytes for Jupyter: the image as a default PNG of the same scene (8-bit sRGB) through
  // the same writer, via a temporary file.
  py::bytes png() const {
    PyImage copy = *this;
    copy.resolved.output.pixelType = scene::PixelType::Auto;
    copy.resolved.output.tiled = false;
    copy.resolved.colorbar.svg.reset();
    copy.resolved.colorbar.pdf.reset();
    static std::atomic<int> counter{0};
    const fs::path tmp =
        fs::temp_directory_path() / ("glyphtrace-repr-" + std::to_string(::getpid()) + "-" +
                                     std::to_string(counter++) + ".png");
    copy.save(tmp);
    std::ifstream in(tmp, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::error_code ec;
    fs::remove(tmp, ec);
    return py::bytes(bytes);
  }
};

void fillArrays(PyImage& img) {
  const tracer::ImageFilm& f = *img.film;
  const auto h = static_cast<py::ssize_t>(f.height());
  const auto w = static_cast<py::ssize_t>(f.width());
  py::array_t<float> rgb({h, w, py::ssize_t{3}});
  py::array_t<float> alpha({h, w});
  py::array_t<float> depth({h, w});
  py::array_t<float> normal({h, w, py::ssize_t{3}});
  py::array_t<float> ao({h, w});
  py::array_t<std::uint32_t> id({h, w});
  auto r = rgb.mutable_unchecked<3>();
  auto a = alpha.mutable_unchecked<2>();
  auto d = depth.mutable_unchecked<2>();
  auto n = normal.mutable_unchecked<3>();
  auto o = ao.mutable_unchecked<2>();
  auto i = id.mutable_unchecked<2>();
  for (py::ssize_t y = 0; y < h; ++y) {
    for (py::ssize_t x = 0; x < w; ++x) {
      const tracer::PixelResult& p = f.at(static_cast<int>(x), static_cast<int>(y));
      for (int c = 0; c < 3; ++c) {
        r(y, x, c) = p.rgba[c];
        n(y, x, c) = p.normal[c];
      }
      a(y, x) = p.rgba.a;
      d(y, x) = p.depth;
      o(y, x) = p.ao;
      i(y, x) = p.id;
    }
  }
  img.rgb = rgb;
  img.alpha = alpha;
  py::dict aov;
  aov["depth"] = depth;
  aov["normal"] = normal;
  aov["ao"] = ao;
  aov["id"] = id;
  img.aov = aov;
}

// What a worker reports to the waiting thread.
struct WorkerControl {
  std::atomic<bool> cancel{false};
  std::atomic<std::size_t> tilesDone{0};
  std::atomic<std::size_t> tilesTotal{0};
  // For tracer::RenderControl::progress.
  void update(const tracer::RenderProgress& p) {
    tilesTotal = p.tilesTotal;
    tilesDone = p.tilesDone;
  }
};

// Runs `work(control)` on a worker thread while this thread (holding the GIL between waits)
// watches for Ctrl-C and reports progress; rethrows the worker's exception, or the Python one
// (KeyboardInterrupt, or the progress callback's) after the worker has stopped and is joined.
template <class Work>
void runInterruptibly(const py::object& progress, Work&& work) {
  WorkerControl control;
  std::mutex mutex;
  std::condition_variable finishedChanged;
  bool finished = false;
  std::exception_ptr failure;

  std::thread worker([&] {
    try {
      work(control);
    } catch (...) {
      failure = std::current_exception();
    }
    const std::lock_guard lock(mutex);
    finished = true;
    finishedChanged.notify_all();
  });

  std::optional<py::error_already_set> pythonError;  // Ctrl-C, or the progress callback's
  std::size_t reported = SIZE_MAX;
  const auto report = [&] {
    if (progress.is_none() || pythonError) return;
    const std::size_t done = control.tilesDone;
    if (done == reported || control.tilesTotal == 0) return;
    reported = done;
    try {
      progress(done, control.tilesTotal.load());
    } catch (py::error_already_set& e) {
      pythonError.emplace(std::move(e));
      control.cancel = true;
    }
  };
  while (true) {
    {
      py::gil_scoped_release nogil;
      std::unique_lock lock(mutex);
      if (finishedChanged.wait_for(lock, kPollInterval, [&] { return finished; })) break;
    }
    if (!pythonError && PyErr_CheckSignals() != 0) {
      pythonError.emplace();  // takes the pending KeyboardInterrupt (or a handler's exception)
      control.cancel = true;
    }
    report();
  }
  {
    py::gil_scoped_release nogil;
    worker.join();
  }
  if (pythonError) throw std::move(*pythonError);
  if (failure) std::rethrow_exception(failure);
  report();  // the last tiles, which may have finished since the last look
  if (pythonError) throw std::move(*pythonError);
}

void checkThreads(std::optional<int> threads) {
  if (threads && *threads < 1)
    valueError("threads: " + std::to_string(*threads) +
               "; allowed: None (every core) or a count >= 1");
}

void checkSupersample(int supersample) {
  if (supersample < 1 || supersample > tools::kMaxSupersample)
    valueError("supersample: " + std::to_string(supersample) + "; allowed: 1 to " +
               std::to_string(tools::kMaxSupersample) + " (K x K samples per pixel)");
}

// An Image of `film` and the frame's resolved scene, without the arrays.
PyImage imageOf(ImageKind kind, std::unique_ptr<tracer::ImageFilm> film, scene::Scene resolved) {
  PyImage img;
  img.kind = kind;
  img.film = std::shared_ptr<const tracer::ImageFilm>(std::move(film));
  img.resolved = std::move(resolved);
  img.resolved.data.memory.field.reset();
  return img;
}

PyImage render(const PyScene& pyScene, std::optional<int> threads, const py::object& progress) {
  checkThreads(threads);
  const scene::Scene resolved = pyScene.resolve();
  tracer::RenderResult result;
  scene::Scene frameScene;
  runInterruptibly(progress, [&](WorkerControl& c) {
    frame::FrameSequence sequence(resolved);
    frame::PreparedFrame frame = sequence.prepare();
    tracer::RenderControl control;
    control.threads = threads.value_or(0);
    control.aovs = true;  // the Image offers them; the colour does not depend on it
    control.cancel = &c.cancel;
    control.progress = [&c](const tracer::RenderProgress& p) { c.update(p); };
    result = tracer::renderFrame(frame, control);
    frameScene = std::move(frame.resolved);
  });
  PyImage img = imageOf(ImageKind::Render, std::move(result.film), std::move(frameScene));
  img.stats = result.stats;
  img.bvhSeconds = result.bvhSeconds;
  img.warnings = result.warnings;
  fillArrays(img);
  return img;
}

// `glyphtrace preview --offscreen`: one frame of the GL preview, headless (EGL). Not
// interruptible: a GL frame takes a fraction of a second.
PyImage previewImage(const PyScene& pyScene, int supersample) {
  checkSupersample(supersample);
  const scene::Scene resolved = pyScene.resolve();
  std::unique_ptr<tracer::ImageFilm> film;
  scene::Scene frameScene;
  std::string renderer;
  double seconds = 0.0;
  {
    py::gil_scoped_release nogil;
    const auto start = std::chrono::steady_clock::now();
    frame::PreparedFrame frame = frame::prepareFrame(resolved);
    const preview::HeadlessContext gl;
    tools::OffscreenPreview p = tools::renderOffscreenPreview(frame, supersample, gl);
    film = std::make_unique<tracer::ImageFilm>(std::move(p.film));
    renderer = std::move(p.renderer);
    frameScene = std::move(frame.resolved);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  PyImage img = imageOf(ImageKind::Preview, std::move(film), std::move(frameScene));
  img.extraMetadata.emplace_back("renderer", renderer);
  img.stats.seconds = seconds;
  fillArrays(img);
  return img;
}

// `glyphtrace compare`: (metrics as toJson writes them, parsed by Python's json; the report).
// The tracer's half is interruptible and reports progress, as render() is.
py::tuple compareScene(const PyScene& pyScene, int supersample, int bins, bool times,
                       std::optional<int> threads, const py::object& progress) {
  checkSupersample(supersample);
  if (bins < 1 || bins > tools::kMaxDepthBins)
    valueError("bins: " + std::to_string(bins) + "; allowed: 1 to " +
               std::to_string(tools::kMaxDepthBins));
  checkThreads(threads);
  const scene::Scene resolved = pyScene.resolve(tools::compareOverrides());
  tools::checkTrueAo(resolved);
  std::string json, renderer;
  tools::ComparisonFigure figure;
  scene::Scene frameScene;
  runInterruptibly(progress, [&](WorkerControl& c) {
    frame::PreparedFrame frame = frame::prepareFrame(resolved);
    const preview::HeadlessContext gl;  // current on this (the worker) thread
    tracer::RenderControl control;
    control.threads = threads.value_or(0);
    control.cancel = &c.cancel;
    control.progress = [&c](const tracer::RenderProgress& p) { c.update(p); };
    const tools::OcclusionRenders renders = tools::renderOcclusionPair(frame, supersample, control);
    if (c.cancel) return;  // the traced half is incomplete; the caller raises
    tools::OcclusionMetrics metrics = tools::compareOcclusion(renders, bins);
    metrics.scene = pyScene.name();
    figure = tools::comparisonFigure(renders, metrics, times);
    json = tools::toJson(metrics);
    renderer = tools::reportRenderer(gl);
    frameScene = std::move(frame.resolved);
  });
  PyImage img = imageOf(ImageKind::Report, std::move(figure.film), std::move(frameScene));
  img.extraMetadata.emplace_back("renderer", renderer);
  img.warnings = std::move(figure.warnings);
  fillArrays(img);
  py::object metrics = py::module_::import("json").attr("loads")(json);
  return py::make_tuple(metrics, img);
}

}  // namespace
}  // namespace gt::python

PYBIND11_MODULE(_glyphtrace, m) {
  using namespace gt;
  using namespace gt::python;
  m.doc() = "glyphtrace's C++ core; use the glyphtrace package (docs/python.md)";
  m.attr("__version__") = kVersion;

  gSceneErrorType = py::reinterpret_borrow<py::object>(
      PyErr_NewExceptionWithDoc("glyphtrace.SceneError",
                                "A scene key or value that the scene format does not allow. "
                                "The message is the CLI's; .file, .line, .column and .key say "
                                "where (None where there is no such thing).",
                                PyExc_ValueError, nullptr));
  gDataErrorType = py::reinterpret_borrow<py::object>(PyErr_NewExceptionWithDoc(
      "glyphtrace.DataError", "The data of a scene cannot be read (a missing or bad file).",
      PyExc_ValueError, nullptr));
  m.attr("SceneError") = gSceneErrorType;
  m.attr("DataError") = gDataErrorType;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const scene::SceneError& e) {
      raiseSceneError(e);
    } catch (const scene::DataError& e) {
      PyErr_SetString(gDataErrorType.ptr(), e.what());
    } catch (const scene::OutputError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });
  // Dropped before the interpreter finalises (the module's globals would outlive it).
  py::module_::import("atexit").attr("register")(py::cpp_function([] {
    gSceneErrorType = py::object();
    gDataErrorType = py::object();
  }));

  py::class_<MemoryFieldHandle>(m, "_MemoryField")
      .def_property_readonly("description",
                             [](const MemoryFieldHandle& h) { return h.field->description(); })
      .def_property_readonly("timesteps",
                             [](const MemoryFieldHandle& h) { return h.field->timestepCount(); });
  // Returns (field, addresses): where each argument's timesteps are read from, for the tests
  // that check which arrays are borrowed rather than copied.
  m.def(
      "_grid_field",
      [](const py::object& vectors, const py::object& scalars) {
        BuiltField b = gridField(vectors, scalars);
        return py::make_tuple(b.handle, b.addresses);
      },
      py::arg("vectors"), py::arg("scalars") = py::none());
  m.def(
      "_points_field",
      [](const py::object& positions, const py::object& vectors, const py::object& scalars) {
        BuiltField b = pointsField(positions, vectors, scalars);
        return py::make_tuple(b.handle, b.addresses);
      },
      py::arg("positions"), py::arg("vectors"), py::arg("scalars") = py::none());

  // Every key of the schema (scene/scene_schema.h), the table the parser reads: what keys(),
  // tab completion and glyphtrace.schema() list.
  m.def("_schema", [] {
    py::list out;
    for (const scene::SectionDoc& section : scene::schemaDocs())
      for (const scene::KeyDoc& key : section.keys) {
        py::dict row;
        row["key"] = section.path.empty() ? key.name : section.path + "." + key.name;
        row["section"] = section.heading;
        row["section_id"] = section.id;
        row["type"] = key.type;
        row["default"] = key.defaultText;
        row["allowed"] = key.allowedText;
        row["doc"] = key.doc;
        row["choices"] = key.choices;
        out.append(row);
      }
    return out;
  });

  py::class_<PyScene>(m, "_Scene")
      .def_static("load", &PyScene::load, py::arg("path"))
      .def_static("from_toml", &PyScene::fromToml, py::arg("text"), py::arg("name"),
                  py::arg("base_dir"))
      .def("set", &PyScene::set, py::arg("assignments"))
      .def("replace_data", &PyScene::replaceData, py::arg("field"), py::arg("assignments"))
      .def("to_toml", [](const PyScene& s) { return scene::toToml(s.resolve()); })
      .def_property_readonly("name", &PyScene::name)
      .def_property_readonly("overrides",
                             [](const PyScene& s) {
                               std::vector<std::pair<std::string, std::string>> out;
                               for (const scene::Override& o : s.overrides())
                                 out.emplace_back(o.key, o.value);
                               return out;
                             })
      .def_property_readonly("memory", [](const PyScene& s) -> py::object {
        if (!s.memory()) return py::none();
        return py::cast(MemoryFieldHandle{s.memory()});
      });

  py::class_<PyImage>(m, "Image", "A rendered image: glyphtrace.render(scene) returns one.")
      .def_readonly("rgb", &PyImage::rgb, "(H, W, 3) float32: linear RGB, premultiplied by alpha")
      .def_readonly("alpha", &PyImage::alpha, "(H, W) float32: coverage, 1 = opaque")
      .def_readonly("aov", &PyImage::aov,
                    "dict: depth (H, W) float32 (inf: no hit), normal (H, W, 3) float32, ao "
                    "(H, W) float32 (1 = unoccluded), id (H, W) uint32 (4294967295: background)")
      .def_property_readonly("metadata", &PyImage::metadata,
                             "dict: what save() writes into the file (resolved scene, hashes)")
      .def_property_readonly("width", [](const PyImage& i) { return i.film->width(); })
      .def_property_readonly("height", [](const PyImage& i) { return i.film->height(); })
      .def_property_readonly("stats",
                             [](const PyImage& i) {
                               py::dict d;
                               d["rays"] = i.stats.rays;
                               d["seconds"] = i.stats.seconds;
                               d["bvh_seconds"] = i.bvhSeconds;
                               d["warnings"] = i.warnings;
                               return d;
                             })
      .def("save", &PyImage::save, py::arg("path") = py::none(),
           "Writes the image file that `glyphtrace render -o PATH` writes for the same scene "
           "(PNG, TIFF or EXR by extension); without a path, to the scene's output.file.")
      .def("_repr_png_", &PyImage::png)
      .def("__repr__", [](const PyImage& i) {
        return "<glyphtrace.Image " + std::to_string(i.film->width()) + "x" +
               std::to_string(i.film->height()) + ">";
      });

  m.def("_render", &render, py::arg("scene"), py::arg("threads") = py::none(),
        py::arg("progress") = py::none());
  m.def("_preview", &previewImage, py::arg("scene"),
        py::arg("supersample") = tools::PreviewOptions{}.supersample);
  m.def("_compare", &compareScene, py::arg("scene"),
        py::arg("supersample") = tools::CompareOptions{}.supersample,
        py::arg("bins") = tools::CompareOptions{}.bins,
        py::arg("times") = tools::CompareOptions{}.times, py::arg("threads") = py::none(),
        py::arg("progress") = py::none());
}
