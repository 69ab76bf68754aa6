// Tests of the XML VTK reader (scene/vtk_xml_reader.h) on files written at test time by VTK 9's
// own Python writers (tests/fixtures/write_xml_vtk.py): one seeded vector field, saved as .npy
// and as every dataset type in every data mode, compressor, header type and byte order, must
// read back as exactly the .npy's values, and the grid files must render exactly as the .npy
// does. Bad files are the writers' files with one thing broken, each message checked for the
// file, line:col and the fact that is wrong. python3 with VTK and NumPy is a test dependency
// (scripts/install-deps.sh): without it these tests fail, they do not skip.
#include <gtest/gtest.h>

#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "frame/prepared_frame.h"
#include "scene/data_files.h"
#include "scene/data_source.h"
#include "scene/field_reader.h"
#include "scene/scene_parser.h"
#include "tracer/pipeline.h"

namespace fs = std::filesystem;
using namespace gt;
using namespace gt::scene;

namespace {

constexpr int kNx = 5, kNy = 4, kNz = 3;
constexpr std::size_t kPoints = kNx * kNy * kNz;
const glm::dvec3 kOrigin{1.0, -2.0, 0.5};
const glm::dvec3 kSpacing{0.5, 0.25, 1.0};

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << part << "' is not in: " << text;
}

// "line:col" of a byte offset, counted here independently of the reader.
std::string lineCol(const std::string& text, std::size_t offset) {
  std::size_t line = 1, start = 0;
  for (std::size_t i = 0; i < offset; ++i)
    if (text[i] == '\n') {
      ++line;
      start = i + 1;
    }
  return std::to_string(line) + ":" + std::to_string(offset - start + 1);
}

// A little-endian float32 or float64 .npy, as flat doubles (NumPy writes them for us).
std::vector<double> readNpyValues(const fs::path& p) {
  const std::string bytes = readText(p);
  const std::uint16_t headerLen = static_cast<std::uint16_t>(
      static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8));
  const std::string header = bytes.substr(10, headerLen);
  const bool f8 = header.find("<f8") != std::string::npos;
  const std::size_t size = f8 ? 8 : 4;
  std::vector<double> out((bytes.size() - 10 - headerLen) / size);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const char* q = bytes.data() + 10 + headerLen + i * size;
    if (f8) {
      std::memcpy(&out[i], q, 8);
    } else {
      float f;
      std::memcpy(&f, q, 4);
      out[i] = f;
    }
  }
  return out;
}

bool sameFloat(float a, float b) {
  return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}

std::unique_ptr<FieldReader> openVtk(const fs::path& file, const std::string& vectors = "",
                                     int components = 3) {
  DataSettings d;
  d.source = DataSourceKind::Vtk;
  d.vtk.file.pattern = file;
  d.vtk.vectors = vectors;
  d.vtk.components = components;
  return makeFieldReader(d);
}

std::string errorOf(const fs::path& file, const std::string& vectors = "v") {
  try {
    openVtk(file, vectors)->read(0);
  } catch (const DataError& e) {
    return e.what();
  }
  return "no error";
}

// The fixtures, written once for the whole suite.
class XmlVtk : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("glyphtrace_xml_vtk_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const std::string cmd = "/usr/bin/python3 " + std::string(GT_FIXTURES_DIR) +
                            "/write_xml_vtk.py " + dir_.string() + " 2>&1";
    FILE* p = ::popen(cmd.c_str(), "r");
    char buf[4096];
    while (p != nullptr && std::fgets(buf, sizeof buf, p) != nullptr) output_ += buf;
    status_ = p != nullptr ? ::pclose(p) : -1;
    std::ifstream in(dir_ / "manifest.txt");
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) files_.push_back(line);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  void SetUp() override {
    ASSERT_EQ(status_, 0) << "the fixture writer failed (python3, python3-vtk9 and "
                             "python3-numpy are test dependencies):\n"
                          << output_;
    ASSERT_EQ(files_.size(), 240u) << output_;
  }

  // The .npy's frame: the ground truth.
  static FieldFrame npyFrame(double factor = 1.0) {
    DataSettings d;
    d.source = DataSourceKind::Npy;
    d.npy.file.pattern = dir_ / "field.npy";
    d.npy.spacing = kSpacing;
    d.npy.origin = kOrigin;
    FieldFrame f = makeFieldReader(d)->read(0);
    for (float& v : f.values) v = static_cast<float>(v * factor);
    return f;
  }

  static fs::path copyOf(const std::string& name, const std::string& as) {
    fs::copy_file(dir_ / name, dir_ / as, fs::copy_options::overwrite_existing);
    return dir_ / as;
  }

  static inline fs::path dir_;
  static inline std::string output_;
  static inline int status_ = -1;
  static inline std::vector<std::string> files_;
};

