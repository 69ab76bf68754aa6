// The binary readers (scene/raw_reader.h, scene/npy_reader.h): fixtures written here in every
// layout either reader accepts, read back and compared bit for bit with what was written, and
// every kind of bad file with the message it must give.
//
// The writers below are deliberately naive (bytes assembled by shifts, Fortran order by div/mod
// over the multi-index) so they share no code or method with the readers they check. Samples
// are seeded random bit patterns for float32 (so NaNs with payloads, infinities, subnormals and
// negative zero all occur) and, for float64, values from far below to far above float's range,
// so narrowing to 0, subnormals and infinity is exercised too.
#include <gtest/gtest.h>

#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "scene/field_reader.h"
#include "scene/file_series.h"
#include "scene/npy_reader.h"
#include "scene/raw_reader.h"
#include "scene/scene.h"

namespace gt::scene {
namespace {

namespace fs = std::filesystem;

// ------------------------------------------------------------------------------ helpers

constexpr std::uint64_t kSeed = 20240611;

::testing::AssertionResult contains(const std::string& haystack, const std::string& needle) {
  if (haystack.find(needle) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "\"" << haystack << "\" does not contain \"" << needle << "\"";
}

// The DataError message of f(), or "" when it does not throw one.
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

std::uint32_t bitsOf(float f) {
  return std::bit_cast<std::uint32_t>(f);
}

// Samples as they sit in the file: the bit pattern of a float32 or float64.
struct Samples {
  SampleType type;
  std::vector<std::uint64_t> bits;
};

Samples randomSamples(SampleType type, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Samples s{type, {}};
  s.bits.reserve(n);
  if (type == SampleType::Float32) {
    for (std::size_t i = 0; i < n; ++i) s.bits.push_back(rng() & 0xffffffffu);
    return s;
  }
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-60, 60);  // float's range is about 1e-45..3e38
  std::uniform_int_distribution<int> kind(0, 99);
  const double specials[] = {std::numeric_limits<double>::quiet_NaN(),
                             -std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(),
                             -0.0,
                             0.0,
                             1e300,
                             -1e-300};
  for (std::size_t i = 0; i < n; ++i) {
    const int k = kind(rng);
    double d = 0.0;
    if (k < 5) {
      d = specials[rng() % std::size(specials)];
    } else if (k < 10) {
      s.bits.push_back(rng());  // any pattern, signalling NaNs included
      continue;
    } else {
      d = mantissa(rng) * std::pow(10.0, exponent(rng));
    }
    s.bits.push_back(std::bit_cast<std::uint64_t>(d));
  }
  return s;
}

// What a reader must deliver for a stored sample: float32 as is, float64 narrowed.
float expectedFloat(SampleType type, std::uint64_t bits) {
  if (type == SampleType::Float32) return std::bit_cast<float>(static_cast<std::uint32_t>(bits));
  return static_cast<float>(std::bit_cast<double>(bits));
}

void putSample(std::string& out, SampleType type, ByteOrder order, std::uint64_t bits) {
  const int n = type == SampleType::Float32 ? 4 : 8;
  for (int b = 0; b < n; ++b) {
    const int shift = 8 * (order == ByteOrder::Little ? b : n - 1 - b);
    out.push_back(static_cast<char>((bits >> shift) & 0xffu));
  }
}

::testing::AssertionResult sameBits(const std::vector<float>& got, const std::vector<float>& want) {
  if (got.size() != want.size())
    return ::testing::AssertionFailure() << "size " << got.size() << ", expected " << want.size();
  std::size_t bad = 0, firstBad = 0;
  for (std::size_t i = 0; i < got.size(); ++i)
    if (bitsOf(got[i]) != bitsOf(want[i]) && bad++ == 0) firstBad = i;
  if (bad == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << bad << " of " << got.size() << " values differ; first at " << firstBad << ": got 0x"
         << std::hex << bitsOf(got[firstBad]) << ", expected 0x" << bitsOf(want[firstBad]);
}

void writeFile(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(out.good()) << path;
}

std::string junk(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::string s;
  for (std::size_t i = 0; i < n; ++i) s.push_back(static_cast<char>(rng() & 0xffu));
  return s;
}

// A fresh directory per test, removed afterwards.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    for (char& c : name)
      if (c == '/') c = '_';
    dir_ = fs::temp_directory_path() /
           ("gt-readers-binary-" + std::to_string(::getpid()) + "-" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path dir_;
};

FileSeriesSettings fileSettings(const fs::path& pattern, std::int64_t first = 0,
                                std::int64_t stride = 1,
                                std::optional<std::int64_t> count = std::nullopt) {
  FileSeriesSettings f;
  f.pattern = pattern;
  f.first = first;
  f.stride = stride;
  f.count = count;
  return f;
}

// ------------------------------------------------------------------------------ raw

// The raw layout of one fixture: the scene-file keys it exercises.
// Scalar: one component; Interleaved: x y z x y z ... in one file; PerComponent: one file each.
enum class RawLayout { Scalar, Interleaved, PerComponent };
using RawParam =
    std::tuple<SampleType, ByteOrder, RawLayout, bool /*series*/, std::uint64_t /*header_bytes*/>;

class RawLayoutTest : public TempDirTest, public ::testing::WithParamInterface<RawParam> {};

// Writes `steps` timesteps of `data` (data[t][p * components + c]) as the parameters say and
// returns the settings that read them back.
RawSettings writeRaw(const fs::path& dir, const RawParam& param, const glm::ivec3& dims,
                     const std::vector<Samples>& data) {
  const auto [type, order, layout, series, header] = param;
  const int components = layout == RawLayout::Scalar ? 1 : 3;
  const bool perComponent = layout == RawLayout::PerComponent;
  const std::size_t points = static_cast<std::size_t>(dims.x) * dims.y * dims.z;
  const std::size_t fileCount = perComponent ? components : 1;
  constexpr std::int64_t kFirst = 5, kStride = 2;  // file numbers 5, 7, 9, ...
  RawSettings s;
  s.components = components;
  s.type = type;
  s.byteOrder = order;
  s.dims = dims;
  s.spacing = {0.5, 2.0, 3.25};
  s.origin = {-10.0, 4.0, 1e6};
  s.headerBytes = header;
  for (std::size_t f = 0; f < fileCount; ++f) {
    const std::string stem = "v" + std::to_string(f);
    const fs::path pattern = dir / (series ? stem + "_%03d.bin" : stem + ".bin");
    s.files.push_back(fileSettings(pattern, series ? kFirst : 0, series ? kStride : 1));
    std::string bytes = junk(header, kSeed + f);
    for (std::size_t t = 0; t < data.size(); ++t) {
      for (std::size_t p = 0; p < points; ++p)
        for (int c = 0; c < components; ++c)
          if (!perComponent || static_cast<std::size_t>(c) == f)
            putSample(bytes, type, order, data[t].bits[p * components + c]);
      if (series) {
        char name[64];
        std::snprintf(name, sizeof name, "_%03d.bin", static_cast<int>(kFirst + kStride * t));
        writeFile(dir / (stem + name), bytes);
        bytes = junk(header, kSeed + f + t + 1);
      }
    }
    if (!series) writeFile(pattern, bytes);
  }
  return s;
}

std::vector<float> expectedValues(const Samples& s) {
  std::vector<float> v;
  for (const std::uint64_t b : s.bits) v.push_back(expectedFloat(s.type, b));
  return v;
}

TEST_P(RawLayoutTest, ReadsEveryTimestepBitForBit) {
  const auto [type, order, layout, series, header] = GetParam();
  const int components = layout == RawLayout::Scalar ? 1 : 3;
  const glm::ivec3 dims{5, 4, 3};
  const std::size_t points = 5 * 4 * 3;
  constexpr std::size_t kSteps = 3;
  std::vector<Samples> data;
  for (std::size_t t = 0; t < kSteps; ++t)
    data.push_back(randomSamples(type, points * components, kSeed + 100 * t));
  const RawSettings s = writeRaw(dir_, GetParam(), dims, data);

  const auto reader = openRawReader(s);
  ASSERT_EQ(reader->timestepCount(), kSteps);
  for (const std::size_t t : {2, 0, 1}) {  // any order: reads keep no state
    SCOPED_TRACE("timestep " + std::to_string(t));
    const FieldFrame frame = reader->read(t);
    ASSERT_TRUE(frame.grid.has_value());
    EXPECT_EQ(frame.grid->dims, dims);
    EXPECT_EQ(frame.grid->spacing, s.spacing);
    EXPECT_EQ(frame.grid->origin, s.origin);
    EXPECT_TRUE(frame.positions.empty());
    EXPECT_EQ(frame.components, components);
    EXPECT_EQ(frame.pointCount(), points);
    EXPECT_TRUE(sameBits(frame.values, expectedValues(data[t])));
  }
}

std::string rawName(const ::testing::TestParamInfo<RawParam>& info) {
  const auto [type, order, layout, series, header] = info.param;
  const char* layouts[] = {"_scalar", "_interleaved", "_percomponent"};
  return std::string(type == SampleType::Float32 ? "f32" : "f64") +
         (order == ByteOrder::Little ? "_little" : "_big") + layouts[static_cast<int>(layout)] +
         (series ? "_series" : "_onefile") + "_header" + std::to_string(header);
}

INSTANTIATE_TEST_SUITE_P(
    AllLayouts, RawLayoutTest,
    ::testing::Combine(::testing::Values(SampleType::Float32, SampleType::Float64),
                       ::testing::Values(ByteOrder::Little, ByteOrder::Big),
                       ::testing::Values(RawLayout::Scalar, RawLayout::Interleaved,
                                         RawLayout::PerComponent),
                       ::testing::Bool(), ::testing::Values(std::uint64_t{0}, std::uint64_t{13})),
    rawName);

using RawTest = TempDirTest;

// Larger than the readers' staging buffer, so conversion crosses chunk boundaries.
TEST_F(RawTest, LargeGridsCrossChunkBoundaries) {
  const glm::ivec3 dims{70, 50, 40};
  const std::size_t points = 70 * 50 * 40;
  for (const RawParam& p :
       {RawParam{SampleType::Float64, ByteOrder::Big, RawLayout::PerComponent, false, 7},
        RawParam{SampleType::Float32, ByteOrder::Big, RawLayout::Interleaved, false, 0},
        RawParam{SampleType::Float32, ByteOrder::Little, RawLayout::Interleaved, false, 0},
        RawParam{SampleType::Float32, ByteOrder::Little, RawLayout::PerComponent, false, 4}}) {
    SCOPED_TRACE(rawName({p, 0}));
    std::vector<Samples> data{randomSamples(std::get<0>(p), points * 3, kSeed + 1),
                              randomSamples(std::get<0>(p), points * 3, kSeed + 2)};
    const auto reader = openRawReader(writeRaw(dir_, p, dims, data));
    ASSERT_EQ(reader->timestepCount(), 2u);
    EXPECT_TRUE(sameBits(reader->read(1).values, expectedValues(data[1])));
    EXPECT_TRUE(sameBits(reader->read(0).values, expectedValues(data[0])));
  }
}

// AWP-ODC writes several timesteps per file, numbered by the first step each holds.
TEST_F(RawTest, SeriesOfMultiTimestepFiles) {
  const glm::ivec3 dims{3, 2, 2};
  const std::size_t values = 3 * 2 * 2 * 3;
  constexpr int kFiles = 3, kPerFile = 2;
  std::vector<Samples> data;
  for (int f = 0; f < kFiles; ++f) {
    std::string bytes;
    for (int t = 0; t < kPerFile; ++t) {
      data.push_back(randomSamples(SampleType::Float32, values, kSeed + data.size()));
      for (const std::uint64_t b : data.back().bits)
        putSample(bytes, SampleType::Float32, ByteOrder::Big, b);
    }
    char name[32];
    std::snprintf(name, sizeof name, "xyz%05d", 100 * (f + 1));
    writeFile(dir_ / name, bytes);
  }
  RawSettings s;
  s.files = {fileSettings(dir_ / "xyz%05d", 100, 100)};
  s.byteOrder = ByteOrder::Big;
  s.dims = dims;
  const auto reader = openRawReader(s);
  ASSERT_EQ(reader->timestepCount(), static_cast<std::size_t>(kFiles * kPerFile));
  for (std::size_t t = 0; t < data.size(); ++t)
    EXPECT_TRUE(sameBits(reader->read(t).values, expectedValues(data[t]))) << "timestep " << t;

  s.timesteps = 1;  // only the first timestep of each file
  const auto firsts = openRawReader(s);
  ASSERT_EQ(firsts->timestepCount(), static_cast<std::size_t>(kFiles));
  EXPECT_TRUE(sameBits(firsts->read(2).values, expectedValues(data[4])));
}

TEST_F(RawTest, ExplicitTimestepsReadTheFirstOnes) {
  const glm::ivec3 dims{2, 2, 1};
  std::vector<Samples> data;
  for (int t = 0; t < 3; ++t) data.push_back(randomSamples(SampleType::Float64, 4, kSeed + t));
  RawSettings s = writeRaw(
      dir_, {SampleType::Float64, ByteOrder::Little, RawLayout::Scalar, false, 0}, dims, data);
  EXPECT_EQ(openRawReader(s)->timestepCount(), 3u);
  s.timesteps = 2;
  const auto reader = openRawReader(s);
  ASSERT_EQ(reader->timestepCount(), 2u);
  EXPECT_TRUE(sameBits(reader->read(1).values, expectedValues(data[1])));
  EXPECT_TRUE(contains(errorOf([&] { reader->read(2); }), "timestep 2"));
}

TEST_F(RawTest, NonFiniteValuesAreDeliveredAsIs) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<float> v = {nan, -inf, inf, -0.0f, std::numeric_limits<float>::denorm_min(),
                                1.0f};
  std::string bytes;
  for (const float f : v) putSample(bytes, SampleType::Float32, ByteOrder::Big, bitsOf(f));
  writeFile(dir_ / "v.bin", bytes);
  RawSettings s;
  s.files = {fileSettings(dir_ / "v.bin")};
  s.byteOrder = ByteOrder::Big;
  s.dims = {2, 1, 1};
  EXPECT_TRUE(sameBits(openRawReader(s)->read(0).values, v));
}

// "%%" in a name without a conversion is a literal percent sign (a file_series.cpp fix).
TEST_F(RawTest, PercentSignInAPlainFileName) {
  std::string bytes;
  for (int i = 0; i < 3; ++i) putSample(bytes, SampleType::Float32, ByteOrder::Little, 0x3f800000);
  writeFile(dir_ / "100%.bin", bytes);
  RawSettings s;
  s.files = {fileSettings(dir_ / "100%%.bin")};
  s.dims = {1, 1, 1};
  EXPECT_EQ(openRawReader(s)->read(0).values, (std::vector<float>{1.0f, 1.0f, 1.0f}));
}

// A minimal valid single file for the error cases: dims 4 x 3 x 2, 3 interleaved float32.
class RawErrorTest : public TempDirTest {
 protected:
  static constexpr std::uint64_t kStepBytes = 4 * 3 * 2 * 3 * 4;  // 288
  RawSettings settings(const std::string& file) const {
    RawSettings s;
    s.files = {fileSettings(dir_ / file)};
    s.dims = {4, 3, 2};
    return s;
  }
  void write(const std::string& file, std::size_t bytes) const {
    writeFile(dir_ / file, junk(bytes, kSeed));
  }
  std::string error(const RawSettings& s) const {
    return errorOf([&] { openRawReader(s); });
  }
};

TEST_F(RawErrorTest, SizeNotAMultipleOfOneTimestep) {
  write("v.bin", kStepBytes + 12);
  const std::string e = error(settings("v.bin"));
  EXPECT_TRUE(contains(e, (dir_ / "v.bin").string() + ": 300 bytes")) << e;
  EXPECT_TRUE(contains(e, "multiple of one timestep, 288 bytes")) << e;
  EXPECT_TRUE(contains(e, "e.g. 288 or 576 bytes")) << e;
}

TEST_F(RawErrorTest, HeaderDisagreesWithFileSize) {
  write("v.bin", 2 * kStepBytes);
  RawSettings s = settings("v.bin");
  s.headerBytes = 16;  // 560 data bytes: not whole timesteps
  std::string e = error(s);
  EXPECT_TRUE(contains(e, (dir_ / "v.bin").string() + ": 576 bytes")) << e;
  EXPECT_TRUE(contains(e, "header_bytes (16) plus a multiple of one timestep, 288 bytes")) << e;
  EXPECT_TRUE(contains(e, "e.g. 304 or 592 bytes")) << e;

  s.headerBytes = 1000;
  e = error(s);
  EXPECT_TRUE(
      contains(e, (dir_ / "v.bin").string() + ": 576 bytes, smaller than header_bytes = 1000"))
      << e;
}

TEST_F(RawErrorTest, NoDataAfterTheHeader) {
  write("v.bin", 64);
  RawSettings s = settings("v.bin");
  s.headerBytes = 64;
  const std::string e = error(s);
  EXPECT_TRUE(contains(e, (dir_ / "v.bin").string() + ": 64 bytes")) << e;
  EXPECT_TRUE(contains(e, "e.g. 352 bytes")) << e;
}

TEST_F(RawErrorTest, TimestepsBeyondTheFile) {
  write("v.bin", 2 * kStepBytes);
  RawSettings s = settings("v.bin");
  s.timesteps = 3;
  const std::string e = error(s);
  EXPECT_TRUE(contains(e, (dir_ / "v.bin").string() + ": 576 bytes holds 2 timesteps")) << e;
  EXPECT_TRUE(contains(e, "timesteps = 3")) << e;
  EXPECT_TRUE(contains(e, "needs 864 bytes")) << e;
  s.timesteps = 0;
  EXPECT_TRUE(contains(error(s), "timesteps = 0")) << error(s);
}

TEST_F(RawErrorTest, TruncatedAfterOpening) {
  write("v.bin", 2 * kStepBytes);
  const auto reader = openRawReader(settings("v.bin"));
  fs::resize_file(dir_ / "v.bin", kStepBytes + 100);
  EXPECT_NO_THROW(reader->read(0));
  const std::string e = errorOf([&] { reader->read(1); });
  EXPECT_TRUE(contains(e, (dir_ / "v.bin").string() + ": truncated")) << e;
  EXPECT_TRUE(contains(e, "now has 388 bytes")) << e;
}

TEST_F(RawErrorTest, HoleInASeries) {
  for (const int n : {0, 1, 3}) write("vx_000" + std::to_string(n) + ".bin", kStepBytes);
  const std::string e = error(settings("vx_%04d.bin"));
  EXPECT_TRUE(contains(e, (dir_ / "vx_%04d.bin").string())) << e;
  EXPECT_TRUE(contains(e, "timestep 2 (" + (dir_ / "vx_0002.bin").string() + ") is missing")) << e;
  EXPECT_TRUE(contains(e, "file number 3")) << e;
}

TEST_F(RawErrorTest, HoleInASeriesWithCount) {
  for (const int n : {0, 1, 3}) write("vx_000" + std::to_string(n) + ".bin", kStepBytes);
  RawSettings s = settings("vx_%04d.bin");
  s.files[0].count = 4;
  const std::string e = error(s);
  EXPECT_TRUE(contains(e, "timestep 2 (" + (dir_ / "vx_0002.bin").string() + ") is missing")) << e;
}

TEST_F(RawErrorTest, ComponentSeriesOfDifferentLengths) {
  constexpr std::uint64_t kComponentBytes = kStepBytes / 3;
  for (const char* c : {"x", "y", "z"})
    for (int n = 0; n < (c[0] == 'y' ? 2 : 3); ++n)
      write(std::string("v") + c + "_" + std::to_string(n) + ".bin", kComponentBytes);
  RawSettings s = settings("vx_%d.bin");
  s.files.push_back(fileSettings(dir_ / "vy_%d.bin"));
  s.files.push_back(fileSettings(dir_ / "vz_%d.bin"));
  const std::string e = error(s);
  EXPECT_TRUE(contains(e, (dir_ / "vy_%d.bin").string() + ": 2 files, but " +
                              (dir_ / "vx_%d.bin").string() + " has 3"))
      << e;
}

TEST_F(RawErrorTest, SeriesMemberOfAnotherSize) {
  write("v_0.bin", kStepBytes);
  write("v_1.bin", 2 * kStepBytes);
  write("v_2.bin", kStepBytes + 1);
  RawSettings s = settings("v_%d.bin");
  s.files[0].count = 2;
  std::string e = error(s);
  EXPECT_TRUE(contains(e, (dir_ / "v_1.bin").string() + ": holds 2 timesteps, but " +
                              (dir_ / "v_0.bin").string() + " holds 1"))
      << e;
  s.files[0].count = 3;
  write("v_1.bin", kStepBytes);
  e = error(s);
  EXPECT_TRUE(contains(e, (dir_ / "v_2.bin").string() + ": 289 bytes")) << e;
}

TEST_F(RawErrorTest, DimsProductOverflows) {
  write("v.bin", kStepBytes);
  RawSettings s = settings("v.bin");
  s.dims = glm::ivec3(std::numeric_limits<int>::max());
  std::string e = error(s);
  EXPECT_TRUE(contains(e, (dir_ / "v.bin").string() + ": dims 2147483647 x 2147483647 x "
                                                      "2147483647 overflow"))
      << e;
  s.dims = {100000, 100000, 100000};  // 1e15 points: no overflow, but no memory holds it
  e = error(s);
  EXPECT_TRUE(contains(e, (dir_ / "v.bin").string())) << e;
  EXPECT_TRUE(contains(e, "1000000000000000 points in one timestep; at most 2147483648")) << e;
  s.dims = {4, 0, 2};
  EXPECT_TRUE(contains(error(s), "dims 4 x 0 x 2; each must be at least 1")) << error(s);
}

TEST_F(RawErrorTest, FilesDoNotMatchComponents) {
  write("a.bin", kStepBytes);
  write("b.bin", kStepBytes);
  RawSettings s = settings("a.bin");
  s.files.push_back(fileSettings(dir_ / "b.bin"));
  EXPECT_TRUE(contains(error(s), "2 files for 3 components")) << error(s);
  s.components = 2;
  EXPECT_TRUE(contains(error(s), "components = 2; allowed: 1")) << error(s);
  s.files.clear();
  EXPECT_TRUE(contains(error(s), "no file given")) << error(s);
}

TEST_F(RawErrorTest, MissingFile) {
  const std::string e = error(settings("nope.bin"));
  EXPECT_TRUE(contains(e, (dir_ / "nope.bin").string() + ": no such file")) << e;
}

TEST_F(RawErrorTest, FileNumbersOverflow) {
  RawSettings s = settings("v_%d.bin");
  s.files[0].first = std::numeric_limits<std::int64_t>::max() - 1;
  s.files[0].count = 5;
  const std::string e = error(s);
  EXPECT_TRUE(contains(e, (dir_ / "v_%d.bin").string() + ": the file number of timestep 4")) << e;
  EXPECT_TRUE(contains(e, "overflows")) << e;
}

TEST_F(RawErrorTest, TimestepOutOfRange) {
  write("v.bin", kStepBytes);
  const auto reader = openRawReader(settings("v.bin"));
  EXPECT_TRUE(contains(errorOf([&] { reader->read(1); }),
                       "timestep 1 requested; the data has "
                       "timesteps 0 to 0"));
}

// ------------------------------------------------------------------------------ npy

// What np.save writes: the magic, a version, the header length, the dict padded with spaces to
// a multiple of 64 bytes and ended by '\n'.
std::string npyHeader(const std::string& dict, int major = 1) {
  constexpr std::size_t kAlign = 64;
  const std::size_t lengthBytes = major == 1 ? 2 : 4;
  const std::size_t prefix = 6 + 2 + lengthBytes;
  std::string text = dict;
  while ((prefix + text.size() + 1) % kAlign != 0) text += ' ';
  text += '\n';
  std::string out = "\x93NUMPY";
  out.push_back(static_cast<char>(major));
  out.push_back(0);
  for (std::size_t i = 0; i < lengthBytes; ++i)
    out.push_back(static_cast<char>((text.size() >> (8 * i)) & 0xffu));
  return out + text;
}

std::string shapeTuple(const std::vector<std::uint64_t>& shape) {
  std::string s = "(";
  for (const std::uint64_t e : shape) s += std::to_string(e) + ", ";
  if (shape.size() > 1) s.resize(s.size() - 2);
  if (shape.size() == 1) s.resize(s.size() - 1);
  return s + ")";
}

std::string npyDict(const std::string& descr, bool fortran,
                    const std::vector<std::uint64_t>& shape) {
  return "{'descr': '" + descr + "', 'fortran_order': " + (fortran ? "True" : "False") +
         ", 'shape': " + shapeTuple(shape) + ", }";
}

// The data of a logical array (samples in C order), laid out in C or Fortran order.
std::string npyData(const Samples& logical, ByteOrder order, bool fortran,
                    const std::vector<std::uint64_t>& shape) {
  std::string out;
  const std::size_t n = logical.bits.size();
  const std::size_t rank = shape.size();
  std::vector<std::size_t> index(rank);
  for (std::size_t m = 0; m < n; ++m) {
    std::size_t linear = m;
    if (fortran) {
      // m = i0 + s0 * (i1 + s1 * (i2 + ...)); linear = ((i0 * s1 + i1) * s2 + i2) ...
      std::size_t rest = m;
      for (std::size_t a = 0; a < rank; ++a) {
        index[a] = rest % shape[a];
        rest /= shape[a];
      }
      linear = 0;
      for (std::size_t a = 0; a < rank; ++a) linear = linear * shape[a] + index[a];
    }
    putSample(out, logical.type, order, logical.bits[linear]);
  }
  return out;
}

struct Dtype {
  const char* descr;
  SampleType type;
  ByteOrder order;  // how the bytes are written
};
const ByteOrder kNative =
    std::endian::native == std::endian::little ? ByteOrder::Little : ByteOrder::Big;

enum class NpyShape { Grid, GridSteps, Table, Scalar, ScalarSteps };

using NpyParam = std::tuple<Dtype, NpyShape, bool /*fortran*/, bool /*series*/>;

class NpyLayoutTest : public TempDirTest, public ::testing::WithParamInterface<NpyParam> {};

TEST_P(NpyLayoutTest, ReadsEveryTimestepBitForBit) {
  const auto [dtype, kind, fortran, series] = GetParam();
  constexpr std::uint64_t nz = 3, ny = 4, nx = 5, nt = 2, rows = 37;
  std::vector<std::uint64_t> shape;
  int components = 3;
  switch (kind) {
    case NpyShape::Grid:
      shape = {nz, ny, nx, 3};
      break;
    case NpyShape::GridSteps:
      shape = {nt, nz, ny, nx, 3};
      break;
    case NpyShape::Table:
      shape = {rows, 6};
      break;
    case NpyShape::Scalar:
      shape = {nz, ny, nx};
      components = 1;
      break;
    case NpyShape::ScalarSteps:
      shape = {nt, nz, ny, nx};
      components = 1;
      break;
  }
  const bool steps = kind == NpyShape::GridSteps || kind == NpyShape::ScalarSteps;
  std::size_t elements = 1;
  for (const std::uint64_t e : shape) elements *= e;
  const std::size_t perFile = steps ? nt : 1;
  const std::size_t files = series ? 3 : 1;

  NpySettings s;
  s.components = components;
  s.spacing = {1.5, 2.5, 3.5};
  s.origin = {7.0, -8.0, 9.0};
  s.file = fileSettings(dir_ / (series ? "v_%02d.npy" : "v.npy"), series ? 1 : 0);
  std::vector<Samples> arrays;
  for (std::size_t f = 0; f < files; ++f) {
    arrays.push_back(randomSamples(dtype.type, elements, kSeed + 7 * f));
    const std::string bytes = npyHeader(npyDict(dtype.descr, fortran, shape)) +
                              npyData(arrays.back(), dtype.order, fortran, shape);
    char name[32];
    std::snprintf(name, sizeof name, "v_%02d.npy", static_cast<int>(f + 1));
    writeFile(dir_ / (series ? std::string(name) : std::string("v.npy")), bytes);
  }

  const auto reader = openNpyReader(s);
  ASSERT_EQ(reader->timestepCount(), files * perFile);
  const std::size_t stepElements = elements / perFile;
  for (std::size_t t = reader->timestepCount(); t-- > 0;) {
    SCOPED_TRACE("timestep " + std::to_string(t));
    const Samples& array = arrays[t / perFile];
    const std::size_t begin = (t % perFile) * stepElements;
    const FieldFrame frame = reader->read(t);
    EXPECT_EQ(frame.components, components);
    if (kind == NpyShape::Table) {
      ASSERT_FALSE(frame.grid.has_value());
      ASSERT_EQ(frame.positions.size(), rows);
      std::vector<float> positions, values;
      for (std::size_t i = 0; i < rows; ++i)
        for (std::size_t c = 0; c < 6; ++c)
          (c < 3 ? positions : values).push_back(expectedFloat(array.type, array.bits[i * 6 + c]));
      std::vector<float> gotPositions;
      for (const glm::vec3& p : frame.positions)
        gotPositions.insert(gotPositions.end(), {p.x, p.y, p.z});
      EXPECT_TRUE(sameBits(gotPositions, positions));
      EXPECT_TRUE(sameBits(frame.values, values));
      continue;
    }
    ASSERT_TRUE(frame.grid.has_value());
    EXPECT_EQ(frame.grid->dims, glm::ivec3(nx, ny, nz));
    EXPECT_EQ(frame.grid->spacing, s.spacing);
    EXPECT_EQ(frame.grid->origin, s.origin);
    EXPECT_TRUE(frame.positions.empty());
    std::vector<float> want;
    for (std::size_t i = 0; i < stepElements; ++i)
      want.push_back(expectedFloat(array.type, array.bits[begin + i]));
    EXPECT_TRUE(sameBits(frame.values, want));
  }
}

std::string npyName(const ::testing::TestParamInfo<NpyParam>& info) {
  const auto [dtype, kind, fortran, series] = info.param;
  std::string d;
  for (const char* c = dtype.descr; *c; ++c)
    d += *c == '<'   ? "le"
         : *c == '>' ? "be"
         : *c == '=' ? "native"
         : *c == '|' ? "na"
                     : std::string(1, *c);
  const char* shapes[] = {"grid", "gridsteps", "table", "scalar", "scalarsteps"};
  return d + "_" + shapes[static_cast<int>(kind)] + (fortran ? "_fortran" : "_c") +
         (series ? "_series" : "_onefile");
}

INSTANTIATE_TEST_SUITE_P(
    AllLayouts, NpyLayoutTest,
    ::testing::Combine(::testing::Values(Dtype{"<f4", SampleType::Float32, ByteOrder::Little},
                                         Dtype{">f4", SampleType::Float32, ByteOrder::Big},
                                         Dtype{"<f8", SampleType::Float64, ByteOrder::Little},
                                         Dtype{">f8", SampleType::Float64, ByteOrder::Big},
                                         Dtype{"=f4", SampleType::Float32, kNative},
                                         Dtype{"|f8", SampleType::Float64, kNative}),
                       ::testing::Values(NpyShape::Grid, NpyShape::GridSteps, NpyShape::Table,
                                         NpyShape::Scalar, NpyShape::ScalarSteps),
                       ::testing::Bool(), ::testing::Bool()),
    npyName);

using NpyTest = TempDirTest;

// Fortran order with many interleaved timesteps and more data than one staging buffer.
TEST_F(NpyTest, LargeArraysCrossChunkBoundaries) {
  for (const bool fortran : {true, false}) {
    SCOPED_TRACE(fortran ? "fortran" : "c");
    const std::vector<std::uint64_t> shape = {3, 40, 50, 70, 3};
    const std::size_t step = 40 * 50 * 70 * 3;
    const Samples array = randomSamples(SampleType::Float64, 3 * step, kSeed);
    writeFile(dir_ / "big.npy", npyHeader(npyDict(">f8", fortran, shape)) +
                                    npyData(array, ByteOrder::Big, fortran, shape));
    NpySettings s;
    s.file = fileSettings(dir_ / "big.npy");
    const auto reader = openNpyReader(s);
    ASSERT_EQ(reader->timestepCount(), 3u);
    for (const std::size_t t : {2, 0}) {
      std::vector<float> want;
      for (std::size_t i = 0; i < step; ++i)
        want.push_back(expectedFloat(array.type, array.bits[t * step + i]));
      EXPECT_TRUE(sameBits(reader->read(t).values, want)) << "timestep " << t;
    }
  }
}

// Header spellings np.save has produced over the years, and hand-written ones.
TEST_F(NpyTest, HeaderVariants) {
  const std::vector<std::uint64_t> shape = {1, 2, 2, 3};
  const Samples array = randomSamples(SampleType::Float32, 12, kSeed);
  const std::string data = npyData(array, ByteOrder::Little, false, shape);
  const std::vector<float> want = expectedValues(array);
  const std::vector<std::pair<std::string, int>> headers = {
      {"{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2, 2, 3), }", 1},
      {"{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2, 2, 3), }", 2},
      {"{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2, 2, 3), }", 3},
      {"{\"shape\": (1L, 2L, 2L, 3L), \"fortran_order\": False, \"descr\": \"<f4\"}", 1},
      {"{ 'descr' : '<f4' ,\n'fortran_order':False,'shape':( 1,2 ,2,3 ,) }", 1},
      {"{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2, 2, 3), 'extra': [1, None]}", 1},
  };
  for (const auto& [dict, major] : headers) {
    SCOPED_TRACE(dict + " version " + std::to_string(major));
    writeFile(dir_ / "v.npy", npyHeader(dict, major) + data);
    NpySettings s;
    s.file = fileSettings(dir_ / "v.npy");
    EXPECT_TRUE(sameBits(openNpyReader(s)->read(0).values, want));
  }
  // Without np.save's padding and newline.
  std::string bare = "\x93NUMPY\x01";
  bare.push_back(0);
  const std::string dict = "{'descr':'<f4','fortran_order':False,'shape':(1,2,2,3)}";
  bare.push_back(static_cast<char>(dict.size()));
  bare.push_back(0);
  writeFile(dir_ / "bare.npy", bare + dict + data);
  NpySettings s;
  s.file = fileSettings(dir_ / "bare.npy");
  EXPECT_TRUE(sameBits(openNpyReader(s)->read(0).values, want));
}

// Point tables in a series may change their point count (particles come and go).
TEST_F(NpyTest, TableSeriesWithChangingPointCounts) {
  std::vector<Samples> arrays;
  for (int f = 0; f < 3; ++f) {
    const std::vector<std::uint64_t> shape = {static_cast<std::uint64_t>(10 + f), 6};
    arrays.push_back(randomSamples(SampleType::Float32, (10 + f) * 6, kSeed + f));
    writeFile(dir_ / ("p" + std::to_string(f) + ".npy"),
              npyHeader(npyDict("<f4", f == 1, shape)) +
                  npyData(arrays.back(), ByteOrder::Little, f == 1, shape));
  }
  NpySettings s;
  s.file = fileSettings(dir_ / "p%d.npy");
  const auto reader = openNpyReader(s);
  ASSERT_EQ(reader->timestepCount(), 3u);
  for (std::size_t t = 0; t < 3; ++t) {
    const FieldFrame frame = reader->read(t);
    ASSERT_EQ(frame.positions.size(), 10 + t);
    EXPECT_EQ(bitsOf(frame.positions.back().z),
              bitsOf(expectedFloat(SampleType::Float32, arrays[t].bits[(9 + t) * 6 + 2])));
    EXPECT_EQ(bitsOf(frame.values.back()),
              bitsOf(expectedFloat(SampleType::Float32, arrays[t].bits[(9 + t) * 6 + 5])));
  }
}

class NpyErrorTest : public TempDirTest {
 protected:
  // A file with this header and `dataBytes` bytes of data.
  fs::path write(const std::string& header, std::size_t dataBytes,
                 const std::string& file = "v.npy") const {
    writeFile(dir_ / file, header + junk(dataBytes, kSeed));
    return dir_ / file;
  }
  std::string error(const fs::path& file, int components = 3) const {
    NpySettings s;
    s.file = fileSettings(file);
    s.components = components;
    return errorOf([&] { openNpyReader(s); });
  }
};

TEST_F(NpyErrorTest, BadMagic) {
  std::string h = npyHeader(npyDict("<f4", false, {2, 2, 2, 3}));
  h[5] = 'X';
  const fs::path f = write(h, 96);
  std::string e = error(f);
  EXPECT_TRUE(contains(e, f.string() + ": not a .npy file")) << e;
  EXPECT_TRUE(
      contains(e, "magic string \\x93NUMPY, but starts with \\x93\\x4e\\x55\\x4d\\x50\\x58"))
      << e;
  writeFile(f, std::string("\x93NUMPY\x01\x00\x10", 9));
  e = error(f);
  EXPECT_TRUE(contains(e, f.string() + ": 9 bytes, too short for a .npy header")) << e;
  writeFile(f, "");
  e = error(f);
  EXPECT_TRUE(contains(e, f.string() + ": not a .npy file")) << e;
  EXPECT_TRUE(contains(e, "it is empty")) << e;
}

TEST_F(NpyErrorTest, UnsupportedVersion) {
  std::string h = npyHeader(npyDict("<f4", false, {2, 2, 2, 3}), 2);
  h[6] = 4;
  const fs::path f = write(h, 96);
  const std::string e = error(f);
  EXPECT_TRUE(contains(e, f.string() + ": .npy format version 4.0; supported: 1.0, 2.0 and 3.0"))
      << e;
}

TEST_F(NpyErrorTest, WrongDtype) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"<i4", "'<i4' (int32)"},
      {">u2", "'>u2' (uint16)"},
      {"<c8", "'<c8' (complex64)"},
      {"|O", "'|O' (Python objects)"},
      {"|b1", "'|b1' (bool)"},
      {"<f2", "'<f2' (float16)"},
      {"<U5", "'<U5' (unicode strings)"},
      {"<f16", "'<f16' (float128)"}};
  for (const auto& [descr, words] : cases) {
    const fs::path f = write(npyHeader(npyDict(descr, false, {2, 2, 2, 3})), 96);
    const std::string e = error(f);
    EXPECT_TRUE(contains(e, f.string() + ": dtype " + words + " is not supported")) << e;
    EXPECT_TRUE(contains(e, "allowed: float32 or float64")) << e;
    EXPECT_TRUE(contains(e, "'<f4', '>f4', '<f8', '>f8'")) << e;
  }
  const fs::path f = write(npyHeader("{'descr': [('x', '<f4'), ('y', '<f4')], 'fortran_order': "
                                     "False, 'shape': (2, 6), }"),
                           96);
  const std::string e = error(f);
  EXPECT_TRUE(contains(e, f.string() + ": dtype is a structured type")) << e;
  EXPECT_TRUE(contains(e, "allowed: float32 or float64")) << e;
}

