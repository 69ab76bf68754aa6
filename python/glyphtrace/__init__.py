"""glyphtrace from Python: scenes, NumPy arrays in, images out (docs/python.md).

    import glyphtrace, numpy as np
    scene = glyphtrace.Scene.load("examples/quake.toml", overrides={"output.width": 640})
    scene["glyphs.shape"] = "arrow"
    img = glyphtrace.render(scene)
    img.save("quake.png")          # the bytes `glyphtrace render` writes

Every key and value goes through the scene file's own validator (the CLI's --set); a bad one
raises SceneError with the CLI's message and .file, .line, .column, .key.
"""

import difflib
import math
import numbers
import os
import sys
import time
import tomllib

import numpy as _np

from . import _glyphtrace as _core
from ._glyphtrace import DataError, Image, SceneError

__version__ = _core.__version__
__all__ = ["Scene", "SceneError", "DataError", "Image", "render", "preview", "compare", "schema"]


# ------------------------------------------------------------------------------ values as TOML


def _toml_string(text):
    out = ['"']
    for ch in text:
        if ch in '"\\':
            out.append("\\" + ch)
        elif ch == "\n":
            out.append("\\n")
        elif ch == "\t":
            out.append("\\t")
        elif ord(ch) < 0x20 or ord(ch) == 0x7F:
            out.append("\\u%04x" % ord(ch))
        else:
            out.append(ch)
    out.append('"')
    return "".join(out)


def _toml_value(value, key):
    """A Python value as the TOML text of a --set value (the CLI's override syntax)."""
    if isinstance(value, (bool, _np.bool_)):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        f = float(value)
        if math.isnan(f):
            return "nan"
        if math.isinf(f):
            return "inf" if f > 0 else "-inf"
        return repr(f)  # the shortest text that reads back as the same double
    if isinstance(value, (str, os.PathLike)):
        return _toml_string(os.fspath(value))
    if isinstance(value, _np.ndarray):
        value = value.tolist()
    if isinstance(value, dict):
        return "{" + ", ".join("%s = %s" % (_toml_string(str(k)), _toml_value(v, key))
                               for k, v in value.items()) + "}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v, key) for v in value) + "]"
    raise TypeError("%s: a %s cannot be a scene value; allowed: bool, int, float, str, a path, "
                    "or a list, tuple or dict of them" % (key, type(value).__name__))


# ------------------------------------------------------------------------------ keys


def _flatten(table, prefix=""):
    """Dotted names of every value in a TOML table, tables opened up (arrays are values)."""
    out = {}
    for k, v in table.items():
        name = prefix + k
        if isinstance(v, dict):
            out.update(_flatten(v, name + "."))
        else:
            out[name] = v
    return out


def _resolved_values(scene):
    """A scene's values: what scene::toToml writes for it, flattened (unset optionals absent)."""
    return _flatten(tomllib.loads(scene._core.to_toml()))


def schema():
    """Every scene key, from the table the parser itself reads (scene/scene_schema.h; the same
    rows as docs/scene-format.md): a list of dicts with key, section, type, default, allowed,
    doc and choices. Keys of [[context.*]] objects are listed under their section."""
    return _core._schema()


def _keys_for(source):
    """The dotted keys a scene with data source `source` takes, in the table's order."""
    out = []
    for row in _core._schema():
        section = row["section"]
        if section.startswith("[[") or row["type"] == "table":
            continue  # arrays of objects and sub-tables are not single keys
        if " with " in section and '"%s"' % source not in section.split(" with ", 1)[1]:
            continue  # another data source's keys, or a mode's
        if row["key"] not in out:
            out.append(row["key"])
    return out


# ------------------------------------------------------------------------------ scenes


