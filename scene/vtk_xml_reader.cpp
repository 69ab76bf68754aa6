// The XML VTK reader (scene/vtk_xml_reader.h).
//
// A file is read up to the `_` that opens its appended block (or to its end when it has none);
// pugixml parses that text in place, closed off by the two end tags the block would have been
// followed by, so it never sees the binary. Appended arrays are then read at their offsets with
// pread, inline ones decoded from the element's text. Both go through one ByteSource, so the
// header, compression and size checks are the same for every encoding.
#include "scene/vtk_xml_reader.h"

#include <lz4.h>
#include <lzma.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <glm/common.hpp>
#include <glm/vec3.hpp>
#include <pugixml.hpp>

#include "scene/binary_input.h"
#include "scene/file_series.h"

namespace gt::scene {
namespace {
namespace fs = std::filesystem;
using binary::checkedAdd;
using binary::checkedMul;
using binary::InputFile;

constexpr std::uint64_t kMaxPoints = binary::kMaxPointsPerTimestep;
// Components per tuple: VTK's own attributes have at most 9 (tensors); more is a corrupt file.
constexpr std::uint64_t kMaxComponents = 1024;
// The file is read in pieces of this size until the appended block's `_` turns up.
constexpr std::size_t kReadChunk = std::size_t{1} << 20;
constexpr std::string_view kAppendedTag = "<AppendedData";
// What pugixml is given after the text that precedes the appended block's `_`.
constexpr std::string_view kAppendedClose = "</AppendedData></VTKFile>";
constexpr int kAxes = 3;
constexpr std::size_t kExtentValues = 6;
constexpr std::size_t kDirectionValues = 9;
// .pvd times this close to evenly spaced (relative to the step) are a clock.
constexpr double kClockTolerance = 1e-6;

std::string plural(std::uint64_t n, std::string_view one, std::string_view many) {
  return std::to_string(n) + " " + std::string(n == 1 ? one : many);
}

// ------------------------------------------------------------------ the file and its XML

// One XML file: its XML text parsed in place, and the file itself for the appended block.
class XmlFile {
 public:
  explicit XmlFile(const fs::path& path) : name_(path.string()), file_(path) {
    readXmlPart();
    // Line starts before pugixml rewrites the buffer in place.
    lineStarts_.push_back(0);
    for (std::size_t i = 0; i < xmlLength_; ++i)
      if (text_[i] == '\n') lineStarts_.push_back(i + 1);
    const pugi::xml_parse_result result = doc_.load_buffer_inplace(
        text_.data(), text_.size(), pugi::parse_default, pugi::encoding_utf8);
    if (!result) {
      const auto offset = static_cast<std::size_t>(std::max<std::ptrdiff_t>(result.offset, 0));
      if (offset >= xmlLength_)
        throw DataError(where(xmlLength_) + ": XML syntax error: the file ends (" +
                        (appendedStart_ ? "at its appended block" : "at its end") +
                        ") inside an element that is never closed (" + result.description() + ")");
      throw DataError(where(offset) + ": XML syntax error: " + result.description());
    }
  }
  XmlFile(const XmlFile&) = delete;
  XmlFile& operator=(const XmlFile&) = delete;

  const std::string& name() const { return name_; }
  const InputFile& file() const { return file_; }
  const pugi::xml_document& doc() const { return doc_; }
  std::optional<std::uint64_t> appendedStart() const { return appendedStart_; }

  // "file:line:col" of a byte of the XML text.
  std::string where(std::size_t offset) const {
    const auto it = std::upper_bound(lineStarts_.begin(), lineStarts_.end(), offset);
    const std::size_t line = static_cast<std::size_t>(it - lineStarts_.begin());
    const std::size_t col = offset - *(it - 1) + 1;
    return name_ + ":" + std::to_string(line) + ":" + std::to_string(col);
  }
  std::string where(const pugi::xml_node& node) const {
    // pugixml gives an element's name; the element starts at its '<'.
    const std::ptrdiff_t name = node.offset_debug();
    const std::ptrdiff_t start = node.type() == pugi::node_element ? name - 1 : name;
    return where(static_cast<std::size_t>(std::max<std::ptrdiff_t>(start, 0)));
  }
  [[noreturn]] void fail(const pugi::xml_node& node, const std::string& what) const {
    throw DataError(where(node) + ": " + what);
  }

 private:
  void readXmlPart() {
    const std::uint64_t size = file_.size();
    std::size_t searchFrom = 0;
    std::optional<std::size_t> tag;
    bool searching = true;  // false once an <AppendedData> without '_' showed the XML goes on
    for (std::uint64_t pos = 0; pos < size;) {
      const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(kReadChunk, size - pos));
      const std::size_t old = text_.size();
      text_.resize(old + n);
      file_.readExact(text_.data() + old, n, pos);
      pos += n;
      if (!tag) {
        const std::size_t at = text_.find(kAppendedTag, searchFrom);
        if (at != std::string::npos)
          tag = at;
        else
          searchFrom = text_.size() >= kAppendedTag.size() ? text_.size() - kAppendedTag.size() : 0;
      }
      if (!tag || !searching) continue;
      const std::size_t close = text_.find('>', *tag);
      if (close == std::string::npos) continue;
      const std::size_t mark = text_.find_first_not_of(" \t\r\n", close + 1);
      if (mark == std::string::npos) continue;
      if (text_[mark] != '_') {  // no binary block: pugixml reads the whole file
        searching = false;
        continue;
      }
      xmlLength_ = mark;
      appendedStart_ = mark + 1;
      text_.resize(mark);
      text_ += kAppendedClose;
      return;
    }
    xmlLength_ = text_.size();
  }

  std::string name_;
  InputFile file_;
  std::string text_;
  std::size_t xmlLength_ = 0;
  std::vector<std::size_t> lineStarts_;
  std::optional<std::uint64_t> appendedStart_;
  pugi::xml_document doc_;
};

// ------------------------------------------------------------------ numbers in attributes

bool parseDouble(std::string_view token, double& out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  if (ptr != token.data() + token.size() || token.empty()) return false;
  if (ec == std::errc::result_out_of_range) {
    out = std::strtod(std::string(token).c_str(), nullptr);
    return true;
  }
  return ec == std::errc();
}

bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

// Whitespace-separated tokens of a text.
class Tokens {
 public:
  explicit Tokens(std::string_view text) : p_(text.data()), end_(text.data() + text.size()) {}
  std::string_view next() {
    while (p_ != end_ && isSpace(*p_)) ++p_;
    const char* start = p_;
    while (p_ != end_ && !isSpace(*p_)) ++p_;
    return {start, static_cast<std::size_t>(p_ - start)};
  }

