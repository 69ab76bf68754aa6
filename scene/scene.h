// The validated scene description: what a scene file says, every default filled in.
//
// Nothing in here is unchecked: scene::loadScene() (scene_parser.h) builds a Scene only after
// every key has been type- and range-checked, so downstream code never re-validates.
// The defaults below are the scene file's: each key's row in scene/scene_schema.cpp reads its
// default from these initialisers, and docs/scene-format.md's tables are generated from the rows.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "geometry/glyph_kinds.h"
#include "materials/texture_kind.h"
#include "scene/visibility_functions.h"

namespace gt::scene {

inline constexpr int kSceneFormatVersion = 1;

enum class PixelFilter { Box, Tent, Gaussian, Mitchell, BlackmanHarris };
enum class PixelType { Auto, UInt8, UInt16, Half, Float };

// Physical units on the print (output.print, output.dpi, halo widths in mm, pt or in).
inline constexpr double kMillimetresPerInch = 25.4;  // exact: the international inch
inline constexpr double kMillimetresPerCentimetre = 10.0;
inline constexpr double kPointsPerInch = 72.0;  // the PostScript (desktop publishing) point

// [output.video]: how a movie (.mp4, .mkv, .webm) is encoded (tracer/video_writer.h).
struct VideoSettings {
  std::string codec = "auto";  // an FFmpeg encoder name; "auto": libx264, or libvpx-vp9 for .webm
  int crf = 18;                // constant rate factor: 0 lossless (x264), 18 visually lossless
  // "yuv420p" (chroma at half resolution: what every player takes) or "yuv444p" (full).
  std::string pixelFormat = "yuv420p";
  std::optional<double> fps;  // frames per second of the file; unset: animation.fps

  bool operator==(const VideoSettings&) const = default;
};

struct OutputSettings {
  std::filesystem::path file = "out.png";  // relative paths resolve against the scene file
  int width = 1920;                        // pixels; output.print resolves to these
  int height = 1080;
  // Dots per inch of the print: set by output.print (which also gives width and height) or by
  // output.dpi. It turns physical units (halo widths in mm) into pixels and is the resolution
  // the image records; unset, the image has no physical size.
  std::optional<double> dpi;
  int samples = 16;  // camera samples per pixel
  PixelFilter filter = PixelFilter::Gaussian;
  double filterRadius = 1.5;             // half-width in pixels
  glm::dvec3 background{1.0, 1.0, 1.0};  // sRGB-encoded components in [0, 1]
  bool transparent = false;              // write alpha; background then has alpha 0
  PixelType pixelType = PixelType::Auto;
  int tileSize = 32;  // scheduling only: never changes the pixels (a tiled file's tile layout)
  // A tiled TIFF or EXR: tiles stream to the file as they finish, so memory stays bounded for
  // images of any size (tracer/image_output.h). PNG has no tiles.
  bool tiled = false;
  VideoSettings video;  // [output.video]: a movie's encoder (-o movie.mp4 with --frames)

  bool operator==(const OutputSettings&) const = default;
};

enum class Projection { Perspective, Orthographic };

// [[camera.keyframe]]: the camera at one camera time; a path passes through every key
// (scene/camera_path.h).
struct CameraKeyframe {
  double time = 0.0;  // camera seconds
  glm::dvec3 position{0.0};
  glm::dvec3 lookAt{0.0};
  glm::dvec3 up{0.0, 0.0, 1.0};
  std::optional<double> fov;         // unset: camera.fov
  std::optional<double> viewHeight;  // unset: camera.view_height

  bool operator==(const CameraKeyframe&) const = default;
};

// [camera.orbit]: a turntable, the camera turned about an axis through a centre.
struct CameraOrbit {
  bool enabled = false;
  glm::dvec3 axis{0.0, 0.0, 1.0};
  double degreesPerSecond = 12.0;    // one turn in 30 s
  std::optional<glm::dvec3> center;  // unset: the camera's look_at

  bool operator==(const CameraOrbit&) const = default;
};

// Below this sine of the angle, up and the view direction give no usable camera frame (the
// parser checks a camera it is given whole; scene/scene_defaults.cpp one whose look_at or
// position is defaulted from the data).
inline constexpr double kMinUpViewSine = 1e-9;

struct CameraSettings {
  Projection projection = Projection::Perspective;
  // Unset position / lookAt are resolved from the data bounds (scene::resolveCamera).
  std::optional<glm::dvec3> position;
  std::optional<glm::dvec3> lookAt;
  glm::dvec3 up{0.0, 0.0, 1.0};
  double fov = 40.0;                      // vertical field of view in degrees (perspective)
  std::optional<double> viewHeight;       // world units spanned vertically (orthographic)
  std::vector<CameraKeyframe> keyframes;  // sorted by time; empty: the camera holds still
  CameraOrbit orbit;

