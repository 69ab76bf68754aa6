// fuzz_scene_parser: a scene file and --set overrides. The input is the TOML text, then, after a
// NUL byte, one KEY=VALUE override per line. An accepted scene must survive toToml: the text it
// writes parses to the same scene (a finding otherwise).
#include <cstdlib>
#include <string>
#include <vector>

#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gt;
  const std::string_view input = fuzz::textOf(data, size);
  const std::size_t nul = input.find('\0');
  const std::string text(input.substr(0, nul));
  std::vector<scene::Override> overrides;
  try {
    if (nul != std::string_view::npos) {
      std::string_view rest = input.substr(nul + 1);
      while (!rest.empty()) {
        const std::size_t eol = rest.find('\n');
        const std::string line(rest.substr(0, eol));
        if (!line.empty()) overrides.push_back(scene::parseOverride(line));
        if (eol == std::string_view::npos) break;
        rest.remove_prefix(eol + 1);
      }
    }
    const scene::Scene parsed = scene::parseScene(text, "fuzz.toml", overrides);
    scene::Scene again = scene::parseScene(scene::toToml(parsed), "written.toml");
    again.sourceText = parsed.sourceText;
    if (!(again == parsed)) std::abort();  // toToml lost or changed a value
  } catch (const scene::SceneError& e) {
    fuzz::refused(e);
  }
  return 0;
}