class Scene:
    """A scene: its TOML text plus the keys set from Python, validated as the CLI validates a
    scene file and its --set overrides. Make one with Scene.load, Scene.from_toml or Scene()
    (every key at its default)."""

    __slots__ = ("_core", "_arrays")

    def __init__(self, _core_scene=None):
        self._core = _core_scene if _core_scene is not None else \
            _core._Scene.from_toml("", "<scene>", "")
        self._arrays = None  # the addresses the attached arrays are read from (tests)

    @classmethod
    def load(cls, path, overrides=None):
        """Reads a scene file; `overrides` ({"camera.fov": 30}) apply after it, in order, as
        --set does. Relative paths in the file are relative to its folder."""
        scene = cls(_core._Scene.load(os.fspath(path)))
        if overrides:
            scene.update(overrides)
        return scene

    @classmethod
    def from_toml(cls, text, name="<string>", base_dir=None):
        """A scene from TOML text; `name` stands in for the file name in messages, and relative
        paths resolve against `base_dir` (default: they stay relative, to the working folder)."""
        return cls(_core._Scene.from_toml(text, name, os.fspath(base_dir or "")))

    def __setitem__(self, key, value):
        self._core.set([(key, _toml_value(value, key))])

    def update(self, mapping=(), **kwargs):
        """Sets several keys at once, in order; if any is bad, none is set."""
        items = list(mapping.items() if hasattr(mapping, "items") else mapping)
        items += list(kwargs.items())
        self._core.set([(k, _toml_value(v, k)) for k, v in items])

    def __getitem__(self, key):
        values = _resolved_values(self)
        if key in values:
            return values[key]
        inner = {k[len(key) + 1:]: v for k, v in values.items() if k.startswith(key + ".")}
        if inner:  # a table: its keys, as a dict of dotted names
            return inner
        if key in self.keys():
            return None  # a key of the schema left unset (an optional, resolved at render)
        close = difflib.get_close_matches(key, self.keys(), n=3)
        raise KeyError("%s: not a key of this scene%s" %
                       (key, "; did you mean " + ", ".join(close) + "?" if close else ""))

    def __contains__(self, key):
        return key in self.keys()

    def keys(self):
        """The dotted keys this scene takes (its data source's among them), from the schema
        table the parser reads: the ones set and the ones left at their defaults."""
        return _keys_for(_resolved_values(self).get("data.source", "quake"))

    def __dir__(self):
        return sorted(set(object.__dir__(self)) | set(self.keys()))

    def _ipython_key_completions_(self):
        return self.keys()

    def to_toml(self):
        """The fully resolved scene as TOML (every default filled in), as image metadata carries
        it. A scene with arrays in memory says so in a comment: the arrays are not in the text."""
        return self._core.to_toml()

    @property
    def overrides(self):
        """The keys set since loading, as (key, TOML value) pairs in the order they apply."""
        return self._core.overrides

    def set_grid(self, vectors, spacing=None, origin=None, scalars=None):
        """Vectors on a regular grid become the scene's data, replacing its [data] table.

        vectors: (nz, ny, nx, 3), x fastest; (nt, nz, ny, nx, 3) or a list of (nz, ny, nx, 3)
        arrays for nt timesteps (the temporal filters' data.time_step, data.timestep apply).
        spacing, origin: 3 numbers (default [1, 1, 1] and [0, 0, 0]).
        scalars: {name: (nz, ny, nx) array, or one per timestep}.
        float32 and float64, any order or view. C-contiguous float32 is read in place (no copy:
        later changes to the array show in later renders); anything else is copied once."""
        field, addresses = _core._grid_field(vectors, scalars)
        assignments = [("data.source", '"memory"')]
        if spacing is not None:
            assignments.append(("data.spacing", _toml_value(spacing, "data.spacing")))
        if origin is not None:
            assignments.append(("data.origin", _toml_value(origin, "data.origin")))
        self._core.replace_data(field, assignments)
        self._arrays = addresses

    def set_points(self, positions, vectors, scalars=None):
        """Scattered points become the scene's data, replacing its [data] table.

        positions, vectors: (N, 3); (nt, N, 3) or a list of (N, 3) arrays for nt timesteps
        (one (N, 3) positions array serves every timestep). scalars: {name: (N,) array, or one
        per timestep}. Arrays are read in place or copied once, as for set_grid."""
        field, addresses = _core._points_field(positions, vectors, scalars)
        self._core.replace_data(field, [("data.source", '"memory"')])
        self._arrays = addresses

    def __repr__(self):
        memory = self._core.memory
        return "<glyphtrace.Scene %s%s, %d keys set>" % (
            self._core.name, ", data: " + memory.description if memory else "",
            len(self._core.overrides))


