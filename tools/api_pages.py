"""Rewrite the vocabulary line and the entries of each wing's API page (``docs/api/<wing>.rst``)
from the wing's table of its names, after a name was added to a wing or left it.

Run from the repository root: ``python tools/api_pages.py``; then ``pytest tests/test_docs.py``.
The page's text before the vocabulary line and between it and the first entry is kept.
"""
import importlib
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def role(value) -> tuple[str, str]:
    """The Sphinx role and the autodoc directive for ``value``."""
    if isinstance(value, type):
        return "class", "autoclass"
    if callable(value):
        return "func", "autofunction"
    return "data", "autodata"


for wing in ("model", "flight", "design", "sim", "studies"):
    mod = importlib.import_module(f"lvctrl.{wing}")
    table = mod._NAMES  # noqa: SLF001 - the wing's own table of its names
    names = sorted(mod.__all__, key=str.lower)
    page = ROOT / "docs" / "api" / f"{wing}.rst"
    text = page.read_text()
    target = {n: f"lvctrl.{wing}.{table[n][0]}.{table[n][1]}" for n in names}
    vocab = ", ".join(f":{role(getattr(mod, n))[0]}:`{n} <{target[n]}>`" for n in names)
    text = re.sub(r"(\*\*Its vocabulary\*\* \([^)]*\)): .*\n", lambda m, v=vocab: f"{m.group(1)}: {v}.\n", text,
                  count=1)
    head = re.split(r"\n\.\. auto(?:class|function|data):: ", text, maxsplit=1)[0].rstrip()
    entries = "".join(f"\n\n.. {role(getattr(mod, n))[1]}:: {target[n]}\n   :no-index:" for n in names)
    page.write_text(head + entries + "\n")
    print(page.relative_to(ROOT), len(names))
