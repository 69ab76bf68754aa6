// fuzz_checkpoint: the checkpoint reader (--resume). The input is a `.gtcheckpoint` file, resumed
// for one fixed identity (the seeds, written by Checkpoint itself through
// fuzz/seed_checkpoint.cpp, carry it), then every tile it claims is unpacked. A file of another
// identity, a torn or corrupt record, or a record that claims more bytes than a tile can hold
// must be a CheckpointError or a dropped record, never a crash or an allocation of what the
// record claims.
#include "fuzz/fuzz_checkpoint_identity.h"
#include "fuzz/fuzz_support.h"
#include "tracer/checkpoint.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gt;
  const fuzz::MemoryFile file(data, size);
  try {
    const auto checkpoint = tracer::Checkpoint::resume(file.path(), fuzz::checkpointIdentity());
    for (std::size_t tile = 0; tile < checkpoint->tileCount(); ++tile) {
      try {
        (void)checkpoint->load(tile);
      } catch (const tracer::CheckpointError& e) {
        fuzz::refused(e);
      }
    }
  } catch (const tracer::CheckpointError& e) {
    fuzz::refused(e);
  }
  return 0;
}