 private:
  const char* p_;
  const char* end_;
};

std::vector<double> numbersAttr(const XmlFile& x, const pugi::xml_node& node, const char* attr,
                                std::size_t count, std::vector<double> fallback) {
  const pugi::xml_attribute a = node.attribute(attr);
  if (!a) return fallback;
  std::vector<double> out;
  Tokens tokens(a.value());
  for (std::string_view t = tokens.next(); !t.empty(); t = tokens.next()) {
    double v = 0;
    if (!parseDouble(t, v) || !std::isfinite(v) || out.size() == count)
      x.fail(node, std::string(node.name()) + " " + attr + "=\"" + a.value() + "\"; expected " +
                       std::to_string(count) + " finite numbers");
    out.push_back(v);
  }
  if (out.size() != count)
    x.fail(node, std::string(node.name()) + " " + attr + "=\"" + a.value() + "\"; expected " +
                     std::to_string(count) + " finite numbers");
  return out;
}

std::uint64_t countAttr(const XmlFile& x, const pugi::xml_node& node, const char* attr,
                        std::uint64_t max) {
  const pugi::xml_attribute a = node.attribute(attr);
  if (!a) x.fail(node, std::string(node.name()) + " has no " + attr + " attribute");
  std::uint64_t v = 0;
  const std::string_view s = a.value();
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() || v > max)
    x.fail(node, std::string(node.name()) + " " + attr + "=\"" + std::string(s) +
                     "\"; allowed: an integer from 0 to " + std::to_string(max));
  return v;
}

// ------------------------------------------------------------------ numeric types

enum class Kind { Signed, Unsigned, Float };
struct NumType {
  std::string_view name;
  Kind kind;
  std::size_t bytes;
};
constexpr NumType kTypes[] = {
    {"Int8", Kind::Signed, 1},     {"UInt8", Kind::Unsigned, 1},  {"Int16", Kind::Signed, 2},
    {"UInt16", Kind::Unsigned, 2}, {"Int32", Kind::Signed, 4},    {"UInt32", Kind::Unsigned, 4},
    {"Int64", Kind::Signed, 8},    {"UInt64", Kind::Unsigned, 8}, {"Float32", Kind::Float, 4},
    {"Float64", Kind::Float, 8},
};

const NumType* numType(std::string_view name) {
  for (const NumType& t : kTypes)
    if (t.name == name) return &t;
  return nullptr;
}

std::string typeNames() {
  std::string out;
  for (const NumType& t : kTypes) out += (out.empty() ? "" : ", ") + std::string(t.name);
  return out;
}

template <class U>
U load(const unsigned char* p, bool swap) {
  U v;
  std::memcpy(&v, p, sizeof v);
  if (swap) {
    if constexpr (sizeof(U) == 2) v = __builtin_bswap16(v);
    if constexpr (sizeof(U) == 4) v = __builtin_bswap32(v);
    if constexpr (sizeof(U) == 8) v = __builtin_bswap64(v);
  }
  return v;
}

template <class Raw, class Value, class Out>
void convertAs(const unsigned char* p, std::size_t count, bool swap, Out* out) {
  for (std::size_t i = 0; i < count; ++i)
    out[i] = static_cast<Out>(std::bit_cast<Value>(load<Raw>(p + i * sizeof(Raw), swap)));
}

template <class Out>
void convert(const unsigned char* p, const NumType& t, std::size_t count, bool swap, Out* out) {
  switch (t.kind) {
    case Kind::Float:
      if (t.bytes == 4) return convertAs<std::uint32_t, float>(p, count, swap, out);
      return convertAs<std::uint64_t, double>(p, count, swap, out);
    case Kind::Signed:
      switch (t.bytes) {
        case 1:
          return convertAs<std::uint8_t, std::int8_t>(p, count, swap, out);
        case 2:
          return convertAs<std::uint16_t, std::int16_t>(p, count, swap, out);
        case 4:
          return convertAs<std::uint32_t, std::int32_t>(p, count, swap, out);
        default:
          return convertAs<std::uint64_t, std::int64_t>(p, count, swap, out);
      }
    case Kind::Unsigned:
      switch (t.bytes) {
        case 1:
          return convertAs<std::uint8_t, std::uint8_t>(p, count, swap, out);
        case 2:
          return convertAs<std::uint16_t, std::uint16_t>(p, count, swap, out);
        case 4:
          return convertAs<std::uint32_t, std::uint32_t>(p, count, swap, out);
        default:
          return convertAs<std::uint64_t, std::uint64_t>(p, count, swap, out);
      }
  }
}

// ------------------------------------------------------------------ byte sources

// The bytes of one binary array, wherever they are: a range of the file (raw appended data) or
// base64 text (inline, or appended with encoding="base64").
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  // Copies up to n bytes to dst; fewer only where the data ends. Returns how many.
  virtual std::size_t read(unsigned char* dst, std::size_t n) = 0;
  // At most this many bytes are left: what sizes in headers are checked against.
  virtual std::uint64_t available() const = 0;
  // For messages: "the file" or "the base64 text".
  virtual std::string what() const = 0;
};

class FileBytes final : public ByteSource {
 public:
  FileBytes(const InputFile& file, std::uint64_t pos) : file_(file), pos_(pos) {}
  std::size_t read(unsigned char* dst, std::size_t n) override {
    const auto k = static_cast<std::size_t>(std::min<std::uint64_t>(n, available()));
    file_.readExact(dst, k, pos_);
    pos_ += k;
    return k;
  }
  std::uint64_t available() const override { return pos_ < file_.size() ? file_.size() - pos_ : 0; }
  std::string what() const override { return "raw appended data"; }

 private:
  const InputFile& file_;
  std::uint64_t pos_;
};

// Base64 decoded a group of four characters at a time. A group with '=' padding yields fewer
// bytes and may be followed by more groups: VTK encodes an array's header and its data as two
// base64 streams written back to back, and this reads them as the one byte sequence they encode.
class Base64Bytes final : public ByteSource {
 public:
  // Text in memory (an inline DataArray).
  explicit Base64Bytes(std::string_view text) : p_(text.data()), end_(text.data() + text.size()) {}
  // Text in the file from byte `pos` on (the appended block).
  Base64Bytes(const InputFile& file, std::uint64_t pos) : file_(&file), filePos_(pos) {}

  std::size_t read(unsigned char* dst, std::size_t n) override {
    std::size_t done = 0;
    while (done < n) {
      if (have_ == used_ && !decodeGroup()) break;
      const std::size_t k = std::min(n - done, have_ - used_);
      std::memcpy(dst + done, group_.data() + used_, k);
      used_ += k;
      done += k;
    }
    return done;
  }
  std::uint64_t available() const override {
    const std::uint64_t chars =
        static_cast<std::uint64_t>(end_ - p_) +
        (file_ != nullptr && filePos_ < file_->size() ? file_->size() - filePos_ : 0);
    return (chars / 4 + 1) * 3 + (have_ - used_);
  }
  std::string what() const override {
    return file_ != nullptr ? "base64 appended data" : "inline base64 data";
  }
  // The character that stopped decoding when it was not base64, for messages.
  std::optional<char> badChar() const { return bad_; }

