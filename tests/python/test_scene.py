# Scenes from Python: keys set and read through the scene file's validator, and its errors as
# glyphtrace.SceneError with the CLI's message and the place it points at.
import pytest

import glyphtrace
from conftest import EXAMPLES, cli_error

QUAKE = EXAMPLES / "quake.toml"


def test_load_applies_overrides_in_order():
    scene = glyphtrace.Scene.load(QUAKE, overrides={"camera.fov": 30, "glyphs.size": 90.5})
    assert scene["camera.fov"] == 30.0
    assert scene["glyphs.size"] == 90.5
    assert scene["output.width"] == 1920  # from the file
    scene["camera.fov"] = 25
    scene["camera.fov"] = 31
    assert scene["camera.fov"] == 31.0
    assert scene.overrides[-1] == ("camera.fov", "31")
    assert [k for k, _ in scene.overrides].count("camera.fov") == 1


def test_set_get_and_to_toml_agree():
    scene = glyphtrace.Scene.load(QUAKE)
    assert scene["glyphs.shape"] == "ellipsoid"
    scene["glyphs.shape"] = "arrow"
    scene["camera.position"] = (1.0, 2.0, 3.5)
    scene["output.transparent"] = True
    assert scene["glyphs.shape"] == "arrow"
    assert scene["camera.position"] == [1.0, 2.0, 3.5]
    assert scene["output.transparent"] is True
    text = scene.to_toml()
    assert 'shape = "arrow"' in text
    # The resolved text reads back as the same scene.
    again = glyphtrace.Scene.from_toml(text)
    assert again.keys() == scene.keys()
    assert all(again[k] == scene[k] for k in scene.keys() if k != "data.time")


def test_keys_and_dir_list_the_resolved_keys():
    scene = glyphtrace.Scene.load(QUAKE)
    keys = scene.keys()
    for k in ("glyphs.shape", "camera.fov", "data.source", "lighting.ao.samples"):
        assert k in keys
        assert k in dir(scene)
    assert "set_grid" in dir(scene)
    assert scene._ipython_key_completions_() == keys
    table = scene["camera"]
    assert table["fov"] == 36.0


def test_keys_come_from_the_schema_table():
    scene = glyphtrace.Scene()
    keys = scene.keys()
    # Unset optionals are keys too: they read as None until set.
    assert "camera.position" in keys and scene["camera.position"] is None
    assert "glyphs.halo.width" in keys
    # Only the scene's own data source's keys: a quake takes dims, not an HDF5 dataset path.
    assert "data.dims" in keys and "data.positions" not in keys
    scene.update({"data.source": "npy", "data.file": "v.npy"})
    assert "data.positions" not in scene.keys() and "data.spacing" in scene.keys()
    # Every row the schema lists has its meaning, type and default for help texts.
    rows = {r["key"]: r for r in glyphtrace.schema()}
    shape = rows["glyphs.shape"]
    assert shape["type"] == "enum" and "arrow" in shape["choices"]
    assert shape["default"] == '`"ellipsoid"`' and shape["doc"]
    assert rows["glyphs.arrow.shaft_ratio"]["allowed"] == "`(0, 1]`"


def test_unknown_key_reads_raise_key_error_with_suggestions():
    scene = glyphtrace.Scene()
    with pytest.raises(KeyError, match="glyphs.shape"):
        scene["glyphs.shpe"]


def test_bad_value_raises_the_clis_message_with_the_key():
    scene = glyphtrace.Scene.load(QUAKE)
    before = scene.to_toml()
    with pytest.raises(glyphtrace.SceneError) as info:
        scene["glyphs.shape"] = "cube"
    e = info.value
    assert isinstance(e, ValueError)
    assert e.key == "glyphs.shape"
    assert e.file is None and e.line is None and e.column is None  # a --set is in no file
    assert str(e) == cli_error("render", QUAKE, "--set", 'glyphs.shape="cube"', "-o", "/tmp/x.png")
    assert "allowed" in str(e) and "arrow" in str(e)
    assert scene.to_toml() == before  # a rejected key changes nothing


def test_update_is_all_or_nothing():
    scene = glyphtrace.Scene()
    with pytest.raises(glyphtrace.SceneError) as info:
        scene.update({"camera.fov": 20, "output.samples": 0})
    assert info.value.key == "output.samples"
    assert scene["camera.fov"] != 20.0


def test_errors_in_a_file_carry_its_position(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('format = 1\n[output]\nsampels = 4\n')
    with pytest.raises(glyphtrace.SceneError) as info:
        glyphtrace.Scene.load(path)
    e = info.value
    assert (e.file, e.line, e.column, e.key) == (str(path), 3, 1, "output.sampels")
    assert "did you mean 'samples'" in str(e)
    assert str(e) == cli_error("render", path, "-o", tmp_path / "x.png")


def test_syntax_errors_and_missing_files():
    with pytest.raises(glyphtrace.SceneError) as info:
        glyphtrace.Scene.from_toml("format = 1\n[camera\n", name="broken.toml")
    e = info.value
    assert (e.file, e.line, e.key) == ("broken.toml", 2, None)
    assert e.column is not None and "TOML syntax error" in str(e)
    with pytest.raises(glyphtrace.SceneError) as info:
        glyphtrace.Scene.load("/nonexistent/scene.toml")
    assert info.value.file == "/nonexistent/scene.toml" and info.value.line is None
    assert str(info.value) == cli_error("render", "/nonexistent/scene.toml", "-o", "/tmp/x.png")


def test_override_errors_from_load_name_the_override():
    with pytest.raises(glyphtrace.SceneError) as info:
        glyphtrace.Scene.load(QUAKE, overrides={"camera.fov": 500})
    assert info.value.key == "camera.fov"
    assert str(info.value).startswith("--set camera.fov=500: camera.fov: ")
    assert str(info.value) == cli_error("render", QUAKE, "--set", "camera.fov=500", "-o", "/tmp/x.png")


def test_values_that_are_no_toml_raise_type_error():
    scene = glyphtrace.Scene()
    with pytest.raises(TypeError, match="glyphs.size"):
        scene["glyphs.size"] = object()
    scene["glyphs.size"] = 2.5
    assert scene["glyphs.size"] == 2.5
