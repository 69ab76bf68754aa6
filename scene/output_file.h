// Writing an output file (an image's temporary, an SVG legend, metrics, a saved scene) so that
// nothing is lost: the target is checked before any work, written to a temporary beside it and
// renamed into place, so a failed or interrupted write never leaves a half-written file.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace gt::scene {

// An output path that cannot be written, or a write that failed; the message names the path.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws OutputError unless `path` could be written: its folder exists and is writable, and it
// is not a folder or a read-only file.
void checkFileWritable(const std::filesystem::path& path);

// The temporary a file is written to before it is renamed to `path`: ".STEM.tmp-PID.EXT" in
// the same folder.
std::filesystem::path temporaryPathFor(const std::filesystem::path& path);

// Writes `text` to `path` atomically (a temporary, then a rename); throws OutputError.
void writeTextFile(const std::filesystem::path& path, const std::string& text);

}  // namespace gt::scene
