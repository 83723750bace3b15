import os

os.environ.setdefault("MPLBACKEND", "Agg")

from pathlib import Path  # noqa: E402

import pytest  # noqa: E402

THESIS_TOML = Path(__file__).resolve().parents[1] / "src" / "lvctrl" / "data" / "thesis.toml"


@pytest.fixture
def thesis_text() -> str:
    """The shipped vehicle file's text, for tests that write a modified copy."""
    return THESIS_TOML.read_text()