# ------------------------------------------------------------------------------ rendering


class _TextProgress:
    """A plain progress bar on a stream: redrawn in place on a terminal or in Jupyter, a line
    every 10 % elsewhere (logs)."""

    _WIDTH = 30

    def __init__(self, stream):
        self._stream = stream
        self._live = getattr(stream, "isatty", lambda: False)() or "ipykernel" in sys.modules
        self._start = time.monotonic()
        self._last_tenth = -1
        self._drawn = False

    def __call__(self, done, total):
        fraction = done / total if total else 1.0
        elapsed = time.monotonic() - self._start
        text = "glyphtrace: %3d%% (%d of %d tiles, %.1f s)" % (100 * fraction, done, total,
                                                               elapsed)
        if self._live:
            filled = int(self._WIDTH * fraction)
            bar = "[" + "#" * filled + "-" * (self._WIDTH - filled) + "] "
            self._stream.write("\r" + bar + text)
            self._drawn = True
        elif int(10 * fraction) > self._last_tenth:
            self._last_tenth = int(10 * fraction)
            self._stream.write(text + "\n")
        self._stream.flush()

    def close(self):
        if self._drawn:
            self._stream.write("\n")
            self._stream.flush()


def _progress_callback(progress):
    if progress is True:
        return _TextProgress(sys.stderr)
    if progress is False or progress is None:
        return None
    if callable(progress):
        return progress
    raise TypeError("progress: expected True, False or a callable(done, total)")


def _check_scene(call, scene):
    if not isinstance(scene, Scene):
        raise TypeError("%s: expected a glyphtrace.Scene, found %s" % (call, type(scene).__name__))


def render(scene, threads=None, progress=True):
    """Renders `scene` as `glyphtrace render` does and returns an Image.

    threads: worker threads (None: every core); the image is the same for any count.
    progress: True for a bar on stderr, False for none, or a callable(tiles_done, tiles_total)
    called from this thread. The GIL is released while rendering; Ctrl-C (KeyboardInterrupt)
    stops the render within a second and raises, with no thread left behind."""
    _check_scene("render", scene)
    callback = _progress_callback(progress)
    try:
        return _core._render(scene._core, threads, callback)
    finally:
        if isinstance(callback, _TextProgress):
            callback.close()


def preview(scene, supersample=None):
    """The scene drawn by the GL preview, headless (EGL; Mesa's llvmpipe without a GPU), as an
    Image: the pixels `glyphtrace preview SCENE --offscreen FILE` writes, and save() writes that
    file. supersample: K x K samples per pixel, box-filtered (None: the CLI's default, 2).
    The preview draws no glyph ids (aov["id"] is 0 on every glyph) and its aov["ao"] is SSAO's
    visibility."""
    _check_scene("preview", scene)
    kwargs = {} if supersample is None else {"supersample": supersample}
    return _core._preview(scene._core, **kwargs)


def compare(scene, supersample=None, bins=None, threads=None, progress=True, times=True):
    """The preview's SSAO against the tracer's true AO, as `glyphtrace compare` computes them:
    returns (metrics, report). metrics is the dict of the JSON `compare --json` writes (rmse,
    ssim, depth_bins, ...); report is the report page as an Image (save() writes the PNG, TIFF
    or EXR `compare -o` writes). supersample (the preview's K x K) and bins (depth bins) default
    to the CLI's; times=False leaves the renderers' seconds off the page (`--no-times`); threads
    and progress are render()'s, for the tracer's half (Ctrl-C stops it)."""
    _check_scene("compare", scene)
    kwargs = {k: v for k, v in (("supersample", supersample), ("bins", bins)) if v is not None}
    kwargs["times"] = bool(times)
    callback = _progress_callback(progress)
    try:
        return _core._compare(scene._core, threads=threads, progress=callback, **kwargs)
    finally:
        if isinstance(callback, _TextProgress):
            callback.close()
