// Load rate and peak memory of one timestep of the 750 × 375 × 100 grid (float32 vectors,
// 337.5 MB) through the hdf5 reader, from a contiguous, a chunked and a gzip + shuffle dataset,
// against the npy reader on the same values in the same run (docs/performance.md, "Loading
// from HDF5").
//
// The files are written first by HDF5's C library (one z slab at a time, so this process stays
// small); each measurement then runs in a forked child, so its peak RSS is that read's alone
// (plus the few MB the parent held at the fork). The values read back are checked against the
// formula that wrote them: a wrong read is exit status 3, not a figure.
#include <hdf5.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "scene/field_reader.h"

namespace fs = std::filesystem;

namespace {

int nx = 750, ny = 375, nz = 100;
int reps = 3;

// A smooth field with some structure, so gzip has something to do but not everything.
float value(int x, int y, int z, int c) {
  const float u = 0.02f * static_cast<float>(x), v = 0.03f * static_cast<float>(y),
              w = 0.05f * static_cast<float>(z);
  return c == 0 ? std::sin(u + w) : c == 1 ? std::cos(v - u) : std::sin(v * w + 0.1f * u);
}

std::vector<float> slab(int z) {
  std::vector<float> s(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * 3);
  std::size_t i = 0;
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x)
      for (int c = 0; c < 3; ++c) s[i++] = value(x, y, z, c);
  return s;
}

void writeNpy(const fs::path& p) {
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::to_string(nz) +
                       ", " + std::to_string(ny) + ", " + std::to_string(nx) + ", 3), }";
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::ofstream out(p, std::ios::binary);
  out.write("\x93NUMPY\x01\x00", 8);
  const auto len = static_cast<std::uint16_t>(header.size());
  out.put(static_cast<char>(len & 0xff)).put(static_cast<char>(len >> 8));
  out << header;
  for (int z = 0; z < nz; ++z) {
    const std::vector<float> s = slab(z);
    out.write(reinterpret_cast<const char*>(s.data()),
              static_cast<std::streamsize>(s.size() * sizeof(float)));
  }
}

enum class Layout { Contiguous, Chunked, Gzip };