  bool operator==(const CameraSettings&) const = default;
};

enum class SourceTimeFunction { Gaussian, Brune };

// A layered velocity model with a sediment basin beside the quake's vectors (thesis §6.2's
// 2.5 km/s basin surface): delivered as the scalar "vs" (m/s) for isosurfaces, slices and
// colour. Context only: the wavefield stays that of the homogeneous whole space.
// The basin is the lower half of an ellipsoid hanging from the grid's top face (z up); inside
// it vs rises linearly with depth from vs_surface to vs_floor at the bowl's floor; the rock
// around it rises linearly from vs_rock at the top face to the medium's vs at the bottom face.
struct BasinSettings {
  bool enabled = false;
  std::optional<glm::dvec2> center;  // (x, y) of the bowl at the surface; default: grid centre
  std::optional<glm::dvec2> radii;  // horizontal semi-axes; default: kBasinRadiusFraction × extent
  std::optional<double> depth;      // bowl depth; default: kBasinDepthFraction × the z extent
  double vsSurface = 500.0;         // m/s, basin sediment at the surface
  double vsFloor = 2500.0;          // m/s at the bowl's floor: the basin surface's isovalue
  double vsRock = 2800.0;           // m/s, rock at the surface (> vs_floor)

  bool operator==(const BasinSettings&) const = default;
};
inline constexpr double kBasinRadiusFraction = 0.3;
inline constexpr double kBasinDepthFraction = 0.4;

// Parameters of the built-in double-couple point source (scene/quake_source.h).
struct QuakeSettings {
  glm::ivec3 dims{56, 34, 24};              // thesis §6.1 synthetic case
  glm::dvec3 spacing{100.0, 100.0, 100.0};  // metres
  glm::dvec3 origin{0.0, 0.0, 0.0};         // position of grid point (0,0,0), metres
  double vp = 6000.0;                       // P speed, m/s
  double vs = 3464.0;                       // S speed, m/s
  double density = 2700.0;                  // kg/m^3
  double moment = 1.0e15;                   // scalar seismic moment M0, N·m
  SourceTimeFunction stf = SourceTimeFunction::Gaussian;
  double duration = 0.05;  // Gaussian: half-width h; Brune: corner time tau (seconds)
  double strike = 30.0;    // degrees
  double dip = 60.0;       // degrees
  double rake = 90.0;      // degrees
  std::optional<glm::dvec3> sourcePosition;  // default: grid centre
  BasinSettings basin;

  bool operator==(const QuakeSettings&) const = default;
};

enum class DataSourceKind { Quake, Raw, Npy, Vtk, Table, Hdf5, Xdmf, Memory };
// The analytic quake's default time between timesteps (animation frames and the temporal
// filters' differences): a fifth of the default Gaussian half-width, so a pulse spans ~10 steps.
inline constexpr double kQuakeTimeStep = 0.01;
inline constexpr double kFileTimeStep = 1.0;  // files: time counts timesteps unless told
enum class SampleType { Float32, Float64 };
enum class ByteOrder { Little, Big };

// One file, or a numbered series of them (scene/file_series.h). `pattern` holds at most one
// printf integer conversion (%d, %i, %u, %05d, ...); timestep k reads the file numbered
// first + k * stride. Without `count`, the series runs to the highest number present, and a
// number missing in between is an error.
struct FileSeriesSettings {
  std::filesystem::path pattern;  // relative paths resolve against the scene file
  std::int64_t first = 0;
  std::int64_t stride = 1;
  std::optional<std::int64_t> count;

  bool operator==(const FileSeriesSettings&) const = default;
};

// Raw binary grids (scene/raw_reader.h), the AWP-ODC / SORD habit: one file with the
// components interleaved (x y z x y z ...), or one file per component; each file holds one
// timestep (series) or `timesteps` of them back to back.
struct RawSettings {
  std::vector<FileSeriesSettings> files;  // 1: interleaved; == components: one per component
  int components = 3;                     // 3: vectors; 1: a scalar volume
  SampleType type = SampleType::Float32;
  ByteOrder byteOrder = ByteOrder::Little;
  glm::ivec3 dims{0};
  glm::dvec3 spacing{1.0};
  glm::dvec3 origin{0.0};
  std::optional<std::int64_t> timesteps;  // per file; default: file size / one timestep's bytes
  std::uint64_t headerBytes = 0;          // skipped at the start of each file

