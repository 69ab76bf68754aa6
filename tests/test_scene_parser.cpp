// Scene-file parsing: values, defaults, every class of error message, --set overrides, and
// the toToml() round trip.
#include <gtest/gtest.h>

#include <unistd.h>
#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "materials/colormap.h"
#include "scene/scene_enums.h"
#include "scene/scene_parser.h"

namespace gt::scene {
namespace {

namespace fs = std::filesystem;

constexpr const char* kName = "t.toml";

// The parser's error message, or "" when the text is accepted.
std::string errorOf(const std::string& text, const std::vector<Override>& overrides = {}) {
  try {
    parseScene(text, kName, overrides);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

::testing::AssertionResult contains(const std::string& haystack, const std::string& needle) {
  if (haystack.find(needle) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "\"" << haystack << "\" does not contain \"" << needle << "\"";
}

// Scenes compare field by field; where they came from is not part of the scene.
void expectSameScene(const Scene& actual, Scene expected) {
  expected.sourcePath = actual.sourcePath;
  expected.sourceText = actual.sourceText;
  EXPECT_EQ(toToml(actual), toToml(expected));  // readable diff first
  EXPECT_TRUE(actual == expected);              // then every field, written or not
}

// ------------------------------------------------------------------------------ values

constexpr const char* kFullScene = R"(format = 1
seed = 42

[output]
file = "renders/quake.exr"
width = 640
height = 480
samples = 64
filter = "mitchell"
filter_radius = 2.5
background = [0.25, 0.5, 0.75]
transparent = true
pixel_type = "half"
tile_size = 16

[camera]
projection = "orthographic"
position = [1000, -2000, 3000]
look_at = [2800, 1700, 1200]
up = [0, 1, 0]
fov = 30
view_height = 4500.5

[data]
source = "quake"
time = 1.25
dims = [10, 20, 30]
spacing = [50, 60.5, 70]
origin = [-100, -200.5, 0]
vp = 5000
vs = 2900
density = 2500
moment = 2e16
stf = "brune"
duration = 0.125
strike = 45
dip = 30
rake = -90
source_position = [250, 500, 750]

[glyphs]
shape = "sphere"
texture = "diffuse"
size = 25
ellipsoid_ratio = 0.5
scale = "log"
scale_factor = 2
magnitude_max = 2.5e-3
min_scale = 0.1
colormap = "magma"
color_range = [0, 2.5e-3]
color = [0.9, 0.1, 0.2]
jitter = 0.25
zero_vectors = "dot"

[glyphs.dipole]
exponent = 50
ka = 1.5
kd = 0.5
ks = 2

[lighting]
ambient = 0.3

[lighting.ao]
samples = 8
distance = 150
strength = 0.5

[lighting.light]
direction = [1, 2, 3]
intensity = 2
shadows = true

[preview.ssao]
enabled = false
method = "thesis"
samples = 24
radius = 90
bias = 1.5
thickness = 40
blur_radius = 30
exaggeration = 20
noise = 0.5
near = 100
far = 9000
)";

TEST(SceneParser, FullSceneParsesEveryKey) {
  const Scene s = parseScene(kFullScene, kName, {}, "/scenes");
  EXPECT_EQ(s.format, 1);
  EXPECT_EQ(s.seed, 42u);

  EXPECT_EQ(s.output.file, fs::path("/scenes/renders/quake.exr"));
  EXPECT_EQ(s.output.width, 640);
  EXPECT_EQ(s.output.height, 480);
  EXPECT_EQ(s.output.samples, 64);
  EXPECT_EQ(s.output.filter, PixelFilter::Mitchell);
  EXPECT_EQ(s.output.filterRadius, 2.5);
  EXPECT_EQ(s.output.background, glm::dvec3(0.25, 0.5, 0.75));
  EXPECT_TRUE(s.output.transparent);
  EXPECT_EQ(s.output.pixelType, PixelType::Half);
  EXPECT_EQ(s.output.tileSize, 16);

  EXPECT_EQ(s.camera.projection, Projection::Orthographic);
  EXPECT_EQ(s.camera.position, glm::dvec3(1000, -2000, 3000));
  EXPECT_EQ(s.camera.lookAt, glm::dvec3(2800, 1700, 1200));
  EXPECT_EQ(s.camera.up, glm::dvec3(0, 1, 0));
  EXPECT_EQ(s.camera.fov, 30.0);
  EXPECT_EQ(s.camera.viewHeight, 4500.5);

  EXPECT_EQ(s.data.source, DataSourceKind::Quake);
  EXPECT_EQ(s.data.time, 1.25);
  const QuakeSettings& q = s.data.quake;
  EXPECT_EQ(q.dims, glm::ivec3(10, 20, 30));
  EXPECT_EQ(q.spacing, glm::dvec3(50, 60.5, 70));
  EXPECT_EQ(q.origin, glm::dvec3(-100, -200.5, 0));
  EXPECT_EQ(q.vp, 5000.0);
  EXPECT_EQ(q.vs, 2900.0);
  EXPECT_EQ(q.density, 2500.0);
  EXPECT_EQ(q.moment, 2e16);
  EXPECT_EQ(q.stf, SourceTimeFunction::Brune);
  EXPECT_EQ(q.duration, 0.125);
  EXPECT_EQ(q.strike, 45.0);
  EXPECT_EQ(q.dip, 30.0);
  EXPECT_EQ(q.rake, -90.0);
  EXPECT_EQ(q.sourcePosition, glm::dvec3(250, 500, 750));

  const GlyphSettings& g = s.glyphs;
  EXPECT_EQ(g.shape, GlyphShape::Sphere);
  EXPECT_EQ(g.texture, Texture::Diffuse);
  EXPECT_EQ(g.size, 25.0);
  EXPECT_EQ(g.ellipsoidRatio, 0.5);
  EXPECT_EQ(g.scale, ScaleMapping::Log);
  EXPECT_EQ(g.scaleFactor, 2.0);
  EXPECT_EQ(g.magnitudeMax, 2.5e-3);
  EXPECT_EQ(g.minScale, 0.1);
  EXPECT_EQ(g.colormap, "magma");
  EXPECT_EQ(g.colorRange, glm::dvec2(0, 2.5e-3));
  EXPECT_EQ(g.color, glm::dvec3(0.9, 0.1, 0.2));
  EXPECT_EQ(g.jitter, 0.25);
  EXPECT_EQ(g.zeroVectors, ZeroVectorLook::Dot);
  EXPECT_EQ(g.dipole.exponent, 50.0);
  EXPECT_EQ(g.dipole.ka, 1.5);
  EXPECT_EQ(g.dipole.kd, 0.5);
  EXPECT_EQ(g.dipole.ks, 2.0);

  EXPECT_EQ(s.lighting.ambient, 0.3);
  EXPECT_EQ(s.lighting.ao.samples, 8);
  EXPECT_EQ(s.lighting.ao.distance, 150.0);
  EXPECT_EQ(s.lighting.ao.strength, 0.5);
  EXPECT_EQ(s.lighting.light.direction, glm::dvec3(1, 2, 3));
  EXPECT_EQ(s.lighting.light.intensity, 2.0);
  EXPECT_TRUE(s.lighting.light.shadows);

  const SsaoSettings& ssao = s.preview.ssao;
  EXPECT_FALSE(ssao.enabled);
  EXPECT_EQ(ssao.method, SsaoMethod::Thesis);
  EXPECT_EQ(ssao.samples, 24);
  EXPECT_EQ(ssao.radius, 90.0);
  EXPECT_EQ(ssao.bias, 1.5);
  EXPECT_EQ(ssao.thickness, 40.0);
  EXPECT_EQ(ssao.blurRadius, 30.0);
  EXPECT_EQ(ssao.exaggeration, 20.0);
  EXPECT_EQ(ssao.noise, 0.5);
  EXPECT_EQ(ssao.nearPlane, 100.0);
  EXPECT_EQ(ssao.farPlane, 9000.0);

  EXPECT_EQ(s.sourceText, kFullScene);
}

TEST(SceneParser, EmptySceneIsTheDefaultScene) {
  const Scene s = parseScene("", kName);
  EXPECT_TRUE(s == Scene{});
  EXPECT_EQ(toToml(s), toToml(Scene{}));
  // Empty sections are as good as absent ones.
  expectSameScene(parseScene("[output]\n[camera]\n[data]\n[glyphs.dipole]\n[lighting.ao]\n", kName),
                  Scene{});
}

TEST(SceneParser, DipoleDefaultsFollowTheShape) {
  EXPECT_TRUE(defaultDipole(GlyphShape::Sphere) ==
              (DipoleSettings{.exponent = 10, .ka = 0.8, .kd = 0.3, .ks = 0.8}));
  EXPECT_TRUE(defaultDipole(GlyphShape::Ellipsoid) ==
              (DipoleSettings{.exponent = 100, .ka = 0.7, .kd = 0.4, .ks = 0.6}));

  EXPECT_TRUE(parseScene("[glyphs]\nshape = \"sphere\"\n", kName).glyphs.dipole ==
              defaultDipole(GlyphShape::Sphere));
  // A partial [glyphs.dipole] keeps the shape's values for the keys it leaves out.
  const DipoleSettings partial =
      parseScene("[glyphs]\nshape = \"sphere\"\n[glyphs.dipole]\nka = 2\n", kName).glyphs.dipole;
  EXPECT_TRUE(partial == (DipoleSettings{.exponent = 10, .ka = 2, .kd = 0.3, .ks = 0.8}));
  // The shape may come from an override; the dipole defaults must follow it.
  EXPECT_TRUE(parseScene("", kName, {parseOverride("glyphs.shape=sphere")}).glyphs.dipole ==
              defaultDipole(GlyphShape::Sphere));
}

TEST(SceneParser, IntegersAreAcceptedForFloatKeys) {
  const Scene s = parseScene("[camera]\nfov = 30\n[data]\ntime = 2\n", kName);
  EXPECT_EQ(s.camera.fov, 30.0);
  EXPECT_EQ(s.data.time, 2.0);
}

// ------------------------------------------------------------------------------ unknown keys

TEST(SceneErrors, MisspeltKeySuggestsTheKeyAndListsTheTable) {
  EXPECT_EQ(errorOf("[output]\nwidth = 640\nsampels = 4\n"),
            "t.toml:3:1: output.sampels: unknown key (did you mean 'samples'?); [output] takes: "
            "file, width, height, [output.print], dpi, samples, filter, filter_radius, "
            "background, transparent, pixel_type, tile_size, tiled, [output.video]");
}

TEST(SceneErrors, SuggestionsUseDamerauLevenshteinWithinTwo) {
  // Two adjacent swaps: Levenshtein distance 4, Damerau-Levenshtein 2.
  EXPECT_TRUE(contains(errorOf("[output]\nsmaplse = 4\n"), "(did you mean 'samples'?)"));
  // Three edits from every key: no suggestion, still the list.
  const std::string far = errorOf("[output]\nwxxxh = 4\n");
  EXPECT_TRUE(contains(far, "t.toml:2:1: output.wxxxh: unknown key; [output] takes: file,"));
  EXPECT_FALSE(contains(far, "did you mean"));
}

TEST(SceneErrors, UnknownKeysInNestedTables) {
  EXPECT_TRUE(contains(errorOf("[lighting.ao]\nsample = 4\n"),
                       "t.toml:2:1: lighting.ao.sample: unknown key (did you mean 'samples'?); "
                       "[lighting.ao] takes: samples, distance, strength"));
  EXPECT_TRUE(
      contains(errorOf("[data]\ngrid = 3\n"),
               "data.grid: unknown key; [data] with source = \"quake\" takes: source, "
               "time, timestep, time_start, time_step, dims, spacing, origin, vp, vs, density, "
               "moment, stf, duration, "
               "strike, dip, rake, source_position"));
  EXPECT_TRUE(contains(
      errorOf("top = 1\n"),
      "t.toml:1:1: top: unknown key; the top level takes: format, seed, "
      "[output], [camera], [data], [filters], [glyphs], [context], [colorbar], [annotate], "
      "[lighting], [preview]"));
}

TEST(SceneErrors, UnknownTables) {
  EXPECT_EQ(errorOf("[outptu]\nwidth = 3\n"),
            "t.toml:1:2: outptu: unknown table (did you mean 'output'?); the top level takes: "
            "format, seed, [output], [camera], [data], [filters], [glyphs], [context], [colorbar], "
            "[annotate], [lighting], [preview], [animation]");
  EXPECT_TRUE(contains(errorOf("[glyphs]\nshape = \"sphere\"\n[glyphs.dipol]\nka = 1\n"),
                       "t.toml:3:9: glyphs.dipol: unknown table (did you mean 'dipole'?); "
                       "[glyphs] takes: shape,"));
  EXPECT_TRUE(contains(errorOf("[[output]]\n"), "output: expected a table, found array"));
}

TEST(SceneErrors, TheFirstUnknownKeyInTheFileIsReported) {
  // toml++ keeps keys sorted; the message must still name the one the reader meets first.
  EXPECT_TRUE(contains(errorOf("[output]\nzeta = 1\nalpha = 2\n"), "t.toml:2:1: output.zeta:"));
}

// ------------------------------------------------------------------------------ wrong types

struct MessageCase {
  std::string text;
  std::string message;
};

class WrongType : public ::testing::TestWithParam<MessageCase> {};

TEST_P(WrongType, SaysExpectedAndFound) {
  EXPECT_EQ(errorOf(GetParam().text), GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    SceneErrors, WrongType,
    ::testing::Values(
        MessageCase{"[output]\nwidth = \"big\"",
                    "t.toml:2:9: output.width: expected an integer, found string \"big\"; "
                    "allowed: [1, 65536]"},
        MessageCase{"[output]\nwidth = 12.0",
                    "t.toml:2:9: output.width: expected an integer, found floating-point 12; "
                    "allowed: [1, 65536]"},
        MessageCase{"[camera]\nfov = true",
                    "t.toml:2:7: camera.fov: expected a number, found boolean true; allowed: (0, "
                    "180)"},
        MessageCase{"[output]\ntransparent = 1",
                    "t.toml:2:15: output.transparent: expected a boolean, found integer 1; "
                    "allowed: true, false"},
        MessageCase{"[output]\nbackground = [1, 1]",
                    "t.toml:2:14: output.background: expected an array of 3 numbers, found array "
                    "of 2 elements; allowed: 3 numbers, each in [0, 1]"},
        MessageCase{"[output]\nbackground = 1",
                    "t.toml:2:14: output.background: expected an array of 3 numbers, found "
                    "integer 1; allowed: 3 numbers, each in [0, 1]"},
        MessageCase{"[output]\nbackground = [1, \"x\", 1]",
                    "t.toml:2:18: output.background[1]: expected a number, found string \"x\"; "
                    "allowed: [0, 1]"},
        MessageCase{"[data]\ndims = [10, 2.5, 3]",
                    "t.toml:2:13: data.dims[1]: expected an integer, found floating-point 2.5; "
                    "allowed: [1, 100000]"},
        MessageCase{"[glyphs]\ncolormap = 3",
                    "t.toml:2:12: glyphs.colormap: expected a string, found integer 3; allowed: "
                    "\"viridis\", \"magma\", \"inferno\", \"plasma\", \"cividis\", \"coolwarm\""},
        MessageCase{"[output]\nfile = 3",
                    "t.toml:2:8: output.file: expected a string, found integer 3; allowed: a name "
                    "ending in .png, .tif, .tiff or .exr (any case)"},
        MessageCase{"output = 5",
                    "t.toml:1:10: output: expected a table, found integer 5; allowed: a table"},
        MessageCase{"[lighting]\nao = 2020-01-01",
                    "t.toml:2:6: lighting.ao: expected a table, found date; allowed: a table"},
        MessageCase{"seed = 1.5",
                    "t.toml:1:8: seed: expected an integer, found floating-point 1.5; allowed: "
                    ">= 0"}));

TEST(SceneErrors, NonFiniteNumbersAreRejected) {
  EXPECT_EQ(errorOf("[data]\ntime = nan"),
            "t.toml:2:8: data.time: nan is not a finite number; allowed: any finite number");
  EXPECT_TRUE(contains(errorOf("[data]\ntime = -inf"), "data.time: -inf is not a finite number"));
  EXPECT_TRUE(contains(errorOf("[glyphs]\nsize = inf"),
                       "glyphs.size: inf is not a finite number; allowed: > 0"));
  EXPECT_TRUE(contains(errorOf("[camera]\nposition = [0, nan, 0]"),
                       "t.toml:2:16: camera.position[1]: nan is not a finite number"));
}

// ------------------------------------------------------------------------------ ranges

struct RangeCase {
  std::string table;  // "" for the top level
  std::string key;
  std::string value;  // as written in TOML
  std::string shown;  // as the message prints it
  std::string allowed;
};

std::string sceneWith(const std::string& table, const std::string& key, const std::string& value) {
  return (table.empty() ? "" : "[" + table + "]\n") + key + " = " + value + "\n";
}

class OutOfRange : public ::testing::TestWithParam<RangeCase> {};

TEST_P(OutOfRange, NamesTheRange) {
  const RangeCase& c = GetParam();
  const std::string line = c.table.empty() ? "1" : "2";
  const std::string column = std::to_string(c.key.size() + 4);
  const std::string fullKey = c.table.empty() ? c.key : c.table + "." + c.key;
  EXPECT_EQ(errorOf(sceneWith(c.table, c.key, c.value)),
            "t.toml:" + line + ":" + column + ": " + fullKey + ": " + c.shown +
                " is out of range; allowed: " + c.allowed);
}

INSTANTIATE_TEST_SUITE_P(
    SceneErrors, OutOfRange,
    ::testing::Values(RangeCase{"", "seed", "-1", "-1", ">= 0"},
                      RangeCase{"", "format", "2", "2", "1"},
                      RangeCase{"", "format", "0", "0", "1"},
                      RangeCase{"output", "width", "0", "0", "[1, 65536]"},
                      RangeCase{"output", "width", "65537", "65537", "[1, 65536]"},
                      RangeCase{"output", "height", "0", "0", "[1, 65536]"},
                      RangeCase{"output", "height", "65537", "65537", "[1, 65536]"},
                      RangeCase{"output", "samples", "0", "0", "[1, 65536]"},
                      RangeCase{"output", "samples", "65537", "65537", "[1, 65536]"},
                      RangeCase{"output", "filter_radius", "0", "0", "(0, 8]"},
                      RangeCase{"output", "filter_radius", "8.001", "8.001", "(0, 8]"},
                      RangeCase{"output", "tile_size", "0", "0", "[1, 4096]"},
                      RangeCase{"output", "tile_size", "4097", "4097", "[1, 4096]"},
                      RangeCase{"camera", "fov", "0", "0", "(0, 180)"},
                      RangeCase{"camera", "fov", "180", "180", "(0, 180)"},
                      RangeCase{"camera", "view_height", "0", "0", "> 0"},
                      RangeCase{"data", "vp", "0", "0", "> 0"},
                      RangeCase{"data", "vs", "-1", "-1", "> 0"},
                      RangeCase{"data", "density", "0", "0", "> 0"},
                      RangeCase{"data", "moment", "-1e15", "-1e+15", "> 0"},
                      RangeCase{"data", "duration", "0", "0", "> 0"},
                      RangeCase{"data", "strike", "-0.5", "-0.5", "[0, 360]"},
                      RangeCase{"data", "strike", "360.5", "360.5", "[0, 360]"},
                      RangeCase{"data", "dip", "-1", "-1", "[0, 90]"},
                      RangeCase{"data", "dip", "91", "91", "[0, 90]"},
                      RangeCase{"data", "rake", "-181", "-181", "[-180, 180]"},
                      RangeCase{"data", "rake", "181", "181", "[-180, 180]"},
                      RangeCase{"glyphs", "size", "0", "0", "> 0"},
                      RangeCase{"glyphs", "ellipsoid_ratio", "0", "0", "(0, 1]"},
                      RangeCase{"glyphs", "ellipsoid_ratio", "1.01", "1.01", "(0, 1]"},
                      RangeCase{"glyphs", "scale_factor", "0", "0", "> 0"},
                      RangeCase{"glyphs", "magnitude_max", "-1", "-1", "> 0"},
                      RangeCase{"glyphs", "min_scale", "-0.1", "-0.1", "[0, 1)"},
                      RangeCase{"glyphs", "min_scale", "1", "1", "[0, 1)"},
                      RangeCase{"glyphs", "jitter", "-0.01", "-0.01", "[0, 0.5]"},
                      RangeCase{"glyphs", "jitter", "0.51", "0.51", "[0, 0.5]"},
                      RangeCase{"glyphs.dipole", "exponent", "0.99", "0.99", ">= 1"},
                      RangeCase{"glyphs.dipole", "ka", "-0.1", "-0.1", "[0, 4]"},
                      RangeCase{"glyphs.dipole", "ka", "4.1", "4.1", "[0, 4]"},
                      RangeCase{"glyphs.dipole", "kd", "-0.1", "-0.1", "[0, 4]"},
                      RangeCase{"glyphs.dipole", "kd", "4.1", "4.1", "[0, 4]"},
                      RangeCase{"glyphs.dipole", "ks", "-0.1", "-0.1", "[0, 4]"},
                      RangeCase{"glyphs.dipole", "ks", "4.1", "4.1", "[0, 4]"},
                      RangeCase{"lighting", "ambient", "-0.1", "-0.1", "[0, 4]"},
                      RangeCase{"lighting", "ambient", "4.5", "4.5", "[0, 4]"},
                      RangeCase{"lighting.ao", "samples", "-1", "-1", "[0, 4096]"},
                      RangeCase{"lighting.ao", "samples", "4097", "4097", "[0, 4096]"},
                      RangeCase{"lighting.ao", "distance", "0", "0", "> 0"},
                      RangeCase{"lighting.ao", "strength", "-0.1", "-0.1", "[0, 1]"},
                      RangeCase{"lighting.ao", "strength", "1.1", "1.1", "[0, 1]"},
                      RangeCase{"lighting.light", "intensity", "-0.1", "-0.1", "[0, 16]"},
                      RangeCase{"lighting.light", "intensity", "16.5", "16.5", "[0, 16]"}));

TEST(SceneErrors, ArrayElementsOutOfRange) {
  EXPECT_EQ(errorOf("[output]\nbackground = [0, 1.5, 0]"),
            "t.toml:2:18: output.background[1]: 1.5 is out of range; allowed: [0, 1]");
  EXPECT_EQ(errorOf("[glyphs]\ncolor = [-0.5, 0, 0]"),
            "t.toml:2:10: glyphs.color[0]: -0.5 is out of range; allowed: [0, 1]");
  EXPECT_EQ(errorOf("[data]\nspacing = [1, 1, 0]"),
            "t.toml:2:18: data.spacing[2]: 0 is out of range; allowed: > 0");
  EXPECT_EQ(errorOf("[data]\ndims = [0, 1, 1]"),
            "t.toml:2:9: data.dims[0]: 0 is out of range; allowed: [1, 100000]");
  EXPECT_EQ(errorOf("[data]\ndims = [1, 100001, 1]"),
            "t.toml:2:12: data.dims[1]: 100001 is out of range; allowed: [1, 100000]");
}

// Each inclusive bound must be accepted, so that the ranges above are exactly as documented.
struct BoundCase {
  std::string table;
  std::string key;
  std::string value;
};

class AtTheBound : public ::testing::TestWithParam<BoundCase> {};

TEST_P(AtTheBound, IsAccepted) {
  const BoundCase& c = GetParam();
  EXPECT_EQ(errorOf(sceneWith(c.table, c.key, c.value)), "");
}

INSTANTIATE_TEST_SUITE_P(
    SceneParser, AtTheBound,
    ::testing::Values(
        BoundCase{"", "seed", "0"}, BoundCase{"", "seed", "9223372036854775807"},
        BoundCase{"", "format", "1"}, BoundCase{"output", "width", "1"},
        BoundCase{"output", "width", "65536"}, BoundCase{"output", "height", "65536"},
        BoundCase{"output", "samples", "1"}, BoundCase{"output", "samples", "65536"},
        BoundCase{"output", "filter_radius", "8"}, BoundCase{"output", "tile_size", "1"},
        BoundCase{"output", "tile_size", "4096"}, BoundCase{"output", "background", "[0, 1, 0]"},
        BoundCase{"camera", "fov", "179.9"}, BoundCase{"data", "strike", "0"},
        BoundCase{"data", "strike", "360"}, BoundCase{"data", "dip", "0"},
        BoundCase{"data", "dip", "90"}, BoundCase{"data", "rake", "-180"},
        BoundCase{"data", "rake", "180"}, BoundCase{"data", "time", "-5"},
        BoundCase{"data", "dims", "[100000, 1, 1]"},
        BoundCase{"data", "dims", "[65536, 32768, 1]"},  // exactly 2^31 points
        BoundCase{"glyphs", "ellipsoid_ratio", "1"}, BoundCase{"glyphs", "min_scale", "0"},
        BoundCase{"glyphs", "jitter", "0"}, BoundCase{"glyphs", "jitter", "0.5"},
        BoundCase{"glyphs", "color", "[0, 1, 1]"}, BoundCase{"glyphs.dipole", "exponent", "1"},
        BoundCase{"glyphs.dipole", "ka", "0"}, BoundCase{"glyphs.dipole", "ks", "4"},
        BoundCase{"lighting", "ambient", "0"}, BoundCase{"lighting", "ambient", "4"},
        BoundCase{"lighting.ao", "samples", "0"}, BoundCase{"lighting.ao", "samples", "4096"},
        BoundCase{"lighting.ao", "strength", "0"}, BoundCase{"lighting.ao", "strength", "1"},
        BoundCase{"lighting.light", "intensity", "0"},
        BoundCase{"lighting.light", "intensity", "16"}));

// ------------------------------------------------------------------------------ enumerations

struct EnumCase {
  std::string table;
  std::string key;
  std::string allowed;
};

class BadEnum : public ::testing::TestWithParam<EnumCase> {};

TEST_P(BadEnum, ListsTheChoices) {
  const EnumCase& c = GetParam();
  // "nonsense" is more than two edits from every choice, so no suggestion is made.
  EXPECT_EQ(errorOf(sceneWith(c.table, c.key, "\"nonsense\"")),
            "t.toml:2:" + std::to_string(c.key.size() + 4) + ": " + c.table + "." + c.key +
                ": \"nonsense\" is not one of the choices; allowed: " + c.allowed);
}

INSTANTIATE_TEST_SUITE_P(
    SceneErrors, BadEnum,
    ::testing::Values(
        EnumCase{"output", "filter",
                 "\"box\", \"tent\", \"gaussian\", \"mitchell\", \"blackman-harris\""},
        EnumCase{"output", "pixel_type", "\"auto\", \"uint8\", \"uint16\", \"half\", \"float\""},
        EnumCase{"camera", "projection", "\"perspective\", \"orthographic\""},
        EnumCase{"data", "source",
                 "\"quake\", \"raw\", \"npy\", \"vtk\", \"table\", \"hdf5\", \"xdmf\", \"memory\""},
        EnumCase{"data", "stf", "\"gaussian\", \"brune\""},
        EnumCase{"glyphs", "shape",
                 "\"sphere\", \"ellipsoid\", \"comet\", \"arrow\", \"triglyph\", \"square\", "
                 "\"twig\""},
        EnumCase{"glyphs", "texture", "\"flat\", \"diffuse\", \"dipole\", \"cross\", \"rings\""},
        EnumCase{"glyphs", "scale",
                 "\"linear\", \"log\", \"power\", \"exponential\", \"uniform\", \"bezier\", "
                 "\"linear_history\", \"orientation_difference\""},
        EnumCase{"filters", "orientation",
                 "\"velocity\", \"acceleration\", \"displacement\", \"curl\", "
                 "\"magnitude_gradient\""},
        EnumCase{"glyphs", "auto_range", "\"frame\", \"series\""},
        EnumCase{"glyphs", "colormap",
                 "\"viridis\", \"magma\", \"inferno\", \"plasma\", \"cividis\", \"coolwarm\""},
        EnumCase{"glyphs", "zero_vectors", "\"hide\", \"dot\""}));

TEST(SceneErrors, BadEnumSuggestsACloseChoice) {
  EXPECT_TRUE(contains(errorOf("[output]\nfilter = \"gausian\""),
                       "\"gausian\" is not one of the choices (did you mean 'gaussian'?)"));
}

// ------------------------------------------------------------------------------ syntax

TEST(SceneErrors, SyntaxErrorsCarryTomlPlusPlusPosition) {
  EXPECT_EQ(errorOf("[output]\nwidth = = 3\n"),
            "t.toml:2:9: TOML syntax error: Error while parsing value: could not determine value "
            "type");
  EXPECT_TRUE(contains(errorOf("seed = 1\nseed = 2\n"),
                       "t.toml:2:8: TOML syntax error: Error while parsing key-value pair: cannot "
                       "redefine existing integer 'seed'"));
  EXPECT_TRUE(contains(errorOf("[output]\nfile = \"a.png\n"), "t.toml:2:14: TOML syntax error: "));
}

// TOML allows characters beyond ASCII only in strings and comments; elsewhere toml++ 3.3.0
// reaches __builtin_unreachable (scene/toml_text.h), so the parser refuses them first.
TEST(SceneErrors, NonAsciiOutsideStringsIsRefusedWithItsPlace) {
  EXPECT_EQ(errorOf("[colorbar]\ntitle = \"a\"\nvélocité = 1\n"),
            "t.toml:3:2: TOML syntax error: the character U+00E9 'é' is outside a quoted string; "
            "allowed: characters beyond ASCII only in quoted strings and comments (a key that "
            "needs one is quoted: \"vélocité\" = 1)");
  EXPECT_TRUE(contains(errorOf("# é\nseed = ü1\n"), "t.toml:2:8: "));
  EXPECT_TRUE(contains(errorOf("# é\né = 1 ü\n"), "t.toml:2:1: "));
  EXPECT_TRUE(contains(errorOf("seed = 1\n\xe9\n"),
                       "t.toml:2:1: TOML syntax error: the byte 0xE9 is not part of a UTF-8"));
  // Where TOML allows them, they are read: every kind of string, escapes, comments.
  const char* const titles[] = {
      R"("vélocité")",    R"('vélocité')", "\"\"\"vé\nlo\\\ncité\"\"\"",
      "'''vé\nlocité'''", R"("\"é\\")",    "\"\"\"é\"\"\"\"\"",
  };
  for (const char* title : titles) {
    const std::string text = std::string("# ü ø\n[colorbar] # ü\ntitle = ") + title + " # é\n";
    EXPECT_EQ(errorOf(text), "") << text;
  }
  // After a string closes, the check resumes; columns count characters (the é is one), not bytes.
  EXPECT_TRUE(contains(errorOf("[colorbar]\ntitle = \"é\" ø\n"), "t.toml:2:13: "));
  EXPECT_TRUE(contains(errorOf("[colorbar]\ntitle = '''é''' ø\n"), "t.toml:2:17: "));
  // Bytes that are not UTF-8 are refused inside strings and comments too: toml++ leaves a string
  // there (fuzz_print_units).
  EXPECT_TRUE(contains(errorOf("[colorbar]\ntitle = \"a\xdf\xc9\"\n"),
                       "t.toml:2:11: TOML syntax error: the byte 0xDF is not part of a UTF-8 "
                       "character; allowed: a TOML file is UTF-8 throughout"));
  EXPECT_TRUE(contains(errorOf("# \xff\n"), "t.toml:1:3: "));
  // A quote inside a bare token opens no string, for toml++ as for the check.
  EXPECT_TRUE(contains(errorOf("seed = 12\"é\"\n"), "t.toml:1:11: "));
  // An override value with such a character is a bare word, as any value that is not TOML is.
  const Scene s = parseScene("", kName, {parseOverride("colorbar.title=été")});
  EXPECT_EQ(s.colorbar.title, "été");
}

// ------------------------------------------------------------------------------ cross checks

TEST(SceneErrors, SSpeedMustBeBelowPSpeed) {
  EXPECT_EQ(errorOf("[data]\nvp = 4000\nvs = 4000\n"),
            "t.toml:3:6: data.vs: the S speed data.vs = 4000 is not less than the P speed data.vp "
            "= 4000; allowed: 0 < vs < vp");
  // vs left at its default (3464): the message points at the vp the user did write.
  EXPECT_TRUE(contains(errorOf("[data]\nvp = 3000\n"),
                       "t.toml:2:6: data.vs: the S speed data.vs = 3464 is not less than the P "
                       "speed data.vp = 3000"));
  EXPECT_EQ(errorOf("[data]\nvp = 3465\n"), "");
}

TEST(SceneErrors, GridPointOverflowNamesTheProduct) {
  EXPECT_EQ(errorOf("[data]\ndims = [65536, 32769, 1]\n"),
            "t.toml:2:8: data.dims: 65536 x 32769 x 1 = 2147549184 grid points is too many; "
            "allowed: each in [1, 100000] with a product of at most 2147483648");
  EXPECT_TRUE(contains(errorOf("[data]\ndims = [100000, 100000, 100000]\n"),
                       "= 1000000000000000 grid points"));
}

TEST(SceneErrors, CameraChecks) {
  EXPECT_EQ(errorOf("[camera]\nview_height = 10\n"),
            "t.toml:2:15: camera.view_height: only used by the orthographic projection, but "
            "camera.projection is \"perspective\"; allowed: view_height with projection = "
            "\"orthographic\"; fov for \"perspective\"");
  EXPECT_EQ(errorOf("[camera]\nprojection = \"orthographic\"\nview_height = 10\n"), "");
  EXPECT_EQ(errorOf("[camera]\nup = [0, 0, 0]\n"),
            "t.toml:2:6: camera.up: the up vector is zero; allowed: a nonzero vector");
  EXPECT_EQ(errorOf("[camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\n"),
            "t.toml:3:11: camera.up: up (0, 0, 1) is parallel to the view direction look_at - "
            "position = (0, 0, -5); allowed: any nonzero vector not parallel to the view "
            "direction");
  EXPECT_TRUE(contains(errorOf("[camera]\nposition = [1, 2, 3]\nlook_at = [1, 2, 3]\n"),
                       "t.toml:3:11: camera.look_at: look_at (1, 2, 3) equals camera.position"));
  EXPECT_EQ(errorOf("[camera]\nposition = [0, -5, 0]\nlook_at = [0, 0, 0]\n"), "");
}

TEST(SceneErrors, ColorRangeMustIncrease) {
  EXPECT_EQ(errorOf("[glyphs]\ncolor_range = [2, 2]\n"),
            "t.toml:2:15: glyphs.color_range: the low end 2 is not below the high end 2; "
            "allowed: [lo, hi] with lo < hi");
  EXPECT_TRUE(contains(errorOf("[glyphs]\ncolor_range = [1]\n"),
                       "expected an array of 2 numbers, found array of 1 element"));
}

TEST(SceneErrors, SsaoKeysAreChecked) {
  EXPECT_EQ(errorOf("[preview.ssao]\nmethod = \"luft\"\n"),
            "t.toml:2:10: preview.ssao.method: \"luft\" is not one of the choices; allowed: "
            "\"thesis\", \"hemisphere\"");
  EXPECT_EQ(errorOf("[preview.ssao]\nsamples = 0\n"),
            "t.toml:2:11: preview.ssao.samples: 0 is out of range; allowed: [1, 256]");
  EXPECT_EQ(errorOf("[preview.ssao]\nradius = 0\n"),
            "t.toml:2:10: preview.ssao.radius: 0 is out of range; allowed: > 0");
  EXPECT_EQ(errorOf("[preview.ssao]\nbias = -1\n"),
            "t.toml:2:8: preview.ssao.bias: -1 is out of range; allowed: >= 0");
  EXPECT_EQ(errorOf("[preview.ssao]\nthickness = 0\n"),
            "t.toml:2:13: preview.ssao.thickness: 0 is out of range; allowed: > 0");
  EXPECT_EQ(errorOf("[preview.ssao]\nnoise = 5\n"),
            "t.toml:2:9: preview.ssao.noise: 5 is out of range; allowed: [0, 4]");
  EXPECT_EQ(errorOf("[preview.ssao]\nnear = 10\nfar = 5\n"),
            "t.toml:3:7: preview.ssao.far: far 5 is not beyond near 10; allowed: near < far");
  EXPECT_TRUE(contains(errorOf("[preview.ssao]\nradiu = 3\n"),
                       "t.toml:2:1: preview.ssao.radiu: unknown key (did you mean 'radius'?); "
                       "[preview.ssao] takes: enabled, method, samples, radius, bias, "
                       "thickness, blur_radius, exaggeration, noise, near, far"));
  EXPECT_TRUE(contains(errorOf("[preview]\nwindow = 3\n"),
                       "preview.window: unknown key; [preview] takes: [preview.ssao]"));
  const Scene s = parseScene("", kName, {parseOverride("preview.ssao.method=thesis")});
  EXPECT_EQ(s.preview.ssao.method, SsaoMethod::Thesis);
}

TEST(SceneErrors, LightDirectionMustBeNonzero) {
  EXPECT_EQ(errorOf("[lighting.light]\ndirection = [0, 0, 0]\n"),
            "t.toml:2:13: lighting.light.direction: the direction is zero; allowed: a nonzero "
            "vector");
}

TEST(SceneErrors, OutputFileExtensionAndPixelType) {
  EXPECT_EQ(errorOf("[output]\nfile = \"a.jpg\"\n"),
            "t.toml:2:8: output.file: unsupported extension \".jpg\"; allowed: .png, .tif, .tiff, "
            ".exr");
  EXPECT_TRUE(contains(errorOf("[output]\nfile = \"render\"\n"), "\"render\" has no extension"));
  EXPECT_TRUE(contains(errorOf("[output]\nfile = \"\"\n"), "output.file: the file name is empty"));
  EXPECT_EQ(errorOf("[output]\nfile = \"a.png\"\npixel_type = \"half\"\n"),
            "t.toml:3:14: output.pixel_type: \"half\" cannot be written to .png files; allowed "
            "for .png: \"auto\", \"uint8\", \"uint16\"");
  // The default file is a .png.
  EXPECT_TRUE(contains(errorOf("[output]\npixel_type = \"float\"\n"),
                       "\"float\" cannot be written to .png files"));
  EXPECT_TRUE(contains(errorOf("[output]\nfile = \"a.tif\"\npixel_type = \"half\"\n"),
                       "allowed for .tif: \"auto\", \"uint8\", \"uint16\", \"float\""));
  EXPECT_TRUE(contains(errorOf("[output]\nfile = \"a.exr\"\npixel_type = \"uint16\"\n"),
                       "allowed for .exr: \"auto\", \"half\", \"float\""));

  for (const char* ok : {"a.png\"\npixel_type = \"uint16", "a.tif\"\npixel_type = \"float",
                         "a.TIFF\"\npixel_type = \"uint8", "a.exr\"\npixel_type = \"half",
                         "a.PNG\"\npixel_type = \"auto"})
    EXPECT_EQ(errorOf(std::string("[output]\nfile = \"") + ok + "\"\n"), "") << ok;
}

// ------------------------------------------------------------------------------ overrides

TEST(SceneOverrides, ParseSplitsAtTheFirstEqualsSign) {
  const Override o = parseOverride(" camera.fov = 30 ");
  EXPECT_EQ(o.key, "camera.fov");
  EXPECT_EQ(o.value, "30");
  EXPECT_EQ(parseOverride("output.file=a=b.png").value, "a=b.png");
  try {
    parseOverride("camera.fov");
    FAIL() << "no '=' accepted";
  } catch (const SceneError& e) {
    EXPECT_STREQ(e.what(),
                 "--set camera.fov: expected KEY=VALUE; allowed: e.g. --set camera.fov=30");
  }
  EXPECT_THROW(parseOverride("camera..fov=1"), SceneError);
  EXPECT_THROW(parseOverride("=1"), SceneError);
}

TEST(SceneOverrides, TakeEffectOverTheFile) {
  const Scene s = parseScene("[camera]\nfov = 40\n[output]\nwidth = 100\n", kName,
                             {parseOverride("camera.fov=30"), parseOverride("output.width=640"),
                              parseOverride("output.width=800"),  // the last one wins
                              parseOverride("camera.position=[1, 2, 3]"),
                              parseOverride("glyphs.texture=\"flat\""), parseOverride("seed=7")});
  EXPECT_EQ(s.camera.fov, 30.0);
  EXPECT_EQ(s.output.width, 800);
  EXPECT_EQ(s.camera.position, glm::dvec3(1, 2, 3));
  EXPECT_EQ(s.glyphs.texture, Texture::Flat);
  EXPECT_EQ(s.seed, 7u);
}

TEST(SceneOverrides, BareWordIsAString) {
  const Scene s = parseScene(
      "", kName, {parseOverride("glyphs.shape=sphere"), parseOverride("output.file=renders/x.exr")},
      "/base");
  EXPECT_EQ(s.glyphs.shape, GlyphShape::Sphere);
  EXPECT_EQ(s.output.file, fs::path("/base/renders/x.exr"));
}

TEST(SceneOverrides, CreateMissingTables) {
  const Scene s = parseScene(
      "", kName,
      {parseOverride("glyphs.dipole.ka=1.5"), parseOverride("lighting.light.shadows=true")});
  EXPECT_EQ(s.glyphs.dipole.ka, 1.5);
  EXPECT_EQ(s.glyphs.dipole.kd, defaultDipole(GlyphShape::Ellipsoid).kd);
  EXPECT_TRUE(s.lighting.light.shadows);
}

TEST(SceneOverrides, AreValidatedAndNamedInMessages) {
  EXPECT_EQ(errorOf("", {parseOverride("camera.fov=abc")}),
            "--set camera.fov=abc: camera.fov: expected a number, found string \"abc\"; allowed: "
            "(0, 180)");
  EXPECT_EQ(errorOf("[camera]\nfov = 40\n", {parseOverride("camera.fov=180")}),
            "--set camera.fov=180: camera.fov: 180 is out of range; allowed: (0, 180)");
  EXPECT_TRUE(contains(errorOf("", {parseOverride("output.sampels=4")}),
                       "--set output.sampels=4: output.sampels: unknown key (did you mean "
                       "'samples'?); [output] takes: file,"));
  EXPECT_TRUE(contains(errorOf("", {parseOverride("outptu.width=4")}),
                       "--set outptu.width=4: outptu: unknown table (did you mean 'output'?)"));
  EXPECT_TRUE(contains(errorOf("", {parseOverride("glyphs.dipol.ka=1")}),
                       "--set glyphs.dipol.ka=1: glyphs.dipol: unknown table (did you mean "
                       "'dipole'?)"));
  // Cross checks point at the override that broke them.
  EXPECT_TRUE(contains(errorOf("[data]\nvp = 5000\n", {parseOverride("data.vs=6000")}),
                       "--set data.vs=6000: data.vs: the S speed"));
}

TEST(SceneOverrides, ElementsAndOddValuesAreTheOverridesToo) {
  EXPECT_EQ(errorOf("", {parseOverride("camera.position=[0, nan, 0]")}),
            "--set camera.position=[0, nan, 0]: camera.position[1]: nan is not a finite number; "
            "allowed: any finite number");
  // More than one value is not a TOML value: the whole text becomes a string.
  EXPECT_TRUE(contains(errorOf("", {Override{"output.width", "1\nx = 2"}}),
                       "output.width: expected an integer, found string \"1\\u000ax = 2\""));
}

TEST(SceneOverrides, FileErrorsKeepFilePositions) {
  // An override elsewhere must not move the position reported for the file's own mistakes.
  EXPECT_TRUE(contains(errorOf("[output]\nwidth = 0\n", {parseOverride("output.height=10")}),
                       "t.toml:2:9: output.width: 0 is out of range"));
  EXPECT_TRUE(contains(errorOf("[output]\nwidht = 10\n", {parseOverride("output.height=10")}),
                       "t.toml:2:1: output.widht: unknown key"));
}

TEST(SceneOverrides, CannotReplaceTablesOrDescendIntoValues) {
  EXPECT_EQ(errorOf("[camera]\nfov = 30\n", {parseOverride("camera=4")}),
            "--set camera=4: camera: cannot replace the table [camera] with a value; allowed: "
            "setting its keys one at a time, e.g. --set camera.KEY=VALUE");
  EXPECT_EQ(errorOf("[output]\nwidth = 30\n", {parseOverride("output.width.x=4")}),
            "--set output.width.x=4: output.width.x: output.width is integer 30, not a table; "
            "allowed: keys inside tables, e.g. camera.fov");
  EXPECT_TRUE(contains(errorOf("", {Override{"camera..fov", "1"}}),
                       "--set camera..fov=1: camera..fov: not a valid key"));
}

// ------------------------------------------------------------------------------ files

class SceneFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("glyphtrace_scene_parser_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_ / "scenes");
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& bytes) {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }

  fs::path dir_;
};

TEST_F(SceneFiles, RelativeOutputResolvesAgainstTheSceneFolder) {
  const fs::path file = write("scenes/a.toml", "[output]\nfile = \"../renders/./q.png\"\n");
  const Scene s = loadScene(file);
  EXPECT_EQ(s.output.file, (dir_ / "renders/q.png").lexically_normal());
  EXPECT_TRUE(s.output.file.is_absolute());

  EXPECT_EQ(loadScene(write("scenes/b.toml", "")).output.file, dir_ / "scenes/out.png");
  EXPECT_EQ(loadScene(write("scenes/c.toml", "[output]\nfile = \"/abs/x.tif\"\n")).output.file,
            fs::path("/abs/x.tif"));
}

TEST_F(SceneFiles, KeepsThePathAndTheExactBytes) {
  const std::string bytes = "\xEF\xBB\xBF# caf\xC3\xA9\r\n[output]\r\nwidth = 64 \t# x\r\n";
  const fs::path file = write("scenes/bytes.toml", bytes);
  const Scene s = loadScene(file);
  EXPECT_EQ(s.sourcePath, file);
  EXPECT_EQ(s.sourceText, bytes);
  EXPECT_EQ(s.output.width, 64);
}

TEST_F(SceneFiles, MessagesNameTheFileAsGiven) {
  const fs::path file = write("scenes/bad.toml", "[output]\nwidth = 0\n");
  try {
    loadScene(file);
    FAIL() << "accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()),
              file.string() + ":2:9: output.width: 0 is out of range; allowed: [1, 65536]");
  }
}

TEST(SceneExamples, ShippedSceneLoads) {
  const Scene s = loadScene(fs::path(GT_EXAMPLES_DIR) / "quake.toml");
  EXPECT_EQ(s.output.file, fs::path(GT_EXAMPLES_DIR) / "quake.png");
  expectSameScene(parseScene(toToml(s), "rt.toml"), s);
}

TEST(SceneParser, EveryColormapIsAccepted) {
  // The materials library owns the list; the parser must neither lag behind nor invent names.
  std::string list;
  for (const std::string& name : materials::Colormap::names()) {
    EXPECT_EQ(parseScene("[glyphs]\ncolormap = \"" + name + "\"\n", kName).glyphs.colormap, name);
    list += (list.empty() ? "\"" : ", \"") + name + "\"";
  }
  EXPECT_TRUE(contains(errorOf("[glyphs]\ncolormap = \"jet\"\n"), "allowed: " + list));
}

TEST_F(SceneFiles, MissingFileNamesPathAndReason) {
  const fs::path missing = dir_ / "nope.toml";
  try {
    loadScene(missing);
    FAIL() << "accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()),
              missing.string() + ": cannot open scene file: No such file or directory");
  }
  try {
    loadScene(dir_);
    FAIL() << "accepted a directory";
  } catch (const SceneError& e) {
    EXPECT_TRUE(contains(e.what(), "Is a directory"));
  }
}

// ------------------------------------------------------------------------------ round trip

TEST(SceneRoundTrip, DefaultAndFullScenes) {
  expectSameScene(parseScene(toToml(Scene{}), "rt.toml"), Scene{});
  const Scene full = parseScene(kFullScene, kName, {}, "/scenes");
  expectSameScene(parseScene(toToml(full), "rt.toml"), full);
}

TEST(SceneRoundTrip, UnsetOptionalsAreOmitted) {
  const std::string text = toToml(Scene{});
  for (const char* key : {"position", "look_at", "view_height", "source_position", "magnitude_max",
                          "color_range", "distance"})
    EXPECT_FALSE(contains(text, key)) << key;
  // glyphs.color (context objects have colours of their own).
  const std::size_t glyphs = text.find("\n[glyphs]\n");
  ASSERT_NE(glyphs, std::string::npos);
  const std::string glyphTable = text.substr(glyphs, text.find("\n\n", glyphs + 1) - glyphs);
  EXPECT_FALSE(contains(glyphTable, "\nsize =")) << "glyphs.size";
  EXPECT_FALSE(contains(glyphTable, "\ncolor =")) << glyphTable;
}

TEST(SceneRoundTrip, FloatsAndStringsSurviveExactly) {
  Scene s;
  s.data.time = 1.0 / 3.0;
  s.data.quake.moment = std::numeric_limits<double>::max();
  s.glyphs.size = std::numeric_limits<double>::denorm_min();
  s.glyphs.magnitudeMax = 0.1;
  s.lighting.light.direction = {-0.0, 1e-300, 123456789.123456789};
  // toml++'s literal and multi-line strings cannot carry these; toToml must not use them.
  // Relative names (no baseDir) so that the awkward characters open the string.
  for (const char* name : {"\n.png", "a'''b\n.png", "q\"\"\"'\\x\n.png", "\t\x01\x7f.png",
                           "\r\n.png", "caf\xC3\xA9 dir/x.png"}) {
    s.output.file = name;
    expectSameScene(parseScene(toToml(s), "rt.toml"), s);
  }
}

TEST(SceneRoundTrip, SeedBeyondTomlIntegersIsRejected) {
  Scene s;
  s.seed = std::numeric_limits<std::uint64_t>::max();
  EXPECT_THROW(toToml(s), SceneError);
}

// A valid scene with every field drawn at random from its allowed range.
class RandomScene {
 public:
  explicit RandomScene(std::uint64_t seed) : rng_(seed) {}

