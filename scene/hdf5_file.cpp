#include "scene/hdf5_file.h"

#include <hdf5.h>

#include <algorithm>
#include <mutex>
#include <utility>

#include "scene/field_reader.h"

namespace gt::scene::h5 {
namespace {

// A neighbour list longer than this is cut short: it is a hint, not a directory listing.
constexpr std::size_t kMaxListed = 24;

std::recursive_mutex& hdf5Mutex() {
  static std::recursive_mutex m;
  return m;
}

// Holds the lock, with HDF5's automatic error printing off and the stack cleared, so that
// whatever is on it afterwards is this call's failure.
class Lock {
 public:
  Lock() : lock_(hdf5Mutex()) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    H5Eclear2(H5E_DEFAULT);
  }

 private:
  std::lock_guard<std::recursive_mutex> lock_;
};

// Closes an HDF5 identifier when it goes out of scope.
class Id {
 public:
  Id(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Id() {
    if (id_ >= 0) close_(id_);
  }
  Id(Id&& other) noexcept : id_(std::exchange(other.id_, -1)), close_(other.close_) {}
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  Id& operator=(Id&&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

herr_t collect(unsigned /*n*/, const H5E_error2_t* e, void* data) {
  auto* out = static_cast<std::vector<std::string>*>(data);
  if (e->desc != nullptr && *e->desc != '\0') out->emplace_back(e->desc);
  return 0;
}

// The failure on HDF5's stack in one line: the outermost message (what the call could not do)
// and the innermost (why), e.g. "unable to open file: truncated file: eof = 96, ...".
std::string summary() {
  std::vector<std::string> messages;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, &collect, &messages);
  H5Eclear2(H5E_DEFAULT);
  if (messages.empty()) return "HDF5 gave no reason";
  if (messages.size() == 1 || messages.front() == messages.back()) return messages.front();
  return messages.front() + ": " + messages.back();
}

std::vector<std::string> parts(const std::string& path) {
  std::vector<std::string> out;
  std::string part;
  for (const char c : path) {
    if (c == '/') {
      if (!part.empty()) out.push_back(std::move(part));
      part.clear();
    } else {
      part += c;
    }
  }
  if (!part.empty()) out.push_back(std::move(part));
  return out;
}

std::string join(const std::vector<std::string>& names, std::size_t total) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  if (total > names.size()) s += ", ... (" + std::to_string(total) + " in all)";
  return s;
}

// The members of group `group`: datasets by name, groups with a trailing '/'.
std::string members(hid_t file, const std::string& group) {
  const Id g(H5Gopen2(file, group.c_str(), H5P_DEFAULT), &H5Gclose);
  H5G_info_t info{};
  if (!g.ok() || H5Gget_info(g.get(), &info) < 0) return "nothing readable";
  if (info.nlinks == 0) return "nothing (it is empty)";
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks && names.size() < kMaxListed; ++i) {
    const ssize_t length =
        H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (length < 0) continue;
    std::string name(static_cast<std::size_t>(length) + 1, '\0');
    H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(),
                       H5P_DEFAULT);
    name.resize(static_cast<std::size_t>(length));
    const Id object(H5Oopen(g.get(), name.c_str(), H5P_DEFAULT), &H5Oclose);
    if (object.ok() && H5Iget_type(object.get()) == H5I_GROUP) name += '/';
    names.push_back(std::move(name));
  }
  H5Eclear2(H5E_DEFAULT);
  return join(names, static_cast<std::size_t>(info.nlinks));
}

// "no dataset /a/b/c; /a holds: x, y/" for a path that does not lead to an object.
std::string missing(hid_t file, const std::string& path, const std::string& what) {
  std::string deepest = "/";
  std::string prefix;
  for (const std::string& part : parts(path)) {
    const std::string next = prefix + "/" + part;
    if (H5Lexists(file, next.c_str(), H5P_DEFAULT) <= 0) break;
    const Id object(H5Oopen(file, next.c_str(), H5P_DEFAULT), &H5Oclose);
    if (!object.ok() || H5Iget_type(object.get()) != H5I_GROUP) break;
    prefix = next;
    deepest = next;
  }
  H5Eclear2(H5E_DEFAULT);
  return "no " + what + " " + path + "; " + deepest + " holds: " + members(file, deepest);
}

