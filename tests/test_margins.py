"""Gain and phase margins against their definitions.

The gain margins are, by definition, the factors ``k`` on the loop ``L`` at which the closed
loop of ``k L`` (``1 + k L = 0``) first loses stability going up from ``k = 1`` and going down
from it.  Here they are found by brute force from the closed loop's poles, the eigenvalues of
``A - k B (1 + k D)^-1 C`` scanned in 0.05 dB steps of ``k`` and bisected (independently of
lvctrl's frequency-domain search), for every shipped design at 0, 27, 60 and 90 s and for 200
random loops: continuous, digital, negative and positive feedback, with and without direct
feedthrough.
"""

import dataclasses

import numpy as np
import pytest

from lvctrl.design._controllers import place_ppf, shipped_design
from lvctrl.design._files import Design
from lvctrl.design._frozen import loop_transfer, stability_margins
from lvctrl.design._margins import loop_margins, loop_matrices, margins_text
from lvctrl.design._parts import ActuatorSpec, IsolatorSpec, SensorSpec

SHIPPED = ["lqg_32hz", "lqg_32hz_scheduled", "pid_32hz", "pid_32hz_accelerometer", "pid_32hz_rocking",
           "ppf_thesis_32hz", "ppf_thesis_32hz_scheduled"]
SPAN_DB = 80.0  # the brute force looks for instability within +-80 dB of the loop's gain
STEP_DB = 0.05


def _unstable(a, b, c, d, dt, ks):
    """Whether the closed loop of ``k L`` is unstable, for each k (its poles, by eigenvalues)."""
    ks = np.atleast_1d(np.asarray(ks, dtype=float))
    den = 1.0 + ks * d[0, 0]
    sing = np.abs(den) < 1e-12
    den = np.where(sing, 1.0, den)
    p = np.linalg.eigvals(a[None] - (ks / den)[:, None, None] * (b @ c)[None])
    if dt:
        bad = np.max(np.abs(p), axis=1) > 1.0 + 1e-9
    else:
        bad = np.max(p.real, axis=1) > 1e-9 * np.maximum(1.0, np.max(np.abs(p), axis=1))
    return bad | sing


def brute_gain_margins(loop):
    """(upward dB, downward dB) of ``loop``: 20 log10 of the least k > 1 and of the greatest
    k < 1 whose closed loop is unstable (inf / -inf when none within SPAN_DB); None when the
    closed loop at k = 1 is itself unstable."""
    a, b, c, d, dt = loop_matrices(loop)
    if _unstable(a, b, c, d, dt, [1.0])[0]:
        return None
    out = []
    for sign in (1.0, -1.0):
        db = sign * np.arange(STEP_DB, SPAN_DB, STEP_DB)
        bad = _unstable(a, b, c, d, dt, 10 ** (db / 20))
        if not bad.any():
            out.append(sign * np.inf)
            continue
        i = int(np.argmax(bad))
        lo, hi = (db[i - 1] if i else 0.0), db[i]
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            if _unstable(a, b, c, d, dt, [10 ** (mid / 20)])[0]:
                hi = mid
            else:
                lo = mid
        out.append(hi)
    return tuple(out)


def _agree(m, brute):
    """lvctrl's margins against the brute force's, within 0.1 dB (beyond SPAN_DB: both beyond)."""
    for mine, theirs in ((m["gain_margin_db"], brute[0]), (m["gain_reduction_margin_db"], brute[1])):
        if abs(theirs) == np.inf:
            assert not abs(mine) < SPAN_DB - 0.1, (mine, theirs)
        else:
            assert mine == pytest.approx(theirs, abs=0.1), (mine, theirs)


def _nb_ppf():
    """The design notebook's PPF: lv1 and isolator filters (gain 0.2, damping 0.15) on the stroke
    of a 32 Hz isolator at 27 s."""
    passive = Design(name="nb_passive_32hz", description="passive 32 Hz", design_time_s=27.0,
                     isolator=IsolatorSpec(32.0, 0.01), sensor=SensorSpec("payload_position"),
                     actuator=ActuatorSpec(6000.0), controller_type="none")
    spec = place_ppf(passive, ("lv1", "isolator"), gain=0.2, damping_ratio=0.15)
    return dataclasses.replace(passive, name="nb_ppf_32hz", sensor=SensorSpec("stroke"),
                               controller_type="ppf", controller=spec)


def test_a_ppf_on_the_stroke_has_its_gain_margin_at_dc():
    # |L(0)| = 0.4 with L(0) real and negative (positive position feedback): the closed loop of
    # k L loses a real pole through s = 0 at k = 1 / 0.4 = 2.5, 20 log10(2.5) = 7.96 dB
    d = _nb_ppf()
    loop = loop_transfer(d)
    a, b, c, dd, _ = loop_matrices(loop)
    dc = float((dd - c @ np.linalg.solve(a, b))[0, 0])
    assert dc == pytest.approx(-0.4, rel=1e-6)
    m = stability_margins(d)
    assert m["gain_margin_db"] == pytest.approx(20 * np.log10(2.5), abs=0.01)
    assert m["phase_crossover_hz"] == 0.0
    assert brute_gain_margins(loop)[0] == pytest.approx(m["gain_margin_db"], abs=0.01)
    assert "gain 7.96 dB (at DC)" in margins_text(m)


@pytest.mark.parametrize("name", SHIPPED)
def test_every_shipped_designs_margins_are_the_poles(name):
    d = shipped_design(name)
    axes = ["axial"] + (["lateral"] if d.lateral is not None else [])
    for axis in axes:
        for t in (0.0, 27.0, 60.0, 90.0):
            brute = brute_gain_margins(loop_transfer(d, t, axis=axis))
            assert brute is not None, f"{name} {axis} at {t} s: the closed loop is unstable"
            _agree(stability_margins(d, t, axis=axis), brute)


