#!/usr/bin/env bash
# Installs glyphtrace's build and test dependencies from Debian 12's own packages, but only
# those that are missing, so it is cheap (and needs no network) on a machine that has them.
# It starts from a minimal Debian 12 (debootstrap --variant=minbase) and installs with
# --no-install-recommends, so every package that the README's commands need is named here:
# scripts/fresh-root-check.sh (CI) proves it, and a test that needs a tool from this list fails
# rather than skips when the tool is missing.
#
#   scripts/install-deps.sh [--fuzz]
#
# --fuzz  also the libFuzzer build's compiler (scripts/fuzz.sh runs it so; CI's fuzz step)
set -euo pipefail

packages=(
  g++ cmake make pkg-config
  libembree-dev libopenimageio-dev libopenexr-dev libtbb-dev libglm-dev
  openimageio-tools  # libopenimageio-dev's CMake config names its binaries (/usr/bin/iconvert, ...)
  libtomlplusplus-dev libcli11-dev libgtest-dev libssl-dev
  libcgal-dev        # isosurface mesh processing (geometry/isosurface.cpp)
  fonts-dejavu-core  # colorbar text (annotate/text.cpp)
  libcairo2-dev libpango1.0-dev  # the colour legend's drawing and text layout (annotate/)
  poppler-utils                  # pdfinfo, pdftotext, pdfimages: the PDF figures and the compare report read back (tests/test_annotate.cpp, test_compare.cpp)
  nlohmann-json3-dev             # `glyphtrace compare`'s metrics file (preview/occlusion_compare.cpp)
  tachyon            # the peer renderer that bench/ compares against
  libepoxy-dev libegl-dev libegl-mesa0 libgl1-mesa-dri  # the GL preview, headless on llvmpipe
  libglfw3-dev libimgui-dev                             # the preview's window and panels
  xvfb xauth xdotool                                    # its window test (tests/test_preview_window)
  zlib1g-dev                                            # the render checkpoint (tracer/checkpoint.cpp)
  openmpi-bin libopenmpi-dev                            # distributed rendering (tracer/distributed.cpp)
  imagemagick                                           # `identify` reads back the DPI in tests
  python3                                               # the SVG legend test parses with Python's XML parser
  bsdutils                                              # script(1): the progress-bar test's terminal
  libpugixml-dev liblz4-dev liblzma-dev                 # XML VTK: its XML, LZ4 and LZMA data (scene/vtk_xml_reader.cpp)
  python3-vtk9                                          # VTK's own writers make the XML VTK test files
  pybind11-dev python3-dev python3-numpy                # `import glyphtrace` (python/), NumPy arrays in and out
  libavformat-dev libavcodec-dev libswscale-dev libavutil-dev  # movies: FFmpeg's libraries (tracer/video_writer.cpp)
  python3-pytest                                        # its tests (tests/python), run by ctest
  libhdf5-dev                                           # the hdf5 and xdmf data sources (scene/hdf5_file.h, scene/xdmf_reader.h)
  python3-h5py                                          # their test fixtures, written at test time by h5py
  jupyter-nbconvert python3-nbconvert python3-ipykernel # the test that executes examples/notebook.ipynb
  python3-xarray                                        # examples/xarray_field.py and its test
)
if [ "${1:-}" = "--fuzz" ]; then
  packages+=(clang-14 libclang-rt-14-dev libfuzzer-14-dev)  # fuzz/: -fsanitize=fuzzer,address,undefined and their runtimes
elif [ $# -gt 0 ]; then
  echo "install-deps: unknown argument '$1' (the one option is --fuzz)" >&2
  exit 2
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
fi
