// NumPy .npy arrays (scene/npy_reader.h). The header is a Python dict literal; it is parsed as
// one (strings in either quote, trailing commas, any key order, Python 2's 123L), not matched
// with patterns, so whatever np.save wrote is read and anything else gets a message saying
// where the header went wrong. Every file of a series is checked when the reader is opened.
#include "scene/npy_reader.h"

#include <array>
#include <climits>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "scene/binary_input.h"
#include "scene/file_series.h"

namespace gt::scene {
namespace {

using binary::checkedAdd;
using binary::checkedMul;
using binary::InputFile;
using binary::SampleFormat;

// The format's magic string, then a major and a minor version byte (NEP 1).
constexpr std::string_view kMagic = "\x93NUMPY";
constexpr std::size_t kVersionBytes = 2;
constexpr unsigned kMaxMajorVersion = 3;  // 1.0, 2.0 (4-byte length), 3.0 (UTF-8 header)
// Version 1.0 stores the header length in 2 little-endian bytes, 2.0 and 3.0 in 4.
constexpr std::size_t kShortLengthBytes = 2;
constexpr std::size_t kLongLengthBytes = 4;
// numpy itself refuses headers over 10000 bytes by default; a hundred times that is corruption.
constexpr std::uint64_t kMaxHeaderBytes = 1'000'000;
// Deeper nesting than a dict of tuples is never a .npy header; the bound keeps the recursive
// parser's stack small on garbage.
constexpr int kMaxNesting = 16;

// The grid axes (nz, ny, nx) of every grid shape, and the rank of a point table (N, 6).
constexpr std::size_t kGridAxes = 3;
constexpr std::size_t kTableRank = 2;
// Last-axis extents of the allowed shapes.
constexpr std::uint64_t kVectorAxis = 3;
constexpr std::uint64_t kTableColumns = 6;  // x, y, z, vx, vy, vz

// A Python literal, as far as .npy headers use them.
struct PyValue {
  enum class Kind { Str, Int, Bool, None, Tuple, List, Dict };
  Kind kind = Kind::None;
  std::string text;  // Str; Int: the digits as written, for messages
  std::uint64_t integer = 0;
  bool negative = false;          // Int
  bool boolean = false;           // Bool
  std::vector<PyValue> items;     // Tuple, List; Dict: the values
  std::vector<std::string> keys;  // Dict

  const PyValue* find(std::string_view key) const {
    // A repeated key keeps its last value, as in Python.
    for (std::size_t i = keys.size(); i-- > 0;)
      if (keys[i] == key) return &items[i];
    return nullptr;
  }
};

std::string kindName(const PyValue& v) {
  switch (v.kind) {
    case PyValue::Kind::Str:
      return "the string '" + v.text + "'";
    case PyValue::Kind::Int:
      return "the integer " + v.text;
    case PyValue::Kind::Bool:
      return v.boolean ? "True" : "False";
    case PyValue::Kind::None:
      return "None";
    case PyValue::Kind::Tuple:
      return "a tuple";
    case PyValue::Kind::List:
      return "a list";
    case PyValue::Kind::Dict:
      return "a dict";
  }
  return "?";
}

class HeaderParser {
 public:
  HeaderParser(std::string_view text, std::string file) : text_(text), file_(std::move(file)) {}