  bool operator==(const RawSettings&) const = default;
};

// NumPy .npy (scene/npy_reader.h): (nz, ny, nx, 3), (nt, nz, ny, nx, 3) or (N, 6) point tables
// (x, y, z, vx, vy, vz); with components = 1, (nz, ny, nx) or (nt, nz, ny, nx).
struct NpySettings {
  FileSeriesSettings file;
  int components = 3;
  glm::dvec3 spacing{1.0};  // grids only: the file has no geometry
  glm::dvec3 origin{0.0};

  bool operator==(const NpySettings&) const = default;
};

// VTK files: legacy .vtk (scene/vtk_reader.h) or XML .vti/.vtr/.vts/.vtu/.vtp/.pvd
// (scene/vtk_xml_reader.h), told apart by the extension.
struct VtkSettings {
  FileSeriesSettings file;
  std::string vectors;  // name of the VECTORS array (or SCALARS with components = 1); "" = first
  int components = 3;

  bool operator==(const VtkSettings&) const = default;
};

// CSV or whitespace-separated point tables (scene/table_reader.h), the thesis's "Galaxy".
struct TableSettings {
  FileSeriesSettings file;
  // Column names in file order when the file has no header line; empty: the header names them.
  std::vector<std::string> columns;
  // Which columns are the position and the vector (for components = 1, vx is the scalar).
  std::string x = "x", y = "y", z = "z", vx = "vx", vy = "vy", vz = "vz";
  int components = 3;

  bool operator==(const TableSettings&) const = default;
};

// Arrays handed over in memory (scene/memory_source.h: the Python module's Scene.set_grid and
// set_points). The parser reads spacing and origin ([data] source = "memory"); the arrays are no
// scene key: the caller attaches them after parsing, and a scene file cannot hold them.
class MemoryField;
struct MemorySettings {
  glm::dvec3 spacing{1.0};  // grids only, as for npy
  glm::dvec3 origin{0.0};
  std::shared_ptr<const MemoryField> field;  // null: no arrays attached (an error to render)
  std::string given;  // what was attached, in words (MemoryField::description), for toToml

  bool operator==(const MemorySettings&) const = default;
};

// A named per-point scalar and where a file keeps it (an HDF5 dataset path or an XDMF
// attribute name): [data] scalars = { mass = "/PartType1/Masses" }.
struct ScalarSource {
  std::string name;
  std::string path;

  bool operator==(const ScalarSource&) const = default;
};

enum class Hdf5Preset { None, Gadget };

// HDF5 datasets (scene/hdf5_reader.h): vectors (N, 3) at `positions`, or (nz, ny, nx, 3) on a
// grid; or three scalar datasets; a leading axis of either is the time series.
struct Hdf5Settings {
  FileSeriesSettings file;
  Hdf5Preset preset = Hdf5Preset::None;
  int particles = 1;                    // gadget: the PartTypeN group
  std::string vectors;                  // dataset path; "" with components, or the preset's
  std::vector<std::string> components;  // three scalar dataset paths instead of `vectors`
  std::string positions;                // (N, 3) points; "": a grid (gadget: Coordinates)
  std::vector<ScalarSource> scalars;
  glm::dvec3 spacing{1.0};  // grids, unless the attributes below name them
  glm::dvec3 origin{0.0};
  std::string spacingAttribute;  // "name" (of the vectors dataset) or "/object@name"
  std::string originAttribute;

  bool operator==(const Hdf5Settings&) const = default;
};

// XDMF 2 or 3 (scene/xdmf_reader.h): an .xmf file and its HDF5 or inline heavy data.
struct XdmfSettings {
  FileSeriesSettings file;
  std::string vectors;                  // attribute name; "": the first Vector attribute
  std::vector<std::string> components;  // three scalar attributes instead
  std::vector<ScalarSource> scalars;

  bool operator==(const XdmfSettings&) const = default;
};

struct DataSettings {
  DataSourceKind source = DataSourceKind::Quake;
  double time = 0.35;                    // seconds; file sources: the nearest timestep's time
  std::optional<std::int64_t> timestep;  // file sources: selects timestep k instead of time
  // File sources: the time of timestep 0 and the time between timesteps.
  // Defaults: 0 and, for the analytic quake, kQuakeTimeStep seconds; for files, 1.
  double timeStart = 0.0;
  double timeStep = kQuakeTimeStep;
  QuakeSettings quake;
  RawSettings raw;
  NpySettings npy;
  VtkSettings vtk;
  TableSettings table;
  MemorySettings memory;
  Hdf5Settings hdf5;
  XdmfSettings xdmf;

