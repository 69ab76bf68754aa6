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

#if defined(__SANITIZE_ADDRESS__)
// Sanitizer builds only: LeakSanitizer's exit-time check crashes ("Tracer caught signal 11")
// now and then in a process that has dlopen'd the commands module, after the command has
// finished and written its output (GCC 12's sanitizer runtime on Debian 12's glibc; seen in
// the fresh-root suite, never in the test programs that link the libraries directly). The
// glyphtrace process skips that check; AddressSanitizer and UBSan still run in it, and the
// test programs still check every library for leaks in process.
extern "C" const char* __asan_default_options() {
  return "detect_leaks=0";
}
#endif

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
