// The VTK legacy reader (scene/vtk_reader.h): a single pass over the file held in one buffer.
//
// The same parser validates a file (at construction: every section's sizes are checked, array
// payloads are skipped) and loads it (read(k): the chosen array, the one-component point
// scalars and the geometry are decoded). Keyword lines are text in both encodings; in BINARY
// files each payload starts right after its keyword line's newline.
#include "scene/vtk_reader.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "scene/file_series.h"
#include "scene/text_input.h"

namespace gt::scene {
namespace {

// The most points a grid or point set may have: the ceiling the quake grid has too, and the
// most FieldFrame can index with GridGeometry's int dims.
constexpr std::uint64_t kMaxPoints = std::uint64_t{1} << 31;
// Components per tuple. VTK's own attributes have at most 9 (tensors); wider FIELD arrays
// exist, but a count past this is a corrupt header, and the cap keeps counts × 8 bytes in 64 bits
// together with kMaxCount.
constexpr std::uint64_t kMaxComponents = std::uint64_t{1} << 20;
// Tuples in a non-point section (cells, FIELD arrays, lookup tables): a trillion is no real file.
constexpr std::uint64_t kMaxCount = std::uint64_t{1} << 40;
// Text quoted in messages is cut here: a binary file's "first line" can be megabytes long.
constexpr std::size_t kQuoteLength = 60;
constexpr unsigned kBitsPerByte = 8;
constexpr int kAxes = 3;
// Every ASCII value takes at least one character and a separator (the last one none).
constexpr std::size_t kMinAsciiValueBytes = 2;
// Each lookup-table entry is RGBA.
constexpr std::uint64_t kLookupTableComponents = 4;
constexpr std::uint64_t kVectorComponents = 3;
constexpr std::uint64_t kTensorComponents = 9;
constexpr std::uint64_t kSymmetricTensorComponents = 6;
// Lines 1 to 3 of every legacy file: the version, the title, ASCII or BINARY.
constexpr std::size_t kVersionLine = 1;
constexpr std::size_t kEncodingLine = 3;
constexpr std::string_view kMagic = "# vtk DataFile Version";

bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

char toUpper(char c) {
  return static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return toUpper(x) == toUpper(y);
         });
}

std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = toUpper(c);
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && isSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && isSpace(s.back())) s.remove_suffix(1);
  return s;
}

// Text from the file, printable and short enough for a one-line message.
std::string quote(std::string_view s) {
  std::string out;
  for (const char c : s.substr(0, kQuoteLength))
    out += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  if (s.size() > kQuoteLength) out += "...";
  return out;
}

using text::join;

using text::FileBuffer;
using text::readWholeFile;

// All of `token` as a number: decimal or scientific, "nan", "inf", "infinity", a leading '+'.
// A finite number beyond double's range becomes ±inf or ±0, as a binary float64 would narrow.
bool parseNumber(std::string_view token, double& out) {
  const char* first = token.data();
  const char* last = first + token.size();
  if (first != last && *first == '+') {
    ++first;
    if (first != last && (*first == '+' || *first == '-')) return false;
  }
  const auto [ptr, ec] = std::from_chars(first, last, out);
  if (ptr != last || first == last) return false;
  if (ec == std::errc::result_out_of_range) {
    out = std::strtod(std::string(first, last).c_str(), nullptr);
    return true;
  }
  return ec == std::errc();
}

std::string formatNumber(double value) {
  char buf[32];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, value);
  return ec == std::errc() ? std::string(buf, ptr) : std::to_string(value);
}

bool parseInteger(std::string_view token, std::int64_t& out) {
  const char* last = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), last, out);
  return ec == std::errc() && ptr == last && !token.empty();
}

