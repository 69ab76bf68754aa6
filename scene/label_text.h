// Label templates: the text of [[annotate.text]] and a scale bar's label, with placeholders that
// are filled in for each frame (docs/figures.md lists them).
//
//   "t = {time:.2f} s"   the data time with a printf precision (.N then f, e or g)
//   "{timestep}"         the timestep shown; "{frame}" the --frames number (0 for a still)
//   "{magnitude_max}"    the largest finite |v| of the frame's data; "{magnitude_min}" the least
//   "{camera.fov}"       any scene key by its dotted name, as the resolved scene writes it
//   "{{" "}}"            literal braces
//
// A template is parsed when the scene is read, so an unknown name or a bad precision is a
// SceneError with the file position (scene_parser.cpp adds the position and a "did you mean").
// Scene keys are looked up in the resolved scene as toToml writes it: the one writer of every
// key's text, so each key (a hand-written one too) reads as the file spells it, strings
// without their quotes; an optional key left unset reads "unset".
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "scene/scene.h"

namespace gt::scene {

struct LabelPiece {
  std::string literal;  // text before the placeholder (braces unescaped)
  std::string name;     // "" for the trailing literal
  char conversion = 0;  // 'f', 'e', 'g'; 0: the value's own shortest text
  int precision = -1;   // -1: printf's default
};
using LabelTemplate = std::vector<LabelPiece>;

class LabelTemplateError : public std::runtime_error {
 public:
  LabelTemplateError(const std::string& message, std::size_t offset, std::string unknown = {})
      : std::runtime_error(message), offset_(offset), unknown_(std::move(unknown)) {}
  std::size_t offset() const { return offset_; }               // byte offset of the '{' in the text
  const std::string& unknownName() const { return unknown_; }  // set for an unknown name

 private:
  std::size_t offset_;
  std::string unknown_;
};

// Every name a placeholder may use, with `extra` ("length" for a scale bar) first: the per-frame
// values, then every scene key of a table that is not an array ([[...]] keys have no one value).
std::vector<std::string> placeholderNames(const std::vector<std::string>& extra = {});

// Throws LabelTemplateError for an unmatched brace, an unknown name, a bad precision spec or a
// precision on a key that is not a number.
LabelTemplate parseLabelTemplate(std::string_view text, const std::vector<std::string>& extra = {});

// The values one frame fills in.
class LabelValues {
 public:
  // `scene`: the frame's resolved scene (data.time and data.timestep are the frame's).
  LabelValues(const Scene& scene, double magnitudeMin, double magnitudeMax, std::int64_t frame);
  ~LabelValues();
  LabelValues(LabelValues&&) noexcept;
  void set(const std::string& name, double value) { numbers_[name] = value; }  // "length"
  // Throws std::invalid_argument for a name parseLabelTemplate would not have accepted.
  std::string expand(const LabelTemplate& label) const;

 private:
  std::map<std::string, double> numbers_;
  std::optional<std::int64_t> timestep_;
  std::int64_t frame_ = 0;
  struct Toml;
  std::unique_ptr<Toml> toml_;  // the resolved scene as toToml writes it
};

}  // namespace gt::scene
