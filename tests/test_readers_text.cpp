// Tests of the VTK legacy reader (scene/vtk_reader.h) and the point-table reader
// (scene/table_reader.h).
//
// Every fixture is written by its test into a fresh temporary folder: VTK files in ASCII (floats
// printed with max_digits10, so they read back exactly) and BINARY (big-endian bytes assembled
// here, read back bit for bit), and CSV / whitespace tables. Each bad file checks its message:
// the file's name, the line (and column) where that makes sense, and the fact that is wrong.
#include <gtest/gtest.h>

#include <unistd.h>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "scene/field_reader.h"
#include "scene/table_reader.h"
#include "scene/vtk_reader.h"

namespace fs = std::filesystem;
using namespace gt::scene;

namespace {

// ---------------------------------------------------------------------------- helpers

class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : name)
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    dir_ = fs::temp_directory_path() /
           ("glyphtrace_readers_text_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& bytes) const {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }

  fs::path dir_;
};

::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << part << "' is not in: " << text;
}

// The message of the DataError that `f` throws ("" and a failure if it throws none).
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const DataError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a DataError";
  return "";
}

std::uint32_t bits(float f) {
  return std::bit_cast<std::uint32_t>(f);
}

void expectSameFloats(const std::vector<float>& got, const std::vector<float>& want) {
  ASSERT_EQ(got.size(), want.size());
  int reported = 0;
  for (std::size_t i = 0; i < got.size() && reported < 5; ++i)
    if (bits(got[i]) != bits(want[i])) {
      ADD_FAILURE() << "value " << i << ": got " << got[i] << ", want " << want[i];
      ++reported;
    }
}

std::vector<float> flatten(const std::vector<glm::vec3>& v) {
  std::vector<float> out;
  for (const auto& p : v) out.insert(out.end(), {p.x, p.y, p.z});
  return out;
}

const NamedScalar* findScalar(const FieldFrame& frame, const std::string& name) {
  for (const auto& s : frame.scalars)
    if (s.name == name) return &s;
  return nullptr;
}

std::vector<std::string> scalarNames(const FieldFrame& frame) {
  std::vector<std::string> names;
  for (const auto& s : frame.scalars) names.push_back(s.name);
  return names;
}

// Doubles spread over many magnitudes and both signs; deterministic.
std::vector<double> sampleValues(std::size_t n, std::uint64_t seed) {
  std::vector<double> out(n);
  std::uint64_t state = seed * 0x9E3779B97F4A7C15ull + 1;
  for (auto& v : out) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    const double unit = static_cast<double>(state >> 11) / 9007199254740992.0;  // [0, 1)
    v = (unit - 0.5) * std::ldexp(1.0, static_cast<int>((state >> 3) % 40) - 20);
  }
  return out;
}

template <class T>
std::vector<T> sample(std::size_t n, std::uint64_t seed) {
  const std::vector<double> d = sampleValues(n, seed);
  return std::vector<T>(d.begin(), d.end());
}

template <class T>
std::vector<float> narrowed(const std::vector<T>& v) {
  std::vector<float> out;
  for (const T x : v) out.push_back(static_cast<float>(x));
  return out;
}

template <class T>
std::string bigEndian(T value) {
  using U = std::conditional_t<
      sizeof(T) == 1, std::uint8_t,
      std::conditional_t<sizeof(T) == 2, std::uint16_t,
                         std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
  const U u = std::bit_cast<U>(value);
  std::string out(sizeof(T), '\0');
  for (std::size_t i = 0; i < sizeof(T); ++i)
    out[i] = static_cast<char>((u >> (8 * (sizeof(T) - 1 - i))) & 0xFF);
  return out;
}

template <class T>
std::string asText(T value) {
  if constexpr (std::is_floating_point_v<T>) {
    std::ostringstream os;
    os << std::setprecision(std::numeric_limits<T>::max_digits10) << value;
    return os.str();
  } else {
    return std::to_string(+value);
  }
}

template <class T>
constexpr const char* vtkType() {
  if constexpr (std::is_same_v<T, float>) return "float";
  if constexpr (std::is_same_v<T, double>) return "double";
  if constexpr (std::is_same_v<T, std::int32_t>) return "int";
  if constexpr (std::is_same_v<T, std::int16_t>) return "short";
  if constexpr (std::is_same_v<T, std::uint8_t>) return "unsigned_char";
  if constexpr (std::is_same_v<T, std::int64_t>) return "vtktypeint64";
  return "?";
}

// A VTK legacy file being written: keyword lines and payloads in either encoding.
class Vtk {
 public:
  explicit Vtk(bool binary, const std::string& version = "3.0") : binary_(binary) {
    text_ =
        "# vtk DataFile Version " + version + "\ntest data\n" + (binary ? "BINARY\n" : "ASCII\n");
  }
  Vtk& line(const std::string& s) {
    text_ += s + "\n";
    return *this;
  }
  template <class T>
  Vtk& data(const std::vector<T>& values) {
    if (binary_) {
      for (const T v : values) text_ += bigEndian(v);
      text_ += "\n";
    } else {
      for (std::size_t i = 0; i < values.size(); ++i)
        text_ += asText(values[i]) + ((i % 6 == 5 || i + 1 == values.size()) ? "\n" : " ");
    }
    return *this;
  }
  // The number of the line the next line() will write.
  std::size_t nextLine() const {
    return static_cast<std::size_t>(std::count(text_.begin(), text_.end(), '\n')) + 1;
  }
  const std::string& text() const { return text_; }
  bool binary() const { return binary_; }

 private:
  bool binary_;
  std::string text_;
};

VtkSettings vtkSettings(const fs::path& file, const std::string& vectors = "", int components = 3) {
  VtkSettings s;
  s.file.pattern = file;
  s.vectors = vectors;
  s.components = components;
  return s;
}

FieldFrame readVtk(const VtkSettings& s, std::size_t k = 0) {
  return openVtkReader(s)->read(k);
}

// ---------------------------------------------------------------------------- VTK: grids

// STRUCTURED_POINTS with a VECTORS and two SCALARS arrays, for each encoding and type.
class VtkStructuredPoints : public TempDirTest,
                            public ::testing::WithParamInterface<std::tuple<bool, bool>> {
 protected:
  template <class T>
  void roundTrip(bool binary) {
    const std::size_t n = 3 * 2 * 4;
    const auto vectors = sample<T>(3 * n, 1);
    const auto pressure = sample<T>(n, 2);
    const auto temperature = sample<double>(n, 3);
    Vtk vtk(binary);
    vtk.line("DATASET STRUCTURED_POINTS")
        .line("DIMENSIONS 3 2 4")
        .line("SPACING 0.5 1.25 2")
        .line("ORIGIN -1 2.5 1e3")
        .line("POINT_DATA " + std::to_string(n))
        .line(std::string("SCALARS pressure ") + vtkType<T>() + " 1")
        .line("LOOKUP_TABLE default")
        .data(pressure)
        .line(std::string("VECTORS velocity ") + vtkType<T>())
        .data(vectors)
        .line("SCALARS temperature double")
        .line("LOOKUP_TABLE default")
        .data(temperature);
    const auto path = write("grid.vtk", vtk.text());
    const auto reader = openVtkReader(vtkSettings(path));
    EXPECT_EQ(reader->timestepCount(), 1u);
    const FieldFrame f = reader->read(0);
    ASSERT_TRUE(f.grid.has_value());
    EXPECT_EQ(f.grid->dims, glm::ivec3(3, 2, 4));
    EXPECT_EQ(f.grid->spacing, glm::dvec3(0.5, 1.25, 2.0));
    EXPECT_EQ(f.grid->origin, glm::dvec3(-1.0, 2.5, 1000.0));
    EXPECT_TRUE(f.positions.empty());
    EXPECT_EQ(f.components, 3);
    EXPECT_EQ(f.pointCount(), n);
    expectSameFloats(f.values, narrowed(vectors));
    ASSERT_EQ(scalarNames(f), (std::vector<std::string>{"pressure", "temperature"}));
    expectSameFloats(f.scalars[0].values, narrowed(pressure));
    expectSameFloats(f.scalars[1].values, narrowed(temperature));
  }
};