// Cheap plausibility check for skipped values: catches a keyword where a number should be
// (a short section) without the cost of parsing every skipped number.
bool looksNumeric(std::string_view token) {
  const char c = token.front();
  if ((c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.') return true;
  return iequals(token, "nan") || iequals(token, "inf") || iequals(token, "infinity");
}

enum class TypeKind { Bit, Signed, Unsigned, Float };

struct DataType {
  std::string_view name;
  TypeKind kind;
  std::size_t bytes;  // 0 for bit: packed eight to a byte
};

constexpr DataType kTypes[] = {
    {"bit", TypeKind::Bit, 0},
    {"unsigned_char", TypeKind::Unsigned, 1},
    {"char", TypeKind::Signed, 1},
    {"signed_char", TypeKind::Signed, 1},
    {"unsigned_short", TypeKind::Unsigned, 2},
    {"short", TypeKind::Signed, 2},
    {"unsigned_int", TypeKind::Unsigned, 4},
    {"int", TypeKind::Signed, 4},
    {"unsigned_long", TypeKind::Unsigned, 8},
    {"long", TypeKind::Signed, 8},
    {"vtktypeuint64", TypeKind::Unsigned, 8},
    {"vtktypeint64", TypeKind::Signed, 8},
    {"vtkidtype", TypeKind::Signed, 4},
    {"float", TypeKind::Float, 4},
    {"double", TypeKind::Float, 8},
};
constexpr DataType kIntType = {"int", TypeKind::Signed, 4};
// LOOKUP_TABLE and COLOR_SCALARS payloads: bytes in BINARY files, floats in 0..1 in ASCII ones.
constexpr DataType kColorByte = {"unsigned_char", TypeKind::Unsigned, 1};
constexpr DataType kColorFloat = {"float", TypeKind::Float, 4};

std::string allowedTypes() {
  std::string out;
  for (const auto& t : kTypes) {
    if (!out.empty()) out += ", ";
    out += t.name;
  }
  return out;
}

template <class U>
U loadBigEndian(const unsigned char* p) {
  U v = 0;
  for (std::size_t i = 0; i < sizeof(U); ++i) v = static_cast<U>((v << kBitsPerByte) | p[i]);
  return v;
}

template <class Raw, class Value>
void decodeAs(const unsigned char* p, std::uint64_t count, float* dest) {
  for (std::uint64_t i = 0; i < count; ++i)
    dest[i] = static_cast<float>(std::bit_cast<Value>(loadBigEndian<Raw>(p + i * sizeof(Raw))));
}

void decodeBinary(const unsigned char* p, const DataType& type, std::uint64_t count, float* dest) {
  switch (type.kind) {
    case TypeKind::Bit:
      // Most significant bit first, as vtkBitArray stores them.
      for (std::uint64_t i = 0; i < count; ++i)
        dest[i] =
            static_cast<float>((p[i / kBitsPerByte] >> (kBitsPerByte - 1 - i % kBitsPerByte)) & 1u);
      return;
    case TypeKind::Float:
      if (type.bytes == sizeof(float))
        decodeAs<std::uint32_t, float>(p, count, dest);
      else
        decodeAs<std::uint64_t, double>(p, count, dest);
      return;
    case TypeKind::Signed:
      switch (type.bytes) {
        case 1:
          return decodeAs<std::uint8_t, std::int8_t>(p, count, dest);
        case 2:
          return decodeAs<std::uint16_t, std::int16_t>(p, count, dest);
        case 4:
          return decodeAs<std::uint32_t, std::int32_t>(p, count, dest);
        default:
          return decodeAs<std::uint64_t, std::int64_t>(p, count, dest);
      }
    case TypeKind::Unsigned:
      switch (type.bytes) {
        case 1:
          return decodeAs<std::uint8_t, std::uint8_t>(p, count, dest);
        case 2:
          return decodeAs<std::uint16_t, std::uint16_t>(p, count, dest);
        case 4:
          return decodeAs<std::uint32_t, std::uint32_t>(p, count, dest);
        default:
          return decodeAs<std::uint64_t, std::uint64_t>(p, count, dest);
      }
  }
}

// Array names in files since VTK 4.2 escape spaces and other awkward bytes as %XX.
constexpr std::size_t kEscapeDigits = 2;
constexpr int kEscapeBase = 16;
std::string decodeName(std::string_view raw) {
  std::string out;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    unsigned value = 0;
    if (raw[i] == '%' && i + kEscapeDigits < raw.size()) {
      const char* digits = raw.data() + i + 1;
      const auto [ptr, ec] = std::from_chars(digits, digits + kEscapeDigits, value, kEscapeBase);
      if (ec == std::errc() && ptr == digits + kEscapeDigits) {
        out += static_cast<char>(value);
        i += kEscapeDigits;
        continue;
      }
    }
    out += raw[i];
  }
  return out;
}

// The file as a stream of whitespace-separated tokens that knows its line number.
class Cursor {
 public:
  explicit Cursor(std::string_view text)
      : begin_(text.data()), p_(text.data()), end_(text.data() + text.size()) {}

  std::size_t line() const { return line_; }
  // The line of the last token read: where a file that ends too early last said something.
  std::size_t lastTokenLine() const { return tokenLine_; }
  std::size_t offset() const { return static_cast<std::size_t>(p_ - begin_); }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
  const unsigned char* bytes() const { return reinterpret_cast<const unsigned char*>(p_); }

  // The next token, across line ends; empty at the end of the file.
  std::string_view token() {
    while (p_ != end_ && isSpace(*p_)) {
      if (*p_ == '\n') ++line_;
      ++p_;
    }
    return word();
  }
  // The next token on this line; empty at its end.
  std::string_view lineToken() {
    while (p_ != end_ && *p_ != '\n' && isSpace(*p_)) ++p_;
    return word();
  }
  // The rest of this line without its line end, which is consumed.
  std::string_view restOfLine() {
    const char* start = p_;
    while (p_ != end_ && *p_ != '\n') ++p_;
    std::string_view text(start, static_cast<std::size_t>(p_ - start));
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    if (p_ != end_) {
      ++p_;
      ++line_;
    }
    return text;
  }
  bool atEnd() const { return p_ == end_; }
  // Steps over a binary payload; its stray newline bytes still count, so later line numbers
  // match what `grep -an` shows.
  void skipBytes(std::size_t n) {
    line_ += static_cast<std::size_t>(std::count(p_, p_ + n, '\n'));
    p_ += n;
  }

 private:
  std::string_view word() {
    const char* start = p_;
    while (p_ != end_ && !isSpace(*p_)) ++p_;
    if (p_ != start) tokenLine_ = line_;
    return {start, static_cast<std::size_t>(p_ - start)};
  }

  const char* begin_;
  const char* p_;
  const char* end_;
  std::size_t line_ = 1;
  std::size_t tokenLine_ = 1;
};

enum class Dataset {
  StructuredPoints,
  StructuredGrid,
  RectilinearGrid,
  PolyData,
  UnstructuredGrid
};

struct DatasetInfo {
  std::string_view name;
  Dataset kind;
  std::vector<std::string_view> keywords;  // its geometry sections
};

const std::vector<DatasetInfo>& datasets() {
  static const std::vector<DatasetInfo> all = {
      {"STRUCTURED_POINTS",
       Dataset::StructuredPoints,
       {"DIMENSIONS", "SPACING", "ASPECT_RATIO", "ORIGIN"}},
      {"STRUCTURED_GRID", Dataset::StructuredGrid, {"DIMENSIONS", "POINTS"}},
      {"RECTILINEAR_GRID",
       Dataset::RectilinearGrid,
       {"DIMENSIONS", "X_COORDINATES", "Y_COORDINATES", "Z_COORDINATES"}},
      {"POLYDATA",
       Dataset::PolyData,
       {"POINTS", "VERTICES", "LINES", "POLYGONS", "TRIANGLE_STRIPS"}},
      {"UNSTRUCTURED_GRID", Dataset::UnstructuredGrid, {"POINTS", "CELLS", "CELL_TYPES"}},
  };
  return all;
}

constexpr auto kAttributeKeywords = std::to_array<std::string_view>(
    {"SCALARS", "COLOR_SCALARS", "LOOKUP_TABLE", "VECTORS", "NORMALS", "TEXTURE_COORDINATES",
     "TENSORS", "TENSORS6", "GLOBAL_IDS", "PEDIGREE_IDS", "EDGE_FLAGS", "FIELD", "METADATA",
     "POINT_DATA", "CELL_DATA"});

// A point array seen in the file, for selection and for the message that lists them.
struct PointArray {
  std::string keyword;
  std::string name;
  std::uint64_t components = 0;
  std::size_t line = 0;
};

enum class Section { Geometry, PointData, CellData };

// One array payload being read: how messages name it and how big it must be.
struct Payload {
  std::string what;  // "VECTORS 'velocity'"
  std::size_t line;  // of its keyword
  std::string size;  // "POINT_DATA 12 x 3 components"
};

class Parser {
 public:
  Parser(const std::filesystem::path& path, std::string_view text, const VtkSettings& settings,
         bool load)
      : file_(path.string()), c_(text), settings_(settings), load_(load) {}

  FieldFrame parse() {
    parseHeader();
    for (;;) {
      const std::string_view token = c_.token();
      if (token.empty()) break;
      keyword(upper(token), token);
    }
    return finish();
  }

 private:
  [[noreturn]] void fail(std::size_t line, const std::string& what) const {
    throw DataError(file_ + ":" + std::to_string(line) + ": " + what);
  }
  [[noreturn]] void failFile(const std::string& what) const {
    throw DataError(file_ + ": " + what);
  }

  void parseHeader() {
    const std::string_view version = c_.restOfLine();
    if (version.size() < kMagic.size() || !iequals(version.substr(0, kMagic.size()), kMagic))
      fail(kVersionLine, "not a VTK legacy file: the first line is '" + quote(version) +
                             "'; expected '# vtk DataFile Version x.y'");
    c_.restOfLine();  // the title: free text
    const std::string_view encoding = trim(c_.restOfLine());
    if (iequals(encoding, "ASCII"))
      binary_ = false;
    else if (iequals(encoding, "BINARY"))
      binary_ = true;
    else
      fail(kEncodingLine, "file type '" + quote(encoding) + "'; allowed: ASCII, BINARY");

    const std::string_view token = c_.token();
    const std::size_t line = c_.line();
    if (token.empty()) failFile("the file ends after its header; expected DATASET type");
    if (!iequals(token, "DATASET"))
      fail(line, "'" + quote(token) +
                     "' where DATASET type was expected (only dataset files are "
                     "read, not bare FIELD files)");
    const std::string_view type = c_.lineToken();
    std::vector<std::string_view> names;
    for (const auto& d : datasets()) {
      names.push_back(d.name);
      if (iequals(type, d.name)) dataset_ = &d;
    }
    if (!dataset_)
      fail(line, "unknown dataset type '" + quote(type) + "'; allowed: " + join(names));
    endParams(line, "DATASET");
  }

  // Keyword parameters sit on the keyword's line; in BINARY files the payload starts after it.
  void endParams(std::size_t line, std::string_view keyword) {
    const std::string_view extra = c_.lineToken();
    if (!extra.empty())
      fail(line,
           "unexpected '" + quote(extra) + "' after the parameters of " + std::string(keyword));
    if (binary_) c_.restOfLine();
  }

  std::string_view param(std::size_t line, std::string_view keyword, std::string_view usage) {
    const std::string_view token = c_.lineToken();
    if (token.empty())
      fail(line, std::string(keyword) + ": missing parameter; expected " + std::string(usage));
    return token;
  }

  std::uint64_t countParam(std::size_t line, std::string_view keyword, std::string_view usage,
                           std::uint64_t min, std::uint64_t max) {
    const std::string_view token = param(line, keyword, usage);
    std::int64_t value = 0;
    if (!parseInteger(token, value))
      fail(line, std::string(keyword) + ": '" + quote(token) + "' is not an integer; expected " +
                     std::string(usage));
    if (value < 0 || static_cast<std::uint64_t>(value) < min ||
        static_cast<std::uint64_t>(value) > max)
      fail(line, std::string(keyword) + ": " + quote(token) + "; allowed: " + std::to_string(min) +
                     " to " + std::to_string(max));
    return static_cast<std::uint64_t>(value);
  }

  double numberParam(std::size_t line, std::string_view keyword, std::string_view usage) {
    const std::string_view token = param(line, keyword, usage);
    double value = 0;
    if (!parseNumber(token, value) || !std::isfinite(value))
      fail(line, std::string(keyword) + ": '" + quote(token) +
                     "' is not a finite number; expected " + std::string(usage));
    return value;
  }

  const DataType& typeParam(std::size_t line, std::string_view what, std::string_view usage) {
    const std::string_view token = param(line, what, usage);
    for (const auto& t : kTypes)
      if (iequals(token, t.name)) return t;
    if (iequals(token, "string") || iequals(token, "utf8_string") || iequals(token, "variant"))
      fail(line, std::string(what) + ": " + std::string(token) +
                     " arrays are not supported; allowed: " + allowedTypes());
    fail(line, std::string(what) + ": unsupported data type '" + quote(token) +
                   "'; allowed: " + allowedTypes());
  }

  std::string nameParam(std::size_t line, std::string_view keyword, std::string_view usage) {
    return decodeName(param(line, keyword, usage));
  }

  // ---------------------------------------------------------------- keyword dispatch

  void keyword(const std::string& key, std::string_view raw) {
    const std::size_t line = c_.line();
    if (key == "POINT_DATA" || key == "CELL_DATA") return sectionStart(key, line);
    if (key == "FIELD") return field(line);
    if (key == "METADATA") return skipMetadata();
    if (section_ == Section::Geometry) {
      const auto& allowed = dataset_->keywords;
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end())
        return geometry(key, line);
      std::vector<std::string_view> list = allowed;
      for (const auto k : {"FIELD", "METADATA", "POINT_DATA", "CELL_DATA"}) list.push_back(k);
      fail(line, "unexpected '" + quote(raw) + "' in DATASET " + std::string(dataset_->name) +
                     "; allowed: " + join(list) + strayNumberHint(raw));
    }
    if (std::find(kAttributeKeywords.begin(), kAttributeKeywords.end(), key) ==
        kAttributeKeywords.end())
      fail(line, "unexpected '" + quote(raw) + "' in " +
                     (section_ == Section::PointData ? "POINT_DATA" : "CELL_DATA") +
                     "; allowed: " + join(kAttributeKeywords) + strayNumberHint(raw));
    attribute(key, line);
  }

  // A number where a keyword belongs: the section before holds more values than it declares.
  static std::string strayNumberHint(std::string_view raw) {
    return looksNumeric(raw) ? " (a number here means the section before has more values than "
                               "its count says)"
                             : "";
  }

  // ---------------------------------------------------------------- geometry

  void geometry(const std::string& key, std::size_t line) {
    if (key == "DIMENSIONS") return dimensions(line);
    if (key == "SPACING" || key == "ASPECT_RATIO") {
      const std::string usage = key + " sx sy sz";
      for (int a = 0; a < kAxes; ++a) {
        spacing_[a] = numberParam(line, key, usage);
        if (spacing_[a] <= 0)
          fail(line, key + ": " + formatNumber(spacing_[a]) + "; allowed: > 0 on every axis");
      }
      return endParams(line, key);
    }
    if (key == "ORIGIN") {
      for (int a = 0; a < kAxes; ++a) origin_[a] = numberParam(line, key, "ORIGIN x y z");
      return endParams(line, key);
    }
    if (key == "POINTS") return points(line);
    if (key == "X_COORDINATES" || key == "Y_COORDINATES" || key == "Z_COORDINATES")
      return coordinates(key, line);
    if (key == "CELL_TYPES") {
      const std::uint64_t n = countParam(line, key, "CELL_TYPES n", 0, kMaxCount);
      endParams(line, key);
      return values({key, line, "CELL_TYPES " + std::to_string(n)}, kIntType, n, nullptr);
    }
    cells(key, line);  // CELLS, VERTICES, LINES, POLYGONS, TRIANGLE_STRIPS
  }

  void dimensions(std::size_t line) {
    std::uint64_t product = 1;
    std::string text;
    for (int a = 0; a < kAxes; ++a) {
      const std::string_view token = param(line, "DIMENSIONS", "DIMENSIONS nx ny nz");
      std::int64_t n = 0;
      if (!parseInteger(token, n))
        fail(line,
             "DIMENSIONS: '" + quote(token) + "' is not an integer; expected DIMENSIONS nx ny nz");
      if (n < 1 || n > INT_MAX)
        fail(line, "DIMENSIONS: " + std::to_string(n) + "; allowed: 1 to " +
                       std::to_string(INT_MAX) + " on every axis");
      dims_[a] = static_cast<int>(n);
      if (a) text += ' ';
      text += std::to_string(n);
      // Each factor is below 2^31, so the running product (capped at 2^31) cannot wrap.
      product = std::min(product * static_cast<std::uint64_t>(n), kMaxPoints + 1);
    }
    if (product > kMaxPoints)
      fail(line, "DIMENSIONS " + text + " make more than " + std::to_string(kMaxPoints) +
                     " points; allowed: at most " + std::to_string(kMaxPoints) + " (2^31)");
    haveDims_ = true;
    dimsText_ = text;
    dimsLine_ = line;
    endParams(line, "DIMENSIONS");
  }

  void points(std::size_t line) {
    if (havePoints_)
      fail(line,
           "a second POINTS section (the first is on line " + std::to_string(pointsLine_) + ")");
    const std::uint64_t n = countParam(line, "POINTS", "POINTS n type", 0, kMaxPoints);
    const DataType& type = typeParam(line, "POINTS", "POINTS n type");
    endParams(line, "POINTS");
    float* dest = nullptr;
    if (load_ && fits(type, n * kVectorComponents)) {
      static_assert(sizeof(glm::vec3) == kVectorComponents * sizeof(float));
      positions_.resize(n);
      dest = reinterpret_cast<float*>(positions_.data());
    }
    values({"POINTS", line, "POINTS " + std::to_string(n) + " x 3 coordinates"}, type,
           n * kVectorComponents, dest);
    havePoints_ = true;
    pointCount_ = n;
    pointsLine_ = line;
  }

  void coordinates(const std::string& key, std::size_t line) {
    const int axis = key[0] - 'X';
    const std::string usage = key + " n type";
    const std::uint64_t n = countParam(line, key, usage, 1, INT_MAX);
    const DataType& type = typeParam(line, key, usage);
    endParams(line, key);
    const bool keep = load_ && fits(type, n);
    coords_[axis].assign(keep ? n : 0, 0.0f);
    values({key, line, key + " " + std::to_string(n)}, type, n,
           keep ? coords_[axis].data() : nullptr);
    coordCount_[axis] = n;
    coordLine_[axis] = line;
  }

  void cells(const std::string& key, std::size_t line) {
    const std::string usage = key + " n size";
    const std::uint64_t n = countParam(line, key, usage, 0, kMaxCount);
    const std::uint64_t size = countParam(line, key, usage, 0, kMaxCount);
    endParams(line, key);
    // Files of version 5 and later give the cells as OFFSETS (n of them) and CONNECTIVITY
    // (size); older ones as `size` ints, each cell its point count then its point ids.
    const Cursor before = c_;
    if (!iequals(c_.token(), "OFFSETS")) {
      c_ = before;
      return values({key, line, key + " " + std::to_string(n) + " " + std::to_string(size)},
                    kIntType, size, nullptr);
    }
    const std::size_t offsetsLine = c_.line();
    const DataType& offsetsType = typeParam(offsetsLine, "OFFSETS", "OFFSETS type");
    endParams(offsetsLine, "OFFSETS");
    values({"OFFSETS", offsetsLine, key + " " + std::to_string(n) + " offsets"}, offsetsType, n,
           nullptr);
    const std::string_view next = c_.token();
    const std::size_t connLine = c_.line();
    if (!iequals(next, "CONNECTIVITY"))
      fail(connLine, "'" + quote(next) +
                         "' where CONNECTIVITY type was expected after the "
                         "OFFSETS of " +
                         key + " (line " + std::to_string(line) + ")");
    const DataType& connType = typeParam(connLine, "CONNECTIVITY", "CONNECTIVITY type");
    endParams(connLine, "CONNECTIVITY");
    values({"CONNECTIVITY", connLine, key + " connectivity of " + std::to_string(size)}, connType,
           size, nullptr);
  }

  // The point count the geometry implies, checked for consistency once it is complete.
  std::uint64_t geometryPoints(std::size_t line) {
    const std::string dataset(dataset_->name);
    const auto dimsProduct = [&] {
      return static_cast<std::uint64_t>(dims_.x) * static_cast<std::uint64_t>(dims_.y) *
             static_cast<std::uint64_t>(dims_.z);
    };
    switch (dataset_->kind) {
      case Dataset::StructuredPoints:
        if (!haveDims_) fail(line, dataset + " without DIMENSIONS before the point data");
        return dimsProduct();
      case Dataset::StructuredGrid:
        if (!haveDims_) fail(line, dataset + " without DIMENSIONS before the point data");
        if (!havePoints_) fail(line, dataset + " without POINTS before the point data");
        if (pointCount_ != dimsProduct())
          fail(pointsLine_, "POINTS " + std::to_string(pointCount_) + ", but DIMENSIONS " +
                                dimsText_ + " (line " + std::to_string(dimsLine_) + ") make " +
                                std::to_string(dimsProduct()) + " points");
        return pointCount_;
      case Dataset::RectilinearGrid: {
        if (!haveDims_) fail(line, dataset + " without DIMENSIONS before the point data");
        for (int a = 0; a < kAxes; ++a) {
          const std::string axis(1, static_cast<char>('X' + a));
          if (!coordLine_[a])
            fail(line, dataset + " without " + axis + "_COORDINATES before the point data");
          if (coordCount_[a] != static_cast<std::uint64_t>(dims_[a]))
            fail(coordLine_[a], axis + "_COORDINATES " + std::to_string(coordCount_[a]) +
                                    ", but DIMENSIONS " + dimsText_ + " (line " +
                                    std::to_string(dimsLine_) + ") has " +
                                    std::to_string(dims_[a]) + " along " + axis);
        }
        return dimsProduct();
      }
      case Dataset::PolyData:
      case Dataset::UnstructuredGrid:
        if (!havePoints_) fail(line, dataset + " without POINTS before the point data");
        return pointCount_;
    }
    return 0;
  }

  std::string geometryText() const {
    if (dataset_->kind == Dataset::PolyData || dataset_->kind == Dataset::UnstructuredGrid ||
        (dataset_->kind == Dataset::StructuredGrid && !haveDims_))
      return "POINTS " + std::to_string(pointCount_) + " (line " + std::to_string(pointsLine_) +
             ")";
    return "DIMENSIONS " + dimsText_ + " (line " + std::to_string(dimsLine_) + ") make " +
           std::to_string(expectedPoints_) + " points";
  }

  // ---------------------------------------------------------------- attributes

  void sectionStart(const std::string& key, std::size_t line) {
    const std::string usage = key + " n";
    if (key == "POINT_DATA") {
      const std::uint64_t n = countParam(line, key, usage, 0, kMaxCount);
      endParams(line, key);
      if (!geometryDone_) {
        expectedPoints_ = geometryPoints(line);
        geometryDone_ = true;
      }
      if (n != expectedPoints_)
        fail(line, "POINT_DATA " + std::to_string(n) + ", but " + geometryText() +
                       "; the two must agree");
      section_ = Section::PointData;
      sectionCount_ = n;
      sawPointData_ = true;
      pointDataLine_ = line;
      return;
    }
    const std::uint64_t n = countParam(line, key, usage, 0, kMaxCount);
    endParams(line, key);
    section_ = Section::CellData;
    sectionCount_ = n;
  }

  std::string sectionText(std::uint64_t components) const {
    return std::string(section_ == Section::PointData ? "POINT_DATA " : "CELL_DATA ") +
           std::to_string(sectionCount_) + " x " + std::to_string(components) +
           (components == 1 ? " component" : " components");
  }

  void attribute(const std::string& key, std::size_t line) {
    if (key == "SCALARS") {
      const std::string_view usage = "SCALARS name type [components]";
      const std::string name = nameParam(line, key, usage);
      const DataType& type = typeParam(line, "SCALARS '" + name + "'", usage);
      const std::string_view comps = c_.lineToken();
      std::uint64_t components = 1;
      if (!comps.empty()) {
        std::int64_t value = 0;
        if (!parseInteger(comps, value) || value < 1 ||
            static_cast<std::uint64_t>(value) > kMaxComponents)
          fail(line, "SCALARS '" + name + "': '" + quote(comps) +
                         "' components; allowed: an integer from 1 to " +
                         std::to_string(kMaxComponents));
        components = static_cast<std::uint64_t>(value);
      }
      endParams(line, key);
      // LOOKUP_TABLE name is required by the format but often left out by hand-written files.
      const Cursor before = c_;
      const std::string_view next = c_.token();
      if (iequals(next, "LOOKUP_TABLE")) {
        const std::size_t tableLine = c_.line();
        param(tableLine, "LOOKUP_TABLE", "LOOKUP_TABLE name");
        endParams(tableLine, "LOOKUP_TABLE");
      } else {
        c_ = before;
      }
      return array(key, name, components, type, line);
    }
    if (key == "VECTORS" || key == "NORMALS") {
      const std::string usage = key + " name type";
      const std::string name = nameParam(line, key, usage);
      const DataType& type = typeParam(line, key + " '" + name + "'", usage);
      endParams(line, key);
      return array(key, name, kVectorComponents, type, line);
    }
    if (key == "TEXTURE_COORDINATES") {
      const std::string_view usage = "TEXTURE_COORDINATES name dim type";
      const std::string name = nameParam(line, key, usage);
      const std::uint64_t dim = countParam(line, key, usage, 1, kVectorComponents);
      const DataType& type = typeParam(line, key + " '" + name + "'", usage);
      endParams(line, key);
      return array(key, name, dim, type, line);
    }
    if (key == "TENSORS" || key == "TENSORS6" || key == "GLOBAL_IDS" || key == "PEDIGREE_IDS" ||
        key == "EDGE_FLAGS") {
      const std::string usage = key + " name type";
      const std::string name = nameParam(line, key, usage);
      const DataType& type = typeParam(line, key + " '" + name + "'", usage);
      endParams(line, key);
      const std::uint64_t components = key == "TENSORS"    ? kTensorComponents
                                       : key == "TENSORS6" ? kSymmetricTensorComponents
                                                           : 1;
      return array(key, name, components, type, line);
    }
    if (key == "COLOR_SCALARS") {
      const std::string_view usage = "COLOR_SCALARS name components";
      const std::string name = nameParam(line, key, usage);
      const std::uint64_t components = countParam(line, key, usage, 1, kMaxComponents);
      endParams(line, key);
      return skipColors({key + " '" + name + "'", line, sectionText(components)},
                        sectionCount_ * components);
    }
    // LOOKUP_TABLE name size: a colour table of its own, RGBA entries.
    const std::string_view usage = "LOOKUP_TABLE name size";
    const std::string name = nameParam(line, key, usage);
    const std::uint64_t size = countParam(line, key, usage, 0, kMaxCount);
    endParams(line, key);
    skipColors({key + " '" + name + "'", line, std::to_string(size) + " RGBA entries"},
               size * kLookupTableComponents);
  }

  void skipColors(const Payload& payload, std::uint64_t count) {
    values(payload, binary_ ? kColorByte : kColorFloat, count, nullptr);
  }

  bool selects(const std::string& keyword, const std::string& name,
               std::uint64_t components) const {
    const auto wanted = static_cast<std::uint64_t>(settings_.components);
    if (!settings_.vectors.empty()) return name == settings_.vectors && components == wanted;
    if (wanted == kVectorComponents) return keyword == "VECTORS";
    return keyword == "SCALARS" && components == 1;
  }

  // A point or cell array: the chosen one fills FieldFrame::values, other one-component point
  // scalars fill FieldFrame::scalars, the rest is skipped.
  void array(const std::string& keyword, const std::string& name, std::uint64_t components,
             const DataType& type, std::size_t line) {
    const Payload payload{keyword + " '" + name + "'", line, sectionText(components)};
    const std::uint64_t count = sectionCount_ * components;
    float* dest = nullptr;
    const bool keep = load_ && fits(type, count);
    if (section_ == Section::PointData) {
      pointArrays_.push_back({keyword, name, components, line});
      if (!selected_ && selects(keyword, name, components)) {
        selected_ = true;
        if (keep) {
          values_.resize(count);
          dest = values_.data();
        }
      } else if (components == 1 && (keyword == "SCALARS" || keyword == "FIELD") && keep) {
        scalars_.push_back({name, std::vector<float>(count)});
        dest = scalars_.back().values.data();
      }
    }
    values(payload, type, count, dest);
  }

  // FIELD name n: n arrays, each "name components tuples type" and its payload. In POINT_DATA
  // an array with one tuple per point is a point array like any other.
  void field(std::size_t line) {
    const std::string_view usage = "FIELD name arrays";
    param(line, "FIELD", usage);
    const std::uint64_t arrays = countParam(line, "FIELD", usage, 0, kMaxCount);
    endParams(line, "FIELD");
    for (std::uint64_t i = 0; i < arrays;) {
      const std::string_view token = c_.token();
      const std::size_t arrayLine = c_.line();
      if (token.empty())
        fail(c_.lastTokenLine(), "the file ends after " + std::to_string(i) + " of the " +
                                     std::to_string(arrays) + " arrays of FIELD (line " +
                                     std::to_string(line) + ")");
      if (iequals(token, "METADATA")) {
        skipMetadata();
        continue;
      }
      ++i;
      if (token == "NULL_ARRAY") continue;
      const std::string name = decodeName(token);
      const std::string what = "FIELD array '" + name + "'";
      const std::string_view arrayUsage = "name components tuples type";
      const std::uint64_t components = countParam(arrayLine, what, arrayUsage, 1, kMaxComponents);
      const std::uint64_t tuples = countParam(arrayLine, what, arrayUsage, 0, kMaxCount);
      const DataType& type = typeParam(arrayLine, what, arrayUsage);
      endParams(arrayLine, what);
      if (section_ != Section::Geometry && tuples == sectionCount_) {
        array("FIELD", name, components, type, arrayLine);
      } else {
        values({what, arrayLine,
                std::to_string(tuples) + " tuples x " + std::to_string(components) + " components"},
               type, tuples * components, nullptr);
      }
    }
  }

  // METADATA (VTK 8 and later): text lines up to the next blank one.
  void skipMetadata() {
    c_.restOfLine();
    while (!c_.atEnd() && !trim(c_.restOfLine()).empty()) {
    }
  }

  // ---------------------------------------------------------------- payloads

  // Whether `count` values can still be in the file. Arrays are only allocated when they can,
  // so a corrupt count fails as a truncated file instead of a gigabyte allocation; the payload
  // is then skipped, which reports the truncation.
  bool fits(const DataType& type, std::uint64_t count) const {
    if (binary_)
      return type.kind == TypeKind::Bit
                 ? (count + kBitsPerByte - 1) / kBitsPerByte <= c_.remaining()
                 : count <= c_.remaining() / type.bytes;
    return count <= c_.remaining() / kMinAsciiValueBytes + 1;
  }

  void values(const Payload& payload, const DataType& type, std::uint64_t count, float* dest) {
    if (binary_)
      binaryValues(payload, type, count, dest);
    else
      asciiValues(payload, count, dest);
  }

  void asciiValues(const Payload& payload, std::uint64_t count, float* dest) {
    for (std::uint64_t i = 0; i < count; ++i) {
      const std::string_view token = c_.token();
      if (token.empty())
        fail(c_.lastTokenLine(), payload.what + " (line " + std::to_string(payload.line) +
                                     "): the file ends after " + std::to_string(i) + " of " +
                                     std::to_string(count) + " values (" + payload.size + ")");
      double value = 0;
      const bool ok = dest ? parseNumber(token, value) : looksNumeric(token);
      if (!ok)
        fail(c_.line(), "'" + quote(token) + "' is not a number: " + payload.what + " (line " +
                            std::to_string(payload.line) + ") needs " + std::to_string(count) +
                            " values (" + payload.size + "), this is value " +
                            std::to_string(i + 1));
      if (dest) dest[i] = static_cast<float>(value);
    }
  }

  void binaryValues(const Payload& payload, const DataType& type, std::uint64_t count,
                    float* dest) {
    const std::uint64_t bytes =
        type.kind == TypeKind::Bit ? (count + kBitsPerByte - 1) / kBitsPerByte : count * type.bytes;
    if (bytes > c_.remaining())
      fail(payload.line, payload.what + ": the file ends " + std::to_string(c_.remaining()) +
                             " bytes into its " + std::to_string(bytes) + " bytes of " +
                             std::string(type.name) + " data (" + payload.size + "), at byte " +
                             std::to_string(c_.offset() + c_.remaining()));
    if (dest) decodeBinary(c_.bytes(), type, count, dest);
    c_.skipBytes(static_cast<std::size_t>(bytes));
  }

  // ---------------------------------------------------------------- result

  std::string arrayList() const {
    if (pointArrays_.empty())
      return "POINT_DATA (line " + std::to_string(pointDataLine_) + ") has no arrays";
    std::string out = "point arrays present: ";
    for (std::size_t i = 0; i < pointArrays_.size(); ++i) {
      const auto& a = pointArrays_[i];
      if (i) out += ", ";
      out += a.keyword + " '" + a.name + "' (" + std::to_string(a.components) +
             (a.components == 1 ? " component" : " components") + ", line " +
             std::to_string(a.line) + ")";
    }
    return out;
  }

  FieldFrame finish() {
    if (!sawPointData_)
      failFile(
          "no POINT_DATA: the file has no per-point arrays; expected POINT_DATA n followed "
          "by VECTORS or SCALARS");
    const auto wanted = static_cast<std::uint64_t>(settings_.components);
    if (!selected_) {
      if (!settings_.vectors.empty()) {
        for (const auto& a : pointArrays_)
          if (a.name == settings_.vectors)
            fail(a.line, a.keyword + " '" + a.name + "' has " + std::to_string(a.components) +
                             (a.components == 1 ? " component" : " components") +
                             "; components = " + std::to_string(wanted) + " needs an array of " +
                             std::to_string(wanted));
        failFile("no point array named '" + settings_.vectors + "'; " + arrayList());
      }
      failFile(std::string(wanted == kVectorComponents ? "no VECTORS array"
                                                       : "no one-component SCALARS array") +
               " in the point data; " + arrayList() + "; name one with vectors = \"...\"");
    }
    FieldFrame frame;
    frame.components = settings_.components;
    if (!load_) return frame;
    switch (dataset_->kind) {
      case Dataset::StructuredPoints:
        frame.grid = GridGeometry{dims_, origin_, spacing_};
        break;
      case Dataset::RectilinearGrid:
        frame.positions.reserve(expectedPoints_);
        for (int k = 0; k < dims_.z; ++k)
          for (int j = 0; j < dims_.y; ++j)
            for (int i = 0; i < dims_.x; ++i)
              frame.positions.emplace_back(coords_[0][i], coords_[1][j], coords_[2][k]);
        break;
      default:
        frame.positions = std::move(positions_);
    }
    frame.values = std::move(values_);
    frame.scalars = std::move(scalars_);
    return frame;
  }

  std::string file_;
  Cursor c_;
  const VtkSettings& settings_;
  bool load_;
  bool binary_ = false;
  const DatasetInfo* dataset_ = nullptr;

  glm::ivec3 dims_{0};
  glm::dvec3 spacing_{1.0};
  glm::dvec3 origin_{0.0};
  bool haveDims_ = false;
  std::string dimsText_;
  std::size_t dimsLine_ = 0;
  bool havePoints_ = false;
  std::uint64_t pointCount_ = 0;
  std::size_t pointsLine_ = 0;
  std::vector<glm::vec3> positions_;
  std::vector<float> coords_[kAxes];
  std::uint64_t coordCount_[kAxes] = {};
  std::size_t coordLine_[kAxes] = {};
  bool geometryDone_ = false;
  std::uint64_t expectedPoints_ = 0;

  Section section_ = Section::Geometry;
  std::uint64_t sectionCount_ = 0;
  bool sawPointData_ = false;
  std::size_t pointDataLine_ = 0;
  std::vector<PointArray> pointArrays_;
  bool selected_ = false;
  std::vector<float> values_;
  std::vector<NamedScalar> scalars_;
};

