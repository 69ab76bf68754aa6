#!/usr/bin/python3
"""Writes the seed corpora of fuzz/corpus/ from the real clients' writers (NumPy, VTK, h5py):
small, valid files of every layout the readers take, for libFuzzer to mutate. Run from the
repository root: fuzz/make_seed_corpus.py [--build DIR] (the files are checked in; rerun to
refresh them). The checkpoint and verify_metadata seeds are written by glyphtrace itself (DIR's
bin/glyphtrace and bin/fuzz_write_seeds, default build/)."""
import argparse
import glob
import os
import shutil
import struct
import subprocess
import tempfile

import h5py
import numpy as np
import vtk
from vtk.util import numpy_support

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "corpus")
EXAMPLES = os.path.join(HERE, "..", "examples")
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--build", default=os.path.join(HERE, "..", "build"))
BIN = os.path.join(parser.parse_args().build, "bin")
rng = np.random.default_rng(7)


def out(target, name):
    os.makedirs(os.path.join(ROOT, target), exist_ok=True)
    return os.path.join(ROOT, target, name)


# npy: a grid, a big-endian float64 grid, points, a time series, a scalar volume.
field = rng.standard_normal((2, 3, 4, 3)).astype(np.float32)
np.save(out("npy", "grid.npy"), field)
np.save(out("npy", "grid_f8_be.npy"), field.astype(">f8"))
np.save(out("npy", "points.npy"), rng.standard_normal((5, 6)).astype(np.float32))
np.save(out("npy", "series.npy"), np.stack([field, 2 * field]))
np.save(out("npy", "fortran.npy"), np.asfortranarray(field))

# table: a header and a headerless whitespace file.
with open(out("table", "points.csv"), "w") as f:
    f.write("x,y,z,vx,vy,vz,mass\n")
    for row in rng.standard_normal((6, 7)):
        f.write(",".join("%.6g" % v for v in row) + "\n")
with open(out("table", "spaces.txt"), "w") as f:
    f.write("x y z vx vy vz\n")
    for row in rng.standard_normal((4, 6)):
        f.write("  ".join("%.4g" % v for v in row) + "\n")


def image():
    img = vtk.vtkImageData()
    img.SetDimensions(4, 3, 2)
    img.SetSpacing(0.5, 1.0, 2.0)
    vectors = numpy_support.numpy_to_vtk(field.reshape(-1, 3), deep=True)
    vectors.SetName("v")
    img.GetPointData().SetVectors(vectors)
    speed = numpy_support.numpy_to_vtk(np.linalg.norm(field.reshape(-1, 3), axis=1), deep=True)
    speed.SetName("speed")
    img.GetPointData().AddArray(speed)
    return img


# vtk legacy: STRUCTURED_POINTS in ASCII and BINARY, and POLYDATA points.
for mode, name in ((vtk.VTK_ASCII, "grid_ascii.vtk"), (vtk.VTK_BINARY, "grid_binary.vtk")):
    w = vtk.vtkStructuredPointsWriter()
    w.SetInputData(image())
    w.SetFileType(mode)
    w.SetFileName(out("vtk", name))
    w.Write()
poly = vtk.vtkPolyData()
points = vtk.vtkPoints()
points.SetData(numpy_support.numpy_to_vtk(rng.standard_normal((5, 3)), deep=True))
poly.SetPoints(points)
vectors = numpy_support.numpy_to_vtk(rng.standard_normal((5, 3)), deep=True)
vectors.SetName("v")
poly.GetPointData().SetVectors(vectors)
w = vtk.vtkPolyDataWriter()
w.SetInputData(poly)
w.SetFileName(out("vtk", "points.vtk"))
w.Write()

