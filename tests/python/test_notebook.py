# examples/quickstart.ipynb must stay a valid notebook whose code runs: its code cells are
# executed in order with python3 (no Jupyter needed), in a folder holding the example scene.
import json
import os
import shutil
import subprocess
import sys

import glyphtrace

from conftest import EXAMPLES

NOTEBOOK = EXAMPLES / "quickstart.ipynb"


def test_notebook_is_nbformat_4():
    nb = json.loads(NOTEBOOK.read_text())
    assert nb["nbformat"] == 4 and isinstance(nb["nbformat_minor"], int)
    assert nb["metadata"]["kernelspec"]["language"] == "python"
    for cell in nb["cells"]:
        assert cell["cell_type"] in ("markdown", "code") and "metadata" in cell
        assert isinstance(cell["source"], list) and "id" in cell
        if cell["cell_type"] == "code":
            assert cell["outputs"] == [] and cell["execution_count"] is None


def test_notebook_code_runs(tmp_path):
    nb = json.loads(NOTEBOOK.read_text())
    code = "\n\n".join("".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "code")
    shutil.copy(EXAMPLES / "quake.toml", tmp_path)
    # The package this suite tests, wherever the notebook runs.
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(glyphtrace.__file__)))
    p = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True,
                       text=True, env=env, timeout=500)
    assert p.returncode == 0, p.stderr
    assert "key: glyphs.shape" in p.stdout
    assert (tmp_path / "vortex.png").read_bytes()[:4] == b"\x89PNG"
