// Scene files: toml++ checks the syntax, TableReader checks every key against its range, and
// the section readers below turn tables into a Scene.
//
// The keys are the schema's rows (scene/scene_schema.h): readRows() reads a section's plain rows
// generically and writeRows() writes them back for toToml(), so adding a key means adding its
// row, and the docs, the preview's widgets and the schema test follow. What involves more than
// one key (a print size, a file series, time against timestep) is read by hand beside the table.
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
#include "scene/label_text.h"
#include "scene/scene_enums.h"
#include "scene/scene_schema.h"
#include "scene/tick_format.h"
#include "scene/toml_format.h"
#include "scene/toml_text.h"
#include "scene/vtk_xml_reader.h"

namespace gt::scene {
namespace {

namespace fs = std::filesystem;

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

// The schema's texts are markdown (the docs show them); a message shows them without the code
// spans' backticks.
std::string allowed(std::string_view what) {
  std::string out = "allowed: ";
  for (const char c : what)
    if (c != '`') out += c;
  return out;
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

// ------------------------------------------------------------------------------ locations

// A place in the scene as messages print it ("quake.toml:12:1", or "--set KEY=VALUE"), and as
// SceneError carries it for callers that present it themselves.
struct Where {
  std::string text{};
  std::string file{};  // empty for a --set
  int line = 0;
  int column = 0;
};

[[noreturn]] void fail(const Where& where, std::string_view key, std::string_view what,
                       std::string_view allowedClause) {
  std::string message = where.text;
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
  throw SceneError(message, {where.file, where.line, where.column, std::string(key)});
}
// A place outside any file: a --set override.
[[noreturn]] void fail(std::string_view label, std::string_view key, std::string_view what,
                       std::string_view allowedClause) {
  fail(Where{.text = std::string(label)}, key, what, allowedClause);
}

// Where each node came from: a file position, or the --set that put it there. Override nodes
// are parsed from a one-line snippet, so their own line:column would mislead.
class Origins {
 public:
  explicit Origins(std::string file) : file_(std::move(file)) {}

  Where of(const toml::node* node) const {
    if (node == nullptr) return {.text = file_, .file = file_};
    if (const auto it = overrides_.find(node); it != overrides_.end()) return {.text = it->second};
    return position(node->source());
  }
  Where ofKey(const toml::key& key, const toml::node& node) const {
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

  Where position(const toml::source_region& source) const {
    if (!source.begin) return {.text = file_, .file = file_};
    const auto line = static_cast<int>(source.begin.line);
    const auto column = static_cast<int>(source.begin.column);
    return {file_ + ":" + std::to_string(line) + ":" + std::to_string(column), file_, line, column};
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
  // Same, as an index into a list of names (the schema's enum rows).
  int choiceIndex(std::string_view key, const std::vector<std::string_view>& names, int fallback) {
    const toml::node* n = take(key);
    if (n == nullptr) return fallback;
    const std::string given = chosenName(*n, key, names);
    if (const auto it = std::ranges::find(names, given); it != names.end())
      return static_cast<int>(it - names.begin());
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

// ------------------------------------------------------------------------------ schema rows

fs::path resolvedPath(const std::string& file, const fs::path& baseDir) {
  fs::path path = file;
  if (path.is_relative() && !baseDir.empty()) path = baseDir / path;
  return path.lexically_normal();
}

void requireName(TableReader& r, const Key& k, const std::string& name) {
  if (name.empty())
    r.fail(r.node(k.name), r.fullKey(k.name), "the name is empty", allowed(k.allowed));
}

// Reads one plain row (scene_schema.h) into its member, with the row's range and rules.
// Key::increasing: a range [lo, hi] must have lo < hi.
void checkIncreasing(TableReader& r, const Key& k, const glm::dvec2& v) {
  if (!k.increasing || v.x < v.y) return;
  r.fail(r.node(k.name), r.fullKey(k.name),
         "the low end " + formatNumber(v.x) + " is not below the high end " + formatNumber(v.y),
         allowed("[lo, hi] with lo < hi"));
}

template <class S>
void readRow(TableReader& r, const Field<S>& f, S& s, const fs::path& baseDir) {
  const Key& k = f.key;
  if (k.required && r.raw() != nullptr && r.node(k.name) == nullptr)
    r.fail(r.raw(), r.fullKey(k.name), "missing: this key is required",
           allowed(k.allowed.empty() ? k.range.describe() : std::string(k.allowed)));
  std::visit(
      [&](auto p) {
        using P = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<decltype(p), EnumRef>) {
          p.setIndex(r.choiceIndex(k.name, *p.names, p.index()));
        } else if constexpr (std::is_same_v<P, bool>) {
          *p = r.boolean(k.name, k.enabledWhenPresent ? r.raw() != nullptr : *p);
        } else if constexpr (std::is_same_v<P, int> || std::is_same_v<P, std::int64_t>) {
          *p = r.integer<P>(k.name, k.integers, *p);
        } else if constexpr (std::is_same_v<P, std::uint64_t>) {
          *p = static_cast<std::uint64_t>(
              r.integer<std::int64_t>(k.name, k.integers, static_cast<std::int64_t>(*p)));
        } else if constexpr (std::is_same_v<P, std::optional<std::int64_t>>) {
          const bool present = r.node(k.name) != nullptr;
          const std::int64_t v = r.integer<std::int64_t>(k.name, k.integers, k.integers.lo);
          *p = present ? std::optional(v) : std::nullopt;
        } else if constexpr (std::is_same_v<P, double>) {
          *p = r.number(k.name, k.range, *p);
        } else if constexpr (std::is_same_v<P, std::optional<double>>) {
          *p = r.optionalNumber(k.name, k.range);
        } else if constexpr (std::is_same_v<P, std::string>) {
          if (k.stringChoices != nullptr) {
            *p = r.choice(k.name, k.stringChoices(), *p);
          } else {
            *p = r.string(k.name, *p, k.allowed);
            if (k.look == KeyLook::Quantity) requireName(r, k, *p);
          }
        } else if constexpr (std::is_same_v<P, std::optional<std::string>>) {
          const bool present = r.node(k.name) != nullptr;
          const std::string v = r.string(k.name, "", k.allowed);
          if (present && k.look == KeyLook::Quantity) requireName(r, k, v);
          *p = present ? std::optional(v) : std::nullopt;
        } else if constexpr (std::is_same_v<P, fs::path>) {
          const std::string v = r.string(k.name, p->string(), k.allowed);
          *p = v.empty() ? fs::path() : resolvedPath(v, baseDir);
        } else if constexpr (std::is_same_v<P, std::optional<fs::path>>) {
          const std::string v = r.string(k.name, "", k.allowed);
          *p = v.empty() ? std::nullopt : std::optional(resolvedPath(v, baseDir));
        } else if constexpr (std::is_same_v<P, glm::dvec2>) {
          *p = r.optionalVec2(k.name, k.range).value_or(*p);
          checkIncreasing(r, k, *p);
        } else if constexpr (std::is_same_v<P, std::optional<glm::dvec2>>) {
          *p = r.optionalVec2(k.name, k.range);
          if (*p) checkIncreasing(r, k, **p);
        } else if constexpr (std::is_same_v<P, glm::dvec3>) {
          *p = r.vec3(k.name, k.range, *p);
        } else if constexpr (std::is_same_v<P, std::optional<glm::dvec3>>) {
          *p = r.optionalVec3(k.name, k.range);
        } else if constexpr (std::is_same_v<P, glm::ivec3>) {
          *p = r.ivec3(k.name, k.integers, *p);
        } else {
          // Arrays of points and of names carry rules of their own: always read by hand.
          assert(false && "an array row must be read by hand");
        }
      },
      f.of(s));
}

// Reads a section's rows in table order; `byHand` reads each hand-read row at its place, so the
// keys are known (and listed in messages) in the table's order.
template <class S, class ByHand>
void readRows(TableReader& r, const Section<S>& section, S& s, const fs::path& baseDir,
              ByHand&& byHand) {
  for (const Field<S>& f : section.fields) {
    if (f.key.readByHand)
      byHand(f.key);
    else
      readRow(r, f, s, baseDir);
  }
}
template <class S>
void readRows(TableReader& r, const Section<S>& section, S& s, const fs::path& baseDir = {}) {
  readRows(r, section, s, baseDir, [](const Key& k) {
    throw SceneError("scene schema: no reader for the hand-read key " + std::string(k.name));
  });
}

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
toml::array toStrings(const std::vector<std::string>& names) {
  toml::array a;
  for (const std::string& name : names) a.push_back(name);
  return a;
}

// Writes one row's member as toToml spells it; unset optionals and empty paths are left out.
template <class S>
void writeRow(const Field<S>& f, const S& s, toml::table& t) {
  const std::string_view name = f.key.name;
  std::visit(
      [&](auto p) {
        using P = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<decltype(p), EnumRef>) {
          t.insert_or_assign(name, std::string(p.name()));
        } else if constexpr (std::is_same_v<P, bool> || std::is_same_v<P, int> ||
                             std::is_same_v<P, std::int64_t> || std::is_same_v<P, double> ||
                             std::is_same_v<P, std::string>) {
          t.insert_or_assign(name, *p);
        } else if constexpr (std::is_same_v<P, std::uint64_t>) {
          t.insert_or_assign(name, static_cast<std::int64_t>(*p));
        } else if constexpr (std::is_same_v<P, std::optional<std::int64_t>> ||
                             std::is_same_v<P, std::optional<double>> ||
                             std::is_same_v<P, std::optional<std::string>>) {
          if (*p) t.insert_or_assign(name, **p);
        } else if constexpr (std::is_same_v<P, fs::path>) {
          if (!p->empty()) t.insert_or_assign(name, p->string());
        } else if constexpr (std::is_same_v<P, std::optional<fs::path>>) {
          if (*p) t.insert_or_assign(name, (*p)->string());
        } else if constexpr (std::is_same_v<P, glm::dvec2> || std::is_same_v<P, glm::dvec3>) {
          t.insert_or_assign(name, toArray(*p));
        } else if constexpr (std::is_same_v<P, std::optional<glm::dvec2>> ||
                             std::is_same_v<P, std::optional<glm::dvec3>>) {
          if (*p) t.insert_or_assign(name, toArray(**p));
        } else if constexpr (std::is_same_v<P, glm::ivec3>) {
          t.insert_or_assign(name, toml::array{p->x, p->y, p->z});
        } else if constexpr (std::is_same_v<P, std::vector<glm::dvec2>>) {
          toml::array a;
          for (const glm::dvec2& point : *p) a.push_back(toArray(point));
          t.insert_or_assign(name, std::move(a));
        } else if constexpr (std::is_same_v<P, std::vector<std::string>>) {
          if (!p->empty()) t.insert_or_assign(name, toStrings(*p));
        }
      },
      f.of(s));
}

template <class S>
void writeRows(const Section<S>& section, const S& s, toml::table& t) {
  for (const Field<S>& f : section.fields)
    if (f.hasMember() && !f.key.writeByHand) writeRow(f, s, t);
}
template <class S>
toml::table rowsOf(const Section<S>& section, const S& s) {
  toml::table t;
  writeRows(section, s, t);
  return t;
}

// ------------------------------------------------------------------------------ sections
// Each reader reads its section's rows through the schema (scene_schema.h) and then checks what
// involves more than one key; hand-read rows are read at their place in the table.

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
  readRows(r, outputSchema(), out, baseDir, [&](const Key& k) {
    if (k.name == "print") readPrintSize(r, out);  // which reads dpi, the next row, too
  });
  {
    TableReader video = r.table("video");
    readRows(video, videoSchema(), out.video);
    video.finish();
  }
  const toml::node* fileNode = r.node("file");
  const std::string file = out.file.string();
  if (out.file.empty())
    r.fail(fileNode, r.fullKey("file"), "the file name is empty",
           allowed("a file name ending in " + formats));

  const std::string extension = lowercase(out.file.extension().string());
  const auto format = std::ranges::find(kImageFormats, extension, &ImageFormat::extension);
  if (format == kImageFormats.end()) {
    const std::string what =
        extension.empty()
            ? quote(fileNode != nullptr ? fileNode->value_or(file) : file) + " has no extension"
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
  readRows(r, cameraSchema(), cam);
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
  // [[camera.keyframe]]: each key is a camera of its own, checked as camera's keys are.
  for (TableReader& t : r.tables("keyframe")) {
    CameraKeyframe& key = cam.keyframes.emplace_back();
    readRows(t, keyframeSchema(), key);
    const glm::dvec3 view = key.lookAt - key.position;
    if (view == glm::dvec3(0.0))
      t.fail(t.node("look_at"), t.fullKey("look_at"),
             "look_at " + formatVec(key.lookAt) + " equals the key's position",
             allowed("a point other than position"));
    if (key.up == glm::dvec3(0.0) ||
        glm::length(glm::cross(glm::normalize(key.up), glm::normalize(view))) < kMinUpViewSine)
      t.fail(t.node("up") != nullptr ? t.node("up") : t.raw(), t.fullKey("up"),
             "up " + formatVec(key.up) +
                 " is zero or parallel to look_at - position = " + formatVec(view),
             allowed("any nonzero vector not parallel to the view direction"));
    if (key.viewHeight && cam.projection != Projection::Orthographic)
      t.fail(t.node("view_height"), t.fullKey("view_height"),
             "only used by the orthographic projection, but camera.projection is " +
                 quote(nameOf(kProjectionNames, cam.projection)),
             allowed("view_height with projection = \"orthographic\""));
    if (cam.keyframes.size() > 1 && !(key.time > cam.keyframes[cam.keyframes.size() - 2].time))
      t.fail(t.node("time"), t.fullKey("time"),
             "time " + formatNumber(key.time) + " is not later than the key before (" +
                 formatNumber(cam.keyframes[cam.keyframes.size() - 2].time) + ")",
             allowed("keys in increasing time"));
    t.finish();
  }
  TableReader orbit = r.table("orbit");
  readRows(orbit, orbitSchema(), cam.orbit);
  if (cam.orbit.axis == glm::dvec3(0.0))
    orbit.fail(orbit.node("axis"), orbit.fullKey("axis"), "the axis is zero",
               allowed("a nonzero vector"));
  orbit.finish();
  r.finish();
}

void readAnimation(TableReader r, AnimationSettings& a) {
  readRows(r, animationSchema(), a);
  if (a.dataTime && !a.duration)
    r.fail(r.node("data_time"), r.fullKey("data_time"),
           "data_time maps camera time 0 to duration onto the data, but there is no duration",
           allowed("animation.duration = SECONDS beside data_time"));
  r.finish();
}

void checkGridSize(TableReader& r, const glm::ivec3& dims) {
  const std::int64_t points = std::int64_t{dims.x} * dims.y * dims.z;
  if (points > kMaxGridPoints)
    r.fail(r.node("dims"), r.fullKey("dims"),
           std::to_string(dims.x) + " x " + std::to_string(dims.y) + " x " +
               std::to_string(dims.z) + " = " + std::to_string(points) + " grid points is too many",
           allowed("each in " + kGridDim.describe() + " with a product of at most " +
                   std::to_string(kMaxGridPoints)));
}

void readQuake(TableReader& r, DataSettings& data, const fs::path& baseDir) {
  QuakeSettings& q = data.quake;
  readRows(r, quakeSchema(), q, baseDir);
  checkGridSize(r, q.dims);
  if (q.vs >= q.vp) {
    const toml::node* at = r.node("vs") != nullptr ? r.node("vs") : r.node("vp");
    r.fail(at, r.fullKey("vs"),
           "the S speed data.vs = " + formatNumber(q.vs) +
               " is not less than the P speed data.vp = " + formatNumber(q.vp),
           allowed("0 < vs < vp"));
  }
  TableReader b = r.table("basin");
  BasinSettings& basin = q.basin;
  readRows(b, basinSchema(), basin, baseDir);
  if (!(basin.vsSurface < basin.vsFloor && basin.vsFloor < basin.vsRock))
    b.fail(b.raw(), b.fullKey("vs_floor"),
           "the speeds must rise from the sediment to the rock: vs_surface " +
               formatNumber(basin.vsSurface) + ", vs_floor " + formatNumber(basin.vsFloor) +
               ", vs_rock " + formatNumber(basin.vsRock),
           allowed("vs_surface < vs_floor < vs_rock"));
  b.finish();
}

// One file per component at most, and a table's columns: generous, but a typo stays a typo.
constexpr std::size_t kMaxTableColumns = 4096;

// `components` is read as a row; 2 is in its range but is no field.
void checkComponents(TableReader& r, int components) {
  if (components == 2)
    r.fail(r.node("components"), r.fullKey("components"), "2 components are not a field",
           allowed(rawSchema().find("components")->key.allowed));
}

// `file` and the series keys (first, stride, count). The file is required only when the table
// exists: the other-source probe in readData runs every reader on no table at all.
FileSeriesSettings readSeries(TableReader& r, const std::string& file, const fs::path& baseDir) {
  FileSeriesSettings f;
  f.pattern = resolvedPath(file, baseDir);
  readRows(r, fileSeriesSchema(), f, baseDir, [](const Key&) {});  // `file`: the caller's
  return f;
}

const Key& seriesFileKey() {
  return fileSeriesSchema().find("file")->key;
}

std::string requiredFile(TableReader& r) {
  const Key& k = seriesFileKey();
  const std::string file = r.string(k.name, "", k.allowed);
  if (file.empty() && r.raw() != nullptr)
    r.fail(
        r.node(k.name) != nullptr ? r.node(k.name) : r.raw(), r.fullKey(k.name),
        r.node(k.name) == nullptr ? "missing: the data file is required" : "the file name is empty",
        allowed(k.allowed));
  return file;
}

void readRaw(TableReader& r, DataSettings& data, const fs::path& baseDir) {
  RawSettings& raw = data.raw;
  std::string one;
  std::optional<std::vector<std::string>> many;
  readRows(r, rawSchema(), raw, baseDir, [&](const Key& k) {
    // `file` (interleaved components) or `files` (one per component), then the series keys.
    one = r.string(seriesFileKey().name, "", seriesFileKey().allowed);
    many = r.strings(k.name, kComponentCounts.hi, k.allowed);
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
  });
  checkComponents(r, raw.components);
  if (r.raw() != nullptr && r.node("dims") == nullptr)
    r.fail(r.raw(), r.fullKey("dims"), "missing: raw files carry no grid size",
           allowed("3 integers [nx, ny, nz], x fastest in the file"));
  checkGridSize(r, raw.dims);
}

void readNpy(TableReader& r, DataSettings& data, const fs::path& baseDir) {
  NpySettings& npy = data.npy;
  readRows(r, npySchema(), npy, baseDir);
  checkComponents(r, npy.components);
  npy.file = readSeries(r, requiredFile(r), baseDir);
}

void readVtk(TableReader& r, DataSettings& data, const fs::path& baseDir) {
  VtkSettings& vtk = data.vtk;
  readRows(r, vtkSchema(), vtk, baseDir);
  checkComponents(r, vtk.components);
  vtk.file = readSeries(r, requiredFile(r), baseDir);
  // A .pvd's timestep values are the clock unless the scene sets one (scene/vtk_xml_reader.h).
  // A .pvd that cannot be read is left to the reader, which reports it when the data is opened.
  if (r.raw() != nullptr && isPvdFile(vtk.file.pattern) && r.node("time_start") == nullptr &&
      r.node("time_step") == nullptr) {
    std::vector<PvdEntry> entries;
    try {
      entries = readPvd(vtk.file.pattern);
    } catch (const DataError&) {
    }
    if (!entries.empty()) {
      const std::optional<PvdClock> clock = pvdClock(entries);
      if (!clock)
        r.fail(r.node("file"), r.fullKey("file"),
               "the .pvd's timesteps are not evenly spaced, so they make no clock",
               allowed("a .pvd with evenly spaced timestep values, or time_start and time_step "
                       "set in [data] (timestep k is then at time_start + k * time_step)"));
      data.timeStart = clock->start;
      data.timeStep = clock->step;
    }
  }
}

void readTable(TableReader& r, DataSettings& data, const fs::path& baseDir) {
  TableSettings& t = data.table;
  readRows(r, tableSchema(), t, baseDir, [&](const Key& k) {
    t.columns = r.strings(k.name, kMaxTableColumns, k.allowed).value_or(std::vector<std::string>{});
  });
  checkComponents(r, t.components);
  t.file = readSeries(r, requiredFile(r), baseDir);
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

void writeSeries(const FileSeriesSettings& f, toml::table& t) {
  writeRows(fileSeriesSchema(), f, t);
}

void writeQuake(const DataSettings& data, toml::table& t) {
  writeRows(quakeSchema(), data.quake, t);
  if (data.quake.basin != BasinSettings{})
    t.insert_or_assign("basin", rowsOf(basinSchema(), data.quake.basin));
}

void writeRaw(const DataSettings& data, toml::table& t) {
  const RawSettings& raw = data.raw;
  writeRows(rawSchema(), raw, t);
  if (raw.files.size() == 1) {
    t.insert_or_assign("file", raw.files.front().pattern.string());
  } else {
    toml::array files;
    for (const FileSeriesSettings& f : raw.files) files.push_back(f.pattern.string());
    t.insert_or_assign("files", files);
  }
  if (!raw.files.empty()) writeSeries(raw.files.front(), t);
}

void writeFileSource(const auto& settings, const auto& schema, toml::table& t) {
  writeRows(schema, settings, t);
  t.insert_or_assign("file", settings.file.pattern.string());
  writeSeries(settings.file, t);
}
void writeNpy(const DataSettings& data, toml::table& t) {
  writeFileSource(data.npy, npySchema(), t);
}
void writeVtk(const DataSettings& data, toml::table& t) {
  writeFileSource(data.vtk, vtkSchema(), t);
}
void writeTable(const DataSettings& data, toml::table& t) {
  writeFileSource(data.table, tableSchema(), t);
}

// source = "memory" (scene/memory_source.h): arrays that the Python module attaches after
// parsing. The file holds only their placement; toToml says in a comment that the data is not
// in the file (a file that names this source cannot be rendered without the arrays).
void readMemory(TableReader& r, DataSettings& data, const fs::path& baseDir) {
  readRows(r, memorySchema(), data.memory, baseDir);
}

void writeMemory(const DataSettings& data, toml::table& t) {
  writeRows(memorySchema(), data.memory, t);
}

std::string memoryComment(const DataSettings& data) {
  if (data.source != DataSourceKind::Memory) return {};
  return "# [data] source = \"memory\": the data was given in memory (" +
         (data.memory.given.empty() ? std::string("no arrays attached") : data.memory.given) +
         ", glyphtrace.Scene.set_grid / set_points in Python); it is not in this file, so\n"
         "# `glyphtrace render` cannot render this file as it stands.\n";
}

// [data] source = "hdf5" and source = "xdmf" (scene/hdf5_reader.h, scene/xdmf_reader.h): their
// rows, and the two keys they read by hand: the scalars table and the component names.
constexpr std::size_t kMaxScalarSources = 64;

// scalars = { name = "where", ... }: a named per-point scalar and the dataset or attribute that
// holds it.
std::vector<ScalarSource> readScalarSources(TableReader& r, const Key& k) {
  TableReader t = r.table(k.name);
  std::vector<ScalarSource> out;
  if (t.raw() == nullptr) return out;
  if (t.raw()->size() > kMaxScalarSources)
    r.fail(r.node(k.name), r.fullKey(k.name),
           std::to_string(t.raw()->size()) + " scalars are too many",
           allowed("up to " + std::to_string(kMaxScalarSources)));
  for (auto&& [key, value] : *t.raw()) {
    const std::string where = t.string(key.str(), "", k.allowed);
    if (where.empty())
      t.fail(&value, t.fullKey(key.str()), "the name is empty", allowed(k.allowed));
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
std::vector<std::string> readComponentNames(TableReader& r, const Key& k) {
  constexpr std::size_t kVectorComponents = 3;
  const auto names = r.strings(k.name, kVectorComponents, k.allowed);
  if (names && names->size() != kVectorComponents)
    r.fail(r.node(k.name), r.fullKey(k.name),
           std::to_string(names->size()) + " names for a vector's 3 components",
           allowed(k.allowed));
  return names.value_or(std::vector<std::string>{});
}

void readHdf5(TableReader& r, DataSettings& data, const fs::path& baseDir) {
  Hdf5Settings& h = data.hdf5;
  h.file = readSeries(r, requiredFile(r), baseDir);
  readRows(r, hdf5Schema(), h, baseDir, [&](const Key& k) {
    if (k.name == "components")
      h.components = readComponentNames(r, k);
    else
      h.scalars = readScalarSources(r, k);
  });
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
  writeRows(hdf5Schema(), h, t);
  if (!h.scalars.empty()) t.insert_or_assign("scalars", writeScalarSources(h.scalars));
}

void readXdmf(TableReader& r, DataSettings& data, const fs::path& baseDir) {
  XdmfSettings& x = data.xdmf;
  x.file = readSeries(r, requiredFile(r), baseDir);
  readRows(r, xdmfSchema(), x, baseDir, [&](const Key& k) {
    if (k.name == "components")
      x.components = readComponentNames(r, k);
    else
      x.scalars = readScalarSources(r, k);
  });
  if (r.raw() != nullptr && !x.vectors.empty() && !x.components.empty())
    r.fail(r.node("components"), r.fullKey("components"), "both vectors and components are given",
           allowed("vectors (a Vector attribute) or components (three scalar attributes)"));
}

void writeXdmf(const DataSettings& data, toml::table& t) {
  const XdmfSettings& x = data.xdmf;
  t.insert_or_assign("file", x.file.pattern.string());
  writeSeries(x.file, t);
  writeRows(xdmfSchema(), x, t);
  if (!x.scalars.empty()) t.insert_or_assign("scalars", writeScalarSources(x.scalars));
}

// Each data source reads and writes its own keys of [data]; a key is allowed only with its
// source.
struct DataSource {
  DataSourceKind value;
  void (*read)(TableReader&, DataSettings&, const fs::path&);
  void (*write)(const DataSettings&, toml::table&);
};
constexpr std::array kDataSources{
    DataSource{DataSourceKind::Quake, &readQuake, &writeQuake},
    DataSource{DataSourceKind::Raw, &readRaw, &writeRaw},
    DataSource{DataSourceKind::Npy, &readNpy, &writeNpy},
    DataSource{DataSourceKind::Vtk, &readVtk, &writeVtk},
    DataSource{DataSourceKind::Table, &readTable, &writeTable},
    DataSource{DataSourceKind::Hdf5, &readHdf5, &writeHdf5},
    DataSource{DataSourceKind::Xdmf, &readXdmf, &writeXdmf},
    DataSource{DataSourceKind::Memory, &readMemory, &writeMemory},
};

const DataSource& dataSource(DataSourceKind kind) {
  const auto source = std::ranges::find(kDataSources, kind, &DataSource::value);
  if (source == kDataSources.end())
    throw SceneError("data source " + std::to_string(static_cast<int>(kind)) + " has no reader");
  return *source;
}

void readData(TableReader r, DataSettings& data, const fs::path& baseDir) {
  const DataSourceKind before = data.source;
  readRows(r, dataSchema(), data, baseDir, [&](const Key& k) {
    const bool analytic = data.source == DataSourceKind::Quake;
    if (k.name == "timestep") {
      if (r.node("timestep") != nullptr) {
        data.timestep = r.integer<std::int64_t>("timestep", k.integers, 0);
        // Both in the file is a contradiction; a --set of one of them simply wins over the file.
        const toml::node* time = r.node("time");
        if (time != nullptr && !r.origins().fromOverride(*time) &&
            !r.origins().fromOverride(*r.node("timestep")))
          r.fail(r.node("timestep"), r.fullKey("timestep"), "both time and timestep are given",
                 allowed("one of them: time (seconds) or timestep (an index)"));
        if (time != nullptr && r.origins().fromOverride(*time)) data.timestep.reset();
      } else {
        r.integer<std::int64_t>("timestep", k.integers, 0);
        // A file's frame is a timestep; without time or timestep it is the first one.
        if (!analytic && r.node("time") == nullptr) data.timestep = 0;
      }
    } else if (k.name == "time_step") {
      data.timeStep = r.number(k.name, k.range, analytic ? kQuakeTimeStep : kFileTimeStep);
    }
  });
  (void)before;
  const std::string sourceName(nameOf(kDataSourceNames, data.source));
  const DataSource& source = dataSource(data.source);
  source.read(r, data, baseDir);
  r.setTitle("[data] with source = " + quote(sourceName));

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
                 "only allowed with data.source = " + quote(nameOf(kDataSourceNames, other.value)),
                 "[data] with source = " + quote(sourceName) + " takes: " + r.knownList());
    }
  }
  r.finish();
}

// As many bands as the ring texture can hold (materials::kMaxRings).
constexpr std::size_t kMaxRingIntervals = 8;

void readArrow(TableReader r, ArrowSettings& a) {
  readRows(r, arrowSchema(), a);
  if (a.headRadiusRatio < a.shaftRatio) {
    r.fail(r.node("head_radius_ratio"), r.fullKey("head_radius_ratio"),
           formatNumber(a.headRadiusRatio) +
               " is narrower than the shaft (shaft_ratio = " + formatNumber(a.shaftRatio) + ")",
           allowed("head_radius_ratio >= shaft_ratio"));
  }
  r.finish();
}

template <class S>
void readTable(TableReader r, const Section<S>& section, S& s) {
  readRows(r, section, s);
  r.finish();
}

void readSubsample(TableReader r, SubsampleSettings& s) {
  readRows(r, subsampleSchema(), s);
  // Exactly one of count and fraction says how many; with method = "none" neither means a thing.
  const bool thinning = s.method != SubsampleMethod::None;
  if (s.count && s.fraction)
    r.fail(r.node("fraction"), r.fullKey("fraction"), "is given beside count",
           allowed("count or fraction, not both"));
  if (thinning && !s.count && !s.fraction)
    r.fail(r.node("method"), r.fullKey("method"),
           quote(nameOf(kSubsampleMethodNames, s.method)) + " needs count or fraction",
           allowed("count = N or fraction = f beside method"));
  r.finish();
}

void readGlyphs(TableReader r, GlyphSettings& g) {
  readRows(r, glyphSchema(), g, {}, [&](const Key& k) {
    // bezier: the curve's rules span its points.
    const auto points = r.points(k.name, kBezierMinPoints, kBezierMaxPoints);
    if (points) {
      g.bezier.points = *points;
      if (const std::string why = validateBezier(g.bezier); !why.empty())
        r.fail(
            r.node(k.name), r.fullKey(k.name), why,
            allowed(std::to_string(kBezierMinPoints) + " to " + std::to_string(kBezierMaxPoints) +
                    " points in [0, 1]^2, the first at x = "
                    "0, the last at x = 1, x never decreasing"));
    }
    readTable(r.table("history"), historySchema(), g.history);
    readTable(r.table("orientation_difference"), orientationDifferenceSchema(),
              g.orientationDifference);
  });
  // The defaults depend on the shape, which an override may have changed: resolve only now.
  g.dipole = defaultDipole(g.shape);
  readTable(r.table("dipole"), dipoleSchema(), g.dipole);
  readTable(r.table("comet"), cometSchema(), g.comet);
  readTable(r.table("triglyph"), triglyphSchema(), g.triglyph);
  readTable(r.table("twig"), twigSchema(), g.twig);
  readTable(r.table("halo"), haloSchema(), g.halo);
  readSubsample(r.table("subsample"), g.subsample);
  readTable(r.table("cross"), crossSchema(), g.cross);
  {
    TableReader rings = r.table("rings");
    readRows(rings, ringSchema(), g.rings, {}, [&](const Key& k) {
      g.rings.intervals = rings.intervals(k.name, kMaxRingIntervals, g.rings.intervals);
    });
    rings.finish();
  }
  readArrow(r.table("arrow"), g.arrow);
  r.finish();
}

template <class T>
std::vector<TableReader> contextTables(TableReader& r, std::string_view key) {
  std::vector<TableReader> tables = r.tables(key);
  if (tables.size() > kMaxContextObjects)
    r.fail(r.node(key), r.fullKey(key), std::to_string(tables.size()) + " objects are too many",
           allowed("at most " + std::to_string(kMaxContextObjects)));
  return tables;
}

// The last part of a context section's path: "context.isosurface" -> "isosurface".
template <class S>
std::string_view leafOf(const Section<S>& section) {
  return section.path.substr(section.path.rfind('.') + 1);
}

void readContext(TableReader r, ContextSettings& c, const fs::path& baseDir) {
  for (TableReader& t : contextTables<IsosurfaceSettings>(r, leafOf(isosurfaceSchema()))) {
    readRows(t, isosurfaceSchema(), c.isosurfaces.emplace_back(), baseDir);
    t.finish();
  }
  for (TableReader& t : contextTables<LatticeSettings>(r, leafOf(latticeSchema()))) {
    readRows(t, latticeSchema(), c.lattices.emplace_back(), baseDir);
    t.finish();
  }
  for (TableReader& t : contextTables<SliceSettings>(r, leafOf(sliceSchema()))) {
    readRows(t, sliceSchema(), c.slices.emplace_back(), baseDir);
    t.finish();
  }
  for (TableReader& t : contextTables<PlaneSettings>(r, leafOf(planeSchema()))) {
    PlaneSettings& pl = c.planes.emplace_back();
    readRows(t, planeSchema(), pl, baseDir, [&](const Key& k) {
      // data: a fault plane's own [data] table, a scalar file source.
      TableReader data = t.table(k.name);
      if (pl.kind != PlaneKind::Fault) return;
      if (data.raw() == nullptr)
        t.fail(t.raw(), t.fullKey(k.name), "missing: a fault plane shows a 2-D field",
               allowed("a [" + t.fullKey(k.name) +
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
    });
    if (glm::length(glm::cross(pl.edgeU, pl.edgeV)) == 0.0)
      t.fail(t.node("edge_v") != nullptr ? t.node("edge_v") : t.raw(), t.fullKey("edge_v"),
             "edge_u and edge_v span no area", allowed("two non-parallel, non-zero edges"));
    if (pl.kind == PlaneKind::Map && pl.image.empty())
      t.fail(t.raw(), t.fullKey("image"), "missing: a map plane shows an image",
             allowed("an image file OpenImageIO reads (PNG, TIFF, JPEG, EXR, ...)"));
    t.finish();
  }
  TableReader box = r.table(leafOf(boxSchema()));
  readRows(box, boxSchema(), c.box, baseDir);
  box.finish();
  TableReader axes = r.table(leafOf(axesSchema()));
  readRows(axes, axesSchema(), c.axes, baseDir);
  axes.finish();
  r.finish();
}

void readColorbar(TableReader r, ColorbarSettings& b, const fs::path& baseDir) {
  readRows(r, colorbarSchema(), b, baseDir);
  if (const std::optional<std::string> problem = tickFormatProblem(b.format))
    r.fail(r.node("format"), r.fullKey("format"), *problem,
           allowed(colorbarSchema().find("format")->key.allowed));
  r.finish();
}

void readDepthCue(TableReader r, DepthCueSettings& d, std::string_view path) {
  readRows(r, depthCueSchema(path), d);
  if (d.start && d.end && !(*d.start < *d.end))
    r.fail(r.node("end"), r.fullKey("end"),
           "end " + formatNumber(*d.end) + " is not beyond start " + formatNumber(*d.start),
           allowed("start < end"));
  r.finish();
}

void readAo(TableReader r, AmbientOcclusionSettings& a) {
  readRows(r, aoSchema(), a);
  // min_samples only matters once `error` turns adaptive AO on; unset, a scene with fewer than
  // the default's samples stays valid.
  if (a.error && a.samples > 0 && a.minSamples > a.samples) {
    const std::string_view key = r.node("min_samples") != nullptr ? "min_samples" : "samples";
    r.fail(r.node(key), r.fullKey(key),
           "min_samples " + std::to_string(a.minSamples) + " exceeds samples " +
               std::to_string(a.samples),
           allowed("min_samples <= samples when error is set"));
  }
  r.finish();
}

void readLighting(TableReader r, LightingSettings& l) {
  readRows(r, lightingSchema(), l);
  readAo(r.table("ao"), l.ao);
  TableReader light = r.table("light");
  readRows(light, lightSchema(), l.light);
  if (l.light.direction == glm::dvec3(0.0))
    light.fail(light.node("direction"), light.fullKey("direction"), "the direction is zero",
               allowed("a nonzero vector"));
  light.finish();
  readDepthCue(r.table("fog"), l.fog, "lighting.fog");
  readDepthCue(r.table("attenuation"), l.attenuation, "lighting.attenuation");
  r.finish();
}

void readPreview(TableReader r, PreviewSettings& p) {
  TableReader ssao = r.table("ssao");
  SsaoSettings& a = p.ssao;
  readRows(ssao, ssaoSchema(), a);
  if (a.nearPlane && a.farPlane && !(*a.nearPlane < *a.farPlane))
    ssao.fail(
        ssao.node("far"), ssao.fullKey("far"),
        "far " + formatNumber(*a.farPlane) + " is not beyond near " + formatNumber(*a.nearPlane),
        allowed("near < far"));
  ssao.finish();
  r.finish();
}

// A label template's placeholders, checked when the file is read: its position is the
// string's, the message names the placeholder and the character it starts at.
void checkLabel(TableReader& t, std::string_view key, const std::string& text,
                const std::vector<std::string>& extra = {}) {
  try {
    parseLabelTemplate(text, extra);
  } catch (const LabelTemplateError& e) {
    std::string what = e.what();
    what += " (at character " + std::to_string(e.offset() + 1) + " of the text)";
    if (!e.unknownName().empty()) what += suggestion(e.unknownName(), placeholderNames(extra));
    t.fail(t.node(key), t.fullKey(key), what,
           allowed(std::string(textLabelSchema().find("text")->key.allowed)));
  }
}

// A physical unit (mm, pt, in) needs the print's resolution: the halo's rule, for every key that
// takes one. `otherUnits` names what works without it.
template <class Units>
void checkPrintUnits(TableReader& t, std::string_view key, Units units, const OutputSettings& out,
                     std::string_view otherUnits) {
  if (!unitsPerInch(units) || out.dpi) return;
  t.fail(t.node(key), t.fullKey(key),
         quote(nameOf(enumNames(units), units)) +
             " is a length on the print, and the print has no resolution",
         allowed(std::string(key) + " " + std::string(otherUnits) +
                 "; or give output.dpi or output.print"));
}
void checkAnnotationUnits(TableReader& t, LengthUnits units, const OutputSettings& out) {
  checkPrintUnits(t, "units", units, out, "\"pixels\"");
}

void readAnnotate(TableReader r, AnnotateSettings& a, const Scene& s, const fs::path& baseDir) {
  for (TableReader& t : contextTables<TextLabelSettings>(r, leafOf(textLabelSchema()))) {
    TextLabelSettings& label = a.texts.emplace_back();
    readRows(t, textLabelSchema(), label, baseDir);
    checkLabel(t, "text", label.text);
    if (label.leader && !label.at)
      t.fail(t.node("leader"), t.fullKey("leader"), "a leader line needs a point to lead to",
             allowed("`at = [x, y, z]`, or leader = false"));
    checkAnnotationUnits(t, label.units, s.output);
    t.finish();
  }
  for (TableReader& t : contextTables<ScalebarSettings>(r, leafOf(scalebarSchema()))) {
    ScalebarSettings& bar = a.scalebars.emplace_back();
    readRows(t, scalebarSchema(), bar, baseDir);
    checkLabel(t, "label", bar.label, {"length"});
    if (s.camera.projection == Projection::Perspective && !bar.at)
      t.fail(t.raw(), t.fullKey("at"),
             "missing: a perspective view has no one scale; the bar needs the point whose depth "
             "it is drawn at",
             allowed("`at = [x, y, z]`, or camera.projection = \"orthographic\""));
    checkAnnotationUnits(t, bar.units, s.output);
    t.finish();
  }
  TableReader o = r.table(leafOf(orientationSchema()));
  readRows(o, orientationSchema(), a.orientation, baseDir);
  if (a.orientation.north == glm::dvec3(0.0))
    o.fail(o.node("north"), o.fullKey("north"), "the zero vector has no direction",
           allowed("a non-zero vector"));
  checkAnnotationUnits(o, a.orientation.units, s.output);
  o.finish();
  r.finish();
}

Scene readScene(TableReader r, const fs::path& baseDir) {
  Scene s;
  readRows(r, topLevelSchema(), s, baseDir);
  readOutput(r.table("output"), s.output, baseDir);
  readCamera(r.table("camera"), s.camera);
  readData(r.table("data"), s.data, baseDir);
  readTable(r.table("filters"), filterSchema(), s.filters);
  readGlyphs(r.table("glyphs"), s.glyphs);
  TableReader halo = r.table("glyphs").table("halo");
  checkPrintUnits(halo, "units", s.glyphs.halo.units, s.output, "\"size\" or \"pixels\"");
  readContext(r.table("context"), s.context, baseDir);
  TableReader axes = r.table("context").table("axes");
  checkPrintUnits(axes, "font_units", s.context.axes.fontUnits, s.output, "\"pixels\"");
  readColorbar(r.table("colorbar"), s.colorbar, baseDir);
  readAnnotate(r.table("annotate"), s.annotate, s, baseDir);
  if (s.glyphs.autoRange == AutoRange::Series && s.data.source == DataSourceKind::Quake) {
    TableReader g = r.table("glyphs");
    g.fail(g.node("auto_range"), g.fullKey("auto_range"),
           "the analytic quake has no end, so no series to take ranges over",
           allowed("\"frame\"; or give magnitude_max and color_range for a steady scale"));
  }
  readLighting(r.table("lighting"), s.lighting);
  readPreview(r.table("preview"), s.preview);
  readAnimation(r.table("animation"), s.animation);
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
  // What toml++ must not see (scene/toml_text.h) is not TOML either: a bare word too.
  if (!nonAsciiOutsideStrings(o.value)) {
    try {
      toml::table parsed =
          toml::parse(std::string(kOverrideValueKey) + " = " + o.value, std::string_view("--set"));
      if (parsed.size() == 1 && parsed.contains(kOverrideValueKey)) return parsed;
    } catch (const toml::parse_error&) {
      // Not TOML: a bare word such as sphere.
    }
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

toml::table writeData(const DataSettings& data) {
  toml::table t = rowsOf(dataSchema(), data);
  if (data.timestep)
    t.insert_or_assign("timestep", *data.timestep);
  else
    t.insert_or_assign("time", data.time);
  dataSource(data.source).write(data, t);
  return t;
}

toml::table writeGlyphs(const GlyphSettings& g) {
  toml::table t = rowsOf(glyphSchema(), g);
  t.insert_or_assign("history", rowsOf(historySchema(), g.history));
  t.insert_or_assign("orientation_difference",
                     rowsOf(orientationDifferenceSchema(), g.orientationDifference));
  t.insert_or_assign("dipole", rowsOf(dipoleSchema(), g.dipole));
  t.insert_or_assign("comet", rowsOf(cometSchema(), g.comet));
  t.insert_or_assign("twig", rowsOf(twigSchema(), g.twig));
  t.insert_or_assign("halo", rowsOf(haloSchema(), g.halo));
  t.insert_or_assign("subsample", rowsOf(subsampleSchema(), g.subsample));
  t.insert_or_assign("triglyph", rowsOf(triglyphSchema(), g.triglyph));
  t.insert_or_assign("cross", rowsOf(crossSchema(), g.cross));
  t.insert_or_assign("rings", rowsOf(ringSchema(), g.rings));
  t.insert_or_assign("arrow", rowsOf(arrowSchema(), g.arrow));
  return t;
}

toml::table writeLighting(const LightingSettings& l) {
  toml::table t = rowsOf(lightingSchema(), l);
  t.insert_or_assign("ao", rowsOf(aoSchema(), l.ao));
  t.insert_or_assign("light", rowsOf(lightSchema(), l.light));
  t.insert_or_assign("fog", rowsOf(depthCueSchema("lighting.fog"), l.fog));
  t.insert_or_assign("attenuation", rowsOf(depthCueSchema("lighting.attenuation"), l.attenuation));
  return t;
}

template <class S>
void writeObjects(const Section<S>& section, const std::vector<S>& objects, toml::table& out,
                  void (*extra)(const S&, toml::table&) = nullptr) {
  if (objects.empty()) return;
  toml::array a;
  for (const S& object : objects) {
    toml::table t = rowsOf(section, object);
    if (extra != nullptr) extra(object, t);
    a.push_back(std::move(t));
  }
  out.insert_or_assign(leafOf(section), std::move(a));
}

toml::table writeContext(const ContextSettings& c) {
  toml::table out;
  writeObjects(isosurfaceSchema(), c.isosurfaces, out);
  writeObjects(latticeSchema(), c.lattices, out);
  writeObjects(sliceSchema(), c.slices, out);
  writeObjects(
      planeSchema(), c.planes, out, +[](const PlaneSettings& pl, toml::table& t) {
        if (pl.kind == PlaneKind::Fault) t.insert_or_assign("data", writeData(pl.data));
      });
  out.insert_or_assign(leafOf(boxSchema()), rowsOf(boxSchema(), c.box));
  out.insert_or_assign(leafOf(axesSchema()), rowsOf(axesSchema(), c.axes));
  return out;
}

std::string readFile(const fs::path& file) {
  std::error_code ec;
  if (fs::is_directory(file, ec))
    throw SceneError(file.string() + ": cannot read scene file: " + std::strerror(EISDIR),
                     {.file = file.string()});
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(file.c_str(), "rb"), &std::fclose);
  if (!f) {
    const int err = errno;
    throw SceneError(file.string() + ": cannot open scene file: " + std::strerror(err),
                     {.file = file.string()});
  }
  std::string text;
  constexpr std::size_t kReadChunkBytes = 1 << 16;
  std::array<char, kReadChunkBytes> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), f.get())) > 0) text.append(buf.data(), n);
  if (std::ferror(f.get())) {
    const int err = errno;
    throw SceneError(file.string() + ": cannot read scene file: " + std::strerror(err),
                     {.file = file.string()});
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
  if (const std::optional<TomlTextProblem> p = nonAsciiOutsideStrings(text))
    throw SceneError(name + ":" + std::to_string(p->line) + ":" + std::to_string(p->column) + ": " +
                         p->message(),
                     {name, p->line, p->column, ""});
  toml::table root;
  try {
    root = toml::parse(std::string_view(text), std::string_view(name));
  } catch (const toml::parse_error& e) {
    const toml::source_position p = e.source().begin;
    const auto line = static_cast<int>(p.line);
    const auto column = static_cast<int>(p.column);
    fail(
        Where{name + ":" + std::to_string(line) + ":" + std::to_string(column), name, line, column},
        "", "TOML syntax error: " + std::string(e.description()), "");
  }
  Origins origins(name);
  for (const Override& o : overrides) applyOverride(root, o, origins);
  Scene scene = readScene(TableReader(origins, &root, ""), baseDir);
  scene.sourceText = text;
  return scene;
}

std::string didYouMean(const std::string& given, const std::vector<std::string>& candidates) {
  return suggestion(given, candidates);
}

std::string toToml(const Scene& scene) {
  if (scene.seed > static_cast<std::uint64_t>(kInt64Max))
    throw SceneError("toToml: seed " + std::to_string(scene.seed) +
                     " does not fit a TOML integer; allowed: " + IntRange{}.describe());
  toml::table root = rowsOf(topLevelSchema(), scene);
  toml::table output = rowsOf(outputSchema(), scene.output);
  output.insert_or_assign("video", rowsOf(videoSchema(), scene.output.video));
  root.insert_or_assign("output", std::move(output));
  toml::table camera = rowsOf(cameraSchema(), scene.camera);
  if (!scene.camera.keyframes.empty()) {
    toml::array keys;
    for (const CameraKeyframe& k : scene.camera.keyframes)
      keys.push_back(rowsOf(keyframeSchema(), k));
    camera.insert_or_assign("keyframe", std::move(keys));
  }
  camera.insert_or_assign("orbit", rowsOf(orbitSchema(), scene.camera.orbit));
  root.insert_or_assign("camera", std::move(camera));
  root.insert_or_assign("data", writeData(scene.data));
  root.insert_or_assign("filters", rowsOf(filterSchema(), scene.filters));
  root.insert_or_assign("glyphs", writeGlyphs(scene.glyphs));
  root.insert_or_assign("context", writeContext(scene.context));
  root.insert_or_assign("colorbar", rowsOf(colorbarSchema(), scene.colorbar));
  toml::table annotate;
  writeObjects(textLabelSchema(), scene.annotate.texts, annotate);
  writeObjects(scalebarSchema(), scene.annotate.scalebars, annotate);
  annotate.insert_or_assign(leafOf(orientationSchema()),
                            rowsOf(orientationSchema(), scene.annotate.orientation));
  root.insert_or_assign("annotate", std::move(annotate));
  root.insert_or_assign("lighting", writeLighting(scene.lighting));
  root.insert_or_assign("preview", toml::table{{"ssao", rowsOf(ssaoSchema(), scene.preview.ssao)}});
  root.insert_or_assign("animation", rowsOf(animationSchema(), scene.animation));
  std::ostringstream out;
  out << memoryComment(scene.data) << toml::toml_formatter(root, kTomlWriteFlags) << '\n';
  return out.str();
}

}  // namespace gt::scene
