// The grammar of [colorbar] format (docs/scene-format.md): "auto", or text holding exactly one
// printf conversion %[flags][width][.precision](f|F|e|E|g|G|a|A) for a double, "%%" for a
// literal percent sign, width and precision at most 60. Anything else ('*', length modifiers,
// %d or %s, two conversions) would make snprintf read an argument that is not there.
//
// It lives in the scene library so that the parser can report a bad format with its file
// position (scene_parser.cpp), and the legend (annotate/colorbar.h) checks formats given to it
// directly with the same rule.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace gt::scene {

// What is wrong with `format`, or nullopt when it is valid.
std::optional<std::string> tickFormatProblem(std::string_view format);

}  // namespace gt::scene
