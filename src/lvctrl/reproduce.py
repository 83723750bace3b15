"""The thesis's chapter 3, reproduced: ``lvctrl reproduce --out docs/``.

Runs the studies behind each chapter-3 claim and writes ``reproduction.md``
with figures, setting each claim beside lvctrl's number and saying whether it
agrees.  Where a claim depends on a reading of the scanned model, both readings
are run: the isolator damping is the one that matters.  lvctrl's reading puts
1 % of critical damping on the payload mass (``c = 2 zeta w m_P``); the
Vibration Dynamics mask's ``4*0.01*pi*freq`` has no mass factor, which is a
damping ratio of ``0.01 / 1779 = 5.6e-6``.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from .metrics import psd
from .studies import passive_design, sweep_hybrid, sweep_lateral, sweep_passive, sweep_sub
from .verify import verify

__all__ = ["reproduce", "MASK_DAMPING_RATIO"]

#: The mask's isolator damping read literally: c_IP = 4 * 0.01 * pi * f on 1779 kg.
MASK_DAMPING_RATIO = 0.01 / 1779.0

_FREQS = np.arange(25.0, 40.5, 1.0)


def _line_ratio(f, p, f0, half=0.6, ring=(3.0, 11.0)):
    """PSD at ``f0`` over the median PSD of the band ``ring`` outside ``f0 +- half``."""
    at = p[np.argmin(np.abs(f - f0))]
    sel = (f >= ring[0]) & (f <= ring[1]) & (np.abs(f - f0) > half)
    return float(at / np.median(p[sel]))


def reproduce(out_dir: str | Path = "docs", *, seeds: int = 4, hybrid_seeds: int = 2,
              workers=None, scheduler=None, progress: bool = False, span_s=(0.0, 90.0),
              freqs_hz=None, ode45_window_s=(30.0, 50.0), lateral_freqs_hz=None) -> Path:
    """Run the chapter-3 studies and write ``<out_dir>/reproduction.md`` with figures.

    All results are computed before anything is written, so a failure leaves no
    partial report.  Returns the report's path.  ``span_s``, ``freqs_hz`` and
    ``ode45_window_s`` (the window flown with RK45 at the thesis's tolerances to
    look for its 7 Hz line) exist to make a quick run possible; ``lateral_freqs_hz``
    are the isolators of the lateral sweep (default 10-40 Hz by 2.5 Hz).
    """
    from .ascent import fly
    from .reference_sim import reference_simulation
    from .studies import psd_crossover
    from .verify import _draws, baseline_design

    t_start = time.perf_counter()
    freqs = _FREQS if freqs_hz is None else np.asarray(freqs_hz, dtype=float)
    kw = {"workers": workers, "scheduler": scheduler, "progress": progress, "span_s": span_s}
    passive_a = sweep_passive(freqs, (0.01,), seeds=seeds, **kw)
    # the mask's reading applied throughout: the hard mount is then nearly undamped too
    passive_b = sweep_passive(freqs, (MASK_DAMPING_RATIO,), seeds=seeds,
                              baseline_damping_ratio=MASK_DAMPING_RATIO, **kw)
    passive_mixed = sweep_passive(freqs, (0.01,), seeds=seeds,
                                  baseline_damping_ratio=MASK_DAMPING_RATIO, **kw)
    damping = sweep_passive([30.0], (0.0025, 0.005, 0.01, 0.02, 0.04), seeds=seeds, **kw)
    hybrid = {c: sweep_hybrid(c, freqs, seeds=hybrid_seeds, **kw) for c in ("pid", "ppf", "lqg")}
    sub = sweep_sub(np.arange(30.0, 70.5, 5.0), isolator_hz=30.0, seeds=seeds, **kw)
    lat_f = np.arange(10.0, 40.01, 2.5) if lateral_freqs_hz is None else np.asarray(lateral_freqs_hz)
    lateral = sweep_lateral(lat_f, seeds=seeds, **kw)
    lateral_points = _lateral_points(span_s)
    cross = [verify(passive_design(30.0, 0.01), seed=s, span_s=span_s) for s in range(seeds)]
    crossover = np.array([psd_crossover(r) for r in cross])
    f7, p7 = psd(cross[0].baseline_accel_g["sub"], 400.0, 4096)
    line7 = _line_ratio(f7, p7, 7.0)
    band = (f7 > 11) & (f7 < 16)
    line13 = _line_ratio(f7, p7, float(f7[band][np.argmax(p7[band])]), ring=(3.0, 20.0))
    # the thesis's integrator: RK45 at rtol 1e-3, atol 1e-6 over a window, same noise
    w0, w1 = ode45_window_s
    k0, k1 = int(round(w0 * 400)), int(round(w1 * 400))
    ode45 = reference_simulation(baseline_design(), fly(t_end=w1 + 0.01), _draws(k0, k1, 0, None),
                                 w0, method="RK45", rtol=1e-3, atol=1e-6)
    fo, po = psd(ode45["a_sub_m_s2"], 400.0, min(4096, k1 - k0))
    line7_ode45 = _line_ratio(fo, po, 7.0)
    elapsed = time.perf_counter() - t_start

    out = Path(out_dir)
    fig_dir = out / "figures"
    fig_dir.mkdir(parents=True, exist_ok=True)
    passive_a.plot(fig_dir / "passive_sweep_1pct.png")
    passive_b.plot(fig_dir / "passive_sweep_mask_damping.png")
    passive_mixed.plot(fig_dir / "passive_sweep_1pct_vs_mask_baseline.png")
    damping.plot(fig_dir / "damping_sweep_30hz.png")
    for c, h in hybrid.items():
        h.plot(fig_dir / f"hybrid_sweep_{c}.png")
    sub.plot(fig_dir / "sub_frequency_sweep.png")
    lateral.plot(fig_dir / "lateral_sweep.png")
    cross[0].plot(fig_dir)
    _plot_crossover(cross[0], crossover, fig_dir / "psd_crossover.png")

    text = _report(passive_a, passive_b, damping, hybrid, sub, crossover, line7, line13, seeds,
                   hybrid_seeds, elapsed, line7_ode45, ode45_window_s, span_s, passive_mixed,
                   lateral, lateral_points)
    path = out / "reproduction.md"
    path.write_text(text)
    return path


def _lateral_points(span_s) -> dict:
    """Lowest rocking mode over the span for the isolators the thesis names, both readings."""
    import dataclasses

    from .lateral_sim import isolator_floor
    from .vehicle import load_vehicle

    veh = load_vehicle()
    out = {}
    for reading in ("ring", "thesis"):
        v = veh.replace(lateral=dataclasses.replace(veh.lateral, reading=reading))
        for f in (13.2, 25.0, 40.0, 200.0):
            out[(reading, f)] = isolator_floor(passive_design(f, 0.01), tuple(span_s), v).lateral_min_hz
    return out


def _plot_crossover(result, crossover, path):
    from .plotting import _finish, _pyplot

    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(8, 4))
    f, p = result.psd("payload")
    _, pb = result.psd("payload", baseline=True)
    ax.semilogy(f, pb, color="0.5", label="baseline (hard mount)")
    ax.semilogy(f, p, label="passive 30 Hz, 1 %")
    ax.axvline(float(np.nanmean(crossover)), color="k", ls="--", lw=0.8,
               label=f"crossover {np.nanmean(crossover):.1f} Hz")
    ax.set_xlim(0, 150)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("payload PSD (g$^2$/Hz)")
    ax.legend()
    ax.grid(alpha=0.3)
    _finish(fig, path)


def _verdict(ok: bool) -> str:
    return "**agrees**" if ok else "**disagrees**"


def _report(pa, pb, damping, hybrid, sub, crossover, line7, line13, seeds, hseeds, elapsed,
            line7_ode45, ode45_window, span_s, pmix, lateral, lat_pts):
    ch_a = pa.column("payload_change_vs_baseline_pct")
    ch_b = pb.column("payload_change_vs_baseline_pct")
    f = pa.column("isolator_hz")
    best_a, best_b = int(np.argmin(ch_a)), int(np.argmin(ch_b))
    sub_a = pa.column("sub_change_vs_baseline_pct")
    hyb = {c: h.column("payload_change_vs_passive_pct") for c, h in hybrid.items()}
    hyb_sub = {c: h.column("sub_change_vs_passive_pct") for c, h in hybrid.items()}
    d_ch = damping.column("payload_change_vs_baseline_pct")
    d_z = damping.column("damping_ratio")
    sub_f = sub.column("sub_hz")
    sub_ch = sub.column("sub_change_vs_baseline_pct")
    cx = float(np.nanmean(crossover))
    lines = [
        "# The thesis's chapter 3, reproduced by lvctrl",
        "",
        "Generated by `lvctrl reproduce --out docs/` "
        f"({seeds} noise seeds for the passive studies, {hseeds} for the hybrid sweeps; "
        f"{elapsed:.0f} s on this machine). Every number is a mean over the seeds of the "
        f"{span_s[0]:g}-{span_s[1]:g} s flight (`lvctrl.verify`), each design and its baseline on "
        "the same noise. RMS is the thesis's `rmsg` of the relative accelerations. A claim "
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
        f"and the baseline payload RMS is {pb.rows[0]['baseline_payload_rms_g']:.2f} g, against "
        f"{pa.rows[0]['baseline_payload_rms_g']:.2f} g with 1 % damping. Against that baseline "
        f"even a 1 %-damped 25-40 Hz isolator cuts the payload RMS by "
        f"{-pmix.column('payload_change_vs_baseline_pct').max():.1f} to "
        f"{-pmix.column('payload_change_vs_baseline_pct').min():.1f} % — the size of the "
        "thesis's reductions. The thesis's -87.5 % is explained by the baseline's damping.",
        "",
        "| claim (thesis ch. 3) | thesis | lvctrl, 1 % damping | lvctrl, mask damping | verdict |",
        "|---|---|---|---|---|",
    ]
    def which(ok_a: bool, ok_b: bool) -> str:
        if ok_a and ok_b:
            return "**agrees** under both readings"
        if ok_b:
            return "**agrees** under the mask's reading, **disagrees** under 1 %"
        if ok_a:
            return "**agrees** under 1 %, **disagrees** under the mask's reading"
        return "**disagrees** under both readings"

    lines.append(
        f"| best passive isolator frequency | 30 Hz | {f[best_a]:.0f} Hz | {f[best_b]:.0f} Hz | "
        f"{which(abs(f[best_a] - 30) <= 1, abs(f[best_b] - 30) <= 1)} (within 1 Hz); the optimum "
        f"is flat: {ch_a.min():.1f} to {ch_a.max():.1f} % (1 %), {ch_b.min():.1f} to "
        f"{ch_b.max():.1f} % (mask) over the sweep |")
    lines.append(
        f"| payload RMS change at the best frequency | -87.5 % | {ch_a[best_a]:.1f} % | "
        f"{ch_b[best_b]:.1f} % | {which(abs(ch_a[best_a] + 87.5) < 10, abs(ch_b[best_b] + 87.5) < 10)}"
        " (within 10 points) |")
    lines.append(
        f"| average payload change over the sweep | -83.7 % | {ch_a.mean():.1f} % | "
        f"{ch_b.mean():.1f} % | {which(abs(ch_a.mean() + 83.7) < 10, abs(ch_b.mean() + 83.7) < 10)} |")
    lines.append(
        f"| sub-component rises slightly, more with isolator frequency | rises, grows | "
        f"{sub_a[0]:+.1f} % at 25 Hz to {sub_a[-1]:+.1f} % at 40 Hz | "
        f"{pb.column('sub_change_vs_baseline_pct')[0]:+.1f} % to "
        f"{pb.column('sub_change_vs_baseline_pct')[-1]:+.1f} % | "
        f"{_verdict(bool(sub_a[-1] > sub_a[0]))} that it grows with frequency; it falls below the "
        "baseline for soft isolators |")
    k70 = int(np.argmin(np.abs(sub_f - 70)))
    lines.append(
        f"| a 70 Hz sub-component sees less than baseline (30 Hz isolator) | less | "
        f"{sub_ch[k70]:+.1f} % | - | {_verdict(bool(sub_ch[k70] < 0))} |")
    lines.append(
        f"| baseline/passive payload PSDs cross | near 60 Hz | {cx:.1f} Hz "
        f"(seeds: {', '.join(f'{c:.1f}' for c in crossover)}) | - | "
        f"{_verdict(abs(cx - 60) < 10)} |")
    lines.append(
        "| isolator damping 0.25-4 % changes the payload little | little | "
        + ", ".join(f"{z:g}: {c:.1f} %" for z, c in zip(d_z, d_ch))
        + f" | - | {_verdict(float(np.ptp(d_ch)) < 5)}: from {d_ch.max():.1f} % to {d_ch.min():.1f} % |")
    for c in ("pid", "ppf", "lqg"):
        lines.append(
            f"| hybrid ({c.upper()}) further change vs passive, average 25-40 Hz | -9.8 % "
            f"{'(PID and PPF)' if c != 'lqg' else '(not studied)'} | {hyb[c].mean():.1f} % "
            f"({hyb[c].min():.1f} to {hyb[c].max():.1f}) | - | "
            f"{_verdict(abs(hyb[c].mean() + 9.8) < 5) if c != 'lqg' else '-'} |")
    lines.append(
        f"| PID about equal to PPF | about equal | PID {hyb['pid'].mean():.1f} %, PPF "
        f"{hyb['ppf'].mean():.1f} % | - | {_verdict(abs(hyb['pid'].mean() - hyb['ppf'].mean()) < 3)} |")
    lines.append(
        f"| the sub-component is loaded more under hybrid than passive | more | PID "
        f"{hyb_sub['pid'].mean():+.1f} %, PPF {hyb_sub['ppf'].mean():+.1f} %, LQG "
        f"{hyb_sub['lqg'].mean():+.1f} % | - | "
        f"{_verdict(bool(hyb_sub['pid'].mean() > 0 and hyb_sub['ppf'].mean() > 0))} for PID and PPF; "
        "LQG's weights trade the sub-component for the payload |")
    lines.append(
        f"| an unexplained 7 Hz line in the baseline sub-component spectrogram | present | "
        f"none: the PSD at 7 Hz is {line7:.2f} times the median of 3-11 Hz (the first LV mode "
        f"stands {line13:.0f} times above its surroundings); RK45 at the thesis's rtol 1e-3 over "
        f"{ode45_window[0]:g}-{ode45_window[1]:g} s: {line7_ode45:.2f} | - | {_verdict(line7 > 3)} |")
    from .vehicle import load_vehicle

    floor = load_vehicle().lateral.gnc_floor_hz
    lf = lateral.column("isolator_hz")
    rock = lateral.column("rocking_min_hz")
    top = 1e3 * lateral.column("peak_payload_top_m")
    ay = lateral.column("payload_lateral_rms_g")
    below = lf[rock < floor]
    cross_txt = (f"the floor is crossed between {below.max():g} and {lf[rock >= floor].min():g} Hz axial"
                 if below.size and np.any(rock >= floor) else "no crossing in the sweep")
    r132, r25 = lat_pts[("ring", 13.2)], lat_pts[("ring", 25.0)]
    t132, t25, t200 = lat_pts[("thesis", 13.2)], lat_pts[("thesis", 25.0)], lat_pts[("thesis", 200.0)]
    lines.append(
        f"| isolators near the 13.2 Hz LV mode left out: their payload rocking may reach the GN&C "
        f"band (GFO: no mode below 6 Hz); 25 Hz a reasonable lower limit | 13.2 Hz too soft, 25 Hz "
        f"acceptable | rocking {r132:.2f} Hz at 13.2 Hz, {r25:.2f} Hz at 25 Hz; {cross_txt} "
        f"(`ring` reading, the default) | the `thesis` reading (inertias about the vehicle CM): "
        f"{t132:.2f} Hz at 13.2 Hz, {t25:.2f} Hz at 25 Hz, {t200:.2f} Hz on the hard mount | "
        f"{_verdict(r132 < floor <= r25)} under the `ring` reading; "
        f"{_verdict(t132 < floor <= t25)} under the `thesis` reading |")
    lines.append(
        f"| GFO: lateral loads rose as the axial stiffness fell | rise | peak payload-top "
        f"displacement {top[-1]:.2f} mm at {lf[-1]:g} Hz to {top[0]:.2f} mm at {lf[0]:g} Hz "
        f"(envelope 25.4 mm); payload lateral RMS {ay[-1]:.3f} g to {ay[0]:.3f} g | - | "
        f"{_verdict(bool(top[0] > top[-1]))} for the displacement; the lateral acceleration "
        f"{'rises too' if ay[0] > ay[-1] else 'falls (the softer ring isolates as well)'} |")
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
    return "\n".join(lines)