  bool operator==(const DataSettings&) const = default;
};

enum class GlyphShape { Sphere, Ellipsoid, Comet, Arrow, Triglyph, Square, Twig };
// One enum per concept, in the lowest layer that needs it.
using ArrowBase = geometry::ArrowBase;
using Texture = materials::TextureKind;
// The visibility function of §2.5: the smooth operators of §2.5.1 of a quantity (scale_by),
// the Bézier curve of §2.5.2, and the temporal ones of §2.5.3 and §2.5.4.
enum class ScaleMapping {
  Linear,
  Log,
  Power,
  Exponential,
  Uniform,
  Bezier,
  LinearHistory,
  OrientationDifference
};
// The filter that gives each glyph its vector (§5.2 OrientationF4D; §1.2 for the derivatives):
// the data as read (velocity, for seismic output), its time derivative or integral, or a
// derived field of §1.2.4 (of the data's vectors).
enum class OrientationSource { Velocity, Acceleration, Displacement, Curl, MagnitudeGradient };
// Where data-dependent ranges (magnitude_max, color_range) come from when they are not given.
enum class AutoRange { Frame, Series };
enum class ZeroVectorLook { Hide, Dot };
// What the visibility value of §2.5 drives: glyph scale (§2.6), opacity (§2.7) or both.
enum class VisibilityTarget { Scale, Opacity, Both };
// How [glyphs.subsample] thins the points (scene/glyph_subset.h): not at all, a random subset,
// or an even spatial spread (Poisson-disk).
enum class SubsampleMethod { None, Random, Uniform };

// [glyphs.subsample]: a subset of the data points, chosen by index and position only (never by
// the values), so every frame of a series draws the same points.
struct SubsampleSettings {
  SubsampleMethod method = SubsampleMethod::None;
  std::optional<std::int64_t> count;  // how many points to keep; or
  std::optional<double> fraction;     // that fraction of the points the stride keeps
  std::optional<std::int64_t> seed;   // default: the scene's seed

  bool operator==(const SubsampleSettings&) const = default;
};

// Dipole constants of thesis §5.4.1; the defaults depend on the shape (see defaultDipole()).
struct DipoleSettings {
  double exponent = 100.0;  // s
  double ka = 0.7;
  double kd = 0.4;
  double ks = 0.6;