TEST_P(VtkStructuredPoints, ReadsBackExactly) {
  const auto [binary, isDouble] = GetParam();
  if (isDouble)
    roundTrip<double>(binary);
  else
    roundTrip<float>(binary);
}

INSTANTIATE_TEST_SUITE_P(EncodingsAndTypes, VtkStructuredPoints,
                         ::testing::Combine(::testing::Bool(), ::testing::Bool()),
                         [](const auto& info) {
                           return std::string(std::get<0>(info.param) ? "Binary" : "Ascii") +
                                  (std::get<1>(info.param) ? "Double" : "Float");
                         });

class VtkReaderTest : public TempDirTest {};

TEST_F(VtkReaderTest, BinaryKeepsSpecialFloatsBitForBit) {
  std::vector<float> v = {-0.0f, std::numeric_limits<float>::denorm_min(),
                          std::numeric_limits<float>::max(),
                          -std::numeric_limits<float>::infinity(),
                          std::bit_cast<float>(std::uint32_t{0x7fc01234}),  // NaN with payload
                          1.0f,
                          // 0x0a and 0x20 bytes: a payload full of "newlines" and "spaces"
                          std::bit_cast<float>(std::uint32_t{0x0a0a0a0a}),
                          std::bit_cast<float>(std::uint32_t{0x20202020}),
                          std::bit_cast<float>(std::uint32_t{0x0d0a0d0a})};
  Vtk vtk(true);
  vtk.line("DATASET STRUCTURED_POINTS")
      .line("DIMENSIONS 3 1 1")
      .line("POINT_DATA 3")
      .line("VECTORS v float")
      .data(v);
  const FieldFrame f = readVtk(vtkSettings(write("special.vtk", vtk.text())));
  expectSameFloats(f.values, v);
}

TEST_F(VtkReaderTest, AspectRatioAndDefaultOrigin) {
  Vtk vtk(false);
  vtk.line("DATASET STRUCTURED_POINTS")
      .line("DIMENSIONS 2 1 1")
      .line("ASPECT_RATIO 3 4 5")
      .line("POINT_DATA 2")
      .line("VECTORS v float")
      .line("1 2 3 4 5 6");
  const FieldFrame f = readVtk(vtkSettings(write("a.vtk", vtk.text())));
  ASSERT_TRUE(f.grid);
  EXPECT_EQ(f.grid->spacing, glm::dvec3(3, 4, 5));
  EXPECT_EQ(f.grid->origin, glm::dvec3(0.0));
  expectSameFloats(f.values, {1, 2, 3, 4, 5, 6});
}

TEST_F(VtkReaderTest, SelectsVectorsByNameOrTakesTheFirst) {
  Vtk vtk(false);
  vtk.line("DATASET STRUCTURED_POINTS")
      .line("DIMENSIONS 2 1 1")
      .line("POINT_DATA 2")
      .line("SCALARS three float 3")
      .line("LOOKUP_TABLE default")
      .line("7 7 7 8 8 8")
      .line("VECTORS first float")
      .line("1 2 3 4 5 6")
      .line("SCALARS p float")
      .line("LOOKUP_TABLE default")
      .line("0.5 -0.5")
      .line("VECTORS wind double")
      .line("10 20 30 40 50 60");
  const auto path = write("two.vtk", vtk.text());
  expectSameFloats(readVtk(vtkSettings(path)).values, {1, 2, 3, 4, 5, 6});
  const FieldFrame wind = readVtk(vtkSettings(path, "wind"));
  expectSameFloats(wind.values, {10, 20, 30, 40, 50, 60});
  // A three-component SCALARS array can be named as the vectors too ...
  expectSameFloats(readVtk(vtkSettings(path, "three")).values, {7, 7, 7, 8, 8, 8});
  // ... but only one-component arrays become scalars.
  ASSERT_EQ(scalarNames(wind), std::vector<std::string>{"p"});
  expectSameFloats(wind.scalars[0].values, {0.5f, -0.5f});
}

TEST_F(VtkReaderTest, ScalarFieldTakesTheFirstOneComponentScalars) {
  for (const bool binary : {false, true}) {
    SCOPED_TRACE(binary ? "binary" : "ascii");
    const std::vector<std::int16_t> shorts = {-3, 32767, -32768, 0, 1, 2};
    const std::vector<std::int32_t> ints = {-7, 2147483647, 0, 12, 13, 14};
    const std::vector<std::uint8_t> bytes = {0, 255, 10, 32, 13, 1};
    const std::vector<std::int64_t> longs = {-1, 1ll << 40, 3, 4, 5, 6};
    Vtk vtk(binary);
    vtk.line("DATASET STRUCTURED_POINTS")
        .line("DIMENSIONS 3 2 1")
        .line("POINT_DATA 6")
        .line("VECTORS v float")
        .data(sample<float>(18, 5))
        .line("SCALARS density short")
        .line("LOOKUP_TABLE default")
        .data(shorts)
        .line("SCALARS count int 1")
        .line("LOOKUP_TABLE default")
        .data(ints)
        .line("SCALARS mask unsigned_char")
        .line("LOOKUP_TABLE default")
        .data(bytes)
        .line("SCALARS big vtktypeint64")
        .line("LOOKUP_TABLE default")
        .data(longs);
    const auto path = write("scalars.vtk", vtk.text());

    const FieldFrame first = readVtk(vtkSettings(path, "", 1));
    EXPECT_EQ(first.components, 1);
    expectSameFloats(first.values, narrowed(shorts));
    ASSERT_EQ(scalarNames(first), (std::vector<std::string>{"count", "mask", "big"}));
    expectSameFloats(findScalar(first, "count")->values, narrowed(ints));
    expectSameFloats(findScalar(first, "mask")->values, narrowed(bytes));
    expectSameFloats(findScalar(first, "big")->values, narrowed(longs));

    const FieldFrame named = readVtk(vtkSettings(path, "mask", 1));
    expectSameFloats(named.values, narrowed(bytes));
    ASSERT_EQ(scalarNames(named), (std::vector<std::string>{"density", "count", "big"}));
  }
}

TEST_F(VtkReaderTest, BinaryBitArraysUnpackMostSignificantBitFirst) {
  Vtk vtk(true);
  vtk.line("DATASET STRUCTURED_POINTS")
      .line("DIMENSIONS 10 1 1")
      .line("POINT_DATA 10")
      .line("SCALARS flags bit")
      .line("LOOKUP_TABLE default");
  std::string text = vtk.text() + std::string("\xA5\xC0", 2) + "\n";
  const FieldFrame f = readVtk(vtkSettings(write("bits.vtk", text), "", 1));
  expectSameFloats(f.values, {1, 0, 1, 0, 0, 1, 0, 1, 1, 1});
}

