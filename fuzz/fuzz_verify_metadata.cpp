// fuzz_verify_metadata: what `glyphtrace verify` reads from an image's header before it trusts
// anything: the provenance (tracer::readMetadata: glyphtrace:* attributes, or TIFF's
// ImageDescription block), the data files' hashes (tracer::parseDataFiles) and the resolved
// scene (the scene parser). The image decoders themselves are OpenImageIO's, fuzzed upstream.
// The input is the header's string attributes, "name\0value\0" pairs, as
// fuzz_write_seeds reads them from images that glyphtrace rendered. A malformed block must be an
// OutputError, a bad data_files line or scene a std::runtime_error with a message.
#include <OpenImageIO/imageio.h>

#include "fuzz/fuzz_support.h"
#include "tracer/image_output.h"
#include "tracer/verify.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gt;
  std::string_view rest = fuzz::textOf(data, size);
  OIIO::ImageSpec spec(16, 16, 3, OIIO::TypeDesc::UINT8);
  while (!rest.empty()) {
    const std::size_t nameEnd = rest.find('\0');
    const std::string name(rest.substr(0, nameEnd));
    if (nameEnd == std::string_view::npos) break;
    rest.remove_prefix(nameEnd + 1);
    const std::size_t valueEnd = rest.find('\0');
    if (!name.empty()) spec.attribute(name, std::string(rest.substr(0, valueEnd)));
    if (valueEnd == std::string_view::npos) break;
    rest.remove_prefix(valueEnd + 1);
  }
  try {
    const std::optional<tracer::ImageMetadata> m = tracer::readMetadata(spec);
    if (!m) return 0;
    (void)tracer::parseDataFiles(m->extraValue(tracer::kDataFilesKey), "fuzz.tif");
    (void)scene::parseScene(m->resolvedScene, "fuzz.tif (glyphtrace:scene)");
  } catch (const std::runtime_error& e) {
    fuzz::refused(e);  // OutputError, SceneError and parseDataFiles' errors
  }
  return 0;
}