TEST_F(NpyErrorTest, TruncatedData) {
  const std::string h = npyHeader(npyDict("<f4", false, {2, 3, 4, 3}));  // 288 data bytes
  const fs::path f = write(h, 284);
  const std::string e = error(f);
  EXPECT_TRUE(contains(e, f.string() + ": truncated: 412 bytes")) << e;
  EXPECT_TRUE(contains(e,
                       "shape (2, 3, 4, 3) of float32 needs 288 bytes after the 128-byte "
                       "header, 416 in all"))
      << e;
}

TEST_F(NpyErrorTest, HeaderDisagreesWithFileSize) {
  // One timestep of float64 declared, but the data is float32's size: the header's 576 bytes
  // against the file's 288.
  fs::path f = write(npyHeader(npyDict("<f8", false, {2, 3, 4, 3})), 288);
  std::string e = error(f);
  EXPECT_TRUE(contains(e, f.string() + ": truncated: 416 bytes")) << e;
  EXPECT_TRUE(contains(e, "needs 576 bytes")) << e;
  // More data than the header says.
  f = write(npyHeader(npyDict("<f4", false, {2, 3, 4, 3})), 300);
  e = error(f);
  EXPECT_TRUE(contains(e, f.string() + ": 428 bytes, 12 more than the header's shape (2, 3, 4, 3)"))
      << e;
  // A header length that runs past the end of the file.
  std::string h = npyHeader(npyDict("<f4", false, {2, 3, 4, 3}));
  h[8] = static_cast<char>(0xff);
  h[9] = static_cast<char>(0x7f);
  f = write(h, 288);
  e = error(f);
  EXPECT_TRUE(contains(e, f.string() + ": truncated: the .npy header is 32767 bytes long, but the "
                                       "file has only 416 bytes"))
      << e;
  // A version 2.0 length no header can have.
  h = npyHeader(npyDict("<f4", false, {2, 3, 4, 3}), 2);
  h[11] = static_cast<char>(0x7f);
  f = write(h, 288);
  e = error(f);
  EXPECT_TRUE(contains(e, f.string() + ": the .npy header claims 21")) << e;
  EXPECT_TRUE(contains(e, "at most 1000000")) << e;
}

