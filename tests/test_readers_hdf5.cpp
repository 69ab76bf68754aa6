// The hdf5 and xdmf readers (scene/hdf5_reader.h, scene/xdmf_reader.h) against files written at
// test time by h5py (tests/fixtures/write_hdf5_fixtures.py): the values read back are compared with
// the arrays numpy wrote beside them (or with the script's analytic grid field), the grid layouts
// render pixel-identical to the .npy of the same field, and bad files give the messages they
// must. python3 with h5py is a test dependency (scripts/install-deps.sh): without it the
// fixtures fail to be written, and so does every test here.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "cli_support.h"
#include "scene/data_source.h"
#include "scene/field_reader.h"
#include "scene/hdf5_reader.h"
#include "scene/scene_parser.h"
#include "scene/xdmf_reader.h"

namespace gt::scene {
namespace {

namespace fs = std::filesystem;
using gt::test::quote;
using gt::test::readFile;
using gt::test::TempDir;
using gt::test::writeFile;

constexpr int kNx = 5, kNy = 4, kNz = 3;

// The script's grid field, analytically: v(x, y, z) = (x - 2, y - z, 1 + x + y).
glm::vec3 analytic(int x, int y, int z) {
  return {static_cast<float>(x - 2), static_cast<float>(y - z), static_cast<float>(1 + x + y)};
}

// The fixtures, written once for the suite.
class Fixtures : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("glyphtrace-hdf5");
    const std::string script = std::string(GT_FIXTURES_DIR) + "/write_hdf5_fixtures.py";
    const gt::test::RunResult r =
        gt::test::run("/usr/bin/python3 " + quote(script) + " " + quote(dir_->path().string()));
    written_ = r.code == 0 ? "" : r.err.empty() ? "exit " + std::to_string(r.code) : r.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override {
    // A missing python3 or h5py is a failure, not a skip: the fixtures are the test.
    ASSERT_EQ(written_, "") << "tests/fixtures/write_hdf5_fixtures.py failed";
  }
  static fs::path at(const std::string& name) { return dir_->path() / name; }

