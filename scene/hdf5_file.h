// The one place glyphtrace talks to HDF5's C library, for the hdf5 and xdmf readers
// (scene/hdf5_reader.h, scene/xdmf_reader.h).
//
// - HDF5 decodes: every read asks for native float (or int64, for XDMF connectivity), so any
//   integer or float dataset of either byte order, contiguous or chunked, gzip-, shuffle- or
//   otherwise filtered (whatever filters the library has), is read without code of ours.
// - Only the block asked for is read (a hyperslab), so one timestep of a (nt, ...) dataset costs
//   one timestep's memory.
// - HDF5's own error stack printing is silenced; a failure becomes one DataError line that
//   names the file and summarises the stack (its outermost and innermost messages).
// - Every call runs under one process-wide lock: Debian's serial libhdf5 is built thread-safe,
//   but its error-printing switch is per thread, and the lock makes that moot.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace gt::scene::h5 {

// "(2, 3)", "(5,)": a shape as numpy prints it.
std::string shapeText(std::span<const std::uint64_t> shape);

// An open HDF5 file, read-only.
class File {
 public:
  // Throws DataError "<path>: not a readable HDF5 file (<summary>)" for a missing, truncated or
  // corrupt file.
  explicit File(const std::filesystem::path& path);
  ~File();
  File(const File&) = delete;
  File& operator=(const File&) = delete;

  const std::string& name() const { return name_; }

  // Whether `path` names a dataset.
  bool isDataset(const std::string& path) const;
  // The dataset's extents, slowest axis first. Throws DataError naming the path and listing the
  // members of the nearest group that exists, or saying it is a group or not numeric.
  std::vector<std::uint64_t> shape(const std::string& dataset) const;

  // Reads the block of `dataset` from `start`, `count` elements along each axis (every
  // `stride`-th one; empty: 1), as float, into out[offset + i * outStride] for the block's
  // elements i in C order.
  void readFloats(const std::string& dataset, std::span<const std::uint64_t> start,
                  std::span<const std::uint64_t> count, std::span<const std::uint64_t> stride,
                  float* out, std::size_t outStride = 1) const;
  // The same, as int64 (node indices).
  void readIndices(const std::string& dataset, std::span<const std::uint64_t> start,
                   std::span<const std::uint64_t> count, std::span<const std::uint64_t> stride,
                   std::int64_t* out) const;

  // A numeric attribute of the object (group or dataset) at `object`, as doubles. Throws
  // DataError for a missing object or attribute (listing the attributes present).
  std::vector<double> attribute(const std::string& object, const std::string& name) const;

 private:
  std::string name_;
  std::int64_t id_ = -1;  // hid_t
};

}  // namespace gt::scene::h5
