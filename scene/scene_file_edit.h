// Saving a scene into a hand-written scene file without rewriting it: only the keys whose values
// differ are edited, in place, so comments, blank lines, key order, number spellings and every
// untouched value stay byte for byte (the preview window's Save, docs/preview.md).
//
//   const std::string text = editSceneText(scene.sourceText, scene, "quake.toml", folder);
#pragma once

#include <filesystem>
#include <string>

#include "scene/scene.h"

namespace gt::scene {

// `text` (a scene file) edited so that parseScene(result, name, {}, baseDir) reads back as
// `scene` (equal toToml). baseDir resolves relative paths as parseScene does, so a relative path
// that would point elsewhere from a new folder is rewritten (absolute). What is edited:
// - a key in the text whose value differs: the value's characters only (a comment after it on
//   the same line stays); inline tables and arrays are replaced as a whole value;
// - a key the scene no longer has (an optional set back to its default): its line(s);
// - a key not in the text: `key = value` after the last key of its table, `, key = value`
//   before the '}' of an inline table, or a new [table] at the end of the file when the table
//   is not in the text;
// - an array of [[tables]] that lost elements: the sections of the elements that went (with the
//   comment lines just above their headers); added elements are appended as [[...]] sections.
// Each step is parsed back before the next, and the result equals `scene`, or this throws
// SceneError (naming the first key it could not write in place, or the parser's message): the
// caller then writes toToml(scene) instead.
std::string editSceneText(const std::string& text, const Scene& scene, const std::string& name,
                          const std::filesystem::path& baseDir);

}  // namespace gt::scene
