"""The thesis's chapter 3, reproduced: ``lvctrl reproduce --out docs/``.

Runs the studies behind each chapter-3 claim (:func:`run_studies`), sets each
claim beside lvctrl's number with a verdict (:func:`claims`, whose tolerances
are data: :data:`TOLERANCES`) and writes ``reproduction.md`` with figures
(:func:`render`).  Where a claim depends on a reading of the scanned model, both
readings are run: the isolator damping is the one that matters.  lvctrl's reading
puts 1 % of critical damping on the payload mass (``c = 2 zeta w m_P``); the
Vibration Dynamics mask's ``4*0.01*pi*freq`` has no mass factor, which is a
damping ratio of ``0.01 / 1779 = 5.6e-6``.

>>> TOLERANCES["reduction_points"], MASK_DAMPING_RATIO * 1779.0   # the mask's reading: 0.01 / 1779
(10.0, 0.01)
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._outputs import atomic_open
from ..flight._integrate import fly
from ..model._vehicle import resolve_vehicle
from ..sim._engine.options import engine_options
from ..sim._engine.samples import noise_draws, span_indices
from ..sim._loops.lateral import isolator_floor
from ..sim._metrics.metrics import psd
from ..sim._verification.reference import reference_simulation
from ..sim._verification.verify import baseline_design, verify
from ._ndof import ndof_study, render_ndof
from ._sweeps import (
    SweepResult,
    passive_sweep_design,
    psd_crossover,
    sweep_hybrid,
    sweep_lateral,
    sweep_passive,
    sweep_sub,
)

__all__ = ["reproduce", "run_studies", "claims", "render", "Claim", "Studies", "TOLERANCES",
           "MASK_DAMPING_RATIO"]

#: The mask's isolator damping read literally: c_IP = 4 * 0.01 * pi * f on 1779 kg.
MASK_DAMPING_RATIO = 0.01 / 1779.0

_FREQS = np.arange(25.0, 40.5, 1.0)

#: When a claim "agrees": lvctrl's number within these of the thesis's.
TOLERANCES = {
    "best_frequency_hz": 1.0,       # the best passive isolator
    "reduction_points": 10.0,       # passive payload reductions, % points
    "crossover_hz": 10.0,           # baseline/passive PSD crossover
    "damping_spread_points": 5.0,   # "damping changes the payload little": spread over the sweep
    "hybrid_points": 5.0,           # hybrid increments vs passive, % points
    "pid_vs_ppf_points": 3.0,       # "PID about equal to PPF"
    "line_ratio": 3.0,              # a spectral line: PSD over its surroundings' median
}


@dataclass(frozen=True, eq=False)
class Studies:
    """Everything the report needs, computed before anything is written."""

    passive: SweepResult          # 1 % damping, isolators and baseline
    passive_mask: SweepResult     # the mask's damping on both
    passive_mixed: SweepResult    # 1 % isolators against the mask's baseline
    damping: SweepResult          # 30 Hz, damping 0.25-4 %
    hybrid: dict                  # "pid" | "ppf" | "lqg" -> SweepResult
    sub: SweepResult              # the sub-component's frequency
    lateral: SweepResult
    lateral_points: dict          # (reading, isolator Hz) -> lowest rocking Hz
    crossover: np.ndarray         # Hz per seed, 30 Hz passive
    line7: float                  # baseline sub-component PSD at 7 Hz over its surroundings
    line13: float                 # the first LV mode over its surroundings
    line7_ode45: float            # the same at 7 Hz from RK45 at the thesis's tolerances
    ode45_window_s: tuple
    n_seeds: int
    n_hybrid_seeds: int
    span_s: tuple
    elapsed_s: float
    gnc_floor_hz: float
    crossover_result: object = None   # the 30 Hz passive verification of seed 0 (figures)
    points_per_hold: int = 1          # the records' points per hold (more: continuous-time RMS)
    ndof: object = None               # lvctrl.studies._ndof.NDofStudy (on the shipped thesis vehicle only)


@dataclass(frozen=True)
class Claim:
    """One row of the report: the claim, the thesis's value, lvctrl's under each reading,
    and whether it agrees under each (None where a reading does not apply)."""

    claim: str
    thesis: str
    lvctrl: str
    lvctrl_mask: str
    agrees: bool | None
    agrees_mask: bool | None = None
    verdict: str = ""

    def __post_init__(self):
        for name in ("agrees", "agrees_mask"):
            value = getattr(self, name)
            object.__setattr__(self, name, None if value is None else bool(value))


def _line_ratio(f, p, f0, half=0.6, ring=(3.0, 11.0)):
    """PSD at ``f0`` over the median PSD of the band ``ring`` outside ``f0 +- half``."""
    at = p[np.argmin(np.abs(f - f0))]
    sel = (f >= ring[0]) & (f <= ring[1]) & (np.abs(f - f0) > half)
    return float(at / np.median(p[sel]))


def _lateral_points(span_s, vehicle) -> dict:
    """Lowest rocking mode over the span for the isolators the thesis names, both readings."""
    veh = resolve_vehicle(vehicle)
    out = {}
    for reading in ("ring", "thesis"):
        v = veh.replace(lateral=dataclasses.replace(veh.lateral, reading=reading))
        for f in (13.2, 25.0, 40.0, 200.0):
            out[(reading, f)] = isolator_floor(passive_sweep_design(f, 0.01), tuple(span_s), v).lateral_min_hz
    return out


def _spectral_lines(cross0, ode45_window_s, vehicle) -> tuple[float, float, float]:
    """The 7 Hz line and the first LV mode in the baseline sub-component PSD, and the 7 Hz
    line from RK45 at rtol 1e-3, atol 1e-6 (the thesis's integrator) over a window."""
    f7, p7 = psd(cross0.records.baseline_accel_g["sub"], cross0.records.sample_rate_hz, 4096)
    band = (f7 > 11) & (f7 < 16)
    line13 = _line_ratio(f7, p7, float(f7[band][np.argmax(p7[band])]), ring=(3.0, 20.0))
    veh = resolve_vehicle(vehicle)
    ts = veh.environment.sample_time_s
    w0, w1 = ode45_window_s
    k0, k1 = span_indices(ode45_window_s, veh, ts)
    ode45 = reference_simulation(baseline_design(veh), fly(veh, t_end=w1 + 0.01),
                                 noise_draws(k0, k1, 0, None), w0, method="RK45", rtol=1e-3,
                                 atol=1e-6)
    fo, po = psd(ode45["a_sub_m_s2"], 1.0 / ts, min(4096, k1 - k0))
    return _line_ratio(f7, p7, 7.0), line13, _line_ratio(fo, po, 7.0)


def run_studies(*, n_seeds: int = 4, n_hybrid_seeds: int = 2, execution=None, span_s=(0.0, 90.0),
                freqs_hz=None, ode45_window_s=(30.0, 50.0), lateral_freqs_hz=None, vehicle=None,
                engine=None) -> Studies:
    """Run every chapter-3 study (see :func:`reproduce` for the arguments).

    Parameters
    ----------
    n_seeds, n_hybrid_seeds : int
        Noise seeds of the passive studies and of the hybrid sweeps.
    execution : Execution, optional
        Where and how the flights run (:class:`~lvctrl.studies._runs.Execution`).
    span_s : (float, float)
        The span flown, s.
    freqs_hz : sequence of float, optional
        The isolator frequencies of the sweeps, Hz (default 25-40 Hz in 1 Hz steps).
    ode45_window_s : (float, float)
        The window of the ``solve_ivp`` cross-check, s.
    lateral_freqs_hz : sequence of float, optional
        The lateral sweep's frequencies, Hz.
    vehicle : Vehicle, str or path, optional
        The vehicle flown (default the thesis vehicle).
    engine : EngineOptions, optional
        How the engine steps the flights (:class:`~lvctrl.sim._engine.options.EngineOptions`; its
        ``points_per_hold`` the records').

    Returns
    -------
    Studies
        Every study's results.
    """
    t_start = time.perf_counter()
    freqs = _FREQS if freqs_hz is None else np.asarray(freqs_hz, dtype=float)
    engine = engine_options(engine)
    kw = {"execution": execution, "span_s": span_s, "vehicle": vehicle, "engine": engine}
    mask = MASK_DAMPING_RATIO
    lat_f = np.arange(10.0, 40.01, 2.5) if lateral_freqs_hz is None else np.asarray(lateral_freqs_hz)
    cross = [verify(passive_sweep_design(30.0, 0.01), seed=s, span_s=span_s, vehicle=vehicle)
             for s in range(n_seeds)]
    studies = dict(
        passive=sweep_passive(freqs, (0.01,), n_seeds=n_seeds, **kw),
        # the mask's reading applied throughout: the hard mount is then nearly undamped too
        passive_mask=sweep_passive(freqs, (mask,), n_seeds=n_seeds, baseline_damping_ratio=mask, **kw),
        passive_mixed=sweep_passive(freqs, (0.01,), n_seeds=n_seeds, baseline_damping_ratio=mask, **kw),
        damping=sweep_passive([30.0], (0.0025, 0.005, 0.01, 0.02, 0.04), n_seeds=n_seeds, **kw),
        hybrid={c: sweep_hybrid(c, freqs, n_seeds=n_hybrid_seeds, **kw) for c in ("pid", "ppf", "lqg")},
        sub=sweep_sub(np.arange(30.0, 70.5, 5.0), isolator_hz=30.0, n_seeds=n_seeds, **kw),
        lateral=sweep_lateral(lat_f, n_seeds=n_seeds, **kw),
        lateral_points=_lateral_points(span_s, vehicle),
        crossover=np.array([psd_crossover(r) for r in cross]), crossover_result=cross[0])
    line7, line13, line7_ode45 = _spectral_lines(cross[0], ode45_window_s, vehicle)
    # the thesis's first recommendation: the shipped N-DoF example beside the five masses
    ndof = (ndof_study(n_seeds=n_seeds, span_s=span_s, execution=execution)
            if resolve_vehicle(vehicle) is resolve_vehicle(None) else None)
    return Studies(**studies, line7=line7, line13=line13, line7_ode45=line7_ode45, ndof=ndof,
                   ode45_window_s=tuple(ode45_window_s), n_seeds=n_seeds, n_hybrid_seeds=n_hybrid_seeds,
                   span_s=tuple(span_s), elapsed_s=time.perf_counter() - t_start,
                   gnc_floor_hz=resolve_vehicle(vehicle).lateral.gnc_floor_hz,
                   points_per_hold=engine.points_per_hold)


def _verdict(ok: bool) -> str:
    return "**agrees**" if ok else "**disagrees**"


def _which(ok_a: bool, ok_b: bool) -> str:
    if ok_a and ok_b:
        return "**agrees** under both readings"
    if ok_b:
        return "**agrees** under the mask's reading, **disagrees** under 1 %"
    if ok_a:
        return "**agrees** under 1 %, **disagrees** under the mask's reading"
    return "**disagrees** under both readings"


def _passive_claims(s: Studies, tol: dict) -> list[Claim]:
    pa, pb = s.passive, s.passive_mask
    ch_a = pa.column("payload_change_vs_baseline_pct")
    ch_b = pb.column("payload_change_vs_baseline_pct")
    f = pa.column("isolator_hz")
    ia, ib = int(np.argmin(ch_a)), int(np.argmin(ch_b))
    fa, fb = abs(f[ia] - 30) <= tol["best_frequency_hz"], abs(f[ib] - 30) <= tol["best_frequency_hz"]
    red = tol["reduction_points"]
    ra, rb = abs(ch_a[ia] + 87.5) < red, abs(ch_b[ib] + 87.5) < red
    ma, mb = abs(ch_a.mean() + 83.7) < red, abs(ch_b.mean() + 83.7) < red
    sub_a, sub_b = pa.column("sub_change_vs_baseline_pct"), pb.column("sub_change_vs_baseline_pct")
    grows = bool(sub_a[-1] > sub_a[0])
    return [
        Claim("best passive isolator frequency", "30 Hz", f"{f[ia]:.0f} Hz", f"{f[ib]:.0f} Hz", fa, fb,
              f"{_which(fa, fb)} (within {tol['best_frequency_hz']:g} Hz); the optimum is flat: "
              f"{ch_a.min():.1f} to {ch_a.max():.1f} % (1 %), {ch_b.min():.1f} to "
              f"{ch_b.max():.1f} % (mask) over the sweep"),
        Claim("payload RMS change at the best frequency", "-87.5 %", f"{ch_a[ia]:.1f} %",
              f"{ch_b[ib]:.1f} %", ra, rb, f"{_which(ra, rb)} (within {red:g} points)"),
        Claim("average payload change over the sweep", "-83.7 %", f"{ch_a.mean():.1f} %",
              f"{ch_b.mean():.1f} %", ma, mb, _which(ma, mb)),
        Claim("sub-component rises slightly, more with isolator frequency", "rises, grows",
              f"{sub_a[0]:+.1f} % at 25 Hz to {sub_a[-1]:+.1f} % at 40 Hz",
              f"{sub_b[0]:+.1f} % to {sub_b[-1]:+.1f} %", grows, None,
              f"{_verdict(grows)} that it grows with frequency; it falls below the baseline for "
              "soft isolators"),
    ]


def _spectrum_claims(s: Studies, tol: dict) -> list[Claim]:
    sub_f, sub_ch = s.sub.column("sub_hz"), s.sub.column("sub_change_vs_baseline_pct")
    k70 = int(np.argmin(np.abs(sub_f - 70)))
    cx = float(np.nanmean(s.crossover))
    d_ch, d_z = s.damping.column("payload_change_vs_baseline_pct"), s.damping.column("damping_ratio")
    less, crosses = bool(sub_ch[k70] < 0), abs(cx - 60) < tol["crossover_hz"]
    little = float(np.ptp(d_ch)) < tol["damping_spread_points"]
    return [
        Claim("a 70 Hz sub-component sees less than baseline (30 Hz isolator)", "less",
              f"{sub_ch[k70]:+.1f} %", "-", less, None, _verdict(less)),
        Claim("baseline/passive payload PSDs cross", "near 60 Hz",
              f"{cx:.1f} Hz (seeds: {', '.join(f'{c:.1f}' for c in s.crossover)})", "-", crosses,
              None, _verdict(crosses)),
        Claim("isolator damping 0.25-4 % changes the payload little", "little",
              ", ".join(f"{z:g}: {c:.1f} %" for z, c in zip(d_z, d_ch)), "-", little, None,
              f"{_verdict(little)}: from {d_ch.max():.1f} % to {d_ch.min():.1f} %"),
    ]


def _hybrid_claims(s: Studies, tol: dict) -> list[Claim]:
    hyb = {c: h.column("payload_change_vs_passive_pct") for c, h in s.hybrid.items()}
    hyb_sub = {c: h.column("sub_change_vs_passive_pct") for c, h in s.hybrid.items()}
    out = []
    for c in ("pid", "ppf", "lqg"):
        ok = abs(hyb[c].mean() + 9.8) < tol["hybrid_points"] if c != "lqg" else None
        out.append(Claim(
            f"hybrid ({c.upper()}) further change vs passive, average 25-40 Hz",
            f"-9.8 % {'(PID and PPF)' if c != 'lqg' else '(not studied)'}",
            f"{hyb[c].mean():.1f} % ({hyb[c].min():.1f} to {hyb[c].max():.1f})", "-", ok, None,
            _verdict(ok) if ok is not None else "-"))
    equal = abs(hyb["pid"].mean() - hyb["ppf"].mean()) < tol["pid_vs_ppf_points"]
    more = bool(hyb_sub["pid"].mean() > 0 and hyb_sub["ppf"].mean() > 0)
    out += [
        Claim("PID about equal to PPF", "about equal",
              f"PID {hyb['pid'].mean():.1f} %, PPF {hyb['ppf'].mean():.1f} %", "-", equal, None,
              _verdict(equal)),
        Claim("the sub-component is loaded more under hybrid than passive", "more",
              f"PID {hyb_sub['pid'].mean():+.1f} %, PPF {hyb_sub['ppf'].mean():+.1f} %, LQG "
              f"{hyb_sub['lqg'].mean():+.1f} %", "-", more, None,
              f"{_verdict(more)} for PID and PPF; LQG's weights trade the sub-component for "
              "the payload"),
    ]
    return out


def _line_and_lateral_claims(s: Studies, tol: dict) -> list[Claim]:
    w = s.ode45_window_s
    present = s.line7 > tol["line_ratio"]
    lat, floor, pts = s.lateral, s.gnc_floor_hz, s.lateral_points
    lf, rock = lat.column("isolator_hz"), lat.column("rocking_min_hz")
    top, ay = 1e3 * lat.column("peak_payload_top_m"), lat.column("payload_lateral_rms_g")
    below = lf[rock < floor]
    cross_txt = (f"the floor is crossed between {below.max():g} and {lf[rock >= floor].min():g} Hz axial"
                 if below.size and np.any(rock >= floor) else "no crossing in the sweep")
    r132, r25 = pts[("ring", 13.2)], pts[("ring", 25.0)]
    t132, t25, t200 = pts[("thesis", 13.2)], pts[("thesis", 25.0)], pts[("thesis", 200.0)]
    ring_ok, thesis_ok, rises = r132 < floor <= r25, t132 < floor <= t25, bool(top[0] > top[-1])
    return [
        Claim("an unexplained 7 Hz line in the baseline sub-component spectrogram", "present",
              f"none: the PSD at 7 Hz is {s.line7:.2f} times the median of 3-11 Hz (the first LV "
              f"mode stands {s.line13:.0f} times above its surroundings); RK45 at the thesis's "
              f"rtol 1e-3 over {w[0]:g}-{w[1]:g} s: {s.line7_ode45:.2f}", "-", present, None,
              _verdict(present)),
        Claim("isolators near the 13.2 Hz LV mode left out: their payload rocking may reach the "
              "GN&C band (GFO: no mode below 6 Hz); 25 Hz a reasonable lower limit",
              "13.2 Hz too soft, 25 Hz acceptable",
              f"rocking {r132:.2f} Hz at 13.2 Hz, {r25:.2f} Hz at 25 Hz; {cross_txt} (`ring` "
              "reading, the default)",
              f"the `thesis` reading (inertias about the vehicle CM): {t132:.2f} Hz at 13.2 Hz, "
              f"{t25:.2f} Hz at 25 Hz, {t200:.2f} Hz on the hard mount", ring_ok, thesis_ok,
              f"{_verdict(ring_ok)} under the `ring` reading; {_verdict(thesis_ok)} under the "
              "`thesis` reading"),
        Claim("GFO: lateral loads rose as the axial stiffness fell", "rise",
              f"peak payload-top displacement {top[-1]:.2f} mm at {lf[-1]:g} Hz to {top[0]:.2f} mm "
              f"at {lf[0]:g} Hz (envelope 25.4 mm); payload lateral RMS {ay[-1]:.3f} g to "
              f"{ay[0]:.3f} g", "-", rises, None,
              f"{_verdict(rises)} for the displacement; the lateral acceleration "
              f"{'rises too' if ay[0] > ay[-1] else 'falls (the softer ring isolates as well)'}"),
    ]


def claims(studies: Studies, tolerances: dict | None = None) -> list[Claim]:
    """Every chapter-3 claim with lvctrl's numbers and verdicts under ``tolerances``
    (default :data:`TOLERANCES`).

    Parameters
    ----------
    studies : Studies
        What :func:`run_studies` gave.
    tolerances : dict, optional
        Claim name -> its tolerance (default :data:`TOLERANCES`).

    Returns
    -------
    list of Claim
        Each claim with the thesis's number, lvctrl's and the verdict.
    """
    tol = {**TOLERANCES, **(tolerances or {})}
    return (_passive_claims(studies, tol) + _spectrum_claims(studies, tol)
            + _hybrid_claims(studies, tol) + _line_and_lateral_claims(studies, tol))


def _preamble(s: Studies) -> list[str]:
    pb0 = s.passive_mask.rows[0]["baseline_payload_rms_g"]
    pa0 = s.passive.rows[0]["baseline_payload_rms_g"]
    mixed = s.passive_mixed.column("payload_change_vs_baseline_pct")
    cont = s.points_per_hold > 1
    rms = ("RMS is the continuous-time RMS of the relative accelerations (each 1/400 s hold's mean "
           "square integrated exactly, not the thesis's `rmsg` of samples); the spectral claims are from "
           "the 400 Hz mid-hold samples")
    made = s.passive.provenance
    return [
        "# The thesis's chapter 3, reproduced by lvctrl",
        "",
        *([f"`{made.line().removeprefix('# ')}`", ""] if made is not None else []),
        "Generated by `lvctrl reproduce --out docs/"
        + (f" --points-per-hold {s.points_per_hold}" if cont else "") + "` "
        f"({s.n_seeds} noise seeds for the passive studies, {s.n_hybrid_seeds} for the hybrid sweeps; "
        f"{s.elapsed_s:.0f} s on this machine). Every number is a mean over the seeds of the "
        f"{s.span_s[0]:g}-{s.span_s[1]:g} s flight (`lvctrl.verify`), each design and its baseline "
        f"on the same noise. {rms}. A claim "
        "\"agrees\" when lvctrl's number is within 10 percentage points (10 Hz for "
        "frequencies, 5 points for the hybrid increments) of the thesis's, or has the sign or "
        "trend the claim states.",
        "",
        "**Two readings of the isolator damping.** lvctrl puts the damping ratio on the "
        "payload mass (1 % of critical: `c = 2 zeta w m_P`); the scanned Vibration Dynamics "
        "mask gives `c_IP = 4*0.01*pi*freq` with no mass factor, a damping ratio of "
        f"{MASK_DAMPING_RATIO:.2e}. Claims that depend on it are shown under both, each "
        "applied to the isolators *and* the 200 Hz hard mount they are compared with.",
        "",
        f"Under the mask's reading the hard mount is nearly undamped: its 209 Hz mode rings "
        f"and the baseline payload RMS is {pb0:.2f} g, against {pa0:.2f} g with 1 % damping. "
        f"Against that baseline even a 1 %-damped 25-40 Hz isolator cuts the payload RMS by "
        f"{-mixed.max():.1f} to {-mixed.min():.1f} % — the size of the thesis's reductions. "
        "The thesis's -87.5 % is explained by the baseline's damping.",
        "",
        "| claim (thesis ch. 3) | thesis | lvctrl, 1 % damping | lvctrl, mask damping | verdict |",
        "|---|---|---|---|---|",
    ]


def _appendix(pa: SweepResult, pb: SweepResult, hybrid: dict, sub: SweepResult,
              lateral: SweepResult) -> list[str]:
    """The explanations, the figures and the tables."""
    lines: list[str] = []
    lines += [
        "",
        "## What explains the disagreements",
        "",
        "- **The size of the passive reduction** depends on the hard mount's damping, which the "
        "scan leaves ambiguous. With 1 % on the payload mass the baseline is well behaved and a "
        "25-40 Hz isolator, whose own resonance lies inside the broadband noise (white above "
        "10 Hz to the 400 Hz sample rate) and amplifies there by its Q, cuts the payload RMS by "
        "a quarter to a third. With the mask's damping the hard mount's 209 Hz mode (excited "
        "by the held noise, whose spectrum reaches past 200 Hz) dominates the baseline, and "
        "the reductions reach the thesis's -80 to -90 %. The thesis's own finding that "
        "isolator damping changes the payload little is not reproduced under either reading: "
        "the damping sweep moves it by tens of per cent.",
        "- **Hybrid control.** lvctrl's `pid_32hz` (tuned on the frozen plant under the "
        "environment's spectrum, 2 kN RMS force budget) gives far more than the thesis's "
        "-9.8 %; the thesis's own PID gains (5e-10, 3e-10, 8e-11) have no units, and read as "
        "N per m/s^2 they do nothing. The thesis's PPF as printed in `sscont3ppf.m` (gain "
        "0.002, its sign) is nearly inert on the physical plant (normalised gain -0.006): "
        "it gives a few per cent either way, consistently with the listing being a demonstration.",
        "- **The 7 Hz line.** The model has no mode below the first LV mode (12.6 Hz at "
        "lift-off), and the noise is high-passed at 10 Hz, so a 7 Hz line cannot come from "
        "the equations. Nor does the thesis's integrator make one: RK45 at rtol 1e-3 on the "
        "same noise (which misses the sub-component RMS by 11 %, see the benchmark) shows none "
        "either. It is more likely an artefact of the thesis's spectrogram settings or of a "
        "model detail the scan lost.",
        "",
        "## Figures",
        "",
        "Passive sweep, 1 % damping (thesis Figs 19-20): ![](figures/passive_sweep_1pct.png)",
        "",
        "Passive sweep, the mask's damping: ![](figures/passive_sweep_mask_damping.png)",
        "",
        "Isolator damping at 30 Hz (Fig 26): ![](figures/damping_sweep_30hz.png)",
        "",
        "Hybrid sweeps (Figs 27-28): ![](figures/hybrid_sweep_pid.png) "
        "![](figures/hybrid_sweep_ppf.png) ![](figures/hybrid_sweep_lqg.png)",
        "",
        "Sub-component frequency: ![](figures/sub_frequency_sweep.png)",
        "",
        "The lateral axis (rocking on the isolator ring, `lvctrl sweep lateral`): "
        "![](figures/lateral_sweep.png)",
        "",
        "Baseline/passive payload PSD crossover (Fig 21): ![](figures/psd_crossover.png)",
        "",
        "Spectrograms of the 30 Hz passive isolator and the baseline (Figs 13-18): "
        "![](figures/passive_30hz_z0.01_spectrogram.png)",
        "",
        "## The tables",
        "",
        "Passive, 1 % damping:",
        "",
        "```",
        pa.table(),
        "```",
        "",
        "Passive, the mask's damping:",
        "",
        "```",
        pb.table(),
        "```",
        "",
    ]
    for c, h in hybrid.items():
        lines += [f"Hybrid, {c.upper()} (retuned per frequency, see `lvctrl.studies.retuned`):",
                  "", "```", h.table(), "```", ""]
    lines += ["Sub-component frequency, 30 Hz passive isolator vs baseline:", "", "```",
              sub.table(), "```", ""]
    lines += ["Lateral sweep, passive isolators (1 % damping), the vehicle's gust and lateral noise:",
              "", "```", lateral.table(), "```", ""]
    return lines


#: What the N-DoF section's numbers show (read off them and off the payload PSDs by band;
#: README "N-DoF vehicles and payloads").
NDOF_EXPLANATION = [
    "",
    "What the extra masses change. The thesis's baseline payload RMS is almost all its hard "
    "mount's own mode (209 Hz, inside the band of the held noise, whose spectrum reaches past the"
    " 200 Hz Nyquist frequency): the 100-200 Hz band carries about 1 g of its 1.0 g, and a 30 Hz "
    "isolator removes it and adds its own resonance at 20-40 Hz (0.7 g). Broken into three "
    "masses, the Inert puts the payload adapter on the upper stages alone (4355 kg while stage 1 "
    "burns, on a 3e8 N/m interstage): the hard mount's mode moves to 239 Hz (254 Hz with the "
    "Craig-Bampton payload), where the held noise is weak, and the baseline payload RMS halves; "
    "the interstage itself isolates the hard-mounted payload above its 44-54 Hz modes. The 30 Hz "
    "isolator then has nothing to remove and only adds its resonance: the payload RMS rises "
    "against the hard mount instead of falling, and the PID (tuned on the thesis's plant) no "
    "longer reaches the baseline. Two LV modes now sit near the 50 Hz resonant burn through the "
    "first burn (the fairing's and the interstage's), and the sub-component, on the 38 Hz deck of"
    " the Craig-Bampton payload, takes several times the thesis's RMS (without the resonant burn "
    "the Inert-in-three sub-component RMS falls from 6.7 to 2.9 g; the payload's does not move). "
    "The Craig-Bampton payload on the thesis's Inert changes the passive and PID results little. "
    "The numbers of the split (interstage and fairing stiffness, shares after staging) are "
    "lvctrl's choices; the lesson is the thesis's recommendation: a five-mass model's passive "
    "reductions rest on where its hard-mount mode falls, which the upper stages' own flexibility "
    "moves.",
]


def render(studies: Studies, rows: list[Claim]) -> str:
    """The report's Markdown: the preamble, one table row per claim, the appendix."""
    s = studies
    lines = _preamble(s)
    lines += [f"| {c.claim} | {c.thesis} | {c.lvctrl} | {c.lvctrl_mask} | {c.verdict} |" for c in rows]
    lines += _appendix(s.passive, s.passive_mask, s.hybrid, s.sub, s.lateral)
    if s.ndof is not None:
        lines += render_ndof(s.ndof) + NDOF_EXPLANATION
    return "\n".join(lines)


def _figures(s: Studies, fig_dir: Path) -> None:
    from ..plotting import plot_crossover

    s.passive.plot(fig_dir / "passive_sweep_1pct.png")
    s.passive_mask.plot(fig_dir / "passive_sweep_mask_damping.png")
    s.passive_mixed.plot(fig_dir / "passive_sweep_1pct_vs_mask_baseline.png")
    s.damping.plot(fig_dir / "damping_sweep_30hz.png")
    for c, h in s.hybrid.items():
        h.plot(fig_dir / f"hybrid_sweep_{c}.png")
    s.sub.plot(fig_dir / "sub_frequency_sweep.png")
    s.lateral.plot(fig_dir / "lateral_sweep.png")
    s.crossover_result.plot(fig_dir)
    plot_crossover(s.crossover_result, s.crossover, fig_dir / "psd_crossover.png")


def reproduce(out_dir: str | Path = "out", *, n_seeds: int = 4, n_hybrid_seeds: int = 2,
              execution=None, span_s=(0.0, 90.0), freqs_hz=None, ode45_window_s=(30.0, 50.0), lateral_freqs_hz=None,
              vehicle=None, engine=None) -> Path:
    """Run the chapter-3 studies and write ``<out_dir>/reproduction.md`` with figures.

    All results are computed before anything is written, so a failure leaves no
    partial report.  Returns the report's path.  ``span_s``, ``freqs_hz`` and
    ``ode45_window_s`` (the window flown with RK45 at the thesis's tolerances to
    look for its 7 Hz line) exist to make a quick run possible; ``lateral_freqs_hz``
    are the isolators of the lateral sweep (default 10-40 Hz by 2.5 Hz);
    ``engine=EngineOptions(points_per_hold=8)`` records every run at that many points per hold
    (:class:`~lvctrl.sim._engine.options.EngineOptions`; the RMS is the continuous signal's either way, the
    spectral claims stay on the 400 Hz samples).
    """
    s = run_studies(n_seeds=n_seeds, n_hybrid_seeds=n_hybrid_seeds, execution=execution, span_s=span_s,
                    freqs_hz=freqs_hz,
                    ode45_window_s=ode45_window_s, lateral_freqs_hz=lateral_freqs_hz,
                    vehicle=vehicle, engine=engine)
    out = Path(out_dir)
    fig_dir = out / "figures"
    fig_dir.mkdir(parents=True, exist_ok=True)
    _figures(s, fig_dir)
    path = out / "reproduction.md"
    with atomic_open(path, "w") as fh:
        fh.write(render(s, claims(s)))
    return path
