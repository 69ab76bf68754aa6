#include "scene/output_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

namespace gt::scene {
namespace fs = std::filesystem;

void checkFileWritable(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    throw OutputError(path.string() + ": cannot write: it is a folder");
  }
  const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  if (!fs::is_directory(dir, ec)) {
    throw OutputError(path.string() + ": cannot write: folder '" + dir.string() +
                      "' is not an existing folder");
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw OutputError(path.string() + ": cannot write to folder '" + dir.string() +
                      "': " + std::strerror(errno));
  }
  if (fs::exists(path, ec) && ::access(path.c_str(), W_OK) != 0) {
    throw OutputError(path.string() + ": cannot overwrite: " + std::strerror(errno));
  }
}

fs::path temporaryPathFor(const fs::path& path) {
  // Same folder (so the rename is atomic on one file system) and the same extension (OIIO
  // picks the writer by extension); the pid keeps concurrent renders apart.
  // Built by appending: GCC 12 warns (-Wrestrict, a known false positive) on the "." + ... chain.
  std::string name = ".";
  name += path.stem().string();
  name += ".tmp-";
  name += std::to_string(::getpid());
  name += path.extension().string();
  return path.parent_path() / name;
}

void writeTextFile(const std::filesystem::path& path, const std::string& text) {
  checkFileWritable(path);
  const fs::path tmp = temporaryPathFor(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw OutputError(path.string() + ": cannot write the file");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw OutputError(path.string() +
                      ": cannot move the finished file into place: " + ec.message());
  }
}

}  // namespace gt::scene
