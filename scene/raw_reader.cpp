// raw binary grids (scene/raw_reader.h): everything about the files is checked when the reader
// is opened (each file's size against header_bytes, dims, type and timesteps; every series'
// numbering), so read(k) only has to find timestep k's bytes and convert them.
#include "scene/raw_reader.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "scene/binary_input.h"
#include "scene/file_series.h"

namespace gt::scene {
namespace {

using binary::checkedAdd;
using binary::checkedMul;
using binary::InputFile;
using binary::SampleFormat;

std::string dimsText(const glm::ivec3& d) {
  return std::to_string(d.x) + " x " + std::to_string(d.y) + " x " + std::to_string(d.z);
}

class RawReader final : public FieldReader {
 public:
  explicit RawReader(const RawSettings& settings);

  std::size_t timestepCount() const override { return count_; }
  FieldFrame read(std::size_t timestep) const override;

 private:
  // What one timestep of one file is, for messages.
  std::string stepText() const;
  // Checks one file and returns how many timesteps it holds.
  std::uint64_t timestepsIn(const std::filesystem::path& path) const;

  RawSettings settings_;
  SampleFormat format_;
  std::vector<FileSeries> series_;  // one, or one per component
  std::uint64_t points_ = 0;
  std::uint64_t stepBytes_ = 0;  // one timestep of one file
  std::uint64_t perFile_ = 0;    // timesteps in each file
  std::size_t count_ = 0;
};

RawReader::RawReader(const RawSettings& settings)
    : settings_(settings), format_(SampleFormat::of(settings.type, settings.byteOrder)) {
  if (settings.files.empty()) throw DataError("raw data: no file given");
  const std::string name = settings.files.front().pattern.string();
  if (settings.components != 1 && settings.components != 3)
    throw DataError(name + ": components = " + std::to_string(settings.components) +
                    "; allowed: 1 (a scalar volume) or 3 (vectors)");
  const auto components = static_cast<std::size_t>(settings.components);
  if (settings.files.size() != 1 && settings.files.size() != components)
    throw DataError(name + ": " + std::to_string(settings.files.size()) + " files for " +
                    std::to_string(components) +
                    " components; expected one file with the components interleaved, or one "
                    "file per component");
  const glm::ivec3 d = settings.dims;
  if (d.x < 1 || d.y < 1 || d.z < 1)
    throw DataError(name + ": dims " + dimsText(d) + "; each must be at least 1");
  if (settings.timesteps && *settings.timesteps < 1)
    throw DataError(name + ": timesteps = " + std::to_string(*settings.timesteps) +
                    "; expected at least 1");

  const auto points =
      binary::checkedProduct({static_cast<std::uint64_t>(d.x), static_cast<std::uint64_t>(d.y),
                              static_cast<std::uint64_t>(d.z)});
  if (!points)
    throw DataError(name + ": dims " + dimsText(d) + " overflow a 64-bit point count; check dims");
  binary::checkFrameFits(name + ": dims " + dimsText(d), *points, components);
  points_ = *points;
  const std::uint64_t valuesPerFile = settings.files.size() == 1 ? components : 1;
  stepBytes_ = points_ * valuesPerFile * format_.size();  // cannot overflow: points_ <= 2^31

  for (const FileSeriesSettings& file : settings.files) series_.emplace_back(file);
  for (const FileSeries& s : series_)
    if (s.count() != series_.front().count())
      throw DataError(s.name() + ": " + std::to_string(s.count()) + " files, but " +
                      series_.front().name() + " has " + std::to_string(series_.front().count()) +
                      "; every component needs the same timesteps");

  std::filesystem::path firstPath;
  for (const FileSeries& s : series_)
    for (std::size_t k = 0; k < s.count(); ++k) {
      const std::uint64_t n = timestepsIn(s.path(k));
      if (firstPath.empty()) {
        firstPath = s.path(k);
        perFile_ = n;
      } else if (n != perFile_) {
        throw DataError(s.path(k).string() + ": holds " + std::to_string(n) + " timesteps, but " +
                        firstPath.string() + " holds " + std::to_string(perFile_) +
                        "; every file must hold the same number (set timesteps to read only the "
                        "first ones)");
      }
    }
  const auto total = checkedMul(perFile_, series_.front().count());
  if (!total || *total > static_cast<std::uint64_t>(SIZE_MAX))
    throw DataError(name + ": too many timesteps");
  count_ = static_cast<std::size_t>(*total);
}

std::string RawReader::stepText() const {
  const bool interleaved = settings_.files.size() == 1 && settings_.components > 1;
  return std::to_string(stepBytes_) + " bytes (dims " + dimsText(settings_.dims) + ", " +
         (interleaved ? std::to_string(settings_.components) + " interleaved " : "one ") +
         format_.name() + (interleaved ? " components" : " component") + ")";
}

std::uint64_t RawReader::timestepsIn(const std::filesystem::path& path) const {
  const InputFile file(path);
  const std::uint64_t size = file.size();
  const std::uint64_t header = settings_.headerBytes;
  const std::string sizeText = std::to_string(size) + " bytes";
  if (size < header)
    throw DataError(file.name() + ": " + sizeText +
                    ", smaller than header_bytes = " + std::to_string(header));
  const std::uint64_t data = size - header;
  if (settings_.timesteps) {
    const auto wanted = static_cast<std::uint64_t>(*settings_.timesteps);
    const auto bytes = checkedMul(wanted, stepBytes_);
    const auto needed = bytes ? checkedAdd(*bytes, header) : std::nullopt;
    if (!needed || *needed > size)
      throw DataError(
          file.name() + ": " + sizeText + " holds " + std::to_string(data / stepBytes_) +
          " timesteps after the " + std::to_string(header) +
          "-byte header; timesteps = " + std::to_string(wanted) + " of " + stepText() + " needs " +
          (needed ? std::to_string(*needed) : std::string("more")) + " bytes");
    return wanted;
  }
  if (data == 0 || data % stepBytes_ != 0) {
    const std::uint64_t below = data / stepBytes_;
    std::string nearest;
    if (below > 0) nearest = std::to_string(header + below * stepBytes_) + " or ";
    nearest += std::to_string(header + (below + 1) * stepBytes_);
    throw DataError(file.name() + ": " + sizeText + "; expected header_bytes (" +
                    std::to_string(header) + ") plus a multiple of one timestep, " + stepText() +
                    ", e.g. " + nearest +
                    " bytes (check dims, type, header_bytes and the component layout)");
  }
  return data / stepBytes_;
}

FieldFrame RawReader::read(std::size_t timestep) const {
  if (timestep >= count_)
    throw DataError(series_.front().name() + ": timestep " + std::to_string(timestep) +
                    " requested; the data has timesteps 0 to " + std::to_string(count_ - 1));
  const std::size_t fileIndex = static_cast<std::size_t>(timestep / perFile_);
  const std::uint64_t offset = settings_.headerBytes + (timestep % perFile_) * stepBytes_;

  FieldFrame frame;
  frame.grid = GridGeometry{settings_.dims, settings_.origin, settings_.spacing};
  frame.components = settings_.components;
  const auto components = static_cast<std::size_t>(settings_.components);
  const auto points = static_cast<std::size_t>(points_);
  frame.values.resize(points * components);
  if (series_.size() == 1) {
    const InputFile file(series_.front().path(fileIndex));
    binary::readSamples(file, offset, points * components, format_, frame.values.data(), 1);
  } else {
    for (std::size_t c = 0; c < components; ++c) {
      const InputFile file(series_[c].path(fileIndex));
      binary::readSamples(file, offset, points, format_, frame.values.data() + c, components);
    }
  }
  return frame;
}

}  // namespace

std::unique_ptr<FieldReader> openRawReader(const RawSettings& settings) {
  return std::make_unique<RawReader>(settings);
}

}  // namespace gt::scene
