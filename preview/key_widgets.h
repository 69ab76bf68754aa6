// The preview's widgets for scene keys, built from the schema's rows (scene/scene_schema.h): a
// row's type picks the widget, its range bounds the slider or drag, its names fill the combo
// and its meaning is the tooltip, so the window offers exactly what the parser accepts.
#pragma once

#include <initializer_list>
#include <string_view>

#include "scene/scene_schema.h"

namespace gt::preview::ui {

// One value's widget; `resolved` is what an unset optional currently resolves to (shown greyed
// beside an "auto" box). Returns whether the value changed. Rows the window cannot edit (paths,
// arrays of points or names) draw nothing and return false.
bool keyWidget(const scene::Key& key, const scene::ValueRef& value,
               const scene::ValueRef& resolved);

// Every row of a section that has a member and is not named in `skip`, in table order.
template <class S>
bool sectionWidgets(const scene::Section<S>& section, S& edited, const S& resolved,
                    std::initializer_list<std::string_view> skip = {}) {
  bool changed = false;
  for (const scene::Field<S>& f : section.fields) {
    if (!f.hasMember()) continue;
    bool skipped = false;
    for (const std::string_view name : skip) skipped = skipped || name == f.key.name;
    if (skipped) continue;
    changed = keyWidget(f.key, f.of(edited), f.of(resolved)) || changed;
  }
  return changed;
}

// The row named `name` of a section (one widget placed by hand among others).
template <class S>
bool rowWidget(const scene::Section<S>& section, std::string_view name, S& edited,
               const S& resolved) {
  const scene::Field<S>* f = section.find(name);
  return f != nullptr && f->hasMember() && keyWidget(f->key, f->of(edited), f->of(resolved));
}

}  // namespace gt::preview::ui
