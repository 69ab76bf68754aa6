#include "scene/figure_file.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "scene/toml_format.h"
#include "scene/toml_text.h"

namespace gt::scene {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kFigureKeys = {"width",          "dpi",
                                              "margin",         "gap",
                                              "columns",        "letters",
                                              "font_size",      "colorbar",
                                              "colorbar_width", "share_color_range",
                                              "aspect",         "output",
                                              "scene",          "set",
                                              "vary",           "titles",
                                              "panel"};
const std::vector<std::string> kPanelKeys = {"scene", "title", "set"};

// Reads one table's keys, each once, with the file's positions in every message.
class Reader {
 public:
  Reader(std::string name, const toml::table& table, std::string prefix)
      : name_(std::move(name)), table_(table), prefix_(std::move(prefix)) {}

  std::string where(const toml::source_region& r) const {
    return name_ + ":" + std::to_string(r.begin.line) + ":" + std::to_string(r.begin.column);
  }
  [[noreturn]] void fail(const toml::node& node, const std::string& key,
                         const std::string& what) const {
    fail(node.source(), key, what);
  }
  [[noreturn]] void fail(const toml::source_region& r, const std::string& key,
                         const std::string& what) const {
    throw SceneError(
        where(r) + ": " + prefix_ + key + ": " + what,
        {name_, static_cast<int>(r.begin.line), static_cast<int>(r.begin.column), prefix_ + key});
  }

  void checkKeys(const std::vector<std::string>& allowed) const {
    for (const auto& [k, node] : table_) {
      const std::string key(k.str());
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(k.source(), key,
           "unknown key" + didYouMean(key, allowed) + "; [" +
               prefix_.substr(0, prefix_.size() - 1) + "] takes " + list);
    }
  }

  const toml::node* get(const std::string& key) const { return table_.get(key); }

  // A number in [lo, hi] (open at lo when `openLo`).
  void number(const std::string& key, double& out, double lo, double hi, bool openLo,
              const std::string& allowed) const {
    const toml::node* n = get(key);
    if (!n) return;
    std::optional<double> v = n->value<double>();
    if (!n->is_number() || !v) fail(*n, key, "expected a number; allowed: " + allowed);
    if (!std::isfinite(*v) || *v < lo || *v > hi || (openLo && *v == lo))
      fail(*n, key, "is " + format(*n) + "; allowed: " + allowed);
    out = *v;
  }
  void boolean(const std::string& key, bool& out) const {
    const toml::node* n = get(key);
    if (!n) return;
    if (!n->is_boolean()) fail(*n, key, "expected true or false");
    out = *n->value<bool>();
  }
  void string(const std::string& key, std::string& out) const {
    const toml::node* n = get(key);
    if (!n) return;
    if (!n->is_string()) fail(*n, key, "expected a string");
    out = *n->value<std::string>();
  }
  // An array of "KEY=VALUE" strings, as --set takes them.
  void sets(const std::string& key, std::vector<Override>& out) const {
    const toml::node* n = get(key);
    if (!n) return;
    const toml::array* a = n->as_array();
    if (!a) fail(*n, key, "expected an array of \"KEY=VALUE\" strings");
    for (const toml::node& e : *a) {
      if (!e.is_string()) fail(e, key, "expected \"KEY=VALUE\" strings, as --set takes them");
      try {
        out.push_back(parseOverride(*e.value<std::string>()));
      } catch (const SceneError& err) {
        fail(e, key, err.what());
      }
    }
  }

  static std::string format(const toml::node& n) {
    std::ostringstream os;
    n.visit([&](const auto& v) { os << toml::toml_formatter(v, kTomlWriteFlags); });
    return os.str();
  }

 private:
  std::string name_;
  const toml::table& table_;
  std::string prefix_;
};

fs::path relativeTo(const fs::path& base, const std::string& p) {
  const fs::path path(p);
  return path.is_absolute() || base.empty() ? path : base / path;
}

}  // namespace

