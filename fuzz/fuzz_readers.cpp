// fuzz_<reader>: one data file of each format, opened and read through its reader, as a user's
// file would be. FUZZ_READER (set by fuzz/CMakeLists.txt) picks the reader this target builds.
#include "fuzz/fuzz_support.h"
#include "scene/hdf5_reader.h"
#include "scene/npy_reader.h"
#include "scene/table_reader.h"
#include "scene/vtk_reader.h"
#include "scene/vtk_xml_reader.h"
#include "scene/xdmf_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gt;
#if FUZZ_READER_HDF5
  const fuzz::TemporaryFile file(data, size);
#else
  const fuzz::MemoryFile file(data, size);
#endif
  fuzz::readSome([&] {
#if FUZZ_READER_NPY
    scene::NpySettings s;
    s.file.pattern = file.path();
    return scene::openNpyReader(s);
#elif FUZZ_READER_VTK
    scene::VtkSettings s;
    s.file.pattern = file.path();
    return scene::openVtkReader(s);
#elif FUZZ_READER_VTK_XML
    scene::VtkSettings s;
    s.file.pattern = file.path();
    return scene::openVtkXmlReader(s);
#elif FUZZ_READER_TABLE
    scene::TableSettings s;
    s.file.pattern = file.path();
    return scene::openTableReader(s);
#elif FUZZ_READER_HDF5
    scene::Hdf5Settings s;
    s.file.pattern = file.path();
    s.vectors = "/v";
    return scene::openHdf5Reader(s);
#elif FUZZ_READER_XDMF
    scene::XdmfSettings s;
    s.file.pattern = file.path();
    return scene::openXdmfReader(s);
#else
#error "FUZZ_READER_* names the reader"
#endif
  });
  return 0;
}
