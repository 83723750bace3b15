"""The README and the user guide state what the code prints: every block is re-run.

Each fenced block of output and each table of numbers in ``README.md``, ``docs/index.md``,
``docs/guide/*.md`` and ``docs/lateral.md`` is preceded by a marker comment naming where
it comes from, and this file re-runs it:

- ``<!-- lvctrl: ARGS -->``: the command ``lvctrl ARGS`` (run in the repository, globs
  expanded, ``{tmp}`` a temporary folder for the files it writes); every line of the block
  must be a line it prints (a block may leave lines out, not change them);
- ``<!-- python: EXPR -->`` and ``<!-- table: NAME -->``: an expression or a generator
  below whose text must contain every line;
- ``<!-- verify-table: ... -->``: the verification table, cell by cell against
  ``lvctrl.verify`` on the default span and seed;
- ``<!-- notebook: NAME -->``: lines the notebook prints (``tests/test_notebook.py``
  checks them when it executes the notebook);
- ``<!-- benchmark: PATH -->``: a benchmark's printout, timings that differ from run to
  run; only the benchmark's existence is checked here;
- ``<!-- inputs: FILES -->``: a table describing input files (each file named must exist).

``docs/reproduction.md`` is not here: it is the printout of ``lvctrl reproduce`` itself.
A new block or table of numbers without a marker fails :func:`test_every_block_is_marked`.
"""

from __future__ import annotations

import glob
import re
import shlex
from pathlib import Path

import numpy as np
import pytest

import lvctrl
from lvctrl._cli import main

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", ROOT / "docs" / "index.md", ROOT / "docs" / "lateral.md",
         *sorted((ROOT / "docs" / "guide").glob("*.md"))]
MARKER = re.compile(r"^<!-- (lvctrl|python|table|verify-table|notebook|benchmark|inputs): ?(.*?) -->$")


def blocks(page: Path) -> list[tuple[str, str, list[str], int]]:
    """(kind, argument, lines, line number) of every marked block or table of a page."""
    lines = page.read_text().splitlines()
    out = []
    for i, line in enumerate(lines):
        m = MARKER.match(line.strip())
        if not m:
            continue
        body, j = [], i + 1
        if lines[j].startswith("```"):
            j += 1
            while not lines[j].startswith("```"):
                body.append(lines[j].rstrip())
                j += 1
        else:
            while j < len(lines) and lines[j].startswith("|"):
                body.append(lines[j].rstrip())
                j += 1
        out.append((m.group(1), m.group(2), [b for b in body if b.strip()], i + 1))
    return out


ALL = [(page, *b) for page in PAGES for b in blocks(page)]


def _id(case) -> str:
    page, kind, arg, _, line = case
    return f"{page.relative_to(ROOT)}:{line}:{kind}"


def test_every_block_is_marked():
    # an unmarked block of output (a bare fence) or a table with a decimal number would be
    # a number no test re-runs
    for page in PAGES:
        lines = page.read_text().splitlines()
        fence, previous = False, ""
        for n, line in enumerate(lines, 1):
            if line.startswith("```"):
                if not fence and line.strip() == "```":
                    assert MARKER.match(previous.strip()), f"{page.name}:{n}: a block without a marker"
                fence = not fence
            elif not fence and line.startswith("|") and not previous.startswith("|") and not MARKER.match(
                    previous.strip()):
                table = []
                for t in lines[n - 1:]:
                    if not t.startswith("|"):
                        break
                    table.append(t)
                numbers = any(re.search(r"\d\.\d", t) for t in table[:1] + table[2:])
                assert not numbers, f"{page.name}:{n}: a table of numbers without a marker"
            previous = line
    assert len(ALL) >= 20


def _expand(args: str) -> list[str]:
    out = []
    for token in shlex.split(args):
        out += sorted(glob.glob(token)) if "*" in token else [token]
    return out


@pytest.mark.slow
@pytest.mark.parametrize("case", [c for c in ALL if c[1] == "lvctrl"], ids=_id)
def test_printed_blocks_are_what_the_commands_print(case, capsys, monkeypatch, tmp_path):
    page, _, args, expected, line = case
    monkeypatch.chdir(ROOT)
    assert expected, f"{page.name}:{line}: an empty block"
    # {tmp}: where a command that writes files writes them here (the page shows out/)
    assert main(_expand(args.replace("{tmp}", str(tmp_path)))) == 0
    out = {row.rstrip() for row in capsys.readouterr().out.splitlines()}
    missing = [row for row in expected if row not in out]
    assert not missing, f"{page.name}:{line}: lines lvctrl {args} does not print: {missing}"