  bool operator==(const DipoleSettings&) const = default;
};

// Cross-mark texture (thesis §2.2.5, §5.4.2); angles in degrees.
struct CrossSettings {
  double armAngle = 0.08 * 180.0;  // θε = 0.08π (§5.4.2)
  double spotAngle = 35.0;         // the dark tail spot's angular radius (ours; 0 = none)
  bool operator==(const CrossSettings&) const = default;
};

// Concentric-ring texture (§2.2.6, §5.4.3): bands of x = v·n; an upper end may be +inf.
struct RingSettings {
  std::vector<glm::dvec2> intervals{
      {-0.05, 0.25}, {0.63, 0.75}, {0.97, std::numeric_limits<double>::infinity()}};
  glm::dvec3 color{0.05, 0.05, 0.05};  // sRGB
  bool operator==(const RingSettings&) const = default;
};

// Comet (thesis §2.1.4, §5.3.4): a hemisphere head of radius head_ratio · size joined to a
// half-spheroid tail; 2 · size long in all (geometry/comet.h).
struct CometSettings {
  double headRatio = 0.35;
  bool operator==(const CometSettings&) const = default;
};

// Arrow (§2.1.7): a cylinder shaft and a cone head with disc caps, 2 · size long
// (geometry/arrow.h). Ratios are fractions of size.
struct ArrowSettings {
  double shaftRatio = 0.12;
  double headLengthRatio = 0.6;
  double headRadiusRatio = 0.3;
  ArrowBase base = ArrowBase::Centred;
  bool operator==(const ArrowSettings&) const = default;
};

// Triglyph (§2.1.6): a triangular prism along the vector, 2 · size long, tapering to the head,
// cel-shaded with dark edges (geometry/triglyph.h).
struct TriglyphSettings {
  double radiusRatio = 0.3;  // tail cap circumradius / size
  double taper = 0.5;        // head cap / tail cap
  double edgeWidth = 0.03;   // dark edge band, as a fraction of size (0: none)
  bool operator==(const TriglyphSettings&) const = default;
};

// Twig (§2.1.5, §5.3.5): a round tube from the data point to p0 + s·v (geometry/twig.h).
struct TwigSettings {
  std::optional<double> lengthScale;  // s; default 2 · size / magnitude_max
  double radiusRatio = 0.05;
  bool operator==(const TwigSettings&) const = default;
};

// Halos (§2.2.3): dark outlines as ray-traced silhouette shells.
enum class HaloStyle { None, Hard, Soft };
// Size: a fraction of the glyph size; Pixels: pixels of the image; Millimetres, Points, Inches:
// a length on the print, which needs output.dpi (the parser makes sure it is set).
enum class HaloUnits { Size, Pixels, Millimetres, Points, Inches };
// Units per inch of a physical halo unit; nullopt for Size and Pixels.
std::optional<double> unitsPerInch(HaloUnits units);
struct HaloSettings {
  HaloStyle style = HaloStyle::None;
  double width = 0.15;  // in `units`
  HaloUnits units = HaloUnits::Size;
  glm::dvec3 color{0.0, 0.0, 0.0};  // sRGB
  bool castsAo = false;
  bool castsShadows = false;
  bool operator==(const HaloSettings&) const = default;
};

struct GlyphSettings {
  GlyphShape shape = GlyphShape::Ellipsoid;
  Texture texture = Texture::Dipole;
  std::optional<double> size;  // major radius at full visibility, world units; default 0.5·spacing
  double ellipsoidRatio = 0.35;               // minor / major radius (§2.1.3)
  ScaleMapping scale = ScaleMapping::Linear;  // §2.5.1
  double scaleFactor = 1.0;                   // the exaggeration s of §2.5.1
  std::optional<double> magnitudeMax;         // magnitude of visibility 1; default: data maximum
  double minScale = 0.0;                      // glyphs below this fraction of size are culled
  std::string colormap = "viridis";
  std::optional<glm::dvec2> colorRange;  // default: data [min, max] of magnitude
  std::optional<glm::dvec3> color;       // constant sRGB colour instead of the colormap
  double jitter = 0.0;  // §2.3: maximum offset as a fraction of the cell, in [0, 0.5]
  ZeroVectorLook zeroVectors = ZeroVectorLook::Hide;
  double opacity = 1.0;  // constant opacity, multiplied by visibility when visibility_to has it
  // The quantity the visibility function reads (scene/quantities.h): "magnitude" of the glyph's
  // vector, a component, a derived field or a named scalar of the file.
  std::string scaleBy = "magnitude";
  BezierParams bezier;                                // scale = "bezier" (§2.5.2)
  LinearHistoryParams history;                        // scale = "linear_history" (§2.5.3)
  OrientationDifferenceParams orientationDifference;  // scale = "orientation_difference"
  std::string colorBy = "magnitude";                  // the quantity the colormap reads
  AutoRange autoRange = AutoRange::Frame;
  ColorJitterParams colorJitter;  // §3.4
  VisibilityTarget visibilityTo = VisibilityTarget::Scale;
  DipoleSettings dipole;  // resolved per shape when not given
  CometSettings comet;
  ArrowSettings arrow;
  CrossSettings cross;
  RingSettings rings;
  TriglyphSettings triglyph;
  TwigSettings twig;
  HaloSettings halo;
  glm::ivec3 stride{1, 1, 1};  // grids: every sx-th, sy-th and sz-th point along i, j and k
  SubsampleSettings subsample;

  bool operator==(const GlyphSettings&) const = default;
};

// [filters]: the stages between the data and the glyphs (thesis §5.2).
struct FilterSettings {
  OrientationSource orientation = OrientationSource::Velocity;
  double displace = 0.0;  // §2.4: positions move by displace × displacement (0: off)

  bool operator==(const FilterSettings&) const = default;
};

// ------------------------------------------------------------------------------ context
// Scene objects around the glyphs (thesis chapter 3), sharing their AO, shadows and
// transparency. Colours are sRGB; a `field` names a quantity of the frame (the names of
// glyphs.color_by: "magnitude", a component, a derived field, or a scalar of the data, such as
// the quake basin's "vs").

// How a context object is shaded: lit like a diffuse glyph (ambient × AO + the light, with
// shadows), or its colour as is (exact colormap colours on a slice, true colours on a map).
enum class ContextTexture { Diffuse, Flat };

// [[context.isosurface]] (§3.2): marching tetrahedra on the grid, then CGAL.
struct IsosurfaceSettings {
  std::string field = "magnitude";
  double value = 0.0;                  // the isovalue (required)
  glm::dvec3 color{0.80, 0.72, 0.60};  // sand: sediment, the usual basin colour
  std::optional<std::string> colorBy;  // colour by a second quantity instead, through `colormap`
  std::string colormap = "viridis";
  std::optional<glm::dvec2> colorRange;  // default: that quantity's range on the surface
  double opacity = 1.0;
  ContextTexture texture = ContextTexture::Diffuse;
  int smoothing = 0;                        // smoothing iterations after extraction
  std::optional<std::int64_t> targetFaces;  // decimate to about this many triangles