  PyValue parse() {
    PyValue v = value(0);
    skipSpace();
    if (pos_ != text_.size()) fail("unexpected text after the dictionary");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw DataError(file_ + ": malformed .npy header: " + what + " at character " +
                    std::to_string(pos_) + " of \"" + printable() + "\"");
  }
  std::string printable() const {
    std::string out;
    for (const char c : text_) {
      if (c == '\n') {
        out += "\\n";
      } else if (static_cast<unsigned char>(c) < ' ' || static_cast<unsigned char>(c) > '~') {
        out += '?';
      } else {
        out += c;
      }
    }
    return out;
  }
  void skipSpace() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t' ||
                                   text_[pos_] == '\n' || text_[pos_] == '\r'))
      ++pos_;
  }
  bool peek(char c) {
    skipSpace();
    return pos_ < text_.size() && text_[pos_] == c;
  }
  void expect(char c) {
    if (!peek(c)) fail(std::string("expected '") + c + "'");
    ++pos_;
  }

  PyValue value(int depth) {
    if (depth > kMaxNesting) fail("nested too deeply");
    skipSpace();
    if (pos_ >= text_.size()) fail("unexpected end");
    const char c = text_[pos_];
    if (c == '{') return dict(depth);
    if (c == '(') return sequence(depth, ')', PyValue::Kind::Tuple);
    if (c == '[') return sequence(depth, ']', PyValue::Kind::List);
    if (c == '\'' || c == '"') return string();
    if (c == '-' || c == '+' || (c >= '0' && c <= '9')) return integer();
    return word();
  }

  PyValue dict(int depth) {
    expect('{');
    PyValue d;
    d.kind = PyValue::Kind::Dict;
    while (!peek('}')) {
      skipSpace();
      if (pos_ >= text_.size() || (text_[pos_] != '\'' && text_[pos_] != '"'))
        fail("expected a string key");
      d.keys.push_back(string().text);
      expect(':');
      d.items.push_back(value(depth + 1));
      if (peek(',')) {
        ++pos_;
      } else if (!peek('}')) {
        fail("expected ',' or '}'");
      }
    }
    ++pos_;
    return d;
  }

  // A tuple or a list; "(x)" without a comma is just x, as in Python.
  PyValue sequence(int depth, char close, PyValue::Kind kind) {
    ++pos_;
    PyValue s;
    s.kind = kind;
    bool sawComma = false;
    while (!peek(close)) {
      s.items.push_back(value(depth + 1));
      if (peek(',')) {
        ++pos_;
        sawComma = true;
      } else if (!peek(close)) {
        fail(std::string("expected ',' or '") + close + "'");
      }
    }
    ++pos_;
    if (kind == PyValue::Kind::Tuple && s.items.size() == 1 && !sawComma)
      return std::move(s.items.front());
    return s;
  }

  PyValue string() {
    const char quote = text_[pos_++];
    PyValue s;
    s.kind = PyValue::Kind::Str;
    while (pos_ < text_.size() && text_[pos_] != quote) {
      if (text_[pos_] == '\\' && pos_ + 1 < text_.size()) ++pos_;
      s.text += text_[pos_++];
    }
    if (pos_ >= text_.size()) fail("unterminated string");
    ++pos_;
    return s;
  }

  PyValue integer() {
    PyValue v;
    v.kind = PyValue::Kind::Int;
    const std::size_t start = pos_;
    if (text_[pos_] == '-' || text_[pos_] == '+') v.negative = text_[pos_++] == '-';
    if (pos_ >= text_.size() || text_[pos_] < '0' || text_[pos_] > '9') fail("expected a digit");
    bool overflow = false;
    while (pos_ < text_.size() && text_[pos_] >= '0' && text_[pos_] <= '9') {
      const auto digit = static_cast<std::uint64_t>(text_[pos_++] - '0');
      const auto times = checkedMul(v.integer, 10);
      const auto next = times ? checkedAdd(*times, digit) : std::nullopt;
      if (!next) overflow = true;
      v.integer = next.value_or(0);
    }
    v.text = std::string(text_.substr(start, pos_ - start));
    if (overflow) fail("the integer " + v.text + " does not fit in 64 bits");
    if (pos_ < text_.size() && (text_[pos_] == 'L' || text_[pos_] == 'l')) ++pos_;  // Python 2
    return v;
  }

  PyValue word() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() &&
           ((text_[pos_] >= 'a' && text_[pos_] <= 'z') ||
            (text_[pos_] >= 'A' && text_[pos_] <= 'Z') || text_[pos_] == '_'))
      ++pos_;
    const std::string_view w = text_.substr(start, pos_ - start);
    PyValue v;
    if (w == "True" || w == "False") {
      v.kind = PyValue::Kind::Bool;
      v.boolean = w == "True";
    } else if (w == "None") {
      v.kind = PyValue::Kind::None;
    } else {
      pos_ = start;
      fail("unexpected character '" + std::string(1, text_[pos_]) + "'");
    }
    return v;
  }

  std::string_view text_;
  std::string file_;
  std::size_t pos_ = 0;
};

constexpr std::string_view kAllowedDtypes =
    "allowed: float32 or float64 in either byte order ('<f4', '>f4', '<f8', '>f8'; '=' or '|' "
    "for this machine's order)";