  static TempDir* dir_;
  static std::string written_;
};
TempDir* Fixtures::dir_ = nullptr;
std::string Fixtures::written_;

std::vector<float> floats(const fs::path& p) {
  const std::string bytes = readFile(p);
  std::vector<float> v(bytes.size() / sizeof(float));
  std::memcpy(v.data(), bytes.data(), v.size() * sizeof(float));
  return v;
}

template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

::testing::AssertionResult contains(const std::string& haystack, const std::string& needle) {
  if (haystack.find(needle) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << haystack << "\" lacks \"" << needle << "\"";
}

Hdf5Settings hdf5(const fs::path& file, const std::string& vectors) {
  Hdf5Settings s;
  s.file.pattern = file;
  s.vectors = vectors;
  return s;
}

void expectAnalyticGrid(const FieldFrame& f, float scale = 1.0f) {
  ASSERT_TRUE(f.grid.has_value());
  EXPECT_EQ(f.grid->dims, glm::ivec3(kNx, kNy, kNz));
  ASSERT_EQ(f.values.size(), static_cast<std::size_t>(3 * kNx * kNy * kNz));
  std::size_t i = 0;
  for (int z = 0; z < kNz; ++z)
    for (int y = 0; y < kNy; ++y)
      for (int x = 0; x < kNx; ++x, ++i)
        for (int c = 0; c < 3; ++c)
          ASSERT_EQ(f.values[3 * i + static_cast<std::size_t>(c)], scale * analytic(x, y, z)[c])
              << "point " << x << "," << y << "," << z << " component " << c;
}

TEST_F(Fixtures, Hdf5GridLayoutsAndTypesReadTheAnalyticField) {
  // float32 contiguous, float64 chunked, big-endian int16 chunked with gzip and shuffle.
  for (const char* file : {"contiguous.h5", "chunked.h5", "gzip.h5"}) {
    SCOPED_TRACE(file);
    Hdf5Settings s = hdf5(at(file), "/fields/v");
    s.spacing = glm::dvec3(2.0, 3.0, 4.0);
    const auto reader = openHdf5Reader(s);
    EXPECT_EQ(reader->timestepCount(), 1u);
    EXPECT_TRUE(reader->recordedTimes().empty());
    const FieldFrame f = reader->read(0);
    expectAnalyticGrid(f);
    EXPECT_EQ(f.grid->spacing, glm::dvec3(2.0, 3.0, 4.0));
  }
}

TEST_F(Fixtures, Hdf5ComponentsTimeAxisScalarsAndGeometryAttributes) {
  Hdf5Settings s;
  s.file.pattern = at("chunked.h5");
  s.components = {"/vx", "/vy", "/vz"};  // big-endian float64, gzip, chunks across the grid
  s.scalars = {{"speed", "/fields/magnitude"}};
  s.spacingAttribute = "/fields/v@spacing";
  s.originAttribute = "/fields/v@origin";
  const FieldFrame f = openHdf5Reader(s)->read(0);
  expectAnalyticGrid(f);
  EXPECT_EQ(f.grid->spacing, glm::dvec3(0.5, 1.0, 2.0));
  EXPECT_EQ(f.grid->origin, glm::dvec3(1.0, 2.0, 3.0));
  ASSERT_EQ(f.scalars.size(), 1u);
  EXPECT_EQ(f.scalars[0].name, "speed");
  for (std::size_t i = 0; i < f.scalars[0].values.size(); ++i) {
    const glm::vec3 v(f.values[3 * i], f.values[3 * i + 1], f.values[3 * i + 2]);
    EXPECT_NEAR(f.scalars[0].values[i], std::sqrt(glm::dot(v, v)), 1e-5f);
  }
  // A bare attribute name is the vectors' dataset's own.
  Hdf5Settings bare = hdf5(at("gzip.h5"), "/fields/v");
  bare.spacingAttribute = "spacing";
  EXPECT_EQ(openHdf5Reader(bare)->read(0).grid->spacing, glm::dvec3(0.5, 1.0, 2.0));

  // A leading time axis: timestep k is (k + 1) times the field.
  const auto series = openHdf5Reader(hdf5(at("contiguous.h5"), "/series"));
  ASSERT_EQ(series->timestepCount(), 2u);
  expectAnalyticGrid(series->read(0));
  expectAnalyticGrid(series->read(1), 2.0f);
  EXPECT_TRUE(contains(errorOf([&] { series->read(2); }), "timesteps 0 to 1"));
}

TEST_F(Fixtures, Hdf5GadgetSnapshotsAreASeriesWithHeaderTimes) {
  Hdf5Settings s;
  s.file.pattern = at("snap_%03d.hdf5");
  s.preset = Hdf5Preset::Gadget;
  s.particles = 1;
  s.scalars = {{"mass", "Masses"}};  // relative: inside /PartType1
  const auto reader = openHdf5Reader(s);
  ASSERT_EQ(reader->timestepCount(), 2u);
  EXPECT_EQ(reader->recordedTimes(), (std::vector<double>{0.25, 0.75}));
  for (std::size_t k = 0; k < 2; ++k) {
    SCOPED_TRACE(k);
    char prefix[32];
    std::snprintf(prefix, sizeof prefix, "snap_%03zu_", k);
    const std::vector<float> pos = floats(at(std::string(prefix) + "pos.f32"));
    const std::vector<float> vel = floats(at(std::string(prefix) + "vel.f32"));
    const std::vector<float> mass = floats(at(std::string(prefix) + "mass.f32"));
    const FieldFrame f = reader->read(k);
    EXPECT_FALSE(f.grid.has_value());
    ASSERT_EQ(f.positions.size(), 40 + 10 * k);
    ASSERT_EQ(pos.size(), 3 * f.positions.size());
    for (std::size_t i = 0; i < f.positions.size(); ++i)
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(f.positions[i][c], pos[3 * i + static_cast<std::size_t>(c)]);
    EXPECT_EQ(f.values, vel);
    ASSERT_EQ(f.scalars.size(), 1u);
    EXPECT_EQ(f.scalars[0].values, mass);
  }
  // The frame's time is the snapshot's own: `time` picks the nearest Header/Time.
  DataSettings d;
  d.source = DataSourceKind::Hdf5;
  d.hdf5 = s;
  d.time = 0.7;
  const auto source = makeDataSource(d);
  const FrameTime ft = resolveFrameTime(d, *source);
  EXPECT_EQ(ft.timestep, 1);
  EXPECT_EQ(ft.time, 0.75);
  EXPECT_EQ(source->timestep(1).time, 0.75);
  d.time = 1.5;
  EXPECT_TRUE(contains(errorOf([&] { resolveFrameTime(d, *source); }),
                       "the files record times 0.25 to 0.75"));
  // Another particle type is another group.
  s.particles = 0;
  s.scalars.clear();
  EXPECT_EQ(openHdf5Reader(s)->read(0).positions.size(), 5u);
}

TEST_F(Fixtures, Hdf5BadInputsSayWhatIsWrongInOneLine) {
  const std::string truncated =
      errorOf([&] { openHdf5Reader(hdf5(at("truncated.h5"), "/fields/v")); });
  EXPECT_TRUE(contains(truncated, at("truncated.h5").string() + ": not a readable HDF5 file"));
  EXPECT_TRUE(contains(truncated, "truncated"));
  EXPECT_EQ(truncated.find('\n'), std::string::npos) << truncated;
  const std::string garbage = errorOf([&] { openHdf5Reader(hdf5(at("garbage.h5"), "/v")); });
  EXPECT_TRUE(contains(garbage, at("garbage.h5").string() + ": not"));
  EXPECT_EQ(garbage.find('\n'), std::string::npos) << garbage;

  // A missing path names it and lists the nearest group's members.
  Hdf5Settings s;
  s.file.pattern = at("snap_000.hdf5");
  s.preset = Hdf5Preset::Gadget;
  s.vectors = "Velocity";
  const std::string missing = errorOf([&] { openHdf5Reader(s); });
  EXPECT_TRUE(contains(missing,
                       "no dataset /PartType1/Velocity; /PartType1 holds: Coordinates, "
                       "Masses, ParticleIDs, Velocities"));
  s.vectors.clear();
  s.particles = 4;
  EXPECT_TRUE(contains(errorOf([&] { openHdf5Reader(s); }),
                       "no dataset /PartType4/Velocities; / holds: Header/, PartType0/, "
                       "PartType1/"));
  EXPECT_TRUE(contains(errorOf([&] { openHdf5Reader(hdf5(at("gzip.h5"), "/fields")); }),
                       "/fields is a group, not a dataset; it holds: magnitude, v"));

  // Wrong rank or shape: what was expected.
  EXPECT_TRUE(contains(errorOf([&] { openHdf5Reader(hdf5(at("gzip.h5"), "/flat")); }),
                       "dataset /flat has shape (90, 2); expected for a grid (no positions "
                       "given): (nz, ny, nx, 3), or (nt, nz, ny, nx, 3)"));
  Hdf5Settings points = hdf5(at("gzip.h5"), "/fields/v");
  points.positions = "/flat";
  EXPECT_TRUE(contains(errorOf([&] { openHdf5Reader(points); }),
                       "has shape (3, 4, 5, 3); expected for points (positions given): (N, 3)"));
  Hdf5Settings scalar = hdf5(at("gzip.h5"), "/fields/v");
  scalar.scalars = {{"m", "/series"}};
  EXPECT_TRUE(contains(errorOf([&] { openHdf5Reader(scalar); }),
                       "scalar m (dataset /series) has shape (2, 3, 4, 5, 3); expected (3, 4, 5)"));
  // A series with a hole is the file series' own message.
  EXPECT_TRUE(contains(errorOf([&] { openHdf5Reader(hdf5(at("nothing_%02d.h5"), "/v")); }),
                       "no file for timestep 0"));
}

XdmfSettings xdmf(const fs::path& file) {
  XdmfSettings s;
  s.file.pattern = file;
  return s;
}

TEST_F(Fixtures, XdmfTetrahedraCellDataSitAtCentroidsOverATemporalCollection) {
  XdmfSettings s = xdmf(at("seissol.xdmf"));
  s.components = {"u", "v", "w"};
  s.scalars = {{"p", "pressure"}};
  const auto reader = openXdmfReader(s);
  ASSERT_EQ(reader->timestepCount(), 2u);
  EXPECT_EQ(reader->recordedTimes(), (std::vector<double>{0.0, 0.5}));
  const std::vector<float> centroids = floats(at("tet_centroids.f32"));
  const std::vector<float> velocity = floats(at("tet_velocity.f32"));  // (nt, ncells, 3)
  const std::size_t cells = centroids.size() / 3;
  ASSERT_EQ(cells, 3u);
  for (std::size_t k = 0; k < 2; ++k) {
    SCOPED_TRACE(k);
    const FieldFrame f = reader->read(k);
    ASSERT_EQ(f.positions.size(), cells);
    for (std::size_t i = 0; i < cells; ++i)
      for (int c = 0; c < 3; ++c)
        EXPECT_FLOAT_EQ(f.positions[i][c], centroids[3 * i + static_cast<std::size_t>(c)]);
    const std::vector<float> expected(
        velocity.begin() + static_cast<std::ptrdiff_t>(3 * cells * k),
        velocity.begin() + static_cast<std::ptrdiff_t>(3 * cells * (k + 1)));
    EXPECT_EQ(f.values, expected);
    ASSERT_EQ(f.scalars.size(), 1u);
    for (std::size_t i = 0; i < cells; ++i)
      EXPECT_EQ(f.scalars[0].values[i], static_cast<float>(k * cells + i));  // int32 arange
  }
  // No Vector attribute and no components: say what the grid has.
  EXPECT_TRUE(contains(errorOf([&] { openXdmfReader(xdmf(at("seissol.xdmf"))); }),
                       "no Vector attribute; name one with vectors = \"...\", or three scalar "
                       "ones with components = [...]; the grid has: u (Scalar, Cell)"));
  s.components = {"u", "v", "x"};
  EXPECT_TRUE(contains(errorOf([&] { openXdmfReader(s); }), "no attribute named \"x\""));
}

TEST_F(Fixtures, XdmfCoRectMeshIsTheGridWithZyxGeometry) {
  const auto reader = openXdmfReader(xdmf(at("grid.xmf")));
  EXPECT_EQ(reader->timestepCount(), 1u);
  const FieldFrame f = reader->read(0);
  expectAnalyticGrid(f);
  EXPECT_EQ(f.grid->origin, glm::dvec3(1.0, 2.0, 3.0));  // written "3 2 1", z y x
  EXPECT_EQ(f.grid->spacing, glm::dvec3(0.5, 1.0, 2.0));
}

TEST_F(Fixtures, XdmfInlineXmlPolyvertex) {
  XdmfSettings s = xdmf(at("inline.xmf"));
  s.scalars = {{"speed", "speed"}};
  const FieldFrame f = openXdmfReader(s)->read(0);  // vectors: the first Vector attribute
  ASSERT_EQ(f.positions.size(), 3u);
  EXPECT_EQ(f.positions[2], glm::vec3(2.0f, 12.0f, -3.5f));
  EXPECT_EQ(f.values, (std::vector<float>{1, 0, 0, 0, 2, 0, 0, 0, 0.3f}));
  EXPECT_EQ(f.scalars.at(0).values, (std::vector<float>{7, 8, 9}));
  // The inline text must hold exactly what Dimensions says.
  const fs::path shortFile = at("short.xmf");
  std::string text = readFile(at("inline.xmf"));
  text.replace(text.find("7 8 9"), 5, "7 8");
  writeFile(shortFile, text);
  XdmfSettings bad = xdmf(shortFile);
  bad.scalars = s.scalars;
  EXPECT_TRUE(contains(errorOf([&] { openXdmfReader(bad)->read(0); }),
                       shortFile.string() + ":7:39: <DataItem>: "));
  EXPECT_TRUE(contains(errorOf([&] { openXdmfReader(bad)->read(0); }),
                       "inline data holds 2 numbers; Dimensions=\"3\" says 3"));
}

TEST_F(Fixtures, XdmfSyntaxErrorGivesLineAndColumn) {
  const std::string e = errorOf([&] { openXdmfReader(xdmf(at("broken.xmf"))); });
  // Line 3 opens an attribute value that the rest of the file never closes: pugixml's offset is
  // the value's first character, line 3 column 15 ("  <Grid Name=\"" is 14 characters).
  EXPECT_TRUE(contains(e, at("broken.xmf").string() + ":3:15: XML syntax error: ")) << e;
  EXPECT_TRUE(
      contains(errorOf([&] { openXdmfReader(xdmf(at("contiguous.h5"))); }), "XML syntax error"));
}

// A tiny scene over the same field from every grid file renders to the same pixels as the .npy.
TEST_F(Fixtures, GridFilesRenderPixelIdenticalToTheNpy) {
  const std::string common =
      "format = 1\n[output]\nwidth = 48\nheight = 32\nsamples = 1\n"
      "[glyphs]\nshape = \"arrow\"\n[lighting.ao]\nsamples = 1\n[data]\n";
  const auto render = [&](const std::string& name, const std::string& data) {
    const fs::path scene = at(name + ".toml");
    const fs::path png = at(name + ".png");
    writeFile(scene, common + data);
    const gt::test::RunResult r = gt::test::glyphtrace("render " + quote(scene.string()) + " -o " +
                                                       quote(png.string()) + " --quiet");
    EXPECT_EQ(r.code, 0) << name << ": " << r.err;
    // The pixels, not the file: the PNG's metadata names the scene and its data files.
    auto in = OIIO::ImageInput::open(png.string());
    if (!in) return std::vector<unsigned char>{};
    const OIIO::ImageSpec& spec = in->spec();
    std::vector<unsigned char> px(static_cast<std::size_t>(spec.width) *
                                  static_cast<std::size_t>(spec.height) *
                                  static_cast<std::size_t>(spec.nchannels));
    EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, px.data()));
    return px;
  };
  const std::string geometry = "spacing = [0.5, 1.0, 2.0]\norigin = [1.0, 2.0, 3.0]\n";
  const std::vector<unsigned char> npy =
      render("npy", "source = \"npy\"\nfile = \"field.npy\"\n" + geometry);
  ASSERT_FALSE(npy.empty());
  for (const char* file : {"contiguous.h5", "chunked.h5", "gzip.h5"})
    EXPECT_EQ(render(std::string("h5_") + file, "source = \"hdf5\"\nfile = \"" + std::string(file) +
                                                    "\"\nvectors = \"/fields/v\"\n" + geometry),
              npy)
        << file;
  EXPECT_EQ(render("h5_components",
                   "source = \"hdf5\"\nfile = \"chunked.h5\"\ncomponents = "
                   "[\"/vx\", \"/vy\", \"/vz\"]\nspacing_attribute = "
                   "\"/fields/v@spacing\"\norigin_attribute = "
                   "\"/fields/v@origin\"\n"),
            npy);
  EXPECT_EQ(render("xdmf", "source = \"xdmf\"\nfile = \"grid.xmf\"\n"), npy);
  // The check can fail: the image is not blank, and swapping two components changes it (a
  // uniformly scaled field would not: glyph size is relative to the frame's largest).
  EXPECT_NE(std::ranges::count(npy, npy.front()), static_cast<std::ptrdiff_t>(npy.size()));
  EXPECT_NE(render("h5_swapped",
                   "source = \"hdf5\"\nfile = \"chunked.h5\"\ncomponents = "
                   "[\"/vy\", \"/vx\", \"/vz\"]\n" +
                       geometry),
            npy);
}

