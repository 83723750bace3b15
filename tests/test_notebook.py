"""The design notebook runs headless, start to finish."""

from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")

NOTEBOOK = Path(__file__).resolve().parents[1] / "notebooks" / "design_controller.ipynb"


def test_design_notebook_executes(tmp_path, monkeypatch):
    monkeypatch.setenv("LVCTRL_NOTEBOOK_OUT", str(tmp_path))
    monkeypatch.setenv("MPLBACKEND", "Agg")
    nb = nbformat.read(NOTEBOOK, as_version=4)
    nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                            resources={"metadata": {"path": str(tmp_path)}}).execute()
    written = sorted(p.name for p in tmp_path.glob("*.toml"))
    assert written == ["nb_pid_32hz.toml", "nb_ppf_32hz.toml"]
