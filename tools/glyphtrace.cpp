// glyphtrace: publication-quality ray-traced pictures of vector fields drawn as glyphs.
//
// This executable parses the command line and then loads the commands module that does the
// work, so that --help, --version and usage errors cost no dynamic loading of the rendering
// stack (tools/command_line.h says why).
#include <dlfcn.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>

#include "tools/command_line.h"

namespace {

namespace fs = std::filesystem;

fs::path commandsModulePath() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path bin = ec ? fs::path(".") : exe.parent_path();
  return (bin / GT_COMMANDS_MODULE_DIR / gt::tools::kCommandsModuleName).lexically_normal();
}

}  // namespace

int main(int argc, char** argv) {
  const gt::tools::ParsedCommandLine parsed = gt::tools::parseCommandLine(argc, argv);
  if (!parsed.command) return parsed.exitCode;

  const fs::path module = commandsModulePath();
  // RTLD_GLOBAL: OpenMPI loads its own components with dlopen, and they resolve libmpi's
  // symbols through the global scope.
  void* handle = dlopen(module.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (handle == nullptr) {
    std::fprintf(stderr, "glyphtrace: error: cannot load the commands module %s: %s\n",
                 module.c_str(), dlerror());
    return 1;
  }
  using RunCommand = int (*)(const gt::tools::Command*);
  auto* run = reinterpret_cast<RunCommand>(dlsym(handle, gt::tools::kRunCommandSymbol));
  if (run == nullptr) {
    std::fprintf(stderr, "glyphtrace: error: %s has no %s: %s\n", module.c_str(),
                 gt::tools::kRunCommandSymbol, dlerror());
    return 1;
  }
  // The module stays loaded until exit: its threads and static objects outlive this call.
  return run(&*parsed.command);
}