TEST_F(NpyErrorTest, TruncatedAfterOpening) {
  const fs::path f = write(npyHeader(npyDict("<f4", false, {2, 3, 4, 5, 3})), 1440);
  NpySettings s;
  s.file = fileSettings(f);
  const auto reader = openNpyReader(s);
  fs::resize_file(f, 128 + 720);
  EXPECT_NO_THROW(reader->read(0));
  const std::string e = errorOf([&] { reader->read(1); });
  EXPECT_TRUE(contains(e, f.string() + ": truncated")) << e;
}

TEST_F(NpyErrorTest, ShapeNotAllowed) {
  fs::path f = write(npyHeader(npyDict("<f4", false, {4, 5, 6, 2})), 960);
  std::string e = error(f);
  EXPECT_TRUE(contains(e, f.string() + ": shape (4, 5, 6, 2); allowed with components = 3: "
                                       "(nz, ny, nx, 3) for one timestep, (nt, nz, ny, nx, 3) for "
                                       "nt timesteps, or (N, 6) for N points"))
      << e;
  f = write(npyHeader(npyDict("<f4", false, {10})), 40);
  e = error(f, 1);
  EXPECT_TRUE(contains(e, f.string() + ": shape (10,); allowed with components = 1: (nz, ny, nx) "
                                       "for one timestep, or (nt, nz, ny, nx)"))
      << e;
  f = write(npyHeader(npyDict("<f4", false, {0, 6})), 0);
  e = error(f);
  EXPECT_TRUE(contains(e, f.string() + ": shape (0, 6) is empty")) << e;
  f = write(npyHeader(npyDict("<f4", false, {2, 2, 2, 3})), 96);
  EXPECT_TRUE(contains(error(f, 2), "components = 2; allowed: 1")) << error(f, 2);
}

