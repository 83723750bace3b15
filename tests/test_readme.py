"""The README states what the code prints: its printed examples are re-run and compared.

Each block below is a README code block printed by a command the README names; the
test runs the command and checks every line of the block appears in its output (the
README may leave lines out, not change them).  The verification table is checked cell
by cell against ``lvctrl.verify`` on the default span and seed.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import lvctrl
from lvctrl.cli import main

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def _block_after(marker: str) -> list[str]:
    """The lines of the first fenced block after the README line containing ``marker``."""
    at = README.index(marker)
    start = README.index("```", at)
    start = README.index("\n", start) + 1
    end = README.index("```", start)
    return [line.rstrip() for line in README[start:end].splitlines() if line.strip()]


@pytest.mark.parametrize("marker, argv", [
    ("`lvctrl modes --step 10` (default vehicle", ["modes", "--step", "10"]),
    ("(`lvctrl modes --isolator-hz 29 --crossings`)", ["modes", "--isolator-hz", "29", "--crossings"]),
    ("scale at any t. `lvctrl flight`:", ["flight"]),
    ("the flight. `lvctrl design designs/pid_32hz.toml`:", ["design", str(ROOT / "designs" / "pid_32hz.toml")]),
])
def test_printed_blocks_are_what_the_commands_print(marker, argv, capsys):
    expected = _block_after(marker)
    assert len(expected) >= 3
    assert main(argv) == 0
    out = [line.rstrip() for line in capsys.readouterr().out.splitlines()]
    missing = [line for line in expected if line not in out]
    assert not missing, f"README lines not printed by lvctrl {' '.join(argv)}: {missing}"


def test_verification_table_is_what_verify_gives():
    rows = re.findall(r"^\| `(\w+)` \| ([\d.]+) \| ([^|]+) \| ([\d.]+) \| ([^|]+) \| ([\d.]+) \| (\d+) \|$",
                      README, flags=re.M)
    assert {r[0] for r in rows} >= {"baseline", "passive_30hz", "ppf_thesis_32hz", "pid_32hz", "lqg_32hz"}
    for name, pay, pay_ch, sub, sub_ch, stroke_mm, force_n in rows:
        r = lvctrl.verify(ROOT / "designs" / f"{name}.toml", lateral=False)
        assert f"{r.payload_rms_g:.4f}" == pay, name
        assert f"{r.sub_rms_g:.4f}" == sub, name
        for text, value in ((pay_ch, r.payload_change_vs_baseline_pct),
                            (sub_ch, r.sub_change_vs_baseline_pct)):
            shown = float(text.replace("%", "").strip())
            assert abs(shown - value) <= 0.05 + 1e-9, (name, text, value)
        assert f"{1e3 * r.peak_stroke_m:.2f}" == stroke_mm, name
        assert f"{r.actuator_rms_n:.0f}" == force_n, name