 private:
  bool nextChar(char& c) {
    if (p_ == end_) {
      if (file_ == nullptr || filePos_ >= file_->size()) return false;
      const auto n =
          static_cast<std::size_t>(std::min<std::uint64_t>(kWindow, file_->size() - filePos_));
      window_.resize(n);
      file_->readExact(window_.data(), n, filePos_);
      filePos_ += n;
      p_ = window_.data();
      end_ = p_ + n;
    }
    c = *p_++;
    return true;
  }

  static int value(char c) {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  }

  bool decodeGroup() {
    std::array<char, 4> chars{};
    std::size_t n = 0;
    char c = 0;
    while (n < chars.size() && nextChar(c)) {
      if (isSpace(c)) continue;
      chars[n++] = c;
    }
    if (n < chars.size()) return false;  // the text ends (mid-group: cut short as well)
    std::array<int, 4> v{};
    for (std::size_t i = 0; i < chars.size(); ++i) {
      v[i] = value(chars[i]);
      const bool pad = chars[i] == '=' && i >= 2 && (i == 3 || chars[3] == '=');
      if (v[i] < 0 && !pad) {
        bad_ = chars[i];
        return false;
      }
      if (pad) v[i] = 0;
    }
    const std::uint32_t bits =
        (static_cast<std::uint32_t>(v[0]) << 18) | (static_cast<std::uint32_t>(v[1]) << 12) |
        (static_cast<std::uint32_t>(v[2]) << 6) | static_cast<std::uint32_t>(v[3]);
    group_ = {static_cast<unsigned char>(bits >> 16), static_cast<unsigned char>(bits >> 8),
              static_cast<unsigned char>(bits)};
    have_ = chars[2] == '=' ? 1 : chars[3] == '=' ? 2 : 3;
    used_ = 0;
    return true;
  }

  static constexpr std::size_t kWindow = std::size_t{1} << 16;
  const char* p_ = nullptr;
  const char* end_ = nullptr;
  const InputFile* file_ = nullptr;
  std::uint64_t filePos_ = 0;
  std::vector<char> window_;
  std::array<unsigned char, 3> group_{};
  std::size_t have_ = 0, used_ = 0;
  std::optional<char> bad_;
};

// ------------------------------------------------------------------ compressors

enum class Compressor { None, ZLib, LZ4, LZMA };

struct CompressorInfo {
  std::string_view name;
  Compressor kind;
  // The most output one byte of compressed input can give: the bound a header's uncompressed
  // size is checked against before it is allocated. Deflate's is 1032:1; an LZ4 sequence adds
  // at most 255 bytes of match per length byte; LZMA has no such small bound, so this is well
  // above what xz reaches on all-zero data (about 7000:1).
  std::uint64_t maxRatio;
};
constexpr CompressorInfo kCompressors[] = {
    {"vtkZLibDataCompressor", Compressor::ZLib, 1032},
    {"vtkLZ4DataCompressor", Compressor::LZ4, 256},
    {"vtkLZMADataCompressor", Compressor::LZMA, std::uint64_t{1} << 16},
};

// Decompresses `in` into exactly out.size() bytes; returns the size it decompressed to (or
// out.size() + 1 when it would be larger).
std::size_t decompress(Compressor c, const unsigned char* in, std::size_t inSize,
                       unsigned char* out, std::size_t outSize) {
  switch (c) {
    case Compressor::ZLib: {
      uLongf produced = outSize;
      const int rc = ::uncompress(out, &produced, in, inSize);
      if (rc == Z_BUF_ERROR && produced == outSize) return outSize + 1;
      return rc == Z_OK ? produced : std::numeric_limits<std::size_t>::max();
    }
    case Compressor::LZ4: {
      if (inSize > static_cast<std::size_t>(std::numeric_limits<int>::max()) ||
          outSize > static_cast<std::size_t>(std::numeric_limits<int>::max()))
        return std::numeric_limits<std::size_t>::max();
      const int n =
          LZ4_decompress_safe(reinterpret_cast<const char*>(in), reinterpret_cast<char*>(out),
                              static_cast<int>(inSize), static_cast<int>(outSize));
      return n < 0 ? std::numeric_limits<std::size_t>::max() : static_cast<std::size_t>(n);
    }
    case Compressor::LZMA: {
      std::uint64_t memlimit = UINT64_MAX;
      std::size_t inPos = 0, outPos = 0;
      const lzma_ret rc = lzma_stream_buffer_decode(&memlimit, 0, nullptr, in, &inPos, inSize, out,
                                                    &outPos, outSize);
      if (rc == LZMA_BUF_ERROR && outPos == outSize) return outSize + 1;
      return rc == LZMA_OK ? outPos : std::numeric_limits<std::size_t>::max();
    }
    case Compressor::None:
      break;
  }
  return std::numeric_limits<std::size_t>::max();
}

// ------------------------------------------------------------------ arrays

struct Encoding {
  bool swap = false;            // byte_order differs from this machine's
  std::size_t headerBytes = 4;  // header_type UInt32 or UInt64
  const CompressorInfo* compressor = nullptr;
  bool appendedBase64 = false;
};

struct ArrayInfo {
  pugi::xml_node node;
  std::string name;
  std::uint64_t components = 1;
  const NumType* type = nullptr;  // nullptr: not numeric (String, Bit): never selected
};

ArrayInfo arrayInfo(const XmlFile& x, const pugi::xml_node& node) {
  ArrayInfo a;
  a.node = node;
  a.name = node.attribute("Name").value();
  a.components = node.attribute("NumberOfComponents")
                     ? countAttr(x, node, "NumberOfComponents", kMaxComponents)
                     : 1;
  if (a.components == 0) x.fail(node, "DataArray '" + a.name + "' has NumberOfComponents=\"0\"");
  a.type = numType(node.attribute("type").value());
  return a;
}

std::string describe(const ArrayInfo& a) {
  return "DataArray '" + a.name + "'";
}

class ArrayDecoder {
 public:
  ArrayDecoder(const XmlFile& x, const Encoding& e) : x_(x), e_(e) {}