TEST_F(VtkReaderTest, EscapedArrayNamesAreDecoded) {
  Vtk vtk(false);
  vtk.line("DATASET STRUCTURED_POINTS")
      .line("DIMENSIONS 1 1 1")
      .line("POINT_DATA 1")
      .line("VECTORS flow%20speed float")
      .line("1 2 3")
      .line("SCALARS p%25 float")
      .line("LOOKUP_TABLE default")
      .line("4");
  const FieldFrame f = readVtk(vtkSettings(write("names.vtk", vtk.text()), "flow speed"));
  expectSameFloats(f.values, {1, 2, 3});
  EXPECT_EQ(scalarNames(f), std::vector<std::string>{"p%"});
}

TEST_F(VtkReaderTest, OtherAttributesAreSkippedInBothEncodings) {
  for (const bool binary : {false, true}) {
    SCOPED_TRACE(binary ? "binary" : "ascii");
    const std::size_t n = 4;
    const auto v = sample<float>(3 * n, 9);
    Vtk vtk(binary);
    vtk.line("DATASET STRUCTURED_POINTS")
        .line("DIMENSIONS 2 2 1")
        .line("FIELD FieldData 1")
        .line("TIME 1 1 double")
        .data(std::vector<double>{12.5})
        .line("POINT_DATA 4")
        .line("NORMALS n float")
        .data(sample<float>(3 * n, 10))
        .line("TEXTURE_COORDINATES uv 2 float")
        .data(sample<float>(2 * n, 11))
        .line("TENSORS stress double")
        .data(sample<double>(9 * n, 12))
        .line("COLOR_SCALARS rgb 3");
    if (binary)
      vtk.data(std::vector<std::uint8_t>(3 * n, 10));
    else
      vtk.data(std::vector<float>(3 * n, 0.5f));
    vtk.line("LOOKUP_TABLE table 2");
    if (binary)
      vtk.data(std::vector<std::uint8_t>(4 * 2, 32));
    else
      vtk.data(std::vector<float>(4 * 2, 0.25f));
    vtk.line("GLOBAL_IDS ids int")
        .data(std::vector<std::int32_t>{10, 11, 12, 13})
        .line("VECTORS v float")
        .data(v);
    const FieldFrame f = readVtk(vtkSettings(write("attrs.vtk", vtk.text())));
    expectSameFloats(f.values, v);
    EXPECT_TRUE(f.scalars.empty());
  }
}

TEST_F(VtkReaderTest, FieldArraysWithOneTuplePerPointAreArrays) {
  for (const bool binary : {false, true}) {
    SCOPED_TRACE(binary ? "binary" : "ascii");
    const auto speed = sample<float>(3, 20);
    const auto vel = sample<double>(9, 21);
    Vtk vtk(binary);
    vtk.line("DATASET POLYDATA")
        .line("POINTS 3 float")
        .data(sample<float>(9, 22))
        .line("POINT_DATA 3")
        .line("FIELD FieldData 4")
        .line("speed 1 3 float")
        .data(speed)
        .line("METADATA")
        .line("INFORMATION 0")
        .line("")
        .line("vel 3 3 double")
        .data(vel)
        .line("NULL_ARRAY")
        .line("other 1 2 int")  // not one tuple per point: skipped
        .data(std::vector<std::int32_t>{1, 2});
    const auto path = write("field.vtk", vtk.text());
    const FieldFrame f = readVtk(vtkSettings(path, "vel"));
    expectSameFloats(f.values, narrowed(vel));
    ASSERT_EQ(scalarNames(f), std::vector<std::string>{"speed"});
    expectSameFloats(f.scalars[0].values, speed);
    const FieldFrame s = readVtk(vtkSettings(path, "speed", 1));
    expectSameFloats(s.values, speed);
  }
}

// ---------------------------------------------------------------------------- VTK: points

TEST_F(VtkReaderTest, PolyDataAsciiWithCellsAndCellData) {
  const auto points = sample<float>(12, 30);
  const auto v = sample<float>(12, 31);
  Vtk vtk(false);
  vtk.line("DATASET POLYDATA")
      .line("POINTS 4 float")
      .data(points)
      .line("VERTICES 2 4")
      .line("1 0")
      .line("1 1")
      .line("LINES 1 3")
      .line("2 2 3")
      .line("CELL_DATA 3")
      .line("SCALARS cellid int 1")
      .line("LOOKUP_TABLE default")
      .line("0 1 2")
      .line("VECTORS cellv float")
      .line("1 1 1 2 2 2 3 3 3")
      .line("POINT_DATA 4")
      .line("VECTORS v float")
      .data(v);
  const FieldFrame f = readVtk(vtkSettings(write("poly.vtk", vtk.text())));
  EXPECT_FALSE(f.grid);
  expectSameFloats(flatten(f.positions), points);
  expectSameFloats(f.values, v);
  EXPECT_TRUE(f.scalars.empty());  // the cell scalars are not point scalars
}

TEST_F(VtkReaderTest, PolyDataBinaryWithPolygonsAndCellDataFirst) {
  const auto points = sample<double>(15, 40);
  const auto v = sample<float>(15, 41);
  const auto p = sample<float>(5, 42);
  Vtk vtk(true);
  vtk.line("DATASET POLYDATA")
      .line("POINTS 5 double")
      .data(points)
      .line("POLYGONS 2 8")
      // 10 and 32 are a newline and a space when read as bytes.
      .data(std::vector<std::int32_t>{3, 0, 1, 2, 3, 10, 32, 4})
      .line("TRIANGLE_STRIPS 1 4")
      .data(std::vector<std::int32_t>{3, 2, 3, 4})
      .line("CELL_DATA 3")
      .line("VECTORS cv double")
      .data(sample<double>(9, 43))
      .line("POINT_DATA 5")
      .line("SCALARS p float")
      .line("LOOKUP_TABLE default")
      .data(p)
      .line("VECTORS v float")
      .data(v);
  const FieldFrame f = readVtk(vtkSettings(write("poly.vtk", vtk.text())));
  expectSameFloats(flatten(f.positions), narrowed(points));
  expectSameFloats(f.values, v);
  ASSERT_EQ(scalarNames(f), std::vector<std::string>{"p"});
  expectSameFloats(f.scalars[0].values, p);
}

TEST_F(VtkReaderTest, UnstructuredGridInBothEncodings) {
  for (const bool binary : {false, true}) {
    SCOPED_TRACE(binary ? "binary" : "ascii");
    const auto points = sample<float>(18, 50);
    const auto v = sample<double>(18, 51);
    Vtk vtk(binary);
    vtk.line("DATASET UNSTRUCTURED_GRID")
        .line("POINTS 6 float")
        .data(points)
        .line("CELLS 2 10")
        .data(std::vector<std::int32_t>{4, 0, 1, 2, 3, 4, 2, 3, 4, 5})
        .line("CELL_TYPES 2")
        .data(std::vector<std::int32_t>{10, 10})
        .line("POINT_DATA 6")
        .line("VECTORS velocity double")
        .data(v)
        .line("CELL_DATA 2")
        .line("SCALARS material int")
        .line("LOOKUP_TABLE default")
        .data(std::vector<std::int32_t>{1, 2});
    const FieldFrame f = readVtk(vtkSettings(write("ug.vtk", vtk.text())));
    expectSameFloats(flatten(f.positions), points);
    expectSameFloats(f.values, narrowed(v));
    EXPECT_TRUE(f.scalars.empty());
  }
}