FigureSpec parseFigure(const std::string& text, const fs::path& file) {
  const std::string name = file.empty() ? std::string("<figure>") : file.string();
  const fs::path base = file.empty() ? fs::path() : file.parent_path();
  // What toml++ 3.3.0 must not see (scene/toml_text.h), refused as the scene parser refuses it.
  if (const std::optional<TomlTextProblem> p = nonAsciiOutsideStrings(text))
    throw SceneError(name + ":" + std::to_string(p->line) + ":" + std::to_string(p->column) + ": " +
                         p->message(),
                     {name, p->line, p->column, ""});
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    const toml::source_region& r = e.source();
    throw SceneError(name + ":" + std::to_string(r.begin.line) + ":" +
                         std::to_string(r.begin.column) + ": " + std::string(e.description()),
                     {name, static_cast<int>(r.begin.line), static_cast<int>(r.begin.column), ""});
  }
  for (const auto& [k, node] : root) {
    if (k.str() == "figure") continue;
    Reader(name, root, "")
        .fail(node, std::string(k.str()),
              "unknown table" + didYouMean(std::string(k.str()), {"figure"}) +
                  "; a figure file has one [figure] table");
  }
  const toml::table* fig = root["figure"].as_table();
  if (!fig) throw SceneError(name + ": no [figure] table; a figure file has one");

  FigureSpec spec;
  spec.file = file;
  spec.text = text;
  const Reader r(name, *fig, "figure.");
  r.checkKeys(kFigureKeys);
  r.number("width", spec.width, 0.0, 10000.0, true, "(0, 10000] mm");
  r.number("dpi", spec.dpi, 0.0, 10000.0, true, "(0, 10000]");
  r.number("margin", spec.margin, 0.0, 1000.0, false, "[0, 1000] mm");
  r.number("gap", spec.gap, 0.0, 1000.0, false, "[0, 1000] mm");
  double columns = spec.columns;
  r.number("columns", columns, 1.0, 1000.0, false, "an integer in [1, 1000]");
  if (const toml::node* n = r.get("columns"); n && !n->is_integer())
    r.fail(*n, "columns", "expected an integer in [1, 1000]");
  spec.columns = static_cast<int>(columns);
  r.boolean("letters", spec.letters);
  r.number("font_size", spec.fontSize, 0.0, 100.0, true, "(0, 100] pt");
  r.boolean("colorbar", spec.colorbar);
  r.number("colorbar_width", spec.colorbarWidth, 0.0, 1000.0, true, "(0, 1000] mm");
  r.boolean("share_color_range", spec.shareColorRange);
  if (r.get("aspect")) {
    double aspect = 1.0;
    r.number("aspect", aspect, 0.0, 100.0, true, "(0, 100] (panel height / width)");
    spec.aspect = aspect;
  }
  std::string output;
  r.string("output", output);
  if (!output.empty()) spec.output = relativeTo(base, output);

  std::vector<Override> common;
  r.sets("set", common);
  const toml::node* panels = r.get("panel");
  const toml::node* scene = r.get("scene");
  const toml::node* vary = r.get("vary");
  const toml::node* titles = r.get("titles");
  if (panels && (scene || vary || titles))
    r.fail(*(scene  ? scene
             : vary ? vary
                    : titles),
           scene  ? "scene"
           : vary ? "vary"
                  : "titles",
           "give either [[figure.panel]] tables or one figure.scene with figure.vary, not both");
  if (panels) {
    const toml::array* a = panels->as_array();
    if (!a || !a->is_array_of_tables())
      r.fail(*panels, "panel", "expected [[figure.panel]] tables");
    for (const toml::node& t : *a) {
      const Reader p(name, *t.as_table(), "figure.panel.");
      p.checkKeys(kPanelKeys);
      FigurePanel panel;
      std::string path;
      p.string("scene", path);
      if (path.empty()) p.fail(t, "scene", "missing; each panel names its scene file");
      panel.scene = relativeTo(base, path);
      p.string("title", panel.title);
      panel.sets = common;
      p.sets("set", panel.sets);
      spec.panels.push_back(std::move(panel));
    }
  } else {
    if (!scene)
      throw SceneError(name +
                       ": figure: no panels; give [[figure.panel]] tables, or "
                       "figure.scene with figure.vary");
    std::string path;
    r.string("scene", path);
    std::vector<std::string> values{""};
    std::string key;
    if (vary) {
      const toml::table* v = vary->as_table();
      if (!v || v->size() != 1)
        r.fail(*vary, "vary",
               "expected one key with an array of values, e.g. "
               "{ \"data.time\" = [0.4, 0.8, 1.2] }");
      const toml::node* node = nullptr;
      for (const auto& [k, n] : *v) {
        key = std::string(k.str());
        node = &n;
      }
      const toml::array* a = node->as_array();
      if (!a || a->empty()) r.fail(*node, "vary." + key, "expected a non-empty array of values");
      values.clear();
      for (const toml::node& e : *a) values.push_back(Reader::format(e));
    }
    std::vector<std::string> titleList;
    if (titles) {
      const toml::array* a = titles->as_array();
      if (!a || a->size() != values.size())
        r.fail(*titles, "titles",
               "expected an array of " + std::to_string(values.size()) + " strings, one a panel");
      for (const toml::node& e : *a) {
        if (!e.is_string()) r.fail(e, "titles", "expected strings");
        titleList.push_back(*e.value<std::string>());
      }
    }
    for (std::size_t i = 0; i < values.size(); ++i) {
      FigurePanel panel;
      panel.scene = relativeTo(base, path);
      panel.sets = common;
      if (!key.empty()) panel.sets.push_back({key, values[i]});
      if (!titleList.empty()) panel.title = titleList[i];
      spec.panels.push_back(std::move(panel));
    }
  }
  return spec;
}

FigureSpec loadFigure(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SceneError(file.string() + ": cannot read the figure file");
  std::ostringstream text;
  text << in.rdbuf();
  return parseFigure(text.str(), file);
}

}  // namespace gt::scene