TEST_F(NpyErrorTest, ShapeProductOverflows) {
  const fs::path f =
      write(npyHeader(npyDict("<f4", false, {4294967296, 4294967296, 4294967296, 3})), 96);
  const std::string e = error(f);
  EXPECT_TRUE(contains(e, f.string() + ": shape (4294967296, 4294967296, 4294967296, 3) "
                                       "overflows"))
      << e;
}

TEST_F(NpyErrorTest, ShapeTooLargeForMemory) {
  fs::path f = write(npyHeader(npyDict("<f4", false, {100000, 100000, 100000, 3})), 96);
  std::string e = error(f);
  EXPECT_TRUE(contains(e, f.string() + ": shape (100000, 100000, 100000, 3): 1000000000000000 "
                                       "points in one timestep; at most 2147483648"))
      << e;
  f = write(npyHeader(npyDict("<f4", false, {3000000000, 6})), 96);
  e = error(f);
  EXPECT_TRUE(contains(e, f.string() + ": shape (3000000000, 6): 3000000000 points")) << e;
  f = write(npyHeader(npyDict("<f4", false, {1, 1, 3000000000})), 96);
  e = error(f, 1);
  EXPECT_TRUE(contains(e, "extent 3000000000 exceeds the grid limit of 2147483647")) << e;
}

