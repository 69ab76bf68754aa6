#!/usr/bin/python3
"""Write materials/colormap_tables.cpp from the colormaps shipped with matplotlib.

Run with Debian's system interpreter (python3-matplotlib lives there, not in a pyenv):

    /usr/bin/python3 materials/colormaps/generate.py           # rewrite the table file
    /usr/bin/python3 materials/colormaps/generate.py --check   # exit 1 if it is stale

The C++ side treats these tables as data: it decodes them from sRGB once and interpolates in
linear light, so the values here are exactly what matplotlib publishes, not a re-derivation.
See README.md in this folder for provenance and licences.
"""

import argparse
import pathlib
import sys

import matplotlib
import numpy as np

# Order is the order Colormap::names() reports; keep it in step with the table in colormap.h.
NAMES = ["viridis", "magma", "inferno", "plasma", "cividis", "coolwarm"]
SIZE = 256

HERE = pathlib.Path(__file__).resolve().parent
DEFAULT_OUTPUT = HERE.parent / "colormap_tables.cpp"


def table(name):
    cmap = matplotlib.colormaps[name]
    if cmap.N != SIZE:
        raise SystemExit(f"{name}: matplotlib has {cmap.N} entries, expected {SIZE}")
    # Integer indices read matplotlib's lookup table directly; float inputs would go through
    # its floor(x * N) binning and could repeat or skip an entry.
    lut = np.asarray(cmap(np.arange(SIZE)))[:, :3]
    listed = getattr(cmap, "colors", None)
    if listed is not None:
        # The listed maps (viridis & co.) are published as 256 sRGB triples; insist we emit
        # those very numbers rather than anything matplotlib might have resampled.
        listed = np.asarray(listed, dtype=float)[:, :3]
        if not np.array_equal(listed, lut):
            raise SystemExit(f"{name}: lookup table differs from the published list")
        lut = listed
    if not (np.all(np.isfinite(lut)) and lut.min() >= 0.0 and lut.max() <= 1.0):
        raise SystemExit(f"{name}: values outside [0, 1]")
    return lut


def fmt(v):
    # At least 6 significant digits (trailing zeros kept, so every entry reads at the same
    # precision), and no more than the float64 value needs, up to the 9 that round-trip a
    # float exactly: the listed maps come out as matplotlib's sources print them.
    for digits in range(6, 10):
        s = f"{v:#.{digits}g}"
        if float(s) == v:
            break
    if "e" in s:
        raise SystemExit(f"{v!r}: would print in exponent form")
    return s + "f"


def render():
    out = []
    out.append("// GENERATED FILE - do not edit by hand.")
    out.append("//")
    out.append("// Written by materials/colormaps/generate.py:")
    out.append("//   /usr/bin/python3 materials/colormaps/generate.py")
    out.append(f"// from matplotlib {matplotlib.__version__} (numpy {np.__version__}), Debian's "
               "python3-matplotlib.")
    out.append("// Entries are sRGB-encoded, as published; see materials/colormaps/README.md for "
               "provenance")
    out.append("// and licences.")
    out.append("")
    out.append('#include "materials/colormap.h"')
    out.append("")
    out.append("#include <array>")
    out.append("#include <span>")
    out.append("#include <string>")
    out.append("#include <vector>")
    out.append("")
    out.append("namespace gt::materials::detail {")
    out.append("namespace {")
    out.append("")
    out.append("using Entry = std::array<float, 3>;")
    out.append("")
    out.append("// clang-format off")
    for name in NAMES:
        lut = table(name)
        out.append(f"constexpr Entry k_{name}[{SIZE}] = {{")
        for r, g, b in lut:
            out.append(f"    {{{fmt(r)}, {fmt(g)}, {fmt(b)}}},")
        out.append("};")
        out.append("")
    out.append("// clang-format on")
    out.append("")
    out.append("Colormap make(std::string name, std::span<const Entry> entries) {")
    out.append("  std::vector<glm::vec3> srgb;")
    out.append("  srgb.reserve(entries.size());")
    out.append("  for (const Entry& e : entries) srgb.emplace_back(e[0], e[1], e[2]);")
    out.append("  return Colormap(std::move(name), std::move(srgb));")
    out.append("}")
    out.append("")
    out.append("}  // namespace")
    out.append("")
    out.append("std::vector<Colormap> builtinColormaps() {")
    out.append("  std::vector<Colormap> maps;")
    out.append(f"  maps.reserve({len(NAMES)});")
    for name in NAMES:
        out.append(f'  maps.push_back(make("{name}", k_{name}));')
    out.append("  return maps;")
    out.append("}")
    out.append("")
    out.append("}  // namespace gt::materials::detail")
    return "\n".join(out) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", type=pathlib.Path, default=DEFAULT_OUTPUT)
    parser.add_argument("--check", action="store_true",
                        help="do not write; exit 1 if --output differs from what would be written")
    args = parser.parse_args()
    text = render()
    if args.check:
        current = args.output.read_text() if args.output.exists() else ""
        if current != text:
            print(f"{args.output} is stale; rerun {sys.argv[0]}", file=sys.stderr)
            return 1
        return 0
    args.output.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
