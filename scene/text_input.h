// Shared by the text readers (scene/table_reader.cpp, scene/vtk_reader.cpp) and the image
// metadata parsers (tracer/image_output.cpp, tracer/verify.cpp): a whole file in one buffer,
// its lines, and lists of names for messages.
#pragma once

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "scene/field_reader.h"

namespace gt::scene::text {

struct FileBuffer {
  std::unique_ptr<char[]> bytes;
  std::size_t size = 0;
  std::string_view view() const { return {bytes.get(), size}; }
};

// The file's bytes, in one read; throws DataError naming the file.
inline FileBuffer readWholeFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw DataError(path.string() + ": cannot open: " + std::strerror(errno));
  const std::streamoff size = in.tellg();
  if (size < 0) throw DataError(path.string() + ": cannot read its size");
  FileBuffer buffer;
  buffer.size = static_cast<std::size_t>(size);
  // No zero-fill: the read overwrites every byte, and files can be gigabytes.
  buffer.bytes = std::make_unique_for_overwrite<char[]>(buffer.size);
  in.seekg(0);
  if (!in.read(buffer.bytes.get(), size))
    throw DataError(path.string() + ": read failed after " + std::to_string(in.gcount()) + " of " +
                    std::to_string(size) + " bytes");
  return buffer;
}

// The lines of `text`, without their '\n'; a text ending in '\n' ends in an empty line.
inline std::vector<std::string> splitLines(std::string_view text) {
  std::vector<std::string> lines;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    lines.emplace_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return lines;
}

// "a, b, c".
template <class Range>
std::string join(const Range& items) {
  std::string out;
  for (const auto& item : items) {
    if (!out.empty()) out += ", ";
    out += item;
  }
  return out;
}

}  // namespace gt::scene::text