# vtk_xml: .vti in each data mode, zlib and LZ4 compressed; a .vtp.
for mode, compressor, name in (("Ascii", None, "ascii.vti"), ("Binary", None, "binary.vti"),
                               ("Appended", None, "appended.vti"),
                               ("Binary", "ZLib", "zlib.vti"), ("Appended", "LZ4", "lz4.vti")):
    w = vtk.vtkXMLImageDataWriter()
    w.SetInputData(image())
    getattr(w, "SetDataModeTo" + mode)()
    if compressor:
        getattr(w, "SetCompressorTypeTo" + compressor)()
        w.SetBlockSize(64)
    else:
        w.SetCompressorTypeToNone()
    w.SetFileName(out("vtk_xml", name))
    w.Write()
w = vtk.vtkXMLPolyDataWriter()
w.SetInputData(poly)
w.SetDataModeToAscii()
w.SetFileName(out("vtk_xml", "points.vtp"))
w.Write()

# hdf5: /v contiguous, chunked and gzip-compressed.
for name, kwargs in (("contiguous.h5", {}), ("chunked_gzip.h5", {"chunks": (1, 3, 4, 3),
                                                                   "compression": "gzip",
                                                                   "shuffle": True})):
    with h5py.File(out("hdf5", name), "w") as f:
        f.create_dataset("v", data=field, **kwargs)
        f["v"].attrs["spacing"] = [0.5, 1.0, 2.0]

# xdmf: a CoRect grid with inline data, and a polyvertex.
values = " ".join("%.6g" % v for v in field.reshape(-1))
with open(out("xdmf", "corect.xmf"), "w") as f:
    f.write('<?xml version="1.0"?>\n<Xdmf Version="3.0"><Domain><Grid Name="g">\n'
            '<Topology TopologyType="3DCoRectMesh" Dimensions="2 3 4"/>\n'
            '<Geometry GeometryType="ORIGIN_DXDYDZ">\n'
            '<DataItem Format="XML" Dimensions="3">0 0 0</DataItem>\n'
            '<DataItem Format="XML" Dimensions="3">2 1 0.5</DataItem></Geometry>\n'
            '<Attribute Name="v" AttributeType="Vector" Center="Node">\n'
            '<DataItem Format="XML" Dimensions="2 3 4 3">%s</DataItem></Attribute>\n'
            '</Grid></Domain></Xdmf>\n' % values)
pts = rng.standard_normal((3, 3))
with open(out("xdmf", "points.xmf"), "w") as f:
    f.write('<?xml version="1.0"?>\n<Xdmf Version="2.0"><Domain><Grid Name="p">\n'
            '<Topology TopologyType="Polyvertex" NumberOfElements="3"/>\n'
            '<Geometry GeometryType="XYZ"><DataItem Format="XML" Dimensions="3 3">%s</DataItem>'
            '</Geometry>\n<Attribute Name="v" AttributeType="Vector" Center="Node">\n'
            '<DataItem Format="XML" Dimensions="3 3">%s</DataItem></Attribute>\n'
            '</Grid></Domain></Xdmf>\n' % (" ".join(map(str, pts.reshape(-1))),
                                           " ".join(map(str, pts.reshape(-1) * 2))))

# tick formats and scene files with overrides (after a NUL byte, one --set per line).
for i, text in enumerate(["auto", "%.2f", "%g m/s", "%%%.3e%%", "%+08.3F K"]):
    with open(out("tick_format", "format_%d" % i), "w") as f:
        f.write(text)
with open(out("scene_parser", "overrides"), "wb") as f:
    f.write(b'format = 1\n[glyphs]\nshape = "arrow"\n\0camera.fov=30\nglyphs.halo.style=soft\n'
            b'output.print={width="12cm", height="8cm", dpi=300}\n')
with open(out("scene_parser", "context"), "wb") as f:
    f.write(b'[[context.isosurface]]\nvalue = 1\n[[context.slice]]\naxis = "x"\n'
            b'[context.box]\n[colorbar]\nformat = "%.1f"\n[lighting.fog]\nend = 5\n')

