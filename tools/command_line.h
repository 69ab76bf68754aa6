// The glyphtrace command line, split from the commands that run it.
//
// Debian's OpenImageIO alone pulls in some 270 shared libraries, and resolving them cost
// `glyphtrace --version` 0.37 s of CPU (docs/performance.md, "Start-up"). So the executable is
// small: it parses the command line (help, versions and usage errors never load the rendering
// stack) and then loads the commands module, which links everything else, and runs the parsed
// command there (tools/glyphtrace.cpp, tools/commands_module.cpp).
#pragma once

#include <optional>
#include <variant>

#include "tools/compare_command.h"
#include "tools/figure_command.h"
#include "tools/gallery_command.h"
#include "tools/preview_command.h"
#include "tools/render_command.h"
#include "tools/verify_command.h"

namespace gt::tools {

// One subcommand with its parsed options.
using Command = std::variant<RenderOptions, GalleryOptions, PreviewOptions, CompareOptions,
                             VerifyOptions, FigureOptions>;

struct ParsedCommandLine {
  std::optional<Command> command;  // empty: nothing to run, exit with `exitCode`
  int exitCode = 0;                // 0 after --help/--version, 2 for bad usage
};

// Parses argv; prints help, the version or the usage error itself (CLI11).
ParsedCommandLine parseCommandLine(int argc, char** argv);

// The commands module's one entry point, looked up by name with dlsym. Runs the command and
// returns the process's exit status (each command's header lists its codes).
extern "C" int glyphtrace_run_command(const Command* command);
inline constexpr const char* kRunCommandSymbol = "glyphtrace_run_command";

// The module's file name. <prefix>/bin/glyphtrace loads <prefix>/<libdir>/glyphtrace/ this,
// at the same relative path in the build tree (tools/CMakeLists.txt).
inline constexpr const char* kCommandsModuleName = "glyphtrace-commands.so";

}  // namespace gt::tools
