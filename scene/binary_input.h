// Shared plumbing of the binary readers (scene/raw_reader.h, scene/npy_reader.h): overflow-safe
// size arithmetic, a file read with pread, and the sample loop that turns float32 / float64 of
// either byte order into floats a chunk at a time.
//
// Header-only and internal to gt_scene: the readers are the only users, and keeping it out of
// scene/CMakeLists.txt leaves the library's source list to its owner.
//
// Why chunks: a reader must never hold more than the one timestep it delivers. Samples that can
// go straight into the output (float32 in the machine's byte order, contiguous, contiguous in
// the destination) are read into it in one pread; everything else (float64, swapped bytes,
// per-component files, strided Fortran-order timesteps) passes through one bounded buffer.
#pragma once

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "scene/field_reader.h"
#include "scene/scene.h"

namespace gt::scene::binary {

// One timestep may hold at most this many points, the same bound the quake source puts on its
// dims: beyond it a frame (and the glyph set built from it) is tens of GiB.
inline constexpr std::uint64_t kMaxPointsPerTimestep = std::uint64_t{1} << 31;

// Bounded staging buffer for converted samples: large enough that syscalls are a rounding error,
// small enough to be irrelevant next to a frame.
inline constexpr std::size_t kChunkBytes = std::size_t{1} << 20;

inline std::optional<std::uint64_t> checkedMul(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r = 0;
  if (__builtin_mul_overflow(a, b, &r)) return std::nullopt;
  return r;
}
inline std::optional<std::uint64_t> checkedAdd(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r = 0;
  if (__builtin_add_overflow(a, b, &r)) return std::nullopt;
  return r;
}

// The product of `factors`, or nothing when it overflows 64 bits.
template <class Range>
std::optional<std::uint64_t> checkedProduct(const Range& factors) {
  std::uint64_t r = 1;
  for (const std::uint64_t f : factors) {
    const auto next = checkedMul(r, f);
    if (!next) return std::nullopt;
    r = *next;
  }
  return r;
}
inline std::optional<std::uint64_t> checkedProduct(std::initializer_list<std::uint64_t> factors) {
  return checkedProduct<std::initializer_list<std::uint64_t>>(factors);
}

inline ByteOrder nativeByteOrder() {
  static_assert(
      std::endian::native == std::endian::little || std::endian::native == std::endian::big,
      "mixed-endian machines are not supported");
  return std::endian::native == std::endian::little ? ByteOrder::Little : ByteOrder::Big;
}

// How the samples of a file are stored.
struct SampleFormat {
  SampleType type = SampleType::Float32;
  bool swap = false;  // stored in the other byte order than this machine's

  static SampleFormat of(SampleType type, ByteOrder order) {
    return {type, order != nativeByteOrder()};
  }
  std::size_t size() const { return type == SampleType::Float32 ? sizeof(float) : sizeof(double); }
  std::string name() const { return type == SampleType::Float32 ? "float32" : "float64"; }
  bool direct() const { return type == SampleType::Float32 && !swap; }
};

// Throws if a frame of `points` points with `floatsPerPoint` floats each cannot be held: past
// kMaxPointsPerTimestep, or larger than this machine's memory (a clear message instead of a
// std::bad_alloc or the OOM killer halfway through a render).
inline void checkFrameFits(const std::string& name, std::uint64_t points,
                           std::uint64_t floatsPerPoint) {
  if (points > kMaxPointsPerTimestep)
    throw DataError(name + ": " + std::to_string(points) + " points in one timestep; at most " +
                    std::to_string(kMaxPointsPerTimestep) + " are supported");
  const std::uint64_t bytes = points * floatsPerPoint * sizeof(float);
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long pageSize = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || pageSize <= 0) return;  // unknown: let the allocation decide
  const auto memory =
      checkedMul(static_cast<std::uint64_t>(pages), static_cast<std::uint64_t>(pageSize));
  if (memory && bytes > *memory)
    throw DataError(name + ": one timestep of " + std::to_string(points) + " points needs " +
                    std::to_string(bytes) + " bytes, more than this machine's " +
                    std::to_string(*memory) + " bytes of memory");
}