TEST_F(VtkReaderTest, Version5CellsWithOffsetsConnectivityAndMetadata) {
  for (const bool binary : {false, true}) {
    SCOPED_TRACE(binary ? "binary" : "ascii");
    const auto points = sample<float>(12, 60);
    const auto v = sample<float>(12, 61);
    Vtk vtk(binary, "5.1");
    vtk.line("DATASET UNSTRUCTURED_GRID")
        .line("POINTS 4 float")
        .data(points)
        .line("METADATA")
        .line("INFORMATION 2")
        .line("NAME L2_NORM_RANGE LOCATION vtkDataArray")
        .line("DATA 2 0 1.7")
        .line("NAME L2_NORM_FINITE_RANGE LOCATION vtkDataArray")
        .line("DATA 2 0 1.7")
        .line("")
        .line("CELLS 3 5")
        .line("OFFSETS vtktypeint64")
        .data(std::vector<std::int64_t>{0, 2, 5})
        .line("CONNECTIVITY vtktypeint64")
        .data(std::vector<std::int64_t>{0, 1, 1, 2, 3})
        .line("CELL_TYPES 2")
        .data(std::vector<std::int32_t>{3, 5})
        .line("POINT_DATA 4")
        .line("VECTORS v float")
        .data(v)
        .line("METADATA")
        .line("INFORMATION 0")
        .line("");
    const FieldFrame f = readVtk(vtkSettings(write("v5.vtk", vtk.text())));
    expectSameFloats(flatten(f.positions), points);
    expectSameFloats(f.values, v);
  }
}

TEST_F(VtkReaderTest, StructuredAndRectilinearGridsGivePositions) {
  const auto points = sample<float>(3 * 6, 70);
  const auto v = sample<float>(3 * 6, 71);
  Vtk sg(true);
  sg.line("DATASET STRUCTURED_GRID")
      .line("DIMENSIONS 3 2 1")
      .line("POINTS 6 float")
      .data(points)
      .line("POINT_DATA 6")
      .line("VECTORS v float")
      .data(v);
  const FieldFrame f = readVtk(vtkSettings(write("sg.vtk", sg.text())));
  EXPECT_FALSE(f.grid);
  expectSameFloats(flatten(f.positions), points);
  expectSameFloats(f.values, v);

  Vtk rg(false);
  rg.line("DATASET RECTILINEAR_GRID")
      .line("DIMENSIONS 3 2 1")
      .line("X_COORDINATES 3 float")
      .line("0 1 10")
      .line("Y_COORDINATES 2 double")
      .line("-1 -2")
      .line("Z_COORDINATES 1 float")
      .line("5")
      .line("POINT_DATA 6")
      .line("VECTORS v float")
      .data(v);
  const FieldFrame r = readVtk(vtkSettings(write("rg.vtk", rg.text())));
  expectSameFloats(flatten(r.positions),
                   {0, -1, 5, 1, -1, 5, 10, -1, 5, 0, -2, 5, 1, -2, 5, 10, -2, 5});
  expectSameFloats(r.values, v);
}

TEST_F(VtkReaderTest, KeywordsAreCaseInsensitiveAndCrlfIsAccepted) {
  const std::string text =
      "# vtk DataFile Version 2.0\r\nt\r\nascii\r\ndataset structured_points\r\n"
      "dimensions 1 1 1\r\nspacing 1 1 1\r\npoint_data 1\r\nvectors v float\r\n1 2 3\r\n";
  expectSameFloats(readVtk(vtkSettings(write("crlf.vtk", text))).values, {1, 2, 3});
}

// ---------------------------------------------------------------------------- VTK: series

Vtk gridFile(bool binary, const std::vector<float>& v) {
  Vtk vtk(binary);
  vtk.line("DATASET STRUCTURED_POINTS")
      .line("DIMENSIONS 2 1 1")
      .line("POINT_DATA 2")
      .line("VECTORS v float")
      .data(v);
  return vtk;
}

TEST_F(VtkReaderTest, NumberedSeriesReadsOneFilePerTimestep) {
  std::vector<std::vector<float>> steps;
  for (int k = 0; k < 3; ++k) {
    steps.push_back(sample<float>(6, 100 + k));
    char name[32];
    std::snprintf(name, sizeof name, "vel_%03d.vtk", 10 + 5 * k);
    write(name, gridFile(k % 2 == 1, steps.back()).text());
  }
  VtkSettings s = vtkSettings(dir_ / "vel_%03d.vtk");
  s.file.first = 10;
  s.file.stride = 5;
  const auto reader = openVtkReader(s);
  ASSERT_EQ(reader->timestepCount(), 3u);
  for (std::size_t k = 0; k < 3; ++k) expectSameFloats(reader->read(k).values, steps[k]);

  // read(k) touches file k only: a later file broken after opening fails only its own read.
  write("vel_020.vtk", "garbage\n");
  expectSameFloats(reader->read(0).values, steps[0]);
  const std::string message = errorOf([&] { reader->read(2); });
  EXPECT_TRUE(contains(message, "vel_020.vtk:1: not a VTK legacy file"));
  EXPECT_TRUE(contains(errorOf([&] { reader->read(3); }), "timestep 3 does not exist"));
}

TEST_F(VtkReaderTest, CorruptCountInALaterFileIsATruncationNotAnAllocation) {
  for (const bool binary : {false, true}) {
    SCOPED_TRACE(binary ? "binary" : "ascii");
    Vtk good(binary);
    good.line("DATASET POLYDATA")
        .line("POINTS 2 float")
        .data(sample<float>(6, 1))
        .line("POINT_DATA 2")
        .line("VECTORS v float")
        .data(sample<float>(6, 2));
    Vtk bad(binary);
    bad.line("DATASET POLYDATA").line("POINTS 2000000000 float").data(sample<float>(6, 1));
    write("p_0.vtk", good.text());
    write("p_1.vtk", bad.text());
    const auto reader = openVtkReader(vtkSettings(dir_ / "p_%d.vtk"));
    ASSERT_EQ(reader->timestepCount(), 2u);
    const std::string m = errorOf([&] { reader->read(1); });
    EXPECT_TRUE(contains(m, "p_1.vtk:"));
    EXPECT_TRUE(contains(m, "POINTS"));
    EXPECT_TRUE(contains(m, "the file ends"));
  }
}

TEST_F(VtkReaderTest, SeriesWithAHoleIsRejectedAtOpen) {
  write("s_0.vtk", gridFile(false, {1, 2, 3, 4, 5, 6}).text());
  write("s_2.vtk", gridFile(false, {1, 2, 3, 4, 5, 6}).text());
  const std::string message = errorOf([&] { openVtkReader(vtkSettings(dir_ / "s_%d.vtk")); });
  EXPECT_TRUE(contains(message, "s_%d.vtk"));
  EXPECT_TRUE(contains(message, "timestep 1"));
  EXPECT_TRUE(contains(message, "missing"));
}

// ---------------------------------------------------------------------------- VTK: errors

class VtkErrors : public TempDirTest {
 protected:
  // The message of opening `text` as a file named bad.vtk.
  std::string openError(const std::string& text, const std::string& vectors = "",
                        int components = 3) {
    const auto path = write("bad.vtk", text);
    return errorOf([&] { openVtkReader(vtkSettings(path, vectors, components)); });
  }
  static Vtk points(bool binary) {
    Vtk vtk(binary);
    vtk.line("DATASET STRUCTURED_POINTS").line("DIMENSIONS 3 2 2").line("POINT_DATA 12");
    return vtk;
  }
};