std::string kindOf(const std::string& name) {
  return name.substr(0, 3);
}
bool isGridKind(const std::string& kind) {
  return kind == "vti" || kind == "vtr" || kind == "vts";
}

void expectSameValues(const std::vector<float>& got, const std::vector<float>& want,
                      const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t i = 0; i < got.size(); ++i)
    ASSERT_TRUE(sameFloat(got[i], want[i]))
        << what << ": value " << i << " is " << got[i] << ", the .npy has " << want[i];
}

// The value write_xml_vtk.py gives point i of every t_<type> array.
float typedValue(std::size_t i, bool isSigned) {
  return static_cast<float>(static_cast<int>(i * 7 % 100) - (isSigned ? 50 : 0));
}

// ------------------------------------------------------------------ one field, many files

TEST_F(XmlVtk, EveryFormatEncodingAndCompressorGivesTheNpyValues) {
  const FieldFrame truth = npyFrame();
  ASSERT_TRUE(truth.grid);
  for (const std::string& name : files_) {
    SCOPED_TRACE(name);
    for (const std::string array : {"", "v", "v64"}) {
      const auto reader = openVtk(dir_ / name, array);
      ASSERT_EQ(reader->timestepCount(), 1u);
      const FieldFrame f = reader->read(0);
      expectSameValues(f.values, truth.values, name + " array '" + array + "'");
      if (isGridKind(kindOf(name))) {
        // Exactly the .npy's grid: .vtr and .vts points are an exact axis grid.
        ASSERT_TRUE(f.grid);
        EXPECT_EQ(f.grid->dims, truth.grid->dims);
        EXPECT_EQ(f.grid->origin, truth.grid->origin);
        EXPECT_EQ(f.grid->spacing, truth.grid->spacing);
      } else {
        ASSERT_FALSE(f.grid);
        ASSERT_EQ(f.positions.size(), kPoints);
        for (std::size_t i = 0; i < kPoints; ++i) {
          const glm::ivec3 ijk = truth.grid->index(i);
          ASSERT_EQ(f.positions[i], glm::vec3(truth.grid->position(ijk.x, ijk.y, ijk.z))) << i;
        }
      }
      // Every numeric type arrives as the scalar NumPy wrote.
      std::size_t typed = 0;
      for (const NamedScalar& s : f.scalars) {
        if (s.name.rfind("t_", 0) != 0) continue;
        ++typed;
        const bool isSigned = s.name[2] == 'i' || s.name[2] == 'f';
        ASSERT_EQ(s.values.size(), kPoints) << s.name;
        for (std::size_t i = 0; i < kPoints; ++i)
          ASSERT_EQ(s.values[i], typedValue(i, isSigned)) << s.name << " point " << i;
      }
      EXPECT_EQ(typed, 10u);
    }
  }
}

TEST_F(XmlVtk, CellDataSitsAtTheCellCentresVtkComputes) {
  for (const std::string& name : files_) {
    SCOPED_TRACE(name);
    const std::string kind = kindOf(name);
    const std::vector<double> centres = readNpyValues(dir_ / (kind + "_centres.npy"));
    const std::vector<double> cv = readNpyValues(dir_ / (kind + "_cv.npy"));
    const FieldFrame f = openVtk(dir_ / name, "cv")->read(0);
    const std::size_t cells = cv.size() / 3;
    ASSERT_EQ(centres.size(), cells * 3);
    ASSERT_EQ(f.pointCount(), cells);
    for (std::size_t i = 0; i < cv.size(); ++i)
      ASSERT_EQ(f.values[i], static_cast<float>(cv[i])) << i;
    for (std::size_t c = 0; c < cells; ++c) {
      glm::dvec3 p;
      if (f.grid) {
        const glm::ivec3 ijk = f.grid->index(c);
        p = f.grid->position(ijk.x, ijk.y, ijk.z);
      } else {
        p = f.positions[c];
      }
      for (int a = 0; a < 3; ++a) ASSERT_NEAR(p[a], centres[3 * c + a], 1e-6) << "cell " << c;
    }
    // The cell data's one-component array comes along, per cell.
    const auto cs = std::ranges::find(f.scalars, std::string("cs"), &NamedScalar::name);
    ASSERT_NE(cs, f.scalars.end());
    for (std::size_t c = 0; c < cells; ++c) ASSERT_EQ(cs->values[c], 3.0f * c);
  }
}