  // The array's `tuples` × components values; empty (after every size check that needs no
  // decompression) when !load.
  template <class Out>
  std::vector<Out> decode(const ArrayInfo& a, std::uint64_t tuples, bool load) const {
    if (a.type == nullptr)
      x_.fail(a.node, describe(a) + ": type \"" + a.node.attribute("type").value() +
                          "\" is not numeric; allowed: " + typeNames());
    if (a.node.attribute("NumberOfTuples")) {
      const std::uint64_t n = countAttr(x_, a.node, "NumberOfTuples", kMaxPoints);
      if (n != tuples)
        x_.fail(a.node, describe(a) + " has NumberOfTuples=\"" + std::to_string(n) +
                            "\"; expected " + std::to_string(tuples) +
                            " (one per point or cell of its Piece)");
    }
    const std::uint64_t count = tuples * a.components;  // both bounded: no overflow
    const std::string format = a.node.attribute("format").value();
    if (format == "ascii") return ascii<Out>(a, tuples, count, load);
    if (format == "binary") {
      Base64Bytes src(a.node.child_value());
      return binary<Out>(a, tuples, count, src, load);
    }
    if (format == "appended") {
      const std::uint64_t offset = countAttr(x_, a.node, "offset", UINT64_MAX);
      if (!x_.appendedStart())
        x_.fail(a.node, describe(a) +
                            " has format=\"appended\", but the file has no "
                            "<AppendedData> block starting with '_'");
      const auto pos = checkedAdd(*x_.appendedStart(), offset);
      if (!pos || *pos > x_.file().size())
        x_.fail(a.node, describe(a) + ": offset=\"" + std::to_string(offset) +
                            "\" lies past the end of the file (" +
                            std::to_string(x_.file().size()) + " bytes)");
      if (e_.appendedBase64) {
        Base64Bytes src(x_.file(), *pos);
        return binary<Out>(a, tuples, count, src, load);
      }
      FileBytes src(x_.file(), *pos);
      return binary<Out>(a, tuples, count, src, load);
    }
    x_.fail(a.node, describe(a) + ": format=\"" + format + "\"; allowed: ascii, binary, appended");
  }

 private:
  std::string sizeText(const ArrayInfo& a, std::uint64_t tuples) const {
    return plural(tuples, "tuple", "tuples") + " x " +
           plural(a.components, "component", "components");
  }

  template <class Out>
  std::vector<Out> ascii(const ArrayInfo& a, std::uint64_t tuples, std::uint64_t count,
                         bool load) const {
    const std::string_view text = a.node.child_value();
    // Every value takes a character and a separator: a larger count cannot be in the text.
    if (count > text.size() / 2 + 1)
      x_.fail(a.node, describe(a) + " needs " + std::to_string(count) + " values (" +
                          sizeText(a, tuples) + "), but its text has room for at most " +
                          std::to_string(text.size() / 2 + 1));
    std::vector<Out> out;
    if (load) out.resize(count);
    Tokens tokens(text);
    std::uint64_t i = 0;
    for (std::string_view t = tokens.next(); !t.empty(); t = tokens.next(), ++i) {
      if (i == count)
        x_.fail(a.node, describe(a) + " has more than the " + std::to_string(count) +
                            " values it should (" + sizeText(a, tuples) + ")");
      if (!load) continue;
      double v = 0;
      if (!parseDouble(t, v))
        x_.fail(a.node, describe(a) + ": value " + std::to_string(i + 1) + " '" +
                            std::string(t.substr(0, 40)) + "' is not a number");
      out[i] = static_cast<Out>(v);
    }
    if (i != count)
      x_.fail(a.node, describe(a) + " has " + std::to_string(i) + " values; expected " +
                          std::to_string(count) + " (" + sizeText(a, tuples) + ")");
    return out;
  }

  std::uint64_t word(const ArrayInfo& a, ByteSource& src, std::string_view what) const {
    std::array<unsigned char, 8> b{};
    if (src.read(b.data(), e_.headerBytes) != e_.headerBytes) cutShort(a, src, what);
    if (e_.headerBytes == 4) return load<std::uint32_t>(b.data(), e_.swap);
    return load<std::uint64_t>(b.data(), e_.swap);
  }

  [[noreturn]] void cutShort(const ArrayInfo& a, const ByteSource& src,
                             std::string_view what) const {
    const auto* b64 = dynamic_cast<const Base64Bytes*>(&src);
    if (b64 != nullptr && b64->badChar())
      x_.fail(a.node, describe(a) + ": '" + std::string(1, *b64->badChar()) +
                          "' is not a base64 character (in its " + std::string(what) + ")");
    x_.fail(a.node,
            describe(a) + ": the " + src.what() + " is cut short in its " + std::string(what));
  }

  template <class Out>
  std::vector<Out> binary(const ArrayInfo& a, std::uint64_t tuples, std::uint64_t count,
                          ByteSource& src, bool load) const {
    const std::uint64_t bytes = count * a.type->bytes;
    const std::string need = std::to_string(bytes) + " bytes (" + sizeText(a, tuples) + " of " +
                             std::string(a.type->name) + ")";
    std::vector<unsigned char> raw;
    if (e_.compressor == nullptr) {
      const std::uint64_t n = word(a, src, "header");
      if (n != bytes)
        x_.fail(a.node, describe(a) + ": its header says " + std::to_string(n) +
                            " bytes; the array needs " + need);
      if (bytes > src.available())
        x_.fail(a.node, describe(a) + ": the " + src.what() + " is cut short: the array needs " +
                            need + ", at most " + std::to_string(src.available()) + " are left");
      if (!load) return {};
      raw.resize(bytes);
      if (src.read(raw.data(), raw.size()) != raw.size()) cutShort(a, src, "data");
    } else {
      const std::uint64_t blocks = word(a, src, "compression header");
      const std::uint64_t blockSize = word(a, src, "compression header");
      const std::uint64_t lastSize = word(a, src, "compression header");
      if (blocks > src.available() / e_.headerBytes)
        x_.fail(a.node, describe(a) + ": its compression header names " + std::to_string(blocks) +
                            " blocks, more than the " + src.what() + " could hold");
      std::vector<std::uint64_t> sizes(blocks);
      std::uint64_t compressed = 0;
      for (auto& s : sizes) {
        s = word(a, src, "compression header");
        const auto sum = checkedAdd(compressed, s);
        compressed = sum ? *sum : UINT64_MAX;
      }
      const auto full =
          blocks == 0 ? std::optional<std::uint64_t>{0} : checkedMul(blocks - 1, blockSize);
      const std::uint64_t last = lastSize == 0 ? blockSize : lastSize;
      const auto total = full ? checkedAdd(*full, blocks == 0 ? 0 : last) : std::nullopt;
      const std::string header = std::to_string(blocks) + " blocks of " +
                                 std::to_string(blockSize) + " bytes, the last " +
                                 std::to_string(lastSize);
      if (lastSize > blockSize || !total || *total != bytes)
        x_.fail(a.node, describe(a) + ": its compression header (" + header +
                            ") does not add up "
                            "to the " +
                            need + " the array needs");
      if (compressed > src.available())
        x_.fail(a.node, describe(a) + ": its compression header gives " +
                            std::to_string(compressed) + " bytes of compressed blocks, but only " +
                            std::to_string(src.available()) + " are left in the " + src.what());
      if (bytes > checkedMul(compressed, e_.compressor->maxRatio).value_or(UINT64_MAX))
        x_.fail(a.node, describe(a) + ": its compression header claims " + std::to_string(bytes) +
                            " bytes from " + std::to_string(compressed) +
                            " compressed ones, more than " + std::string(e_.compressor->name) +
                            " can expand to");
      if (!load) return {};
      raw.resize(bytes);
      std::vector<unsigned char> in;
      for (std::uint64_t b = 0; b < blocks; ++b) {
        in.resize(sizes[b]);
        if (src.read(in.data(), in.size()) != in.size())
          cutShort(a, src, "compressed block " + std::to_string(b + 1));
        const std::uint64_t want = b + 1 == blocks ? last : blockSize;
        const std::size_t got =
            decompress(e_.compressor->kind, in.data(), in.size(), raw.data() + b * blockSize, want);
        if (got != want)
          x_.fail(a.node,
                  describe(a) + ": compressed block " + std::to_string(b + 1) + " of " +
                      std::to_string(blocks) +
                      (got == std::numeric_limits<std::size_t>::max()
                           ? " is corrupt (" + std::string(e_.compressor->name) + " fails on it)"
                       : got > want ? " decompresses to more than the " + std::to_string(want) +
                                          " bytes its header says"
                                    : " decompresses to " + std::to_string(got) +
                                          " bytes; its header says " + std::to_string(want)));
      }
    }
    std::vector<Out> out(count);
    convert(raw.data(), *a.type, static_cast<std::size_t>(count), e_.swap, out.data());
    return out;
  }