  Scene operator()() {
    Scene s;
    s.seed = std::uniform_int_distribution<std::uint64_t>(
        0, std::numeric_limits<std::int64_t>::max())(rng_);

    OutputSettings& o = s.output;
    struct FileKind {
      const char* extension;
      std::vector<PixelType> types;
    };
    const std::array<FileKind, 4> kinds{
        FileKind{".png", {PixelType::Auto, PixelType::UInt8, PixelType::UInt16}},
        FileKind{".tif", {PixelType::Auto, PixelType::UInt8, PixelType::UInt16, PixelType::Float}},
        FileKind{".tiff", {PixelType::UInt8}},
        FileKind{".exr", {PixelType::Auto, PixelType::Half, PixelType::Float}}};
    const FileKind& kind = pick(kinds);
    o.file = "/tmp/round trip/" + std::to_string(integer(0, 1000)) + "\"'" + kind.extension;
    o.pixelType = pick(kind.types);
    o.width = integer(1, 65536);
    o.height = integer(1, 65536);
    if (coin()) o.dpi = real(1.0, 10000.0);
    o.samples = integer(1, 65536);
    o.filter = pick(std::array{PixelFilter::Box, PixelFilter::Tent, PixelFilter::Gaussian,
                               PixelFilter::Mitchell, PixelFilter::BlackmanHarris});
    o.filterRadius = real(1e-6, 8.0);
    o.background = vec3(0.0, 1.0);
    o.transparent = coin();
    o.tileSize = integer(1, 4096);
    // Tiled files: TIFF tiles are multiples of 16 pixels, and PNG has none.
    o.tiled = kind.extension != ".png" && coin();
    if (o.tiled) o.tileSize = 16 * integer(1, 4096 / 16);

    CameraSettings& c = s.camera;
    c.projection = pick(std::array{Projection::Perspective, Projection::Orthographic});
    if (coin()) c.position = vec3(-1e4, 1e4);
    if (coin()) c.lookAt = vec3(-1e4, 1e4);
    c.up = vec3(-1.0, 1.0);  // parallel to the view direction with probability zero
    c.fov = real(1e-3, 179.9);
    if (c.projection == Projection::Orthographic && coin()) c.viewHeight = real(1e-3, 1e5);

    DataSettings& d = s.data;
    d.time = real(-100.0, 100.0);
    QuakeSettings& q = d.quake;
    q.dims = {integer(1, 1000), integer(1, 1000), integer(1, 1000)};
    q.spacing = vec3(1e-3, 1e3);
    q.origin = vec3(-1e6, 1e6);
    q.vp = real(100.0, 1e4);
    q.vs = real(0.01, 0.99) * q.vp;
    q.density = real(1.0, 1e4);
    q.moment = std::pow(10.0, real(0.0, 300.0));
    q.stf = pick(std::array{SourceTimeFunction::Gaussian, SourceTimeFunction::Brune});
    q.duration = real(1e-6, 10.0);
    q.strike = real(0.0, 360.0);
    q.dip = real(0.0, 90.0);
    q.rake = real(-180.0, 180.0);
    if (coin()) q.sourcePosition = vec3(-1e5, 1e5);
    d.timeStart = real(-10.0, 10.0);
    d.timeStep = real(1e-6, 10.0);
    if (coin()) d.timestep = integer(0, 100000);
    d.source = pick(std::array{DataSourceKind::Quake, DataSourceKind::Raw, DataSourceKind::Npy,
                               DataSourceKind::Vtk, DataSourceKind::Table});
    const auto series = [&](const std::string& name) {
      FileSeriesSettings f;
      f.pattern = "/data/" + name + (coin() ? "_%04d.bin" : ".bin");
      f.first = integer(0, 100);
      f.stride = integer(1, 10);
      if (coin()) f.count = integer(1, 1000);
      return f;
    };
    // Files have timesteps: the parser gives them timestep 0 when no time is named.
    if (d.source != DataSourceKind::Quake && !d.timestep) d.timestep = 0;
    if (d.timestep) d.time = DataSettings{}.time;                // not written when a timestep is
    if (d.source != DataSourceKind::Quake) q = QuakeSettings{};  // only the source's own keys
    switch (d.source) {
      case DataSourceKind::Quake:
        break;
      case DataSourceKind::Raw: {
        RawSettings& r = d.raw;
        r.components = coin() ? 3 : 1;
        const FileSeriesSettings f = series("v");
        r.files.assign(coin() ? static_cast<std::size_t>(r.components) : 1u, f);
        for (std::size_t i = 0; i < r.files.size(); ++i)
          r.files[i].pattern = "/data/v" + std::to_string(i) + "_%03d.bin";
        r.type = pick(std::array{SampleType::Float32, SampleType::Float64});
        r.byteOrder = pick(std::array{ByteOrder::Little, ByteOrder::Big});
        r.dims = {integer(1, 1000), integer(1, 1000), integer(1, 1000)};
        r.spacing = vec3(1e-3, 1e3);
        r.origin = vec3(-1e6, 1e6);
        if (coin()) r.timesteps = integer(1, 1000);
        r.headerBytes = static_cast<std::uint64_t>(integer(0, 4096));
        break;
      }
      case DataSourceKind::Npy:
        d.npy = {series("v"), coin() ? 3 : 1, vec3(1e-3, 1e3), vec3(-1e6, 1e6)};
        break;
      case DataSourceKind::Vtk:
        d.vtk = {series("v"), coin() ? "velocity" : "", coin() ? 3 : 1};
        break;
      case DataSourceKind::Table:
        d.table.file = series("galaxy");
        d.table.components = 3;
        d.table.vx = "u";
        if (coin()) d.table.columns = {"x", "y", "z", "u", "vy", "vz", "mass"};
        break;
    }
    s.filters.orientation =
        pick(std::array{OrientationSource::Velocity, OrientationSource::Acceleration,
                        OrientationSource::Displacement, OrientationSource::Curl,
                        OrientationSource::MagnitudeGradient});
    s.filters.displace = coin() ? 0.0 : real(0.0, 100.0);

    GlyphSettings& g = s.glyphs;
    g.shape = pick(std::array{GlyphShape::Sphere, GlyphShape::Ellipsoid, GlyphShape::Comet,
                              GlyphShape::Arrow, GlyphShape::Triglyph, GlyphShape::Square,
                              GlyphShape::Twig});
    g.texture = pick(std::array{Texture::Flat, Texture::Diffuse, Texture::Dipole, Texture::Cross,
                                Texture::Rings});
    if (coin()) g.size = real(1e-3, 1e3);
    g.ellipsoidRatio = real(1e-6, 1.0);
    g.scale =
        pick(std::array{ScaleMapping::Linear, ScaleMapping::Log, ScaleMapping::Power,
                        ScaleMapping::Exponential, ScaleMapping::Uniform, ScaleMapping::Bezier,
                        ScaleMapping::LinearHistory, ScaleMapping::OrientationDifference});
    g.scaleBy = pick(std::array<std::string, 3>{"magnitude", "curl", "pressure"});
    g.colorBy = pick(std::array<std::string, 3>{"magnitude", "x", "density"});
    g.bezier.points = {{0.0, real(0.0, 1.0)},
                       {real(0.0, 0.5), real(0.0, 1.0)},
                       {real(0.5, 1.0), real(0.0, 1.0)},
                       {1.0, real(0.0, 1.0)}};
    g.history = {.p = real(0.1, 4.0), .s = real(0.0, 100.0), .c = real(-1.0, 1.0)};
    g.orientationDifference.metric =
        pick(std::array{OrientationMetric::Spherical, OrientationMetric::Angle});
    g.autoRange = d.source == DataSourceKind::Quake
                      ? AutoRange::Frame
                      : pick(std::array{AutoRange::Frame, AutoRange::Series});
    g.colorJitter.amount = coin() ? 0.0 : real(0.0, 1.0);
    g.scaleFactor = real(1e-3, 1e3);
    if (coin()) g.magnitudeMax = real(1e-9, 1.0);
    g.minScale = real(0.0, 0.999);
    g.colormap = pick(
        std::array<std::string, 6>{"viridis", "magma", "inferno", "plasma", "cividis", "coolwarm"});
    if (coin()) {
      const double lo = real(-10.0, 10.0);
      g.colorRange = glm::dvec2(lo, lo + real(1e-6, 10.0));
    }
    if (coin()) g.color = vec3(0.0, 1.0);
    g.jitter = real(0.0, 0.5);
    g.zeroVectors = pick(std::array{ZeroVectorLook::Hide, ZeroVectorLook::Dot});
    g.dipole = {.exponent = real(1.0, 1e3),
                .ka = real(0.0, 4.0),
                .kd = real(0.0, 4.0),
                .ks = real(0.0, 4.0)};
    g.comet.headRatio = real(1e-3, 1.0);
    g.opacity = real(1e-3, 1.0);
    if (coin()) g.twig.lengthScale = real(1e-3, 1e3);
    g.twig.radiusRatio = real(1e-3, 1.0);
    g.halo = {
        .style = pick(std::array{HaloStyle::None, HaloStyle::Hard, HaloStyle::Soft}),
        .width = real(1e-3, 100.0),
        // Lengths on the print need its resolution.
        .units = o.dpi ? pick(std::array{HaloUnits::Size, HaloUnits::Pixels, HaloUnits::Millimetres,
                                         HaloUnits::Points, HaloUnits::Inches})
                       : pick(std::array{HaloUnits::Size, HaloUnits::Pixels}),
        .color = vec3(0.0, 1.0),
        .castsAo = coin(),
        .castsShadows = coin()};
    g.triglyph = {
        .radiusRatio = real(1e-3, 1.0), .taper = real(1e-3, 4.0), .edgeWidth = real(0.0, 1.0)};
    g.visibilityTo = pick(
        std::array{VisibilityTarget::Scale, VisibilityTarget::Opacity, VisibilityTarget::Both});
    g.cross.armAngle = real(1e-3, 45.0);
    g.cross.spotAngle = real(0.0, 90.0);
    g.rings.intervals.clear();
    for (int i = integer(0, 8); i > 0; --i) {
      const double lo = real(-1.0, 1.0);
      g.rings.intervals.emplace_back(
          lo, coin() ? std::numeric_limits<double>::infinity() : lo + real(1e-6, 1.0));
    }
    g.rings.color = vec3(0.0, 1.0);
    g.arrow.shaftRatio = real(1e-3, 0.5);
    g.arrow.headRadiusRatio = real(g.arrow.shaftRatio, 1.0);
    g.arrow.headLengthRatio = real(1e-3, 2.0);
    g.arrow.base = pick(std::array{ArrowBase::Centred, ArrowBase::AtCentre});

    LightingSettings& l = s.lighting;
    l.ambient = real(0.0, 4.0);
    l.ao.samples = integer(0, 4096);
    if (coin()) l.ao.distance = real(1e-3, 1e4);
    l.ao.strength = real(0.0, 1.0);
    l.light.direction = vec3(-1.0, 1.0);
    l.light.intensity = real(0.0, 16.0);
    l.light.shadows = coin();

    SsaoSettings& a = s.preview.ssao;
    a.enabled = coin();
    a.method = pick(std::array{SsaoMethod::Thesis, SsaoMethod::Hemisphere});
    a.samples = integer(1, 256);
    if (coin()) a.radius = real(1e-3, 1e4);
    if (coin()) a.bias = real(0.0, 10.0);
    if (coin()) a.thickness = real(1e-3, 1e4);
    if (coin()) a.blurRadius = real(1e-3, 1e4);
    a.exaggeration = real(1e-3, 1e3);
    a.noise = real(0.0, 4.0);
    if (coin()) a.nearPlane = real(0.0, 1e3);
    if (coin()) a.farPlane = real(1e3 + 1.0, 1e5);
    return s;
  }

