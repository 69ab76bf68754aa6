#!/usr/bin/env python3
"""Renders an xarray.DataArray with glyphtrace: its coordinates are the grid's geometry.

    PYTHONPATH=build/python python3 examples/xarray_field.py [out.png]

A DataArray of vectors with dimensions z, y, x and a component dimension of length 3 (in any
order) becomes a glyphtrace grid (Scene.set_grid, docs/python.md): the first coordinate value
along x, y and z is the grid's origin, and the (even) step between values its spacing. glyphtrace
grids are regular, so coordinates that are not evenly spaced are an error, not a guess.
"""
import sys

import numpy as np
import xarray as xr

import glyphtrace

# Steps within this fraction of the mean step count as even: linspace and float32 coordinates
# carry rounding, a stretched grid is off by far more.
EVEN_TOLERANCE = 1e-5

SCENE = """
[output]
width = 320
height = 180
samples = 2
[lighting.ao]
samples = 4
[camera]
position = [9.0, -14.0, 11.0]
look_at = [1.5, 1.0, 1.5]
fov = 35
[glyphs]
shape = "arrow"
size = 0.35
colormap = "viridis"
"""


def _axis(da, dim):
    """(origin, spacing) of `da` along `dim` from its coordinate; without one, xarray's own
    default (positions 0, 1, 2, ...)."""
    n = da.sizes[dim]
    if dim not in da.coords:
        return 0.0, 1.0
    c = np.asarray(da.coords[dim].values, dtype=np.float64)
    if c.ndim != 1:
        raise ValueError("coordinate %r: %d-dimensional; allowed: a 1-D coordinate along %r"
                         % (dim, c.ndim, dim))
    if not np.all(np.isfinite(c)):
        raise ValueError("coordinate %r: has NaN or infinite values" % dim)
    if n == 1:
        return float(c[0]), 1.0  # one layer: any spacing places it the same
    step = (c[-1] - c[0]) / (n - 1)
    if step <= 0:
        raise ValueError("coordinate %r: decreasing or constant (%g to %g); allowed: increasing "
                         "values (da.sortby(%r) reverses it)" % (dim, c[0], c[-1], dim))
    steps = np.diff(c)
    if np.max(np.abs(steps - step)) > EVEN_TOLERANCE * step:
        raise ValueError("coordinate %r: not evenly spaced (steps from %g to %g); glyphtrace "
                         "grids are regular: resample first, e.g. da.interp(%s=np.linspace(%g, "
                         "%g, %d))" % (dim, steps.min(), steps.max(), dim, c[0], c[-1], n))
    return float(c[0]), float(step)


def grid_of(da, dims=("z", "y", "x"), component="component"):
    """(vectors, spacing, origin) for Scene.set_grid from a DataArray of vectors: vectors is
    (nz, ny, nx, 3), spacing and origin are x, y, z as glyphtrace takes them."""
    if not isinstance(da, xr.DataArray):
        raise TypeError("expected an xarray.DataArray, found %s" % type(da).__name__)
    wanted = (*dims, component)
    if set(da.dims) != set(wanted):
        raise ValueError("dims %s; allowed: %s in any order" % (tuple(da.dims), wanted))
    if da.sizes[component] != 3:
        raise ValueError("dimension %r has %d entries; allowed: 3 (the vector's x, y, z)"
                         % (component, da.sizes[component]))
    placement = [_axis(da, d) for d in reversed(dims)]  # x, y, z
    vectors = da.transpose(*wanted).values
    return vectors, [s for _, s in placement], [o for o, _ in placement]


def render_dataarray(da, scene, **render_args):
    """Makes `da` the scene's data (origin and spacing from its coordinates) and renders it."""
    vectors, spacing, origin = grid_of(da)
    scene.set_grid(vectors, spacing=spacing, origin=origin)
    return glyphtrace.render(scene, **render_args)


def example_field():
    """A swirl on a grid 13 x 9 x 4 (x, y, z) whose coordinates start away from 0 and step
    differently along each axis, as a DataArray with dims (z, y, x, component)."""
    x = -1.5 + 0.25 * np.arange(13)
    y = -0.5 + 0.375 * np.arange(9)
    z = 0.5 + 0.75 * np.arange(4)
    zz, yy, xx = np.meshgrid(z, y, x, indexing="ij")
    v = np.stack([-(yy - 1.0), xx - 1.5, 0.3 * (zz - 1.5)], axis=-1).astype(np.float32)
    return xr.DataArray(v, dims=("z", "y", "x", "component"),
                        coords={"x": x, "y": y, "z": z, "component": ["u", "v", "w"]},
                        name="velocity", attrs={"units": "m/s"})


def main(argv):
    out = argv[1] if len(argv) > 1 else "xarray_field.png"
    img = render_dataarray(example_field(), glyphtrace.Scene.from_toml(SCENE), progress=False)
    img.save(out)
    print("wrote", out)


if __name__ == "__main__":
    main(sys.argv)