  const XmlFile& x_;
  const Encoding& e_;
};

// ------------------------------------------------------------------ datasets

enum class Dataset { Image, Rectilinear, Structured, Unstructured, Poly };
struct DatasetInfo {
  std::string_view type;
  Dataset kind;
};
constexpr DatasetInfo kDatasets[] = {
    {"ImageData", Dataset::Image},
    {"RectilinearGrid", Dataset::Rectilinear},
    {"StructuredGrid", Dataset::Structured},
    {"UnstructuredGrid", Dataset::Unstructured},
    {"PolyData", Dataset::Poly},
};

bool isGrid(Dataset d) {
  return d == Dataset::Image || d == Dataset::Rectilinear || d == Dataset::Structured;
}

enum class Association { Point, Cell };

std::string arrayList(const XmlFile& x, const pugi::xml_node& piece) {
  std::string out;
  for (const char* section : {"PointData", "CellData"}) {
    std::string names;
    for (const pugi::xml_node n : piece.child(section).children("DataArray")) {
      const ArrayInfo a = arrayInfo(x, n);
      names += (names.empty() ? "" : ", ") + std::string("'") + a.name + "' (" +
               plural(a.components, "component", "components") + ")";
    }
    out += (out.empty() ? "" : "; ") + std::string(section) + ": " +
           (names.empty() ? "no arrays" : names);
  }
  return out;
}

// Points exactly on an axis-aligned grid (as FileSource spells a grid out: float of
// origin + ijk * spacing) are that grid, so .vtr and .vts files of regular grids render as
// .vti and .npy ones do (glyph size and jitter follow the grid spacing).
std::optional<GridGeometry> exactGrid(const std::vector<glm::dvec3>& p, const glm::ivec3& dims) {
  if (p.empty()) return std::nullopt;
  GridGeometry g{dims, p[0], glm::dvec3(1.0)};
  const std::size_t strides[kAxes] = {1, static_cast<std::size_t>(dims.x),
                                      static_cast<std::size_t>(dims.x) * dims.y};
  for (int axis = 0; axis < kAxes; ++axis) {
    if (dims[axis] < 2) continue;
    const std::size_t last = strides[axis] * static_cast<std::size_t>(dims[axis] - 1);
    g.spacing[axis] = (p[last][axis] - p[0][axis]) / (dims[axis] - 1);
    if (!(g.spacing[axis] > 0.0)) return std::nullopt;
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    const glm::ivec3 ijk = g.index(i);
    if (glm::vec3(g.position(ijk.x, ijk.y, ijk.z)) != glm::vec3(p[i])) return std::nullopt;
  }
  return g;
}

void setPoints(FieldFrame& frame, const std::vector<glm::dvec3>& p, const glm::ivec3& dims) {
  if (const auto g = exactGrid(p, dims)) {
    frame.grid = g;
    return;
  }
  frame.positions.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) frame.positions[i] = glm::vec3(p[i]);
}

struct Extent {
  std::array<std::int64_t, kExtentValues> e{};
  glm::ivec3 dims() const {
    return {int(e[1] - e[0] + 1), int(e[3] - e[2] + 1), int(e[5] - e[4] + 1)};
  }
};

Extent extentAttr(const XmlFile& x, const pugi::xml_node& node, const char* attr) {
  const std::vector<double> v = numbersAttr(x, node, attr, kExtentValues, {});
  if (v.empty()) x.fail(node, std::string(node.name()) + " has no " + attr + " attribute");
  Extent ext;
  std::uint64_t points = 1;
  for (std::size_t i = 0; i < kExtentValues; ++i) {
    // In range before the conversion, which is undefined outside it (fuzz_vtk_xml found 1e112).
    if (!(std::abs(v[i]) <= double(kMaxPoints)) || std::trunc(v[i]) != v[i])
      x.fail(node, std::string(attr) + ": " + std::to_string(v[i]) + " is not an index");
    ext.e[i] = static_cast<std::int64_t>(v[i]);
  }
  for (int axis = 0; axis < kAxes; ++axis) {
    const std::int64_t n = ext.e[2 * axis + 1] - ext.e[2 * axis] + 1;
    if (n < 1)
      x.fail(node,
             std::string(attr) + " runs backwards on axis " + "xyz"[axis] + "; expected lo <= hi");
    points *= static_cast<std::uint64_t>(n);
    if (points > kMaxPoints)
      x.fail(node,
             std::string(attr) + " spans more than " + std::to_string(kMaxPoints) + " points");
  }
  return ext;
}

// The whole dataset of one file, as FieldFrame wants it.
class Parser {
 public:
  Parser(const fs::path& path, const VtkSettings& settings, bool load)
      : x_(path), settings_(settings), load_(load) {}

  FieldFrame parse() {
    const pugi::xml_node root = x_.doc().child("VTKFile");
    if (!root) x_.fail(x_.doc().first_child(), "not an XML VTK file: no <VTKFile> element");
    const std::string type = root.attribute("type").value();
    const auto info = std::ranges::find(kDatasets, type, &DatasetInfo::type);
    if (info == std::end(kDatasets))
      x_.fail(root, "VTKFile type=\"" + type +
                        "\"; allowed: ImageData, RectilinearGrid, StructuredGrid, "
                        "UnstructuredGrid, PolyData (and Collection in a .pvd)");
    kind_ = info->kind;
    encoding(root);
    const pugi::xml_node dataset = root.child(type.c_str());
    if (!dataset) x_.fail(root, "VTKFile type=\"" + type + "\" has no <" + type + "> element");
    std::vector<pugi::xml_node> pieces;
    for (const pugi::xml_node p : dataset.children("Piece")) pieces.push_back(p);
    if (pieces.empty()) x_.fail(dataset, "<" + type + "> has no <Piece>");
    if (isGrid(kind_) && pieces.size() != 1)
      x_.fail(pieces[1], "<" + type + "> has " + std::to_string(pieces.size()) +
                             " pieces; a grid file must hold one (as VTK's serial writers write)");
    select(pieces.front());
    return isGrid(kind_) ? grid(dataset, pieces.front()) : points(pieces);
  }

