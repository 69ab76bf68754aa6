// Scene files: toml++ checks the syntax, TableReader checks every key against its range, and
// the section readers below turn tables into a Scene.
//
// Adding a key means: one getter call in its section reader (the call both reads the key and
// makes it known, so the unknown-key check and its list of allowed keys follow for free), one
// line in the matching write*() for toToml(), a row in docs/scene-format.md, and a value in the
// round-trip test's random scene.
#include "scene/scene_parser.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <span>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <utility>

#include <glm/geometric.hpp>

#include "materials/colormap.h"
#include "scene/filter_chain.h"
#include "scene/scene_enums.h"
#include "scene/tick_format.h"
#include "scene/toml_format.h"

namespace gt::scene {
namespace {

namespace fs = std::filesystem;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::int64_t kInt64Max = std::numeric_limits<std::int64_t>::max();

// Which pixel types each output container can hold; "auto" fits all of them.
constexpr std::array kPngPixelTypes{PixelType::UInt8, PixelType::UInt16};
constexpr std::array kTiffPixelTypes{PixelType::UInt8, PixelType::UInt16, PixelType::Float};
constexpr std::array kExrPixelTypes{PixelType::Half, PixelType::Float};

struct ImageFormat {
  std::string_view extension;  // lower case, with the dot
  std::span<const PixelType> pixelTypes;
};
constexpr std::array kImageFormats{
    ImageFormat{".png", kPngPixelTypes},
    ImageFormat{".tif", kTiffPixelTypes},
    ImageFormat{".tiff", kTiffPixelTypes},
    ImageFormat{".exr", kExrPixelTypes},
};

template <class Names, class E>
std::string_view nameOf(const Names& names, E value) {
  for (const auto& entry : names)
    if (entry.value == value) return entry.name;
  throw SceneError("toToml: enumeration value " + std::to_string(static_cast<int>(value)) +
                   " has no name");
}

// ------------------------------------------------------------------------------ text

std::string formatNumber(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::array<char, 32> buf{};
  const auto result = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return {buf.data(), result.ptr};
}

// Long strings are cut so one bad value cannot flood the terminal.
constexpr std::size_t kMaxQuotedBytes = 60;

std::string quote(std::string_view s) {
  bool cut = false;
  if (s.size() > kMaxQuotedBytes) {
    std::size_t end = kMaxQuotedBytes;
    while (end > 0 && (static_cast<unsigned char>(s[end]) & 0xC0) == 0x80) --end;  // UTF-8 tail
    s = s.substr(0, end);
    cut = true;
  }
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      std::array<char, 8> buf{};
      std::snprintf(buf.data(), buf.size(), "\\u%04x", static_cast<unsigned>(c));
      out += buf.data();
    } else {
      out += c;
    }
  }
  out += cut ? "...\"" : "\"";
  return out;
}

template <class Range, class Format>
std::string join(const Range& items, Format format, std::string_view separator = ", ") {
  std::string out;
  for (const auto& item : items) {
    if (!out.empty()) out += separator;
    out += format(item);
  }
  return out;
}

std::string quoteNames(const auto& names) {
  return join(names, [](const auto& entry) {
    if constexpr (requires { entry.name; })
      return quote(entry.name);
    else
      return quote(entry);
  });
}

std::string allowed(std::string_view what) {
  return "allowed: " + std::string(what);
}

