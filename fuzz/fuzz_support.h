// What the fuzz targets share: the bytes of one input as a file (an anonymous memory file, so
// the readers open a path as they do for users, without touching the disk), and the rule that
// a rejected input is a SceneError or DataError. Anything else that escapes, a crash, a leak,
// a hang past -timeout or an allocation past -rss_limit_mb, is a finding (docs/reliability.md).
#pragma once

#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "scene/field_reader.h"
#include "scene/scene_parser.h"

namespace gt::fuzz {

class MemoryFile {
 public:
  MemoryFile(const std::uint8_t* data, std::size_t size) : fd_(memfd_create("fuzz", 0)) {
    if (fd_ < 0) std::abort();
    std::size_t done = 0;
    while (done < size) {
      const ssize_t n = ::write(fd_, data + done, size - done);
      if (n <= 0) std::abort();
      done += static_cast<std::size_t>(n);
    }
  }
  ~MemoryFile() { ::close(fd_); }
  MemoryFile(const MemoryFile&) = delete;
  MemoryFile& operator=(const MemoryFile&) = delete;

  std::filesystem::path path() const { return "/proc/self/fd/" + std::to_string(fd_); }

 private:
  int fd_;
};

// The same in a real file, for libraries that want a path of their own (HDF5 resolves the real
// path of what it opens, which a /proc/self/fd link has not): tmpfs when there is one.
class TemporaryFile {
 public:
  TemporaryFile(const std::uint8_t* data, std::size_t size) {
    const std::filesystem::path dir = std::filesystem::exists("/dev/shm")
                                          ? std::filesystem::path("/dev/shm")
                                          : std::filesystem::temp_directory_path();
    std::string pattern = (dir / "glyphtrace-fuzz-XXXXXX").string();
    const int fd = mkstemp(pattern.data());
    if (fd < 0) std::abort();
    path_ = pattern;
    std::size_t done = 0;
    while (done < size) {
      const ssize_t n = ::write(fd, data + done, size - done);
      if (n <= 0) std::abort();
      done += static_cast<std::size_t>(n);
    }
    ::close(fd);
  }
  ~TemporaryFile() { std::filesystem::remove(path_); }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// A refusal, with its message: GT_FUZZ_VERBOSE=1 shows them (is a seed accepted at all?).
inline void refused(const std::exception& e) {
  if (std::getenv("GT_FUZZ_VERBOSE") != nullptr) std::fprintf(stderr, "refused: %s\n", e.what());
}

// Opens a reader and reads its first few timesteps; a refusal must be a DataError or
// SceneError, anything else escapes to libFuzzer as a finding.
template <class Open>
void readSome(Open&& open) {
  try {
    const std::unique_ptr<scene::FieldReader> reader = open();
    const std::size_t count = reader->timestepCount();
    for (std::size_t k = 0; k < count && k < 3; ++k) reader->read(k);
  } catch (const scene::DataError& e) {
    refused(e);
  } catch (const scene::SceneError& e) {
    refused(e);
  }
}

inline std::string_view textOf(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace gt::fuzz