// A file opened for reading at offsets. Every message starts with the file's name.
class InputFile {
 public:
  explicit InputFile(const std::filesystem::path& path) : name_(path.string()) {
    fd_ = ::open(name_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw DataError(name_ + ": cannot open: " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd_, &st) != 0) {
      const int err = errno;
      ::close(fd_);
      throw DataError(name_ + ": cannot read its size: " + std::strerror(err));
    }
    if (!S_ISREG(st.st_mode)) {
      ::close(fd_);
      throw DataError(name_ + ": not a regular file");
    }
    size_ = static_cast<std::uint64_t>(st.st_size);
  }
  ~InputFile() { ::close(fd_); }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  const std::string& name() const { return name_; }
  // The size when the file was opened.
  std::uint64_t size() const { return size_; }

  // Reads up to `bytes` bytes at `offset`; fewer only at the end of the file.
  std::size_t readSome(void* dst, std::size_t bytes, std::uint64_t offset) const {
    auto* out = static_cast<unsigned char*>(dst);
    std::size_t done = 0;
    while (done < bytes) {
      const ssize_t n = ::pread(fd_, out + done, bytes - done, static_cast<off_t>(offset + done));
      if (n < 0 && errno == EINTR) continue;
      if (n < 0)
        throw DataError(name_ + ": read failed at byte " + std::to_string(offset + done) + ": " +
                        std::strerror(errno));
      if (n == 0) break;
      done += static_cast<std::size_t>(n);
    }
    return done;
  }

  // Reads exactly `bytes` bytes at `offset`. A short read means the file shrank after it was
  // checked (a simulation still writing it, a copy cut short).
  void readExact(void* dst, std::size_t bytes, std::uint64_t offset) const {
    const std::size_t got = readSome(dst, bytes, offset);
    if (got == bytes) return;
    struct stat st {};
    const std::string now =
        ::fstat(fd_, &st) == 0 ? std::to_string(static_cast<std::uint64_t>(st.st_size)) : "?";
    throw DataError(name_ + ": truncated: needs bytes " + std::to_string(offset) + " to " +
                    std::to_string(offset + bytes) + ", but the file now has " + now +
                    " bytes (it had " + std::to_string(size_) + " when it was checked)");
  }

 private:
  std::string name_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

inline float decodeSample(const unsigned char* p, SampleFormat format) {
  if (format.type == SampleType::Float32) {
    std::uint32_t bits;
    std::memcpy(&bits, p, sizeof bits);
    if (format.swap) bits = __builtin_bswap32(bits);
    return std::bit_cast<float>(bits);
  }
  std::uint64_t bits;
  std::memcpy(&bits, p, sizeof bits);
  if (format.swap) bits = __builtin_bswap64(bits);
  return static_cast<float>(std::bit_cast<double>(bits));
}

// Calls sink(float) for `count` samples in file order: the first at byte `offset`, each next one
// `strideBytes` further on (strideBytes == format.size() for contiguous samples).
template <class Sink>
void forEachSample(const InputFile& file, std::uint64_t offset, std::uint64_t count,
                   std::uint64_t strideBytes, SampleFormat format, Sink&& sink) {
  if (count == 0) return;
  const std::size_t item = format.size();
  // A window holds whole strides, so no sample is split between two reads.
  const std::uint64_t perWindow = std::max<std::uint64_t>(1, kChunkBytes / strideBytes);
  std::vector<unsigned char> window(
      static_cast<std::size_t>((std::min(perWindow, count) - 1) * strideBytes + item));
  for (std::uint64_t done = 0; done < count;) {
    const std::uint64_t n = std::min(perWindow, count - done);
    const auto bytes = static_cast<std::size_t>((n - 1) * strideBytes + item);
    file.readExact(window.data(), bytes, offset + done * strideBytes);
    for (std::uint64_t i = 0; i < n; ++i)
      sink(decodeSample(window.data() + static_cast<std::size_t>(i * strideBytes), format));
    done += n;
  }
}

// Reads `count` contiguous samples at `offset` into dst[0], dst[dstStride], ...
inline void readSamples(const InputFile& file, std::uint64_t offset, std::size_t count,
                        SampleFormat format, float* dst, std::size_t dstStride) {
  if (count == 0) return;
  if (format.direct() && dstStride == 1) {
    file.readExact(dst, count * sizeof(float), offset);
    return;
  }
  std::size_t at = 0;
  forEachSample(file, offset, count, format.size(), format, [&](float v) {
    dst[at] = v;
    at += dstStride;
  });
}

}  // namespace gt::scene::binary
