# Data from memory: which arrays are read in place and which are copied, the messages for bad
# shapes and types, and that every layout of the same values renders the same image.
import gc
import sys
import weakref

import numpy as np
import pytest

import glyphtrace
from conftest import SMALL_SCENE, cli, swirl


def address(a):
    return a.__array_interface__["data"][0]


def render_rgb(scene):
    return glyphtrace.render(scene, progress=False).rgb


def test_c_contiguous_float32_is_borrowed_not_copied(small_scene):
    v = swirl()
    small_scene.set_grid(v)
    assert small_scene._arrays["vectors"] == [address(v)]
    # A time axis in front: each timestep is read in place, one stride apart.
    steps = np.stack([swirl(timestep=k) for k in range(3)])
    small_scene.set_grid(steps)
    assert small_scene._arrays["vectors"] == [address(steps) + k * steps.strides[0]
                                              for k in range(3)]
    # A list of arrays, and a C-contiguous view (a slice along the first axis).
    parts = [swirl(timestep=k) for k in range(2)]
    small_scene.set_grid(parts)
    assert small_scene._arrays["vectors"] == [address(p) for p in parts]
    view = steps[1:]
    small_scene.set_grid(view)
    assert small_scene._arrays["vectors"][0] == address(steps[1])


def test_borrowed_memory_is_shared_and_copies_are_not(small_scene):
    v = swirl()
    small_scene.set_grid(v)
    before = render_rgb(small_scene)
    v[...] = v[..., ::-1]  # the scene reads the array itself: the change shows
    assert not np.array_equal(render_rgb(small_scene), before)

    w = swirl().astype(np.float64)
    small_scene.set_grid(w)
    assert small_scene._arrays["vectors"] != [address(w)]
    copied = render_rgb(small_scene)
    w[...] = 0.0  # a copy was taken when it was set: no change
    assert np.array_equal(render_rgb(small_scene), copied)


@pytest.mark.parametrize("layout", ["float64", "fortran", "strided", "float64-fortran",
                                    "big-endian", "list"])
def test_every_layout_renders_as_c_float32(small_scene, layout):
    ref = swirl()
    small_scene.set_grid(ref)
    expected = render_rgb(small_scene)
    if layout == "float64":
        arr = swirl(dtype=np.float64)
    elif layout == "fortran":
        arr = np.asfortranarray(ref)
    elif layout == "strided":
        big = np.zeros((3, 4, 10, 3), np.float32)
        big[:, :, ::2] = ref
        arr = big[:, :, ::2]
    elif layout == "float64-fortran":
        arr = np.asfortranarray(swirl(dtype=np.float64))
    elif layout == "big-endian":
        arr = ref.astype(">f4")
    else:
        arr = ref.tolist()  # nested lists: converted by numpy.asarray (float64), then copied
    small_scene.set_grid(arr)
    assert np.array_equal(render_rgb(small_scene), expected)


def test_float64_is_narrowed_as_the_file_readers_narrow_it(small_scene, tmp_path):
    # Beyond float32's range the narrowing gives inf, and NaN stays NaN: the glyphs the .npy
    # reader makes of the same float64 file are the memory field's too.
    v = swirl(dtype=np.float64)
    v[2, 0, 1] = [1e300, 0.0, 0.0]
    v[0, 3, 2] = [np.nan, np.nan, np.nan]
    np.save(tmp_path / "v.npy", v)
    from_file = glyphtrace.Scene.from_toml(
        SMALL_SCENE + '[data]\nsource = "npy"\nfile = "v.npy"\n', base_dir=tmp_path)
    small_scene.set_grid(v)
    a = glyphtrace.render(from_file, progress=False)
    b = glyphtrace.render(small_scene, progress=False)
    assert np.array_equal(a.rgb, b.rgb) and np.array_equal(a.aov["id"], b.aov["id"])


def test_bad_shapes_and_types_name_the_argument(small_scene):
    cases = [
        (lambda: small_scene.set_grid(np.zeros((4, 4, 4, 2), np.float32)),
         "vectors: shape (4, 4, 4, 2); allowed: (nz, ny, nx, 3) for one timestep, "
         "(nt, nz, ny, nx, 3) for nt timesteps, or a list of (nz, ny, nx, 3) arrays"),
        (lambda: small_scene.set_grid(np.zeros((4, 3), np.float32)), "vectors: shape (4, 3); "),
        (lambda: small_scene.set_grid(np.zeros((0, 4, 4, 3), np.float32)),
         "vectors: shape (0, 4, 4, 3) is empty; every extent must be at least 1"),
        (lambda: small_scene.set_grid(np.zeros((2, 2, 2, 3), np.int64)),
         "vectors: dtype int64 is not supported; allowed: float32 or float64"),
        (lambda: small_scene.set_grid([np.zeros((2, 2, 2, 3)), np.zeros((2, 2, 3, 3))]),
         "vectors[1]: shape (2, 2, 3, 3), but vectors[0] has shape (2, 2, 2, 3)"),
        (lambda: small_scene.set_grid(np.zeros((2, 2, 2, 3)),
                                      scalars={"p": np.zeros((2, 2, 3))}),
         "scalars['p']: shape (2, 2, 3) does not match the grid of vectors (2, 2, 2)"),
        (lambda: small_scene.set_grid(np.zeros((3, 2, 2, 2, 3)),
                                      scalars={"p": np.zeros((2, 2, 2, 2))}),
         "scalars['p']: 2 timesteps, but vectors has 3"),
        (lambda: small_scene.set_points(np.zeros((10, 3)), np.zeros((9, 3))),
         "vectors: 9 points, but positions has 10; allowed: one vector per point"),
        (lambda: small_scene.set_points(np.zeros((10, 2)), np.zeros((10, 3))),
         "positions: shape (10, 2); allowed: (N, 3)"),
        (lambda: small_scene.set_points(np.zeros((4, 3)), np.zeros((4, 3)),
                                        scalars={"s": np.zeros(5)}),
         "scalars['s']: 5 values, but positions has 4 points"),
        (lambda: small_scene.set_points(np.zeros((4, 3)), np.zeros((4, 3)), scalars=[1]),
         "scalars: expected a dict of name: array, found list"),
    ]
    for call, message in cases:
        with pytest.raises(ValueError) as info:
            call()
        assert str(info.value).startswith(message), (str(info.value), message)
        assert not isinstance(info.value, glyphtrace.SceneError)
    assert small_scene._core.memory is None  # nothing bad was attached


