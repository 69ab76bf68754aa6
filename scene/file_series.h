// A file, or a numbered series of files named by a printf-style pattern ("vx_%04d.bin").
//
// | setting | default | meaning                                                     |
// |---------|---------|-------------------------------------------------------------|
// | pattern | —       | a path; at most one integer conversion (%d %i %u, with flags |
// |         |         | and width such as %05d); "%%" is a literal percent sign     |
// | first   | 0       | the number of timestep 0                                    |
// | stride  | 1       | numbers advance by this per timestep (non-zero)             |
// | count   | scan    | number of timesteps; by default every number from `first`   |
// |         |         | on, in steps of `stride`, up to the last file that exists   |
//
// A number missing inside the series is an error at construction, so a render never starts on
// a series with a hole in it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "scene/scene.h"

namespace gt::scene {

// A printf-style pattern split around its one integer conversion (none: a plain name).
struct SeriesPattern {
  // Throws DataError for a conversion that is not an integer one, or for two of them.
  static SeriesPattern parse(const std::string& pattern);
  std::string format(std::int64_t number) const;

  bool hasConversion = false;
  std::string prefix, conversion, suffix;  // "%%" already turned into "%"
};

class FileSeries {
 public:
  // Throws DataError (scene/field_reader.h) for a bad pattern or a missing file.
  explicit FileSeries(const FileSeriesSettings& settings);

  bool isSeries() const { return pattern_.hasConversion; }
  std::size_t count() const { return count_; }
  // The file of timestep k (k < count()).
  std::filesystem::path path(std::size_t timestep) const;
  // The pattern as written, for messages.
  std::string name() const { return settings_.pattern.string(); }

 private:
  FileSeriesSettings settings_;
  SeriesPattern pattern_;
  std::size_t count_ = 1;
};

}  // namespace gt::scene
