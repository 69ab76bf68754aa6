# examples/xarray_field.py: an xarray.DataArray's coordinates become the grid's origin and
# spacing. The script's image is the set_grid render of the same array with that geometry
# given by hand; uneven or decreasing coordinates are clear errors.
import importlib.util
import subprocess
import sys

import numpy as np
import pytest

import glyphtrace
from conftest import EXAMPLES

SCRIPT = EXAMPLES / "xarray_field.py"
_spec = importlib.util.spec_from_file_location("xarray_field", SCRIPT)
example = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(example)

# example_field()'s geometry, x, y, z: its coordinates are -1.5 + 0.25 k, -0.5 + 0.375 k and
# 0.5 + 0.75 k (all exact in binary, so the scene text is the same to the last digit).
SPACING = [0.25, 0.375, 0.75]
ORIGIN = [-1.5, -0.5, 0.5]


def by_hand(da):
    scene = glyphtrace.Scene.from_toml(example.SCENE)
    scene.set_grid(np.ascontiguousarray(da.transpose("z", "y", "x", "component").values),
                   spacing=SPACING, origin=ORIGIN)
    return scene


def test_the_script_writes_the_set_grid_render(tmp_path):
    out = tmp_path / "field.png"
    p = subprocess.run([sys.executable, SCRIPT, out], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    written = out.read_bytes()
    out.unlink()
    img = glyphtrace.render(by_hand(example.example_field()), progress=False)
    img.save(out)
    assert out.read_bytes() == written
    assert np.isfinite(img.aov["depth"]).mean() > 0.02  # glyphs in view, not an empty frame


def test_geometry_comes_from_the_coordinates_in_any_dim_order():
    da = example.example_field()
    vectors, spacing, origin = example.grid_of(da)
    assert spacing == SPACING and origin == ORIGIN and vectors.shape == (4, 9, 13, 3)
    reference = glyphtrace.render(by_hand(da), progress=False)
    shuffled = da.transpose("x", "component", "z", "y")
    img = example.render_dataarray(shuffled, glyphtrace.Scene.from_toml(example.SCENE),
                                   progress=False)
    assert np.array_equal(img.rgb, reference.rgb)
    # The geometry matters (the camera is fixed): shifted coordinates move the glyphs.
    moved = example.render_dataarray(da.assign_coords(x=da.x + 1.0),
                                     glyphtrace.Scene.from_toml(example.SCENE), progress=False)
    assert not np.array_equal(moved.rgb, reference.rgb)


def test_bad_coordinates_are_clear_errors():
    da = example.example_field()
    uneven = da.x.values.copy()
    uneven[5] += 0.1
    cases = [
        (da.assign_coords(x=uneven), "coordinate 'x': not evenly spaced (steps from 0.15 to 0.35)"),
        (da.assign_coords(z=da.z.values[::-1]), "coordinate 'z': decreasing or constant"),
        (da.rename(component="c"), "dims ('z', 'y', 'x', 'c'); allowed: ('z', 'y', 'x', "
                                   "'component') in any order"),
        (da.isel(component=[0, 1]), "dimension 'component' has 2 entries; allowed: 3"),
    ]
    for bad, message in cases:
        with pytest.raises(ValueError) as info:
            example.grid_of(bad)
        assert str(info.value).startswith(message), str(info.value)
    # Float32 coordinates carry rounding: still even.
    vectors, spacing, origin = example.grid_of(da.assign_coords(y=da.y.values.astype(np.float32)))
    assert spacing[1] == pytest.approx(0.375) and origin[1] == -0.5