TEST_F(VtkErrors, TruncatedAsciiValues) {
  Vtk vtk = points(false);
  vtk.line("VECTORS v float");
  const auto v = sample<float>(35, 1);  // 12 points need 36
  vtk.data(v);
  const std::size_t lastLine = vtk.nextLine() - 1;
  const std::string m = openError(vtk.text());
  EXPECT_TRUE(contains(m, "bad.vtk:" + std::to_string(lastLine) + ": VECTORS 'v' (line 7)"));
  EXPECT_TRUE(contains(m, "the file ends after 35 of 36 values (POINT_DATA 12 x 3 components)"));
}

TEST_F(VtkErrors, ShortAsciiSectionRunsIntoTheNextKeyword) {
  Vtk vtk = points(false);
  vtk.line("SCALARS p float").line("LOOKUP_TABLE default").data(sample<float>(11, 1));
  const std::size_t next = vtk.nextLine();
  vtk.line("VECTORS v float").data(sample<float>(36, 2));
  const std::string m = openError(vtk.text());
  EXPECT_TRUE(contains(m, "bad.vtk:" + std::to_string(next) +
                              ": 'VECTORS' is not a number: SCALARS 'p' (line 7) needs 12 values "
                              "(POINT_DATA 12 x 1 component), this is value 12"));
}

TEST_F(VtkErrors, TruncatedBinaryValues) {
  Vtk vtk = points(true);
  vtk.line("VECTORS v double").data(sample<double>(30, 1));
  const std::string m = openError(vtk.text());
  EXPECT_TRUE(contains(m,
                       "bad.vtk:7: VECTORS 'v': the file ends 241 bytes into its 288 bytes "
                       "of double data (POINT_DATA 12 x 3 components)"));
}

TEST_F(VtkErrors, TruncatedBinaryCells) {
  Vtk vtk(true);
  vtk.line("DATASET UNSTRUCTURED_GRID")
      .line("POINTS 2 float")
      .data(sample<float>(6, 1))
      .line("CELLS 1 3");
  const std::size_t cellsLine = vtk.nextLine() - 1;
  std::string text = vtk.text() + bigEndian<std::int32_t>(2) + bigEndian<std::int32_t>(0);
  const std::string m = openError(text);
  EXPECT_TRUE(contains(m, "bad.vtk:" + std::to_string(cellsLine) +
                              ": CELLS: the file ends 8 bytes into its 12 bytes of int data"));
}

TEST_F(VtkErrors, PointDataDisagreesWithDimensions) {
  Vtk vtk(false);
  vtk.line("DATASET STRUCTURED_POINTS").line("DIMENSIONS 3 2 2").line("POINT_DATA 10");
  const std::string m = openError(vtk.text());
  EXPECT_TRUE(
      contains(m, "bad.vtk:6: POINT_DATA 10, but DIMENSIONS 3 2 2 (line 5) make 12 points"));
}

TEST_F(VtkErrors, PointDataDisagreesWithPoints) {
  Vtk vtk(true);
  vtk.line("DATASET POLYDATA")
      .line("POINTS 3 float")
      .data(sample<float>(9, 1))
      .line("POINT_DATA 4");
  const std::string m = openError(vtk.text());
  EXPECT_TRUE(contains(m, ": POINT_DATA 4, but POINTS 3 (line 5)"));
  EXPECT_TRUE(contains(m, "bad.vtk:"));
}

TEST_F(VtkErrors, StructuredGridPointsDisagreeWithDimensions) {
  Vtk vtk(false);
  vtk.line("DATASET STRUCTURED_GRID")
      .line("DIMENSIONS 2 2 1")
      .line("POINTS 3 float")
      .data(sample<float>(9, 1))
      .line("POINT_DATA 3");
  EXPECT_TRUE(contains(openError(vtk.text()),
                       "bad.vtk:6: POINTS 3, but DIMENSIONS 2 2 1 (line 5) make 4 points"));
}

TEST_F(VtkErrors, UnknownDatasetType) {
  Vtk vtk(false);
  vtk.line("DATASET GRAPH");
  EXPECT_TRUE(contains(openError(vtk.text()),
                       "bad.vtk:4: unknown dataset type 'GRAPH'; allowed: STRUCTURED_POINTS, "
                       "STRUCTURED_GRID, RECTILINEAR_GRID, POLYDATA, UNSTRUCTURED_GRID"));
}

TEST_F(VtkErrors, MissingNamedArrayListsTheArraysPresent) {
  Vtk vtk = points(false);
  vtk.line("VECTORS velocity float")
      .data(sample<float>(36, 1))
      .line("SCALARS p double")
      .line("LOOKUP_TABLE default")
      .data(sample<double>(12, 2));
  const std::string m = openError(vtk.text(), "vel");
  EXPECT_TRUE(contains(m,
                       "bad.vtk: no point array named 'vel'; point arrays present: "
                       "VECTORS 'velocity' (3 components, line 7), SCALARS 'p' (1 component"));
}

TEST_F(VtkErrors, NamedArrayWithTheWrongComponentCount) {
  Vtk vtk = points(false);
  vtk.line("SCALARS p float").line("LOOKUP_TABLE default").data(sample<float>(12, 2));
  EXPECT_TRUE(contains(openError(vtk.text(), "p"),
                       "bad.vtk:7: SCALARS 'p' has 1 component; components = 3 needs an array "
                       "of 3"));
}

TEST_F(VtkErrors, NoVectorsAndNoScalars) {
  Vtk vtk = points(false);
  vtk.line("SCALARS p float").line("LOOKUP_TABLE default").data(sample<float>(12, 2));
  EXPECT_TRUE(contains(openError(vtk.text()),
                       "bad.vtk: no VECTORS array in the point data; point arrays present: "
                       "SCALARS 'p'"));
  Vtk v = points(false);
  v.line("VECTORS v float").data(sample<float>(36, 2));
  EXPECT_TRUE(contains(openError(v.text(), "", 1), "no one-component SCALARS array"));
}

TEST_F(VtkErrors, UnsupportedType) {
  Vtk vtk = points(false);
  vtk.line("VECTORS v float32").data(sample<float>(36, 1));
  const std::string m = openError(vtk.text());
  EXPECT_TRUE(contains(m,
                       "bad.vtk:7: VECTORS 'v': unsupported data type 'float32'; allowed: "
                       "bit, unsigned_char"));
  EXPECT_TRUE(contains(m, "float, double"));
}

TEST_F(VtkErrors, StringArraysAreNotSupported) {
  Vtk vtk(false);
  vtk.line("DATASET STRUCTURED_POINTS")
      .line("DIMENSIONS 1 1 1")
      .line("FIELD FieldData 1")
      .line("names 1 1 string")
      .line("hello");
  EXPECT_TRUE(contains(openError(vtk.text()),
                       "bad.vtk:7: FIELD array 'names': string arrays are not supported"));
}

TEST_F(VtkErrors, DimensionsProductOverflows) {
  Vtk vtk(false);
  vtk.line("DATASET STRUCTURED_POINTS").line("DIMENSIONS 100000 100000 100000");
  EXPECT_TRUE(contains(openError(vtk.text()),
                       "bad.vtk:5: DIMENSIONS 100000 100000 100000 make more than 2147483648 "
                       "points"));
  Vtk wrap(false);
  // Each factor is allowed, and their product wraps past 2^64: the check must not be fooled.
  wrap.line("DATASET STRUCTURED_POINTS").line("DIMENSIONS 2147483647 2147483647 5");
  EXPECT_TRUE(contains(openError(wrap.text()), "make more than 2147483648 points"));
}

