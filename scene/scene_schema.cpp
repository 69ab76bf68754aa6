// The rows of every scene section (scene_schema.h says who reads them). Each row's `doc` is the
// meaning column of docs/scene-format.md, which is generated from here.
#include "scene/scene_schema.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <string>
#include <system_error>

#include "materials/colormap.h"
#include "scene/filter_chain.h"
#include "scene/visibility_functions.h"

namespace gt::scene {

std::string formatNumber(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::array<char, 32> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return ec == std::errc{} ? std::string(buf.data(), end) : std::to_string(v);
}

bool Interval::bounded() const {
  return std::isfinite(lo) || std::isfinite(hi);
}
bool Interval::twoSided() const {
  return std::isfinite(lo) && std::isfinite(hi);
}
std::string Interval::describe() const {
  if (!bounded()) return "any finite number";
  if (!std::isfinite(hi)) return (loOpen ? "> " : ">= ") + formatNumber(lo);
  if (!std::isfinite(lo)) return (hiOpen ? "< " : "<= ") + formatNumber(hi);
  return (loOpen ? "(" : "[") + formatNumber(lo) + ", " + formatNumber(hi) + (hiOpen ? ")" : "]");
}
std::string Interval::describeEach(std::size_t count) const {
  const std::string n = std::to_string(count);
  if (!bounded()) return n + " finite numbers";
  return n + " numbers, each " + (twoSided() ? "in " : "") + describe();
}

std::string IntRange::describe() const {
  if (lo == hi) return std::to_string(lo);
  if (hi == kInt64Max) return ">= " + std::to_string(lo);
  return "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

namespace {

// ------------------------------------------------------------------------------ limits
// Each limit is ours unless a section number says otherwise: wide enough for any real scene,
// narrow enough to catch a slipped digit.
constexpr IntRange kCameraSamples{1, 65536};
constexpr IntRange kTileSize{1, 4096};
constexpr IntRange kAoSamples{0, 4096};
constexpr IntRange kAoMinSamples{1, kAoSamples.hi};
// A visibility lies in [0, 1], so one ray's standard deviation is at most 1/2: a larger target
// error is met by any single ray.
constexpr double kMaxAoError = 0.5;
constexpr IntRange kSsaoSamples{1, 256};
constexpr double kMaxFilterRadius = 8.0;
constexpr double kHalfTurn = 180.0;  // degrees
constexpr double kFullTurn = 360.0;
constexpr double kRightAngle = 90.0;
// Ambient, Ka, Kd, Ks: the thesis values are all below 1; 4 leaves room to experiment.
constexpr double kMaxCoefficient = 4.0;
constexpr double kMaxLightIntensity = 16.0;
constexpr double kMaxJitter = 0.5;  // of a cell: neighbouring glyphs can meet but never swap
// Widest halo: ten glyph sizes or a thousand pixels are already far past any useful outline.
constexpr double kMaxHaloWidth = 1000.0;
constexpr double kMaxLatticeDensity = 1e6;
// Noise offsets of more than a few texels smear the occlusion instead of dithering it.
constexpr double kMaxSsaoNoise = 4.0;

std::vector<std::string> colormapNames() {
  return materials::Colormap::names();
}

constexpr std::string_view kPatternAllowed =
    "a path (relative to the scene file) with at most one `%d`/`%i`/`%u` conversion (flags and "
    "width allowed); `%%` is a percent sign";
constexpr std::string_view kColorRangeDoc =
    "Values of the colouring quantity mapped to the ends of `colormap`.";

// Rows that several sections share, spelt once.
Key componentsKey() {
  return {.name = "components",
          .integers = kComponentCounts,
          .allowed = "1 (a scalar volume) or 3 (vectors)",
          .doc = "3: vectors; 1: a scalar volume."};
}
Key spacingKey() {
  return {.name = "spacing",
          .range = kPositive,
          .doc = "Distance between grid points along x, y, z (the file has no geometry)."};
}
Key originKey() {
  return {.name = "origin", .range = kAnyFinite, .doc = "Position of grid point (0, 0, 0)."};
}
Key colorRangeKey(std::string_view unsetMeans) {
  return {.name = "color_range",
          .range = kAnyFinite,
          .allowed = "`lo < hi`",
          .unsetMeans = unsetMeans,
          .increasing = true,
          .doc = kColorRangeDoc};
}
Key opacityKey(std::string_view doc) {
  return {.name = "opacity", .range = openClosed(0.0, 1.0), .doc = doc};
}
Key contextTextureKey() {
  return {.name = "texture",
          .doc =
              "`diffuse`: lit like a diffuse glyph (ambient × AO + the light, with shadows); "
              "`flat`: its colour as it is, unlit and without AO."};
}
Key colormapKey(std::string_view doc) {
  return {.name = "colormap", .stringChoices = &colormapNames, .doc = doc};
}

double& colorJitterAmount(GlyphSettings& g) {
  return g.colorJitter.amount;
}
std::vector<glm::dvec2>& bezierPoints(GlyphSettings& g) {
  return g.bezier.points;
}
std::filesystem::path& seriesPattern(FileSeriesSettings& f) {
  return f.pattern;
}

}  // namespace

// ------------------------------------------------------------------------------ the tables

const Section<Scene>& topLevelSchema() {
  static const Section<Scene> s{
      .id = "top",
      .fields = {
          field<&Scene::format>({.name = "format",
                                 .integers = {kSceneFormatVersion, kSceneFormatVersion},
                                 .doc = "Version of this format."}),
          field<&Scene::seed>({.name = "seed",
                               .allowed = "at most 2⁶³ − 1, TOML's largest integer",
                               .doc = "Seed of every random choice (sampler, jitter)."}),
      }};
  return s;
}

const Section<OutputSettings>& outputSchema() {
  static const Section<OutputSettings> s{
      .id = "output",
      .path = "output",
      .fields = {
          field<&OutputSettings::file>(
              {.name = "file",
               .allowed = "a name ending in `.png`, `.tif`, `.tiff` or `.exr` (any case)",
               .doc = "Image to write. A relative path is relative to the scene file's folder, "
                      "not to the working directory."}),
          field<&OutputSettings::width>({.name = "width",
                                         .integers = kImageSize,
                                         .doc = "Image width, pixels. Not with `print`."}),
          field<&OutputSettings::height>({.name = "height",
                                          .integers = kImageSize,
                                          .doc = "Image height, pixels. Not with `print`."}),
          handReadTable<OutputSettings>(
              {.name = "print",
               .allowed = "`{ width = LENGTH, height = LENGTH, dpi = NUMBER }`; a LENGTH is a "
                          "string, a positive number and a unit `cm`, `mm` or `in` (`\"120cm\"`, "
                          "`\"12.5 mm\"`)",
               .unsetMeans = "unset",
               .doc = "The physical size of the print; it sets `width` and `height` in pixels. "
                      "`dpi` may instead come from `output.dpi` (docs/prints.md)."}),
          field<&OutputSettings::dpi>(
              {.name = "dpi",
               .range = kDpiRange,
               .readByHand = true,
               .doc = "Dots per inch of the print. With pixel `width`/`height` it only records "
                      "the resolution, for halo widths in physical units."}),
          field<&OutputSettings::samples>(
              {.name = "samples", .integers = kCameraSamples, .doc = "Camera samples per pixel."}),
          field<&OutputSettings::filter>(
              {.name = "filter", .doc = "Pixel reconstruction filter (`docs/rendering.md`)."}),
          field<&OutputSettings::filterRadius>({.name = "filter_radius",
                                                .range = openClosed(0.0, kMaxFilterRadius),
                                                .doc = "Filter half-width, pixels."}),
          field<&OutputSettings::background>({.name = "background",
                                              .range = kUnitInterval,
                                              .look = KeyLook::Color,
                                              .doc = "Background colour, sRGB-encoded."}),
          field<&OutputSettings::transparent>(
              {.name = "transparent",
               .doc = "Write an alpha channel; the background then has alpha 0."}),
          field<&OutputSettings::pixelType>(
              {.name = "pixel_type",
               .allowed = "limited by the extension (below)",
               .doc = "Sample type of the file; `\"auto\"` picks the extension's default "
                      "(`docs/rendering.md`)."}),
          field<&OutputSettings::tileSize>(
              {.name = "tile_size",
               .integers = kTileSize,
               .allowed = "a multiple of 16 for a tiled TIFF",
               .doc = "Tile edge, pixels. Scheduling only: it never changes the pixels (with "
                      "`tiled`, it is also the file's tile size)."}),
          field<&OutputSettings::tiled>(
              {.name = "tiled",
               .allowed = "`.tif`, `.tiff` or `.exr` only",
               .doc = "Write a tiled file, each tile streamed to disk as it finishes: memory "
                      "stays bounded for any image size (docs/prints.md)."}),
      }};
  return s;
}

const Section<CameraSettings>& cameraSchema() {
  static const Section<CameraSettings> s{
      .id = "camera",
      .path = "camera",
      .fields = {
          field<&CameraSettings::projection>(
              {.name = "projection", .doc = "Pinhole or parallel projection."}),
          field<&CameraSettings::position>({.name = "position",
                                            .unsetMeans = "framed on the data",
                                            .doc = "Eye point, world units."}),
          field<&CameraSettings::lookAt>({.name = "look_at",
                                          .allowed = "not equal to `position`",
                                          .unsetMeans = "centre of the glyph bounds",
                                          .doc = "Point the camera aims at."}),
          field<&CameraSettings::up>(
              {.name = "up",
               .allowed = "nonzero; not parallel to `look_at − position` when both are given",
               .doc = "Up direction; need not be unit length."}),
          field<&CameraSettings::fov>(
              {.name = "fov",
               .range = openOpen(0.0, kHalfTurn),
               .doc = "Vertical field of view, degrees. Used by `\"perspective\"`; accepted and "
                      "ignored by `\"orthographic\"`."}),
          field<&CameraSettings::viewHeight>(
              {.name = "view_height",
               .range = kPositive,
               .allowed = "only with `projection = \"orthographic\"`",
               .unsetMeans = "framed on the data",
               .doc = "World units spanned vertically."}),
      }};
  return s;
}

// Frames per second: from a slide show to well past any display's refresh.
constexpr Interval kFpsRange = openClosed(0.0, 1000.0);
// x264's CRF scale is 0-51, VP9's and AV1's 0-63; the encoder checks its own limit.
constexpr IntRange kCrfRange{0, 63};

const Section<VideoSettings>& videoSchema() {
  static const Section<VideoSettings> s{
      .id = "output.video",
      .path = "output.video",
      .fields = {
          field<&VideoSettings::codec>(
              {.name = "codec",
               .allowed = "`\"auto\"` or an FFmpeg encoder this build of libavcodec has "
                          "(`libx264`, `libx265`, `libvpx-vp9`, `libaom-av1`, ...); `.webm` takes "
                          "only VP8, VP9 and AV1",
               .doc = "The movie's encoder; `\"auto\"` is `libx264` (H.264), or `libvpx-vp9` for "
                      "`.webm` (docs/animation.md)."}),
          field<&VideoSettings::crf>(
              {.name = "crf",
               .integers = kCrfRange,
               .allowed = "at most 51 for `libx264` and `libx265`",
               .doc = "Constant rate factor: lower is better; 18 is visually lossless for H.264."}),
          field<&VideoSettings::pixelFormat>(
              {.name = "pixel_format",
               .stringChoices =
                   +[] {
                     return std::vector<std::string>{"yuv420p", "yuv444p"};
                   },
               .doc = "`\"yuv420p\"`: chroma at half resolution, what every player plays; "
                      "`\"yuv444p\"`: full-resolution colour, for fine coloured glyphs (fewer "
                      "players)."}),
          field<&VideoSettings::fps>({.name = "fps",
                                      .range = kFpsRange,
                                      .unsetMeans = "`animation.fps`",
                                      .doc = "Frames per second the file plays at."}),
      }};
  return s;
}

const Section<CameraKeyframe>& keyframeSchema() {
  static const Section<CameraKeyframe> s{
      .id = "camera.keyframe",
      .path = "camera.keyframe",
      .array = true,
      .fields = {
          field<&CameraKeyframe::time>(
              {.name = "time",
               .range = atLeast(0.0),
               .allowed = "each key later than the one before",
               .required = true,
               .doc = "Camera time of the key, seconds (frame k is at k / `animation.fps`)."}),
          field<&CameraKeyframe::position>(
              {.name = "position", .required = true, .doc = "Eye point at the key."}),
          field<&CameraKeyframe::lookAt>({.name = "look_at",
                                          .allowed = "not equal to `position`",
                                          .required = true,
                                          .doc = "Point aimed at, at the key."}),
          field<&CameraKeyframe::up>({.name = "up",
                                      .allowed = "nonzero; not parallel to `look_at − position`",
                                      .doc = "Up direction at the key."}),
          field<&CameraKeyframe::fov>({.name = "fov",
                                       .range = openOpen(0.0, kHalfTurn),
                                       .unsetMeans = "`camera.fov`",
                                       .doc = "Vertical field of view at the key, degrees."}),
          field<&CameraKeyframe::viewHeight>(
              {.name = "view_height",
               .range = kPositive,
               .allowed = "only with `camera.projection = \"orthographic\"`",
               .unsetMeans = "`camera.view_height`",
               .doc = "World units spanned vertically at the key."}),
      }};
  return s;
}

const Section<CameraOrbit>& orbitSchema() {
  static const Section<CameraOrbit> s{
      .id = "camera.orbit",
      .path = "camera.orbit",
      .fields = {
          field<&CameraOrbit::enabled>(
              {.name = "enabled", .enabledWhenPresent = true, .doc = "Whether the camera turns."}),
          field<&CameraOrbit::axis>({.name = "axis",
                                     .allowed = "nonzero",
                                     .doc = "The turntable's axis (right-handed)."}),
          field<&CameraOrbit::degreesPerSecond>(
              {.name = "degrees_per_second",
               .doc = "Turn rate in camera time; negative turns the other way."}),
          field<&CameraOrbit::center>({.name = "center",
                                       .unsetMeans = "the camera's `look_at`",
                                       .doc = "A point on the axis."}),
      }};
  return s;
}

const Section<AnimationSettings>& animationSchema() {
  static const Section<AnimationSettings> s{
      .id = "animation",
      .path = "animation",
      .fields = {
          field<&AnimationSettings::fps>(
              {.name = "fps",
               .range = kFpsRange,
               .doc = "Frames per camera second: frame k is at camera time k / fps."}),
          field<&AnimationSettings::duration>(
              {.name = "duration",
               .range = kPositive,
               .unsetMeans = "unset: a movie needs `--frames`",
               .doc = "Length in camera seconds; a movie without `--frames` has "
                      "round(duration × fps) frames."}),
          field<&AnimationSettings::dataTime>(
              {.name = "data_time",
               .allowed = "needs `duration`",
               .unsetMeans = "frame k shows timestep k",
               .doc = "`[t0, t1]`: the data time at camera time 0 and at `duration`, linear "
                      "between (and beyond)."}),
      }};
  return s;
}

const Section<DataSettings>& dataSchema() {
  static const Section<DataSettings> s{
      .id = "data",
      .path = "data",
      .fields = {
          field<&DataSettings::source>(
              {.name = "source",
               .doc = "Which data source makes the vector field (`docs/data-sources.md`); the "
                      "remaining keys of `[data]` belong to it. `\"memory\"`: arrays given from "
                      "Python (`docs/python.md`); a file cannot hold them."}),
          field<&DataSettings::time>(
              {.name = "time",
               .writeByHand = true,
               .doc = "Time of the frame. The quake is evaluated at exactly this time; a file "
                      "source shows the timestep nearest to it (ties to the earlier), and a time "
                      "more than half a step outside the series is an error."}),
          field<&DataSettings::timestep>(
              {.name = "timestep",
               .allowed = "files: less than the number of timesteps",
               .unsetMeans = "file sources: `0`; quake: unset",
               .readByHand = true,
               .writeByHand = true,
               .doc = "The frame as a timestep index instead of a time: time = `time_start + "
                      "timestep · time_step`. Giving both `time` and `timestep` in the file is an "
                      "error; one given with `--set` wins over the other in the file."}),
          field<&DataSettings::timeStart>({.name = "time_start", .doc = "Time of timestep 0."}),
          field<&DataSettings::timeStep>(
              {.name = "time_step",
               .range = kPositive,
               .unsetMeans = "quake: `0.01` s; files: `1`",
               .readByHand = true,
               .doc = "Time between timesteps: the frame spacing of `--frames` and the Δ of the "
                      "temporal filters (`[filters]`)."}),
      }};
  return s;
}

const Section<FileSeriesSettings>& fileSeriesSchema() {
  static const Section<FileSeriesSettings> s{
      .id = "data:series",
      .path = "data",
      .when = "source = \"raw\", \"npy\", \"vtk\", \"table\", \"hdf5\" or \"xdmf\"",
      .fields = {
          field<&seriesPattern>(
              {.name = "file",
               .allowed = kPatternAllowed,
               .required = true,
               .readByHand = true,
               .writeByHand = true,
               .doc = "The data file, or the pattern of a numbered series. `raw` also takes "
                      "`files = [...]`, one per component."}),
          field<&FileSeriesSettings::first>({.name = "first", .doc = "File number of timestep 0."}),
          field<&FileSeriesSettings::stride>({.name = "stride",
                                              .integers = {1, kInt64Max},
                                              .doc = "File numbers advance by this per timestep."}),
          field<&FileSeriesSettings::count>(
              {.name = "count",
               .integers = {1, kInt64Max},
               .unsetMeans = "every number present",
               .doc = "Timesteps in the series. Without it the series runs to the last file "
                      "present, and a number missing in between is an error naming it."}),
      }};
  return s;
}

const Section<QuakeSettings>& quakeSchema() {
  static const Section<QuakeSettings> s{
      .id = "data:quake",
      .path = "data",
      .when = "source = \"quake\"",
      .fields = {
          field<&QuakeSettings::dims>({.name = "dims",
                                       .integers = kGridDim,
                                       .allowed = "product at most 2³¹ = 2147483648",
                                       .doc = "Grid points per axis."}),
          field<&QuakeSettings::spacing>(
              {.name = "spacing", .range = kPositive, .doc = "Metres between grid points."}),
          field<&QuakeSettings::origin>(
              {.name = "origin", .doc = "Position of grid point (0, 0, 0), metres."}),
          field<&QuakeSettings::vp>(
              {.name = "vp", .range = kPositive, .doc = "P-wave speed, m/s."}),
          field<&QuakeSettings::vs>({.name = "vs",
                                     .range = kPositive,
                                     .allowed = "less than `vp`",
                                     .doc = "S-wave speed, m/s."}),
          field<&QuakeSettings::density>({.name = "density", .range = kPositive, .doc = "kg/m³."}),
          field<&QuakeSettings::moment>(
              {.name = "moment", .range = kPositive, .doc = "Scalar seismic moment M₀, N·m."}),
          field<&QuakeSettings::stf>({.name = "stf", .doc = "Source time function."}),
          field<&QuakeSettings::duration>(
              {.name = "duration",
               .range = kPositive,
               .doc = "Gaussian half-width h, or Brune corner time τ, seconds."}),
          field<&QuakeSettings::strike>({.name = "strike",
                                         .range = closed(0.0, kFullTurn),
                                         .doc = "Degrees (Aki & Richards conventions)."}),
          field<&QuakeSettings::dip>(
              {.name = "dip", .range = closed(0.0, kRightAngle), .doc = "Degrees."}),
          field<&QuakeSettings::rake>(
              {.name = "rake", .range = closed(-kHalfTurn, kHalfTurn), .doc = "Degrees."}),
          field<&QuakeSettings::sourcePosition>({.name = "source_position",
                                                 .unsetMeans = "grid centre",
                                                 .doc = "Hypocentre, metres."}),
      }};
  return s;
}

const Section<BasinSettings>& basinSchema() {
  static const Section<BasinSettings> s{
      .id = "data.basin",
      .path = "data.basin",
      .when = "source = \"quake\"",
      .fields = {
          field<&BasinSettings::enabled>({.name = "enabled",
                                          .enabledWhenPresent = true,
                                          .doc = "Whether the model is delivered."}),
          field<&BasinSettings::center>({.name = "center",
                                         .unsetMeans = "the grid's (x, y) centre",
                                         .doc = "Bowl centre at the surface."}),
          field<&BasinSettings::radii>({.name = "radii",
                                        .range = kPositive,
                                        .unsetMeans = "0.3 × the grid's x and y extents",
                                        .doc = "Horizontal semi-axes."}),
          field<&BasinSettings::depth>({.name = "depth",
                                        .range = kPositive,
                                        .unsetMeans = "0.4 × the grid's z extent",
                                        .doc = "Depth of the bowl's floor."}),
          field<&BasinSettings::vsSurface>({.name = "vs_surface",
                                            .range = kPositive,
                                            .allowed = "less than `vs_floor`",
                                            .doc = "Sediment speed at the surface, m/s."}),
          field<&BasinSettings::vsFloor>(
              {.name = "vs_floor",
               .range = kPositive,
               .allowed = "less than `vs_rock`",
               .doc = "Speed at the bowl's floor, m/s: the basin surface's isovalue."}),
          field<&BasinSettings::vsRock>(
              {.name = "vs_rock", .range = kPositive, .doc = "Rock speed at the surface, m/s."}),
      }};
  return s;
}

const Section<RawSettings>& rawSchema() {
  static const Section<RawSettings> s{
      .id = "data:raw",
      .path = "data",
      .when = "source = \"raw\"",
      .fields = {
          field<&RawSettings::components>(componentsKey()),
          handReadTable<RawSettings>(
              {.name = "files",
               .allowed = "one file (or pattern) per component",
               .unsetMeans = "unset",
               .typeName = "array of strings",
               .doc = "Instead of `file`: one file per component, in x, y, z order."}),
          field<&RawSettings::type>(
              {.name = "type", .doc = "Sample type of the file (float64 is narrowed to float)."}),
          field<&RawSettings::byteOrder>({.name = "byte_order", .doc = "Byte order of the file."}),
          field<&RawSettings::dims>({.name = "dims",
                                     .integers = kGridDim,
                                     .unsetMeans = "required",
                                     .doc = "Grid points `[nx, ny, nz]`, x fastest in the file."}),
          field<&RawSettings::spacing>(spacingKey()),
          field<&RawSettings::origin>(originKey()),
          field<&RawSettings::timesteps>(
              {.name = "timesteps",
               .integers = {1, kInt64Max},
               .unsetMeans = "file size ÷ one timestep",
               .doc = "Timesteps per file; without it the data bytes must be an exact multiple."}),
          field<&RawSettings::headerBytes>(
              {.name = "header_bytes",
               .doc = "Skipped at the start of every file (e.g. a Fortran record marker)."}),
      }};
  return s;
}

const Section<NpySettings>& npySchema() {
  static const Section<NpySettings> s{.id = "data:npy",
                                      .path = "data",
                                      .when = "source = \"npy\"",
                                      .fields = {
                                          field<&NpySettings::components>(componentsKey()),
                                          field<&NpySettings::spacing>(spacingKey()),
                                          field<&NpySettings::origin>(originKey()),
                                      }};
  return s;
}

const Section<VtkSettings>& vtkSchema() {
  static const Section<VtkSettings> s{
      .id = "data:vtk",
      .path = "data",
      .when = "source = \"vtk\"",
      .fields = {
          field<&VtkSettings::components>(componentsKey()),
          field<&VtkSettings::vectors>(
              {.name = "vectors",
               .allowed = "the name of a VECTORS (or SCALARS) array; in XML files, of a point "
                          "(or cell) array",
               .unsetMeans = "the first (XML: the active vectors)",
               .doc = "The array that holds the vectors (with `components = 1`, the scalar). "
                      "`file` may be legacy `.vtk`, XML `.vti`/`.vtr`/`.vts`/`.vtu`/`.vtp`, "
                      "or a `.pvd` series."}),
      }};
  return s;
}

const Section<TableSettings>& tableSchema() {
  constexpr std::string_view kColumn = "a column name";
  static const Section<TableSettings> s{
      .id = "data:table",
      .path = "data",
      .when = "source = \"table\"",
      .fields = {
          field<&TableSettings::components>(componentsKey()),
          field<&TableSettings::columns>(
              {.name = "columns",
               .allowed = "the column names in file order, including the six below",
               .unsetMeans = "the file's header line",
               .readByHand = true,
               .doc = "Column names, when the file has no header line."}),
          field<&TableSettings::x>({.name = "x", .allowed = kColumn, .doc = "Position x column."}),
          field<&TableSettings::y>({.name = "y", .allowed = kColumn, .doc = "Position y column."}),
          field<&TableSettings::z>({.name = "z", .allowed = kColumn, .doc = "Position z column."}),
          field<&TableSettings::vx>({.name = "vx",
                                     .allowed = kColumn,
                                     .doc = "Vector x column (the scalar, with "
                                            "`components = 1`)."}),
          field<&TableSettings::vy>({.name = "vy", .allowed = kColumn, .doc = "Vector y column."}),
          field<&TableSettings::vz>({.name = "vz", .allowed = kColumn, .doc = "Vector z column."}),
      }};
  return s;
}

constexpr std::string_view kDatasetAllowed =
    "an HDF5 dataset path such as \"/PartType1/Velocities\"";
constexpr std::string_view kAttributeAllowed =
    "an attribute of 3 numbers: \"name\" (of the vectors' dataset) or \"/object@name\"";
constexpr std::string_view kScalarsAllowed = "up to 64 entries `name = \"where\"`";
// Gadget writes PartType0 to PartType5, SWIFT up to PartType7; more is a typo.
constexpr IntRange kParticleTypes{0, 99};

// Three names instead of one vectors dataset or attribute: read by hand (exactly three).
Key componentNamesKey(std::string_view allowed) {
  return {.name = "components",
          .allowed = allowed,
          .unsetMeans = "unset",
          .readByHand = true,
          .doc = "Three scalar datasets (or attributes) x, y, z instead of `vectors`."};
}

const Section<Hdf5Settings>& hdf5Schema() {
  static const Section<Hdf5Settings> s{
      .id = "data:hdf5",
      .path = "data",
      .when = "source = \"hdf5\"",
      .fields = {
          field<&Hdf5Settings::preset>(
              {.name = "preset",
               .doc = "`gadget`: Gadget/AREPO/SWIFT snapshots; `Coordinates` and `Velocities` of "
                      "`/PartTypeN` by default, and `Header/Time` is each snapshot's time."}),
          field<&Hdf5Settings::particles>({.name = "particles",
                                           .integers = kParticleTypes,
                                           .doc = "gadget: N of the `/PartTypeN` group."}),
          field<&Hdf5Settings::vectors>(
              {.name = "vectors",
               .allowed = kDatasetAllowed,
               .unsetMeans = "the preset's, or `components`",
               .doc = "The dataset of vectors: (N, 3) at `positions`, or (nz, ny, nx, 3) on a "
                      "grid; a leading axis more is the time series."}),
          field<&Hdf5Settings::components>(componentNamesKey("three dataset paths [x, y, z]")),
          field<&Hdf5Settings::positions>({.name = "positions",
                                           .allowed = kDatasetAllowed,
                                           .unsetMeans = "a grid (gadget: `Coordinates`)",
                                           .doc = "The (N, 3) dataset of point positions."}),
          handReadTable<Hdf5Settings>(
              {.name = "scalars",
               .allowed = kScalarsAllowed,
               .unsetMeans = "none",
               .doc = "Named per-point scalars and their datasets, for `color_by` and "
                      "`scale_by`: `{ mass = \"/PartType1/Masses\" }`."}),
          field<&Hdf5Settings::spacing>(spacingKey()),
          field<&Hdf5Settings::origin>(originKey()),
          field<&Hdf5Settings::spacingAttribute>(
              {.name = "spacing_attribute",
               .allowed = kAttributeAllowed,
               .unsetMeans = "`spacing`",
               .doc = "Take the grid spacing from this attribute instead."}),
          field<&Hdf5Settings::originAttribute>(
              {.name = "origin_attribute",
               .allowed = kAttributeAllowed,
               .unsetMeans = "`origin`",
               .doc = "Take the grid origin from this attribute."}),
      }};
  return s;
}

const Section<XdmfSettings>& xdmfSchema() {
  static const Section<XdmfSettings> s{
      .id = "data:xdmf",
      .path = "data",
      .when = "source = \"xdmf\"",
      .fields = {
          field<&XdmfSettings::vectors>({.name = "vectors",
                                         .allowed = "the Name of an XDMF <Attribute>",
                                         .unsetMeans = "the first Vector attribute",
                                         .doc = "The attribute of vectors."}),
          field<&XdmfSettings::components>(
              componentNamesKey("three scalar attribute names [x, y, z]")),
          handReadTable<XdmfSettings>(
              {.name = "scalars",
               .allowed = kScalarsAllowed,
               .unsetMeans = "none",
               .doc = "Named per-point scalars and their attributes: `{ vs = \"shear_speed\" }`."}),
      }};
  return s;
}

const Section<MemorySettings>& memorySchema() {
  static const Section<MemorySettings> s{.id = "data:memory",
                                         .path = "data",
                                         .when = "source = \"memory\"",
                                         .fields = {
                                             field<&MemorySettings::spacing>(spacingKey()),
                                             field<&MemorySettings::origin>(originKey()),
                                         }};
  return s;
}

const Section<FilterSettings>& filterSchema() {
  static const Section<FilterSettings> s{
      .id = "filters",
      .path = "filters",
      .fields = {
          field<&FilterSettings::orientation>(
              {.name = "orientation",
               .doc = "Which vector each glyph shows: the data as read (velocity, for seismic "
                      "output); its time derivative (central differences, one-sided at a "
                      "series' ends); its time integral from `time_start` (trapezoid rule); or a "
                      "derived field of §1.2.4 (grids only; `scene/derived_fields.h`)."}),
          field<&FilterSettings::displace>(
              {.name = "displace",
               .range = atLeast(0.0),
               .doc = "§2.4: each glyph sits at its data point plus `displace ×` the "
                      "displacement (the time integral above). 0 leaves positions alone."}),
      }};
  return s;
}

const Section<GlyphSettings>& glyphSchema() {
  static const Section<GlyphSettings> s{
      .id = "glyphs",
      .path = "glyphs",
      .fields = {
          field<&GlyphSettings::shape>(
              {.name = "shape", .doc = "Glyph shape (the headers in `geometry/` describe each)."}),
          field<&GlyphSettings::texture>(
              {.name = "texture", .doc = "Surface look (`docs/rendering.md`)."}),
          field<&GlyphSettings::size>(
              {.name = "size",
               .range = kPositive,
               .unsetMeans = "half the smallest grid spacing",
               .doc = "Major radius at full visibility, world units (comets and arrows are "
                      "`2 · size` long)."}),
          field<&GlyphSettings::ellipsoidRatio>({.name = "ellipsoid_ratio",
                                                 .range = openClosed(0.0, 1.0),
                                                 .doc = "Minor / major radius of the ellipsoid."}),
          field<&GlyphSettings::scale>(
              {.name = "scale",
               .doc = "The visibility function (thesis §2.5): the operators of §2.5.1 and the "
                      "Bézier curve of §2.5.2 of x = `scale_by` / `magnitude_max`; linear history "
                      "(§2.5.3) and orientation difference (§2.5.4) of the earlier timesteps "
                      "(`scene/visibility_functions.h`)."}),
          field<&GlyphSettings::scaleFactor>(
              {.name = "scale_factor",
               .range = kPositive,
               .doc = "The exaggeration s of the §2.5.1 operators."}),
          field<&GlyphSettings::magnitudeMax>(
              {.name = "magnitude_max",
               .range = kPositive,
               .unsetMeans = "99.5th percentile of \\|`scale_by`\\| (non-zero values)",
               .doc = "The value of `scale_by` that maps to x = 1."}),
          field<&GlyphSettings::minScale>(
              {.name = "min_scale",
               .range = closedOpen(0.0, 1.0),
               .doc = "Glyphs smaller than this fraction of `size` are not drawn."}),
          field<&GlyphSettings::colormap>(colormapKey("Colour by `color_by` through this map.")),
          field<&GlyphSettings::colorRange>(colorRangeKey(
              "`[0, 99.5th percentile of color_by]`; symmetric `[−m, m]` for signed quantities; "
              "a file scalar's [0.5th, 99.5th] percentiles")),
          field<&GlyphSettings::color>(
              {.name = "color",
               .range = kUnitInterval,
               .look = KeyLook::Color,
               .doc = "One sRGB colour for every glyph instead of the colormap."}),
          field<&GlyphSettings::jitter>(
              {.name = "jitter",
               .range = closed(0.0, kMaxJitter),
               .doc = "Largest random offset of a glyph, as a fraction of the grid spacing "
                      "(thesis §2.3)."}),
          field<&GlyphSettings::zeroVectors>(
              {.name = "zero_vectors",
               .doc = "Zero vectors are not drawn, or drawn as small plain spheres."}),
          field<&GlyphSettings::opacity>(
              opacityKey("Opacity of every glyph (thesis §2.7); multiplied by the visibility when "
                         "`visibility_to` includes opacity.")),
          field<&GlyphSettings::visibilityTo>(
              {.name = "visibility_to",
               .doc = "What the visibility function drives: glyph size (§2.6), opacity (§2.7), "
                      "or both. With `\"opacity\"` every drawn glyph has the full `size`."}),
          field<&GlyphSettings::scaleBy>({.name = "scale_by",
                                          .allowed = kQuantityNames,
                                          .look = KeyLook::Quantity,
                                          .doc = "What the visibility function reads."}),
          field<&bezierPoints>(
              {.name = "bezier",
               .allowed = "2 to 8 points in [0, 1]², the first at x = 0, the last at x = 1, x "
                          "never decreasing",
               .readByHand = true,
               .doc = "Control points of the §2.5.2 curve: visibility y against x."}),
          field<&GlyphSettings::colorBy>({.name = "color_by",
                                          .allowed = kQuantityNames,
                                          .look = KeyLook::Quantity,
                                          .doc = "What the colormap reads."}),
          field<&GlyphSettings::autoRange>(
              {.name = "auto_range",
               .doc = "Where the defaults of `magnitude_max` and `color_range` are computed: over "
                      "the frame, or over every timestep of a file series (a steady scale for "
                      "animations)."}),
          field<&colorJitterAmount>(
              {.name = "color_jitter",
               .range = closed(0.0, kColorJitterMaxAmount),
               .doc = "§3.4: each glyph's colour is multiplied by 1 + a·u, u uniform in [−1, 1] "
                      "from its data-point index and the seed only."}),
          field<&GlyphSettings::stride>(
              {.name = "stride",
               .integers = {1, kGridDim.hi},
               .allowed = "grids only: anything but `[1, 1, 1]` is an error for scattered points",
               .doc = "Draw every sx-th, sy-th and sz-th grid point along i, j and k (those whose "
                      "indices are multiples), before `subsample` and the visibility function."}),
      }};
  return s;
}

const Section<SubsampleSettings>& subsampleSchema() {
  static const Section<SubsampleSettings> s{
      .id = "glyphs.subsample",
      .path = "glyphs.subsample",
      .fields = {
          field<&SubsampleSettings::method>(
              {.name = "method",
               .doc =
                   "Keep a random subset of the points, or an even spatial spread of them "
                   "(Poisson-disk: no two closer than a radius r, every point within about 2r of a "
                   "kept one; `scene/glyph_subset.h`). Chosen by index and position, so every "
                   "frame keeps the same points, whatever the thread count."}),
          field<&SubsampleSettings::count>(
              {.name = "count",
               .integers = {1, kInt64Max},
               .allowed = "`count` or `fraction` (one of them) when `method` is not `\"none\"`",
               .doc = "How many points to keep (all of them when there are fewer)."}),
          field<&SubsampleSettings::fraction>(
              {.name = "fraction",
               .range = openClosed(0.0, 1.0),
               .doc = "The fraction of the points (those `stride` keeps) to keep, rounded, at "
                      "least 1."}),
          field<&SubsampleSettings::seed>({.name = "seed",
                                           .integers = {0, kInt64Max},
                                           .unsetMeans = "the top-level `seed`",
                                           .doc = "Seed of the random choice and of the order "
                                                  "in which the uniform spread tries points."}),
      }};
  return s;
}

const Section<LinearHistoryParams>& historySchema() {
  static const Section<LinearHistoryParams> s{
      .id = "glyphs.history",
      .path = "glyphs.history",
      .when = "scale = \"linear_history\"",
      .fields = {
          field<&LinearHistoryParams::p>({.name = "p",
                                          .range = kPositive,
                                          .doc = "§2.5.3's exponent: r = \\|d\\|^p · s + c."}),
          field<&LinearHistoryParams::s>(
              {.name = "s", .range = atLeast(0.0), .doc = "§2.5.3's gain."}),
          field<&LinearHistoryParams::c>(
              {.name = "c",
               .doc = "§2.5.3's offset, with d = x_now − (2·x_one_back − x_two_back): a linear "
                      "ramp in time gives r = c."}),
      }};
  return s;
}

const Section<OrientationDifferenceParams>& orientationDifferenceSchema() {
  static const Section<OrientationDifferenceParams> s{
      .id = "glyphs.orientation_difference",
      .path = "glyphs.orientation_difference",
      .when = "scale = \"orientation_difference\"",
      .fields = {
          field<&OrientationDifferenceParams::metric>(
              {.name = "metric",
               .doc = "How far each vector turned since the previous timestep: `spherical` "
                      "(§2.5.4: the distance in (φ, θ), over π√2) or `angle` (over π)."}),
      }};
  return s;
}

const Section<DipoleSettings>& dipoleSchema() {
  static const Section<DipoleSettings> s{
      .id = "glyphs.dipole",
      .path = "glyphs.dipole",
      .fields = {
          field<&DipoleSettings::exponent>(
              {.name = "exponent", .range = atLeast(1.0), .doc = "Highlight exponent s."}),
          field<&DipoleSettings::ka>({.name = "ka",
                                      .range = closed(0.0, kMaxCoefficient),
                                      .doc = "Ambient coefficient Kₐ."}),
          field<&DipoleSettings::kd>({.name = "kd",
                                      .range = closed(0.0, kMaxCoefficient),
                                      .doc = "Diffuse coefficient K_d."}),
          field<&DipoleSettings::ks>({.name = "ks",
                                      .range = closed(0.0, kMaxCoefficient),
                                      .doc = "Specular coefficient K_s."}),
      }};
  return s;
}

const Section<CometSettings>& cometSchema() {
  static const Section<CometSettings> s{
      .id = "glyphs.comet",
      .path = "glyphs.comet",
      .fields = {
          // The head is at most the whole comet (2 · size long): beyond 1 the tail would vanish.
          field<&CometSettings::headRatio>({.name = "head_ratio",
                                            .range = openClosed(0.0, 1.0),
                                            .doc = "Head radius as a fraction of `size`."}),
      }};
  return s;
}

const Section<TriglyphSettings>& triglyphSchema() {
  static const Section<TriglyphSettings> s{
      .id = "glyphs.triglyph",
      .path = "glyphs.triglyph",
      .fields = {
          field<&TriglyphSettings::radiusRatio>({.name = "radius_ratio",
                                                 .range = openClosed(0.0, 1.0),
                                                 .doc = "Circumradius of the tail cap / `size`."}),
          // Above 1 the head is wider than the tail: allowed, it is still a convex prism.
          field<&TriglyphSettings::taper>({.name = "taper",
                                           .range = openClosed(0.0, 4.0),
                                           .doc = "Head cap / tail cap (1: a straight prism)."}),
          field<&TriglyphSettings::edgeWidth>(
              {.name = "edge_width",
               .range = closed(0.0, 1.0),
               .doc = "Width of the dark edges, as a fraction of `size` (0: none)."}),
      }};
  return s;
}

const Section<TwigSettings>& twigSchema() {
  static const Section<TwigSettings> s{
      .id = "glyphs.twig",
      .path = "glyphs.twig",
      .fields = {
          field<&TwigSettings::lengthScale>(
              {.name = "length_scale",
               .range = kPositive,
               .unsetMeans = "`2 · size / magnitude_max` (resolved from the data)",
               .doc = "s, world units per unit of magnitude."}),
          field<&TwigSettings::radiusRatio>({.name = "radius_ratio",
                                             .range = openClosed(0.0, 1.0),
                                             .doc = "Tube radius / the glyph's size."}),
      }};
  return s;
}

const Section<HaloSettings>& haloSchema() {
  static const Section<HaloSettings> s{
      .id = "glyphs.halo",
      .path = "glyphs.halo",
      .fields = {
          field<&HaloSettings::style>(
              {.name = "style",
               .doc = "Hard: one flat colour. Soft: from the glyph's colour at the silhouette to "
                      "`color` at the outer edge."}),
          field<&HaloSettings::width>({.name = "width",
                                       .range = openClosed(0.0, kMaxHaloWidth),
                                       .doc = "Width, in `units`."}),
          field<&HaloSettings::units>(
              {.name = "units",
               .allowed = "`mm`, `pt` and `in` need `output.dpi` or `output.print`",
               .doc = "A fraction of each glyph's size; pixels at the output resolution; or a "
                      "length on the print (`pt` = 1/72 in), then that many pixels at its dpi."}),
          field<&HaloSettings::color>({.name = "color",
                                       .range = kUnitInterval,
                                       .look = KeyLook::Color,
                                       .doc = "Halo colour, sRGB."}),
          field<&HaloSettings::castsAo>(
              {.name = "casts_ao", .doc = "Whether halos occlude AO rays."}),
          field<&HaloSettings::castsShadows>(
              {.name = "casts_shadows", .doc = "Whether halos cast shadows."}),
      }};
  return s;
}

const Section<CrossSettings>& crossSchema() {
  static const Section<CrossSettings> s{
      .id = "glyphs.cross",
      .path = "glyphs.cross",
      .fields = {
          // Beyond 45° the four arms would merge into the whole head.
          field<&CrossSettings::armAngle>(
              {.name = "arm_angle",
               .range = openClosed(0.0, 45.0),
               .doc = "Half-width of each arm, degrees, around the frame axes ⟂ the vector "
                      "(§5.4.2: θε = 0.08π)."}),
          field<&CrossSettings::spotAngle>(
              {.name = "spot_angle",
               .range = closed(0.0, kRightAngle),
               .doc = "Angular radius of the black tail spot, degrees (0: no spot)."}),
      }};
  return s;
}

const Section<RingSettings>& ringSchema() {
  static const Section<RingSettings> s{
      .id = "glyphs.rings",
      .path = "glyphs.rings",
      .fields = {
          field<&RingSettings::intervals>(
              {.name = "intervals",
               .allowed = "up to 8 pairs, `lo` finite, `hi` finite or `inf`, `lo < hi`",
               .readByHand = true,
               .doc = "The bands of x = v·n where the ring colour is drawn (2 rings and a cap "
                      "by default)."}),
          field<&RingSettings::color>({.name = "color",
                                       .range = kUnitInterval,
                                       .look = KeyLook::Color,
                                       .doc = "Ring colour, sRGB."}),
      }};
  return s;
}

const Section<ArrowSettings>& arrowSchema() {
  static const Section<ArrowSettings> s{
      .id = "glyphs.arrow",
      .path = "glyphs.arrow",
      .fields = {
          field<&ArrowSettings::shaftRatio>({.name = "shaft_ratio",
                                             .range = openClosed(0.0, 1.0),
                                             .doc = "Shaft radius / `size`."}),
          // The head fits in the arrow's length of 2 · size.
          field<&ArrowSettings::headLengthRatio>({.name = "head_length_ratio",
                                                  .range = openClosed(0.0, 2.0),
                                                  .doc = "Head length / `size`."}),
          field<&ArrowSettings::headRadiusRatio>({.name = "head_radius_ratio",
                                                  .range = openClosed(0.0, 1.0),
                                                  .allowed = "`>= shaft_ratio`",
                                                  .doc = "Head radius / `size`."}),
          field<&ArrowSettings::base>(
              {.name = "base",
               .doc = "`centred`: the arrow's midpoint is at the glyph's position; `at_centre`: "
                      "its tail is, and it points away from it."}),
      }};
  return s;
}

const Section<IsosurfaceSettings>& isosurfaceSchema() {
  static const Section<IsosurfaceSettings> s{
      .id = "context.isosurface",
      .path = "context.isosurface",
      .array = true,
      .fields = {
          field<&IsosurfaceSettings::field>({.name = "field",
                                             .allowed = "a quantity",
                                             .look = KeyLook::Quantity,
                                             .doc = "The scalar volume."}),
          field<&IsosurfaceSettings::value>(
              {.name = "value", .required = true, .doc = "The isovalue, in the field's units."}),
          field<&IsosurfaceSettings::color>({.name = "color",
                                             .range = kUnitInterval,
                                             .look = KeyLook::Color,
                                             .doc = "Surface colour."}),
          field<&IsosurfaceSettings::colorBy>(
              {.name = "color_by",
               .allowed = "a quantity",
               .look = KeyLook::Quantity,
               .doc = "Colour by a second field instead (trilinear at each vertex), through "
                      "`colormap`."}),
          field<&IsosurfaceSettings::colormap>(colormapKey("The map for `color_by`.")),
          field<&IsosurfaceSettings::colorRange>(
              colorRangeKey("that quantity's range on the surface")),
          field<&IsosurfaceSettings::opacity>(
              opacityKey("A semi-transparent surface composites correctly over glyphs.")),
          field<&IsosurfaceSettings::texture>(contextTextureKey()),
          field<&IsosurfaceSettings::smoothing>(
              {.name = "smoothing", .integers = {0, 1000}, .doc = "Smoothing iterations."}),
          field<&IsosurfaceSettings::targetFaces>(
              {.name = "target_faces",
               .integers = {4, kInt64Max},
               .doc = "Decimate to about this many triangles."}),
      }};
  return s;
}

const Section<LatticeSettings>& latticeSchema() {
  static const Section<LatticeSettings> s{
      .id = "context.lattice",
      .path = "context.lattice",
      .array = true,
      .fields = {
          field<&LatticeSettings::kind>(
              {.name = "kind",
               .doc = "`full` links neighbouring sampled grid points along x, y and z; `kelp` "
                      "draws only the lines along z (§3.1)."}),
          field<&LatticeSettings::density>(
              {.name = "density",
               .range = openClosed(0.0, kMaxLatticeDensity),
               .doc = "§3.1: samples(axis) = max(⌊density · dim(axis) / max(dims)⌋, 2), clamped "
                      "to dim."}),
          field<&LatticeSettings::radius>({.name = "radius",
                                           .range = kPositive,
                                           .doc = "Tube radius, as a fraction of `glyphs.size`."}),
          field<&LatticeSettings::color>({.name = "color",
                                          .range = kUnitInterval,
                                          .look = KeyLook::Color,
                                          .doc = "Tube colour."}),
          field<&LatticeSettings::opacity>(opacityKey("Tube opacity.")),
          field<&LatticeSettings::texture>(contextTextureKey()),
      }};
  return s;
}

const Section<SliceSettings>& sliceSchema() {
  static const Section<SliceSettings> s{
      .id = "context.slice",
      .path = "context.slice",
      .array = true,
      .fields = {
          namedIntField<&SliceSettings::axis, kAxisNames>(
              {.name = "axis", .doc = "The plane's normal."}),
          field<&SliceSettings::position>({.name = "position",
                                           .allowed = "inside the grid",
                                           .unsetMeans = "the grid's middle",
                                           .doc = "World coordinate along `axis`."}),
          field<&SliceSettings::field>({.name = "field",
                                        .allowed = "a quantity",
                                        .look = KeyLook::Quantity,
                                        .doc = "The colouring quantity, interpolated linearly "
                                               "between the grid planes around `position`."}),
          field<&SliceSettings::colormap>(colormapKey("The map for `field`.")),
          field<&SliceSettings::colorRange>(colorRangeKey("the field's robust range on the frame")),
          field<&SliceSettings::opacity>(opacityKey("Slice opacity.")),
          field<&SliceSettings::texture>(contextTextureKey()),
      }};
  return s;
}

const Section<PlaneSettings>& planeSchema() {
  static const Section<PlaneSettings> s{
      .id = "context.plane",
      .path = "context.plane",
      .array = true,
      .fields = {
          field<&PlaneSettings::kind>(
              {.name = "kind",
               .doc = "One colour; an image (a map, Figure 6.1's geographic context); or a "
                      "time-dependent 2-D field (a fault's slip rate, §3.3.2)."}),
          field<&PlaneSettings::origin>({.name = "origin", .doc = "The rectangle's corner."}),
          field<&PlaneSettings::edgeU>({.name = "edge_u", .doc = "Its first edge."}),
          field<&PlaneSettings::edgeV>(
              {.name = "edge_v", .allowed = "not parallel to `edge_u`", .doc = "Its second edge."}),
          field<&PlaneSettings::color>({.name = "color",
                                        .range = kUnitInterval,
                                        .look = KeyLook::Color,
                                        .doc = "The colour of `kind = \"color\"`."}),
          field<&PlaneSettings::image>(
              {.name = "image",
               .allowed = "any image OpenImageIO reads",
               .unsetMeans = "required for `\"map\"`",
               .doc = "Its bottom-left corner sits at `origin`, its rows run along `edge_v`. "
                      "8/16-bit images are sRGB, float images linear."}),
          handReadTable<PlaneSettings>(
              {.name = "data",
               .allowed = "a `[data]` table with `source = \"raw\"`, `\"npy\"` or `\"vtk\"` and "
                          "`components = 1`, an nx × ny × 1 grid",
               .unsetMeans = "required for `\"fault\"`",
               .doc = "The fault's field, sample (i, j) at (s, t) = (i / (nx − 1), j / (ny − 1)), "
                      "bilinear between, on the plane's own time axis."}),
          field<&PlaneSettings::colormap>(colormapKey("The map for a fault's field.")),
          field<&PlaneSettings::colorRange>(colorRangeKey("the field's range at the frame")),
          field<&PlaneSettings::opacity>(opacityKey("Plane opacity.")),
          field<&PlaneSettings::texture>(contextTextureKey()),
      }};
  return s;
}

const Section<BoxSettings>& boxSchema() {
  static const Section<BoxSettings> s{
      .id = "context.box",
      .path = "context.box",
      .fields = {
          field<&BoxSettings::enabled>(
              {.name = "enabled", .enabledWhenPresent = true, .doc = "Whether the box is drawn."}),
          field<&BoxSettings::radius>({.name = "radius",
                                       .range = kPositive,
                                       .doc = "Tube radius, as a fraction of `glyphs.size`."}),
          field<&BoxSettings::color>({.name = "color",
                                      .range = kUnitInterval,
                                      .look = KeyLook::Color,
                                      .doc = "Tube colour."}),
          field<&BoxSettings::texture>(contextTextureKey()),
      }};
  return s;
}

const Section<AxesSettings>& axesSchema() {
  static const Section<AxesSettings> s{
      .id = "context.axes",
      .path = "context.axes",
      .fields = {
          field<&AxesSettings::enabled>({.name = "enabled",
                                         .enabledWhenPresent = true,
                                         .doc = "Whether the axes are drawn."}),
          field<&AxesSettings::xTitle>(
              {.name = "x_title", .allowed = "any text", .doc = "The x axis's title."}),
          field<&AxesSettings::yTitle>(
              {.name = "y_title", .allowed = "any text", .doc = "The y axis's title."}),
          field<&AxesSettings::zTitle>(
              {.name = "z_title", .allowed = "any text", .doc = "The z axis's title."}),
          field<&AxesSettings::xUnits>({.name = "x_units",
                                        .allowed = "any text, e.g. \"km\"",
                                        .doc = "Shown in parentheses after the x title."}),
          field<&AxesSettings::yUnits>({.name = "y_units",
                                        .allowed = "any text",
                                        .doc = "Shown in parentheses after the y title."}),
          field<&AxesSettings::zUnits>({.name = "z_units",
                                        .allowed = "any text",
                                        .doc = "Shown in parentheses after the z title."}),
          field<&AxesSettings::scale>(
              {.name = "scale",
               .range = kPositive,
               .doc = "Labels show world coordinates × scale (0.001: metres labelled in km); "
                      "ticks are 1-2-5 steps of the scaled values."}),
          field<&AxesSettings::tickCount>({.name = "tick_count",
                                           .integers = {2, 20},
                                           .doc = "Ticks wanted per axis; the nearest count of "
                                                  "1-2-5 steps inside the box is drawn."}),
          field<&AxesSettings::tickLength>(
              {.name = "tick_length",
               .range = openClosed(0.0, 1.0),
               .doc = "Tick length, as a fraction of the box diagonal."}),
          field<&AxesSettings::radius>({.name = "radius",
                                        .range = kPositive,
                                        .doc = "Tick radius, as a fraction of `glyphs.size`."}),
          field<&AxesSettings::color>({.name = "color",
                                       .range = kUnitInterval,
                                       .look = KeyLook::Color,
                                       .doc = "Tick colour."}),
          field<&AxesSettings::texture>(contextTextureKey()),
          field<&AxesSettings::grid>(
              {.name = "grid",
               .doc = "Grid lines at the ticks on the three box faces that face away from the "
                      "camera."}),
          field<&AxesSettings::gridRadius>(
              {.name = "grid_radius",
               .range = kPositive,
               .doc = "Grid line radius, as a fraction of `glyphs.size`."}),
          field<&AxesSettings::gridColor>({.name = "grid_color",
                                           .range = kUnitInterval,
                                           .look = KeyLook::Color,
                                           .doc = "Grid line colour."}),
          field<&AxesSettings::fontSize>({.name = "font_size",
                                          .range = openClosed(0.0, 1000.0),
                                          .doc = "Label text size (em), in `font_units`."}),
          field<&AxesSettings::fontUnits>(
              {.name = "font_units",
               .allowed = "`mm`, `pt` and `in` need `output.dpi` or `output.print`",
               .doc = "Pixels of the image, or a length on the print (`pt` = 1/72 in)."}),
          field<&AxesSettings::labelColor>({.name = "label_color",
                                            .range = kUnitInterval,
                                            .look = KeyLook::Color,
                                            .doc = "Label and title colour, sRGB."}),
      }};
  return s;
}

const Section<ColorbarSettings>& colorbarSchema() {
  static const Section<ColorbarSettings> s{
      .id = "colorbar",
      .path = "colorbar",
      .fields = {
          field<&ColorbarSettings::enabled>({.name = "enabled",
                                             .enabledWhenPresent = true,
                                             .doc = "Whether the legend is drawn."}),
          field<&ColorbarSettings::title>({.name = "title",
                                           .allowed = "any text",
                                           .unsetMeans = "the `color_by` quantity",
                                           .doc = "The legend's title."}),
          field<&ColorbarSettings::units>({.name = "units",
                                           .allowed = "any text, e.g. \"m/s\"",
                                           .doc = "Shown in parentheses after the title."}),
          field<&ColorbarSettings::corner>({.name = "corner", .doc = "Where the legend sits."}),
          field<&ColorbarSettings::orientation>(
              {.name = "orientation", .doc = "Which way the bar runs."}),
          field<&ColorbarSettings::length>(
              {.name = "length",
               .range = openClosed(0.0, 1.0),
               .doc = "Of the image's height (vertical) or width (horizontal)."}),
          field<&ColorbarSettings::thickness>({.name = "thickness",
                                               .range = openClosed(0.0, 0.5),
                                               .doc = "Of the image's shorter side."}),
          field<&ColorbarSettings::format>(
              {.name = "format",
               .allowed = "`\"auto\"`, or text with exactly one conversion "
                          "`%[flags][width][.precision]` of `f`, `F`, `e`, `E`, `g`, `G`, `a` or "
                          "`A` (width and precision at most 60; `%%` for a percent sign)",
               .doc = "Tick labels: `\"%.2f\"`, `\"%.1f K\"`. A printf format is applied to each "
                      "value as it is (no shared power of ten)."}),
          field<&ColorbarSettings::background>(
              {.name = "background", .doc = "A translucent box behind the legend."}),
          field<&ColorbarSettings::svg>({.name = "svg",
                                         .allowed = "a file name",
                                         .doc = "Also write the legend here as SVG."}),
          field<&ColorbarSettings::pdf>(
              {.name = "pdf",
               .allowed = "a file name",
               .doc = "Also write the legend here as PDF (its text stays text)."}),
      }};
  return s;
}

// Annotation sizes (text, bars, margins), in the table's units: ten thousand pixels or points
// is already past any legible label on any print.
constexpr double kMaxAnnotationSize = 10000.0;

Key annotationUnitsKey() {
  return {.name = "units",
          .doc =
              "The unit of every size in the table: image pixels, or a length on the print "
              "(`\"mm\"`, `\"pt\"`, `\"in\"` need `output.dpi` or `output.print`)."};
}
Key annotationColorKey(std::string_view doc) {
  return {.name = "color", .range = kUnitInterval, .look = KeyLook::Color, .doc = doc};
}
Key annotationMarginKey() {
  return {.name = "margin",
          .range = closed(0.0, kMaxAnnotationSize),
          .doc = "From the image edge, in `units`."};
}
constexpr std::string_view kPlaceholderText =
    "text with placeholders: `{time}`, `{time:.2f}` (precision `.N` and `f`, `e` or `g`), "
    "`{timestep}`, `{frame}`, `{magnitude_min}`, `{magnitude_max}`, any scene key "
    "`{camera.fov}`; `{{` and `}}` for braces";

const Section<TextLabelSettings>& textLabelSchema() {
  static const Section<TextLabelSettings> s{
      .id = "annotate.text",
      .path = "annotate.text",
      .array = true,
      .fields = {
          field<&TextLabelSettings::text>({.name = "text",
                                           .allowed = kPlaceholderText,
                                           .required = true,
                                           .doc = "The label, filled in for each frame."}),
          field<&TextLabelSettings::corner>(
              {.name = "corner", .doc = "Where the label sits when `at` is not given."}),
          field<&TextLabelSettings::at>(
              {.name = "at",
               .unsetMeans = "at `corner`",
               .doc = "A world point: the label is centred on its projection (hidden when the "
                      "point is behind the camera)."}),
          field<&TextLabelSettings::leader>(
              {.name = "leader",
               .allowed = "`true` needs `at`",
               .doc = "A line from the label to the projected point."}),
          field<&TextLabelSettings::offset>(
              {.name = "offset",
               .doc = "The label's centre from the projected point, x right and y up, in "
                      "`units`."}),
          field<&TextLabelSettings::size>({.name = "size",
                                           .range = openClosed(0.0, kMaxAnnotationSize),
                                           .doc = "Font size (em), in `units`."}),
          field<&TextLabelSettings::margin>(annotationMarginKey()),
          field<&TextLabelSettings::color>(annotationColorKey("Text and leader colour, sRGB.")),
          field<&TextLabelSettings::background>(
              {.name = "background", .doc = "A translucent white box behind the text."}),
          field<&TextLabelSettings::units>(annotationUnitsKey()),
      }};
  return s;
}

const Section<ScalebarSettings>& scalebarSchema() {
  static const Section<ScalebarSettings> s{
      .id = "annotate.scalebar",
      .path = "annotate.scalebar",
      .array = true,
      .fields = {
          field<&ScalebarSettings::length>({.name = "length",
                                            .range = kPositive,
                                            .required = true,
                                            .doc = "The bar's length in world units."}),
          field<&ScalebarSettings::label>(
              {.name = "label",
               .allowed = "as `annotate.text`'s `text`, plus `{length}`",
               .doc = "Beside the bar (above it in the bottom corners, below it in the top "
                      "ones): `\"{length} km\"`."}),
          field<&ScalebarSettings::corner>({.name = "corner", .doc = "Where the bar sits."}),
          field<&ScalebarSettings::at>(
              {.name = "at",
               .unsetMeans = "required for a perspective camera",
               .doc = "Perspective: the bar is to scale for lengths at this point's depth "
                      "(docs/figures.md); orthographic cameras ignore it."}),
          field<&ScalebarSettings::thickness>({.name = "thickness",
                                               .range = openClosed(0.0, kMaxAnnotationSize),
                                               .doc = "The bar's thickness, in `units`."}),
          field<&ScalebarSettings::size>({.name = "size",
                                          .range = openClosed(0.0, kMaxAnnotationSize),
                                          .doc = "The label's font size (em), in `units`."}),
          field<&ScalebarSettings::margin>(annotationMarginKey()),
          field<&ScalebarSettings::color>(annotationColorKey("Bar and label colour, sRGB.")),
          field<&ScalebarSettings::background>(
              {.name = "background", .doc = "A translucent white box behind bar and label."}),
          field<&ScalebarSettings::units>(annotationUnitsKey()),
      }};
  return s;
}

const Section<OrientationSettings>& orientationSchema() {
  static const Section<OrientationSettings> s{
      .id = "annotate.orientation",
      .path = "annotate.orientation",
      .fields = {
          field<&OrientationSettings::enabled>(
              {.name = "enabled", .enabledWhenPresent = true, .doc = "Whether the mark is drawn."}),
          field<&OrientationSettings::style>(
              {.name = "style",
               .doc = "The world x, y, z axes as the camera sees them, or one arrow to `north`."}),
          field<&OrientationSettings::corner>({.name = "corner", .doc = "Where the mark sits."}),
          field<&OrientationSettings::size>(
              {.name = "size",
               .range = openClosed(0.0, kMaxAnnotationSize),
               .doc = "An axis seen side-on is this long, in `units`; the labels scale with it."}),
          field<&OrientationSettings::north>({.name = "north",
                                              .allowed = "not zero",
                                              .doc = "The world direction the north arrow shows."}),
          field<&OrientationSettings::margin>(annotationMarginKey()),
          field<&OrientationSettings::color>(annotationColorKey(
              "The north arrow's and the labels' colour, sRGB (the triad's x, y, z are red, "
              "green, blue).")),
          field<&OrientationSettings::units>(annotationUnitsKey()),
      }};
  return s;
}

const Section<LightingSettings>& lightingSchema() {
  static const Section<LightingSettings> s{
      .id = "lighting",
      .path = "lighting",
      .fields = {
          field<&LightingSettings::ambient>({.name = "ambient",
                                             .range = closed(0.0, kMaxCoefficient),
                                             .doc = "Weight of the ambient (AO-modulated) term."}),
      }};
  return s;
}

const Section<AmbientOcclusionSettings>& aoSchema() {
  static const Section<AmbientOcclusionSettings> s{
      .id = "lighting.ao",
      .path = "lighting.ao",
      .fields = {
          field<&AmbientOcclusionSettings::samples>(
              {.name = "samples",
               .integers = kAoSamples,
               .doc = "AO rays per camera sample; `0` turns AO off."}),
          field<&AmbientOcclusionSettings::distance>(
              {.name = "distance",
               .range = kPositive,
               .unsetMeans = "4 × the glyph size",
               .doc = "Farthest occluder that counts, world units."}),
          field<&AmbientOcclusionSettings::strength>({.name = "strength",
                                                      .range = kUnitInterval,
                                                      .doc = "`0`: no darkening; `1`: full AO."}),
          field<&AmbientOcclusionSettings::mode>(
              {.name = "mode",
               .doc = "`darken`: colour × (ambient × (1 − o) + light), o = strength × (1 − "
                      "visibility). `lighten` (§5.5.1's print-friendly AO): the lit colour "
                      "blended toward white by o, so crevices turn pale and spend no ink."}),
          field<&AmbientOcclusionSettings::error>(
              {.name = "error",
               .range = openClosed(0.0, kMaxAoError),
               .unsetMeans = "fixed sampling: `samples` rays at every point",
               .doc = "Adaptive AO: trace rays at a point until the estimated standard error of "
                      "its visibility is below this, `samples` rays at most (docs/rendering.md)."}),
          field<&AmbientOcclusionSettings::minSamples>(
              {.name = "min_samples",
               .integers = kAoMinSamples,
               .allowed = "at most `samples` when `error` is set",
               .doc = "Adaptive AO: the pilot rays that choose a point's count, and the fewest "
                      "rays its estimate uses."}),
      }};
  return s;
}

const Section<DirectionalLightSettings>& lightSchema() {
  static const Section<DirectionalLightSettings> s{
      .id = "lighting.light",
      .path = "lighting.light",
      .fields = {
          field<&DirectionalLightSettings::direction>(
              {.name = "direction",
               .allowed = "nonzero",
               .doc = "Towards the directional light; need not be unit length."}),
          field<&DirectionalLightSettings::intensity>(
              {.name = "intensity",
               .range = closed(0.0, kMaxLightIntensity),
               .doc = "Weight of the light's diffuse term."}),
          field<&DirectionalLightSettings::shadows>(
              {.name = "shadows", .doc = "Trace a shadow ray towards the light."}),
      }};
  return s;
}

const Section<DepthCueSettings>& depthCueSchema(std::string_view path) {
  const auto make = [](std::string_view p) {
    return Section<DepthCueSettings>{
        .id = p,
        .path = p,
        .fields = {
            field<&DepthCueSettings::enabled>(
                {.name = "enabled", .enabledWhenPresent = true, .doc = "Whether the cue applies."}),
            field<&DepthCueSettings::start>(
                {.name = "start",
                 .range = atLeast(0.0),
                 .unsetMeans = "the distance to the nearest point of the data's bounding box "
                               "(grown by the glyph size)",
                 .doc = "Where the falloff begins."}),
            field<&DepthCueSettings::end>({.name = "end",
                                           .range = kPositive,
                                           .allowed = "beyond `start`",
                                           .unsetMeans = "the distance to its farthest corner",
                                           .doc = "Where it reaches `minimum`."}),
            field<&DepthCueSettings::minimum>({.name = "minimum",
                                               .range = kUnitInterval,
                                               .doc = "The factor at `end` and beyond."}),
        }};
  };
  static const Section<DepthCueSettings> fog = make("lighting.fog");
  static const Section<DepthCueSettings> attenuation = make("lighting.attenuation");
  return path == attenuation.path ? attenuation : fog;
}

const Section<SsaoSettings>& ssaoSchema() {
  static const Section<SsaoSettings> s{
      .id = "preview.ssao",
      .path = "preview.ssao",
      .fields = {
          field<&SsaoSettings::enabled>(
              {.name = "enabled", .doc = "`false`: visibility 1 everywhere."}),
          field<&SsaoSettings::method>(
              {.name = "method",
               .doc = "`thesis`: GlyphSea's unsharp-masked depth buffer (§3.7, §5.5.1, after Luft "
                      "et al.). `hemisphere`: cosine-weighted rays about the normal, marched "
                      "through the depth buffer."}),
          field<&SsaoSettings::samples>(
              {.name = "samples",
               .integers = kSsaoSamples,
               .doc = "Hemisphere: directions per pixel (4 steps each). Thesis: taps of the depth "
                      "blur."}),
          field<&SsaoSettings::radius>(
              {.name = "radius",
               .range = kPositive,
               .unsetMeans = "`lighting.ao.distance`",
               .doc = "Hemisphere: how far the rays reach, world units (the tracer's AO "
                      "distance)."}),
          field<&SsaoSettings::bias>(
              {.name = "bias",
               .range = atLeast(0.0),
               .unsetMeans = "0.02 × `radius`",
               .doc = "Hemisphere: a step must lie this far behind the visible surface to be "
                      "blocked, world units."}),
          field<&SsaoSettings::thickness>(
              {.name = "thickness",
               .range = kPositive,
               .unsetMeans = "1.5 × the glyph size",
               .doc = "Hemisphere: how thick a surface in the depth buffer is taken to be, world "
                      "units."}),
          field<&SsaoSettings::blurRadius>(
              {.name = "blur_radius",
               .range = kPositive,
               .unsetMeans = "the glyph size",
               .doc = "Thesis: the depth blur's radius in world units at the pixel's depth, so "
                      "the kernel shrinks with distance (§3.7)."}),
          field<&SsaoSettings::exaggeration>(
              {.name = "exaggeration",
               .range = kPositive,
               .doc = "Thesis: s of §5.5.1's occlusion (s · Δ)², clamped to [0, 1]; Δ = blurred − "
                      "depth, in units of `far` − `near`."}),
          field<&SsaoSettings::noise>(
              {.name = "noise",
               .range = closed(0.0, kMaxSsaoNoise),
               .doc = "Thesis: taps are offset by Gaussian noise of up to this many texels "
                      "(§5.5.1: one); a fixed hash of the pixel, never the time."}),
          field<&SsaoSettings::nearPlane>(
              {.name = "near",
               .range = atLeast(0.0),
               .unsetMeans = "the preview's near plane",
               .doc = "Thesis: the occlusion pass's own near plane (§3.7), along the view axis."}),
          field<&SsaoSettings::farPlane>({.name = "far",
                                          .range = kPositive,
                                          .allowed = "beyond `near`",
                                          .unsetMeans = "the preview's far plane",
                                          .doc = "Thesis: its far plane; depths beyond it (and "
                                                 "the background) count as `far`."}),
      }};
  return s;
}

// ------------------------------------------------------------------------------ documentation

namespace {

std::string code(std::string_view text) {
  return "`" + std::string(text) + "`";
}

// A TOML basic string.
std::string tomlString(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string vecText(std::span<const double> v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + formatNumber(v[i]);
  return out + "]";
}

// The type, the default (as TOML) and the allowed values of a row, from its member's type.
struct Described {
  std::string type;
  std::optional<std::string> value;  // nullopt: an unset optional
  std::string allowed;
  std::vector<std::string> choices;
};

std::string eachIn(const Interval& r) {
  if (!r.bounded()) return "finite";
  return std::string(r.twoSided() ? "each in " : "each ") + code(r.describe());
}

std::string rangeText(const Interval& r) {
  return r.bounded() ? code(r.describe()) : "finite";
}

Described describe(const Key& key, const ValueRef& ref) {
  Described d;
  std::visit(
      [&](auto p) {
        using P = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<decltype(p), EnumRef>) {
          d.type = "enum";
          d.value = tomlString(p.name());
          d.choices.assign(p.names->begin(), p.names->end());
        } else if constexpr (std::is_same_v<P, bool>) {
          d.type = "boolean";
          d.value = *p ? "true" : "false";
        } else if constexpr (std::is_same_v<P, int> || std::is_same_v<P, std::int64_t> ||
                             std::is_same_v<P, std::uint64_t>) {
          d.type = "integer";
          d.value = std::to_string(*p);
          d.allowed = code(key.integers.describe());
        } else if constexpr (std::is_same_v<P, std::optional<std::int64_t>>) {
          d.type = "integer";
          if (*p) d.value = std::to_string(**p);
          d.allowed = code(key.integers.describe());
        } else if constexpr (std::is_same_v<P, double>) {
          d.type = "number";
          d.value = formatNumber(*p);
          d.allowed = rangeText(key.range);
        } else if constexpr (std::is_same_v<P, std::optional<double>>) {
          d.type = "number";
          if (*p) d.value = formatNumber(**p);
          d.allowed = rangeText(key.range);
        } else if constexpr (std::is_same_v<P, std::string> ||
                             std::is_same_v<P, std::optional<std::string>> ||
                             std::is_same_v<P, std::filesystem::path>) {
          std::string text;
          bool set = true;
          if constexpr (std::is_same_v<P, std::optional<std::string>>) {
            set = p->has_value();
            if (set) text = **p;
          } else if constexpr (std::is_same_v<P, std::filesystem::path>) {
            set = !p->empty();
            text = p->string();
          } else {
            text = *p;
          }
          if (set) d.value = tomlString(text);
          if (key.stringChoices != nullptr) {
            d.type = "enum";
            d.choices = key.stringChoices();
          } else {
            d.type = "string";
          }
        } else if constexpr (std::is_same_v<P, std::optional<std::filesystem::path>>) {
          d.type = "string";
          if (*p) d.value = tomlString((*p)->string());
        } else if constexpr (std::is_same_v<P, glm::dvec2> ||
                             std::is_same_v<P, std::optional<glm::dvec2>>) {
          d.type = "vec2";
          if constexpr (std::is_same_v<P, glm::dvec2>) {
            d.value = vecText(std::array{p->x, p->y});
          } else if (*p) {
            d.value = vecText(std::array{(*p)->x, (*p)->y});
          }
          d.allowed = eachIn(key.range);
        } else if constexpr (std::is_same_v<P, glm::dvec3> ||
                             std::is_same_v<P, std::optional<glm::dvec3>>) {
          d.type = key.look == KeyLook::Color ? "colour" : "vec3";
          if constexpr (std::is_same_v<P, glm::dvec3>) {
            d.value = vecText(std::array{p->x, p->y, p->z});
          } else if (*p) {
            d.value = vecText(std::array{(*p)->x, (*p)->y, (*p)->z});
          }
          d.allowed = eachIn(key.range);
        } else if constexpr (std::is_same_v<P, glm::ivec3>) {
          d.type = "3 integers";
          d.value = vecText(std::array<double, 3>{double(p->x), double(p->y), double(p->z)});
          d.allowed = "each in " + code(key.integers.describe());
        } else if constexpr (std::is_same_v<P, std::vector<glm::dvec2>>) {
          d.type = "array of [x, y]";
          std::string text = "[";
          for (std::size_t i = 0; i < p->size(); ++i)
            text += (i ? ", " : "") + vecText(std::array{(*p)[i].x, (*p)[i].y});
          d.value = text + "]";
        } else if constexpr (std::is_same_v<P, std::vector<std::string>>) {
          d.type = "array of strings";
          if (!p->empty()) {
            std::string text = "[";
            for (std::size_t i = 0; i < p->size(); ++i)
              text += (i ? ", " : "") + tomlString((*p)[i]);
            d.value = text + "]";
          }
        }
      },
      ref);
  return d;
}

}  // namespace

std::optional<std::string> valueText(const Key& key, const ValueRef& ref) {
  return describe(key, ref).value;
}

namespace {

template <class S>
KeyDoc docOf(const Field<S>& f, const S& defaults) {
  KeyDoc k;
  k.name = std::string(f.key.name);
  k.doc = std::string(f.key.doc);
  k.custom = f.key.readByHand;
  Described d;
  if (f.hasMember()) {
    d = describe(f.key, f.of(defaults));
  } else {
    d.type = std::string(f.key.typeName);
  }
  k.type = f.key.typeName.empty() ? d.type : std::string(f.key.typeName);
  k.choices = d.choices;
  if (f.key.enabledWhenPresent)
    k.defaultText = "`true` when the table is present";
  else if (f.key.required)
    k.defaultText = "required";
  else if (!f.key.unsetMeans.empty())
    k.defaultText = std::string(f.key.unsetMeans);
  else if (d.value)
    k.defaultText = code(*d.value);
  else
    k.defaultText = "unset";
  std::string allowed;
  if (!d.choices.empty()) {
    for (std::size_t i = 0; i < d.choices.size(); ++i)
      allowed += (i ? ", " : "") + code("\"" + d.choices[i] + "\"");
  }
  const bool stringLike = d.type == "string" || d.type == "array of strings" ||
                          d.type == "array of [x, y]" || d.type == "table";
  if (stringLike) {
    allowed = std::string(f.key.allowed);
  } else {
    if (allowed.empty()) allowed = d.allowed;
    if (!f.key.allowed.empty())
      allowed += (allowed.empty() ? "" : "; ") + std::string(f.key.allowed);
  }
  k.allowedText = allowed;
  return k;
}

template <class S>
SectionDoc docOf(const Section<S>& s, const S& defaults = S{}) {
  SectionDoc out;
  out.id = std::string(s.id);
  out.path = std::string(s.path);
  const std::string bracket = s.array ? "[[" : "[";
  const std::string close = s.array ? "]]" : "]";
  out.heading = s.path.empty() ? "the top level" : bracket + std::string(s.path) + close;
  if (!s.when.empty()) out.heading += " with " + std::string(s.when);
  for (const Field<S>& f : s.fields) out.keys.push_back(docOf(f, defaults));
  return out;
}

std::string cell(std::string text) {
  std::string out;
  for (const char c : text) {
    if (c == '|' && (out.empty() || out.back() != '\\')) out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

const std::vector<SectionDoc>& schemaDocs() {
  static const std::vector<SectionDoc> docs = [] {
    std::vector<SectionDoc> v;
    v.push_back(docOf(topLevelSchema()));
    v.push_back(docOf(outputSchema()));
    v.push_back(docOf(cameraSchema()));
    v.push_back(docOf(dataSchema()));
    v.push_back(docOf(fileSeriesSchema()));
    v.push_back(docOf(quakeSchema()));
    v.push_back(docOf(basinSchema()));
    v.push_back(docOf(rawSchema()));
    v.push_back(docOf(npySchema()));
    v.push_back(docOf(vtkSchema()));
    v.push_back(docOf(tableSchema()));
    v.push_back(docOf(hdf5Schema()));
    v.push_back(docOf(xdmfSchema()));
    v.push_back(docOf(memorySchema()));
    v.push_back(docOf(filterSchema()));
    v.push_back(docOf(glyphSchema()));
    v.push_back(docOf(historySchema()));
    v.push_back(docOf(orientationDifferenceSchema()));
    // The dipole's defaults depend on the shape (§5.4.1): show each shape that differs.
    SectionDoc dipole = docOf(dipoleSchema(), defaultDipole(GlyphShape::Ellipsoid));
    const SectionDoc sphere = docOf(dipoleSchema(), defaultDipole(GlyphShape::Sphere));
    for (std::size_t i = 0; i < dipole.keys.size(); ++i)
      if (sphere.keys[i].defaultText != dipole.keys[i].defaultText)
        dipole.keys[i].defaultText += "; sphere: " + sphere.keys[i].defaultText;
    v.push_back(dipole);
    v.push_back(docOf(crossSchema()));
    v.push_back(docOf(ringSchema()));
    v.push_back(docOf(cometSchema()));
    v.push_back(docOf(triglyphSchema()));
    v.push_back(docOf(twigSchema()));
    v.push_back(docOf(haloSchema()));
    v.push_back(docOf(subsampleSchema()));
    v.push_back(docOf(arrowSchema()));
    v.push_back(docOf(isosurfaceSchema()));
    v.push_back(docOf(latticeSchema()));
    v.push_back(docOf(sliceSchema()));
    v.push_back(docOf(planeSchema()));
    v.push_back(docOf(boxSchema()));
    v.push_back(docOf(axesSchema()));
    v.push_back(docOf(colorbarSchema()));
    v.push_back(docOf(textLabelSchema()));
    v.push_back(docOf(scalebarSchema()));
    v.push_back(docOf(orientationSchema()));
    v.push_back(docOf(lightingSchema()));
    v.push_back(docOf(aoSchema()));
    v.push_back(docOf(lightSchema()));
    v.push_back(docOf(depthCueSchema("lighting.fog")));
    v.push_back(docOf(depthCueSchema("lighting.attenuation")));
    v.push_back(docOf(ssaoSchema()));
    v.push_back(docOf(videoSchema()));
    v.push_back(docOf(keyframeSchema()));
    v.push_back(docOf(orbitSchema()));
    v.push_back(docOf(animationSchema()));
    return v;
  }();
  return docs;
}

std::string markdownTable(const SectionDoc& section) {
  std::string out =
      "| key | type | default | allowed | meaning |\n| --- | --- | --- | --- | --- |\n";
  for (const KeyDoc& k : section.keys)
    out += "| " + code(k.name) + " | " + cell(k.type) + " | " + cell(k.defaultText) + " | " +
           cell(k.allowedText) + " | " + cell(k.doc) + " |\n";
  return out;
}

std::string regenerateKeyTables(const std::string& markdown, std::vector<std::string>& unknown) {
  constexpr std::string_view kOpen = "<!-- keys: ";
  constexpr std::string_view kOpenEnd = " -->\n";
  constexpr std::string_view kClose = "<!-- /keys -->";
  std::string out;
  std::size_t at = 0;
  while (true) {
    const std::size_t open = markdown.find(kOpen, at);
    if (open == std::string::npos) break;
    const std::size_t idEnd = markdown.find(kOpenEnd, open);
    const std::size_t close = idEnd == std::string::npos ? idEnd : markdown.find(kClose, idEnd);
    if (close == std::string::npos) break;
    const std::string id = markdown.substr(open + kOpen.size(), idEnd - open - kOpen.size());
    out += markdown.substr(at, idEnd + kOpenEnd.size() - at);
    const auto& docs = schemaDocs();
    const auto section =
        std::ranges::find_if(docs, [&](const SectionDoc& d) { return d.id == id; });
    if (section == docs.end()) {
      unknown.push_back(id);
      out += markdown.substr(idEnd + kOpenEnd.size(), close - idEnd - kOpenEnd.size());
    } else {
      out += markdownTable(*section);
    }
    out += kClose;
    at = close + kClose.size();
  }
  out += markdown.substr(at);
  return out;
}

}  // namespace gt::scene