TEST_F(XmlVtk, AppendedBlockFoundAcrossTheReadersChunks) {
  // The reader reads 1 MiB at a time until it finds <AppendedData>'s '_': pad the XML with a
  // comment so that the tag straddles the first chunk's end, or lies well past it.
  const std::string text = readText(dir_ / "vts_raw_zlib_UInt64_BigEndian.vts");
  const std::size_t tag = text.find("<AppendedData");
  const std::size_t insertAt = text.find("<StructuredGrid");
  ASSERT_NE(tag, std::string::npos);
  ASSERT_NE(insertAt, std::string::npos);
  const FieldFrame truth = npyFrame();
  for (const std::size_t tagAt : {(std::size_t{1} << 20) - 5, (std::size_t{3} << 20)}) {
    const std::size_t pad = tagAt - tag - 7;  // "<!--" + pad + "-->" moves the tag to tagAt
    std::string padded = text;
    padded.insert(insertAt, "<!--" + std::string(pad, 'x') + "-->");
    ASSERT_EQ(padded.find("<AppendedData"), tagAt);
    writeText(dir_ / "padded.vts", padded);
    expectSameValues(openVtk(dir_ / "padded.vts")->read(0).values, truth.values, "padded");
  }
}

// ------------------------------------------------------------------ renders

struct Pixels {
  std::vector<glm::vec4> rgba;
  bool operator==(const Pixels&) const = default;
};

Pixels render(const std::string& dataTable) {
  const std::string text =
      "[output]\nwidth = 40\nheight = 30\nsamples = 1\n"
      "[glyphs]\nshape = \"sphere\"\nmagnitude_max = 2.0\ncolor_range = [0.0, 2.0]\n"
      "[data]\n" +
      dataTable;
  const Scene s = parseScene(text, "xml_vtk.toml");
  const frame::PreparedFrame frame = frame::prepareFrame(s);
  tracer::RenderControl control;
  control.threads = 1;
  const tracer::RenderResult r = tracer::renderFrame(frame, control);
  Pixels out;
  for (int y = 0; y < s.output.height; ++y)
    for (int x = 0; x < s.output.width; ++x) out.rgba.push_back(r.film->at(x, y).rgba);
  return out;
}

TEST_F(XmlVtk, GridFilesRenderPixelIdenticalToTheNpy) {
  const Pixels npy = render("source = \"npy\"\nfile = \"" + (dir_ / "field.npy").string() +
                            "\"\nspacing = [0.5, 0.25, 1.0]\norigin = [1.0, -2.0, 0.5]\n");
  // Not blank: the glyphs are in view, so equality says something.
  std::size_t lit = 0;
  for (const glm::vec4& p : npy.rgba) lit += p != npy.rgba.front();
  ASSERT_GT(lit, 40u);
  const char* modes[] = {"ascii", "binary", "appended", "raw"};
  const char* compressors[] = {"none", "zlib", "lz4", "lzma"};
  int k = 0;
  for (const std::string kind : {"vti", "vtr", "vts"})
    for (const char* mode : modes) {
      const std::string name = kind + "_" + mode + "_" + compressors[k % 4] + "_" +
                               (k % 2 ? "UInt64" : "UInt32") + "_LittleEndian." + kind;
      ++k;
      SCOPED_TRACE(name);
      EXPECT_TRUE(render("source = \"vtk\"\nfile = \"" + (dir_ / name).string() + "\"\n") == npy);
    }
  // The .pvd's first timestep is the same field.
  EXPECT_TRUE(render("source = \"vtk\"\nfile = \"" + (dir_ / "series.pvd").string() +
                     "\"\ntime = 0.5\n") == npy);
  // ... and its second, twice the field, is not (magnitude_max and color_range are fixed, so
  // sizes and colours follow the data): the comparison sees the values.
  EXPECT_FALSE(render("source = \"vtk\"\nfile = \"" + (dir_ / "series.pvd").string() +
                      "\"\ntime = 0.75\n") == npy);
}

