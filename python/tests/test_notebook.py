"""The example notebook (examples/notebook.ipynb: the default squat and the five-design batch,
χ(α) and forces drawn with matplotlib) runs from top to bottom, so it cannot rot. Needs the
`notebook` extra (`pip install ".[test,notebook]"`); without it this test fails, not skips."""

from __future__ import annotations

import nbclient
import nbformat

from conftest import REPO


def test_the_example_notebook_runs_and_draws_its_figures():
    path = REPO / "examples" / "notebook.ipynb"
    nb = nbformat.read(path, as_version=4)
    nbclient.NotebookClient(nb, timeout=900, kernel_name="python3").execute(
        cwd=str(path.parent)
    )
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    figures = [o for o in outputs if "image/png" in o.get("data", {})]
    assert len(figures) == 3, f"{len(figures)} figures"
    text = "".join(o.get("text", "") for o in outputs)
    assert "5 complete, 0 partial, 0 failed" in text