TEST(Hdf5Scene, KeysParseRoundTripAndBelongToTheirSource) {
  const std::string text =
      "format = 1\n[data]\nsource = \"hdf5\"\nfile = \"snap_%03d.hdf5\"\npreset = \"gadget\"\n"
      "particles = 2\npositions = \"Coordinates\"\nscalars = { mass = \"Masses\", id = "
      "\"/PartType2/ParticleIDs\" }\ncount = 3\n";
  const Scene s = parseScene(text, "h5.toml", {}, "/data");
  EXPECT_EQ(s.data.source, DataSourceKind::Hdf5);
  EXPECT_EQ(s.data.hdf5.file.pattern, fs::path("/data/snap_%03d.hdf5"));
  EXPECT_EQ(s.data.hdf5.preset, Hdf5Preset::Gadget);
  EXPECT_EQ(s.data.hdf5.particles, 2);
  EXPECT_EQ(s.data.hdf5.file.count, 3);
  ASSERT_EQ(s.data.hdf5.scalars.size(), 2u);
  EXPECT_EQ(s.data.hdf5.scalars[0], (ScalarSource{"id", "/PartType2/ParticleIDs"}));
  EXPECT_EQ(s.data.hdf5.scalars[1], (ScalarSource{"mass", "Masses"}));
  EXPECT_EQ(parseScene(toToml(s), "again.toml").data, s.data);

  const Scene x = parseScene(
      "format = 1\n[data]\nsource = \"xdmf\"\nfile = \"/w.xdmf\"\ncomponents = [\"u\", \"v\", "
      "\"w\"]\nscalars = { p = \"pressure\" }\n",
      "x.toml");
  EXPECT_EQ(x.data.xdmf.components, (std::vector<std::string>{"u", "v", "w"}));
  EXPECT_EQ(parseScene(toToml(x), "again.toml").data, x.data);

  const auto message = [](const std::string& data) {
    try {
      parseScene("format = 1\n[data]\n" + data, "bad.toml");
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_TRUE(contains(message("source = \"npy\"\nfile = \"a.npy\"\npreset = \"gadget\"\n"),
                       "only allowed with data.source = \"hdf5\""));
  EXPECT_TRUE(contains(message("source = \"hdf5\"\nfile = \"a.h5\"\n"),
                       "missing: no dataset holds the vectors"));
  EXPECT_TRUE(contains(message("source = \"hdf5\"\nfile = \"a.h5\"\ncomponents = [\"/x\"]\n"),
                       "1 names for a vector's 3 components"));
  EXPECT_TRUE(
      contains(message("source = \"xdmf\"\nfile = \"a.xmf\"\nvectors = \"v\"\ncomponents = [\"a\", "
                       "\"b\", \"c\"]\n"),
               "both vectors and components are given"));
  EXPECT_TRUE(contains(message("source = \"hdf5\"\nfile = \"a.h5\"\nvectors = \"/v\"\nscalars = "
                               "{ m = 3 }\n"),
                       "expected a string"));
}

}  // namespace
}  // namespace gt::scene
