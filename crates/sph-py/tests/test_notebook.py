"""The example notebook (examples/normal_impact.ipynb) runs clean: every cell is executed in a
fresh kernel of this interpreter, and any cell error (an exception, a failed check) fails the test.

Needs nbclient, nbformat, ipykernel and matplotlib (the `test` extra of the package).
"""

from __future__ import annotations

from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

from conftest import REPO_ROOT

NOTEBOOK = REPO_ROOT / "examples" / "normal_impact.ipynb"


def test_normal_impact_notebook_runs_clean(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # The run directory goes to a temporary directory, not into the repository.
    monkeypatch.setenv("SPH_NOTEBOOK_OUT", str(tmp_path / "run"))
    monkeypatch.setenv("MPLBACKEND", "module://matplotlib_inline.backend_inline")
    nb = nbformat.read(NOTEBOOK, as_version=4)
    assert not any(c.get("outputs") for c in nb.cells if c.cell_type == "code"), "commit the notebook without outputs"
    client = NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(NOTEBOOK.parent)}})
    client.execute()  # raises CellExecutionError on the first cell that fails
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    text = "".join(o.get("text", "") for o in outputs if o.output_type == "stream")
    assert "all checks pass" in text
    assert "crater diameter" in text
    # Two matplotlib figures and the CLI's picture.
    assert sum("image/png" in o.get("data", {}) for o in outputs) == 3
    assert (tmp_path / "run" / "summary.json").is_file()
    assert list((tmp_path / "run").glob("snap_*.h5"))
