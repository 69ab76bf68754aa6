# examples/notebook.ipynb must stay a valid notebook that runs: Jupyter itself executes it
# (`jupyter nbconvert --to notebook --execute`, Debian's jupyter-nbconvert and python3-ipykernel),
# in a folder holding the example scene, with the package this suite tests. A missing nbconvert
# or kernel fails the test: it is a requirement (scripts/install-deps.sh), not an option.
import json
import os
import shutil
import subprocess

import glyphtrace

from conftest import EXAMPLES

NOTEBOOK = EXAMPLES / "notebook.ipynb"


def test_notebook_is_nbformat_4_without_outputs():
    nb = json.loads(NOTEBOOK.read_text())
    assert nb["nbformat"] == 4 and isinstance(nb["nbformat_minor"], int)
    assert nb["metadata"]["kernelspec"]["language"] == "python"
    for cell in nb["cells"]:
        assert cell["cell_type"] in ("markdown", "code") and "metadata" in cell
        assert isinstance(cell["source"], list) and "id" in cell
        if cell["cell_type"] == "code":
            assert cell["outputs"] == [] and cell["execution_count"] is None


def test_jupyter_executes_the_notebook(tmp_path):
    shutil.copy(NOTEBOOK, tmp_path)
    shutil.copy(EXAMPLES / "quake.toml", tmp_path)
    # The package this suite tests, wherever the kernel runs.
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(glyphtrace.__file__)))
    p = subprocess.run(["jupyter", "nbconvert", "--to", "notebook", "--execute",
                        "--ExecutePreprocessor.timeout=300", "--output", "executed.ipynb",
                        "notebook.ipynb"],
                       cwd=tmp_path, capture_output=True, text=True, env=env, timeout=500)
    assert p.returncode == 0, p.stderr
    executed = json.loads((tmp_path / "executed.ipynb").read_text())
    outputs = [o for c in executed["cells"] if c["cell_type"] == "code" for o in c["outputs"]]
    assert not [o for o in outputs if o["output_type"] == "error"]
    text = "".join("".join(o.get("text", "")) for o in outputs if o["output_type"] == "stream")
    # Every image the notebook shows inline is there: 5 renders, the preview, the report.
    images = [o for o in outputs if "image/png" in o.get("data", {})]
    assert len(images) == 7, len(images)
    assert "key: glyphs.shape" in text
    assert "the same pixels as the arrays: True" in text
    assert "SSAO (" in text and "rmse" in text
    assert (tmp_path / "vortex.png").read_bytes()[:4] == b"\x89PNG"
    assert (tmp_path / "vortex.h5").read_bytes()[:8] == b"\x89HDF\r\n\x1a\n"
