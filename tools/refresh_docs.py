"""Refresh the ``<!-- lvctrl: ARGS -->`` blocks of the README and the user guide after an output
changed: each line of a block that the command no longer prints is replaced by the printed line
that matches it best (the longest common prefix), and every replacement is printed for review
(a block may leave lines out, so a line the command now splits in two needs a hand).

Run from the repository root: ``python tools/refresh_docs.py``; then ``pytest tests/test_docs.py``.
"""
import contextlib
import difflib
import glob
import io
import os
import re
import shlex
import tempfile
from pathlib import Path

from lvctrl._cli import main

ROOT = Path(__file__).resolve().parents[1]
os.chdir(ROOT)
MARKER = re.compile(r"^<!-- (lvctrl): ?(.*?) -->$")
pages = [ROOT / "README.md", ROOT / "docs" / "index.md", ROOT / "docs" / "lateral.md",
         *sorted((ROOT / "docs" / "guide").glob("*.md"))]


def expand(args, tmp):
    out = []
    for t in shlex.split(args.replace("{tmp}", tmp)):
        out += sorted(glob.glob(t)) if "*" in t else [t]
    return out


for page in pages:
    lines = page.read_text().split("\n")
    changed = False
    i = 0
    while i < len(lines):
        m = MARKER.match(lines[i].strip())
        if not m or not lines[i + 1].startswith("```"):
            i += 1
            continue
        j = i + 2
        body = []
        while not lines[j].startswith("```"):
            body.append(j)
            j += 1
        tmp = tempfile.mkdtemp()
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(io.StringIO()):
            main(expand(m.group(2), tmp))
        printed = [r.rstrip() for r in buf.getvalue().splitlines()]
        pset = set(printed)
        for k in body:
            row = lines[k].rstrip()
            if not row.strip() or row in pset:
                continue
            # the printed line with the longest common prefix
            best = max(printed, key=lambda p, row=row: (len(os.path.commonprefix([p, row])),
                                                        difflib.SequenceMatcher(None, p, row).ratio()))
            print(f"{page.name}:{k+1}: {row!r}\n    -> {best!r}")
            lines[k] = best
            changed = True
        i = j + 1
    if changed:
        page.write_text("\n".join(lines))
