# Shared by the pytest suites of `import glyphtrace` (ctest Python.*, tests/CMakeLists.txt), which
# run them with PYTHONPATH=build/python, GT_BINARY (the CLI) and GT_EXAMPLES_DIR set. NumPy and
# the module are imported unconditionally: a missing one fails the suite instead of skipping it.
import os
import pathlib
import subprocess

import numpy as np
import pytest

import glyphtrace

BINARY = os.environ.get("GT_BINARY", "glyphtrace")
EXAMPLES = pathlib.Path(os.environ.get("GT_EXAMPLES_DIR",
                                       pathlib.Path(__file__).resolve().parents[2] / "examples"))

# A small figure of a grid field: fast enough to render many times.
SMALL_SCENE = """
format = 1
seed = 3
[output]
width = 48
height = 32
samples = 2
[camera]
position = [-6.0, -9.0, 7.0]
look_at = [2.0, 1.5, 1.0]
fov = 40
[glyphs]
shape = "arrow"
size = 0.6
"""


def cli(*args, cwd=None):
    """Runs the glyphtrace CLI; returns (exit code, stderr)."""
    p = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True, cwd=cwd)
    return p.returncode, p.stderr


def cli_error(*args):
    """The message the CLI prints for an error (after 'glyphtrace: error: ')."""
    code, err = cli(*args)
    assert code == 1, err
    lines = [l for l in err.splitlines() if l.startswith("glyphtrace: error: ")]
    assert lines, err
    return lines[0][len("glyphtrace: error: "):]


def swirl(nz=3, ny=4, nx=5, timestep=0, dtype=np.float32):
    """A smooth (nz, ny, nx, 3) field with a few NaN and zero vectors, as the file readers see
    them; `timestep` rotates it."""
    z, y, x = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
    a = 0.4 * timestep
    v = np.stack([-(y - 1.5) * np.cos(a) + 0.2 * x, (x - 2.0) + 0.1 * timestep,
                  0.3 * z + 0.05 * y], axis=-1).astype(dtype)
    v[0, 0, 0] = np.nan
    v[1, 2, 3] = [np.nan, 1.0, 0.0]
    v[2, 3, 4] = 0.0
    return v


@pytest.fixture
def small_scene():
    return glyphtrace.Scene.from_toml(SMALL_SCENE, name="small.toml")
