// How scene files are written, shared by toToml() (scene/scene_parser.cpp) and the in-place
// edits of scene/scene_file_edit.cpp, so an edited value is spelled as toToml spells it. Only
// those two files (and label_text.cpp, which reads toToml's output) include toml++ (header-only:
// scene/CMakeLists.txt says why).
#pragma once

#include <toml++/toml.h>

namespace gt::scene {

// Basic strings only: toml++ 3.3 writes literal and multi-line strings that do not read back
// (parsing drops a leading newline, and a ''' inside ends the string early).
inline constexpr toml::format_flags kTomlWriteFlags =
    toml::format_flags::allow_unicode_strings | toml::format_flags::indentation;

}  // namespace gt::scene