def _lateral_modes_table() -> str:
    # docs/lateral.md "Frozen modes": the rocking (isolator-labelled) mode at 0, 27 and 85 s
    # under both readings of Eq. 16, and its ratio to the axial isolator at 0 s
    rows = []
    for iso_hz, name in ((13.2, "13.2 Hz"), (25.0, "25 Hz"), (30.0, "30 Hz"), (40.0, "40 Hz"),
                         (200.0, "200 Hz (hard mount)")):
        f = {}
        for reading in ("ring", "thesis"):
            h = lvctrl.modes([0.0, 27.0, 85.0], isolator_hz=iso_hz, axis="lateral", reading=reading)
            f[reading] = h.freq_hz[:, list(h.labels).index("isolator")]
        rows.append(f"| {name} | {' / '.join(f'{x:.2f}' for x in f['ring'])} Hz | {f['ring'][0] / iso_hz:.2f} | "
                    f"{' / '.join(f'{x:.2f}' for x in f['thesis'])} Hz |")
    return "\n".join(rows)


def _lateral_designs_table() -> str:
    # docs/lateral.md "On the flight": each design's lateral summary, 0-90 s, seed 0
    rows = []
    for name in ("baseline", "passive_30hz", "pid_32hz", "pid_32hz_rocking"):
        lat = lvctrl.verify(ROOT / "designs" / f"{name}.toml").lateral
        rows.append(f"| `{name}` | {1e3 * lat.peak_payload_top_m:.3f} | {np.degrees(lat.peak_rocking_rad):.4f} | "
                    f"{lat.payload_lateral_rms_g:.3f} | {lat.floor.lateral_min_hz:.2f} |")
    return "\n".join(rows)


def _launch_example_table() -> str:
    # docs/guide/launch.md: the rideshare example hard-mounted, passive and hybrid, through the
    # mission's environments (exact random response, sine steady state, shock, rattle space)
    ex = ROOT / "docs" / "examples"
    rows = []
    for name in (None, "rideshare_passive", "rideshare_hybrid"):
        r = lvctrl.launch(None if name is None else ex / f"{name}.toml", ex / "rideshare_mission.toml",
                          vehicle=ex / "rideshare_180kg.toml", loads="falcon9", n_seeds=0, sweep=False)
        ra, sa, sh = r.random["axial"], r.sine["axial"], r.shock["axial"]
        left = min((c.rattle_left_m for c in r.static), default=None)
        f = r.fundamentals_hz
        rows.append(f"| {name or 'hard mount'} | {ra.exact_grms['payload']:.3f} | {ra.exact_grms['sub']:.3f} | "
                    f"{ra.reduction[0]['ratio']:.3f} | {sa.peak_g:.3f} | {sa.reduction[0]['ratio']:.3f} | "
                    f"{sh.reduction[0]['ratio']:.3f} | {'n/a' if left is None else f'{1e3 * left:.2f}'} | "
                    f"{f['axial']:.2f} | {f['lateral']:.2f} |".replace("| nan |", "| n/a |"))
    return "\n".join(rows)


TABLES = {"lateral_modes": _lateral_modes_table, "lateral_designs": _lateral_designs_table,
          "launch_example": _launch_example_table}


@pytest.mark.slow
@pytest.mark.parametrize("case", [c for c in ALL if c[1] in ("python", "table")], ids=_id)
def test_computed_blocks_are_what_the_code_gives(case):
    page, kind, arg, expected, line = case
    if kind == "table":
        text = TABLES[arg]()
    else:
        from lvctrl.studies._ndof import ndof_study, render_ndof

        text = eval(arg, {"lvctrl": lvctrl, "ndof_study": ndof_study, "render_ndof": render_ndof})
    got = {row.rstrip() for row in text.splitlines()}
    rows = [row for row in expected if not set(row) <= set("|-")]
    if kind == "table":
        rows = rows[1:]  # the header is the page's words; the generators give the rows
    missing = [row for row in rows if row not in got]
    assert not missing, f"{page.name}:{line}: lines {arg} does not give: {missing}"


