// fuzz_raw: the raw reader's header and size logic. A raw file carries no header of its own, so
// the settings a scene would give come from the input's first 32 bytes, mapped into the ranges
// the scene parser accepts (dims ≥ 1, timesteps ≥ 1, any header_bytes), and the rest is the
// file. Sizes that disagree with the file, or that no memory could hold, must be refused with a
// DataError before anything is allocated (-rss_limit_mb makes an allocation a finding).
#include <cstring>

#include "fuzz/fuzz_support.h"
#include "scene/raw_reader.h"

namespace {

struct Prefix {
  std::uint32_t dims[3];
  std::uint32_t headerBytes;
  std::uint32_t timesteps;  // 0: unset (file size / one timestep)
  std::uint8_t components;  // odd: 3, even: 1
  std::uint8_t type;        // odd: float64
  std::uint8_t byteOrder;   // odd: big-endian
  std::uint8_t perComponentFiles;
  std::uint8_t reserved[8];
};
static_assert(sizeof(Prefix) == 32);

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gt;
  if (size < sizeof(Prefix)) return 0;
  Prefix p{};
  std::memcpy(&p, data, sizeof p);
  const gt::fuzz::MemoryFile file(data + sizeof p, size - sizeof p);

  scene::RawSettings s;
  for (int a = 0; a < 3; ++a)
    s.dims[a] = 1 + static_cast<int>(p.dims[a] % 0x7fffffffu);  // parser: [1, INT_MAX]
  s.headerBytes = p.headerBytes;
  if (p.timesteps != 0) s.timesteps = p.timesteps;
  s.components = (p.components & 1) != 0 ? 3 : 1;
  s.type = (p.type & 1) != 0 ? scene::SampleType::Float64 : scene::SampleType::Float32;
  s.byteOrder = (p.byteOrder & 1) != 0 ? scene::ByteOrder::Big : scene::ByteOrder::Little;
  scene::FileSeriesSettings one;
  one.pattern = file.path();
  // One file per component: the same bytes three times, as three files would hold them.
  const int files = s.components == 3 && (p.perComponentFiles & 1) != 0 ? 3 : 1;
  s.files.assign(static_cast<std::size_t>(files), one);
  gt::fuzz::readSome([&] { return scene::openRawReader(s); });
  return 0;
}