def test_bad_placement_is_a_scene_error(small_scene):
    with pytest.raises(glyphtrace.SceneError) as info:
        small_scene.set_grid(swirl(), spacing=[1.0, -1.0, 1.0])
    assert info.value.key == "data.spacing[1]"  # the element, as the parser names it
    assert small_scene._core.memory is None


def test_set_grid_replaces_the_data_table():
    scene = glyphtrace.Scene.from_toml(
        '[data]\nsource = "quake"\ndims = [4, 4, 4]\ntime = 0.5\n[glyphs]\nshape = "arrow"\n')
    scene["data.duration"] = 0.1
    scene.set_grid(swirl(), spacing=[2.0, 2.0, 3.0], origin=(1, 2, 3))
    assert scene["data.source"] == "memory"
    assert scene["data.spacing"] == [2.0, 2.0, 3.0]
    assert scene["data.origin"] == [1.0, 2.0, 3.0]
    assert scene["data.timestep"] == 0
    assert "data.dims" not in scene and "data.duration" not in scene
    assert scene["glyphs.shape"] == "arrow"


def test_to_toml_says_the_data_is_in_memory(small_scene, tmp_path):
    small_scene.set_grid(np.stack([swirl(), swirl(timestep=1)]))
    text = small_scene.to_toml()
    assert text.startswith('# [data] source = "memory": the data was given in memory (a 5 x 4 x '
                           '3 grid (nx x ny x nz), 2 timesteps')
    assert "it is not in this file" in text
    path = tmp_path / "memory.toml"
    path.write_text(text)
    code, err = cli("render", path, "-o", tmp_path / "x.png", "--quiet", "--no-checkpoint")
    assert code == 1 and "no arrays are attached" in err and "numpy.save" in err


def test_points_with_a_shared_position_array(small_scene):
    pos = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 2, 1]], np.float32)
    vec = np.stack([np.eye(4, 3, dtype=np.float32) + k for k in range(3)])
    small_scene.set_points(pos, vec, scalars={"s": np.arange(4, dtype=np.float32)})
    addr = small_scene._arrays
    assert addr["positions"] == [address(pos)]
    assert addr["vectors"] == [address(vec) + k * vec.strides[0] for k in range(3)]
    assert small_scene._core.memory.timesteps == 3
    small_scene["data.timestep"] = 2
    img = glyphtrace.render(small_scene, progress=False)
    ids = set(np.unique(img.aov["id"]).tolist()) - {0xFFFFFFFF}
    assert ids and ids <= {0, 1, 2, 3}
    with pytest.raises(glyphtrace.DataError, match="timestep"):
        small_scene["data.timestep"] = 3
        glyphtrace.render(small_scene, progress=False)


def test_the_scene_holds_the_arrays_only_while_it_lives(small_scene):
    v = swirl()
    ref = weakref.ref(v)
    small_scene.set_grid(v)
    img = glyphtrace.render(small_scene, progress=False)
    del v
    gc.collect()
    assert ref() is not None  # the scene still reads it
    small_scene.set_grid(swirl(timestep=2))  # replaced: released
    gc.collect()
    assert ref() is None
    assert img.rgb.shape == (32, 48, 3)  # the image never needed it


@pytest.mark.parametrize("how", ["del", "set_grid", "set_points", "from_file"])
def test_after_a_render_the_array_is_freed_with_its_scene(how, tmp_path):
    # Rendered (and previewed) once, then the scene is deleted or its data replaced: nothing
    # of glyphtrace's keeps the array alive, so it is freed as soon as the caller drops it.
    v = swirl()
    ref = weakref.ref(v)
    base = sys.getrefcount(v)
    small_scene = glyphtrace.Scene.from_toml(SMALL_SCENE)  # not the fixture's: `del` frees it
    small_scene.set_grid(v)
    assert sys.getrefcount(v) == base + 1  # the scene's one reference
    img = glyphtrace.render(small_scene, progress=False)
    shown = glyphtrace.preview(small_scene)
    assert sys.getrefcount(v) == base + 1  # rendering took none of its own
    if how == "del":
        del small_scene
    elif how == "set_grid":
        small_scene.set_grid(swirl(timestep=1))
    elif how == "set_points":
        small_scene.set_points(np.zeros((2, 3)), np.ones((2, 3)))
    else:  # a file source in place of the arrays
        np.save(tmp_path / "v.npy", swirl())
        small_scene.update({"data.source": "npy", "data.file": tmp_path / "v.npy"})
    assert sys.getrefcount(v) == base
    del v
    gc.collect()
    assert ref() is None
    assert img.rgb.shape == shown.rgb.shape == (32, 48, 3)  # the images never needed it