 private:
  double real(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  bool coin() { return integer(0, 1) == 1; }
  glm::dvec3 vec3(double lo, double hi) { return {real(lo, hi), real(lo, hi), real(lo, hi)}; }
  template <class Container>
  const typename Container::value_type& pick(const Container& items) {
    return items[static_cast<std::size_t>(integer(0, static_cast<int>(items.size()) - 1))];
  }

  std::mt19937_64 rng_;
};

TEST(SceneRoundTrip, RandomScenes) {
  constexpr std::uint64_t kSeed = 20240611;
  constexpr int kScenes = 300;
  RandomScene random(kSeed);
  for (int i = 0; i < kScenes; ++i) {
    const Scene s = random();
    const std::string text = toToml(s);
    try {
      expectSameScene(parseScene(text, "random.toml"), s);
    } catch (const SceneError& e) {
      ADD_FAILURE() << "scene " << i << ": " << e.what() << "\n" << text;
    }
    if (HasFailure()) break;
  }
}

TEST(DataFiles, RawKeysParseAndPathsResolveAgainstTheSceneFolder) {
  const Scene s = parseScene(
      "[data]\nsource = \"raw\"\nfiles = [\"vx_%04d.bin\", \"vy_%04d.bin\", \"/abs/vz_%04d.bin\"]\n"
      "type = \"float64\"\nbyte_order = \"big\"\ndims = [750, 375, 100]\nspacing = [200, 200, "
      "200]\n"
      "first = 10\nstride = 5\ncount = 20\ntime_step = 0.1\ntime = 1.5\n",
      "t.toml", {}, "/sims/terashake");
  const RawSettings& r = s.data.raw;
  ASSERT_EQ(r.files.size(), 3u);
  EXPECT_EQ(r.files[0].pattern, "/sims/terashake/vx_%04d.bin");
  EXPECT_EQ(r.files[2].pattern, "/abs/vz_%04d.bin");
  EXPECT_EQ(r.files[1].first, 10);
  EXPECT_EQ(r.files[1].stride, 5);
  EXPECT_EQ(r.files[1].count, 20);
  EXPECT_EQ(r.type, SampleType::Float64);
  EXPECT_EQ(r.byteOrder, ByteOrder::Big);
  EXPECT_EQ(r.dims, glm::ivec3(750, 375, 100));
  EXPECT_FALSE(s.data.timestep);
  EXPECT_EQ(s.data.time, 1.5);
  EXPECT_EQ(s.data.timeStep, 0.1);
}

TEST(DataFiles, FileSourcesDefaultToTheirFirstTimestepAndUnitSteps) {
  const Scene s = parseScene("[data]\nsource = \"npy\"\nfile = \"v.npy\"\n", "t.toml");
  EXPECT_EQ(s.data.timestep, 0);
  EXPECT_EQ(s.data.timeStep, kFileTimeStep);
  const Scene q = parseScene("", "t.toml");
  EXPECT_FALSE(q.data.timestep);
  EXPECT_EQ(q.data.timeStep, kQuakeTimeStep);
}

TEST(DataFiles, MistakesAreNamed) {
  EXPECT_EQ(errorOf("[data]\nsource = \"npy\"\n"),
            "t.toml:1:1: data.file: missing: the data file is required; allowed: a path "
            "(relative to the scene file) with at most one %d/%i/%u conversion (flags and width "
            "allowed); %% is a percent sign");
  EXPECT_TRUE(contains(errorOf("[data]\nsource = \"raw\"\nfile = \"v.bin\"\n"),
                       "data.dims: missing: raw files carry no grid size"));
  EXPECT_TRUE(
      contains(errorOf("[data]\nsource = \"raw\"\nfiles = [\"a\", \"b\"]\ndims = [2, 2, 2]\n"),
               "data.files: 2 files for 3 components"));
  EXPECT_TRUE(contains(errorOf("[data]\nsource = \"raw\"\nfile = \"a\"\nfiles = [\"a\", \"b\", "
                               "\"c\"]\ndims = [2, 2, 2]\n"),
                       "data.files: both file and files are given"));
  EXPECT_TRUE(contains(errorOf("[data]\nsource = \"vtk\"\nfile = \"a.vtk\"\ncomponents = 2\n"),
                       "data.components: 2 components are not a field"));
  EXPECT_TRUE(contains(errorOf("[data]\nsource = \"table\"\nfile = \"g.csv\"\ncolumns = [\"x\", "
                               "\"y\", \"z\", \"u\", \"v\", \"w\"]\n"),
                       "data.columns: no column named \"vx\""));
  EXPECT_TRUE(contains(errorOf("[data]\nfile = \"v.bin\"\n"),
                       "data.file: only allowed with data.source = \"raw\""));
  EXPECT_TRUE(
      contains(errorOf("[data]\nsource = \"npy\"\nfile = \"v.npy\"\ntime = 2\ntimestep = 3\n"),
               "data.timestep: both time and timestep are given"));
}

TEST(DataFiles, ATimeOrTimestepOnTheCommandLineWinsOverTheFile) {
  const std::string text = "[data]\nsource = \"npy\"\nfile = \"v.npy\"\ntime = 2\n";
  const Scene a = parseScene(text, "t.toml", {{"data.timestep", "7"}});
  EXPECT_EQ(a.data.timestep, 7);
  const Scene b = parseScene("[data]\nsource = \"npy\"\nfile = \"v.npy\"\ntimestep = 3\n", "t.toml",
                             {{"data.time", "4.5"}});
  EXPECT_FALSE(b.data.timestep);
  EXPECT_EQ(b.data.time, 4.5);
}

TEST(DataFiles, QuakeBasinParsesRoundTripsAndChecksItsSpeeds) {
  const Scene s = parseScene("[data.basin]\ndepth = 900\nvs_floor = 2000\n", "t.toml");
  EXPECT_TRUE(s.data.quake.basin.enabled);
  EXPECT_EQ(s.data.quake.basin.depth, 900.0);
  EXPECT_EQ(s.data.quake.basin.vsFloor, 2000.0);
  expectSameScene(parseScene(toToml(s), "again.toml"), s);
  EXPECT_TRUE(contains(errorOf("[data.basin]\nvs_floor = 3000\n"),
                       "data.basin.vs_floor: the speeds must rise from the sediment to the rock"));
  EXPECT_TRUE(contains(errorOf("[data]\nsource = \"npy\"\nfile = \"v.npy\"\n[data.basin]\n"),
                       "only allowed with data.source = \"quake\""));
}

TEST(Context, ObjectsColorbarAndDepthCuesParseAndRoundTrip) {
  const Scene s = parseScene(
      "[data.basin]\n"
      "[[context.isosurface]]\nfield = \"vs\"\nvalue = 2500\nopacity = 0.4\nsmoothing = 3\n"
      "target_faces = 20000\n"
      "[[context.isosurface]]\nvalue = 0.1\ncolor_by = \"vs\"\ncolormap = \"magma\"\n"
      "[[context.lattice]]\nkind = \"full\"\ndensity = 5\ntexture = \"flat\"\n"
      "[[context.slice]]\naxis = \"y\"\nposition = 1500\nfield = \"vs\"\ncolor_range = [500, "
      "3500]\n"
      "[[context.plane]]\nkind = \"map\"\nimage = \"map.png\"\norigin = [0, 0, 2300]\n"
      "edge_u = [5500, 0, 0]\nedge_v = [0, 3300, 0]\n"
      "[[context.plane]]\nkind = \"fault\"\n[context.plane.data]\nsource = \"npy\"\n"
      "file = \"slip_%03d.npy\"\ncomponents = 1\n"
      "[context.box]\n"
      "[colorbar]\ntitle = \"|v|\"\nunits = \"m/s\"\ncorner = \"bottom-left\"\nsvg = "
      "\"legend.svg\"\n"
      "[lighting.fog]\nstart = 100\nend = 9000\n[lighting.ao]\nmode = \"lighten\"\n",
      "t.toml", {}, "/figs");
  const ContextSettings& c = s.context;
  ASSERT_EQ(c.isosurfaces.size(), 2u);
  EXPECT_EQ(c.isosurfaces[0].field, "vs");
  EXPECT_EQ(c.isosurfaces[0].value, 2500.0);
  EXPECT_EQ(c.isosurfaces[0].targetFaces, 20000);
  EXPECT_EQ(c.isosurfaces[1].colorBy, "vs");
  ASSERT_EQ(c.lattices.size(), 1u);
  EXPECT_EQ(c.lattices[0].kind, LatticeKind::Full);
  EXPECT_EQ(c.lattices[0].texture, ContextTexture::Flat);
  EXPECT_EQ(c.isosurfaces[0].texture, ContextTexture::Diffuse);
  ASSERT_EQ(c.slices.size(), 1u);
  EXPECT_EQ(c.slices[0].axis, 1);
  ASSERT_EQ(c.planes.size(), 2u);
  EXPECT_EQ(c.planes[0].image, "/figs/map.png");
  EXPECT_EQ(c.planes[1].data.npy.file.pattern, "/figs/slip_%03d.npy");
  EXPECT_TRUE(c.box.enabled);
  EXPECT_TRUE(s.colorbar.enabled);
  EXPECT_EQ(s.colorbar.corner, Corner::BottomLeft);
  EXPECT_EQ(s.colorbar.svg, "/figs/legend.svg");
  EXPECT_TRUE(s.lighting.fog.enabled);
  EXPECT_FALSE(s.lighting.attenuation.enabled);
  EXPECT_EQ(s.lighting.ao.mode, AoMode::Lighten);
  expectSameScene(parseScene(toToml(s), "again.toml"), s);
}

TEST(Context, MistakesAreNamed) {
  EXPECT_TRUE(contains(errorOf("[[context.isosurface]]\nfield = \"vs\"\n"),
                       "context.isosurface[0].value: missing: this key is required"));
  EXPECT_TRUE(contains(errorOf("[[context.plane]]\nkind = \"map\"\n"),
                       "context.plane[0].image: missing: a map plane shows an image"));
  EXPECT_TRUE(contains(errorOf("[[context.plane]]\nkind = \"fault\"\n"),
                       "context.plane[0].data: missing: a fault plane shows a 2-D field"));
  EXPECT_TRUE(contains(errorOf("[[context.plane]]\nedge_u = [1, 0, 0]\nedge_v = [2, 0, 0]\n"),
                       "context.plane[0].edge_v: edge_u and edge_v span no area"));
  EXPECT_TRUE(contains(errorOf("[[context.lattice]]\ndensity = 0\n"),
                       "context.lattice[0].density: 0 is out of range"));
  EXPECT_TRUE(contains(errorOf("[context]\nisosurface = 3\n"),
                       "context.isosurface: expected an array of tables"));
  EXPECT_TRUE(contains(errorOf("[lighting.fog]\nstart = 10\nend = 5\n"),
                       "lighting.fog.end: end 5 is not beyond start 10"));
  EXPECT_TRUE(contains(errorOf("[[context.slice]]\ntexture = \"dipole\"\n"),
                       "context.slice[0].texture: \"dipole\" is not one of the choices"));
  EXPECT_TRUE(contains(errorOf("[colorbar]\ncorner = \"middle\"\n"),
                       "colorbar.corner: \"middle\" is not one of the choices"));
}

// Adaptive AO's min_samples is checked against samples once error turns it on; without error a
// scene with fewer samples than the default min_samples stays valid.
TEST(Context, AdaptiveAoMinSamplesIsCheckedAgainstSamples) {
  EXPECT_TRUE(contains(errorOf("[lighting.ao]\nsamples = 8\nerror = 0.05\nmin_samples = 16\n"),
                       "lighting.ao.min_samples: min_samples 16 exceeds samples 8"));
  EXPECT_TRUE(contains(errorOf("[lighting.ao]\nsamples = 2\nerror = 0.05\n"),
                       "lighting.ao.samples: min_samples 4 exceeds samples 2"));
  EXPECT_TRUE(contains(errorOf("[lighting.ao]\nerror = 0\n"), "lighting.ao.error: 0 is out"));
  const Scene fixed = parseScene("[lighting.ao]\nsamples = 2\n", "x.toml");
  EXPECT_FALSE(fixed.lighting.ao.error);
  const Scene adaptive =
      parseScene("[lighting.ao]\nsamples = 64\nerror = 0.05\nmin_samples = 8\n", "x.toml");
  ASSERT_TRUE(adaptive.lighting.ao.error);
  EXPECT_EQ(*adaptive.lighting.ao.error, 0.05);
  EXPECT_EQ(adaptive.lighting.ao.minSamples, 8);
}

// A bad tick format is the file's mistake, found where it is written, before any rendering.
TEST(Context, ColorbarFormatErrorsCarryTheirPosition) {
  EXPECT_EQ(errorOf("[colorbar]\ntitle = \"T\"\nformat = \"%d\"\n"),
            "t.toml:3:10: colorbar.format: \"%d\" is not \"auto\" or a printf format with one "
            "conversion %[flags][width][.precision] of f, F, e, E, g, G, a or A (e.g. \"%.3g\"); "
            "'*', length modifiers and other conversions are not allowed; allowed: \"auto\", or "
            "text with exactly one conversion %[flags][width][.precision] of f, F, e, E, g, G, a "
            "or A (width and precision at most 60; %% for a percent sign)");
  EXPECT_TRUE(contains(errorOf("[colorbar]\nformat = \"%.2f to %.2f\"\n"),
                       "t.toml:2:10: colorbar.format: \"%.2f to %.2f\" must hold exactly one "
                       "conversion such as %.3g (found 2)"));
  EXPECT_TRUE(contains(errorOf("[colorbar]\nformat = \"%.99f\"\n"),
                       "t.toml:2:10: colorbar.format: \"%.99f\": width and precision must be at "
                       "most 60"));
  EXPECT_TRUE(
      contains(errorOf("[colorbar]\nformat = \"%.2f\"\n", {parseOverride("colorbar.format=%s")}),
               "--set colorbar.format=%s: colorbar.format: \"%s\" is not \"auto\""));
  for (const char* good : {"auto", "%.3g", "%+08.2f K", "%.0f%%"})
    EXPECT_EQ(errorOf(std::string("[colorbar]\nformat = \"") + good + "\"\n"), "") << good;
}

TEST(FiltersAndVisibility, KeysParseAndValidate) {
  const Scene s = parseScene(
      "[filters]\norientation = \"displacement\"\ndisplace = 20\n"
      "[glyphs]\nscale = \"bezier\"\nbezier = [[0, 0], [0.4, 0.05], [0.7, 0.9], [1, 1]]\n"
      "scale_by = \"curl\"\ncolor_by = \"divergence\"\ncolor_jitter = 0.1\n"
      "history = { p = 2, s = 8, c = -0.1 }\norientation_difference = { metric = \"angle\" }\n",
      "t.toml");
  EXPECT_EQ(s.filters.orientation, OrientationSource::Displacement);
  EXPECT_EQ(s.filters.displace, 20.0);
  EXPECT_EQ(s.glyphs.scale, ScaleMapping::Bezier);
  EXPECT_EQ(s.glyphs.bezier.points.size(), 4u);
  EXPECT_EQ(s.glyphs.scaleBy, "curl");
  EXPECT_EQ(s.glyphs.colorBy, "divergence");
  EXPECT_EQ(s.glyphs.colorJitter.amount, 0.1);
  EXPECT_EQ(s.glyphs.history, (LinearHistoryParams{2.0, 8.0, -0.1}));
  EXPECT_EQ(s.glyphs.orientationDifference.metric, OrientationMetric::Angle);

  EXPECT_TRUE(contains(errorOf("[glyphs]\nbezier = [[0, 0], [0.8, 1], [0.5, 0.5], [1, 1]]\n"),
                       "t.toml:2:10: glyphs.bezier: "));
  EXPECT_TRUE(contains(errorOf("[glyphs]\nbezier = [[0, 0]]\n"),
                       "glyphs.bezier: expected an array of points, found array of 1 element; "
                       "allowed: 2 to 8 points"));
  EXPECT_TRUE(
      contains(errorOf("[glyphs.history]\np = 0\n"), "glyphs.history.p: 0 is out of range"));
  EXPECT_TRUE(contains(errorOf("[glyphs]\nauto_range = \"series\"\n"),
                       "glyphs.auto_range: the analytic quake has no end"));
  EXPECT_TRUE(contains(errorOf("[glyphs]\ncolor_jitter = 1.5\n"),
                       "glyphs.color_jitter: 1.5 is out of range"));
}

}  // namespace
}  // namespace gt::scene