# raw: the 32-byte settings prefix fuzz/fuzz_raw.cpp reads (dims - 1 as u32 each, header_bytes,
# timesteps (0: unset), components (odd: 3), type (odd: float64), byte order (odd: big), one file
# per component (odd)), then the file, written by NumPy.
def raw_seed(name, dims, field_values, header=0, timesteps=0, components=3, f64=False, big=False,
             per_component=False):
    dtype = (">" if big else "<") + ("f8" if f64 else "f4")
    prefix = struct.pack("<5I4B8x", dims[0] - 1, dims[1] - 1, dims[2] - 1, header, timesteps,
                         components == 3, f64, big, per_component)
    with open(out("raw", name), "wb") as f:
        f.write(prefix + b"\0" * header + field_values.astype(dtype).tobytes())


raw_seed("interleaved_f4", (4, 3, 2), field)
raw_seed("two_steps_f8_be", (4, 3, 2), np.stack([field, -field]), f64=True, big=True)
raw_seed("header_scalar", (4, 3, 2), field[..., 0], header=16, components=1, timesteps=1)
raw_seed("per_component", (2, 2, 2), rng.standard_normal(8 * 3), per_component=True)

# print units: width, NUL, height, NUL, dpi as it stands in the file.
for i, parts in enumerate([("120cm", "80cm", "300"), ("12.5 mm", "8.9 mm", "600"),
                           ("10in", "7.5in", "72.5"), ("89mm", "60mm", "")]):
    with open(out("print_units", "print_%d" % i), "wb") as f:
        f.write("\0".join(parts).encode())

# scene_render: the examples, and one small scene per glyph shape and context object.
for path in glob.glob(os.path.join(EXAMPLES, "*.toml")):
    for target in ("scene_parser", "scene_render"):
        shutil.copy(path, out(target, os.path.basename(path)))
RENDER_SEEDS = {
    "shapes": '[glyphs]\nshape = "%s"\nsize = 0.4\n[glyphs.halo]\nstyle = "soft"\n',
    "context": '[glyphs]\nshape = "arrow"\n[[context.isosurface]]\nvalue = 1\n'
               '[[context.lattice]]\n[[context.slice]]\naxis = "x"\n[[context.plane]]\n'
               'origin = [0, 0, -1]\nedge_u = [3, 0, 0]\nedge_v = [0, 3, 0]\n[context.box]\n',
    "camera": '[camera]\nprojection = "orthographic"\nposition = [5, 4, 3]\nlook_at = [1, 1, 1]\n'
              '[lighting.fog]\nend = 5\n[lighting.light]\nshadows = true\n[colorbar]\n',
}
for shape in ("sphere", "ellipsoid", "comet", "arrow", "triglyph", "square", "twig"):
    with open(out("scene_render", "shape_" + shape), "w") as f:
        f.write(RENDER_SEEDS["shapes"] % shape)
for name in ("context", "camera"):
    with open(out("scene_render", name), "w") as f:
        f.write(RENDER_SEEDS[name])

# checkpoint: written by Checkpoint itself (complete, torn, empty).
subprocess.run([os.path.join(BIN, "fuzz_write_seeds"), "checkpoint", os.path.join(ROOT, "checkpoint")],
               check=True)

# verify_metadata: the headers of tiny renders in each format that carries provenance.
with tempfile.TemporaryDirectory() as tmp:
    images = []
    for ext in ("png", "tif", "exr"):
        image = os.path.join(tmp, "render." + ext)
        subprocess.run([os.path.join(BIN, "glyphtrace"), "render", os.path.join(EXAMPLES, "basin.toml"),
                        "-o", image, "--set", "output.width=16", "--set", "output.height=12",
                        "--set", "output.samples=1", "--set", "lighting.ao.samples=1"],
                       check=True, stdout=subprocess.DEVNULL)
        images.append(image)
    subprocess.run([os.path.join(BIN, "fuzz_write_seeds"), "verify_metadata",
                    os.path.join(ROOT, "verify_metadata")] + images, check=True)
