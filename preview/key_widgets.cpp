// Widgets from schema rows (preview/key_widgets.h).
#include "preview/key_widgets.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace gt::preview::ui {
namespace {

// "head_radius_ratio" -> "head radius ratio": the key as the docs spell it, readable.
std::string labelOf(const scene::Key& key) {
  std::string label(key.name);
  std::ranges::replace(label, '_', ' ');
  return label;
}

void tooltip(const scene::Key& key) {
  if (!key.doc.empty() && ImGui::IsItemHovered())
    ImGui::SetTooltip("%.*s", static_cast<int>(key.doc.size()), key.doc.data());
}

// The slider's ends for a two-sided range; an open end is pulled in so the slider cannot reach
// a value the parser refuses.
std::pair<double, double> sliderEnds(const scene::Interval& r) {
  const double inset = 1e-3 * (r.hi - r.lo);
  return {r.loOpen ? r.lo + inset : r.lo, r.hiOpen ? r.hi - inset : r.hi};
}

// Sliders for short two-sided ranges (an opacity, an angle); drags, clamped to the range, for
// everything else (a size, a speed).
constexpr double kLongestSlider = 1000.0;

bool numberWidget(const char* label, const scene::Interval& r, double& v) {
  if (r.twoSided() && r.hi - r.lo <= kLongestSlider) {
    auto [lo, hi] = sliderEnds(r);
    return ImGui::SliderScalar(label, ImGuiDataType_Double, &v, &lo, &hi, "%.4g");
  }
  const double speed = std::max(std::abs(v) * 0.005, 1e-4);
  double lo = std::isfinite(r.lo) ? (r.loOpen ? r.lo + 1e-9 : r.lo) : -1e300;
  double hi = std::isfinite(r.hi) ? (r.hiOpen ? r.hi - 1e-9 : r.hi) : 1e300;
  return ImGui::DragScalar(label, ImGuiDataType_Double, &v, static_cast<float>(speed), &lo, &hi,
                           "%.5g", ImGuiSliderFlags_AlwaysClamp);
}

bool vectorWidget(const scene::Key& key, const char* label, double* v, int n) {
  if (key.look == scene::KeyLook::Color && n == 3) {
    float f[3] = {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
    if (!ImGui::ColorEdit3(label, f, ImGuiColorEditFlags_Float)) return false;
    for (int i = 0; i < 3; ++i) v[i] = f[i];
    return true;
  }
  double length = 0.0;
  for (int i = 0; i < n; ++i) length = std::max(length, std::abs(v[i]));
  const double speed = std::max(length * 0.002, 1e-4);
  double lo = std::isfinite(key.range.lo) ? key.range.lo : -1e300;
  double hi = std::isfinite(key.range.hi) ? key.range.hi : 1e300;
  return ImGui::DragScalarN(label, ImGuiDataType_Double, v, n, static_cast<float>(speed), &lo, &hi,
                            "%.5g", ImGuiSliderFlags_AlwaysClamp);
}

bool integerWidget(const scene::Key& key, const char* label, std::int64_t& v) {
  std::int64_t lo = key.integers.lo;
  std::int64_t hi = key.integers.hi;
  return ImGui::DragScalar(label, ImGuiDataType_S64, &v, 0.2f, &lo, &hi, nullptr,
                           ImGuiSliderFlags_AlwaysClamp);
}

// An optional value: "auto" (unset, the resolved value greyed) or a value of its own.
template <class T, class Edit>
bool optionalWidget(const char* label, std::optional<T>& value, const std::optional<T>& resolved,
                    T fallback, Edit&& edit) {
  ImGui::PushID(label);
  bool automatic = !value.has_value();
  bool changed = false;
  if (ImGui::Checkbox("auto", &automatic)) {
    value = automatic ? std::nullopt : std::optional<T>(resolved.value_or(fallback));
    changed = true;
  }
  ImGui::SameLine();
  T shown = value.value_or(resolved.value_or(fallback));
  ImGui::BeginDisabled(automatic);
  if (edit(shown) && !automatic) {
    value = shown;
    changed = true;
  }
  ImGui::EndDisabled();
  ImGui::PopID();
  return changed;
}

bool comboWidget(const char* label, const std::vector<std::string>& names, std::string& value) {
  bool changed = false;
  if (ImGui::BeginCombo(label, value.c_str())) {
    for (const std::string& name : names)
      if (ImGui::Selectable(name.c_str(), name == value)) {
        changed = name != value;
        value = name;
      }
    ImGui::EndCombo();
  }
  return changed;
}

}  // namespace

bool keyWidget(const scene::Key& key, const scene::ValueRef& value,
               const scene::ValueRef& resolved) {
  const std::string label = labelOf(key);
  const char* l = label.c_str();
  bool changed = false;
  std::visit(
      [&](auto p) {
        using P = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<decltype(p), scene::EnumRef>) {
          std::vector<const char*> items;
          for (const std::string_view name : *p.names) items.push_back(name.data());  // literals
          int index = p.index();
          changed = ImGui::Combo(l, &index, items.data(), static_cast<int>(items.size()));
          if (changed) p.setIndex(index);
        } else if constexpr (std::is_same_v<P, bool>) {
          changed = ImGui::Checkbox(l, p);
        } else if constexpr (std::is_same_v<P, int> || std::is_same_v<P, std::int64_t> ||
                             std::is_same_v<P, std::uint64_t>) {
          auto v = static_cast<std::int64_t>(*p);
          changed = integerWidget(key, l, v);
          if (changed) *p = static_cast<P>(v);
        } else if constexpr (std::is_same_v<P, double>) {
          changed = numberWidget(l, key.range, *p);
        } else if constexpr (std::is_same_v<P, std::optional<double>>) {
          const auto* r = std::get_if<std::optional<double>*>(&resolved);
          const double fallback = std::isfinite(key.range.lo) ? key.range.lo + 1.0 : 1.0;
          changed =
              optionalWidget<double>(l, *p, r != nullptr ? **r : std::nullopt, fallback,
                                     [&](double& v) { return numberWidget(l, key.range, v); });
        } else if constexpr (std::is_same_v<P, std::string>) {
          if (key.stringChoices != nullptr) {
            static thread_local std::vector<std::string> names;
            names = key.stringChoices();
            changed = comboWidget(l, names, *p);
          } else {
            // Committed with Enter, so a half-typed name is not validated on every key.
            std::string buffer = *p;
            changed = ImGui::InputText(l, &buffer, ImGuiInputTextFlags_EnterReturnsTrue);
            if (changed) *p = buffer;
          }
        } else if constexpr (std::is_same_v<P, glm::dvec3>) {
          changed = vectorWidget(key, l, &p->x, 3);
        } else if constexpr (std::is_same_v<P, glm::dvec2>) {
          changed = vectorWidget(key, l, &p->x, 2);
        } else if constexpr (std::is_same_v<P, std::optional<glm::dvec3>> ||
                             std::is_same_v<P, std::optional<glm::dvec2>>) {
          using V = typename P::value_type;
          const auto* r = std::get_if<P*>(&resolved);
          changed = optionalWidget<V>(l, *p, r != nullptr ? **r : std::nullopt, V(0.5), [&](V& v) {
            return vectorWidget(key, l, &v.x, V::length());
          });
        }
      },
      value);
  tooltip(key);
  return changed;
}

}  // namespace gt::preview::ui