Id openDataset(hid_t file, const std::string& fileName, const std::string& path) {
  if (path.empty() || path.front() != '/')
    throw DataError(fileName + ": dataset path \"" + path + "\" must be absolute (start with '/')");
  // H5Lexists fails rather than answers when a group on the way is missing, so each prefix is
  // checked in turn; missing() then names the nearest group that exists.
  std::string prefix;
  for (const std::string& part : parts(path)) {
    prefix += "/" + part;
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) {
      H5Eclear2(H5E_DEFAULT);
      throw DataError(fileName + ": " + missing(file, path, "dataset"));
    }
  }
  const Id object(H5Oopen(file, path.c_str(), H5P_DEFAULT), &H5Oclose);
  if (object.ok() && H5Iget_type(object.get()) == H5I_GROUP)
    throw DataError(fileName + ": " + path +
                    " is a group, not a dataset; it holds: " + members(file, path));
  Id ds(H5Dopen2(file, path.c_str(), H5P_DEFAULT), &H5Dclose);
  if (!ds.ok()) throw DataError(fileName + ": cannot open dataset " + path + ": " + summary());
  const Id type(H5Dget_type(ds.get()), &H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_INTEGER && cls != H5T_FLOAT) {
    const char* kind = cls == H5T_COMPOUND   ? "a compound (struct) type"
                       : cls == H5T_STRING   ? "strings"
                       : cls == H5T_ENUM     ? "an enumeration"
                       : cls == H5T_ARRAY    ? "an array type"
                       : cls == H5T_OPAQUE   ? "opaque bytes"
                       : cls == H5T_BITFIELD ? "a bitfield"
                                             : "a non-numeric type";
    throw DataError(fileName + ": dataset " + path + " holds " + kind +
                    "; expected integers or floats (any size, either byte order)");
  }
  return ds;
}

std::vector<std::uint64_t> extents(hid_t space) {
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return {dims.begin(), dims.end()};
}

void readBlock(hid_t file, const std::string& fileName, const std::string& path,
               std::span<const std::uint64_t> start, std::span<const std::uint64_t> count,
               std::span<const std::uint64_t> stride, hid_t memType, void* out,
               std::size_t outStride) {
  const Lock lock;
  const Id ds = openDataset(file, fileName, path);
  const Id space(H5Dget_space(ds.get()), &H5Sclose);
  const std::vector<std::uint64_t> shape = extents(space.get());
  if (shape.size() != start.size() || shape.size() != count.size() ||
      (!stride.empty() && stride.size() != shape.size()))
    throw DataError(fileName + ": dataset " + path + " has shape " + shapeText(shape) +
                    "; a block of rank " + std::to_string(count.size()) + " was asked for");
  std::vector<hsize_t> s(start.begin(), start.end()), c(count.begin(), count.end());
  std::vector<hsize_t> st = stride.empty() ? std::vector<hsize_t>(shape.size(), 1)
                                           : std::vector<hsize_t>(stride.begin(), stride.end());
  hsize_t total = 1;
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (c[i] == 0 || st[i] == 0 || s[i] + (c[i] - 1) * st[i] >= shape[i])
      throw DataError(fileName + ": dataset " + path + " has shape " + shapeText(shape) +
                      "; the block asked for runs past axis " + std::to_string(i));
    total *= c[i];
  }
  if (!shape.empty() &&
      H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, s.data(), st.data(), c.data(), nullptr) < 0)
    throw DataError(fileName + ": dataset " + path + ": " + summary());
  // The memory side: `total` elements, outStride apart, so interleaved components land in
  // place without a copy.
  const hsize_t memSize = (total - 1) * outStride + 1;
  const Id mem(H5Screate_simple(1, &memSize, nullptr), &H5Sclose);
  const hsize_t memStart = 0, memStride = outStride, memCount = total;
  H5Sselect_hyperslab(mem.get(), H5S_SELECT_SET, &memStart, &memStride, &memCount, nullptr);
  if (H5Dread(ds.get(), memType, mem.get(), space.get(), H5P_DEFAULT, out) < 0)
    throw DataError(fileName + ": reading dataset " + path +
                    " failed (truncated or corrupt file?): " + summary());
}

}  // namespace