TEST_F(VtkErrors, DimensionsMustBePositive) {
  Vtk vtk(false);
  vtk.line("DATASET STRUCTURED_POINTS").line("DIMENSIONS 4 0 2");
  EXPECT_TRUE(contains(openError(vtk.text()),
                       "bad.vtk:5: DIMENSIONS: 0; allowed: 1 to 2147483647 on every axis"));
}

TEST_F(VtkErrors, SpacingMustBePositive) {
  Vtk vtk(false);
  vtk.line("DATASET STRUCTURED_POINTS").line("DIMENSIONS 1 1 1").line("SPACING 1 -0.5 1");
  EXPECT_TRUE(contains(openError(vtk.text()), "bad.vtk:6: SPACING: -0.5; allowed: > 0"));
}

TEST_F(VtkErrors, NonNumericTokenFailsTheReadWithItsLine) {
  Vtk vtk = points(false);
  vtk.line("VECTORS v float");
  const auto v = sample<float>(36, 1);
  std::string text = vtk.text();
  for (int i = 0; i < 36; ++i) text += (i == 20 ? std::string("1.5x") : asText(v[i])) + "\n";
  const auto path = write("bad.vtk", text);
  // Skipping only checks that a number starts where one should; the read parses it.
  const auto reader = openVtkReader(vtkSettings(path));
  EXPECT_TRUE(contains(errorOf([&] { reader->read(0); }),
                       "bad.vtk:" + std::to_string(8 + 20) +
                           ": '1.5x' is not a number: VECTORS 'v' (line 7) needs 36 values"));
  // A word where a number belongs is caught at open.
  std::string word = vtk.text() + "1 2 abc\n";
  EXPECT_TRUE(contains(openError(word), "bad.vtk:8: 'abc' is not a number"));
}

TEST_F(VtkErrors, NotAVtkFile) {
  EXPECT_TRUE(contains(openError("hello world\n"),
                       "bad.vtk:1: not a VTK legacy file: the first line is 'hello world'; "
                       "expected '# vtk DataFile Version x.y'"));
  EXPECT_TRUE(contains(openError(""), "bad.vtk:1: not a VTK legacy file"));
}

TEST_F(VtkErrors, UnknownFileType) {
  EXPECT_TRUE(contains(openError("# vtk DataFile Version 3.0\nt\nXML\nDATASET POLYDATA\n"),
                       "bad.vtk:3: file type 'XML'; allowed: ASCII, BINARY"));
}

TEST_F(VtkErrors, HeaderOnly) {
  EXPECT_TRUE(contains(openError("# vtk DataFile Version 3.0\nt\nASCII\n"),
                       "bad.vtk: the file ends after its header; expected DATASET"));
}

TEST_F(VtkErrors, NoPointData) {
  Vtk vtk(false);
  vtk.line("DATASET STRUCTURED_POINTS").line("DIMENSIONS 1 1 1");
  EXPECT_TRUE(contains(openError(vtk.text()), "bad.vtk: no POINT_DATA"));
}

TEST_F(VtkErrors, UnexpectedKeywordListsTheAllowedOnes) {
  Vtk vtk(false);
  vtk.line("DATASET POLYDATA").line("DIMENSIONS 1 1 1");
  EXPECT_TRUE(contains(openError(vtk.text()),
                       "bad.vtk:5: unexpected 'DIMENSIONS' in DATASET POLYDATA; allowed: POINTS, "
                       "VERTICES, LINES, POLYGONS, TRIANGLE_STRIPS, FIELD"));
  Vtk attr = points(false);
  attr.line("VECTORS v float").data(sample<float>(37, 1));  // one value too many
  const std::string m = openError(attr.text());
  EXPECT_TRUE(contains(m, "in POINT_DATA; allowed: SCALARS"));
  EXPECT_TRUE(contains(m, "more values than its count says"));
}

TEST_F(VtkErrors, GarbageAfterKeywordParameters) {
  Vtk vtk(true);
  vtk.line("DATASET STRUCTURED_POINTS").line("DIMENSIONS 1 1 1 7");
  EXPECT_TRUE(contains(openError(vtk.text()),
                       "bad.vtk:5: unexpected '7' after the parameters of DIMENSIONS"));
}

TEST_F(VtkErrors, BadComponentsSettingAndMissingFile) {
  Vtk vtk = points(false);
  vtk.line("VECTORS v float").data(sample<float>(36, 1));
  EXPECT_TRUE(contains(openError(vtk.text(), "", 2), "components = 2; allowed: 1"));
  EXPECT_TRUE(contains(errorOf([&] { openVtkReader(vtkSettings(dir_ / "none.vtk")); }),
                       "none.vtk: no such file"));
}

// ---------------------------------------------------------------------------- tables

TableSettings tableSettings(const fs::path& file, std::vector<std::string> columns = {},
                            int components = 3) {
  TableSettings s;
  s.file.pattern = file;
  s.columns = std::move(columns);
  s.components = components;
  return s;
}

FieldFrame readTable(const TableSettings& s, std::size_t k = 0) {
  return openTableReader(s)->read(k);
}

// n rows of the named columns, with the value of column c in row r being value(r, c).
struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;

  Table(std::vector<std::string> columns, std::size_t n, std::uint64_t seed)
      : names(std::move(columns)) {
    for (std::size_t r = 0; r < n; ++r) rows.push_back(sampleValues(names.size(), seed * 1000 + r));
  }
  std::size_t column(const std::string& name) const {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  }
  // The column narrowed to float, as the reader must deliver it.
  std::vector<float> values(const std::string& name) const {
    std::vector<float> out;
    for (const auto& row : rows) out.push_back(static_cast<float>(row[column(name)]));
    return out;
  }
  std::vector<float> interleaved(const std::vector<std::string>& cols) const {
    std::vector<float> out;
    for (const auto& row : rows)
      for (const auto& c : cols) out.push_back(static_cast<float>(row[column(c)]));
    return out;
  }
  std::string text(const std::string& sep, bool header) const {
    std::string out;
    if (header) {
      for (std::size_t c = 0; c < names.size(); ++c) out += (c ? sep : "") + names[c];
      out += "\n";
    }
    for (const auto& row : rows) {
      for (std::size_t c = 0; c < row.size(); ++c) out += (c ? sep : "") + asText(row[c]);
      out += "\n";
    }
    return out;
  }
};

class TableReaderTest : public TempDirTest {};

TEST_F(TableReaderTest, CsvWithHeaderAndExtraColumns) {
  const Table t({"id", "vz", "x", "mass", "y", "vx", "z", "vy"}, 50, 1);
  const auto path = write("galaxy.csv", t.text(", ", true));
  const auto reader = openTableReader(tableSettings(path));
  EXPECT_EQ(reader->timestepCount(), 1u);
  const FieldFrame f = reader->read(0);
  EXPECT_FALSE(f.grid);
  EXPECT_EQ(f.components, 3);
  EXPECT_EQ(f.pointCount(), 50u);
  expectSameFloats(flatten(f.positions), t.interleaved({"x", "y", "z"}));
  expectSameFloats(f.values, t.interleaved({"vx", "vy", "vz"}));
  ASSERT_EQ(scalarNames(f), (std::vector<std::string>{"id", "mass"}));
  expectSameFloats(f.scalars[0].values, t.values("id"));
  expectSameFloats(f.scalars[1].values, t.values("mass"));
}