void writeHdf5(const fs::path& p, Layout layout) {
  const hid_t file = H5Fcreate(p.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t dims[4] = {static_cast<hsize_t>(nz), static_cast<hsize_t>(ny),
                           static_cast<hsize_t>(nx), 3};
  const hid_t space = H5Screate_simple(4, dims, nullptr);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  if (layout != Layout::Contiguous) {
    // h5py's auto-chunking picks about this size for such a dataset: 1 MB-ish chunks.
    const hsize_t chunk[4] = {1, std::min<hsize_t>(static_cast<hsize_t>(ny), 94),
                              std::min<hsize_t>(static_cast<hsize_t>(nx), 750), 3};
    H5Pset_chunk(dcpl, 4, chunk);
    if (layout == Layout::Gzip) {
      H5Pset_shuffle(dcpl);
      H5Pset_deflate(dcpl, 4);
    }
  }
  const hid_t ds = H5Dcreate2(file, "/v", H5T_IEEE_F32LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  for (int z = 0; z < nz; ++z) {
    const std::vector<float> s = slab(z);
    const hsize_t start[4] = {static_cast<hsize_t>(z), 0, 0, 0};
    const hsize_t count[4] = {1, static_cast<hsize_t>(ny), static_cast<hsize_t>(nx), 3};
    const hid_t fs = H5Dget_space(ds);
    H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, nullptr, count, nullptr);
    const hid_t ms = H5Screate_simple(4, count, nullptr);
    H5Dwrite(ds, H5T_NATIVE_FLOAT, ms, fs, H5P_DEFAULT, s.data());
    H5Sclose(ms);
    H5Sclose(fs);
  }
  H5Dclose(ds);
  H5Pclose(dcpl);
  H5Sclose(space);
  H5Fclose(file);
}

struct Result {
  double seconds = 0;
  long peakKiB = 0;
  bool ok = false;
};

// In a child: open the reader, read timestep 0, check a sample of the values.
Result measure(const gt::scene::DataSettings& data) {
  int fds[2];
  if (::pipe(fds) != 0) std::exit(2);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    Result r;
    const auto t0 = std::chrono::steady_clock::now();
    const auto reader = gt::scene::makeFieldReader(data);
    const gt::scene::FieldFrame f = reader->read(0);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.ok = f.values.size() == static_cast<std::size_t>(nx) * ny * nz * 3;
    for (std::size_t i = 0; r.ok && i < f.values.size(); i += 9973) {
      const std::size_t point = i / 3;
      const int x = static_cast<int>(point % static_cast<std::size_t>(nx));
      const int y =
          static_cast<int>(point / static_cast<std::size_t>(nx) % static_cast<std::size_t>(ny));
      const int z = static_cast<int>(point / (static_cast<std::size_t>(nx) * ny));
      r.ok = f.values[i] == value(x, y, z, static_cast<int>(i % 3));
    }
    rusage u{};
    ::getrusage(RUSAGE_SELF, &u);
    r.peakKiB = u.ru_maxrss;
    if (::write(fds[1], &r, sizeof r) != sizeof r) ::_exit(2);
    ::_exit(0);
  }
  ::close(fds[1]);
  Result r;
  if (::read(fds[0], &r, sizeof r) != sizeof r) r.ok = false;
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path dir;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      nx = 60, ny = 30, nz = 10;
    } else if (a == "--reps" && i + 1 < argc) {
      reps = std::atoi(argv[++i]);
    } else if (a == "--dir" && i + 1 < argc) {
      dir = argv[++i];
    } else {
      std::printf("usage: bench_hdf5 [--quick] [--reps N] [--dir D]\n");
      return a == "--help" ? 0 : 2;
    }
  }
  const bool temporary = dir.empty();
  if (temporary) {
    std::string tmpl = (fs::temp_directory_path() / "bench-hdf5-XXXXXX").string();
    dir = ::mkdtemp(tmpl.data());
  }
  std::printf("grid %d x %d x %d, float32 vectors (%.1f MB); %d reps\n", nx, ny, nz,
              static_cast<double>(nx) * ny * nz * 12 / 1e6, reps);
  struct Case {
    const char* name;
    gt::scene::DataSettings data;
  };
  std::vector<Case> cases;
  const auto npy = dir / "v.npy";
  writeNpy(npy);
  {
    gt::scene::DataSettings d;
    d.source = gt::scene::DataSourceKind::Npy;
    d.npy.file.pattern = npy;
    cases.push_back({"npy", d});
  }
  for (const auto& [name, layout] :
       {std::pair{"hdf5 contiguous", Layout::Contiguous},
        std::pair{"hdf5 chunked", Layout::Chunked}, std::pair{"hdf5 gzip+shuffle", Layout::Gzip}}) {
    const fs::path p = dir / (std::string(name).substr(5) + ".h5");
    writeHdf5(p, layout);
    gt::scene::DataSettings d;
    d.source = gt::scene::DataSourceKind::Hdf5;
    d.hdf5.file.pattern = p;
    d.hdf5.vectors = "/v";
    cases.push_back({name, d});
  }
  bool allOk = true;
  std::printf("%-18s %12s %10s %10s %12s\n", "reader", "file MB", "best s", "MB/s", "peak RSS MiB");
  for (const Case& c : cases) {
    const fs::path file = c.data.source == gt::scene::DataSourceKind::Npy
                              ? c.data.npy.file.pattern
                              : c.data.hdf5.file.pattern;
    Result best;
    best.seconds = 1e30;
    for (int r = 0; r < reps; ++r) {
      const Result m = measure(c.data);
      allOk = allOk && m.ok;
      if (m.seconds < best.seconds) best = m;
    }
    const double mb = static_cast<double>(nx) * ny * nz * 12 / 1e6;
    std::printf("%-18s %12.1f %10.3f %10.0f %12.1f%s\n", c.name,
                static_cast<double>(fs::file_size(file)) / 1e6, best.seconds, mb / best.seconds,
                static_cast<double>(best.peakKiB) / 1024.0, best.ok ? "" : "  WRONG VALUES");
  }
  if (temporary) fs::remove_all(dir);
  return allOk ? 0 : 3;
}
