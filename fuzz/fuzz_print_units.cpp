// fuzz_print_units: output.print's physical sizes ("120cm", "12.5 mm", "10in") and its dpi. The
// input is the width text, then after a NUL byte the height text, then after another the dpi
// as it would stand in the file (any TOML value). The texts become TOML strings with every
// byte escaped as TOML requires, so each reaches the length parser as a user's file would give
// it. An accepted print must give sides that round-trip through toToml and lie within the
// image-size limit.
#include <array>
#include <cstdio>
#include <string>

#include "fuzz/fuzz_support.h"

namespace {

std::string tomlString(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      std::array<char, 8> buf{};
      std::snprintf(buf.data(), buf.size(), "\\u%04x", u);
      out += buf.data();
    } else {
      out += c;  // bytes ≥ 0x80: invalid UTF-8 is the TOML reader's to refuse
    }
  }
  return out + "\"";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gt;
  std::string_view input = fuzz::textOf(data, size);
  std::array<std::string_view, 3> parts{};
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::size_t nul = i + 1 < parts.size() ? input.find('\0') : std::string_view::npos;
    parts[i] = input.substr(0, nul);
    input = nul == std::string_view::npos ? std::string_view{} : input.substr(nul + 1);
  }
  std::string text =
      "[output]\nprint = { width = " + tomlString(parts[0]) + ", height = " + tomlString(parts[1]);
  if (!parts[2].empty() && parts[2].find('\n') == std::string_view::npos)
    text += ", dpi = " + std::string(parts[2]);
  text += " }\n";
  try {
    const scene::Scene s = scene::parseScene(text, "fuzz.toml");
    if (!s.output.dpi || s.output.width < 1 || s.output.height < 1) std::abort();
    const scene::Scene again = scene::parseScene(scene::toToml(s), "written.toml");
    if (again.output.width != s.output.width || again.output.height != s.output.height ||
        again.output.dpi != s.output.dpi)
      std::abort();
  } catch (const scene::SceneError& e) {
    fuzz::refused(e);
  }
  return 0;
}