def test_verification_table_is_what_verify_gives():
    (case,) = [c for c in ALL if c[1] == "verify-table"]
    rows = [re.match(r"^\| `(\w+)` \| ([\d.]+) \| ([^|]+) \| ([\d.]+) \| ([^|]+) \| ([\d.]+) \| (\d+) \|$", r)
            for r in case[3][2:]]
    assert all(rows) and {r.group(1) for r in rows} >= {"baseline", "passive_30hz", "ppf_thesis_32hz", "pid_32hz",
                                                       "lqg_32hz"}
    for m in rows:
        name, pay, pay_ch, sub, sub_ch, stroke_mm, force_n = m.groups()
        r = lvctrl.verify(ROOT / "designs" / f"{name}.toml", lateral=False)
        assert f"{r.payload_rms_g:.4f}" == pay, name
        assert f"{r.sub_rms_g:.4f}" == sub, name
        for text, value in ((pay_ch, r.payload_change_vs_baseline_pct),
                            (sub_ch, r.sub_change_vs_baseline_pct)):
            shown = float(text.replace("%", "").strip())
            assert abs(shown - value) <= 0.05 + 1e-9, (name, text, value)
        assert f"{1e3 * r.peak_stroke_m:.2f}" == stroke_mm, name
        assert f"{r.actuator_rms_n:.0f}" == force_n, name


def test_benchmarks_and_notebooks_named_exist():
    for page, kind, arg, _, line in ALL:
        if kind == "benchmark":
            assert (ROOT / arg).is_file(), f"{page.name}:{line}: no {arg}"
        if kind == "inputs":
            assert all((ROOT / f).is_file() for f in glob.glob(str(ROOT / arg))), arg
            assert glob.glob(str(ROOT / arg)), f"{page.name}:{line}: no {arg}"
        if kind == "notebook":
            assert (ROOT / "notebooks" / arg).is_file(), f"{page.name}:{line}: no notebook {arg}"


def notebook_lines(name: str) -> list[str]:
    """The lines the pages quote from notebook ``name`` (for tests/test_notebook.py)."""
    return [row for page, kind, arg, body, _ in ALL if kind == "notebook" and arg == name for row in body]


def test_the_setup_commands_open_the_readme():
    # the brief: the README opens with exactly two set-up commands; .ci/run runs the second
    text = (ROOT / "README.md").read_text()
    head = text.split("```")[1].splitlines()[1:]
    assert len([h for h in head if h.strip()]) == 2
    assert "pip install" in head[0] and "lvctrl verify" in head[0]
    assert "pip install" in head[1] and "pytest" in head[1]
    # as a user types them: no flag only CI (as root) needs, and no path outside the clone
    assert not any("root-user-action" in h for h in head) and "../" not in text
    assert len(text.splitlines()) <= 250


def test_each_wing_page_lists_the_wing_vocabulary():
    # issue 23: the API reference opens each wing with its names (from lvctrl.<wing> import ...)
    import importlib

    for wing in ("model", "flight", "design", "sim", "studies"):
        page = (ROOT / "docs" / "api" / f"{wing}.rst").read_text()
        names = importlib.import_module(f"lvctrl.{wing}").__all__
        missing = [n for n in names if f"`{n} <lvctrl.{wing}." not in page]
        assert not missing, f"docs/api/{wing}.rst does not list {missing}"


def test_the_api_documents_the_face_and_the_implementation_reference_the_rest():
    # issue 23: the documented API is the face (each wing's vocabulary, in full on its page);
    # every other module is in the implementation reference (docs/internals/), none left out
    import importlib
    import pkgutil
    import re

    for wing in ("model", "flight", "design", "sim", "studies"):
        page = (ROOT / "docs" / "api" / f"{wing}.rst").read_text()
        mod = importlib.import_module(f"lvctrl.{wing}")
        for name in mod.__all__:
            module, attr = mod._NAMES[name]  # noqa: SLF001 - the wing's own table of its names
            assert f":: lvctrl.{wing}.{module}.{attr}\n   :no-index:" in page, f"{wing}.rst: {name}"
        assert "automodule:: lvctrl." + wing + "." not in page  # its modules are internals
    text = "".join(p.read_text() for p in (ROOT / "docs").rglob("*.rst"))
    documented = set(re.findall(r"automodule:: (\S+)", text))
    modules = {m.name for m in pkgutil.walk_packages(lvctrl.__path__, "lvctrl.")} - {"lvctrl.sim._engine._holds"}
    assert len(modules) > 70 and not modules - documented, sorted(modules - documented)


def test_the_top_level_page_lists_every_top_level_name():
    # issue 36: the verbs live at the top only; its page lists and documents each of them
    page = (ROOT / "docs" / "api" / "top.rst").read_text()
    names = [n for n in lvctrl.__all__ if n != "__version__" and lvctrl._PUBLIC[n][1] is not None]  # noqa: SLF001
    assert len(names) >= 15
    for name in names:
        module, attr = lvctrl._PUBLIC[name]  # noqa: SLF001 - the top level's own table of its names
        assert f"`{name} <lvctrl.{module}.{attr}>`" in page and f":: lvctrl.{module}.{attr}\n   :no-index:" in page