FieldFrame parseVtkFile(const std::filesystem::path& path, const VtkSettings& settings, bool load) {
  const FileBuffer buffer = readWholeFile(path);
  return Parser(path, buffer.view(), settings, load).parse();
}

class VtkReader final : public FieldReader {
 public:
  explicit VtkReader(const VtkSettings& settings) : settings_(settings), series_(settings.file) {
    if (settings.components != 1 && settings.components != static_cast<int>(kVectorComponents))
      throw DataError(series_.name() + ": components = " + std::to_string(settings.components) +
                      "; allowed: 1 (a scalar field) or 3 (vectors)");
    parseVtkFile(series_.path(0), settings_, /*load=*/false);
  }

  std::size_t timestepCount() const override { return series_.count(); }

  FieldFrame read(std::size_t timestep) const override {
    if (timestep >= series_.count())
      throw DataError(series_.name() + ": timestep " + std::to_string(timestep) +
                      " does not exist; the series has " + std::to_string(series_.count()));
    return parseVtkFile(series_.path(timestep), settings_, /*load=*/true);
  }

 private:
  VtkSettings settings_;
  FileSeries series_;
};

}  // namespace

std::unique_ptr<FieldReader> openVtkReader(const VtkSettings& settings) {
  return std::make_unique<VtkReader>(settings);
}

}  // namespace gt::scene