std::string shapeText(std::span<const std::uint64_t> shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

File::File(const std::filesystem::path& path) : name_(path.string()) {
  const Lock lock;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw DataError(name_ + ": no such file");
  if (H5Fis_hdf5(name_.c_str()) <= 0) {
    const std::string why = summary();
    throw DataError(name_ + ": not an HDF5 file (no HDF5 signature; " + why + ")");
  }
  id_ = H5Fopen(name_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id_ < 0)
    throw DataError(name_ + ": not a readable HDF5 file (truncated or corrupt: " + summary() + ")");
}

File::~File() {
  if (id_ < 0) return;
  const Lock lock;
  H5Fclose(id_);
}

bool File::isDataset(const std::string& path) const {
  const Lock lock;
  if (path.empty() || path.front() != '/') return false;
  std::string prefix;
  for (const std::string& part : parts(path)) {
    prefix += "/" + part;
    if (H5Lexists(id_, prefix.c_str(), H5P_DEFAULT) <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return false;
    }
  }
  const Id object(H5Oopen(id_, path.c_str(), H5P_DEFAULT), &H5Oclose);
  H5Eclear2(H5E_DEFAULT);
  return object.ok() && H5Iget_type(object.get()) == H5I_DATASET;
}

std::vector<std::uint64_t> File::shape(const std::string& dataset) const {
  const Lock lock;
  const Id ds = openDataset(id_, name_, dataset);
  const Id space(H5Dget_space(ds.get()), &H5Sclose);
  if (H5Sget_simple_extent_type(space.get()) != H5S_SIMPLE)
    throw DataError(name_ + ": dataset " + dataset + " is empty or a scalar; expected an array");
  return extents(space.get());
}

void File::readFloats(const std::string& dataset, std::span<const std::uint64_t> start,
                      std::span<const std::uint64_t> count, std::span<const std::uint64_t> stride,
                      float* out, std::size_t outStride) const {
  readBlock(id_, name_, dataset, start, count, stride, H5T_NATIVE_FLOAT, out, outStride);
}

void File::readIndices(const std::string& dataset, std::span<const std::uint64_t> start,
                       std::span<const std::uint64_t> count, std::span<const std::uint64_t> stride,
                       std::int64_t* out) const {
  readBlock(id_, name_, dataset, start, count, stride, H5T_NATIVE_INT64, out, 1);
}

std::vector<double> File::attribute(const std::string& object, const std::string& name) const {
  const Lock lock;
  bool found = object == "/";
  if (!found && !object.empty() && object.front() == '/') {
    found = true;
    std::string prefix;
    for (const std::string& part : parts(object)) {
      prefix += "/" + part;
      if (H5Lexists(id_, prefix.c_str(), H5P_DEFAULT) <= 0) {
        found = false;
        break;
      }
    }
    H5Eclear2(H5E_DEFAULT);
  }
  if (!found) throw DataError(name_ + ": " + missing(id_, object, "object"));
  const Id obj(H5Oopen(id_, object.c_str(), H5P_DEFAULT), &H5Oclose);
  if (!obj.ok()) throw DataError(name_ + ": cannot open " + object + ": " + summary());
  if (H5Aexists(obj.get(), name.c_str()) <= 0) {
    H5O_info_t info{};
    std::vector<std::string> names;
    std::size_t total = 0;
    if (H5Oget_info(obj.get(), &info) >= 0) {
      total = static_cast<std::size_t>(info.num_attrs);
      for (hsize_t i = 0; i < info.num_attrs && names.size() < kMaxListed; ++i) {
        const ssize_t length = H5Aget_name_by_idx(obj.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i,
                                                  nullptr, 0, H5P_DEFAULT);
        if (length < 0) continue;
        std::string n(static_cast<std::size_t>(length) + 1, '\0');
        H5Aget_name_by_idx(obj.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, n.data(), n.size(),
                           H5P_DEFAULT);
        n.resize(static_cast<std::size_t>(length));
        names.push_back(std::move(n));
      }
    }
    H5Eclear2(H5E_DEFAULT);
    throw DataError(name_ + ": " + object + " has no attribute \"" + name + "\"; its attributes: " +
                    (names.empty() ? std::string("none") : join(names, total)));
  }
  const Id attr(H5Aopen(obj.get(), name.c_str(), H5P_DEFAULT), &H5Aclose);
  const Id type(H5Aget_type(attr.get()), &H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_INTEGER && cls != H5T_FLOAT)
    throw DataError(name_ + ": attribute " + object + "@" + name + " is not numeric");
  const Id space(H5Aget_space(attr.get()), &H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  std::vector<double> values(static_cast<std::size_t>(std::max<hssize_t>(n, 0)));
  if (n <= 0 || H5Aread(attr.get(), H5T_NATIVE_DOUBLE, values.data()) < 0)
    throw DataError(name_ + ": cannot read attribute " + object + "@" + name + ": " + summary());
  return values;
}

}  // namespace gt::scene::h5