  bool operator==(const IsosurfaceSettings&) const = default;
};

// [[context.lattice]] (§3.1): lines through the (displaced) grid points.
using LatticeKind = geometry::LatticeKind;
struct LatticeSettings {
  LatticeKind kind = LatticeKind::Kelp;
  double density = 12.0;               // §3.1: samples = max(⌊density·dim/max(dims)⌋, 2)
  double radius = 0.08;                // tube radius, as a fraction of the glyph size
  glm::dvec3 color{0.25, 0.45, 0.30};  // kelp green
  double opacity = 1.0;
  ContextTexture texture = ContextTexture::Diffuse;

  bool operator==(const LatticeSettings&) const = default;
};

// [[context.slice]] (§3.3.1): an axis-aligned plane through the grid, coloured by a field.
struct SliceSettings {
  int axis = 2;                    // 0, 1, 2 for "x", "y", "z": the plane's normal
  std::optional<double> position;  // world coordinate along the axis; default: the grid's middle
  std::string field = "magnitude";
  std::string colormap = "viridis";
  std::optional<glm::dvec2> colorRange;  // default: the field's robust range on the frame
  double opacity = 1.0;
  ContextTexture texture = ContextTexture::Diffuse;

  bool operator==(const SliceSettings&) const = default;
};

// [[context.plane]]: a rectangle origin + s·edge_u + t·edge_v, (s, t) in [0, 1]², showing an
// image (a map, §6.1's geographic context) or a time-dependent 2-D field (a fault's slip rate,
// §3.3.2), or one colour.
enum class PlaneKind { Color, Map, Fault };
struct PlaneSettings {
  PlaneKind kind = PlaneKind::Color;
  glm::dvec3 origin{0.0};
  glm::dvec3 edgeU{1.0, 0.0, 0.0};
  glm::dvec3 edgeV{0.0, 1.0, 0.0};
  glm::dvec3 color{0.7, 0.7, 0.7};
  std::filesystem::path image;  // map: any image OpenImageIO reads; (0, 0) at `origin`
  DataSettings data;            // fault: a scalar (components = 1) file source, nx × ny × 1
  std::string colormap = "inferno";
  std::optional<glm::dvec2> colorRange;  // fault: default the field's range at the frame
  double opacity = 1.0;
  ContextTexture texture = ContextTexture::Diffuse;

  bool operator==(const PlaneSettings&) const = default;
};

// [context.box]: the data's bounding box as thin tubes.
struct BoxSettings {
  bool enabled = false;
  double radius = 0.05;  // a fraction of the glyph size
  glm::dvec3 color{0.1, 0.1, 0.1};
  ContextTexture texture = ContextTexture::Diffuse;

  bool operator==(const BoxSettings&) const = default;
};

// A size of something drawn over the render (axis labels, annotations): pixels of the image, or
// a length on the print (mm, pt, in), which needs output.dpi or output.print (the halo's rule;
// the parser checks).
enum class LengthUnits { Pixels, Millimetres, Points, Inches };
// Units per inch of a physical unit; nullopt for Pixels.
std::optional<double> unitsPerInch(LengthUnits units);

// [context.axes]: tick marks on the box edges that face the viewer, chosen for each frame's
// camera, with labels drawn over the render (frame/axes.h gives the rule).
struct AxesSettings {
  bool enabled = false;
  std::string xTitle = "x";
  std::string yTitle = "y";
  std::string zTitle = "z";
  std::string xUnits;
  std::string yUnits;
  std::string zUnits;
  double scale = 1.0;        // labels show world coordinates × scale
  int tickCount = 5;         // ticks wanted per axis (niceTicks' target)
  double tickLength = 0.02;  // a fraction of the box diagonal
  double radius = 0.05;      // a fraction of the glyph size, as the box's
  glm::dvec3 color{0.1, 0.1, 0.1};
  ContextTexture texture = ContextTexture::Diffuse;
  bool grid = false;
  double gridRadius = 0.025;  // a fraction of the glyph size
  glm::dvec3 gridColor{0.6, 0.6, 0.6};
  double fontSize = 20.0;  // in fontUnits
  LengthUnits fontUnits = LengthUnits::Pixels;
  glm::dvec3 labelColor{0.1, 0.1, 0.1};  // sRGB

  bool operator==(const AxesSettings&) const = default;
};

struct ContextSettings {
  std::vector<IsosurfaceSettings> isosurfaces;
  std::vector<LatticeSettings> lattices;
  std::vector<SliceSettings> slices;
  std::vector<PlaneSettings> planes;
  BoxSettings box;
  AxesSettings axes;

