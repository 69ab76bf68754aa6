// The point-table reader (scene/table_reader.h).
//
// A file is read into one buffer and parsed in place: lines are found with memchr, fields are
// views into the buffer, numbers go through std::from_chars straight into the frame's arrays,
// which are sized once from the file's line count. Nothing is allocated per row.
#include "scene/table_reader.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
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

constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";
// How much of the first file is read per step at open time, looking for the header and the
// first row: one step for any sane header, without reading a whole large file twice.
constexpr std::size_t kHeadChunk = std::size_t{64} * 1024;
// Text quoted in messages is cut here, so one runaway field cannot flood the terminal.
constexpr std::size_t kQuoteLength = 40;
constexpr int kVectorComponents = 3;
constexpr int kPositionComponents = 3;

bool isBlank(char c) {
  return c == ' ' || c == '\t';
}

std::string quote(std::string_view s) {
  std::string out;
  for (const char c : s.substr(0, kQuoteLength))
    out += (static_cast<unsigned char>(c) < ' ' || c == '\x7f') ? '?' : c;
  if (s.size() > kQuoteLength) out += "...";
  return out;
}

using text::join;

using text::FileBuffer;
using text::readWholeFile;

// All of [first, last) as a number: decimal or scientific, "nan", "inf", "infinity", a leading
// '+'. A finite number beyond double's range becomes ±inf or ±0.
bool parseNumber(const char* first, const char* last, double& out) {
  if (first != last && *first == '+') {
    ++first;
    if (first != last && (*first == '+' || *first == '-')) return false;
  }
  if (first == last) return false;
  const auto [ptr, ec] = std::from_chars(first, last, out);
  if (ptr != last) return false;
  if (ec == std::errc::result_out_of_range) {
    out = std::strtod(std::string(first, last).c_str(), nullptr);
    return true;
  }
  return ec == std::errc();
}

// One line of the buffer, without its line end; `number` counts from 1.
struct Line {
  const char* begin = nullptr;
  const char* end = nullptr;
  std::size_t number = 0;
  std::string_view text() const { return {begin, static_cast<std::size_t>(end - begin)}; }
};

class LineScanner {
 public:
  LineScanner(const char* begin, const char* end, std::size_t linesBefore)
      : p_(begin), end_(end), number_(linesBefore) {}

  bool next(Line& line) {
    if (p_ == end_) return false;
    const auto* eol = static_cast<const char*>(std::memchr(p_, '\n', end_ - p_));
    line.begin = p_;
    line.end = eol ? eol : end_;
    line.number = ++number_;
    if (line.end != line.begin && line.end[-1] == '\r') --line.end;
    p_ = eol ? eol + 1 : end_;
    return true;
  }
  const char* position() const { return p_; }
  std::size_t linesRead() const { return number_; }

 private:
  const char* p_;
  const char* end_;
  std::size_t number_;
};

// Blank lines and '#' comments carry no row.
bool isSkipped(const Line& line) {
  const char* p = line.begin;
  while (p != line.end && isBlank(*p)) ++p;
  return p == line.end || *p == '#';
}

enum class Delimiter { Comma, Whitespace };

// The fields of one line (header and first-line checks only: this allocates).
std::vector<std::string_view> splitFields(const Line& line, Delimiter delimiter) {
  std::vector<std::string_view> fields;
  const char* p = line.begin;
  if (delimiter == Delimiter::Whitespace) {
    for (;;) {
      while (p != line.end && isBlank(*p)) ++p;
      if (p == line.end) return fields;
      const char* start = p;
      while (p != line.end && !isBlank(*p)) ++p;
      fields.emplace_back(start, static_cast<std::size_t>(p - start));
    }
  }
  for (;;) {
    const auto* comma = static_cast<const char*>(std::memchr(p, ',', line.end - p));
    const char* stop = comma ? comma : line.end;
    const char* b = p;
    const char* e = stop;
    while (b != e && isBlank(*b)) ++b;
    while (e != b && isBlank(e[-1])) --e;
    fields.emplace_back(b, static_cast<std::size_t>(e - b));
    if (!comma) return fields;
    p = comma + 1;
  }
}

// A header name as written; spreadsheet exports often quote them.
std::string unquote(std::string_view field) {
  if (field.size() >= 2 && field.front() == '"' && field.back() == '"')
    field = field.substr(1, field.size() - 2);
  return std::string(field);
}

// Where each column's numbers go.
struct Target {
  enum class Kind { Position, Value, Scalar } kind = Kind::Scalar;
  int index = 0;  // position or vector component, or index into FieldFrame::scalars
};

