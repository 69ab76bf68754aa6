# glyphtrace.preview and glyphtrace.compare against `glyphtrace preview --offscreen` and
# `glyphtrace compare` of the same scene: the same pixels, file bytes and metrics. Both run the
# GL preview headless on EGL (Mesa's llvmpipe where there is no GPU), as test_preview does.
import json

import numpy as np
import pytest

import glyphtrace
from conftest import EXAMPLES, SMALL_SCENE, cli, cli_error, swirl

SMALL_QUAKE = {"output.width": 64, "output.height": 36, "output.samples": 2,
               "lighting.ao.samples": 4}
TIMING = {"preview_seconds", "trace_seconds"}  # wall-clock times: the only fields that differ


def sets(overrides):
    out = []
    for k, v in overrides.items():
        out += ["--set", "%s=%s" % (k, v)]
    return out


@pytest.mark.parametrize("ext", ["exr", "png"])
def test_preview_is_the_clis_offscreen_frame(tmp_path, ext):
    # Exact: the same frame through the same GL calls on the same driver, written by the same
    # writer with the same metadata, so the files are byte-identical (no tolerance).
    out = tmp_path / ("preview." + ext)
    code, err = cli("preview", EXAMPLES / "quake.toml", "--offscreen", out, "--quiet",
                    *sets(SMALL_QUAKE))
    assert code == 0, err
    expected = out.read_bytes()
    out.unlink()
    img = glyphtrace.preview(glyphtrace.Scene.load(EXAMPLES / "quake.toml", SMALL_QUAKE))
    assert (img.width, img.height) == (64, 36)
    img.save(out)
    assert out.read_bytes() == expected
    assert img.metadata["renderer"].startswith("preview (")


def test_preview_draws_what_the_tracer_traces(small_scene):
    # The preview is the tracer's twin (preview/preview_renderer.h): the same camera and shapes,
    # so spheres close up cover the same pixels up to their edges, at the same depth. Measured
    # here: IoU 0.975 of the covered pixels, median depth difference 0.1 % of the median depth.
    small_scene.set_grid(swirl())
    small_scene.update({"output.width": 160, "output.height": 108, "glyphs.shape": "sphere",
                        "camera.position": [-2.0, -4.0, 4.0]})
    traced = glyphtrace.render(small_scene, progress=False)
    drawn = glyphtrace.preview(small_scene)
    hit_t = np.isfinite(traced.aov["depth"])
    hit_p = np.isfinite(drawn.aov["depth"])
    assert hit_t.mean() > 0.3  # the spheres fill a good part of the frame
    assert (hit_t & hit_p).sum() / (hit_t | hit_p).sum() > 0.95
    assert np.all(drawn.aov["id"][~hit_p] == 0xFFFFFFFF) and np.all(drawn.aov["id"][hit_p] == 0)
    both = hit_t & hit_p
    depth_error = np.abs(traced.aov["depth"][both] - drawn.aov["depth"][both])
    assert np.median(depth_error) < 5e-3 * np.median(traced.aov["depth"][both])
    # Supersampling is passed on: one sample per pixel gives other edges.
    once = glyphtrace.preview(small_scene, supersample=1)
    assert not np.array_equal(once.rgb, drawn.rgb)


def test_preview_of_arrays_is_the_preview_of_the_npy_file(tmp_path):
    np.save(tmp_path / "v.npy", swirl())
    from_file = glyphtrace.Scene.from_toml(
        SMALL_SCENE + '[data]\nsource = "npy"\nfile = "v.npy"\n', base_dir=tmp_path)
    in_memory = glyphtrace.Scene.from_toml(SMALL_SCENE)
    in_memory.set_grid(swirl())
    a, b = glyphtrace.preview(from_file), glyphtrace.preview(in_memory)
    assert np.array_equal(a.rgb, b.rgb) and np.array_equal(a.alpha, b.alpha)
    assert np.array_equal(a.aov["depth"], b.aov["depth"])