  bool operator==(const ContextSettings&) const = default;
};

// [colorbar]: the legend of the glyphs' colormap and range (docs/scene-format.md; drawn by
// annotate/colorbar.h).
enum class Corner { TopLeft, TopRight, BottomLeft, BottomRight };
enum class BarOrientation { Vertical, Horizontal };
struct ColorbarSettings {
  bool enabled = false;
  std::optional<std::string> title;  // default: the color_by quantity
  std::string units;
  Corner corner = Corner::TopRight;
  BarOrientation orientation = BarOrientation::Vertical;
  double length = 0.4;          // of the image's height (vertical) or width (horizontal)
  double thickness = 0.025;     // of the image's shorter side
  std::string format = "auto";  // or a printf format such as "%.2f"
  bool background = true;       // a translucent box behind it
  std::optional<std::filesystem::path> svg;  // also write the legend as SVG here
  std::optional<std::filesystem::path> pdf;  // ... and as PDF

  bool operator==(const ColorbarSettings&) const = default;
};

// [annotate]: text, scale bars and an orientation mark drawn over the render, after it, like the
// colorbar (annotate/overlay.h draws them; docs/figures.md documents the keys).
// Every size of an annotation table is in its `units` (LengthUnits).

// [[annotate.text]]: a label at an image corner, or at a 3-D point (`at`).
struct TextLabelSettings {
  std::string text;  // required; placeholders {time:.2f}, {timestep}, ... (scene/label_text.h)
  Corner corner = Corner::TopLeft;  // where it sits when `at` is unset
  std::optional<glm::dvec3> at;     // a world point: the label sits at its projection
  bool leader = false;              // a line from the label to the projected point (needs at)
  glm::dvec2 offset{0.0, 0.0};      // label from the projected point: x right, y up, in units
  double size = 16.0;               // font size (em) in units
  double margin = 12.0;             // image edge to a corner label, in units
  glm::dvec3 color{0.1, 0.1, 0.1};  // sRGB of the text and leader
  bool background = false;          // a translucent white box behind the text
  LengthUnits units = LengthUnits::Pixels;

  bool operator==(const TextLabelSettings&) const = default;
};

// [[annotate.scalebar]]: a bar `length` world units long with its label.
struct ScalebarSettings {
  double length = 1.0;             // world units
  std::string label = "{length}";  // placeholders as for text, plus {length}
  Corner corner = Corner::BottomLeft;
  std::optional<glm::dvec3> at;  // perspective: the bar is to scale at this point's depth
  double thickness = 4.0;        // in units
  double size = 14.0;            // label font size in units
  double margin = 12.0;          // image edge to the bar, in units
  glm::dvec3 color{0.1, 0.1, 0.1};
  bool background = false;
  LengthUnits units = LengthUnits::Pixels;

  bool operator==(const ScalebarSettings&) const = default;
};

// [annotate.orientation]: an x/y/z triad or a north arrow in a corner, turning with the camera.
enum class OrientationStyle { Triad, North };
struct OrientationSettings {
  bool enabled = false;
  OrientationStyle style = OrientationStyle::Triad;
  Corner corner = Corner::BottomRight;
  double size = 60.0;               // arrow length in units; labels are kOrientationLabelSize of it
  glm::dvec3 north{0.0, 1.0, 0.0};  // north arrow: the world direction it shows
  double margin = 12.0;
  glm::dvec3 color{0.1, 0.1, 0.1};
  LengthUnits units = LengthUnits::Pixels;

  bool operator==(const OrientationSettings&) const = default;
};
// Font size of the triad's x, y, z and the arrow's N, as a fraction of the arrow length.
inline constexpr double kOrientationLabelSize = 0.3;

struct AnnotateSettings {
  std::vector<TextLabelSettings> texts;
  std::vector<ScalebarSettings> scalebars;
  OrientationSettings orientation;

  bool operator==(const AnnotateSettings&) const = default;
};

// Depth cues (§3.5, §3.6): both fall off linearly from `start` to `end` (distances from the
// camera position, world units; default: the nearest and farthest point of the data's bounding
// box grown by the glyph size) down to `minimum`. Fog scales each glyph's opacity by the factor
// at its centre; attenuation scales the shaded colour of every surface point.
struct DepthCueSettings {
  bool enabled = false;
  std::optional<double> start;
  std::optional<double> end;
  double minimum = 0.2;

  bool operator==(const DepthCueSettings&) const = default;
};

enum class AoMode { Darken, Lighten };

struct AmbientOcclusionSettings {
  int samples = 16;                // AO rays per camera sample
  std::optional<double> distance;  // max occluder distance; default 4 × glyph size
  double strength = 1.0;           // 0 = no AO, 1 = full
  AoMode mode = AoMode::Darken;    // §5.5.1's print-friendly AO lightens toward white instead
  std::optional<double> error;     // adaptive AO's target standard error; unset: fixed sampling
  int minSamples = 4;              // adaptive AO: pilot rays, and the fewest rays that estimate