def _random_loop(rng, kind):
    """A random SISO loop: 1-3 lightly damped modes (0.5-150 Hz) of a structure and a controller
    (a PPF, a lead-lag or one with an unstable pole), negative or positive feedback, continuous
    or sampled at 400 Hz (with a unit delay sometimes), scaled to a gain whose closed loop is
    stable."""
    import control

    s = control.tf("s")
    plant = 0
    for _ in range(rng.integers(1, 4)):
        w = 2 * np.pi * 10 ** rng.uniform(np.log10(0.5), np.log10(150.0))
        z = 10 ** rng.uniform(-2.3, -0.5)
        num = [rng.normal(), rng.normal() * w] if rng.random() < 0.5 else [rng.normal() * w * w]
        plant = plant + control.tf(num, [1.0, 2 * z * w, w * w])
    if rng.random() < 0.3:
        plant = plant + rng.normal() * 0.1  # direct feedthrough (an accelerometer's)
    wc = 2 * np.pi * 10 ** rng.uniform(0.0, 2.0)
    pick = rng.random()
    if pick < 0.4:  # PPF-like: a second-order filter
        zc = rng.uniform(0.05, 0.5)
        ctrl = wc * wc / (s * s + 2 * zc * wc * s + wc * wc)
    elif pick < 0.7:  # an unstable controller pole: too little gain destabilises (a downward margin)
        ctrl = (s / wc + 1) / (s / (wc * rng.uniform(0.05, 0.5)) - 1)
    else:  # lead-lag
        ctrl = (s / wc + 1) / (s / (wc * rng.uniform(2, 10)) + 1) * rng.uniform(0.2, 5)
    sign = 1.0 if rng.random() < 0.5 else -1.0  # -1: positive feedback
    loop = control.ss(sign * plant * ctrl)
    if kind == "digital":
        loop = control.c2d(loop, 1 / 400, "zoh")
        if rng.random() < 0.5:
            loop = control.series(loop, control.ss([[0.0]], [[1.0]], [[1.0]], [[0.0]], 1 / 400))
    a, b, c, d, dt = loop_matrices(loop)
    gains = 10 ** rng.uniform(-3, 3, 60)
    stable = gains[~_unstable(a, b, c, d, dt, gains)]  # gains at which the closed loop is stable
    if not stable.size:
        return None
    g = stable[0]
    return control.ss(a, b, g * c, g * d, *([dt] if dt else []))


@pytest.mark.slow  # over 3 s: hundreds of random loops
def test_random_loops_margins_are_the_poles():
    rng = np.random.default_rng(20261224)
    seen = {"up": 0, "down": 0, "dc": 0, "nyquist": 0}
    for kind in ("continuous", "digital"):
        n = 0
        while n < 100:
            loop = _random_loop(rng, kind)
            if loop is None:
                continue
            n += 1
            brute = brute_gain_margins(loop)
            m = loop_margins(loop, (0.0, 1e6))
            _agree(m, brute)
            seen["up"] += bool(np.isfinite(brute[0]))
            seen["down"] += bool(np.isfinite(brute[1]))
            seen["dc"] += m["phase_crossover_hz"] == 0.0
            seen["nyquist"] += m["phase_crossover_hz"] == 200.0
    # the sample exercises both margins and the ends of the frequency axis
    assert seen["up"] > 60 and seen["down"] > 10 and seen["dc"] > 10 and seen["nyquist"] > 3, seen


def test_the_ppfs_dc_margin_reaches_the_bode_figure_the_robustness_and_the_tuner(tmp_path):
    from lvctrl.design._analysis import robustness
    from lvctrl.plotting import plot_bode
    from lvctrl.studies._space import parse_objective
    from lvctrl.studies._tune import evaluate

    d = _nb_ppf()
    m = stability_margins(d)
    fig = plot_bode(loop_transfer(d), margins=m)
    texts = [t.get_text() for ax in fig.axes for t in ax.texts]
    assert any(t.startswith("gain margin 8.0 dB at DC") for t in texts), texts
    # the robustness scan flags it against a 10 dB requirement, not against 6 dB
    assert [r.flag for r in robustness(d, [27.0], min_gain_margin_db=10.0)] == ["LOW MARGIN"]
    assert [r.flag for r in robustness(d, [27.0], min_gain_margin_db=6.0)] == [""]
    # the tuner refuses it before any flight under --min-gain-margin-db 10 (7.96 < 10)
    cand = evaluate(d, {}, objective=parse_objective("payload_p95"), constraints={"min_gain_margin_db": 10.0},
                    seeds=[0], span_s=(20.0, 30.0), lateral=False)
    assert not cand.feasible and cand.violations == ("min_gain_margin_db 7.959 < 10",)


def test_a_gain_reduction_margin_counts_in_the_robustness_flag():
    # 2 (s / 10 + 1) / (s / 2 - 1): an unstable controller pole that only enough gain holds:
    # the closed loop of k L is unstable for k < 1/2, a gain reduction margin of -6.02 dB at DC
    import control

    loop = control.tf([2 / 10, 2], [1 / 2, -1])
    m = loop_margins(loop)
    assert m["gain_reduction_margin_db"] == pytest.approx(-20 * np.log10(2), abs=1e-6)
    assert m["reduction_crossover_hz"] == 0.0 and m["gain_margin_db"] == np.inf
    assert brute_gain_margins(control.ss(loop))[1] == pytest.approx(m["gain_reduction_margin_db"], abs=0.01)
    assert "gain reduction -6.02 dB (at DC)" in margins_text(m)