def test_compare_is_the_clis_metrics_and_report(tmp_path):
    report = tmp_path / "report.png"
    metrics_file = tmp_path / "metrics.json"
    scene_file = str(EXAMPLES / "quake.toml")
    # --no-times / times=False: the seconds on the page would differ between the two runs.
    code, err = cli("compare", scene_file, "-o", report, "--json", metrics_file, "--quiet",
                    "--no-times", *sets(SMALL_QUAKE))
    assert code == 0, err
    expected_report = report.read_bytes()
    report.unlink()
    expected = json.loads(metrics_file.read_text())

    metrics, figure = glyphtrace.compare(glyphtrace.Scene.load(scene_file, SMALL_QUAKE),
                                         progress=False, times=False)
    assert {k: v for k, v in metrics.items() if k not in TIMING} == \
        {k: v for k, v in expected.items() if k not in TIMING}
    assert set(metrics) == set(expected) and set(metrics) >= TIMING
    assert metrics["scene"] == scene_file and metrics["pixels"] > 0
    assert len(metrics["depth_bins"]) == 8  # the CLI's default
    figure.save(report)
    assert report.read_bytes() == expected_report
    # The report page of 64 x 36 panels (annotate/report_page.h: u = 12 px).
    assert (figure.width, figure.height) == (
        12 + 64 + 12 + 64 + 12 + max(64 + 7 * 12, 30 * 12) + 12,
        12 + 5 * 12 + (2 * 12 + 36) + 12 + (2 * 12 + max(36, 16 * 12)) + 12)


def test_compare_takes_the_clis_options_and_the_users_keys_win(tmp_path):
    scene = glyphtrace.Scene.load(EXAMPLES / "quake.toml", SMALL_QUAKE)
    metrics, _ = glyphtrace.compare(scene, supersample=1, bins=3, progress=False)
    assert len(metrics["depth_bins"]) == 3
    # compare box-filters both renderers by default; a key set from Python wins, as --set does.
    scene["output.filter"] = "gaussian"
    _, figure = glyphtrace.compare(scene, bins=3, progress=False)
    assert 'filter = "gaussian"' in figure.metadata["scene"]
    scene["output.filter"] = "box"
    _, boxed = glyphtrace.compare(scene, bins=3, progress=False)
    assert 'filter = "box"' in boxed.metadata["scene"]


def test_compare_reports_progress_and_stops_on_its_exception():
    scene = glyphtrace.Scene.load(EXAMPLES / "quake.toml", SMALL_QUAKE)
    seen = []
    glyphtrace.compare(scene, bins=2, progress=lambda done, total: seen.append((done, total)))
    assert seen and seen[-1][0] == seen[-1][1]

    class Stop(Exception):
        pass

    def stop(done, total):
        raise Stop()

    with pytest.raises(Stop):
        glyphtrace.compare(scene, progress=stop)


def test_bad_arguments_are_clear_errors(tmp_path):
    scene = glyphtrace.Scene.load(EXAMPLES / "quake.toml", SMALL_QUAKE)
    for call, message in [
        (lambda: glyphtrace.preview(scene, supersample=0),
         "supersample: 0; allowed: 1 to 8"),
        (lambda: glyphtrace.compare(scene, supersample=9), "supersample: 9; allowed: 1 to 8"),
        (lambda: glyphtrace.compare(scene, bins=0), "bins: 0; allowed: 1 to 1000"),
        (lambda: glyphtrace.compare(scene, threads=0), "threads: 0; allowed: None"),
    ]:
        with pytest.raises(ValueError) as info:
            call()
        assert str(info.value).startswith(message), str(info.value)
    with pytest.raises(TypeError, match="preview: expected a glyphtrace.Scene"):
        glyphtrace.preview("quake.toml")
    with pytest.raises(TypeError, match="compare: expected a glyphtrace.Scene"):
        glyphtrace.compare(None)
    # AO off: nothing to compare with; the CLI's message.
    scene["lighting.ao.samples"] = 0
    with pytest.raises(ValueError) as info:
        glyphtrace.compare(scene, progress=False)
    assert str(info.value) == cli_error("compare", EXAMPLES / "quake.toml", "-o",
                                        tmp_path / "r.png", "--set", "lighting.ao.samples=0")