// ------------------------------------------------------------------ .pvd time series

TEST_F(XmlVtk, PvdIsATimeSeriesOrderedByItsTimesteps) {
  const auto reader = openVtk(dir_ / "series.pvd");
  ASSERT_EQ(reader->timestepCount(), 3u);
  // Listed as t = 1.0, 0.5, 0.75: timestep k holds the field times k + 1.
  for (std::size_t k = 0; k < 3; ++k)
    expectSameValues(reader->read(k).values, npyFrame(static_cast<double>(k + 1)).values,
                     "timestep " + std::to_string(k));

  // The timestep values are the clock: time 0.75 is timestep 1.
  const std::string table =
      "[data]\nsource = \"vtk\"\nfile = \"" + (dir_ / "series.pvd").string() + "\"\ntime = 0.75\n";
  const Scene s = parseScene(table, "pvd.toml");
  EXPECT_EQ(s.data.timeStart, 0.5);
  EXPECT_EQ(s.data.timeStep, 0.25);
  const auto source = makeDataSource(s.data);
  const FrameTime frame = resolveFrameTime(s.data, *source);
  EXPECT_EQ(frame.timestep, 1);
  EXPECT_EQ(source->timestep(1).time, 0.75);
  // The resolved scene keeps that clock (time_start and time_step written out).
  EXPECT_EQ(parseScene(toToml(s), "again.toml").data, s.data);
  // The image's provenance names the collection and the file of the frame's timestep.
  const std::vector<fs::path> files = dataFilesOf(s);
  EXPECT_NE(std::ranges::find(files, fs::absolute(dir_ / "series/step_1.vti").lexically_normal()),
            files.end());
  EXPECT_EQ(std::ranges::find(files, fs::absolute(dir_ / "series/step_0.vti").lexically_normal()),
            files.end());

  // A clock of the scene's own wins over the collection's.
  const Scene own = parseScene(table + "time_start = 0.0\ntime_step = 1.0\n", "own.toml");
  EXPECT_EQ(own.data.timeStart, 0.0);
  EXPECT_EQ(own.data.timeStep, 1.0);
}

TEST_F(XmlVtk, UnevenPvdTimesNeedAClockOfTheScenes) {
  const std::string pvd =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\">\n<Collection>\n"
      "<DataSet timestep=\"0\" file=\"series/step_0.vti\"/>\n"
      "<DataSet timestep=\"1\" file=\"series/step_1.vti\"/>\n"
      "<DataSet timestep=\"3\" file=\"series/step_2.vti\"/>\n</Collection>\n</VTKFile>\n";
  writeText(dir_ / "uneven.pvd", pvd);
  const std::string table =
      "[data]\nsource = \"vtk\"\nfile = \"" + (dir_ / "uneven.pvd").string() + "\"\n";
  try {
    parseScene(table, "uneven.toml");
    FAIL() << "parsed";
  } catch (const SceneError& e) {
    EXPECT_TRUE(contains(e.what(), "uneven.toml:3"));
    EXPECT_TRUE(contains(e.what(), "not evenly spaced"));
  }
  EXPECT_EQ(parseScene(table + "time_step = 0.5\n", "t.toml").data.timeStep, 0.5);
}

// ------------------------------------------------------------------ bad files

TEST_F(XmlVtk, XmlSyntaxErrorGivesLineAndColumn) {
  std::string text = readText(dir_ / "vti_ascii_none_UInt32_LittleEndian.vti");
  const std::size_t at = text.find("<CellData");
  ASSERT_NE(at, std::string::npos);
  text.insert(at + 9, " =");  // "<CellData =": an attribute without a name
  writeText(dir_ / "syntax.vti", text);
  const std::string err = errorOf(dir_ / "syntax.vti");
  EXPECT_TRUE(contains(err, "syntax.vti:" + lineCol(text, at + 10) + ": XML syntax error"));
}