TEST_F(NpyErrorTest, InconsistentShapesInASeries) {
  write(npyHeader(npyDict("<f4", false, {2, 3, 4, 3})), 288, "v_0.npy");
  write(npyHeader(npyDict("<f4", true, {2, 3, 4, 3})), 288, "v_1.npy");
  write(npyHeader(npyDict("<f4", false, {2, 3, 5, 3})), 360, "v_2.npy");
  const std::string e = error(dir_ / "v_%d.npy");
  EXPECT_TRUE(contains(e, (dir_ / "v_2.npy").string() + ": shape (2, 3, 5, 3), but " +
                              (dir_ / "v_0.npy").string() + " has shape (2, 3, 4, 3)"))
      << e;
  write(npyHeader(npyDict("<f4", false, {5, 6})), 120, "v_2.npy");
  EXPECT_TRUE(contains(error(dir_ / "v_%d.npy"), "v_2.npy: shape (5, 6), but")) << e;
}

TEST_F(NpyErrorTest, HoleInASeries) {
  for (const int n : {0, 1, 3})
    write(npyHeader(npyDict("<f4", false, {2, 3, 4, 3})), 288,
          "v_000" + std::to_string(n) + ".npy");
  const std::string e = error(dir_ / "v_%04d.npy");
  EXPECT_TRUE(contains(e, (dir_ / "v_%04d.npy").string() + ": timestep 2 (" +
                              (dir_ / "v_0002.npy").string() + ") is missing"))
      << e;
}