 private:
  void encoding(const pugi::xml_node& root) {
    const std::string order = root.attribute("byte_order").value();
    if (order != "" && order != "LittleEndian" && order != "BigEndian")
      x_.fail(root, "byte_order=\"" + order + "\"; allowed: LittleEndian, BigEndian");
    const ByteOrder fileOrder = order == "BigEndian" ? ByteOrder::Big : ByteOrder::Little;
    enc_.swap = fileOrder != binary::nativeByteOrder();
    const std::string header = root.attribute("header_type").value();
    if (header != "" && header != "UInt32" && header != "UInt64")
      x_.fail(root, "header_type=\"" + header + "\"; allowed: UInt32, UInt64");
    enc_.headerBytes = header == "UInt64" ? 8 : 4;
    const std::string compressor = root.attribute("compressor").value();
    if (!compressor.empty()) {
      const auto c = std::ranges::find(kCompressors, compressor, &CompressorInfo::name);
      if (c == std::end(kCompressors))
        x_.fail(root, "compressor=\"" + compressor +
                          "\"; allowed: vtkZLibDataCompressor, vtkLZ4DataCompressor, "
                          "vtkLZMADataCompressor");
      enc_.compressor = &*c;
    }
    if (const pugi::xml_node app = root.child("AppendedData")) {
      const std::string e = app.attribute("encoding").value();
      if (e != "raw" && e != "base64")
        x_.fail(app, "AppendedData encoding=\"" + e + "\"; allowed: raw, base64");
      enc_.appendedBase64 = e == "base64";
    }
  }

  // The chosen array of the first piece, and where it lives (point or cell data).
  void select(const pugi::xml_node& piece) {
    const auto wanted = static_cast<std::uint64_t>(settings_.components);
    for (const auto& [section, assoc] :
         {std::pair{"PointData", Association::Point}, std::pair{"CellData", Association::Cell}}) {
      const pugi::xml_node data = piece.child(section);
      std::vector<ArrayInfo> arrays;
      for (const pugi::xml_node n : data.children("DataArray")) arrays.push_back(arrayInfo(x_, n));
      const ArrayInfo* found = nullptr;
      if (!settings_.vectors.empty()) {
        for (const ArrayInfo& a : arrays)
          if (a.name == settings_.vectors) found = &a;
        if (found && found->components != wanted)
          x_.fail(found->node, describe(*found) + " has " +
                                   plural(found->components, "component", "components") +
                                   "; components = " + std::to_string(wanted) +
                                   " needs an array of " + std::to_string(wanted));
      } else {
        const char* attr = wanted == 3 ? "Vectors" : "Scalars";
        const std::string active = data.attribute(attr).value();
        for (const ArrayInfo& a : arrays)
          if (!found && a.type && a.components == wanted && (active.empty() || a.name == active))
            found = &a;
        for (const ArrayInfo& a : arrays)
          if (!found && a.type && a.components == wanted) found = &a;
      }
      if (found) {
        assoc_ = assoc;
        selectedName_ = found->name;
        return;
      }
    }
    if (!settings_.vectors.empty())
      x_.fail(piece,
              "no point or cell array named '" + settings_.vectors + "'; " + arrayList(x_, piece));
    x_.fail(piece, "no " + plural(wanted, "component", "component") +
                       " array in the point or cell data; " + arrayList(x_, piece) +
                       "; name one with vectors = \"...\"");
  }

  // The selected array and the other one-component arrays of its association in `piece`.
  void arrays(const pugi::xml_node& piece, std::uint64_t tuples, FieldFrame& frame,
              std::size_t pieceIndex) {
    const pugi::xml_node data =
        piece.child(assoc_ == Association::Point ? "PointData" : "CellData");
    const ArrayDecoder decoder(x_, enc_);
    bool found = false;
    for (const pugi::xml_node n : data.children("DataArray")) {
      const ArrayInfo a = arrayInfo(x_, n);
      if (!found && a.name == selectedName_) {
        if (a.components != static_cast<std::uint64_t>(settings_.components))
          x_.fail(n, describe(a) + " has " + plural(a.components, "component", "components") +
                         " here, unlike in the first piece");
        std::vector<float> v = decoder.decode<float>(a, tuples, load_);
        frame.values.insert(frame.values.end(), v.begin(), v.end());
        found = true;
      } else if (a.components == 1 && a.type != nullptr) {
        std::vector<float> v = decoder.decode<float>(a, tuples, load_);
        if (pieceIndex == 0) {
          frame.scalars.push_back({a.name, std::move(v)});
          continue;
        }
        // Later pieces extend the first piece's scalars; one they lack has no values there.
        const auto s = std::ranges::find(frame.scalars, a.name, &NamedScalar::name);
        if (s == frame.scalars.end()) x_.fail(n, describe(a) + " is not in the first piece");
        s->values.insert(s->values.end(), v.begin(), v.end());
      }
    }
    if (!found) x_.fail(piece, "this piece has no array named '" + selectedName_ + "'");
  }

  // ---- grids