namespace gt::scene {
namespace {

TEST(GlyphShapes, CometAndArrowParametersParseAndValidate) {
  const Scene s = parseScene(
      "[glyphs]\nshape = \"arrow\"\n[glyphs.arrow]\nshaft_ratio = 0.2\nhead_radius_ratio = 0.4\n"
      "head_length_ratio = 0.8\nbase = \"at_centre\"\n[glyphs.comet]\nhead_ratio = 0.5\n",
      "shapes.toml");
  EXPECT_EQ(s.glyphs.shape, GlyphShape::Arrow);
  EXPECT_EQ(s.glyphs.arrow.shaftRatio, 0.2);
  EXPECT_EQ(s.glyphs.arrow.headRadiusRatio, 0.4);
  EXPECT_EQ(s.glyphs.arrow.headLengthRatio, 0.8);
  EXPECT_EQ(s.glyphs.arrow.base, ArrowBase::AtCentre);
  EXPECT_EQ(s.glyphs.comet.headRatio, 0.5);
  // Arrows and comets take the ellipsoid's dipole constants.
  EXPECT_EQ(s.glyphs.dipole, defaultDipole(GlyphShape::Ellipsoid));

  try {
    parseScene("[glyphs.arrow]\nshaft_ratio = 0.5\nhead_radius_ratio = 0.3\n", "narrow.toml");
    FAIL() << "a head narrower than the shaft was accepted";
  } catch (const SceneError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("narrow.toml:3:"), std::string::npos) << m;
    EXPECT_NE(m.find("glyphs.arrow.head_radius_ratio"), std::string::npos) << m;
    EXPECT_NE(m.find("shaft_ratio"), std::string::npos) << m;
  }
  try {
    parseScene("[glyphs.comet]\nhead_ration = 0.5\n", "typo.toml");
    FAIL() << "a misspelt comet key was accepted";
  } catch (const SceneError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("typo.toml:2:1"), std::string::npos) << m;
    EXPECT_NE(m.find("did you mean 'head_ratio'"), std::string::npos) << m;
  }
  try {
    parseScene("[glyphs.arrow]\nbase = \"tail\"\n", "base.toml");
    FAIL() << "an unknown arrow base was accepted";
  } catch (const SceneError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("\"centred\", \"at_centre\""), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace gt::scene

namespace gt::scene {
namespace {

TEST(GlyphTextures, CrossAndRingParametersParseAndValidate) {
  const Scene s = parseScene(
      "[glyphs]\ntexture = \"rings\"\n[glyphs.rings]\nintervals = [[-0.1, 0.2], [0.9, inf]]\n"
      "color = [1, 0, 0]\n[glyphs.cross]\narm_angle = 10\nspot_angle = 0\n",
      "tex.toml");
  EXPECT_EQ(s.glyphs.texture, Texture::Rings);
  ASSERT_EQ(s.glyphs.rings.intervals.size(), 2u);
  EXPECT_EQ(s.glyphs.rings.intervals[1].x, 0.9);
  EXPECT_TRUE(std::isinf(s.glyphs.rings.intervals[1].y));
  EXPECT_EQ(s.glyphs.rings.color, glm::dvec3(1, 0, 0));
  EXPECT_EQ(s.glyphs.cross.armAngle, 10.0);
  EXPECT_EQ(s.glyphs.cross.spotAngle, 0.0);
  // Thesis defaults when absent: θε = 0.08π, the three bands of §5.4.3.
  const Scene d = parseScene("", "empty.toml");
  EXPECT_DOUBLE_EQ(d.glyphs.cross.armAngle, 0.08 * 180.0);
  ASSERT_EQ(d.glyphs.rings.intervals.size(), 3u);
  EXPECT_EQ(d.glyphs.rings.intervals[0], glm::dvec2(-0.05, 0.25));
  EXPECT_EQ(d.glyphs.rings.intervals[1], glm::dvec2(0.63, 0.75));
  EXPECT_EQ(d.glyphs.rings.intervals[2].x, 0.97);
  // The round trip keeps the infinite end.
  EXPECT_EQ(parseScene(toToml(s), "again.toml").glyphs.rings, s.glyphs.rings);

  for (const char* bad : {"[[0.5, 0.2]]", "[[-inf, 0.2]]", "[[0.1]]", "[[0, nan]]",
                          "[[0,1],[0,1],[0,1],[0,1],[0,1],[0,1],[0,1],[0,1],[0,1]]", "0.5"}) {
    try {
      parseScene(std::string("[glyphs.rings]\nintervals = ") + bad + "\n", "bad.toml");
      ADD_FAILURE() << "accepted " << bad;
    } catch (const SceneError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("bad.toml:2:"), std::string::npos) << m;
      EXPECT_NE(m.find("glyphs.rings.intervals"), std::string::npos) << m;
      EXPECT_NE(m.find("lo < hi"), std::string::npos) << m;
    }
  }
  EXPECT_THROW(parseScene("[glyphs.cross]\narm_angle = 50\n", "x.toml"), SceneError);
}

}  // namespace
}  // namespace gt::scene

namespace gt::scene {
namespace {

// Every value of every enumerated key (scene/scene_enums.h, the one list the parser, toToml and
// the preview's combos share) is accepted by the parser as named there, written back by toToml
// under the same name, and reads back as the same scene.
template <class E, std::size_t N>
void expectEveryNameRoundTrips(const std::string& key, const std::array<EnumName<E>, N>& names,
                               const std::string& context = "") {
  const std::string base = "format = 1\n" + context;
  const std::string leaf = key.substr(key.rfind('.') + 1);
  for (const EnumName<E>& entry : names) {
    SCOPED_TRACE(key + " = " + std::string(entry.name));
    const std::vector<Override> set{{key, "\"" + std::string(entry.name) + "\""}};
    Scene parsed;
    try {
      parsed = parseScene(base, kName, set);
    } catch (const SceneError& e) {
      ADD_FAILURE() << e.what();
      continue;
    }
    const std::string written = toToml(parsed);
    EXPECT_TRUE(contains(written, leaf + " = \"" + std::string(entry.name) + "\""));
    expectSameScene(parseScene(written, kName), parsed);
  }
}

TEST(SceneEnums, EveryNameIsReadWrittenAndReadBack) {
  expectEveryNameRoundTrips("output.filter", kPixelFilterNames);
  expectEveryNameRoundTrips("camera.projection", kProjectionNames);
  expectEveryNameRoundTrips("glyphs.shape", kShapeNames);
  expectEveryNameRoundTrips("glyphs.texture", kTextureNames);
  expectEveryNameRoundTrips("glyphs.visibility_to", kVisibilityTargetNames);
  expectEveryNameRoundTrips("glyphs.zero_vectors", kZeroVectorNames);
  // "series" is a known name that the analytic quake (which has no end) refuses for itself.
  static_assert(kAutoRangeNames[0].value == AutoRange::Frame);
  expectEveryNameRoundTrips("glyphs.auto_range", std::array{kAutoRangeNames[0]});
  EXPECT_TRUE(contains(errorOf("format = 1\n", {{"glyphs.auto_range", "\"series\""}}),
                       "the analytic quake has no end"));
  expectEveryNameRoundTrips("glyphs.halo.style", kHaloStyleNames);
  expectEveryNameRoundTrips("glyphs.halo.units", kHaloUnitNames, "[output]\ndpi = 300\n");
  expectEveryNameRoundTrips("glyphs.arrow.base", kArrowBaseNames);
  expectEveryNameRoundTrips("glyphs.scale", kScaleNames);
  expectEveryNameRoundTrips("filters.orientation", kOrientationNames);
  expectEveryNameRoundTrips("lighting.ao.mode", kAoModeNames);
  expectEveryNameRoundTrips("preview.ssao.method", kSsaoMethodNames);
  expectEveryNameRoundTrips("colorbar.corner", kCornerNames);
  expectEveryNameRoundTrips("colorbar.orientation", kBarOrientationNames);
  expectEveryNameRoundTrips("data.stf", kStfNames);
}

// The preview's combo boxes index the same lists by the enum's value (scene_enums.h asserts
// the order); their C strings are the names themselves.
TEST(SceneEnums, ComboNamesAreTheParsersNames) {
  const auto filters = namesAsCStrings(kPixelFilterNames);
  ASSERT_EQ(filters.size(), kPixelFilterNames.size());
  for (std::size_t i = 0; i < filters.size(); ++i)
    EXPECT_EQ(std::string(filters[i]), std::string(kPixelFilterNames[i].name));
  EXPECT_EQ(std::string(filters[static_cast<int>(PixelFilter::BlackmanHarris)]), "blackman-harris");
  EXPECT_EQ(namesAsCStrings(kHaloUnitNames).size(), 5u);  // size, pixels and three print units
}

}  // namespace
}  // namespace gt::scene