TEST_F(NpyErrorTest, MalformedHeader) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{'descr': '<f4', 'fortran_order': False}", "has no 'shape'"},
      {"{'descr': '<f4', 'fortran_order': 'no', 'shape': (2, 6)}",
       "'fortran_order' is the string 'no'; expected True or False"},
      {"{'descr': '<f4', 'fortran_order': False, 'shape': [2, 6]}",
       "'shape' is a list; expected a tuple"},
      {"{'descr': '<f4', 'fortran_order': False, 'shape': (2, -6)}",
       "'shape' holds the integer -6"},
      {"{'descr': '<f4' 'fortran_order': False, 'shape': (2, 6)}",
       "malformed .npy header: expected ',' or '}' at character 16"},
      {"{'descr': '<f4', 'fortran_order': Flase, 'shape': (2, 6)}",
       "malformed .npy header: unexpected character 'F'"},
      {"{'descr': '<f4', 'fortran_order': False, 'shape': (2, 6)", "malformed .npy header"},
      {"{'descr': '<f4', 'fortran_order': False, 'shape': (99999999999999999999, 6)}",
       "the integer 99999999999999999999 does not fit in 64 bits"},
      {"(1, 2)", "the .npy header is a tuple; expected a dict"},
      {std::string(40, '(') + std::string(40, ')'), "nested too deeply"},
  };
  for (const auto& [dict, what] : cases) {
    const fs::path f = write(npyHeader(dict), 48);
    const std::string e = error(f);
    EXPECT_TRUE(contains(e, f.string() + ": ")) << e;
    EXPECT_TRUE(contains(e, what)) << e;
  }
}

}  // namespace
}  // namespace gt::scene
