// Writes the seeds of the targets whose inputs glyphtrace itself writes, with glyphtrace's own
// code, so that they are the bytes a user's run leaves (fuzz/make_seed_corpus.py runs it):
//   fuzz_write_seeds checkpoint DIR            complete, partial (torn) and empty checkpoints
//   fuzz_write_seeds verify_metadata DIR IMAGE...   each image's header attributes, as
//                                                   fuzz_verify_metadata takes them
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fuzz/fuzz_checkpoint_identity.h"

namespace {

namespace fs = std::filesystem;

void writeCheckpoints(const fs::path& dir) {
  using gt::tracer::Checkpoint;
  const auto id = gt::fuzz::checkpointIdentity();
  const auto write = [&](const char* name, int tiles) {
    auto cp = Checkpoint::create(dir / name, id);
    int done = 0;
    for (int y0 = 0; y0 < id.height; y0 += id.tileSize) {
      for (int x0 = 0; x0 < id.width && done < tiles; x0 += id.tileSize, ++done) {
        const int w = std::min(id.tileSize, id.width - x0);
        const int h = std::min(id.tileSize, id.height - y0);
        // 8-bit RGB as a PNG stores it: a gradient, so that zlib has something to pack.
        std::vector<unsigned char> bytes(static_cast<std::size_t>(w) * h * 3);
        for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<unsigned char>(i * 7);
        cp->store({x0, y0, x0 + w, y0 + h}, bytes);
      }
    }
    cp->flush();
  };
  write("complete", 6);
  write("partial", 4);
  write("empty", 0);
  // Tear the last record of "partial", as a SIGKILL in the middle of a write would.
  fs::resize_file(dir / "partial", fs::file_size(dir / "partial") - 5);
}

bool writeMetadata(const fs::path& dir, const fs::path& image) {
  auto in = OIIO::ImageInput::open(image.string());
  if (!in) {
    std::fprintf(stderr, "%s: %s\n", image.c_str(), OIIO::geterror().c_str());
    return false;
  }
  std::string out;
  for (const OIIO::ParamValue& p : in->spec().extra_attribs) {
    const std::string name = p.name().string();
    if (p.type() != OIIO::TypeDesc::STRING) continue;
    out += name;
    out += '\0';
    out += std::string(in->spec().get_string_attribute(name));
    out += '\0';
  }
  std::ofstream(dir / image.filename(), std::ios::binary) << out;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() >= 2 && args[0] == "checkpoint") {
    fs::create_directories(args[1]);
    writeCheckpoints(args[1]);
    return 0;
  }
  if (args.size() >= 3 && args[0] == "verify_metadata") {
    fs::create_directories(args[1]);
    bool ok = true;
    for (std::size_t i = 2; i < args.size(); ++i) ok = writeMetadata(args[1], args[i]) && ok;
    return ok ? 0 : 1;
  }
  std::fprintf(stderr, "usage: fuzz_write_seeds checkpoint DIR | verify_metadata DIR IMAGE...\n");
  return 2;
}