  FieldFrame grid(const pugi::xml_node& dataset, const pugi::xml_node& piece) {
    const Extent ext = extentAttr(x_, piece, "Extent");
    const glm::ivec3 dims = ext.dims();
    const glm::ivec3 cellDims = glm::max(dims - 1, glm::ivec3(1));
    const bool cells = assoc_ == Association::Cell;
    const glm::ivec3 outDims = cells ? cellDims : dims;
    const std::uint64_t tuples = static_cast<std::uint64_t>(outDims.x) * outDims.y * outDims.z;
    FieldFrame frame;
    frame.components = settings_.components;
    const ArrayDecoder decoder(x_, enc_);
    const auto centred = [&](int axis) { return cells && dims[axis] > 1; };

    if (kind_ == Dataset::Image) {
      const std::vector<double> o = numbersAttr(x_, dataset, "Origin", kAxes, {0, 0, 0});
      const std::vector<double> s = numbersAttr(x_, dataset, "Spacing", kAxes, {1, 1, 1});
      const std::vector<double> d =
          numbersAttr(x_, dataset, "Direction", kDirectionValues, {1, 0, 0, 0, 1, 0, 0, 0, 1});
      const bool identity = d == std::vector<double>{1, 0, 0, 0, 1, 0, 0, 0, 1};
      // Index space: the piece's first point (or cell centre) and the step between them.
      glm::dvec3 start, spacing;
      for (int a = 0; a < kAxes; ++a) {
        start[a] = (static_cast<double>(ext.e[2 * a]) + (centred(a) ? 0.5 : 0.0)) * s[a];
        spacing[a] = s[a];
      }
      if (load_) {
        if (identity && spacing.x > 0 && spacing.y > 0 && spacing.z > 0) {
          frame.grid = GridGeometry{outDims, glm::dvec3(o[0], o[1], o[2]) + start, spacing};
        } else {
          // Direction's rows map index space to world space (VTK's IndexToPhysical matrix).
          frame.positions.resize(tuples);
          for (std::size_t i = 0; i < tuples; ++i) {
            const GridGeometry local{outDims, start, spacing};
            const glm::ivec3 ijk = local.index(i);
            const glm::dvec3 q = local.position(ijk.x, ijk.y, ijk.z);
            frame.positions[i] = glm::vec3(o[0] + d[0] * q.x + d[1] * q.y + d[2] * q.z,
                                           o[1] + d[3] * q.x + d[4] * q.y + d[5] * q.z,
                                           o[2] + d[6] * q.x + d[7] * q.y + d[8] * q.z);
          }
        }
      }
    } else if (kind_ == Dataset::Rectilinear) {
      const pugi::xml_node coords = piece.child("Coordinates");
      std::vector<pugi::xml_node> arrays;
      for (const pugi::xml_node n : coords.children("DataArray")) arrays.push_back(n);
      if (arrays.size() != kAxes)
        x_.fail(coords ? coords : piece,
                "<Coordinates> needs 3 DataArrays (x, y, z), has " + std::to_string(arrays.size()));
      std::vector<double> c[kAxes];
      for (int a = 0; a < kAxes; ++a) {
        const ArrayInfo info = arrayInfo(x_, arrays[static_cast<std::size_t>(a)]);
        if (info.components != 1)
          x_.fail(info.node, describe(info) + ": a coordinate array has 1 component");
        c[a] = decoder.decode<double>(info, static_cast<std::uint64_t>(dims[a]), load_);
        if (load_ && centred(a)) {
          for (int i = 0; i + 1 < dims[a]; ++i) c[a][i] = 0.5 * (c[a][i] + c[a][i + 1]);
          c[a].pop_back();
        }
      }
      if (load_) {
        std::vector<glm::dvec3> p;
        p.reserve(tuples);
        for (int k = 0; k < outDims.z; ++k)
          for (int j = 0; j < outDims.y; ++j)
            for (int i = 0; i < outDims.x; ++i) p.emplace_back(c[0][i], c[1][j], c[2][k]);
        setPoints(frame, p, outDims);
      }
    } else {
      const std::uint64_t n = static_cast<std::uint64_t>(dims.x) * dims.y * dims.z;
      std::vector<glm::dvec3> p = pointsOf(piece, n);
      if (load_ && cells) {
        // Each cell's centre: the mean of its corners (2, 4 or 8 of them).
        std::vector<glm::dvec3> centres;
        centres.reserve(tuples);
        const auto at = [&](int i, int j, int k) {
          return p[(static_cast<std::size_t>(k) * dims.y + j) * dims.x + i];
        };
        const glm::ivec3 step = glm::min(dims - 1, glm::ivec3(1));
        for (int k = 0; k < outDims.z; ++k)
          for (int j = 0; j < outDims.y; ++j)
            for (int i = 0; i < outDims.x; ++i) {
              glm::dvec3 sum(0.0);
              int corners = 0;
              for (int dk = 0; dk <= step.z; ++dk)
                for (int dj = 0; dj <= step.y; ++dj)
                  for (int di = 0; di <= step.x; ++di, ++corners) sum += at(i + di, j + dj, k + dk);
              centres.push_back(sum / static_cast<double>(corners));
            }
        p = std::move(centres);
      }
      if (load_) setPoints(frame, p, outDims);
    }
    arrays(piece, tuples, frame, 0);
    return frame;
  }

  // The piece's <Points> array, `n` of them.
  std::vector<glm::dvec3> pointsOf(const pugi::xml_node& piece, std::uint64_t n) {
    const pugi::xml_node array = piece.child("Points").child("DataArray");
    if (!array) {
      if (n == 0) return {};
      x_.fail(piece,
              "this piece has " + plural(n, "point", "points") + " but no <Points> DataArray");
    }
    const ArrayInfo info = arrayInfo(x_, array);
    if (info.components != 3)
      x_.fail(array, describe(info) + ": <Points> has 3 components, not " +
                         std::to_string(info.components));
    const std::vector<double> v = ArrayDecoder(x_, enc_).decode<double>(info, n, load_);
    std::vector<glm::dvec3> p(v.size() / 3);
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
    return p;
  }

  // ---- point sets (.vtu, .vtp): pieces concatenated

  FieldFrame points(const std::vector<pugi::xml_node>& pieces) {
    FieldFrame frame;
    frame.components = settings_.components;
    std::uint64_t total = 0;
    for (std::size_t index = 0; index < pieces.size(); ++index) {
      const pugi::xml_node piece = pieces[index];
      const std::uint64_t n = countAttr(x_, piece, "NumberOfPoints", kMaxPoints);
      std::vector<glm::dvec3> p = pointsOf(piece, n);
      std::uint64_t tuples = n;
      if (assoc_ == Association::Cell) {
        std::vector<glm::dvec3> centres = cellCentres(piece, p, n);
        tuples = cellCount(piece);
        p = std::move(centres);
      }
      total += tuples;
      if (total > kMaxPoints)
        x_.fail(piece, "the pieces hold more than " + std::to_string(kMaxPoints) + " points");
      if (load_)
        for (const glm::dvec3& q : p) frame.positions.emplace_back(q);
      arrays(piece, tuples, frame, index);
    }
    return frame;
  }

  // The cell blocks of a piece, in VTK's cell order, with their counts' attributes.
  std::vector<std::pair<const char*, const char*>> cellBlocks() const {
    if (kind_ == Dataset::Unstructured) return {{"Cells", "NumberOfCells"}};
    return {{"Verts", "NumberOfVerts"},
            {"Lines", "NumberOfLines"},
            {"Polys", "NumberOfPolys"},
            {"Strips", "NumberOfStrips"}};
  }

  std::uint64_t cellCount(const pugi::xml_node& piece) const {
    std::uint64_t n = 0;
    for (const auto& [block, attr] : cellBlocks())
      if (piece.attribute(attr)) n += countAttr(x_, piece, attr, kMaxPoints);
    return n;
  }