struct Layout {
  Delimiter delimiter = Delimiter::Whitespace;
  std::vector<std::string> names;  // file order
  std::size_t headerLine = 0;      // 0: the names came from `columns`
  std::vector<Target> targets;     // per column
  std::vector<std::string> scalarNames;
  const char* dataBegin = nullptr;  // the first line after the header
  std::size_t linesBefore = 0;      // lines before dataBegin
};

class TableParser {
 public:
  TableParser(const std::filesystem::path& path, const TableSettings& settings)
      : file_(path.string()), settings_(settings) {}

  [[noreturn]] void fail(std::size_t line, const std::string& what) const {
    throw DataError(file_ + ":" + std::to_string(line) + ": " + what);
  }
  [[noreturn]] void fail(std::size_t line, std::size_t column, const std::string& what) const {
    throw DataError(file_ + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                    what);
  }
  [[noreturn]] void failFile(const std::string& what) const {
    throw DataError(file_ + ": " + what);
  }

  Layout layout(std::string_view text) const {
    const char* begin = text.data();
    const char* end = begin + text.size();
    if (text.substr(0, kByteOrderMark.size()) == kByteOrderMark) begin += kByteOrderMark.size();
    LineScanner lines(begin, end, 0);
    Line first;
    Line lastComment;
    bool found = false;
    while (!found && lines.next(first)) {
      found = !isSkipped(first);
      if (!found && first.text().find('#') != std::string_view::npos) lastComment = first;
    }
    if (!found)
      failFile(
          "no data: the file holds only blank lines and comments; expected " +
          std::string(settings_.columns.empty() ? "a header line naming the columns, then " : "") +
          "one row of numbers per point");

    Layout out;
    out.delimiter = std::memchr(first.begin, ',', first.end - first.begin) ? Delimiter::Comma
                                                                           : Delimiter::Whitespace;
    const std::vector<std::string_view> fields = splitFields(first, out.delimiter);
    const bool numeric = std::all_of(fields.begin(), fields.end(), [](std::string_view f) {
      double v = 0;
      return parseNumber(f.data(), f.data() + f.size(), v);
    });
    std::vector<std::string> header;
    for (const auto f : fields) header.push_back(unquote(f));

    if (settings_.columns.empty()) {
      if (numeric)
        fail(first.number,
             "the first line is numbers, not a header naming the columns; add a "
             "header line (e.g. \"x y z vx vy vz\"), or set columns = [...]" +
                 commentedHeaderHint(lastComment, fields.size(), out.delimiter));
      out.names = header;
      out.headerLine = first.number;
    } else {
      out.names = settings_.columns;
      if (!numeric) {
        if (header != settings_.columns)
          fail(first.number,
               "this line is not all numbers, so it is read as a header, and it "
               "names " +
                   std::to_string(header.size()) + " columns (" + join(header) +
                   "), but columns = [" + join(settings_.columns) +
                   "]; they must agree, or the line must go");
        out.headerLine = first.number;
      }
    }
    if (out.headerLine) {
      out.dataBegin = lines.position();
      out.linesBefore = first.number;
    } else {
      out.dataBegin = first.begin;
      out.linesBefore = first.number - 1;
    }
    checkNames(out);
    mapColumns(out);
    return out;
  }

