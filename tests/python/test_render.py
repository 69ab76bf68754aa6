# Rendering from Python: the Image's arrays, save() against the CLI's bytes, and arrays in
# memory against the same arrays written with numpy.save and read by the npy reader.
import numpy as np
import pytest

import glyphtrace
from conftest import EXAMPLES, SMALL_SCENE, cli, swirl

SMALL_QUAKE = {"output.width": 72, "output.height": 40, "output.samples": 2,
               "lighting.ao.samples": 2}


def cli_render(scene_file, out, *extra):
    args = ["render", scene_file, "-o", out, "--quiet", "--no-checkpoint"]
    for k, v in SMALL_QUAKE.items():
        args += ["--set", "%s=%s" % (k, v)]
    code, err = cli(*args, *extra)
    assert code == 0, err
    return out.read_bytes()


@pytest.mark.parametrize("ext", ["png", "exr", "tif"])
def test_save_writes_the_bytes_the_cli_writes(tmp_path, ext):
    out = tmp_path / ("quake." + ext)
    expected = cli_render(EXAMPLES / "quake.toml", out)
    out.unlink()
    scene = glyphtrace.Scene.load(EXAMPLES / "quake.toml", overrides=SMALL_QUAKE)
    img = glyphtrace.render(scene, progress=False)
    img.save(out)
    assert out.read_bytes() == expected


def test_save_matches_the_cli_for_npy_data_with_its_hashes(tmp_path):
    steps = np.stack([swirl(timestep=k) for k in range(3)])
    np.save(tmp_path / "field.npy", steps)
    scene_file = tmp_path / "field.toml"
    scene_file.write_text(SMALL_SCENE + '[data]\nsource = "npy"\nfile = "field.npy"\n'
                          'timestep = 1\n[filters]\norientation = "acceleration"\n')
    out = tmp_path / "field.png"
    code, err = cli("render", scene_file, "-o", out, "--quiet", "--no-checkpoint")
    assert code == 0, err
    expected = out.read_bytes()
    out.unlink()
    img = glyphtrace.render(glyphtrace.Scene.load(scene_file), progress=False)
    img.save(out)
    assert out.read_bytes() == expected
    assert str(tmp_path / "field.npy") in img.metadata["data_files"]


def test_memory_renders_as_the_npy_file_of_the_same_arrays(tmp_path):
    # Three timesteps with NaN and zero vectors, the acceleration filter reading the neighbours.
    steps = np.stack([swirl(timestep=k) for k in range(3)])
    np.save(tmp_path / "field.npy", steps)
    common = SMALL_SCENE + "[filters]\norientation = \"acceleration\"\n"
    from_file = glyphtrace.Scene.from_toml(
        common + '[data]\nsource = "npy"\nfile = "field.npy"\nspacing = [1.0, 1.5, 2.0]\n'
        'origin = [0.5, 0.0, -1.0]\ntimestep = 1\n', base_dir=tmp_path)
    a = glyphtrace.render(from_file, progress=False)
    for given in (steps, [s for s in steps], np.asfortranarray(steps.astype(np.float64))):
        in_memory = glyphtrace.Scene.from_toml(common)
        in_memory.set_grid(given, spacing=[1.0, 1.5, 2.0], origin=[0.5, 0.0, -1.0])
        in_memory["data.timestep"] = 1
        b = glyphtrace.render(in_memory, progress=False)
        assert np.array_equal(a.rgb, b.rgb) and np.array_equal(a.alpha, b.alpha)
        for k in ("depth", "normal", "ao", "id"):
            assert np.array_equal(a.aov[k], b.aov[k]), k
    # Only the data source differs, and the metadata says so.
    assert "data_files" in a.metadata and "data_files" not in b.metadata
    assert 'source = "memory"' in b.metadata["scene"]
    assert "given in memory (a 5 x 4 x 3 grid" in b.metadata["scene"]
    assert 'source = "npy"' in a.metadata["scene"]


def test_the_image_arrays(small_scene):
    small_scene.set_grid(swirl())
    img = glyphtrace.render(small_scene, progress=False)
    assert img.rgb.shape == (32, 48, 3) and img.rgb.dtype == np.float32
    assert img.alpha.shape == (32, 48) and img.alpha.dtype == np.float32
    aov = img.aov
    assert set(aov) == {"depth", "normal", "ao", "id"}
    assert aov["normal"].shape == (32, 48, 3) and aov["id"].dtype == np.uint32
    hit = aov["id"] != 0xFFFFFFFF
    assert hit.any() and (~hit).any()
    # Where a glyph is hit its depth is finite and its normal unit length; elsewhere no depth.
    assert np.isfinite(aov["depth"][hit]).all() and np.isinf(aov["depth"][~hit]).all()
    assert np.allclose(np.linalg.norm(aov["normal"][hit], axis=-1), 1.0, atol=1e-3)
    assert ((aov["ao"] >= 0) & (aov["ao"] <= 1)).all()
    assert img.metadata["seed"] == 3 and img.metadata["version"] == glyphtrace.__version__


def test_thread_counts_give_the_same_image(small_scene):
    small_scene.set_grid(swirl())
    one = glyphtrace.render(small_scene, threads=1, progress=False)
    many = glyphtrace.render(small_scene, threads=3, progress=False)
    assert np.array_equal(one.rgb, many.rgb)
    with pytest.raises(ValueError, match="threads: 0"):
        glyphtrace.render(small_scene, threads=0)


def test_progress_callback_and_bar(small_scene, capsys):
    small_scene.set_grid(swirl())
    calls = []
    glyphtrace.render(small_scene, progress=lambda done, total: calls.append((done, total)))
    assert calls and calls[-1][0] == calls[-1][1]
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)
    glyphtrace.render(small_scene, progress=True)
    assert "100% (" in capsys.readouterr().err

    def stop(done, total):
        raise RuntimeError("stop here")
    with pytest.raises(RuntimeError, match="stop here"):
        glyphtrace.render(glyphtrace.Scene.load(EXAMPLES / "quake.toml"), progress=stop)


def test_repr_png_is_a_png_of_the_image(small_scene):
    small_scene.set_grid(swirl())
    small_scene["output.file"] = "x.exr"  # the display is a PNG whatever the scene writes
    png = glyphtrace.render(small_scene, progress=False)._repr_png_()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    assert int.from_bytes(png[16:20], "big") == 48 and int.from_bytes(png[20:24], "big") == 32


def test_render_errors_are_python_errors(tmp_path):
    scene = glyphtrace.Scene.from_toml(SMALL_SCENE + '[data]\nsource = "npy"\nfile = "gone.npy"\n',
                                       base_dir=tmp_path)
    with pytest.raises(glyphtrace.DataError, match="gone.npy"):
        glyphtrace.render(scene, progress=False)
    img = glyphtrace.render(glyphtrace.Scene.from_toml(SMALL_SCENE), progress=False)
    with pytest.raises(OSError, match="extension"):
        img.save(tmp_path / "x.bmp")