TEST_F(TableReaderTest, FloatValuesReadBackExactly) {
  // Floats printed with float's max_digits10, read through double: still the same float.
  const auto v = sample<float>(600, 3);
  std::string text = "x y z vx vy vz\n";
  for (std::size_t i = 0; i < v.size(); ++i) text += asText(v[i]) + (i % 6 == 5 ? "\n" : " ");
  const FieldFrame f = readTable(tableSettings(write("f.txt", text)));
  std::vector<float> got;
  for (std::size_t r = 0; r < f.positions.size(); ++r) {
    got.insert(got.end(), {f.positions[r].x, f.positions[r].y, f.positions[r].z});
    got.insert(got.end(), f.values.begin() + 3 * r, f.values.begin() + 3 * r + 3);
  }
  expectSameFloats(got, v);
}

TEST_F(TableReaderTest, WhitespaceWithTabsCommentsBlankLinesAndCrlf) {
  const std::string text =
      "\xEF\xBB\xBF# stars of run 7\r\n"
      "   # indented comment\r\n"
      "\r\n"
      "x\ty  z   vx vy\t\tvz  lum \r\n"
      "1 2 3 4 5 6 7\r\n"
      "\r\n"
      "# halfway\r\n"
      "\t-1   -2\t-3 -4 -5 -6 -7.5e3   \r\n"
      "8 9 10 11 12 13 14";  // no final line end
  const FieldFrame f = readTable(tableSettings(write("t.txt", text)));
  expectSameFloats(flatten(f.positions), {1, 2, 3, -1, -2, -3, 8, 9, 10});
  expectSameFloats(f.values, {4, 5, 6, -4, -5, -6, 11, 12, 13});
  ASSERT_EQ(scalarNames(f), std::vector<std::string>{"lum"});
  expectSameFloats(f.scalars[0].values, {7, -7500, 14});
}

TEST_F(TableReaderTest, NoHeaderLineWithColumns) {
  const Table t({"x", "y", "z", "u", "v", "w", "mass"}, 20, 4);
  TableSettings s = tableSettings(write("n.txt", t.text(" ", false)), t.names);
  s.vx = "u";
  s.vy = "v";
  s.vz = "w";
  const FieldFrame f = readTable(s);
  EXPECT_EQ(f.pointCount(), 20u);
  expectSameFloats(flatten(f.positions), t.interleaved({"x", "y", "z"}));
  expectSameFloats(f.values, t.interleaved({"u", "v", "w"}));
  ASSERT_EQ(scalarNames(f), std::vector<std::string>{"mass"});
  expectSameFloats(f.scalars[0].values, t.values("mass"));
}

TEST_F(TableReaderTest, ColumnsWithAMatchingHeaderLine) {
  const Table t({"x", "y", "z", "vx", "vy", "vz"}, 5, 5);
  const FieldFrame f = readTable(tableSettings(write("h.csv", t.text(",", true)), t.names));
  EXPECT_EQ(f.pointCount(), 5u);  // the header is not a row
  expectSameFloats(f.values, t.interleaved({"vx", "vy", "vz"}));
}

TEST_F(TableReaderTest, QuotedHeaderNames) {
  const FieldFrame f = readTable(
      tableSettings(write("q.csv", "\"x\",\"y\",\"z\",\"vx\",\"vy\",\"vz\"\n1,2,3,4,5,6\n")));
  expectSameFloats(f.values, {4, 5, 6});
}

TEST_F(TableReaderTest, ComponentsOneUsesVxAsTheScalar) {
  const Table t({"x", "y", "z", "density", "vy", "t"}, 10, 6);
  TableSettings s = tableSettings(write("s.csv", t.text(",", true)), {}, 1);
  s.vx = "density";
  const FieldFrame f = readTable(s);
  EXPECT_EQ(f.components, 1);
  expectSameFloats(f.values, t.values("density"));
  // vy and vz play no part with one component: vy is an ordinary column, vz need not exist.
  ASSERT_EQ(scalarNames(f), (std::vector<std::string>{"vy", "t"}));
  expectSameFloats(f.scalars[0].values, t.values("vy"));
}

TEST_F(TableReaderTest, CustomPositionAndVectorColumns) {
  TableSettings s = tableSettings(write("c.txt", "px py pz a b c\n1 2 3 4 5 6\n"));
  s.x = "pz";
  s.y = "px";
  s.z = "py";
  s.vx = "c";
  s.vy = "a";
  s.vz = "b";
  const FieldFrame f = readTable(s);
  expectSameFloats(flatten(f.positions), {3, 1, 2});
  expectSameFloats(f.values, {6, 4, 5});
  EXPECT_TRUE(f.scalars.empty());
}

TEST_F(TableReaderTest, NanInfSignsAndOutOfRangeNumbers) {
  const FieldFrame f = readTable(tableSettings(write("n.csv",
                                                     "x,y,z,vx,vy,vz\n"
                                                     "nan,-inf,Inf,+2.5,1e40,1e-50\n"
                                                     "NaN,infinity,-1e400,1e400,.5,-0\n")));
  const auto& v = f.values;
  ASSERT_EQ(v.size(), 6u);
  EXPECT_TRUE(std::isnan(f.positions[0].x));
  EXPECT_EQ(f.positions[0].y, -std::numeric_limits<float>::infinity());
  EXPECT_EQ(f.positions[0].z, std::numeric_limits<float>::infinity());
  EXPECT_EQ(v[0], 2.5f);
  EXPECT_EQ(v[1], std::numeric_limits<float>::infinity());  // beyond float: narrowed to inf
  EXPECT_EQ(v[2], 0.0f);
  EXPECT_TRUE(std::isnan(f.positions[1].x));
  EXPECT_EQ(f.positions[1].y, std::numeric_limits<float>::infinity());
  EXPECT_EQ(f.positions[1].z, -std::numeric_limits<float>::infinity());
  EXPECT_EQ(v[3], std::numeric_limits<float>::infinity());
  EXPECT_EQ(v[4], 0.5f);
  EXPECT_EQ(bits(v[5]), bits(-0.0f));
}