TEST_F(XmlVtk, Base64BlockCutShort) {
  std::string text = readText(dir_ / "vti_binary_none_UInt32_LittleEndian.vti");
  const std::size_t array = text.find("<DataArray type=\"Float32\" Name=\"v\"");
  ASSERT_NE(array, std::string::npos);
  const std::size_t begin = text.find('>', array) + 1;
  const std::size_t end = text.find('<', begin);
  // Keep the header and a third of the data.
  text.erase(begin + (end - begin) / 3, (end - begin) - (end - begin) / 3);
  writeText(dir_ / "short.vti", text);
  EXPECT_TRUE(contains(errorOf(dir_ / "short.vti"),
                       "short.vti:" + lineCol(text, array) +
                           ": DataArray 'v': the inline base64 data is cut short"));
}

// The appended block of a raw-encoded file and the compression header of its first array.
struct Appended {
  std::string text;
  std::size_t start = 0;  // first byte after '_'
  std::uint32_t word(std::size_t i) const {
    std::uint32_t v;
    std::memcpy(&v, text.data() + start + 4 * i, 4);
    return v;
  }
  void setWord(std::size_t i, std::uint32_t v) { std::memcpy(text.data() + start + 4 * i, &v, 4); }
};

TEST_F(XmlVtk, CompressedBlockWhoseSizeHeaderLies) {
  Appended a{readText(dir_ / "vti_raw_zlib_UInt32_LittleEndian.vti")};
  a.start = a.text.find('_', a.text.find("<AppendedData")) + 1;
  const std::size_t array = a.text.find("<DataArray type=\"Float32\" Name=\"v\"");
  const std::string where = lineCol(a.text, array);
  // 60 points x 3 floats = 720 bytes in blocks of 256: 3 blocks, the last of 208.
  ASSERT_EQ(a.word(0), 3u);
  ASSERT_EQ(a.word(1), 256u);
  ASSERT_EQ(a.word(2), 208u);

  Appended big = a;
  big.setWord(3, 0x7fffffff);  // block 1 "is" 2 GiB
  writeText(dir_ / "big.vti", big.text);
  const std::string bigErr = errorOf(dir_ / "big.vti");
  EXPECT_TRUE(contains(bigErr, "big.vti:" + where + ": DataArray 'v': its compression header "));
  EXPECT_TRUE(contains(bigErr, "bytes of compressed blocks, but only"));

  Appended blocks = a;
  blocks.setWord(0, 0x40000000);  // a billion blocks: their sizes alone outgrow the file
  writeText(dir_ / "blocks.vti", blocks.text);
  EXPECT_TRUE(contains(errorOf(dir_ / "blocks.vti"),
                       "names 1073741824 blocks, more than the raw appended data could hold"));

  Appended total = a;
  total.setWord(2, 200);  // the blocks no longer add up to the array
  writeText(dir_ / "total.vti", total.text);
  EXPECT_TRUE(contains(errorOf(dir_ / "total.vti"),
                       "total.vti:" + where +
                           ": DataArray 'v': its compression header (3 blocks of 256 bytes, the "
                           "last 200) does not add up to the 720 bytes"));

  // Sizes that add up but put the block boundary in the wrong place: zlib finds out.
  Appended shifted = a;
  shifted.setWord(3, a.word(3) - 1);
  shifted.setWord(4, a.word(4) + 1);
  writeText(dir_ / "shifted.vti", shifted.text);
  EXPECT_TRUE(contains(errorOf(dir_ / "shifted.vti"), "compressed block 1 of 3"));

  // The file cut off inside its blocks.
  writeText(dir_ / "cut.vti", a.text.substr(0, a.start + 40));
  EXPECT_TRUE(contains(errorOf(dir_ / "cut.vti"), "cut.vti:" + where + ": DataArray 'v'"));
}

