// The in-place edits of scene/scene_file_edit.h. Both sides are compared as toToml() writes them
// (every default filled in), so a key counts as changed only when the scene it resolves to
// differs; the text is edited through toml++'s source positions (line, column in code points,
// end exclusive). Edits are made in rounds: each round parses the current text again, applies
// every change to a key already in it, or else inserts one missing key, so a key the parser
// derives from another (a shape's dipole constants) is written only when it still differs.
#include "scene/scene_file_edit.h"

#include <algorithm>
#include <cctype>
#include <optional>
#include <sstream>
#include <string_view>
#include <variant>
#include <vector>

#include "scene/scene_parser.h"
#include "scene/toml_format.h"

namespace gt::scene {
namespace {

// A key, or an index into an array of tables.
using Step = std::variant<std::string, std::size_t>;
using Path = std::vector<Step>;

std::string describe(const Path& path) {
  std::string out;
  for (const Step& s : path) {
    if (const auto* key = std::get_if<std::string>(&s)) {
      if (!out.empty()) out += '.';
      out += *key;
    } else {
      out += "[" + std::to_string(std::get<std::size_t>(s)) + "]";
    }
  }
  return out.empty() ? "the file" : out;
}

// The keys of path[0, end) without the indices: what a [header] names.
std::vector<std::string> keysOf(const Path& path, std::size_t end) {
  std::vector<std::string> keys;
  for (std::size_t i = 0; i < end; ++i)
    if (const auto* key = std::get_if<std::string>(&path[i])) keys.push_back(*key);
  return keys;
}

bool insideArray(const Path& path, std::size_t end) {
  return std::any_of(path.begin(), path.begin() + static_cast<std::ptrdiff_t>(end),
                     [](const Step& s) { return std::holds_alternative<std::size_t>(s); });
}

std::string quotedKey(const std::string& key) {
  const bool bare = !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
  if (bare) return key;
  std::string out = "\"";
  for (const char c : key) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string dotted(const std::vector<std::string>& keys) {
  std::string out;
  for (const std::string& k : keys) {
    if (!out.empty()) out += '.';
    out += quotedKey(k);
  }
  return out;
}

// Every table under `node` marked inline, so that the formatter writes one value.
void makeInline(toml::node& node) {
  if (toml::table* t = node.as_table()) {
    t->is_inline(true);
    for (auto&& [key, child] : *t) makeInline(child);
  } else if (toml::array* a = node.as_array()) {
    for (toml::node& child : *a) makeInline(child);
  }
}

// A value as it is written after `key = `.
std::string valueText(const toml::node& node) {
  std::ostringstream out;
  if (node.is_table() || node.is_array()) {
    toml::table holder{{"v", node}};
    toml::node& copy = *holder.get("v");
    makeInline(copy);
    out << toml::toml_formatter(copy, kTomlWriteFlags);
  } else {
    out << toml::toml_formatter(node, kTomlWriteFlags);
  }
  return out.str();
}

bool isHeaderArray(const toml::node& node) {
  const toml::array* a = node.as_array();
  return a != nullptr && !a->empty() && a->is_array_of_tables() &&
         !a->front().as_table()->is_inline();
}

// ------------------------------------------------------------------------------ the text

// The text with its lines and toml++'s positions as byte offsets.
class Document {
 public:
  Document(std::string text, const std::string& name) : text_(std::move(text)) {
    lineStarts_.push_back(0);
    for (std::size_t i = 0; i < text_.size(); ++i)
      if (text_[i] == '\n') lineStarts_.push_back(i + 1);
    root_ = toml::parse(std::string_view(text_), std::string_view(name));
    index(root_, true);
    std::sort(headerLines_.begin(), headerLines_.end());
  }

  const std::string& text() const { return text_; }
  const toml::table& root() const { return root_; }
  std::size_t lineCount() const { return lineStarts_.size(); }
  // The first byte of a line (1-based), and the first byte after it (its '\n' included).
  std::size_t lineBegin(std::size_t line) const {
    return line < 1 ? 0 : line > lineCount() ? text_.size() : lineStarts_[line - 1];
  }
  std::size_t lineAfter(std::size_t line) const {
    return line >= lineCount() ? text_.size() : lineStarts_[line];
  }
  std::string_view lineText(std::size_t line) const {
    std::string_view s(text_);
    s = s.substr(lineBegin(line), lineAfter(line) - lineBegin(line));
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.remove_suffix(1);
    return s;
  }
  bool isComment(std::size_t line) const {
    const std::string_view s = lineText(line);
    const std::size_t at = s.find_first_not_of(" \t");
    return at != std::string_view::npos && s[at] == '#';
  }
  bool isBlank(std::size_t line) const {
    return lineText(line).find_first_not_of(" \t") == std::string_view::npos;
  }

  // toml++ counts columns in code points.
  std::size_t offset(const toml::source_position& p) const {
    std::size_t at = lineBegin(p.line);
    for (std::size_t column = 1; column < p.column && at < text_.size() && text_[at] != '\n';
         ++column) {
      ++at;
      while (at < text_.size() && (static_cast<unsigned char>(text_[at]) & 0xC0) == 0x80) ++at;
    }
    return at;
  }

  // The keys of the [header] or [[header]] starting at `at`, or nothing when none starts there.
  std::optional<std::vector<std::string>> headerAt(std::size_t at) const {
    const std::string_view s(text_);
    if (at >= s.size() || s[at] != '[') return std::nullopt;
    at += at + 1 < s.size() && s[at + 1] == '[' ? 2 : 1;
    std::vector<std::string> keys;
    const auto skipSpace = [&] {
      while (at < s.size() && (s[at] == ' ' || s[at] == '\t')) ++at;
    };
    while (true) {
      skipSpace();
      if (at >= s.size()) return std::nullopt;
      std::string key;
      if (s[at] == '"' || s[at] == '\'') {
        const char quote = s[at++];
        while (at < s.size() && s[at] != quote && s[at] != '\n') {
          if (quote == '"' && s[at] == '\\' && at + 1 < s.size()) ++at;
          key += s[at++];
        }
        if (at >= s.size() || s[at] != quote) return std::nullopt;
        ++at;
      } else {
        while (at < s.size() && (std::isalnum(static_cast<unsigned char>(s[at])) != 0 ||
                                 s[at] == '_' || s[at] == '-'))
          key += s[at++];
        if (key.empty()) return std::nullopt;
      }
      keys.push_back(key);
      skipSpace();
      if (at < s.size() && s[at] == '.') {
        ++at;
        continue;
      }
      if (at < s.size() && s[at] == ']') return keys;
      return std::nullopt;
    }
  }
  bool startsHeader(const toml::table& t) const {
    return headerAt(offset(t.source().begin)).has_value();
  }

  // The first header line after `line` (lineCount() + 1 when none).
  std::size_t nextHeader(std::size_t line) const {
    const auto it = std::upper_bound(headerLines_.begin(), headerLines_.end(), line);
    return it == headerLines_.end() ? lineCount() + 1 : *it;
  }
  // The last line holding a value of the table whose header is on `line` (0: the root), or
  // `line` itself when it holds none.
  std::size_t lastValueLine(std::size_t line) const {
    const std::size_t next = nextHeader(line);
    std::size_t last = line;
    for (const auto& [begin, end] : valueLines_)
      if (begin > line && begin < next) last = std::max(last, end);
    return last;
  }

 private:
  void index(const toml::table& t, bool isRoot) {
    if (!isRoot && startsHeader(t)) headerLines_.push_back(t.source().begin.line);
    for (auto&& [key, child] : t) {
      if (const toml::table* sub = child.as_table(); sub != nullptr && !sub->is_inline()) {
        index(*sub, false);
      } else if (isHeaderArray(child)) {
        for (const toml::node& element : *child.as_array()) index(*element.as_table(), false);
      } else {
        valueLines_.emplace_back(child.source().begin.line, child.source().end.line);
      }
    }
  }

  std::string text_;
  std::vector<std::size_t> lineStarts_;
  toml::table root_;
  std::vector<std::size_t> headerLines_;
  std::vector<std::pair<std::size_t, std::size_t>> valueLines_;
};

// How a table appears in the text.
enum class Form {
  Root,
  Header,          // [a.b] or [[a.b]]
  Inline,          // a = { ... }
  Dotted,          // made by dotted keys (a.b = 1)
  ImpliedByHeader  // made by a sub-table's header ([a.b] makes a) and never declared itself
};

Form formOf(const Document& doc, const toml::table& t, const Path& path, std::size_t depth) {
  if (depth == 0) return Form::Root;
  if (t.is_inline()) return Form::Inline;
  const auto header = doc.headerAt(doc.offset(t.source().begin));
  if (!header) return Form::Dotted;
  return *header == keysOf(path, depth) ? Form::Header : Form::ImpliedByHeader;
}

// The nodes along `path` that the text has: chain[i] after i steps.
std::vector<const toml::node*> locate(const toml::table& root, const Path& path) {
  std::vector<const toml::node*> chain{&root};
  for (const Step& step : path) {
    const toml::node* at = chain.back();
    const toml::node* next = nullptr;
    if (const auto* key = std::get_if<std::string>(&step)) {
      if (const toml::table* t = at->as_table()) next = t->get(*key);
    } else if (const toml::array* a = at->as_array()) {
      const std::size_t i = std::get<std::size_t>(step);
      if (i < a->size()) next = a->get(i);
    }
    if (next == nullptr) break;
    chain.push_back(next);
  }
  return chain;
}

struct Edit {
  std::size_t begin, end;
  std::string text;
};

std::string applied(const std::string& text, std::vector<Edit> edits) {
  std::stable_sort(edits.begin(), edits.end(),
                   [](const Edit& a, const Edit& b) { return a.begin < b.begin; });
  std::string out;
  std::size_t at = 0;
  bool lastDeletes = false;
  for (const Edit& e : edits) {
    if (e.begin < at) {
      // Two sections' lines may share the blank lines between them.
      if (!(lastDeletes && e.text.empty())) throw SceneError("two edits of one place");
      at = std::max(at, e.end);
      continue;
    }
    lastDeletes = e.text.empty();
    out.append(text, at, e.begin - at);
    out += e.text;
    at = e.end;
  }
  out.append(text, at, std::string::npos);
  return out;
}

// `block` appended at the end of the file, after a blank line.
Edit appendAtEnd(const Document& doc, const std::string& block) {
  const std::string& text = doc.text();
  std::string lead;
  if (!text.empty() && text.back() != '\n') lead = "\n";
  if (!text.empty()) lead += "\n";
  return {text.size(), text.size(), lead + block};
}

// ------------------------------------------------------------------------------ changes

struct Change {
  Path path;
  const toml::node* before = nullptr;  // in the text's scene; null: absent
  const toml::node* after = nullptr;   // in the saved scene; null: to remove
};

void diff(const toml::node* before, const toml::node& after, Path& path, std::vector<Change>& out) {
  if (const toml::table* t = after.as_table()) {
    const toml::table* old = before != nullptr ? before->as_table() : nullptr;
    for (auto&& [key, child] : *t) {
      path.emplace_back(std::string(key.str()));
      diff(old != nullptr ? old->get(key.str()) : nullptr, child, path, out);
      path.pop_back();
    }
    if (old != nullptr)
      for (auto&& [key, child] : *old)
        if (!t->contains(key.str())) {
          path.emplace_back(std::string(key.str()));
          out.push_back({path, &child, nullptr});
          path.pop_back();
        }
    return;
  }
  const toml::array* a = after.as_array();
  const toml::array* old = before != nullptr ? before->as_array() : nullptr;
  if (a != nullptr && old != nullptr && a->is_array_of_tables() && old->is_array_of_tables() &&
      !a->empty() && a->size() == old->size()) {
    for (std::size_t i = 0; i < a->size(); ++i) {
      path.emplace_back(i);
      diff(old->get(i), *a->get(i), path, out);
      path.pop_back();
    }
    return;
  }
  if (before != nullptr && valueText(*before) == valueText(after)) return;
  out.push_back({path, before, &after});
}

// Which of `before`'s elements stay so that the most of `after`'s keys keep their values (in
// order; after.size() < before.size()): kept[i] for each element of `before`.
std::vector<bool> keptElements(const toml::array& before, const toml::array& after) {
  const std::size_t n = before.size(), m = after.size();
  const auto score = [&](std::size_t i, std::size_t j) {
    int same = 0;
    const toml::table *b = before.get(i)->as_table(), *a = after.get(j)->as_table();
    for (auto&& [key, value] : *a)
      if (const toml::node* old = b->get(key.str()); old && valueText(*old) == valueText(value))
        ++same;
    return same;
  };
  constexpr int kNone = -1;
  // best[i][j]: the first j elements of `after` matched among the first i of `before`.
  std::vector<std::vector<int>> best(n + 1, std::vector<int>(m + 1, kNone));
  for (std::size_t i = 0; i <= n; ++i) best[i][0] = 0;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= std::min(i, m); ++j) {
      best[i][j] = best[i - 1][j];
      if (best[i - 1][j - 1] != kNone)
        best[i][j] = std::max(best[i][j], best[i - 1][j - 1] + score(i - 1, j - 1));
    }
  std::vector<bool> kept(n, false);
  for (std::size_t i = n, j = m; j > 0; --i) {
    const bool match =
        best[i - 1][j - 1] != kNone && best[i][j] == best[i - 1][j - 1] + score(i - 1, j - 1);
    if (match) {
      kept[i - 1] = true;
      --j;
    }
  }
  return kept;
}

// The lines of one [[element]] section: its header, the comment lines just above it, and what
// follows up to the comment lines just above the next header. False when sub-tables of the
// element are declared elsewhere.
bool sectionLines(const Document& doc, const toml::table& element, std::size_t& first,
                  std::size_t& last) {
  const std::size_t header = element.source().begin.line;
  const std::size_t next = doc.nextHeader(header);
  bool contiguous = true;
  const auto check = [&](const auto& self, const toml::table& t) -> void {
    for (auto&& [key, child] : t) {
      const toml::table* sub = child.as_table();
      if (sub == nullptr || sub->is_inline()) continue;
      if (doc.startsHeader(*sub)) contiguous = false;  // [a.b] of an element: not handled
      self(self, *sub);
    }
  };
  check(check, element);
  if (!contiguous) return false;
  first = header;
  while (first > 1 && doc.isComment(first - 1)) --first;
  last = next - 1;
  if (next <= doc.lineCount()) {
    while (last > header && doc.isComment(last)) --last;
  } else {
    while (first > 1 && doc.isBlank(first - 1)) --first;  // no blank lines left at the end
  }
  return true;
}

std::string sectionsText(const std::vector<std::string>& keys, const toml::array& elements) {
  toml::array copy = elements;
  toml::table root;
  toml::table* at = &root;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i)
    at = at->emplace(keys[i], toml::table{}).first->second.as_table();
  at->emplace(keys.back(), std::move(copy));
  std::ostringstream out;
  out << toml::toml_formatter(root, kTomlWriteFlags) << '\n';
  return out.str();
}

// Edits for a change to a key the text has; false when there is none.
bool editInPlace(const Document& doc, const Change& change, std::vector<Edit>& edits) {
  const std::vector<const toml::node*> chain = locate(doc.root(), change.path);
  if (chain.size() != change.path.size() + 1) return false;
  const toml::node& node = *chain.back();
  const toml::table* parent = chain[chain.size() - 2]->as_table();
  const std::string& text = doc.text();
  const std::size_t begin = doc.offset(node.source().begin);
  const std::size_t end = doc.offset(node.source().end);

  if (isHeaderArray(node)) {  // [[sections]]: drop the elements that went, append new ones
    const toml::array& inText = *node.as_array();
    const toml::array* before = change.before != nullptr ? change.before->as_array() : nullptr;
    const toml::array* after = change.after != nullptr ? change.after->as_array() : nullptr;
    if (before == nullptr || before->size() != inText.size() ||
        (after != nullptr && !after->empty() && !after->is_array_of_tables()))
      return false;
    const std::size_t count = after != nullptr ? after->size() : 0;
    if (count > before->size()) {  // the first ones pair by index, the rest go at the end
      toml::array added;
      for (std::size_t i = before->size(); i < count; ++i) added.push_back(*after->get(i));
      edits.push_back(
          appendAtEnd(doc, sectionsText(keysOf(change.path, change.path.size()), added)));
      return true;
    }
    const std::vector<bool> kept =
        count == 0 ? std::vector<bool>(before->size(), false) : keptElements(*before, *after);
    for (std::size_t i = 0; i < kept.size(); ++i) {
      if (kept[i]) continue;
      std::size_t first = 0, last = 0;
      if (!sectionLines(doc, *inText.get(i)->as_table(), first, last)) return false;
      edits.push_back({doc.lineBegin(first), doc.lineAfter(last), ""});
    }
    return true;
  }
  if (change.after == nullptr) {  // remove the key
    if (parent == nullptr || (node.is_table() && !node.as_table()->is_inline())) return false;
    if (parent->is_inline()) {
      const auto it = parent->find(std::get<std::string>(change.path.back()));
      std::size_t from = doc.offset(it->first.source().begin), to = end;
      if (from > begin) return false;  // a dotted key inside the braces: not handled
      std::size_t after = to;
      while (after < text.size() && (text[after] == ' ' || text[after] == '\t')) ++after;
      if (after < text.size() && text[after] == ',') {
        to = after + 1;
        while (to < text.size() && (text[to] == ' ' || text[to] == '\t')) ++to;
      } else {
        std::size_t before = from;
        while (before > 0 && (text[before - 1] == ' ' || text[before - 1] == '\t')) --before;
        if (before > 0 && text[before - 1] == ',') from = before - 1;
      }
      edits.push_back({from, to, ""});
      return true;
    }
    // `key = value` starts its line outside braces; the line goes, with any comment on it.
    const std::size_t line = node.source().begin.line;
    const std::string_view lead =
        std::string_view(text).substr(doc.lineBegin(line), begin - doc.lineBegin(line));
    if (lead.find('=') == std::string_view::npos) return false;
    edits.push_back({doc.lineBegin(line), doc.lineAfter(node.source().end.line), ""});
    return true;
  }

  if (node.is_table() && !node.as_table()->is_inline()) return false;
  edits.push_back({begin, end, valueText(*change.after)});
  return true;
}

// The edit that adds a key the text lacks; false when it cannot.
bool insert(const Document& doc, const Change& change, std::vector<Edit>& edits) {
  if (change.after == nullptr) return false;
  const Path& path = change.path;
  const std::vector<const toml::node*> chain = locate(doc.root(), path);
  std::size_t depth = chain.size() - 1;
  if (depth == path.size() || chain.back()->as_table() == nullptr) return false;
  for (std::size_t i = depth; i < path.size(); ++i)
    if (!std::holds_alternative<std::string>(path[i])) return false;
  const bool sections = isHeaderArray(*change.after);
  // A table made by dotted keys takes more dotted keys where those are.
  bool dottedOnly = insideArray(path, depth);
  Form form = formOf(doc, *chain[depth]->as_table(), path, depth);
  while (form == Form::Dotted) {
    --depth;
    dottedOnly = true;
    form = formOf(doc, *chain[depth]->as_table(), path, depth);
  }
  const std::vector<std::string> all = keysOf(path, path.size());
  const std::vector<std::string> holder = keysOf(path, depth);
  const std::vector<std::string> rest(all.begin() + static_cast<std::ptrdiff_t>(holder.size()),
                                      all.end());
  const std::string& text = doc.text();
  const toml::table& table = *chain[depth]->as_table();

  if (form == Form::Inline) {
    std::size_t close = doc.offset(table.source().end);
    if (close == 0 || text[close - 1] != '}') return false;
    --close;
    std::size_t last = close;
    while (last > 0 && (text[last - 1] == ' ' || text[last - 1] == '\t')) --last;
    const std::string pair = dotted(rest) + " = " + valueText(*change.after);
    if (last > 0 && text[last - 1] == '{')
      edits.push_back({last, close, " " + pair + " "});
    else
      edits.push_back({last, last, ", " + pair});
    return true;
  }
  if (form == Form::ImpliedByHeader && dottedOnly) return false;
  if (sections && !dottedOnly) {
    edits.push_back(appendAtEnd(doc, sectionsText(all, *change.after->as_array())));
    return true;
  }
  if (form == Form::ImpliedByHeader || (rest.size() > 1 && !dottedOnly)) {
    const std::vector<std::string> header(all.begin(), all.end() - 1);
    edits.push_back(appendAtEnd(doc, "[" + dotted(header) + "]\n" + quotedKey(all.back()) + " = " +
                                         valueText(*change.after) + "\n"));
    return true;
  }
  // A line after the table's last value (for the root, before the first header).
  const std::string line = dotted(rest) + " = " + valueText(*change.after) + "\n";
  const std::size_t headerLine = form == Form::Root ? 0 : table.source().begin.line;
  std::size_t lastLine = doc.lastValueLine(headerLine);
  if (form == Form::Root && lastLine == 0) {
    // No root key yet: before the first header and the comment lines just above it.
    std::size_t first = doc.nextHeader(0);
    if (first > doc.lineCount()) {
      edits.push_back(appendAtEnd(doc, line));
      return true;
    }
    while (first > 1 && doc.isComment(first - 1)) --first;
    edits.push_back({doc.lineBegin(first), doc.lineBegin(first), line});
    return true;
  }
  const std::size_t at = doc.lineAfter(lastLine);
  const bool needsNewline = at == text.size() && !text.empty() && text.back() != '\n';
  edits.push_back({at, at, (needsNewline ? "\n" : "") + line});
  return true;
}

toml::table resolvedTable(const std::string& text, const std::string& name,
                          const std::filesystem::path& baseDir) {
  const std::string resolved = toToml(parseScene(text, name, {}, baseDir));
  return toml::parse(std::string_view(resolved), std::string_view(name));
}

}  // namespace