TEST_F(TableReaderTest, NumberedSeriesReadsOneFilePerTimestep) {
  std::vector<Table> steps;
  for (int k = 0; k < 3; ++k) {
    steps.emplace_back(std::vector<std::string>{"x", "y", "z", "vx", "vy", "vz"}, 4 + k, 10 + k);
    write("stars_" + std::to_string(k + 1) + ".csv", steps.back().text(",", true));
  }
  TableSettings s = tableSettings(dir_ / "stars_%d.csv");
  s.file.first = 1;
  const auto reader = openTableReader(s);
  ASSERT_EQ(reader->timestepCount(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const FieldFrame f = reader->read(k);
    EXPECT_EQ(f.pointCount(), 4 + k);
    expectSameFloats(f.values, steps[k].interleaved({"vx", "vy", "vz"}));
  }
  write("stars_3.csv", "x,y,z,vx,vy,vz\n1,2,3,4,5\n");
  expectSameFloats(reader->read(0).values, steps[0].interleaved({"vx", "vy", "vz"}));
  EXPECT_TRUE(
      contains(errorOf([&] { reader->read(2); }), "stars_3.csv:2: row has 5 fields, header has 6"));
}

TEST_F(TableReaderTest, LargeTable) {
  // Enough rows to cross the 64 KiB head that opening reads, in both delimiters.
  const std::size_t n = 200000;
  std::string csv = "x,y,z,vx,vy,vz,id\n";
  std::string txt = "x y z vx vy vz id\n";
  for (std::size_t r = 0; r < n; ++r) {
    const std::string row[] = {
        std::to_string(r),    "0.5", "-1", std::to_string(r % 997) + ".25", "1e-3", "2",
        std::to_string(n - r)};
    for (int c = 0; c < 7; ++c) {
      csv += row[c] + (c == 6 ? "\n" : ",");
      txt += row[c] + (c == 6 ? "\n" : "  ");
    }
  }
  for (const auto& [name, text] : {std::pair{"big.csv", csv}, std::pair{"big.txt", txt}}) {
    SCOPED_TRACE(name);
    const FieldFrame f = readTable(tableSettings(write(name, text)));
    ASSERT_EQ(f.pointCount(), n);
    ASSERT_EQ(f.values.size(), 3 * n);
    EXPECT_EQ(f.positions[n - 1].x, static_cast<float>(n - 1));
    EXPECT_EQ(f.values[3 * 12345], static_cast<float>(12345 % 997) + 0.25f);
    EXPECT_EQ(f.values[3 * 12345 + 1], 1e-3f);
    EXPECT_EQ(f.scalars.at(0).values[n - 1], 1.0f);
  }
}

// ---------------------------------------------------------------------------- table errors

class TableErrors : public TempDirTest {
 protected:
  std::string openError(const std::string& text, std::vector<std::string> columns = {},
                        const std::string& name = "bad.csv") {
    const auto path = write(name, text);
    return errorOf([&] { openTableReader(tableSettings(path, std::move(columns))); });
  }
  std::string readError(const std::string& text, const std::string& name = "bad.csv") {
    const auto path = write(name, text);
    const auto reader = openTableReader(tableSettings(path));
    return errorOf([&] { reader->read(0); });
  }
};

TEST_F(TableErrors, RowWithTooFewOrTooManyFields) {
  const std::string header = "x,y,z,vx,vy,vz,mass\n";
  EXPECT_TRUE(contains(readError(header + "1,2,3,4,5,6,7\n# c\n1,2,3,4,5\n"),
                       "bad.csv:4: row has 5 fields, header has 7"));
  EXPECT_TRUE(contains(readError(header + "1,2,3,4,5,6,7\n1,2,3,4,5,6,7,8\n"),
                       "bad.csv:3: row has 8 fields, header has 7"));
  // The first row is checked when the reader is opened.
  EXPECT_TRUE(contains(openError(header + "1 2 3\n"), "bad.csv:2: row has 1 fields, header has 7"));
  EXPECT_TRUE(contains(errorOf([&] {
                         openTableReader(tableSettings(write("w.txt", "1 2 3 4 5 6 7\n1 2 3\n"),
                                                       {"x", "y", "z", "vx", "vy", "vz", "m"}))
                             ->read(0);
                       }),
                       "w.txt:2: row has 3 fields, columns names 7"));
}

TEST_F(TableErrors, NonNumericFieldGivesLineAndColumn) {
  const std::string m = readError("x y z vx vy vz\n1 2 3 4 5 6\n1 2  3 abc 5 6\n", "bad.txt");
  EXPECT_TRUE(contains(m,
                       "bad.txt:3:8: 'abc' is not a number (column 'vx', field 4); allowed: "
                       "a decimal number, nan or inf"));
  EXPECT_TRUE(contains(openError("x,y,z,vx,vy,vz\n1,2,3,4,5e,6\n"),
                       "bad.csv:2:9: '5e' is not a number (column 'vy', field 5)"));
}

TEST_F(TableErrors, EmptyField) {
  EXPECT_TRUE(contains(openError("x,y,z,vx,vy,vz\n1,2,,4,5,6\n"),
                       "bad.csv:2:5: empty field (column 'z', field 3); expected a number"));
}

TEST_F(TableErrors, FirstLineMustBeAHeaderWithoutColumns) {
  EXPECT_TRUE(contains(openError("# data\n1,2,3,4,5,6\n"),
                       "bad.csv:2: the first line is numbers, not a header naming the columns"));
}

TEST_F(TableErrors, CommentedHeaderIsNamedInTheMessage) {
  const std::string m = openError("# galaxy run 3\n# x y z vx vy vz\n1 2 3 4 5 6\n", {}, "c.txt");
  EXPECT_TRUE(contains(m, "c.txt:3: the first line is numbers, not a header"));
  EXPECT_TRUE(contains(m,
                       "(line 2, '# x y z vx vy vz', looks like a header, but a line starting "
                       "with '#' is a comment: drop the '#')"));
  EXPECT_FALSE(contains(openError("# x y\n1 2 3 4 5 6\n"), "looks like a header"));
}

TEST_F(TableErrors, HeaderDisagreesWithColumns) {
  EXPECT_TRUE(contains(openError("x,y,z,u,v,w\n1,2,3,4,5,6\n", {"x", "y", "z", "vx", "vy", "vz"}),
                       "bad.csv:1: this line is not all numbers, so it is read as a header, and "
                       "it names 6 columns (x, y, z, u, v, w), but columns = [x, y, z, vx, vy, "
                       "vz]"));
}

TEST_F(TableErrors, MappedColumnMissing) {
  EXPECT_TRUE(contains(openError("x y z vx vy\n1 2 3 4 5\n"),
                       "bad.csv:1: no column 'vz' (the vz setting); the columns are: x, y, z, "
                       "vx, vy"));
  EXPECT_TRUE(contains(openError("1 2 3 4 5 6\n", {"x", "y", "z", "a", "b", "c"}),
                       "bad.csv: no column 'vx' (the vx setting); the columns are: x, y, z, a, "
                       "b, c"));
}

TEST_F(TableErrors, ColumnNamedTwiceOrByTwoSettings) {
  EXPECT_TRUE(contains(openError("x,y,z,vx,vy,vz,x\n1,2,3,4,5,6,7\n"),
                       "bad.csv:1: column 'x' appears twice (columns 1 and 7)"));
  TableSettings s = tableSettings(write("two.csv", "a,b,c,vx,vy,vz\n1,2,3,4,5,6\n"));
  s.x = "a";
  s.y = "a";
  s.z = "c";
  EXPECT_TRUE(
      contains(errorOf([&] { openTableReader(s); }), "two.csv: x and y both name column 'a'"));
}

TEST_F(TableErrors, NoDataRows) {
  EXPECT_TRUE(contains(openError("x,y,z,vx,vy,vz\n# nothing yet\n\n"),
                       "bad.csv: no data rows after the header (line 1)"));
  EXPECT_TRUE(contains(openError(""),
                       "bad.csv: no data: the file holds only blank lines and "
                       "comments"));
  EXPECT_TRUE(contains(openError("# a\n\n   \n"), "bad.csv: no data"));
}

TEST_F(TableErrors, BadComponentsSettingAndMissingFile) {
  TableSettings s = tableSettings(write("ok.csv", "x,y,z,vx,vy,vz\n1,2,3,4,5,6\n"), {}, 2);
  EXPECT_TRUE(contains(errorOf([&] { openTableReader(s); }), "components = 2; allowed: 1"));
  EXPECT_TRUE(contains(errorOf([&] { openTableReader(tableSettings(dir_ / "gone.csv")); }),
                       "gone.csv: no such file"));
}

}  // namespace
