import os

os.environ.setdefault("MPLBACKEND", "Agg")
# the flight cache in a directory of this test session's own (the tests exercise writing
# it and reading it back, and never see flights cached by an earlier version)
if "LVCTRL_CACHE_DIR" not in os.environ:
    import tempfile

    os.environ["LVCTRL_CACHE_DIR"] = tempfile.mkdtemp(prefix="lvctrl-cache-")

from pathlib import Path  # noqa: E402

import pytest  # noqa: E402

THESIS_TOML = Path(__file__).resolve().parents[1] / "src" / "lvctrl" / "data" / "thesis.toml"


@pytest.fixture
def thesis_text() -> str:
    """The shipped vehicle file's text, for tests that write a modified copy."""
    return THESIS_TOML.read_text()
