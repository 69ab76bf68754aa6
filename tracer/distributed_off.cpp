// The MPI-free build's stand-ins (tracer/distributed.h): one process renders everything.
#include <cstdlib>
#include <stdexcept>

#include "tracer/distributed.h"

namespace gt::tracer {

bool mpiAvailable() {
  return false;
}

bool launchedByMpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}

MpiSession::MpiSession(int* /*argc*/, char*** /*argv*/) {
  throw std::runtime_error(
      "this glyphtrace was built without MPI; install libopenmpi-dev and rebuild (CMake "
      "option GLYPHTRACE_MPI) to render across ranks");
}
MpiSession::~MpiSession() = default;
void MpiSession::barrier() const {}
void MpiSession::abort(int code) const {
  std::exit(code);
}

std::unique_ptr<TileServer> makeMpiTileServer(const MpiSession& /*session*/) {
  throw std::logic_error("no MPI in this build");
}

void renderTilesForRankZero(const frame::PreparedFrame& /*frame*/, const RenderControl& /*control*/,
                            const std::filesystem::path& /*output*/,
                            const MpiSession& /*session*/) {
  throw std::logic_error("no MPI in this build");
}

}  // namespace gt::tracer