std::string describeFound(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return "string " + quote(node.as_string()->get());
    case toml::node_type::integer:
      return "integer " + std::to_string(node.as_integer()->get());
    case toml::node_type::floating_point:
      return "floating-point " + formatNumber(node.as_floating_point()->get());
    case toml::node_type::boolean:
      return node.as_boolean()->get() ? "boolean true" : "boolean false";
    case toml::node_type::array: {
      const std::size_t n = node.as_array()->size();
      return "array of " + std::to_string(n) + (n == 1 ? " element" : " elements");
    }
    case toml::node_type::table:
      return "table";
    case toml::node_type::date:
      return "date";
    case toml::node_type::time:
      return "time";
    case toml::node_type::date_time:
      return "date-time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

// Optimal-string-alignment distance: Levenshtein plus adjacent swaps, so "sampels" is one
// edit from "samples".
std::size_t editDistance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size();
  const std::size_t m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

// Further than this, a suggestion is more often misleading than helpful.
constexpr std::size_t kMaxSuggestionDistance = 2;

// "(did you mean 'x'?)" for the closest candidate, or "" when none is close; ties go to the
// earliest candidate, which is the order the docs list keys in.
template <class Candidates>
std::string suggestion(std::string_view given, const Candidates& candidates) {
  std::string best;
  std::size_t bestDistance = kMaxSuggestionDistance + 1;
  for (const auto& candidate : candidates) {
    const std::string_view name{candidate};
    const std::size_t distance = editDistance(given, name);
    if (distance < bestDistance) {
      best = name;
      bestDistance = distance;
    }
  }
  return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
}

// ------------------------------------------------------------------------------ ranges

struct Interval {
  double lo = -kInf;
  double hi = kInf;
  bool loOpen = false;
  bool hiOpen = false;

  bool contains(double v) const {
    return (loOpen ? v > lo : v >= lo) && (hiOpen ? v < hi : v <= hi);
  }
  bool bounded() const { return std::isfinite(lo) || std::isfinite(hi); }
  std::string describe() const {
    if (!bounded()) return "any finite number";
    if (!std::isfinite(hi)) return (loOpen ? "> " : ">= ") + formatNumber(lo);
    if (!std::isfinite(lo)) return (hiOpen ? "< " : "<= ") + formatNumber(hi);
    return (loOpen ? "(" : "[") + formatNumber(lo) + ", " + formatNumber(hi) + (hiOpen ? ")" : "]");
  }
  // For arrays: "3 numbers, each in [0, 1]".
  std::string describeEach(std::size_t count) const {
    const std::string n = std::to_string(count);
    if (!bounded()) return n + " finite numbers";
    const bool twoSided = std::isfinite(lo) && std::isfinite(hi);
    return n + " numbers, each " + (twoSided ? "in " : "") + describe();
  }
};

constexpr Interval kAnyFinite{};
constexpr Interval kPositive{.lo = 0.0, .loOpen = true};
constexpr Interval closed(double lo, double hi) {
  return {.lo = lo, .hi = hi};
}
constexpr Interval openClosed(double lo, double hi) {
  return {.lo = lo, .hi = hi, .loOpen = true};
}
constexpr Interval closedOpen(double lo, double hi) {
  return {.lo = lo, .hi = hi, .hiOpen = true};
}
constexpr Interval openOpen(double lo, double hi) {
  return {.lo = lo, .hi = hi, .loOpen = true, .hiOpen = true};
}
constexpr Interval atLeast(double lo) {
  return {.lo = lo};
}

struct IntRange {
  std::int64_t lo;
  std::int64_t hi;

  bool contains(std::int64_t v) const { return v >= lo && v <= hi; }
  std::string describe() const {
    if (lo == hi) return std::to_string(lo);
    if (hi == kInt64Max) return ">= " + std::to_string(lo);
    return "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  }
};

// ------------------------------------------------------------------------------ locations

[[noreturn]] void fail(std::string_view where, std::string_view key, std::string_view what,
                       std::string_view allowedClause) {
  std::string message{where};
  message += ": ";
  if (!key.empty()) {
    message += key;
    message += ": ";
  }
  message += what;
  if (!allowedClause.empty()) {
    message += "; ";
    message += allowedClause;
  }
  throw SceneError(message);
}

// Where each node came from: a file position, or the --set that put it there. Override nodes
// are parsed from a one-line snippet, so their own line:column would mislead.
class Origins {
 public:
  explicit Origins(std::string file) : file_(std::move(file)) {}

  std::string of(const toml::node* node) const {
    if (node == nullptr) return file_;
    if (const auto it = overrides_.find(node); it != overrides_.end()) return it->second;
    return position(node->source());
  }
  std::string ofKey(const toml::key& key, const toml::node& node) const {
    if (overrides_.contains(&node) || !key.source().begin) return of(&node);
    return position(key.source());
  }
  bool fromOverride(const toml::node& node) const { return overrides_.contains(&node); }

  void markOverride(const toml::node& node, const std::string& label) {
    overrides_[&node] = label;
    forEachChild(node, [&](const toml::node& child) { markOverride(child, label); });
  }
  // A replaced node's address may be reused by a later allocation.
  void forget(const toml::node& node) {
    overrides_.erase(&node);
    forEachChild(node, [&](const toml::node& child) { forget(child); });
  }

 private:
  template <class F>
  static void forEachChild(const toml::node& node, F&& f) {
    if (const toml::table* t = node.as_table())
      for (auto&& [key, child] : *t) f(child);
    if (const toml::array* a = node.as_array())
      for (const toml::node& child : *a) f(child);
  }

  std::string position(const toml::source_region& source) const {
    if (!source.begin) return file_;
    return file_ + ":" + std::to_string(source.begin.line) + ":" +
           std::to_string(source.begin.column);
  }

  std::string file_;
  std::unordered_map<const toml::node*, std::string> overrides_;
};

// ------------------------------------------------------------------------------ TableReader

// Reads one TOML table. Each getter takes the key's allowed range or values, returns the
// fallback when the key is absent, and records the key as known; finish() then rejects
// whatever the table holds that no getter asked for.
class TableReader {
 public:
  TableReader(const Origins& origins, const toml::table* table, std::string path)
      : origins_(&origins), table_(table), path_(std::move(path)) {
    title_ = path_.empty() ? "the top level" : "[" + path_ + "]";
  }

  const Origins& origins() const { return *origins_; }
  const toml::table* raw() const { return table_; }
  const std::string& path() const { return path_; }
  void setTitle(std::string title) { title_ = std::move(title); }

  std::string fullKey(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }
  bool knows(std::string_view key) const {
    return std::ranges::any_of(known_, [&](const Known& k) { return k.name == key; });
  }
  // The key's node (null when absent) without marking it; for checks across keys.
  const toml::node* node(std::string_view key) const {
    return table_ != nullptr ? table_->get(key) : nullptr;
  }

  [[noreturn]] void fail(const toml::node* at, std::string_view key, std::string_view what,
                         std::string_view allowedClause) const {
    scene::fail(origins_->of(at), key, what, allowedClause);
  }

  template <std::integral T>
  T integer(std::string_view key, IntRange range, T fallback) {
    // The range, not T, bounds the value, so it must fit T for the cast below not to wrap.
    assert(std::in_range<T>(range.lo) && std::in_range<T>(range.hi));
    const toml::node* n = take(key);
    if (n == nullptr) return fallback;
    return static_cast<T>(toInteger(*n, fullKey(key), range));
  }

  double number(std::string_view key, Interval range, double fallback) {
    const toml::node* n = take(key);
    return n != nullptr ? toNumber(*n, fullKey(key), range) : fallback;
  }
  std::optional<double> optionalNumber(std::string_view key, Interval range) {
    const toml::node* n = take(key);
    if (n == nullptr) return std::nullopt;
    return toNumber(*n, fullKey(key), range);
  }

  bool boolean(std::string_view key, bool fallback) {
    const toml::node* n = take(key);
    if (n == nullptr) return fallback;
    if (const auto* b = n->as_boolean()) return b->get();
    fail(n, fullKey(key), "expected a boolean, found " + describeFound(*n), allowed("true, false"));
  }

  std::string string(std::string_view key, std::string fallback, std::string_view allowedText) {
    const toml::node* n = take(key);
    if (n == nullptr) return fallback;
    if (const auto* s = n->as_string()) return s->get();
    fail(n, fullKey(key), "expected a string, found " + describeFound(*n), allowed(allowedText));
  }

  // An array of strings (each non-empty), at most maxCount of them.
  std::optional<std::vector<std::string>> strings(std::string_view key, std::size_t maxCount,
                                                  std::string_view allowedText) {
    const toml::node* n = take(key);
    if (n == nullptr) return std::nullopt;
    const std::string full = fullKey(key);
    const toml::array* a = n->as_array();
    if (a == nullptr || a->empty() || a->size() > maxCount)
      fail(n, full,
           "expected an array of 1 to " + std::to_string(maxCount) + " strings, found " +
               describeFound(*n),
           allowed(allowedText));
    std::vector<std::string> out;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node& element = *a->get(i);
      const auto* str = element.as_string();
      if (str == nullptr || str->get().empty())
        fail(&element, elementKey(full, i),
             str == nullptr ? "expected a string, found " + describeFound(element)
                            : std::string("the string is empty"),
             allowed(allowedText));
      out.push_back(str->get());
    }
    return out;
  }

  // One of a fixed set of names; `names` holds entries with .name and .value.
  template <class Names, class E>
  E choice(std::string_view key, const Names& names, E fallback) {
    const toml::node* n = take(key);
    if (n == nullptr) return fallback;
    std::string given = chosenName(*n, key, names);
    for (const auto& entry : names)
      if (entry.name == given) return entry.value;
    failChoice(*n, key, given, names);
  }
  // Same, for a set of plain strings.
  std::string choice(std::string_view key, const std::vector<std::string>& names,
                     std::string fallback) {
    const toml::node* n = take(key);
    if (n == nullptr) return fallback;
    const std::string given = chosenName(*n, key, names);
    if (std::ranges::find(names, given) != names.end()) return given;
    failChoice(*n, key, given, names);
  }

  glm::dvec3 vec3(std::string_view key, Interval range, glm::dvec3 fallback) {
    return optionalVec3(key, range).value_or(fallback);
  }
  std::optional<glm::dvec3> optionalVec3(std::string_view key, Interval range) {
    std::array<double, 3> v{};
    if (!numbers(key, range, v)) return std::nullopt;
    return glm::dvec3{v[0], v[1], v[2]};
  }
  std::optional<glm::dvec2> optionalVec2(std::string_view key, Interval range) {
    std::array<double, 2> v{};
    if (!numbers(key, range, v)) return std::nullopt;
    return glm::dvec2{v[0], v[1]};
  }
  // An array of [lo, hi] pairs, lo finite, hi finite or +inf, lo < hi; at most `maxCount`.
  std::vector<glm::dvec2> intervals(std::string_view key, std::size_t maxCount,
                                    std::vector<glm::dvec2> fallback) {
    const toml::node* n = take(key);
    if (n == nullptr) return fallback;
    const std::string full = fullKey(key);
    const std::string what = "up to " + std::to_string(maxCount) +
                             " pairs [lo, hi], lo finite, hi finite or inf, lo < hi";
    const toml::array* outer = n->as_array();
    if (outer == nullptr)
      fail(n, full, "expected an array of pairs, found " + describeFound(*n), allowed(what));
    if (outer->size() > maxCount)
      fail(n, full, std::to_string(outer->size()) + " intervals are too many", allowed(what));
    std::vector<glm::dvec2> out;
    for (std::size_t i = 0; i < outer->size(); ++i) {
      const std::string element = elementKey(full, i);
      const toml::array& pair = arrayOf(*outer->get(i), element, 2, "numbers", allowed(what));
      const auto value = [&](std::size_t k) {
        const toml::node& v = *pair.get(k);
        if (const auto* f = v.as_floating_point()) return f->get();
        if (const auto* iv = v.as_integer()) return static_cast<double>(iv->get());
        fail(&v, element, "expected a number, found " + describeFound(v), allowed(what));
      };
      const double lo = value(0);
      const double hi = value(1);
      if (!std::isfinite(lo) || std::isnan(hi) || hi == -std::numeric_limits<double>::infinity() ||
          !(lo < hi))
        fail(&pair, element, "[" + formatNumber(lo) + ", " + formatNumber(hi) + "] is not valid",
             allowed(what));
      out.emplace_back(lo, hi);
    }
    return out;
  }

  // An array of [x, y] points of finite numbers, minCount to maxCount of them.
  std::optional<std::vector<glm::dvec2>> points(std::string_view key, std::size_t minCount,
                                                std::size_t maxCount) {
    const toml::node* n = take(key);
    if (n == nullptr) return std::nullopt;
    const std::string full = fullKey(key);
    const std::string what = std::to_string(minCount) + " to " + std::to_string(maxCount) +
                             " points [x, y] of finite numbers";
    const toml::array* outer = n->as_array();
    if (outer == nullptr || outer->size() < minCount || outer->size() > maxCount)
      fail(n, full, "expected an array of points, found " + describeFound(*n), allowed(what));
    std::vector<glm::dvec2> out;
    for (std::size_t i = 0; i < outer->size(); ++i) {
      const std::string element = elementKey(full, i);
      const toml::array& pair = arrayOf(*outer->get(i), element, 2, "numbers", allowed(what));
      out.emplace_back(toNumber(*pair.get(0), element + "[0]", kAnyFinite),
                       toNumber(*pair.get(1), element + "[1]", kAnyFinite));
    }
    return out;
  }

  glm::ivec3 ivec3(std::string_view key, IntRange range, glm::ivec3 fallback) {
    const toml::node* n = take(key);
    if (n == nullptr) return fallback;
    const std::string full = fullKey(key);
    const toml::array& a =
        arrayOf(*n, full, 3, "integers", allowed("3 integers, each in " + range.describe()));
    glm::ivec3 v;
    for (int i = 0; i < 3; ++i)
      v[i] = static_cast<int>(toInteger(*a.get(i), elementKey(full, i), range));
    return v;
  }

  // [[key]] entries, each a table named key[i] in messages; none when absent.
  std::vector<TableReader> tables(std::string_view key) {
    const toml::node* n = take(key, /*isTable=*/true);
    std::vector<TableReader> out;
    if (n == nullptr) return out;
    const toml::array* a = n->as_array();
    const std::string full = fullKey(key);
    if (a == nullptr || !a->is_array_of_tables())
      fail(n, full, "expected an array of tables, found " + describeFound(*n),
           allowed("one [[" + full + "]] section per object"));
    for (std::size_t i = 0; i < a->size(); ++i)
      out.emplace_back(*origins_, a->get(i)->as_table(), elementKey(full, i));
    return out;
  }

  TableReader table(std::string_view key) {
    const toml::node* n = take(key, /*isTable=*/true);
    const toml::table* t = nullptr;
    if (n != nullptr) {
      t = n->as_table();
      if (t == nullptr)
        fail(n, fullKey(key), "expected a table, found " + describeFound(*n), allowed("a table"));
    }
    return TableReader(*origins_, t, fullKey(key));
  }

  // Reports the earliest key in the file that no getter asked for.
  void finish() const {
    if (table_ == nullptr) return;
    const toml::key* first = nullptr;
    const toml::node* firstNode = nullptr;
    for (auto&& [key, value] : *table_) {
      if (knows(key.str())) continue;
      if (first == nullptr || earlier(key, value, *first, *firstNode)) {
        first = &key;
        firstNode = &value;
      }
    }
    if (first == nullptr) return;
    const bool isTable = firstNode->is_table() || firstNode->is_array_of_tables();
    std::vector<std::string_view> names;
    for (const Known& k : known_) names.push_back(k.name);
    scene::fail(
        origins_->ofKey(*first, *firstNode), fullKey(first->str()),
        std::string(isTable ? "unknown table" : "unknown key") + suggestion(first->str(), names),
        title_ + " takes: " + knownList());
  }

  std::string knownList() const {
    return join(known_, [&](const Known& k) {
      if (!k.isTable) return k.name;
      // Appending rather than "[" + key + "]" sidesteps GCC 12's bogus -Wrestrict (PR 105651).
      std::string bracketed = "[";
      bracketed += fullKey(k.name);
      bracketed += ']';
      return bracketed;
    });
  }

 private:
  struct Known {
    std::string name;
    bool isTable;
  };

  const toml::node* take(std::string_view key, bool isTable = false) {
    if (!knows(key)) known_.push_back({std::string(key), isTable});
    return node(key);
  }

  static std::string elementKey(const std::string& full, std::size_t i) {
    return full + "[" + std::to_string(i) + "]";
  }

  // File keys in file order; keys from --set have no position and come after them.
  bool earlier(const toml::key& a, const toml::node& aNode, const toml::key& b,
               const toml::node& bNode) const {
    const auto rank = [&](const toml::key& k, const toml::node& n) {
      const toml::source_position p = k.source().begin;
      const bool positioned = p && !origins_->fromOverride(n);
      return std::pair{positioned ? p.line : std::numeric_limits<toml::source_index>::max(),
                       positioned ? p.column : 0};
    };
    return rank(a, aNode) < rank(b, bNode);
  }

  std::int64_t toInteger(const toml::node& n, const std::string& full, IntRange range) const {
    const auto* i = n.as_integer();
    if (i == nullptr)
      fail(&n, full, "expected an integer, found " + describeFound(n), allowed(range.describe()));
    const std::int64_t v = i->get();
    if (!range.contains(v))
      fail(&n, full, std::to_string(v) + " is out of range", allowed(range.describe()));
    return v;
  }

  double toNumber(const toml::node& n, const std::string& full, Interval range) const {
    double v = 0.0;
    if (const auto* i = n.as_integer())
      v = static_cast<double>(i->get());
    else if (const auto* f = n.as_floating_point())
      v = f->get();
    else
      fail(&n, full, "expected a number, found " + describeFound(n), allowed(range.describe()));
    if (!std::isfinite(v))
      fail(&n, full, formatNumber(v) + " is not a finite number", allowed(range.describe()));
    if (!range.contains(v))
      fail(&n, full, formatNumber(v) + " is out of range", allowed(range.describe()));
    return v;
  }

  const toml::array& arrayOf(const toml::node& n, const std::string& full, std::size_t count,
                             std::string_view elements, const std::string& allowedClause) const {
    const toml::array* a = n.as_array();
    const std::string expected =
        "expected an array of " + std::to_string(count) + " " + std::string(elements);
    if (a == nullptr || a->size() != count)
      fail(&n, full, expected + ", found " + describeFound(n), allowedClause);
    return *a;
  }

  bool numbers(std::string_view key, Interval range, std::span<double> out) {
    const toml::node* n = take(key);
    if (n == nullptr) return false;
    const std::string full = fullKey(key);
    const toml::array& a =
        arrayOf(*n, full, out.size(), "numbers", allowed(range.describeEach(out.size())));
    for (std::size_t i = 0; i < out.size(); ++i)
      out[i] = toNumber(*a.get(i), elementKey(full, i), range);
    return true;
  }

  template <class Names>
  std::string chosenName(const toml::node& n, std::string_view key, const Names& names) const {
    if (const auto* s = n.as_string()) return s->get();
    fail(&n, fullKey(key), "expected a string, found " + describeFound(n),
         allowed(quoteNames(names)));
  }
  template <class Names>
  [[noreturn]] void failChoice(const toml::node& n, std::string_view key, const std::string& given,
                               const Names& names) const {
    std::vector<std::string_view> candidates;
    for (const auto& entry : names) {
      if constexpr (requires { entry.name; })
        candidates.push_back(entry.name);
      else
        candidates.push_back(entry);
    }
    fail(&n, fullKey(key),
         quote(given) + " is not one of the choices" + suggestion(given, candidates),
         allowed(quoteNames(names)));
  }

  const Origins* origins_;
  const toml::table* table_;
  std::string path_;
  std::string title_;
  std::vector<Known> known_;  // in the order the readers ask, which is the order of the docs
};

// ------------------------------------------------------------------------------ sections

// Pixels per side, for output.width/height and what output.print resolves to. 65536 already
// takes a 40,000 x 30,000 wall print; the product is not bounded here (the film indexes pixels
// with 64 bits), so whether a size fits in memory is the renderer's question, not the file's.
constexpr IntRange kImageSize{1, 65536};
constexpr IntRange kCameraSamples{1, 65536};
constexpr IntRange kTileSize{1, 4096};
constexpr IntRange kAoSamples{0, 4096};
constexpr IntRange kGridDim{1, 100000};
constexpr std::int64_t kMaxGridPoints = std::int64_t{1} << 31;  // indices stay in int32
constexpr double kMaxFilterRadius = 8.0;
constexpr double kHalfTurn = 180.0;  // degrees
constexpr double kFullTurn = 360.0;
constexpr double kRightAngle = 90.0;
constexpr double kMaxFov = kHalfTurn;
constexpr Interval kUnitInterval = closed(0.0, 1.0);
// Ambient, Ka, Kd, Ks: the thesis values are all below 1; 4 leaves room to experiment while
// still catching a slipped digit.
constexpr double kMaxCoefficient = 4.0;
constexpr double kMaxLightIntensity = 16.0;
constexpr double kMaxJitter = 0.5;  // of a cell: neighbouring glyphs can meet but never swap
// Below this sine of the angle, up and the view direction give no usable camera frame.
constexpr double kMinUpViewSine = 1e-9;

std::string lowercase(std::string s) {
  std::ranges::transform(s, s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string_view trim(std::string_view s) {
  constexpr std::string_view kSpace = " \t\r\n";
  const std::size_t begin = s.find_first_not_of(kSpace);
  if (begin == std::string_view::npos) return {};
  return s.substr(begin, s.find_last_not_of(kSpace) - begin + 1);
}

// ------------------------------------------------------------------------------ print size

// Units of output.print's lengths, by how many of them make an inch.
struct LengthUnit {
  std::string_view name;
  double perInch;
};
constexpr std::array kLengthUnits{
    LengthUnit{"cm", kMillimetresPerInch / kMillimetresPerCentimetre},
    LengthUnit{"mm", kMillimetresPerInch},
    LengthUnit{"in", 1.0},
};
// From a fax's 1 dpi up past any printer or scanner (2400-4800 dpi) with room to spare, while a
// slipped digit (300000) is still caught.
constexpr Interval kDpiRange = closed(1.0, 10000.0);

const std::string& lengthAllowed() {
  static const std::string text =
      allowed("a positive number followed by a unit, " +
              join(kLengthUnits, [](const LengthUnit& u) { return quote(u.name); }) +
              ", e.g. \"120cm\" or \"12.5 mm\"");
  return text;
}

// A required length of [output.print] ("120cm", "12.5 mm", "10in"), in inches.
double printLength(const TableReader& print, std::string_view key, const std::string& text) {
  const toml::node* at = print.node(key);
  const std::string full = print.fullKey(key);
  const std::string_view trimmed = trim(text);
  double value = 0.0;
  const char* const begin = trimmed.data();
  const char* const end = begin + trimmed.size();
  const auto [numberEnd, error] = std::from_chars(begin, end, value);
  if (error == std::errc::invalid_argument || numberEnd == begin)
    print.fail(at, full, quote(text) + " does not start with a number", lengthAllowed());
  if (error == std::errc::result_out_of_range || !std::isfinite(value))
    print.fail(at, full, quote(text) + " is not a finite length", lengthAllowed());
  const std::string_view unitName = trim(std::string_view(numberEnd, end));
  if (unitName.empty()) print.fail(at, full, quote(text) + " has no unit", lengthAllowed());
  const auto unit = std::ranges::find(kLengthUnits, unitName, &LengthUnit::name);
  // No "did you mean": every two-letter unit is within two edits of any other.
  if (unit == kLengthUnits.end())
    print.fail(at, full,
               "unit " + quote(unitName) + " of " + quote(text) + " is not one of the units",
               lengthAllowed());
  if (!(value > 0.0)) print.fail(at, full, quote(text) + " is not positive", lengthAllowed());
  return value / unit->perInch;
}

// One side of the print in pixels: round(length in inches × dpi), within kImageSize.
int printPixels(const TableReader& print, std::string_view key, const std::string& text,
                double inches, double dpi) {
  const double pixels = std::round(inches * dpi);
  if (!(pixels >= static_cast<double>(kImageSize.lo) &&
        pixels <= static_cast<double>(kImageSize.hi)))
    print.fail(print.node(key), print.fullKey(key),
               quote(text) + " at " + formatNumber(dpi) + " dpi is " + formatNumber(pixels) +
                   " pixels, outside the image-size limit",
               allowed(kImageSize.describe() + " pixels per side (length in inches x dpi)"));
  return static_cast<int>(pixels);
}

// output.print = { width = "120cm", height = "80cm", dpi = 300 } sets width and height in
// pixels, and output.dpi alone records the resolution of a size given in pixels. Either way
// out.dpi holds the resolution; the print itself is not kept, since width, height and dpi say
// all of it (and that is what toToml() writes back).
void readPrintSize(TableReader& r, OutputSettings& out) {
  TableReader print = r.table("print");
  out.dpi = r.optionalNumber("dpi", kDpiRange);
  if (print.raw() == nullptr) return;
  const toml::node* printNode = r.node("print");
  const std::string printKey = r.fullKey("print");
  for (const std::string_view side : {"width", "height"})
    if (const toml::node* pixels = r.node(side))
      r.fail(pixels, r.fullKey(side), r.fullKey(side) + " and " + printKey + " are both given",
             allowed("either " + r.fullKey("width") + " and " + r.fullKey("height") +
                     " in pixels, or " + printKey + " (a physical size at a dpi)"));

  // Each side is required; its text is checked where the pixels are known, below.
  const auto side = [&](std::string_view key) {
    const std::string text = print.string(key, "", lengthAllowed());
    if (print.node(key) == nullptr)
      r.fail(printNode, print.fullKey(key), printKey + " has no " + std::string(key),
             lengthAllowed());
    return std::pair{text, printLength(print, key, text)};
  };
  const auto [width, widthInches] = side("width");
  const auto [height, heightInches] = side("height");
  const std::optional<double> printDpi = print.optionalNumber("dpi", kDpiRange);
  print.finish();

  // Both resolutions: an error in the file; one given with --set wins over the file's, so a
  // draft (--set output.dpi=50) needs no edit of the print.
  if (printDpi && out.dpi) {
    const bool outerSet = r.origins().fromOverride(*r.node("dpi"));
    const bool innerSet = r.origins().fromOverride(*print.node("dpi"));
    if (outerSet == innerSet)
      r.fail(print.node("dpi"), print.fullKey("dpi"),
             r.fullKey("dpi") + " and " + print.fullKey("dpi") + " are both given",
             allowed("one of them; one given with --set wins over the other in the file"));
    if (innerSet) out.dpi = printDpi;
  } else if (printDpi) {
    out.dpi = printDpi;
  }
  if (!out.dpi)
    r.fail(printNode, print.fullKey("dpi"), printKey + " has no resolution",
           allowed(print.fullKey("dpi") + " or " + r.fullKey("dpi") + ", in " +
                   kDpiRange.describe() + " dots per inch"));
  out.width = printPixels(print, "width", width, widthInches, *out.dpi);
  out.height = printPixels(print, "height", height, heightInches, *out.dpi);
}

// libtiff's rule for tile edges (tracer::kTiffTileMultiple, checked here with the key's place).
constexpr int kTiffTileMultiple = 16;

void readOutput(TableReader r, OutputSettings& out, const fs::path& baseDir) {
  const std::string formats =
      join(kImageFormats, [](const ImageFormat& f) { return std::string(f.extension); });
  const std::string file = r.string("file", out.file.string(), "a file name ending in " + formats);
  const toml::node* fileNode = r.node("file");
  if (file.empty())
    r.fail(fileNode, r.fullKey("file"), "the file name is empty",
           allowed("a file name ending in " + formats));
  fs::path path = file;
  if (path.is_relative() && !baseDir.empty()) path = baseDir / path;
  out.file = path.lexically_normal();

  out.width = r.integer("width", kImageSize, out.width);
  out.height = r.integer("height", kImageSize, out.height);
  readPrintSize(r, out);
  out.samples = r.integer("samples", kCameraSamples, out.samples);
  out.filter = r.choice("filter", kPixelFilterNames, out.filter);
  out.filterRadius = r.number("filter_radius", openClosed(0.0, kMaxFilterRadius), out.filterRadius);
  out.background = r.vec3("background", kUnitInterval, out.background);
  out.transparent = r.boolean("transparent", out.transparent);
  out.pixelType = r.choice("pixel_type", kPixelTypeNames, out.pixelType);
  out.tileSize = r.integer("tile_size", kTileSize, out.tileSize);
  out.tiled = r.boolean("tiled", out.tiled);

  const std::string extension = lowercase(out.file.extension().string());
  const auto format = std::ranges::find(kImageFormats, extension, &ImageFormat::extension);
  if (format == kImageFormats.end()) {
    const std::string what = extension.empty() ? quote(file) + " has no extension"
                                               : "unsupported extension " + quote(extension);
    r.fail(fileNode, r.fullKey("file"), what, allowed(formats));
  }
  const std::span<const PixelType> types = format->pixelTypes;
  if (out.pixelType != PixelType::Auto && std::ranges::find(types, out.pixelType) == types.end()) {
    const std::string names =
        join(types, [](PixelType t) { return quote(nameOf(kPixelTypeNames, t)); });
    const toml::node* at = r.node("pixel_type") != nullptr ? r.node("pixel_type") : fileNode;
    r.fail(at, r.fullKey("pixel_type"),
           quote(nameOf(kPixelTypeNames, out.pixelType)) + " cannot be written to " +
               std::string(format->extension) + " files",
           "allowed for " + std::string(format->extension) + ": \"auto\", " + names);
  }
  if (out.tiled && extension == ".png")
    r.fail(r.node("tiled"), r.fullKey("tiled"), "PNG files have no tiles",
           allowed("a .tif, .tiff or .exr output, or tiled = false (PNG is written a strip of "
                   "rows at a time)"));
  if (out.tiled && (extension == ".tif" || extension == ".tiff") &&
      out.tileSize % kTiffTileMultiple != 0)
    r.fail(r.node("tile_size") != nullptr ? r.node("tile_size") : r.node("tiled"),
           r.fullKey("tile_size"),
           "a tiled TIFF's tiles are " + std::to_string(out.tileSize) + " pixels wide",
           allowed("a multiple of " + std::to_string(kTiffTileMultiple) + " (16, 32, 64, ...)"));
  r.finish();
}

std::string formatVec(const glm::dvec3& v) {
  return "(" + formatNumber(v.x) + ", " + formatNumber(v.y) + ", " + formatNumber(v.z) + ")";
}

void readCamera(TableReader r, CameraSettings& cam) {
  cam.projection = r.choice("projection", kProjectionNames, cam.projection);
  cam.position = r.optionalVec3("position", kAnyFinite);
  cam.lookAt = r.optionalVec3("look_at", kAnyFinite);
  cam.up = r.vec3("up", kAnyFinite, cam.up);
  cam.fov = r.number("fov", openOpen(0.0, kMaxFov), cam.fov);
  cam.viewHeight = r.optionalNumber("view_height", kPositive);

  if (cam.up == glm::dvec3(0.0))
    r.fail(r.node("up"), r.fullKey("up"), "the up vector is zero", allowed("a nonzero vector"));
  if (cam.position && cam.lookAt) {
    const glm::dvec3 view = *cam.lookAt - *cam.position;
    if (view == glm::dvec3(0.0))
      r.fail(r.node("look_at"), r.fullKey("look_at"),
             "look_at " + formatVec(*cam.lookAt) + " equals camera.position",
             allowed("a point other than camera.position"));
    const double sine = glm::length(glm::cross(glm::normalize(cam.up), glm::normalize(view)));
    if (sine < kMinUpViewSine) {
      const toml::node* at = r.node("up") != nullptr ? r.node("up") : r.node("look_at");
      r.fail(at, r.fullKey("up"),
             "up " + formatVec(cam.up) +
                 " is parallel to the view direction look_at - position = " + formatVec(view),
             allowed("any nonzero vector not parallel to the view direction"));
    }
  }
  if (cam.viewHeight && cam.projection != Projection::Orthographic)
    r.fail(r.node("view_height"), r.fullKey("view_height"),
           "only used by the orthographic projection, but camera.projection is " +
               quote(nameOf(kProjectionNames, cam.projection)),
           allowed("view_height with projection = \"orthographic\"; fov for \"perspective\""));
  r.finish();
}

void readQuake(TableReader& r, DataSettings& data, const fs::path& /*baseDir*/) {
  QuakeSettings& q = data.quake;
  q.dims = r.ivec3("dims", kGridDim, q.dims);
  const std::int64_t points = std::int64_t{q.dims.x} * q.dims.y * q.dims.z;
  if (points > kMaxGridPoints)
    r.fail(r.node("dims"), r.fullKey("dims"),
           std::to_string(q.dims.x) + " x " + std::to_string(q.dims.y) + " x " +
               std::to_string(q.dims.z) + " = " + std::to_string(points) +
               " grid points is too many",
           allowed("each in " + kGridDim.describe() + " with a product of at most " +
                   std::to_string(kMaxGridPoints)));
  q.spacing = r.vec3("spacing", kPositive, q.spacing);
  q.origin = r.vec3("origin", kAnyFinite, q.origin);
  q.vp = r.number("vp", kPositive, q.vp);
  q.vs = r.number("vs", kPositive, q.vs);
  if (q.vs >= q.vp) {
    const toml::node* at = r.node("vs") != nullptr ? r.node("vs") : r.node("vp");
    r.fail(at, r.fullKey("vs"),
           "the S speed data.vs = " + formatNumber(q.vs) +
               " is not less than the P speed data.vp = " + formatNumber(q.vp),
           allowed("0 < vs < vp"));
  }
  q.density = r.number("density", kPositive, q.density);
  q.moment = r.number("moment", kPositive, q.moment);
  q.stf = r.choice("stf", kStfNames, q.stf);
  q.duration = r.number("duration", kPositive, q.duration);
  q.strike = r.number("strike", closed(0.0, kFullTurn), q.strike);
  q.dip = r.number("dip", closed(0.0, kRightAngle), q.dip);
  q.rake = r.number("rake", closed(-kHalfTurn, kHalfTurn), q.rake);
  q.sourcePosition = r.optionalVec3("source_position", kAnyFinite);
  TableReader b = r.table("basin");
  BasinSettings& basin = q.basin;
  basin.enabled = b.boolean("enabled", b.raw() != nullptr);
  basin.center = b.optionalVec2("center", kAnyFinite);
  basin.radii = b.optionalVec2("radii", kPositive);
  basin.depth = b.optionalNumber("depth", kPositive);
  basin.vsSurface = b.number("vs_surface", kPositive, basin.vsSurface);
  basin.vsFloor = b.number("vs_floor", kPositive, basin.vsFloor);
  basin.vsRock = b.number("vs_rock", kPositive, basin.vsRock);
  if (!(basin.vsSurface < basin.vsFloor && basin.vsFloor < basin.vsRock))
    b.fail(b.raw(), b.fullKey("vs_floor"),
           "the speeds must rise from the sediment to the rock: vs_surface " +
               formatNumber(basin.vsSurface) + ", vs_floor " + formatNumber(basin.vsFloor) +
               ", vs_rock " + formatNumber(basin.vsRock),
           allowed("vs_surface < vs_floor < vs_rock"));
  b.finish();
}

constexpr IntRange kComponentCounts{1, 3};
constexpr std::string_view kComponentsAllowed = "1 (a scalar volume) or 3 (vectors)";
// One file per component at most, and a table's columns: generous, but a typo stays a typo.
constexpr std::size_t kMaxTableColumns = 4096;

int readComponents(TableReader& r, int fallback) {
  const int c = r.integer("components", kComponentCounts, fallback);
  if (c == 2)
    r.fail(r.node("components"), r.fullKey("components"), "2 components are not a field",
           allowed(kComponentsAllowed));
  return c;
}

fs::path resolvedPath(const std::string& file, const fs::path& baseDir) {
  fs::path path = file;
  if (path.is_relative() && !baseDir.empty()) path = baseDir / path;
  return path.lexically_normal();
}

// `file` with the series keys first, stride and count. Required only when the table exists: the
// other-source probe in readData runs every reader on no table at all.
FileSeriesSettings readSeries(TableReader& r, const std::string& file, const fs::path& baseDir) {
  FileSeriesSettings f;
  f.pattern = resolvedPath(file, baseDir);
  f.first = r.integer("first", IntRange{0, kInt64Max}, f.first);
  f.stride = r.integer("stride", IntRange{1, kInt64Max}, f.stride);
  if (const toml::node* n = r.node("count"); n != nullptr)
    f.count = r.integer("count", IntRange{1, kInt64Max}, std::int64_t{1});
  else
    r.integer("count", IntRange{1, kInt64Max}, std::int64_t{1});  // known, even when absent
  return f;
}

std::string requiredFile(TableReader& r, std::string_view what) {
  const std::string file = r.string("file", "", what);
  if (file.empty() && r.raw() != nullptr)
    r.fail(
        r.node("file") != nullptr ? r.node("file") : r.raw(), r.fullKey("file"),
        r.node("file") == nullptr ? "missing: the data file is required" : "the file name is empty",
        allowed(what));
  return file;
}

constexpr std::string_view kPatternAllowed =
    "a file name, or a printf pattern such as \"v_%04d.npy\" for one file per timestep";

void readGridPlacement(TableReader& r, glm::dvec3& spacing, glm::dvec3& origin) {
  spacing = r.vec3("spacing", kPositive, spacing);
  origin = r.vec3("origin", kAnyFinite, origin);
}

void readRaw(TableReader& r, DataSettings& data, const fs::path& baseDir) {
  RawSettings& raw = data.raw;
  raw.components = readComponents(r, raw.components);
  const std::string one = r.string("file", "", kPatternAllowed);
  const auto many = r.strings("files", kComponentCounts.hi, "one file (or pattern) per component");
  if (r.raw() != nullptr) {
    if (!one.empty() && many)
      r.fail(r.node("files"), r.fullKey("files"), "both file and files are given",
             allowed("file (components interleaved) or files (one per component)"));
    if (one.empty() && !many)
      r.fail(r.raw(), r.fullKey("file"), "missing: the data file is required",
             allowed("file (components interleaved) or files (one per component)"));
    if (many && many->size() != static_cast<std::size_t>(raw.components))
      r.fail(r.node("files"), r.fullKey("files"),
             std::to_string(many->size()) + " files for " + std::to_string(raw.components) +
                 " components",
             allowed("one file per component, or file for interleaved components"));
  }
  const std::vector<std::string> names = many ? *many : std::vector<std::string>{one};
  raw.files.clear();
  for (const std::string& name : names) raw.files.push_back(readSeries(r, name, baseDir));
  if (names.empty()) readSeries(r, "", baseDir);
  raw.type = r.choice("type", kSampleTypeNames, raw.type);
  raw.byteOrder = r.choice("byte_order", kByteOrderNames, raw.byteOrder);
  raw.dims = r.ivec3("dims", kGridDim, raw.dims);
  if (r.raw() != nullptr && r.node("dims") == nullptr)
    r.fail(r.raw(), r.fullKey("dims"), "missing: raw files carry no grid size",
           allowed("3 integers [nx, ny, nz], x fastest in the file"));
  readGridPlacement(r, raw.spacing, raw.origin);
  if (r.node("timesteps") != nullptr)
    raw.timesteps = r.integer("timesteps", IntRange{1, kInt64Max}, std::int64_t{1});
  else
    r.integer("timesteps", IntRange{1, kInt64Max}, std::int64_t{1});
  raw.headerBytes = static_cast<std::uint64_t>(r.integer(
      "header_bytes", IntRange{0, kInt64Max}, static_cast<std::int64_t>(raw.headerBytes)));
}

void readNpy(TableReader& r, DataSettings& data, const fs::path& baseDir) {
  NpySettings& npy = data.npy;
  npy.components = readComponents(r, npy.components);
  npy.file = readSeries(r, requiredFile(r, kPatternAllowed), baseDir);
  readGridPlacement(r, npy.spacing, npy.origin);
}

void readVtk(TableReader& r, DataSettings& data, const fs::path& baseDir) {
  VtkSettings& vtk = data.vtk;
  vtk.components = readComponents(r, vtk.components);
  vtk.file = readSeries(r, requiredFile(r, kPatternAllowed), baseDir);
  vtk.vectors = r.string("vectors", vtk.vectors, "the name of a VECTORS (or SCALARS) array");
}

void readTable(TableReader& r, DataSettings& data, const fs::path& baseDir) {
  TableSettings& t = data.table;
  t.components = readComponents(r, t.components);
  t.file = readSeries(r, requiredFile(r, kPatternAllowed), baseDir);
  t.columns = r.strings("columns", kMaxTableColumns, "the column names in file order")
                  .value_or(std::vector<std::string>{});
  constexpr std::string_view kColumn = "a column name";
  t.x = r.string("x", t.x, kColumn);
  t.y = r.string("y", t.y, kColumn);
  t.z = r.string("z", t.z, kColumn);
  t.vx = r.string("vx", t.vx, kColumn);
  t.vy = r.string("vy", t.vy, kColumn);
  t.vz = r.string("vz", t.vz, kColumn);
  if (!t.columns.empty()) {
    const std::vector<std::string> needed = t.components == 3
                                                ? std::vector{t.x, t.y, t.z, t.vx, t.vy, t.vz}
                                                : std::vector{t.x, t.y, t.z, t.vx};
    for (const std::string& name : needed)
      if (std::ranges::find(t.columns, name) == t.columns.end())
        r.fail(r.node("columns"), r.fullKey("columns"),
               "no column named " + quote(name) + " among " + quoteNames(t.columns),
               allowed("columns that include x, y, z, vx, vy, vz (or the names those keys give)"));
  }
}

// Writing helpers, up here because each data source's writer sits beside its reader.
toml::array toArray(std::span<const double> values) {
  toml::array a;
  for (const double v : values) a.push_back(v);
  return a;
}
toml::array toArray(const glm::dvec3& v) {
  return toArray(std::array{v.x, v.y, v.z});
}
toml::array toArray(const glm::dvec2& v) {
  return toArray(std::array{v.x, v.y});
}

template <class T>
void setIf(toml::table& t, std::string_view key, const std::optional<T>& value) {
  if (!value) return;
  if constexpr (std::is_same_v<T, double>)
    t.insert_or_assign(key, *value);
  else
    t.insert_or_assign(key, toArray(*value));
}

void writeQuake(const DataSettings& data, toml::table& t) {
  const QuakeSettings& q = data.quake;
  t.insert_or_assign("dims", toml::array{q.dims.x, q.dims.y, q.dims.z});
  t.insert_or_assign("spacing", toArray(q.spacing));
  t.insert_or_assign("origin", toArray(q.origin));
  t.insert_or_assign("vp", q.vp);
  t.insert_or_assign("vs", q.vs);
  t.insert_or_assign("density", q.density);
  t.insert_or_assign("moment", q.moment);
  t.insert_or_assign("stf", nameOf(kStfNames, q.stf));
  t.insert_or_assign("duration", q.duration);
  t.insert_or_assign("strike", q.strike);
  t.insert_or_assign("dip", q.dip);
  t.insert_or_assign("rake", q.rake);
  setIf(t, "source_position", q.sourcePosition);
  if (q.basin != BasinSettings{}) {
    const BasinSettings& b = q.basin;
    toml::table basin{{"enabled", b.enabled},
                      {"vs_surface", b.vsSurface},
                      {"vs_floor", b.vsFloor},
                      {"vs_rock", b.vsRock}};
    setIf(basin, "center", b.center);
    setIf(basin, "radii", b.radii);
    setIf(basin, "depth", b.depth);
    t.insert_or_assign("basin", basin);
  }
}

void writeSeries(const FileSeriesSettings& f, toml::table& t) {
  t.insert_or_assign("first", f.first);
  t.insert_or_assign("stride", f.stride);
  if (f.count) t.insert_or_assign("count", *f.count);
}

toml::array toStrings(const std::vector<std::string>& names) {
  toml::array a;
  for (const std::string& name : names) a.push_back(name);
  return a;
}

void writeRaw(const DataSettings& data, toml::table& t) {
  const RawSettings& raw = data.raw;
  t.insert_or_assign("components", raw.components);
  if (raw.files.size() == 1) {
    t.insert_or_assign("file", raw.files.front().pattern.string());
  } else {
    toml::array files;
    for (const FileSeriesSettings& f : raw.files) files.push_back(f.pattern.string());
    t.insert_or_assign("files", files);
  }
  if (!raw.files.empty()) writeSeries(raw.files.front(), t);
  t.insert_or_assign("type", nameOf(kSampleTypeNames, raw.type));
  t.insert_or_assign("byte_order", nameOf(kByteOrderNames, raw.byteOrder));
  t.insert_or_assign("dims", toml::array{raw.dims.x, raw.dims.y, raw.dims.z});
  t.insert_or_assign("spacing", toArray(raw.spacing));
  t.insert_or_assign("origin", toArray(raw.origin));
  if (raw.timesteps) t.insert_or_assign("timesteps", *raw.timesteps);
  t.insert_or_assign("header_bytes", static_cast<std::int64_t>(raw.headerBytes));
}

void writeNpy(const DataSettings& data, toml::table& t) {
  t.insert_or_assign("components", data.npy.components);
  t.insert_or_assign("file", data.npy.file.pattern.string());
  writeSeries(data.npy.file, t);
  t.insert_or_assign("spacing", toArray(data.npy.spacing));
  t.insert_or_assign("origin", toArray(data.npy.origin));
}

void writeVtk(const DataSettings& data, toml::table& t) {
  t.insert_or_assign("components", data.vtk.components);
  t.insert_or_assign("file", data.vtk.file.pattern.string());
  writeSeries(data.vtk.file, t);
  t.insert_or_assign("vectors", data.vtk.vectors);
}

void writeTable(const DataSettings& data, toml::table& t) {
  const TableSettings& table = data.table;
  t.insert_or_assign("components", table.components);
  t.insert_or_assign("file", table.file.pattern.string());
  writeSeries(table.file, t);
  if (!table.columns.empty()) t.insert_or_assign("columns", toStrings(table.columns));
  t.insert_or_assign("x", table.x);
  t.insert_or_assign("y", table.y);
  t.insert_or_assign("z", table.z);
  t.insert_or_assign("vx", table.vx);
  t.insert_or_assign("vy", table.vy);
  t.insert_or_assign("vz", table.vz);
}

// [data] source = "hdf5" and source = "xdmf" (scene/hdf5_reader.h, scene/xdmf_reader.h): their
// keys, read and written here in one block.
constexpr std::size_t kMaxScalarSources = 64;

// scalars = { name = "where", ... }: a named per-point scalar and the dataset or attribute that
// holds it.
std::vector<ScalarSource> readScalarSources(TableReader& r, std::string_view what) {
  TableReader t = r.table("scalars");
  std::vector<ScalarSource> out;
  if (t.raw() == nullptr) return out;
  if (t.raw()->size() > kMaxScalarSources)
    r.fail(r.node("scalars"), r.fullKey("scalars"),
           std::to_string(t.raw()->size()) + " scalars are too many",
           allowed("up to " + std::to_string(kMaxScalarSources)));
  for (auto&& [key, value] : *t.raw()) {
    const std::string where = t.string(key.str(), "", what);
    if (where.empty()) t.fail(&value, t.fullKey(key.str()), "the name is empty", allowed(what));
    out.push_back({std::string(key.str()), where});
  }
  t.finish();
  return out;
}

toml::table writeScalarSources(const std::vector<ScalarSource>& scalars) {
  toml::table t;
  for (const ScalarSource& s : scalars) t.insert_or_assign(s.name, s.path);
  return t;
}

// components = ["x", "y", "z"]: three names, or none.
std::vector<std::string> readComponentNames(TableReader& r, std::string_view what) {
  constexpr std::size_t kVectorComponents = 3;
  const auto names = r.strings("components", kVectorComponents, what);
  if (names && names->size() != kVectorComponents)
    r.fail(r.node("components"), r.fullKey("components"),
           std::to_string(names->size()) + " names for a vector's 3 components", allowed(what));
  return names.value_or(std::vector<std::string>{});
}

constexpr std::string_view kDatasetAllowed =
    "an HDF5 dataset path such as \"/PartType1/Velocities\"";
// Gadget writes PartType0 to PartType5, SWIFT up to PartType7; more is a typo.
constexpr IntRange kParticleTypes{0, 99};

void readHdf5(TableReader& r, DataSettings& data, const fs::path& baseDir) {
  Hdf5Settings& h = data.hdf5;
  h.file = readSeries(r, requiredFile(r, kPatternAllowed), baseDir);
  h.preset = r.choice("preset", kHdf5PresetNames, h.preset);
  h.particles = r.integer("particles", kParticleTypes, h.particles);
  h.vectors = r.string("vectors", h.vectors, kDatasetAllowed);
  h.components = readComponentNames(r, "three dataset paths [x, y, z]");
  h.positions = r.string("positions", h.positions, kDatasetAllowed);
  h.scalars = readScalarSources(r, kDatasetAllowed);
  readGridPlacement(r, h.spacing, h.origin);
  constexpr std::string_view kAttribute =
      "an attribute of 3 numbers: \"name\" (of the vectors' dataset) or \"/object@name\"";
  h.spacingAttribute = r.string("spacing_attribute", h.spacingAttribute, kAttribute);
  h.originAttribute = r.string("origin_attribute", h.originAttribute, kAttribute);
  if (r.raw() == nullptr) return;
  if (!h.vectors.empty() && !h.components.empty())
    r.fail(r.node("components"), r.fullKey("components"), "both vectors and components are given",
           allowed("vectors (one (…, 3) dataset) or components (three scalar datasets)"));
  if (h.vectors.empty() && h.components.empty() && h.preset != Hdf5Preset::Gadget)
    r.fail(r.raw(), r.fullKey("vectors"), "missing: no dataset holds the vectors",
           allowed("vectors = \"/dataset\", components = [\"/x\", \"/y\", \"/z\"], or preset = "
                   "\"gadget\""));
}

void writeHdf5(const DataSettings& data, toml::table& t) {
  const Hdf5Settings& h = data.hdf5;
  t.insert_or_assign("file", h.file.pattern.string());
  writeSeries(h.file, t);
  t.insert_or_assign("preset", nameOf(kHdf5PresetNames, h.preset));
  t.insert_or_assign("particles", h.particles);
  if (!h.vectors.empty()) t.insert_or_assign("vectors", h.vectors);
  if (!h.components.empty()) t.insert_or_assign("components", toStrings(h.components));
  if (!h.positions.empty()) t.insert_or_assign("positions", h.positions);
  if (!h.scalars.empty()) t.insert_or_assign("scalars", writeScalarSources(h.scalars));
  t.insert_or_assign("spacing", toArray(h.spacing));
  t.insert_or_assign("origin", toArray(h.origin));
  if (!h.spacingAttribute.empty()) t.insert_or_assign("spacing_attribute", h.spacingAttribute);
  if (!h.originAttribute.empty()) t.insert_or_assign("origin_attribute", h.originAttribute);
}

void readXdmf(TableReader& r, DataSettings& data, const fs::path& baseDir) {
  XdmfSettings& x = data.xdmf;
  x.file = readSeries(r, requiredFile(r, kPatternAllowed), baseDir);
  constexpr std::string_view kAttributeName = "the Name of an XDMF <Attribute>";
  x.vectors = r.string("vectors", x.vectors, kAttributeName);
  x.components = readComponentNames(r, "three scalar attribute names [x, y, z]");
  x.scalars = readScalarSources(r, kAttributeName);
  if (r.raw() != nullptr && !x.vectors.empty() && !x.components.empty())
    r.fail(r.node("components"), r.fullKey("components"), "both vectors and components are given",
           allowed("vectors (a Vector attribute) or components (three scalar attributes)"));
}

void writeXdmf(const DataSettings& data, toml::table& t) {
  const XdmfSettings& x = data.xdmf;
  t.insert_or_assign("file", x.file.pattern.string());
  writeSeries(x.file, t);
  t.insert_or_assign("vectors", x.vectors);
  if (!x.components.empty()) t.insert_or_assign("components", toStrings(x.components));
  if (!x.scalars.empty()) t.insert_or_assign("scalars", writeScalarSources(x.scalars));
}

// Each data source reads and writes its own keys of [data]; a key is allowed only with its
// source.
struct DataSource {
  std::string_view name;
  DataSourceKind value;
  void (*read)(TableReader&, DataSettings&, const fs::path&);
  void (*write)(const DataSettings&, toml::table&);
};
constexpr std::array kDataSources{
    DataSource{"quake", DataSourceKind::Quake, &readQuake, &writeQuake},
    DataSource{"raw", DataSourceKind::Raw, &readRaw, &writeRaw},
    DataSource{"npy", DataSourceKind::Npy, &readNpy, &writeNpy},
    DataSource{"vtk", DataSourceKind::Vtk, &readVtk, &writeVtk},
    DataSource{"table", DataSourceKind::Table, &readTable, &writeTable},
    DataSource{"hdf5", DataSourceKind::Hdf5, &readHdf5, &writeHdf5},
    DataSource{"xdmf", DataSourceKind::Xdmf, &readXdmf, &writeXdmf},
};

const DataSource& dataSource(DataSourceKind kind) {
  const auto source = std::ranges::find(kDataSources, kind, &DataSource::value);
  if (source == kDataSources.end())
    throw SceneError("data source " + std::to_string(static_cast<int>(kind)) + " has no reader");
  return *source;
}

void readData(TableReader r, DataSettings& data, const fs::path& baseDir) {
  data.source = r.choice("source", kDataSources, data.source);
  const bool analytic = data.source == DataSourceKind::Quake;
  data.time = r.number("time", kAnyFinite, data.time);
  if (r.node("timestep") != nullptr) {
    data.timestep = r.integer("timestep", IntRange{0, kInt64Max}, std::int64_t{0});
    // Both in the file is a contradiction; a --set of one of them simply wins over the file.
    const toml::node* time = r.node("time");
    if (time != nullptr && !r.origins().fromOverride(*time) &&
        !r.origins().fromOverride(*r.node("timestep")))
      r.fail(r.node("timestep"), r.fullKey("timestep"), "both time and timestep are given",
             allowed("one of them: time (seconds) or timestep (an index)"));
    if (time != nullptr && r.origins().fromOverride(*time)) data.timestep.reset();
  } else {
    r.integer("timestep", IntRange{0, kInt64Max}, std::int64_t{0});
    // A file's frame is a timestep; without time or timestep it is the first one.
    if (!analytic && r.node("time") == nullptr) data.timestep = 0;
  }
  data.timeStart = r.number("time_start", kAnyFinite, data.timeStart);
  data.timeStep = r.number("time_step", kPositive, analytic ? kQuakeTimeStep : kFileTimeStep);
  const DataSource& source = dataSource(data.source);
  source.read(r, data, baseDir);
  r.setTitle("[data] with source = " + quote(source.name));

  if (r.raw() != nullptr) {
    for (const DataSource& other : kDataSources) {
      if (other.value == data.source) continue;
      // Run the other source's reader on nothing just to learn which keys it takes.
      TableReader probe(r.origins(), nullptr, r.path());
      DataSettings scratch;
      other.read(probe, scratch, baseDir);
      for (auto&& [key, value] : *r.raw())
        if (!r.knows(key.str()) && probe.knows(key.str()))
          r.fail(&value, r.fullKey(key.str()),
                 "only allowed with data.source = " + quote(other.name),
                 "[data] with source = " + quote(source.name) + " takes: " + r.knownList());
    }
  }
  r.finish();
}

void readDipole(TableReader r, DipoleSettings& d) {
  d.exponent = r.number("exponent", atLeast(1.0), d.exponent);
  d.ka = r.number("ka", closed(0.0, kMaxCoefficient), d.ka);
  d.kd = r.number("kd", closed(0.0, kMaxCoefficient), d.kd);
  d.ks = r.number("ks", closed(0.0, kMaxCoefficient), d.ks);
  r.finish();
}

void readCross(TableReader r, CrossSettings& c) {
  // Beyond 45° the four arms would merge into the whole head.
  c.armAngle = r.number("arm_angle", openClosed(0.0, 45.0), c.armAngle);
  c.spotAngle = r.number("spot_angle", closed(0.0, 90.0), c.spotAngle);
  r.finish();
}

// As many bands as the ring texture can hold (materials::kMaxRings).
constexpr std::size_t kMaxRingIntervals = 8;

void readRings(TableReader r, RingSettings& s) {
  s.intervals = r.intervals("intervals", kMaxRingIntervals, s.intervals);
  s.color = r.vec3("color", kUnitInterval, s.color);
  r.finish();
}

void readTriglyph(TableReader r, TriglyphSettings& t) {
  t.radiusRatio = r.number("radius_ratio", openClosed(0.0, 1.0), t.radiusRatio);
  // Above 1 the head is wider than the tail: allowed, it is still a convex prism.
  t.taper = r.number("taper", openClosed(0.0, 4.0), t.taper);
  t.edgeWidth = r.number("edge_width", closed(0.0, 1.0), t.edgeWidth);
  r.finish();
}

void readTwig(TableReader r, TwigSettings& t) {
  t.lengthScale = r.optionalNumber("length_scale", kPositive);
  t.radiusRatio = r.number("radius_ratio", openClosed(0.0, 1.0), t.radiusRatio);
  r.finish();
}

// Widest halo: ten glyph sizes or a thousand pixels are already far past any useful outline.
constexpr double kMaxHaloWidth = 1000.0;

void readHalo(TableReader r, HaloSettings& h) {
  h.style = r.choice("style", kHaloStyleNames, h.style);
  h.width = r.number("width", openClosed(0.0, kMaxHaloWidth), h.width);
  h.units = r.choice("units", kHaloUnitNames, h.units);
  h.color = r.vec3("color", kUnitInterval, h.color);
  h.castsAo = r.boolean("casts_ao", h.castsAo);
  h.castsShadows = r.boolean("casts_shadows", h.castsShadows);
  r.finish();
}

void readComet(TableReader r, CometSettings& c) {
  // The head is at most the whole comet (2 · size long): beyond 1 the tail would vanish.
  c.headRatio = r.number("head_ratio", openClosed(0.0, 1.0), c.headRatio);
  r.finish();
}

void readArrow(TableReader r, ArrowSettings& a) {
  a.shaftRatio = r.number("shaft_ratio", openClosed(0.0, 1.0), a.shaftRatio);
  // The head fits in the arrow's length of 2 · size.
  a.headLengthRatio = r.number("head_length_ratio", openClosed(0.0, 2.0), a.headLengthRatio);
  a.headRadiusRatio = r.number("head_radius_ratio", openClosed(0.0, 1.0), a.headRadiusRatio);
  if (a.headRadiusRatio < a.shaftRatio) {
    r.fail(r.node("head_radius_ratio"), r.fullKey("head_radius_ratio"),
           formatNumber(a.headRadiusRatio) +
               " is narrower than the shaft (shaft_ratio = " + formatNumber(a.shaftRatio) + ")",
           allowed("head_radius_ratio >= shaft_ratio"));
  }
  a.base = r.choice("base", kArrowBaseNames, a.base);
  r.finish();
}

void readGlyphs(TableReader r, GlyphSettings& g) {
  g.shape = r.choice("shape", kShapeNames, g.shape);
  g.texture = r.choice("texture", kTextureNames, g.texture);
  g.size = r.optionalNumber("size", kPositive);
  g.ellipsoidRatio = r.number("ellipsoid_ratio", openClosed(0.0, 1.0), g.ellipsoidRatio);
  g.scale = r.choice("scale", kScaleNames, g.scale);
  g.scaleFactor = r.number("scale_factor", kPositive, g.scaleFactor);
  g.magnitudeMax = r.optionalNumber("magnitude_max", kPositive);
  g.minScale = r.number("min_scale", closedOpen(0.0, 1.0), g.minScale);
  // materials owns the list, so a new colormap needs no change here.
  static const std::vector<std::string> kColormapNames = materials::Colormap::names();
  g.colormap = r.choice("colormap", kColormapNames, g.colormap);
  g.colorRange = r.optionalVec2("color_range", kAnyFinite);
  if (g.colorRange && !(g.colorRange->x < g.colorRange->y))
    r.fail(r.node("color_range"), r.fullKey("color_range"),
           "the low end " + formatNumber(g.colorRange->x) + " is not below the high end " +
               formatNumber(g.colorRange->y),
           allowed("[lo, hi] with lo < hi"));
  g.color = r.optionalVec3("color", kUnitInterval);
  g.jitter = r.number("jitter", closed(0.0, kMaxJitter), g.jitter);
  g.zeroVectors = r.choice("zero_vectors", kZeroVectorNames, g.zeroVectors);
  g.opacity = r.number("opacity", openClosed(0.0, 1.0), g.opacity);
  g.visibilityTo = r.choice("visibility_to", kVisibilityTargetNames, g.visibilityTo);
  g.scaleBy = r.string("scale_by", g.scaleBy, kQuantityNames);
  if (g.scaleBy.empty())
    r.fail(r.node("scale_by"), r.fullKey("scale_by"), "the name is empty", allowed(kQuantityNames));
  if (const auto points = r.points("bezier", kBezierMinPoints, kBezierMaxPoints)) {
    g.bezier.points = *points;
    if (const std::string why = validateBezier(g.bezier); !why.empty())
      r.fail(r.node("bezier"), r.fullKey("bezier"), why,
             allowed(std::to_string(kBezierMinPoints) + " to " + std::to_string(kBezierMaxPoints) +
                     " points in [0, 1]^2, the first at x = 0, the last at x = 1, x never "
                     "decreasing"));
  }
  {
    TableReader h = r.table("history");
    g.history.p = h.number("p", kPositive, g.history.p);
    g.history.s = h.number("s", atLeast(0.0), g.history.s);
    g.history.c = h.number("c", kAnyFinite, g.history.c);
    h.finish();
    TableReader o = r.table("orientation_difference");
    g.orientationDifference.metric =
        o.choice("metric", kOrientationMetricNames, g.orientationDifference.metric);
    o.finish();
  }
  g.colorBy = r.string("color_by", g.colorBy, kQuantityNames);
  if (g.colorBy.empty())
    r.fail(r.node("color_by"), r.fullKey("color_by"), "the name is empty", allowed(kQuantityNames));
  g.autoRange = r.choice("auto_range", kAutoRangeNames, g.autoRange);
  g.colorJitter.amount =
      r.number("color_jitter", closed(0.0, kColorJitterMaxAmount), g.colorJitter.amount);
  // The defaults depend on the shape, which an override may have changed: resolve only now.
  g.dipole = defaultDipole(g.shape);
  readDipole(r.table("dipole"), g.dipole);
  readComet(r.table("comet"), g.comet);
  readTriglyph(r.table("triglyph"), g.triglyph);
  readTwig(r.table("twig"), g.twig);
  readHalo(r.table("halo"), g.halo);
  readCross(r.table("cross"), g.cross);
  readRings(r.table("rings"), g.rings);
  readArrow(r.table("arrow"), g.arrow);
  r.finish();
}

void readFilters(TableReader r, FilterSettings& f) {
  f.orientation = r.choice("orientation", kOrientationNames, f.orientation);
  f.displace = r.number("displace", atLeast(0.0), f.displace);
  r.finish();
}

// Context objects ([[context.*]], [context.box]) and the colour legend ([colorbar]).
constexpr std::size_t kMaxContextObjects = 64;  // per kind: a figure, not a scene graph
constexpr double kMaxLatticeDensity = 1e6;

std::string readQuantity(TableReader& r, std::string_view key, std::string fallback) {
  std::string name = r.string(key, std::move(fallback), kQuantityNames);
  if (name.empty())
    r.fail(r.node(key), r.fullKey(key), "the name is empty", allowed(kQuantityNames));
  return name;
}

std::optional<glm::dvec2> readRange(TableReader& r, std::string_view key) {
  auto range = r.optionalVec2(key, kAnyFinite);
  if (range && !(range->x < range->y))
    r.fail(r.node(key), r.fullKey(key),
           "the low end " + formatNumber(range->x) + " is not below the high end " +
               formatNumber(range->y),
           allowed("[lo, hi] with lo < hi"));
  return range;
}

std::string readColormap(TableReader& r, std::string fallback) {
  static const std::vector<std::string> kNames = materials::Colormap::names();
  return r.choice("colormap", kNames, std::move(fallback));
}

template <class T>
std::vector<TableReader> contextTables(TableReader& r, std::string_view key) {
  std::vector<TableReader> tables = r.tables(key);
  if (tables.size() > kMaxContextObjects)
    r.fail(r.node(key), r.fullKey(key), std::to_string(tables.size()) + " objects are too many",
           allowed("at most " + std::to_string(kMaxContextObjects)));
  return tables;
}

void readContext(TableReader r, ContextSettings& c, const fs::path& baseDir) {
  for (TableReader& t : contextTables<IsosurfaceSettings>(r, "isosurface")) {
    IsosurfaceSettings iso;
    iso.field = readQuantity(t, "field", iso.field);
    if (t.node("value") == nullptr)
      t.fail(t.raw(), t.fullKey("value"), "missing: the isovalue is required",
             allowed("a finite number in the units of `field`"));
    iso.value = t.number("value", kAnyFinite, iso.value);
    iso.color = t.vec3("color", kUnitInterval, iso.color);
    if (t.node("color_by") != nullptr)
      iso.colorBy = readQuantity(t, "color_by", "");
    else
      t.string("color_by", "", kQuantityNames);
    iso.colormap = readColormap(t, iso.colormap);
    iso.colorRange = readRange(t, "color_range");
    iso.opacity = t.number("opacity", openClosed(0.0, 1.0), iso.opacity);
    iso.texture = t.choice("texture", kContextTextureNames, iso.texture);
    iso.smoothing = t.integer("smoothing", IntRange{0, 1000}, iso.smoothing);
    if (t.node("target_faces") != nullptr)
      iso.targetFaces = t.integer("target_faces", IntRange{4, kInt64Max}, std::int64_t{4});
    else
      t.integer("target_faces", IntRange{4, kInt64Max}, std::int64_t{4});
    t.finish();
    c.isosurfaces.push_back(iso);
  }
  for (TableReader& t : contextTables<LatticeSettings>(r, "lattice")) {
    LatticeSettings l;
    l.kind = t.choice("kind", kLatticeKindNames, l.kind);
    l.density = t.number("density", openClosed(0.0, kMaxLatticeDensity), l.density);
    l.radius = t.number("radius", kPositive, l.radius);
    l.color = t.vec3("color", kUnitInterval, l.color);
    l.opacity = t.number("opacity", openClosed(0.0, 1.0), l.opacity);
    l.texture = t.choice("texture", kContextTextureNames, l.texture);
    t.finish();
    c.lattices.push_back(l);
  }
  for (TableReader& t : contextTables<SliceSettings>(r, "slice")) {
    SliceSettings sl;
    sl.axis = t.choice("axis", kAxisNames, sl.axis);
    sl.position = t.optionalNumber("position", kAnyFinite);
    sl.field = readQuantity(t, "field", sl.field);
    sl.colormap = readColormap(t, sl.colormap);
    sl.colorRange = readRange(t, "color_range");
    sl.opacity = t.number("opacity", openClosed(0.0, 1.0), sl.opacity);
    sl.texture = t.choice("texture", kContextTextureNames, sl.texture);
    t.finish();
    c.slices.push_back(sl);
  }
  for (TableReader& t : contextTables<PlaneSettings>(r, "plane")) {
    PlaneSettings pl;
    pl.kind = t.choice("kind", kPlaneKindNames, pl.kind);
    pl.origin = t.vec3("origin", kAnyFinite, pl.origin);
    pl.edgeU = t.vec3("edge_u", kAnyFinite, pl.edgeU);
    pl.edgeV = t.vec3("edge_v", kAnyFinite, pl.edgeV);
    if (glm::length(glm::cross(pl.edgeU, pl.edgeV)) == 0.0)
      t.fail(t.node("edge_v") != nullptr ? t.node("edge_v") : t.raw(), t.fullKey("edge_v"),
             "edge_u and edge_v span no area", allowed("two non-parallel, non-zero edges"));
    pl.color = t.vec3("color", kUnitInterval, pl.color);
    const std::string image = t.string("image", "", "an image file OpenImageIO reads");
    if (!image.empty()) pl.image = resolvedPath(image, baseDir);
    if (pl.kind == PlaneKind::Map && image.empty())
      t.fail(t.raw(), t.fullKey("image"), "missing: a map plane shows an image",
             allowed("an image file OpenImageIO reads (PNG, TIFF, JPEG, EXR, ...)"));
    TableReader data = t.table("data");
    if (pl.kind == PlaneKind::Fault) {
      if (data.raw() == nullptr)
        t.fail(t.raw(), t.fullKey("data"), "missing: a fault plane shows a 2-D field",
               allowed("a [" + t.fullKey("data") +
                       "] table with source = \"raw\", \"npy\" or \"vtk\" and components = 1"));
      pl.data.source = DataSourceKind::Raw;
      readData(data, pl.data, baseDir);
      const int components = pl.data.source == DataSourceKind::Raw   ? pl.data.raw.components
                             : pl.data.source == DataSourceKind::Npy ? pl.data.npy.components
                             : pl.data.source == DataSourceKind::Vtk ? pl.data.vtk.components
                                                                     : 0;
      if (components != 1)
        t.fail(data.raw(), data.fullKey("source"),
               "a fault plane needs a scalar file source (components = 1)",
               allowed("source = \"raw\", \"npy\" or \"vtk\" with components = 1"));
    }
    pl.colormap = readColormap(t, pl.colormap);
    pl.colorRange = readRange(t, "color_range");
    pl.opacity = t.number("opacity", openClosed(0.0, 1.0), pl.opacity);
    pl.texture = t.choice("texture", kContextTextureNames, pl.texture);
    t.finish();
    c.planes.push_back(pl);
  }
  TableReader box = r.table("box");
  c.box.enabled = box.boolean("enabled", box.raw() != nullptr);
  c.box.radius = box.number("radius", kPositive, c.box.radius);
  c.box.color = box.vec3("color", kUnitInterval, c.box.color);
  c.box.texture = box.choice("texture", kContextTextureNames, c.box.texture);
  box.finish();
  r.finish();
}

void readColorbar(TableReader r, ColorbarSettings& b, const fs::path& baseDir) {
  b.enabled = r.boolean("enabled", r.raw() != nullptr);
  if (r.node("title") != nullptr)
    b.title = r.string("title", "", "any text");
  else
    r.string("title", "", "any text");
  b.units = r.string("units", b.units, "any text, e.g. \"m/s\"");
  b.corner = r.choice("corner", kCornerNames, b.corner);
  b.orientation = r.choice("orientation", kBarOrientationNames, b.orientation);
  b.length = r.number("length", openClosed(0.0, 1.0), b.length);
  b.thickness = r.number("thickness", openClosed(0.0, 0.5), b.thickness);
  constexpr const char* kFormats = "\"auto\" or a printf format for one double, e.g. \"%.2f\"";
  b.format = r.string("format", b.format, kFormats);
  if (const std::optional<std::string> problem = tickFormatProblem(b.format))
    r.fail(r.node("format"), r.fullKey("format"), *problem, allowed(kFormats));
  b.background = r.boolean("background", b.background);
  const std::string svg = r.string("svg", "", "a file name ending in .svg");
  if (!svg.empty()) b.svg = resolvedPath(svg, baseDir);
  r.finish();
}

void readDepthCue(TableReader r, DepthCueSettings& d) {
  d.enabled = r.boolean("enabled", r.raw() != nullptr);
  d.start = r.optionalNumber("start", atLeast(0.0));
  d.end = r.optionalNumber("end", kPositive);
  if (d.start && d.end && !(*d.start < *d.end))
    r.fail(r.node("end"), r.fullKey("end"),
           "end " + formatNumber(*d.end) + " is not beyond start " + formatNumber(*d.start),
           allowed("start < end"));
  d.minimum = r.number("minimum", kUnitInterval, d.minimum);
  r.finish();
}

void readLighting(TableReader r, LightingSettings& l) {
  l.ambient = r.number("ambient", closed(0.0, kMaxCoefficient), l.ambient);

  TableReader ao = r.table("ao");
  l.ao.samples = ao.integer("samples", kAoSamples, l.ao.samples);
  l.ao.distance = ao.optionalNumber("distance", kPositive);
  l.ao.strength = ao.number("strength", kUnitInterval, l.ao.strength);
  l.ao.mode = ao.choice("mode", kAoModeNames, l.ao.mode);
  ao.finish();

  TableReader light = r.table("light");
  l.light.direction = light.vec3("direction", kAnyFinite, l.light.direction);
  if (l.light.direction == glm::dvec3(0.0))
    light.fail(light.node("direction"), light.fullKey("direction"), "the direction is zero",
               allowed("a nonzero vector"));
  l.light.intensity = light.number("intensity", closed(0.0, kMaxLightIntensity), l.light.intensity);
  l.light.shadows = light.boolean("shadows", l.light.shadows);
  light.finish();
  readDepthCue(r.table("fog"), l.fog);
  readDepthCue(r.table("attenuation"), l.attenuation);
  r.finish();
}

constexpr IntRange kSsaoSamples{1, 256};
// Noise offsets of more than a few texels smear the occlusion instead of dithering it.
constexpr double kMaxSsaoNoise = 4.0;

void readPreview(TableReader r, PreviewSettings& p) {
  TableReader ssao = r.table("ssao");
  SsaoSettings& a = p.ssao;
  a.enabled = ssao.boolean("enabled", a.enabled);
  a.method = ssao.choice("method", kSsaoMethodNames, a.method);
  a.samples = ssao.integer("samples", kSsaoSamples, a.samples);
  a.radius = ssao.optionalNumber("radius", kPositive);
  a.bias = ssao.optionalNumber("bias", atLeast(0.0));
  a.thickness = ssao.optionalNumber("thickness", kPositive);
  a.blurRadius = ssao.optionalNumber("blur_radius", kPositive);
  a.exaggeration = ssao.number("exaggeration", kPositive, a.exaggeration);
  a.noise = ssao.number("noise", closed(0.0, kMaxSsaoNoise), a.noise);
  a.nearPlane = ssao.optionalNumber("near", atLeast(0.0));
  a.farPlane = ssao.optionalNumber("far", kPositive);
  if (a.nearPlane && a.farPlane && !(*a.nearPlane < *a.farPlane))
    ssao.fail(
        ssao.node("far"), ssao.fullKey("far"),
        "far " + formatNumber(*a.farPlane) + " is not beyond near " + formatNumber(*a.nearPlane),
        allowed("near < far"));
  ssao.finish();
  r.finish();
}

Scene readScene(TableReader r, const fs::path& baseDir) {
  Scene s;
  s.format = r.integer("format", IntRange{kSceneFormatVersion, kSceneFormatVersion}, s.format);
  s.seed = r.integer("seed", IntRange{0, kInt64Max}, s.seed);
  readOutput(r.table("output"), s.output, baseDir);
  readCamera(r.table("camera"), s.camera);
  readData(r.table("data"), s.data, baseDir);
  readFilters(r.table("filters"), s.filters);
  readGlyphs(r.table("glyphs"), s.glyphs);
  if (unitsPerInch(s.glyphs.halo.units) && !s.output.dpi) {
    TableReader halo = r.table("glyphs").table("halo");
    halo.fail(halo.node("units"), halo.fullKey("units"),
              quote(nameOf(kHaloUnitNames, s.glyphs.halo.units)) +
                  " is a length on the print, and the print has no resolution",
              allowed("units \"size\" or \"pixels\"; or give output.dpi or output.print"));
  }
  readContext(r.table("context"), s.context, baseDir);
  readColorbar(r.table("colorbar"), s.colorbar, baseDir);
  if (s.glyphs.autoRange == AutoRange::Series && s.data.source == DataSourceKind::Quake) {
    TableReader g = r.table("glyphs");
    g.fail(g.node("auto_range"), g.fullKey("auto_range"),
           "the analytic quake has no end, so no series to take ranges over",
           allowed("\"frame\"; or give magnitude_max and color_range for a steady scale"));
  }
  readLighting(r.table("lighting"), s.lighting);
  readPreview(r.table("preview"), s.preview);
  r.finish();
  return s;
}

// ------------------------------------------------------------------------------ overrides

std::string overrideLabel(const Override& o) {
  return "--set " + o.key + "=" + o.value;
}

std::vector<std::string> splitKey(const Override& o) {
  std::vector<std::string> parts;
  std::string_view rest = o.key;
  const auto bad = [&] {
    fail(overrideLabel(o), o.key, "not a valid key",
         allowed("dotted names of letters, digits, '_' and '-', e.g. camera.fov"));
  };
  while (true) {
    const std::size_t dot = rest.find('.');
    const std::string_view part = rest.substr(0, dot);
    if (part.empty() || !std::ranges::all_of(part, [](unsigned char c) {
          return std::isalnum(c) || c == '_' || c == '-';
        }))
      bad();
    parts.emplace_back(part);
    if (dot == std::string_view::npos) break;
    rest.remove_prefix(dot + 1);
  }
  return parts;
}

// The key an override's value is parsed under, as a one-line TOML document.
constexpr std::string_view kOverrideValueKey = "v";

// The value as TOML, or, when it is not one TOML value, as the bare string. It stays in its
// one-key table (toml::node is abstract) until applyOverride() moves it into the scene.
toml::table parseOverrideValue(const Override& o) {
  try {
    toml::table parsed =
        toml::parse(std::string(kOverrideValueKey) + " = " + o.value, std::string_view("--set"));
    if (parsed.size() == 1 && parsed.contains(kOverrideValueKey)) return parsed;
  } catch (const toml::parse_error&) {
    // Not TOML: a bare word such as sphere.
  }
  toml::table fallback;
  fallback.insert_or_assign(kOverrideValueKey, std::string(trim(o.value)));
  return fallback;
}

void applyOverride(toml::table& root, const Override& o, Origins& origins) {
  const std::string label = overrideLabel(o);
  const std::vector<std::string> parts = splitKey(o);
  toml::table* table = &root;
  std::string path;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    path += (path.empty() ? "" : ".") + parts[i];
    toml::node* next = table->get(parts[i]);
    if (next == nullptr) {
      next = &table->insert(parts[i], toml::table{}).first->second;
      origins.markOverride(*next, label);
    }
    if (!next->is_table())
      fail(label, o.key, path + " is " + describeFound(*next) + ", not a table",
           allowed("keys inside tables, e.g. camera.fov"));
    table = next->as_table();
  }

  const std::string& last = parts.back();
  if (const toml::node* existing = table->get(last)) {
    if (existing->is_table() || existing->is_array_of_tables())
      fail(label, o.key, "cannot replace the table [" + o.key + "] with a value",
           allowed("setting its keys one at a time, e.g. --set " + o.key + ".KEY=VALUE"));
    origins.forget(*existing);
  }
  toml::table parsed = parseOverrideValue(o);
  const toml::node& inserted =
      table->insert_or_assign(last, std::move(*parsed.get(kOverrideValueKey))).first->second;
  origins.markOverride(inserted, label);
}

// ------------------------------------------------------------------------------ writing

toml::table writeOutput(const OutputSettings& out) {
  toml::table t;
  t.insert_or_assign("file", out.file.string());
  t.insert_or_assign("width", out.width);
  t.insert_or_assign("height", out.height);
  // A print is written as what it resolved to, pixels and dpi, which reads back the same.
  setIf(t, "dpi", out.dpi);
  t.insert_or_assign("samples", out.samples);
  t.insert_or_assign("filter", nameOf(kPixelFilterNames, out.filter));
  t.insert_or_assign("filter_radius", out.filterRadius);
  t.insert_or_assign("background", toArray(out.background));
  t.insert_or_assign("transparent", out.transparent);
  t.insert_or_assign("pixel_type", nameOf(kPixelTypeNames, out.pixelType));
  t.insert_or_assign("tile_size", out.tileSize);
  t.insert_or_assign("tiled", out.tiled);
  return t;
}

toml::table writeCamera(const CameraSettings& cam) {
  toml::table t;
  t.insert_or_assign("projection", nameOf(kProjectionNames, cam.projection));
  setIf(t, "position", cam.position);
  setIf(t, "look_at", cam.lookAt);
  t.insert_or_assign("up", toArray(cam.up));
  t.insert_or_assign("fov", cam.fov);
  setIf(t, "view_height", cam.viewHeight);
  return t;
}

toml::table writeData(const DataSettings& data) {
  toml::table t;
  t.insert_or_assign("source", nameOf(kDataSources, data.source));
  if (data.timestep)
    t.insert_or_assign("timestep", *data.timestep);
  else
    t.insert_or_assign("time", data.time);
  t.insert_or_assign("time_start", data.timeStart);
  t.insert_or_assign("time_step", data.timeStep);
  dataSource(data.source).write(data, t);
  return t;
}

toml::table writeFilters(const FilterSettings& f) {
  return toml::table{{"orientation", nameOf(kOrientationNames, f.orientation)},
                     {"displace", f.displace}};
}

toml::table writeGlyphs(const GlyphSettings& g) {
  toml::table t;
  t.insert_or_assign("shape", nameOf(kShapeNames, g.shape));
  t.insert_or_assign("texture", nameOf(kTextureNames, g.texture));
  setIf(t, "size", g.size);
  t.insert_or_assign("ellipsoid_ratio", g.ellipsoidRatio);
  t.insert_or_assign("scale", nameOf(kScaleNames, g.scale));
  t.insert_or_assign("scale_factor", g.scaleFactor);
  setIf(t, "magnitude_max", g.magnitudeMax);
  t.insert_or_assign("min_scale", g.minScale);
  t.insert_or_assign("colormap", g.colormap);
  setIf(t, "color_range", g.colorRange);
  setIf(t, "color", g.color);
  t.insert_or_assign("jitter", g.jitter);
  t.insert_or_assign("zero_vectors", nameOf(kZeroVectorNames, g.zeroVectors));
  t.insert_or_assign("opacity", g.opacity);
  t.insert_or_assign("visibility_to", nameOf(kVisibilityTargetNames, g.visibilityTo));
  t.insert_or_assign("scale_by", g.scaleBy);
  toml::array bezier;
  for (const glm::dvec2& point : g.bezier.points) bezier.push_back(toArray(point));
  t.insert_or_assign("bezier", bezier);
  t.insert_or_assign("history",
                     toml::table{{"p", g.history.p}, {"s", g.history.s}, {"c", g.history.c}});
  t.insert_or_assign(
      "orientation_difference",
      toml::table{{"metric", nameOf(kOrientationMetricNames, g.orientationDifference.metric)}});
  t.insert_or_assign("color_by", g.colorBy);
  t.insert_or_assign("auto_range", nameOf(kAutoRangeNames, g.autoRange));
  t.insert_or_assign("color_jitter", g.colorJitter.amount);
  t.insert_or_assign("dipole", toml::table{{"exponent", g.dipole.exponent},
                                           {"ka", g.dipole.ka},
                                           {"kd", g.dipole.kd},
                                           {"ks", g.dipole.ks}});
  t.insert_or_assign("comet", toml::table{{"head_ratio", g.comet.headRatio}});
  toml::table twig{{"radius_ratio", g.twig.radiusRatio}};
  setIf(twig, "length_scale", g.twig.lengthScale);
  t.insert_or_assign("twig", twig);
  t.insert_or_assign(
      "halo", toml::table{{"style", nameOf(kHaloStyleNames, g.halo.style)},
                          {"width", g.halo.width},
                          {"units", nameOf(kHaloUnitNames, g.halo.units)},
                          {"color", toml::array{g.halo.color.x, g.halo.color.y, g.halo.color.z}},
                          {"casts_ao", g.halo.castsAo},
                          {"casts_shadows", g.halo.castsShadows}});
  t.insert_or_assign("triglyph", toml::table{{"radius_ratio", g.triglyph.radiusRatio},
                                             {"taper", g.triglyph.taper},
                                             {"edge_width", g.triglyph.edgeWidth}});
  t.insert_or_assign(
      "cross", toml::table{{"arm_angle", g.cross.armAngle}, {"spot_angle", g.cross.spotAngle}});
  toml::array intervals;
  for (const glm::dvec2& i : g.rings.intervals) intervals.push_back(toml::array{i.x, i.y});
  toml::array ringColor{g.rings.color.x, g.rings.color.y, g.rings.color.z};
  t.insert_or_assign("rings", toml::table{{"intervals", intervals}, {"color", ringColor}});
  t.insert_or_assign("arrow", toml::table{{"shaft_ratio", g.arrow.shaftRatio},
                                          {"head_length_ratio", g.arrow.headLengthRatio},
                                          {"head_radius_ratio", g.arrow.headRadiusRatio},
                                          {"base", nameOf(kArrowBaseNames, g.arrow.base)}});
  return t;
}

toml::table writeDepthCue(const DepthCueSettings& d) {
  toml::table t{{"enabled", d.enabled}, {"minimum", d.minimum}};
  setIf(t, "start", d.start);
  setIf(t, "end", d.end);
  return t;
}

toml::table writeLighting(const LightingSettings& l) {
  toml::table ao{{"samples", l.ao.samples},
                 {"strength", l.ao.strength},
                 {"mode", nameOf(kAoModeNames, l.ao.mode)}};
  setIf(ao, "distance", l.ao.distance);
  toml::table light{{"direction", toArray(l.light.direction)},
                    {"intensity", l.light.intensity},
                    {"shadows", l.light.shadows}};
  return toml::table{{"ambient", l.ambient},
                     {"ao", std::move(ao)},
                     {"light", std::move(light)},
                     {"fog", writeDepthCue(l.fog)},
                     {"attenuation", writeDepthCue(l.attenuation)}};
}

toml::table writePreview(const PreviewSettings& p) {
  const SsaoSettings& a = p.ssao;
  toml::table ssao{{"enabled", a.enabled},
                   {"method", nameOf(kSsaoMethodNames, a.method)},
                   {"samples", a.samples},
                   {"exaggeration", a.exaggeration},
                   {"noise", a.noise}};
  setIf(ssao, "radius", a.radius);
  setIf(ssao, "bias", a.bias);
  setIf(ssao, "thickness", a.thickness);
  setIf(ssao, "blur_radius", a.blurRadius);
  setIf(ssao, "near", a.nearPlane);
  setIf(ssao, "far", a.farPlane);
  return toml::table{{"ssao", std::move(ssao)}};
}

void setRange(toml::table& t, const std::optional<glm::dvec2>& range) {
  if (range) t.insert_or_assign("color_range", toArray(*range));
}

toml::table writeContext(const ContextSettings& c) {
  toml::table out;
  if (!c.isosurfaces.empty()) {
    toml::array a;
    for (const IsosurfaceSettings& iso : c.isosurfaces) {
      toml::table t{{"field", iso.field},
                    {"value", iso.value},
                    {"color", toArray(iso.color)},
                    {"colormap", iso.colormap},
                    {"opacity", iso.opacity},
                    {"smoothing", iso.smoothing},
                    {"texture", nameOf(kContextTextureNames, iso.texture)}};
      if (iso.colorBy) t.insert_or_assign("color_by", *iso.colorBy);
      setRange(t, iso.colorRange);
      if (iso.targetFaces) t.insert_or_assign("target_faces", *iso.targetFaces);
      a.push_back(std::move(t));
    }
    out.insert_or_assign("isosurface", std::move(a));
  }
  if (!c.lattices.empty()) {
    toml::array a;
    for (const LatticeSettings& l : c.lattices)
      a.push_back(toml::table{{"kind", nameOf(kLatticeKindNames, l.kind)},
                              {"density", l.density},
                              {"radius", l.radius},
                              {"color", toArray(l.color)},
                              {"opacity", l.opacity},
                              {"texture", nameOf(kContextTextureNames, l.texture)}});
    out.insert_or_assign("lattice", std::move(a));
  }
  if (!c.slices.empty()) {
    toml::array a;
    for (const SliceSettings& sl : c.slices) {
      toml::table t{{"axis", nameOf(kAxisNames, sl.axis)},
                    {"field", sl.field},
                    {"colormap", sl.colormap},
                    {"opacity", sl.opacity},
                    {"texture", nameOf(kContextTextureNames, sl.texture)}};
      setIf(t, "position", sl.position);
      setRange(t, sl.colorRange);
      a.push_back(std::move(t));
    }
    out.insert_or_assign("slice", std::move(a));
  }
  if (!c.planes.empty()) {
    toml::array a;
    for (const PlaneSettings& pl : c.planes) {
      toml::table t{{"kind", nameOf(kPlaneKindNames, pl.kind)},
                    {"origin", toArray(pl.origin)},
                    {"edge_u", toArray(pl.edgeU)},
                    {"edge_v", toArray(pl.edgeV)},
                    {"color", toArray(pl.color)},
                    {"colormap", pl.colormap},
                    {"opacity", pl.opacity},
                    {"texture", nameOf(kContextTextureNames, pl.texture)}};
      if (!pl.image.empty()) t.insert_or_assign("image", pl.image.string());
      if (pl.kind == PlaneKind::Fault) t.insert_or_assign("data", writeData(pl.data));
      setRange(t, pl.colorRange);
      a.push_back(std::move(t));
    }
    out.insert_or_assign("plane", std::move(a));
  }
  out.insert_or_assign("box",
                       toml::table{{"enabled", c.box.enabled},
                                   {"radius", c.box.radius},
                                   {"color", toArray(c.box.color)},
                                   {"texture", nameOf(kContextTextureNames, c.box.texture)}});
  return out;
}

toml::table writeColorbar(const ColorbarSettings& b) {
  toml::table t{{"enabled", b.enabled},
                {"units", b.units},
                {"corner", nameOf(kCornerNames, b.corner)},
                {"orientation", nameOf(kBarOrientationNames, b.orientation)},
                {"length", b.length},
                {"thickness", b.thickness},
                {"format", b.format},
                {"background", b.background}};
  if (b.title) t.insert_or_assign("title", *b.title);
  if (b.svg) t.insert_or_assign("svg", b.svg->string());
  return t;
}

std::string readFile(const fs::path& file) {
  std::error_code ec;
  if (fs::is_directory(file, ec))
    throw SceneError(file.string() + ": cannot read scene file: " + std::strerror(EISDIR));
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(file.c_str(), "rb"), &std::fclose);
  if (!f) {
    const int err = errno;
    throw SceneError(file.string() + ": cannot open scene file: " + std::strerror(err));
  }
  std::string text;
  constexpr std::size_t kReadChunkBytes = 1 << 16;
  std::array<char, kReadChunkBytes> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), f.get())) > 0) text.append(buf.data(), n);
  if (std::ferror(f.get())) {
    const int err = errno;
    throw SceneError(file.string() + ": cannot read scene file: " + std::strerror(err));
  }
  return text;
}

}  // namespace