  bool operator==(const AmbientOcclusionSettings&) const = default;
};

struct DirectionalLightSettings {
  glm::dvec3 direction{-0.4, -0.6, 1.0};  // towards the light, need not be unit
  double intensity = 0.7;
  bool shadows = false;

  bool operator==(const DirectionalLightSettings&) const = default;
};

struct LightingSettings {
  double ambient = 0.6;
  AmbientOcclusionSettings ao;
  DirectionalLightSettings light;
  DepthCueSettings fog;          // §3.5 "fog of science": opacity falls off with distance
  DepthCueSettings attenuation;  // §3.6: light falls off with distance

  bool operator==(const LightingSettings&) const = default;
};

// [preview.ssao]: the GL preview's screen-space ambient occlusion (preview/preview_renderer.h),
// which stands in for the tracer's ray-traced AO. Either method writes the same term as the
// tracer's AO AOV: visibility in [0, 1], 1 = open, before lighting (lighting.ao.strength and
// mode are applied afterwards, as in the tracer). It runs only where the tracer would trace AO
// (lighting.ao.samples > 0).
//   thesis:     §3.7 / §5.5.1 after Luft et al. 2006: the linear depth in [near, far] is blurred
//               over `blur_radius` (world units at the pixel's depth: the kernel shrinks with
//               depth, §3.7), Δ = blurred − depth, occlusion = clamp((s · max(−Δ, 0))², 0, 1) with
//               s = exaggeration (§5.5.1); tap positions are offset by Gaussian noise of up to
//               `noise` texels (§5.5.1).
//   hemisphere: rays in the normal-oriented hemisphere, cosine-weighted like the tracer's, marched
//               through the depth buffer up to `radius`; a step more than `bias` and less than
//               `thickness` behind the visible surface at its pixel is blocked.
enum class SsaoMethod { Thesis, Hemisphere };
struct SsaoSettings {
  bool enabled = true;
  SsaoMethod method = SsaoMethod::Hemisphere;
  int samples = 16;                 // hemisphere: directions; thesis: blur taps
  std::optional<double> radius;     // hemisphere, world units; default lighting.ao.distance
  std::optional<double> bias;       // hemisphere, world units; default kSsaoBiasPerRadius × radius
  std::optional<double> thickness;  // hemisphere, world units; default kSsaoThicknessPerSize × size
  std::optional<double> blurRadius;  // thesis, world units; default the glyph size
  double exaggeration = 12.0;  // thesis: s of §5.5.1's (Δ · s)², Δ in units of far − near
  double noise = 1.0;          // thesis: tap offsets of up to this many texels (§5.5.1)
  std::optional<double> nearPlane;  // thesis: the occlusion pass's own near/far (§3.7, §5.5.1);
  std::optional<double> farPlane;   // default: the preview's planes, fitted to the glyphs

  bool operator==(const SsaoSettings&) const = default;
};
inline constexpr double kSsaoBiasPerRadius = 0.02;
// How thick a surface in the depth buffer is taken to be, in glyph sizes: fitted on
// examples/quake.toml and basin.toml against the tracer (`glyphtrace compare`: RMSE 0.080 and
// 0.060 at 1.5; 0.109 and 0.066 at 1; 0.084 and 0.067 at 2).
inline constexpr double kSsaoThicknessPerSize = 1.5;

// [preview]: settings of the GL preview only; the tracer ignores them.
struct PreviewSettings {
  SsaoSettings ssao;

  bool operator==(const PreviewSettings&) const = default;
};

// [animation]: how movie frame k maps to a camera time (k / fps) and a data time.
struct AnimationSettings {
  double fps = 24.0;
  std::optional<double> duration;  // camera seconds; with data_time, the span it maps onto
  // Data time at camera time 0 and at `duration`, linear between; unset: frame k shows
  // timestep k (the --frames numbering of stills).
  std::optional<glm::dvec2> dataTime;

  bool operator==(const AnimationSettings&) const = default;
};

struct Scene {
  int format = kSceneFormatVersion;
  std::uint64_t seed = 0;
  OutputSettings output;
  CameraSettings camera;
  DataSettings data;
  FilterSettings filters;
  GlyphSettings glyphs;
  ContextSettings context;
  ColorbarSettings colorbar;
  AnnotateSettings annotate;
  LightingSettings lighting;
  PreviewSettings preview;
  AnimationSettings animation;

  std::filesystem::path sourcePath;  // the scene file; empty for scenes built in code
  std::string sourceText;            // its bytes, for the SHA-256 in image metadata

  bool operator==(const Scene&) const = default;
};

// Thesis §5.4.1 constants for each shape.
DipoleSettings defaultDipole(GlyphShape shape);

}  // namespace gt::scene