  // The rows from layout.dataBegin to `end`, at most `rowLimit` of them.
  FieldFrame rows(const Layout& layout, const char* end, std::size_t rowLimit) const {
    const std::size_t columns = layout.names.size();
    const int components = settings_.components;
    // Every row ends a line, so the line count bounds the row count: one allocation per array.
    const std::size_t lineBound =
        static_cast<std::size_t>(std::count(layout.dataBegin, end, '\n')) + 1;
    const std::size_t capacity = std::min(lineBound, rowLimit);

    FieldFrame frame;
    frame.components = components;
    frame.positions.resize(capacity);
    frame.values.resize(capacity * static_cast<std::size_t>(components));
    for (const auto& name : layout.scalarNames)
      frame.scalars.push_back({name, std::vector<float>(capacity)});

    struct Sink {
      float* base;
      std::size_t stride;
    };
    static_assert(sizeof(glm::vec3) == kPositionComponents * sizeof(float));
    std::vector<Sink> sinks(columns);
    for (std::size_t c = 0; c < columns; ++c) {
      const Target& t = layout.targets[c];
      switch (t.kind) {
        case Target::Kind::Position:
          sinks[c] = {reinterpret_cast<float*>(frame.positions.data()) + t.index,
                      kPositionComponents};
          break;
        case Target::Kind::Value:
          sinks[c] = {frame.values.data() + t.index, static_cast<std::size_t>(components)};
          break;
        case Target::Kind::Scalar:
          sinks[c] = {frame.scalars[static_cast<std::size_t>(t.index)].values.data(), 1};
          break;
      }
    }

    const bool comma = layout.delimiter == Delimiter::Comma;
    std::size_t count = 0;
    LineScanner lines(layout.dataBegin, end, layout.linesBefore);
    Line line;
    while (count < rowLimit && lines.next(line)) {
      const char* p = line.begin;
      while (p != line.end && isBlank(*p)) ++p;
      if (p == line.end || *p == '#') continue;
      std::size_t field = 0;
      const auto store = [&](const char* b, const char* e) {
        if (field == columns) fieldCountError(layout, line);
        double value = 0;
        if (!parseNumber(b, e, value)) numberError(layout, line, b, e, field);
        const Sink& sink = sinks[field];
        sink.base[count * sink.stride] = static_cast<float>(value);
        ++field;
      };
      if (comma) {
        for (;;) {
          while (p != line.end && isBlank(*p)) ++p;
          const auto* sep = static_cast<const char*>(std::memchr(p, ',', line.end - p));
          const char* stop = sep ? sep : line.end;
          const char* e = stop;
          while (e != p && isBlank(e[-1])) --e;
          store(p, e);
          if (!sep) break;
          p = sep + 1;
        }
      } else {
        while (p != line.end) {
          const char* b = p;
          while (p != line.end && !isBlank(*p)) ++p;
          store(b, p);
          while (p != line.end && isBlank(*p)) ++p;
        }
      }
      if (field != columns) fieldCountError(layout, line);
      ++count;
    }
    if (count == 0)
      failFile("no data rows" +
               std::string(layout.headerLine ? " after the header (line " +
                                                   std::to_string(layout.headerLine) + ")"
                                             : "") +
               "; expected one row of " + std::to_string(columns) + " numbers per point");
    frame.positions.resize(count);
    frame.values.resize(count * static_cast<std::size_t>(components));
    for (auto& s : frame.scalars) s.values.resize(count);
    return frame;
  }

 private:
  void checkNames(const Layout& layout) const {
    const std::string where = layout.headerLine ? "" : " in columns";
    for (std::size_t i = 0; i < layout.names.size(); ++i) {
      if (layout.names[i].empty()) {
        const std::string what = "column " + std::to_string(i + 1) + " has no name" + where;
        if (layout.headerLine) fail(layout.headerLine, what);
        failFile(what);
      }
      for (std::size_t j = 0; j < i; ++j)
        if (layout.names[j] == layout.names[i]) {
          const std::string what = "column '" + layout.names[i] + "' appears twice" + where +
                                   " (columns " + std::to_string(j + 1) + " and " +
                                   std::to_string(i + 1) + "); names must be unique";
          if (layout.headerLine) fail(layout.headerLine, what);
          failFile(what);
        }
    }
  }

  void mapColumns(Layout& layout) const {
    struct Role {
      const char* setting;
      const std::string* name;
      Target target;
    };
    std::vector<Role> roles = {{"x", &settings_.x, {Target::Kind::Position, 0}},
                               {"y", &settings_.y, {Target::Kind::Position, 1}},
                               {"z", &settings_.z, {Target::Kind::Position, 2}},
                               {"vx", &settings_.vx, {Target::Kind::Value, 0}}};
    if (settings_.components == kVectorComponents) {
      roles.push_back({"vy", &settings_.vy, {Target::Kind::Value, 1}});
      roles.push_back({"vz", &settings_.vz, {Target::Kind::Value, 2}});
    }
    const std::size_t n = layout.names.size();
    std::vector<const char*> claimedBy(n, nullptr);
    layout.targets.assign(n, Target{});
    for (const Role& role : roles) {
      const auto it = std::find(layout.names.begin(), layout.names.end(), *role.name);
      if (it == layout.names.end()) {
        const std::string what = "no column '" + *role.name + "' (the " + role.setting +
                                 " setting); the columns are: " + join(layout.names);
        if (layout.headerLine) fail(layout.headerLine, what);
        failFile(what);
      }
      const auto c = static_cast<std::size_t>(it - layout.names.begin());
      if (claimedBy[c])
        failFile(std::string(claimedBy[c]) + " and " + role.setting + " both name column '" +
                 *role.name + "'; each must name a different column");
      claimedBy[c] = role.setting;
      layout.targets[c] = role.target;
    }
    for (std::size_t c = 0; c < n; ++c)
      if (!claimedBy[c]) {
        layout.targets[c] = {Target::Kind::Scalar, static_cast<int>(layout.scalarNames.size())};
        layout.scalarNames.push_back(layout.names[c]);
      }
  }

