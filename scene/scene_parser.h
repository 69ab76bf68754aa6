// Scene files: TOML in, a validated Scene out, and the resolved Scene back out as TOML.
//
// Every problem is a SceneError whose message names the file, line and column (where the
// TOML has one), the dotted key, and what is allowed, e.g.
//   quake.toml:12:1: output.sampels: unknown key (did you mean 'samples'?); [output] takes ...
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "scene/scene.h"

namespace gt::scene {

// Where a SceneError points, for callers that present it themselves (the Python module's
// glyphtrace.SceneError): the message already says all of it. `file` is empty for a problem
// outside any file (a --set override); line and column are 0 where there is no position.
struct SceneErrorLocation {
  std::string file{};
  int line = 0;
  int column = 0;
  std::string key{};  // the dotted key, or empty
};

class SceneError : public std::runtime_error {
 public:
  explicit SceneError(const std::string& message, SceneErrorLocation where = {})
      : std::runtime_error(message), where_(std::move(where)) {}
  const SceneErrorLocation& where() const { return where_; }

 private:
  SceneErrorLocation where_;
};

// One --set KEY=VALUE override; VALUE is a TOML value ("30", "[1, 2, 3]", "\"sphere\"").
// A bare word that is not valid TOML is taken as a string, so --set glyphs.shape=sphere works.
struct Override {
  std::string key;
  std::string value;
};

// Parses "KEY=VALUE" as given on the command line; throws SceneError when there is no '='.
Override parseOverride(const std::string& assignment);

// Reads and validates a scene file, applying overrides after the file (same validation).
// Relative paths in the scene are made relative to the scene file's folder.
Scene loadScene(const std::filesystem::path& file, const std::vector<Override>& overrides = {});

// Same, from text in memory; `name` stands in for the file name in messages. With an empty
// baseDir a relative output.file stays relative. sourcePath is left empty.
Scene parseScene(const std::string& text, const std::string& name,
                 const std::vector<Override>& overrides = {},
                 const std::filesystem::path& baseDir = {});

// " (did you mean 'x'?)" for the candidate within two edits of `given` (the closest, the
// earliest on a tie), or "" when none is: the scene parser's suggestion for unknown keys, for
// other TOML readers (the figure files of tracer/figure.h).
std::string didYouMean(const std::string& given, const std::vector<std::string>& candidates);

// The fully resolved scene as TOML: every key, every default filled in; optional keys that
// are unset are left out. Parsing the result gives back an equal Scene (floats bit for bit).
// Throws SceneError for a seed above TOML's largest integer, 2^63 - 1.
std::string toToml(const Scene& scene);

}  // namespace gt::scene