TEST_F(XmlVtk, PvdNamingAMissingFile) {
  const std::string pvd =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n"
      "    <DataSet timestep=\"0\" file=\"series/step_0.vti\"/>\n"
      "    <DataSet timestep=\"1\" file=\"series/gone.vti\"/>\n  </Collection>\n</VTKFile>\n";
  writeText(dir_ / "missing.pvd", pvd);
  const std::size_t at = pvd.find("<DataSet timestep=\"1\"");
  try {
    openVtk(dir_ / "missing.pvd");
    FAIL() << "opened";
  } catch (const DataError& e) {
    EXPECT_TRUE(contains(e.what(), "missing.pvd:" + lineCol(pvd, at) +
                                       ": DataSet file \"series/gone.vti\" does not exist"));
  }
}

TEST_F(XmlVtk, ArrayWithTheWrongNumberOfTuples) {
  // ASCII: one value short.
  std::string text = readText(dir_ / "vti_ascii_none_UInt32_LittleEndian.vti");
  const std::size_t array = text.find("<DataArray type=\"Float32\" Name=\"v\"");
  const std::size_t begin = text.find_first_not_of(" \n", text.find('>', array) + 1);
  text.erase(begin, text.find(' ', begin) - begin + 1);
  writeText(dir_ / "few.vti", text);
  EXPECT_TRUE(contains(errorOf(dir_ / "few.vti"),
                       "few.vti:" + lineCol(text, array) +
                           ": DataArray 'v' has 179 values; expected 180 (60 tuples x 3 "
                           "components)"));

  // Binary: a piece that claims one point fewer than its arrays hold.
  std::string vtu = readText(dir_ / "vtu_binary_none_UInt32_LittleEndian.vtu");
  const std::size_t n = vtu.find("NumberOfPoints=\"60\"");
  ASSERT_NE(n, std::string::npos);
  vtu.replace(n, 19, "NumberOfPoints=\"59\"");
  writeText(dir_ / "fewer.vtu", vtu);
  EXPECT_TRUE(contains(errorOf(dir_ / "fewer.vtu"),
                       "fewer.vtu:" + lineCol(vtu, vtu.find("<DataArray", vtu.find("<Points>"))) +
                           ": DataArray 'p': its header says 1440 bytes; the array needs 1416 "
                           "bytes (59 tuples x 3 components of Float64)"));
}

TEST_F(XmlVtk, AbsurdSizesAreRefusedBeforeAllocation) {
  for (const char* name :
       {"vtu_raw_none_UInt64_LittleEndian.vtu", "vtu_raw_lz4_UInt64_LittleEndian.vtu",
        "vtu_ascii_none_UInt32_LittleEndian.vtu", "vtu_binary_lzma_UInt32_LittleEndian.vtu"}) {
    SCOPED_TRACE(name);
    std::string vtu = readText(dir_ / name);
    const std::size_t n = vtu.find("NumberOfPoints=\"60\"");
    ASSERT_NE(n, std::string::npos);
    vtu.replace(n, 19, "NumberOfPoints=\"2000000000\"");
    writeText(dir_ / "huge.vtu", vtu);
    // 2e9 points pass the point limit; their 24 GB of Points fail against the file.
    const std::string err = errorOf(dir_ / "huge.vtu");
    EXPECT_TRUE(contains(err, "huge.vtu:"));
    EXPECT_TRUE(contains(err, "DataArray"));
    EXPECT_FALSE(contains(err, "bad_alloc"));
  }
  std::string vtu = readText(dir_ / "vtu_raw_none_UInt64_LittleEndian.vtu");
  const std::size_t n = vtu.find("NumberOfPoints=\"60\"");
  vtu.replace(n, 19, "NumberOfPoints=\"9000000000\"");
  writeText(dir_ / "huger.vtu", vtu);
  EXPECT_TRUE(contains(errorOf(dir_ / "huger.vtu"),
                       "NumberOfPoints=\"9000000000\"; allowed: an integer from 0 to 2147483648"));
}

TEST_F(XmlVtk, NoArrayOfThatNameListsTheArrays) {
  const std::string err = errorOf(dir_ / "vtp_binary_zlib_UInt32_LittleEndian.vtp", "velocity");
  EXPECT_TRUE(contains(err, "no point or cell array named 'velocity'"));
  EXPECT_TRUE(contains(err, "'v' (3 components)"));
  EXPECT_TRUE(contains(err, "CellData: 'cv' (3 components), 'cs' (1 component)"));
}

}  // namespace