// What a dtype string is, in words, for the message that rejects it.
std::string dtypeWords(std::string_view descr) {
  std::string_view body = descr;
  if (!body.empty() && (body[0] == '<' || body[0] == '>' || body[0] == '=' || body[0] == '|'))
    body.remove_prefix(1);
  if (body.empty()) return "an empty type";
  const char kind = body[0];
  const std::string_view digits = body.substr(1);
  bool numeric = !digits.empty();
  std::uint64_t bytes = 0;
  for (const char c : digits) {
    if (c < '0' || c > '9' || bytes > UINT32_MAX) {
      numeric = false;
      break;
    }
    bytes = bytes * 10 + static_cast<std::uint64_t>(c - '0');
  }
  const std::string bits = numeric ? std::to_string(bytes * CHAR_BIT) : std::string();
  switch (kind) {
    case 'i':
      return numeric ? "int" + bits : "a signed integer";
    case 'u':
      return numeric ? "uint" + bits : "an unsigned integer";
    case 'f':
      return numeric ? "float" + bits : "a float";
    case 'c':
      return numeric ? "complex" + bits : "a complex number";
    case 'b':
    case '?':
      return "bool";
    case 'O':
      return "Python objects";
    case 'S':
    case 'a':
      return "byte strings";
    case 'U':
      return "unicode strings";
    case 'V':
      return "raw bytes (void)";
    case 'M':
      return "datetime64";
    case 'm':
      return "timedelta64";
    default:
      return "an unknown type";
  }
}

SampleFormat parseDtype(const std::string& file, const PyValue& descr) {
  if (descr.kind == PyValue::Kind::List)
    throw DataError(file + ": dtype is a structured type (a list of fields); " +
                    std::string(kAllowedDtypes));
  if (descr.kind != PyValue::Kind::Str)
    throw DataError(file + ": 'descr' is " + kindName(descr) + "; expected a dtype string, " +
                    std::string(kAllowedDtypes));
  std::string_view body = descr.text;
  ByteOrder order = binary::nativeByteOrder();
  if (!body.empty() && (body[0] == '<' || body[0] == '>')) {
    order = body[0] == '<' ? ByteOrder::Little : ByteOrder::Big;
    body.remove_prefix(1);
  } else if (!body.empty() && (body[0] == '=' || body[0] == '|')) {
    body.remove_prefix(1);
  }
  if (body == "f4") return SampleFormat::of(SampleType::Float32, order);
  if (body == "f8") return SampleFormat::of(SampleType::Float64, order);
  throw DataError(file + ": dtype '" + descr.text + "' (" + dtypeWords(descr.text) +
                  ") is not supported; " + std::string(kAllowedDtypes));
}

