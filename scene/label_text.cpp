#include "scene/label_text.h"

#include <algorithm>
#include <cstdio>

#include <toml++/toml.h>

#include "scene/scene_parser.h"
#include "scene/scene_schema.h"

namespace gt::scene {
namespace {

// The per-frame values; each is a number.
constexpr std::string_view kFrameNames[] = {"time", "timestep", "frame", "magnitude_min",
                                            "magnitude_max"};
constexpr int kMaxPrecision = 17;  // past a double's digits nothing changes

// Scene keys that take a precision: numbers (a "number" or "integer" row).
const std::map<std::string, bool>& sceneKeys() {
  static const std::map<std::string, bool> keys = [] {
    std::map<std::string, bool> out;
    for (const SectionDoc& section : schemaDocs()) {
      if (section.heading.starts_with("[[")) continue;  // one value per object, not per scene
      for (const KeyDoc& key : section.keys) {
        if (key.type == "table") continue;
        const std::string name = section.path.empty() ? key.name : section.path + "." + key.name;
        out.emplace(name, key.type == "number" || key.type == "integer");
      }
    }
    return out;
  }();
  return keys;
}

bool isFrameName(std::string_view name, const std::vector<std::string>& extra) {
  return std::ranges::find(kFrameNames, name) != std::end(kFrameNames) ||
         std::ranges::find(extra, name) != extra.end();
}

std::string formatted(double v, const LabelPiece& p) {
  if (p.conversion == 0) return formatNumber(v);
  char fmt[16];
  if (p.precision >= 0)
    std::snprintf(fmt, sizeof fmt, "%%.%d%c", p.precision, p.conversion);
  else
    std::snprintf(fmt, sizeof fmt, "%%%c", p.conversion);
  char buf[400];  // %.17f of 1e308 is 326 characters
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace

std::vector<std::string> placeholderNames(const std::vector<std::string>& extra) {
  std::vector<std::string> names = extra;
  for (std::string_view n : kFrameNames) names.emplace_back(n);
  for (const auto& [name, numeric] : sceneKeys()) names.push_back(name);
  return names;
}

LabelTemplate parseLabelTemplate(std::string_view text, const std::vector<std::string>& extra) {
  LabelTemplate out;
  LabelPiece piece;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '}') {
      if (i + 1 < text.size() && text[i + 1] == '}') {
        piece.literal += '}';
        ++i;
        continue;
      }
      throw LabelTemplateError("a '}' with no '{' (write '}}' for a brace)", i);
    }
    if (c != '{') {
      piece.literal += c;
      continue;
    }
    if (i + 1 < text.size() && text[i + 1] == '{') {
      piece.literal += '{';
      ++i;
      continue;
    }
    const std::size_t close = text.find('}', i);
    if (close == std::string_view::npos)
      throw LabelTemplateError("a '{' with no '}' (write '{{' for a brace)", i);
    const std::string_view inside = text.substr(i + 1, close - i - 1);
    const std::size_t colon = inside.find(':');
    piece.name = std::string(inside.substr(0, colon));
    const bool frameName = isFrameName(piece.name, extra);
    const auto key = sceneKeys().find(piece.name);
    if (!frameName && key == sceneKeys().end())
      throw LabelTemplateError("placeholder {" + piece.name + "} names no value", i, piece.name);
    if (colon != std::string_view::npos) {
      const std::string_view spec = inside.substr(colon + 1);
      const std::string bad = "placeholder {" + std::string(inside) + "}: precision " +
                              std::string(spec) + " is not .N followed by f, e or g";
      if (spec.empty() || std::string_view("feg").find(spec.back()) == std::string_view::npos)
        throw LabelTemplateError(bad, i);
      piece.conversion = spec.back();
      const std::string_view digits = spec.substr(0, spec.size() - 1);
      if (!digits.empty()) {
        if (digits[0] != '.' || digits.size() < 2 || digits.size() > 3 ||
            !std::all_of(digits.begin() + 1, digits.end(),
                         [](char d) { return d >= '0' && d <= '9'; }))
          throw LabelTemplateError(bad, i);
        piece.precision = std::stoi(std::string(digits.substr(1)));
        if (piece.precision > kMaxPrecision)
          throw LabelTemplateError("placeholder {" + std::string(inside) + "}: precision above " +
                                       std::to_string(kMaxPrecision),
                                   i);
      }
      if (!frameName && !key->second)
        throw LabelTemplateError(
            "placeholder {" + std::string(inside) + "}: " + piece.name + " is not a number", i);
    }
    out.push_back(std::move(piece));
    piece = {};
    i = close;
  }
  out.push_back(std::move(piece));
  return out;
}

struct LabelValues::Toml {
  toml::table table;
};

LabelValues::LabelValues(const Scene& scene, double magnitudeMin, double magnitudeMax,
                         std::int64_t frame)
    : timestep_(scene.data.timestep), frame_(frame), toml_(std::make_unique<Toml>()) {
  numbers_["time"] = scene.data.time;
  numbers_["magnitude_min"] = magnitudeMin;
  numbers_["magnitude_max"] = magnitudeMax;
  toml_->table = toml::parse(toToml(scene));
}
LabelValues::~LabelValues() = default;
LabelValues::LabelValues(LabelValues&&) noexcept = default;

std::string LabelValues::expand(const LabelTemplate& label) const {
  std::string out;
  for (const LabelPiece& p : label) {
    out += p.literal;
    if (p.name.empty()) continue;
    if (p.name == "timestep" || p.name == "frame") {
      const std::optional<std::int64_t> v = p.name == "frame" ? frame_ : timestep_;
      if (!v)
        out += "unset";
      else
        out += p.conversion ? formatted(static_cast<double>(*v), p) : std::to_string(*v);
      continue;
    }
    if (const auto it = numbers_.find(p.name); it != numbers_.end()) {
      out += formatted(it->second, p);
      continue;
    }
    if (!sceneKeys().contains(p.name))
      throw std::invalid_argument("label placeholder {" + p.name + "} names no value");
    const auto node = toml_->table.at_path(p.name);
    if (!node) {
      out += "unset";
    } else if (const auto* s = node.as_string()) {
      out += s->get();
    } else if (const auto* d = node.as_floating_point()) {
      out += formatted(d->get(), p);
    } else if (const auto* n = node.as_integer()) {
      out += p.conversion ? formatted(static_cast<double>(n->get()), p) : std::to_string(n->get());
    } else if (const auto* b = node.as_boolean()) {
      out += b->get() ? "true" : "false";
    } else if (const auto* a = node.as_array()) {
      std::string items;
      for (const toml::node& e : *a) {
        items += items.empty() ? "" : ", ";
        if (const auto* ed = e.as_floating_point())
          items += formatNumber(ed->get());
        else if (const auto* ei = e.as_integer())
          items += std::to_string(ei->get());
        else if (const auto* es = e.as_string())
          items += es->get();
      }
      out += "[" + items + "]";
    } else {
      out += "unset";
    }
  }
  return out;
}

}  // namespace gt::scene