  // Many simulation codes write their header as a comment ("# x y z vx vy vz"), which is
  // skipped like any comment; say so when the last comment looks like one.
  static std::string commentedHeaderHint(const Line& comment, std::size_t fields,
                                         Delimiter delimiter) {
    if (!comment.begin) return "";
    Line names = comment;
    names.begin =
        static_cast<const char*>(std::memchr(comment.begin, '#', comment.end - comment.begin)) + 1;
    if (splitFields(names, delimiter).size() != fields) return "";
    return " (line " + std::to_string(comment.number) + ", '" + quote(comment.text()) +
           "', looks like a header, but a line starting with '#' is a comment: drop the '#')";
  }

  std::size_t countFields(const Layout& layout, const Line& line) const {
    return splitFields(line, layout.delimiter).size();
  }

  [[noreturn]] void fieldCountError(const Layout& layout, const Line& line) const {
    const std::size_t expected = layout.names.size();
    fail(line.number, "row has " + std::to_string(countFields(layout, line)) + " fields, " +
                          (layout.headerLine ? "header has " + std::to_string(expected)
                                             : "columns names " + std::to_string(expected)) +
                          " (" + join(layout.names) + ")");
  }

  [[noreturn]] void numberError(const Layout& layout, const Line& line, const char* b,
                                const char* e, std::size_t field) const {
    // A row split on the wrong delimiter is better told by its field count.
    if (countFields(layout, line) != layout.names.size()) fieldCountError(layout, line);
    const auto column = static_cast<std::size_t>(b - line.begin) + 1;
    const std::string which =
        "column '" + layout.names[field] + "', field " + std::to_string(field + 1);
    if (b == e) fail(line.number, column, "empty field (" + which + "); expected a number");
    fail(line.number, column,
         "'" + quote(std::string_view(b, static_cast<std::size_t>(e - b))) + "' is not a number (" +
             which + "); allowed: a decimal number, nan or inf");
  }

  std::string file_;
  const TableSettings& settings_;
};

// The start of a file, up to and including its first two lines that are not comments (the
// header and the first row, or two rows), so that opening need not read a large file whole.
std::string readHead(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(path.string() + ": cannot open: " + std::strerror(errno));
  std::string head;
  std::vector<char> chunk(kHeadChunk);
  for (;;) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    if (got == 0) return head;
    head.append(chunk.data(), got);
    const std::size_t start =
        std::string_view(head).substr(0, kByteOrderMark.size()) == kByteOrderMark
            ? kByteOrderMark.size()
            : 0;
    LineScanner lines(head.data() + start, head.data() + head.size(), 0);
    Line line;
    int significant = 0;
    while (lines.next(line)) {
      // The last line may go on in the next chunk.
      if (lines.position()[-1] != '\n') break;
      if (!isSkipped(line) && ++significant == 2) {
        head.resize(static_cast<std::size_t>(lines.position() - head.data()));
        return head;
      }
    }
  }
}

class TableReader final : public FieldReader {
 public:
  explicit TableReader(const TableSettings& settings)
      : settings_(settings), series_(settings.file) {
    if (settings.components != 1 && settings.components != kVectorComponents)
      throw DataError(series_.name() + ": components = " + std::to_string(settings.components) +
                      "; allowed: 1 (a scalar per point) or 3 (vectors)");
    const std::filesystem::path path = series_.path(0);
    const std::string head = readHead(path);
    const TableParser parser(path, settings_);
    const Layout layout = parser.layout(head);
    parser.rows(layout, head.data() + head.size(), 1);
  }

  std::size_t timestepCount() const override { return series_.count(); }

  FieldFrame read(std::size_t timestep) const override {
    if (timestep >= series_.count())
      throw DataError(series_.name() + ": timestep " + std::to_string(timestep) +
                      " does not exist; the series has " + std::to_string(series_.count()));
    const std::filesystem::path path = series_.path(timestep);
    const FileBuffer buffer = readWholeFile(path);
    const TableParser parser(path, settings_);
    const Layout layout = parser.layout(buffer.view());
    return parser.rows(layout, buffer.view().data() + buffer.size, SIZE_MAX);
  }

 private:
  TableSettings settings_;
  FileSeries series_;
};

}  // namespace

std::unique_ptr<FieldReader> openTableReader(const TableSettings& settings) {
  return std::make_unique<TableReader>(settings);
}

}  // namespace gt::scene