std::string shapeText(const std::vector<std::uint64_t>& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

enum class Layout { Grid, GridSteps, Table };

std::string allowedShapes(int components) {
  return components == 3
             ? "allowed with components = 3: (nz, ny, nx, 3) for one timestep, (nt, nz, ny, nx, "
               "3) for nt timesteps, or (N, 6) for N points x, y, z, vx, vy, vz"
             : "allowed with components = 1: (nz, ny, nx) for one timestep, or (nt, nz, ny, nx) "
               "for nt timesteps";
}

// One checked file.
struct NpyFile {
  SampleFormat format;
  bool fortran = false;
  std::vector<std::uint64_t> shape;
  Layout layout = Layout::Grid;
  std::uint64_t dataOffset = 0;
};

NpyFile openNpy(const std::filesystem::path& path, int components) {
  const InputFile file(path);
  const std::string& name = file.name();

  constexpr std::size_t kLongPrefix = kMagic.size() + kVersionBytes + kLongLengthBytes;
  std::array<unsigned char, kLongPrefix> prefix{};
  const std::size_t got = file.readSome(prefix.data(), prefix.size(), 0);
  if (got < kMagic.size() ||
      std::string_view(reinterpret_cast<const char*>(prefix.data()), kMagic.size()) != kMagic) {
    std::string found;
    constexpr std::string_view kHex = "0123456789abcdef";
    for (std::size_t i = 0; i < std::min(got, kMagic.size()); ++i)
      found += std::string("\\x") + kHex[prefix[i] / kHex.size()] + kHex[prefix[i] % kHex.size()];
    throw DataError(name + ": not a .npy file: it should start with the magic string \\x93NUMPY" +
                    (got == 0 ? std::string(", but it is empty") : ", but starts with " + found));
  }
  const unsigned major = prefix[kMagic.size()];
  const unsigned minor = prefix[kMagic.size() + 1];
  if (got < kMagic.size() + kVersionBytes || major < 1 || major > kMaxMajorVersion || minor != 0)
    throw DataError(name + ": .npy format version " +
                    (got < kMagic.size() + kVersionBytes
                         ? std::string("missing")
                         : std::to_string(major) + "." + std::to_string(minor)) +
                    "; supported: 1.0, 2.0 and 3.0");
  const std::size_t lengthBytes = major == 1 ? kShortLengthBytes : kLongLengthBytes;
  const std::size_t headerStart = kMagic.size() + kVersionBytes + lengthBytes;
  if (got < headerStart)
    throw DataError(name + ": " + std::to_string(file.size()) +
                    " bytes, too short for a .npy header");
  std::uint64_t headerBytes = 0;
  for (std::size_t i = 0; i < lengthBytes; ++i)  // little-endian
    headerBytes |= static_cast<std::uint64_t>(prefix[kMagic.size() + kVersionBytes + i])
                   << (CHAR_BIT * i);
  if (headerBytes > kMaxHeaderBytes)
    throw DataError(name + ": the .npy header claims " + std::to_string(headerBytes) +
                    " bytes; at most " + std::to_string(kMaxHeaderBytes) +
                    " are accepted (corrupt file?)");
  const std::uint64_t dataOffset = headerStart + headerBytes;
  if (dataOffset > file.size())
    throw DataError(name + ": truncated: the .npy header is " + std::to_string(headerBytes) +
                    " bytes long, but the file has only " + std::to_string(file.size()) +
                    " bytes in all");
  std::string text(static_cast<std::size_t>(headerBytes), '\0');
  file.readExact(text.data(), text.size(), headerStart);

  const PyValue header = HeaderParser(text, name).parse();
  if (header.kind != PyValue::Kind::Dict)
    throw DataError(name + ": the .npy header is " + kindName(header) + "; expected a dict");
  for (const char* key : {"descr", "fortran_order", "shape"})
    if (!header.find(key))
      throw DataError(name + ": the .npy header has no '" + key +
                      "'; it must hold 'descr', 'fortran_order' and 'shape'");

  NpyFile npy;
  npy.dataOffset = dataOffset;
  npy.format = parseDtype(name, *header.find("descr"));
  const PyValue& fortran = *header.find("fortran_order");
  if (fortran.kind != PyValue::Kind::Bool)
    throw DataError(name + ": 'fortran_order' is " + kindName(fortran) +
                    "; expected True or False");
  npy.fortran = fortran.boolean;
  const PyValue& shape = *header.find("shape");
  if (shape.kind != PyValue::Kind::Tuple)
    throw DataError(name + ": 'shape' is " + kindName(shape) + "; expected a tuple of integers");
  for (const PyValue& extent : shape.items) {
    if (extent.kind != PyValue::Kind::Int || extent.negative)
      throw DataError(name + ": 'shape' holds " + kindName(extent) +
                      "; expected non-negative integers");
    npy.shape.push_back(extent.integer);
  }

  const std::size_t rank = npy.shape.size();
  const std::uint64_t last = rank ? npy.shape.back() : 0;
  bool known = true;
  if (components == 3) {
    if (rank == kGridAxes + 1 && last == kVectorAxis) {
      npy.layout = Layout::Grid;
    } else if (rank == kGridAxes + 2 && last == kVectorAxis) {
      npy.layout = Layout::GridSteps;
    } else if (rank == kTableRank && last == kTableColumns) {
      npy.layout = Layout::Table;
    } else {
      known = false;
    }
  } else if (rank == kGridAxes) {
    npy.layout = Layout::Grid;
  } else if (rank == kGridAxes + 1) {
    npy.layout = Layout::GridSteps;
  } else {
    known = false;
  }
  const std::string shapeWords = "shape " + shapeText(npy.shape);
  if (!known) throw DataError(name + ": " + shapeWords + "; " + allowedShapes(components));
  for (const std::uint64_t extent : npy.shape)
    if (extent == 0)
      throw DataError(name + ": " + shapeWords + " is empty; every extent must be at least 1");
  const auto elements = binary::checkedProduct(npy.shape);
  const auto dataBytes = elements ? checkedMul(*elements, npy.format.size()) : std::nullopt;
  const auto fileBytes = dataBytes ? checkedAdd(*dataBytes, dataOffset) : std::nullopt;
  if (!fileBytes)
    throw DataError(name + ": " + shapeWords +
                    " overflows: its element count does not fit in 64 bits (corrupt header?)");

  if (npy.layout != Layout::Table) {
    // nz, ny, nx: the three axes before the vector axis (or the last three for scalars).
    const std::size_t z = npy.layout == Layout::GridSteps ? 1 : 0;
    for (std::size_t a = z; a < z + kGridAxes; ++a)
      if (npy.shape[a] > static_cast<std::uint64_t>(INT_MAX))
        throw DataError(name + ": " + shapeWords + ": extent " + std::to_string(npy.shape[a]) +
                        " exceeds the grid limit of " + std::to_string(INT_MAX) + " points");
    // A factor of the element count, which did not overflow, so neither can this.
    const std::uint64_t points = npy.shape[z] * npy.shape[z + 1] * npy.shape[z + 2];
    binary::checkFrameFits(name + ": " + shapeWords, points,
                           static_cast<std::uint64_t>(components));
  } else {
    binary::checkFrameFits(name + ": " + shapeWords, npy.shape[0], kTableColumns);
  }

  const std::string layoutWords = shapeWords + " of " + npy.format.name() + " needs " +
                                  std::to_string(*dataBytes) + " bytes after the " +
                                  std::to_string(dataOffset) + "-byte header, " +
                                  std::to_string(*fileBytes) + " in all";
  if (file.size() < *fileBytes)
    throw DataError(name + ": truncated: " + std::to_string(file.size()) +
                    " bytes, but the header's " + layoutWords);
  if (file.size() > *fileBytes)
    throw DataError(name + ": " + std::to_string(file.size()) + " bytes, " +
                    std::to_string(file.size() - *fileBytes) + " more than the header's " +
                    layoutWords + " (a header that disagrees with the data?)");
  return npy;
}

// The C-order linear index of a sub-array's elements while they arrive in Fortran order
// (first axis fastest): an odometer, so no division per element.
class FortranWalk {
 public:
  explicit FortranWalk(std::vector<std::uint64_t> dims)
      : dims_(std::move(dims)), strides_(dims_.size(), 1), at_(dims_.size(), 0) {
    for (std::size_t a = dims_.size() - 1; a-- > 0;) strides_[a] = strides_[a + 1] * dims_[a + 1];
  }
  std::uint64_t index() const { return linear_; }
  void next() {
    for (std::size_t a = 0; a < dims_.size(); ++a) {
      linear_ += strides_[a];
      if (++at_[a] < dims_[a]) return;
      linear_ -= dims_[a] * strides_[a];
      at_[a] = 0;
    }
  }

 private:
  std::vector<std::uint64_t> dims_, strides_, at_;
  std::uint64_t linear_ = 0;
};

class NpyReader final : public FieldReader {
 public:
  explicit NpyReader(const NpySettings& settings);

  std::size_t timestepCount() const override { return count_; }
  FieldFrame read(std::size_t timestep) const override;

 private:
  NpySettings settings_;
  FileSeries series_;
  std::vector<NpyFile> files_;
  std::uint64_t perFile_ = 1;  // timesteps in each file
  std::size_t count_ = 0;
};

NpyReader::NpyReader(const NpySettings& settings) : settings_(settings), series_(settings.file) {
  if (settings.components != 1 && settings.components != 3)
    throw DataError(series_.name() + ": components = " + std::to_string(settings.components) +
                    "; allowed: 1 (a scalar volume) or 3 (vectors)");
  files_.reserve(series_.count());
  for (std::size_t k = 0; k < series_.count(); ++k) {
    NpyFile npy = openNpy(series_.path(k), settings.components);
    if (!files_.empty()) {
      const NpyFile& first = files_.front();
      const bool sameShape = npy.layout == Layout::Table
                                 ? first.layout == Layout::Table
                                 : npy.layout == first.layout && npy.shape == first.shape;
      if (!sameShape)
        throw DataError(series_.path(k).string() + ": shape " + shapeText(npy.shape) + ", but " +
                        series_.path(0).string() + " has shape " + shapeText(first.shape) +
                        "; every file of the series must have the same shape" +
                        (first.layout == Layout::Table ? " (point tables: (N, 6))" : ""));
    }
    files_.push_back(std::move(npy));
  }
  perFile_ = files_.front().layout == Layout::GridSteps ? files_.front().shape.front() : 1;
  const auto total = checkedMul(perFile_, files_.size());
  if (!total || *total > static_cast<std::uint64_t>(SIZE_MAX))
    throw DataError(series_.name() + ": too many timesteps");
  count_ = static_cast<std::size_t>(*total);
}

FieldFrame NpyReader::read(std::size_t timestep) const {
  if (timestep >= count_)
    throw DataError(series_.name() + ": timestep " + std::to_string(timestep) +
                    " requested; the data has timesteps 0 to " + std::to_string(count_ - 1));
  const std::size_t fileIndex = static_cast<std::size_t>(timestep / perFile_);
  const std::uint64_t slot = timestep % perFile_;
  const NpyFile& npy = files_[fileIndex];
  const InputFile file(series_.path(fileIndex));
  const std::size_t item = npy.format.size();

  FieldFrame frame;
  frame.components = settings_.components;
  // The array of one timestep, without the time axis.
  std::vector<std::uint64_t> step(npy.shape.begin() + (npy.layout == Layout::GridSteps ? 1 : 0),
                                  npy.shape.end());
  const auto elements = static_cast<std::size_t>(*binary::checkedProduct(step));

  if (npy.layout == Layout::Table) {
    const auto points = static_cast<std::size_t>(step[0]);
    frame.positions.resize(points);
    frame.values.resize(points * kVectorAxis);
    // Element (i, c) of the table, c < 3 a coordinate, else a vector component.
    auto store = [&](std::uint64_t linear, float v) {
      const auto i = static_cast<std::size_t>(linear / kTableColumns);
      const auto c = static_cast<std::size_t>(linear % kTableColumns);
      if (c < kVectorAxis) {
        frame.positions[i][static_cast<glm::length_t>(c)] = v;
      } else {
        frame.values[i * kVectorAxis + c - kVectorAxis] = v;
      }
    };
    if (npy.fortran) {
      FortranWalk walk(step);
      binary::forEachSample(file, npy.dataOffset, elements, item, npy.format, [&](float v) {
        store(walk.index(), v);
        walk.next();
      });
    } else {
      std::uint64_t linear = 0;
      binary::forEachSample(file, npy.dataOffset, elements, item, npy.format,
                            [&](float v) { store(linear++, v); });
    }
    return frame;
  }

  const std::size_t z = npy.layout == Layout::GridSteps ? 1 : 0;
  frame.grid =
      GridGeometry{glm::ivec3(static_cast<int>(npy.shape[z + 2]),
                              static_cast<int>(npy.shape[z + 1]), static_cast<int>(npy.shape[z])),
                   settings_.origin, settings_.spacing};
  frame.values.resize(elements);
  if (!npy.fortran) {
    // C order: a timestep is one contiguous block, and its element order is the frame's.
    binary::readSamples(file, npy.dataOffset + slot * elements * item, elements, npy.format,
                        frame.values.data(), 1);
    return frame;
  }
  // Fortran order: the time axis is the fastest, so timestep `slot` is every perFile_-th
  // element from element `slot` on, and within it the z axis runs fastest.
  FortranWalk walk(step);
  binary::forEachSample(file, npy.dataOffset + slot * item, elements, perFile_ * item, npy.format,
                        [&](float v) {
                          frame.values[static_cast<std::size_t>(walk.index())] = v;
                          walk.next();
                        });
  return frame;
}

}  // namespace

std::unique_ptr<FieldReader> openNpyReader(const NpySettings& settings) {
  return std::make_unique<NpyReader>(settings);
}

}  // namespace gt::scene
