// The commands module (tools/command_line.h): every subcommand's implementation and, through
// them, the whole rendering stack. The small `glyphtrace` executable loads it only once the
// command line has parsed into something to run.
#include <cstdio>
#include <exception>
#include <type_traits>

#include "tools/command_line.h"

extern "C" __attribute__((visibility("default"))) int glyphtrace_run_command(
    const gt::tools::Command* command) {
  using namespace gt::tools;
  try {
    return std::visit(
        [](const auto& options) {
          using Options = std::decay_t<decltype(options)>;
          if constexpr (std::is_same_v<Options, RenderOptions>) return runRender(options);
          if constexpr (std::is_same_v<Options, GalleryOptions>) return runGallery(options);
          if constexpr (std::is_same_v<Options, PreviewOptions>) return runPreview(options);
          if constexpr (std::is_same_v<Options, CompareOptions>) return runCompare(options);
          if constexpr (std::is_same_v<Options, VerifyOptions>) return runVerify(options);
          if constexpr (std::is_same_v<Options, FigureOptions>) return runFigure(options);
        },
        *command);
  } catch (const std::exception& e) {
    // Each command reports its own errors; this catches what escapes, so that no exception
    // crosses the module boundary back into the executable.
    std::fprintf(stderr, "glyphtrace: error: %s\n", e.what());
    return 1;
  }
}