  // Each cell's centroid, the mean of its points (cell data sits there).
  std::vector<glm::dvec3> cellCentres(const pugi::xml_node& piece, const std::vector<glm::dvec3>& p,
                                      std::uint64_t points) {
    std::vector<glm::dvec3> out;
    const ArrayDecoder decoder(x_, enc_);
    for (const auto& [blockName, attr] : cellBlocks()) {
      const std::uint64_t cells =
          piece.attribute(attr) ? countAttr(x_, piece, attr, kMaxPoints) : 0;
      if (cells == 0) continue;
      const pugi::xml_node block = piece.child(blockName);
      pugi::xml_node conn, offs;
      for (const pugi::xml_node n : block.children("DataArray")) {
        const std::string name = n.attribute("Name").value();
        if (name == "connectivity") conn = n;
        if (name == "offsets") offs = n;
      }
      if (!conn || !offs)
        x_.fail(block ? block : piece, std::string("<") + blockName + "> of " +
                                           plural(cells, "cell", "cells") +
                                           " needs its connectivity and offsets arrays");
      const ArrayInfo offInfo = arrayInfo(x_, offs);
      const std::vector<double> ends = decoder.decode<double>(offInfo, cells, load_);
      // The connectivity has as many ids as the last offset says.
      const ArrayInfo connInfo = arrayInfo(x_, conn);
      std::uint64_t ids = 0;
      if (load_) {
        const double last = ends.back();
        if (!(last >= 0 && last <= double(kMaxPoints) * 64))
          x_.fail(offs, describe(offInfo) + ": the last offset " + std::to_string(last) +
                            " is not a connectivity size");
        ids = static_cast<std::uint64_t>(last);
      } else if (connInfo.node.attribute("NumberOfTuples")) {
        ids = countAttr(x_, conn, "NumberOfTuples", kMaxPoints * 64);
      } else {
        continue;  // the size is only known from the offsets, which are checked when read
      }
      const std::vector<double> c = decoder.decode<double>(connInfo, ids, load_);
      if (!load_) continue;
      double begin = 0;
      for (std::uint64_t i = 0; i < cells; ++i) {
        const double end = ends[i];
        if (!(end >= begin && end <= static_cast<double>(ids)))
          x_.fail(offs, describe(offInfo) + ": offset " + std::to_string(i + 1) + " (" +
                            std::to_string(end) + ") is out of order or past the connectivity");
        glm::dvec3 sum(0.0);
        for (auto j = static_cast<std::size_t>(begin); j < static_cast<std::size_t>(end); ++j) {
          if (!(c[j] >= 0 && c[j] < static_cast<double>(points)))
            x_.fail(conn, describe(connInfo) + ": point id " + std::to_string(c[j]) +
                              " is not one of the piece's " + std::to_string(points) + " points");
          sum += p[static_cast<std::size_t>(c[j])];
        }
        const double n = end - begin;
        out.push_back(n > 0 ? sum / n : glm::dvec3(std::nan("")));
        begin = end;
      }
    }
    return out;
  }

  XmlFile x_;
  const VtkSettings& settings_;
  bool load_;
  Dataset kind_ = Dataset::Image;
  Encoding enc_;
  Association assoc_ = Association::Point;
  std::string selectedName_;
};

bool hasExtension(const fs::path& p, std::string_view ext) {
  std::string e = p.extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e == ext;
}

class VtkXmlReader final : public FieldReader {
 public:
  explicit VtkXmlReader(const VtkSettings& settings) : settings_(settings) {
    const std::string name = settings.file.pattern.string();
    if (settings.components != 1 && settings.components != 3)
      throw DataError(name + ": components = " + std::to_string(settings.components) +
                      "; allowed: 1 (a scalar field) or 3 (vectors)");
    if (isPvdFile(settings.file.pattern)) {
      for (const PvdEntry& e : readPvd(settings.file.pattern)) files_.push_back(e.file);
    } else {
      const FileSeries series(settings.file);
      for (std::size_t k = 0; k < series.count(); ++k) files_.push_back(series.path(k));
    }
    Parser(files_.front(), settings_, /*load=*/false).parse();
  }

  std::size_t timestepCount() const override { return files_.size(); }

  FieldFrame read(std::size_t timestep) const override {
    if (timestep >= files_.size())
      throw DataError(settings_.file.pattern.string() + ": timestep " + std::to_string(timestep) +
                      " does not exist; the series has " + std::to_string(files_.size()));
    return Parser(files_[timestep], settings_, /*load=*/true).parse();
  }

 private:
  VtkSettings settings_;
  std::vector<fs::path> files_;
};

}  // namespace

bool isXmlVtkFile(const fs::path& file) {
  for (const std::string_view ext : {".vti", ".vtr", ".vts", ".vtu", ".vtp", ".pvd"})
    if (hasExtension(file, ext)) return true;
  return false;
}

bool isPvdFile(const fs::path& file) {
  return hasExtension(file, ".pvd");
}

std::unique_ptr<FieldReader> openVtkXmlReader(const VtkSettings& settings) {
  return std::make_unique<VtkXmlReader>(settings);
}

std::vector<PvdEntry> readPvd(const fs::path& pvd) {
  const XmlFile x(pvd);
  const pugi::xml_node root = x.doc().child("VTKFile");
  if (!root || std::string_view(root.attribute("type").value()) != "Collection")
    x.fail(root ? root : x.doc().first_child(), "a .pvd must be a <VTKFile type=\"Collection\">");
  const pugi::xml_node collection = root.child("Collection");
  if (!collection) x.fail(root, "no <Collection> element");
  struct Entry {
    PvdEntry e;
    pugi::xml_node node;
  };
  std::vector<Entry> entries;
  const fs::path dir = pvd.parent_path();
  for (const pugi::xml_node d : collection.children("DataSet")) {
    Entry entry{{}, d};
    const std::vector<double> t = numbersAttr(x, d, "timestep", 1, {0.0});
    entry.e.time = t[0];
    const std::string file = d.attribute("file").value();
    if (file.empty()) x.fail(d, "DataSet has no file attribute");
    entry.e.file = fs::path(file).is_absolute() ? fs::path(file) : dir / file;
    std::error_code ec;
    if (!fs::is_regular_file(entry.e.file, ec))
      x.fail(d, "DataSet file \"" + file + "\" does not exist (looked for " +
                    entry.e.file.string() + ")");
    if (hasExtension(entry.e.file, ".pvd") || !isXmlVtkFile(entry.e.file))
      x.fail(d, "DataSet file \"" + file + "\" is not a .vti, .vtr, .vts, .vtu or .vtp file");
    entries.push_back(entry);
  }
  if (entries.empty()) x.fail(collection, "the <Collection> has no DataSet");
  std::stable_sort(entries.begin(), entries.end(),
                   [](const Entry& a, const Entry& b) { return a.e.time < b.e.time; });
  for (std::size_t i = 1; i < entries.size(); ++i)
    if (entries[i].e.time == entries[i - 1].e.time)
      x.fail(entries[i].node, "a second DataSet at timestep " + std::to_string(entries[i].e.time) +
                                  " (parts of one timestep are not supported; the first is at " +
                                  x.where(entries[i - 1].node) + ")");
  std::vector<PvdEntry> out;
  for (const Entry& e : entries) out.push_back(e.e);
  return out;
}

std::optional<PvdClock> pvdClock(const std::vector<PvdEntry>& entries) {
  if (entries.empty()) return std::nullopt;
  if (entries.size() == 1) return PvdClock{entries.front().time, kFileTimeStep};
  const double start = entries.front().time;
  const double step = (entries.back().time - start) / static_cast<double>(entries.size() - 1);
  for (std::size_t k = 0; k < entries.size(); ++k)
    if (std::abs(entries[k].time - (start + static_cast<double>(k) * step)) >
        kClockTolerance * step)
      return std::nullopt;
  return PvdClock{start, step};
}

}  // namespace gt::scene