std::string editSceneText(const std::string& text, const Scene& scene, const std::string& name,
                          const std::filesystem::path& baseDir) {
  const std::string wanted = toToml(scene);
  const toml::table target = toml::parse(std::string_view(wanted), std::string_view(name));
  std::string current = text;
  std::size_t rounds = 0, limit = 0;
  while (true) {
    toml::table now;
    try {
      now = resolvedTable(current, name, baseDir);
    } catch (const SceneError& e) {
      throw SceneError(std::string("the edited file does not read back: ") + e.what());
    }
    std::vector<Change> changes;
    Path path;
    diff(&now, target, path, changes);
    if (changes.empty()) return current;
    // Each round settles at least one change, unless a change brings others along.
    if (rounds == 0) limit = 2 * changes.size() + 4;
    if (++rounds > limit)
      throw SceneError(name + ": " + describe(changes.front().path) +
                       " does not read back as saved after editing it in place");
    const Document doc(current, name);
    std::vector<Edit> edits;
    for (const Change& c : changes) editInPlace(doc, c, edits);
    if (edits.empty())
      for (const Change& c : changes)
        if (insert(doc, c, edits)) break;
    if (edits.empty())
      throw SceneError(name + ": cannot write " + describe(changes.front().path) +
                       " into the file in place");
    std::string next = applied(current, std::move(edits));
    if (next == current)
      throw SceneError(name + ": " + describe(changes.front().path) +
                       " does not read back as saved after editing it in place");
    current = std::move(next);
  }
}

}  // namespace gt::scene