Override parseOverride(const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos)
    fail("--set " + assignment, "", "expected KEY=VALUE", allowed("e.g. --set camera.fov=30"));
  Override o{std::string(trim(std::string_view(assignment).substr(0, eq))),
             std::string(trim(std::string_view(assignment).substr(eq + 1)))};
  splitKey(o);
  return o;
}

Scene loadScene(const fs::path& file, const std::vector<Override>& overrides) {
  const std::string text = readFile(file);
  Scene scene = parseScene(text, file.string(), overrides, fs::absolute(file).parent_path());
  scene.sourcePath = file;
  return scene;
}

Scene parseScene(const std::string& text, const std::string& name,
                 const std::vector<Override>& overrides, const fs::path& baseDir) {
  toml::table root;
  try {
    root = toml::parse(std::string_view(text), std::string_view(name));
  } catch (const toml::parse_error& e) {
    const toml::source_position p = e.source().begin;
    fail(name + ":" + std::to_string(p.line) + ":" + std::to_string(p.column), "",
         "TOML syntax error: " + std::string(e.description()), "");
  }
  Origins origins(name);
  for (const Override& o : overrides) applyOverride(root, o, origins);
  Scene scene = readScene(TableReader(origins, &root, ""), baseDir);
  scene.sourceText = text;
  return scene;
}

std::string toToml(const Scene& scene) {
  if (scene.seed > static_cast<std::uint64_t>(kInt64Max))
    throw SceneError("toToml: seed " + std::to_string(scene.seed) +
                     " does not fit a TOML integer; allowed: " + IntRange{0, kInt64Max}.describe());
  toml::table root{{"format", scene.format},
                   {"seed", static_cast<std::int64_t>(scene.seed)},
                   {"output", writeOutput(scene.output)},
                   {"camera", writeCamera(scene.camera)},
                   {"data", writeData(scene.data)},
                   {"filters", writeFilters(scene.filters)},
                   {"glyphs", writeGlyphs(scene.glyphs)},
                   {"context", writeContext(scene.context)},
                   {"colorbar", writeColorbar(scene.colorbar)},
                   {"lighting", writeLighting(scene.lighting)},
                   {"preview", writePreview(scene.preview)}};
  std::ostringstream out;
  out << toml::toml_formatter(root, kTomlWriteFlags) << '\n';
  return out.str();
}

}  // namespace gt::scene
