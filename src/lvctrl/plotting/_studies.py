"""The figures of the studies: MPE envelopes, sweeps, the crossover, test specifications, a
comparison, a tune's convergence and Pareto front.

>>> from lvctrl.studies._sweeps import SweepResult
>>> row = {"isolator_hz": 25.0, "damping_ratio": 0.01, "payload_rms_g": 0.4, "sub_rms_g": 2.0,
...        "payload_change_vs_baseline_pct": -60.0, "sub_change_vs_baseline_pct": -10.0}
>>> fig = plot_sweep(SweepResult("passive", "isolator_hz", (row,), 1, (0.0, 90.0)))
>>> len(fig.axes)
2
"""

from __future__ import annotations

from pathlib import Path

from ._base import figure_paths, finish, pyplot

__all__ = [
    "plot_mpe", "plot_sweep", "plot_crossover", "spec_figures", "plot_comparison", "comparison_failures",
    "plot_tune_convergence", "plot_tune_pareto",
]


def plot_mpe(limits, path: str | Path | None = None):
    """P95/50 envelopes (:class:`lvctrl.studies._mpe.EnvironmentLimit`): per component the
    1/3-octave band limits of the PSD (solid) and the maximax PSD (dashed), each design
    beside the baseline (``lvctrl compare --mpe --mpe-plot``).

    Parameters
    ----------
    limits : list of EnvironmentLimit
        The designs' and the baseline's P95/50 limits (g^2/Hz).
    path : str or path, optional
        Where the figure is written, PNG (None: returned open).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (written to ``path`` and closed when a path is given).
    """
    plt = pyplot()
    comps = list(limits[0].band_g2_hz)  # payload, sub (and payload_lateral)
    fig, axes = plt.subplots(1, len(comps), figsize=(6 * len(comps), 5), sharey=True)
    for ax, c in zip(axes, comps):
        for e in limits:
            line, = ax.loglog(e.bands_hz, e.band_g2_hz[c], "o-", label=f"{e.design} PSD")
            ax.loglog(e.bands_hz, e.maximax_g2_hz[c], "s--", color=line.get_color(),
                      label=f"{e.design} maximax")
        ax.set_title(f"{c}: {limits[0].label} over {limits[0].flights} flights")
        ax.set_xlabel("1/3-octave band centre (Hz)")
        ticks = [t for t in (12.5, 25, 50, 100, 200, 400, 800) if t <= 1.1 * float(limits[0].bands_hz[-1])]
        ax.set_xticks(ticks, [f"{t:g}" for t in ticks])
        ax.minorticks_off()
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("PSD limit (g^2/Hz)")
    axes[-1].legend(fontsize=8)
    return finish(fig, path, of=limits)


def plot_sweep(result, path: str | Path | None = None):
    """Payload and sub-component RMS change vs the swept parameter (thesis Figs 19-20, 26-28).

    A crossover sweep plots the crossover frequency against the isolator's instead.

    Parameters
    ----------
    result : SweepResult
        A sweep (``lvctrl.studies.sweep_*``).
    path : str or path, optional
        Where the figure is written, PNG (None: returned open).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (written to ``path`` and closed when a path is given).
    """
    import numpy as np

    plt = pyplot()
    if result.kind == "crossover":
        fig, ax = plt.subplots(figsize=(7, 4))
        x = result.column("isolator_hz")
        ax.plot(x, result.column("crossover_hz"), "o-", label="payload PSD crossover")
        ax.plot(x, np.sqrt(2) * x, "k:", label="sqrt(2) x isolator (SDOF)")
        ax.set_xlabel("isolator frequency (Hz)")
        ax.set_ylabel("crossover frequency (Hz)")
        ax.grid(alpha=0.3)
        ax.legend()
        ax.set_title("where the passive payload PSD falls below the baseline's (Fig 21)")
        return finish(fig, path, of=result)
    if result.kind == "lateral":
        fig, axes = plt.subplots(1, 2, figsize=(11, 4))
        x = result.column("isolator_hz")
        floor = result.rows[0].get("gnc_floor_hz", 6.0)
        axes[0].plot(x, result.column("rocking_min_hz"), "o-", ms=3, label="rocking (lowest over span)")
        axes[0].plot(x, result.column("axial_isolator_min_hz"), "s-", ms=3, label="axial isolator")
        axes[0].axhline(floor, color="r", ls="--", lw=0.8, label=f"GN&C floor {floor:g} Hz")
        axes[0].set_ylabel("isolator mode (Hz)")
        top = 1e3 * result.column("peak_payload_top_m")
        axes[1].plot(x, top, "o-", ms=3, label="peak payload-top displacement (mm)")
        ax2 = axes[1].twinx()
        ax2.plot(x, result.column("payload_lateral_rms_g"), "s--", ms=3, color="C1",
                 label="payload lateral RMS (g)")
        ax2.set_ylabel("payload lateral RMS (g)")
        axes[1].set_ylabel("peak payload-top displacement (mm)")
        for ax in axes:
            ax.set_xlabel("axial isolator frequency (Hz)")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8, loc="upper left")
        ax2.legend(fontsize=8, loc="upper right")
        fig.suptitle(f"lateral sweep, {result.n_seeds} seed(s), {result.span_s[0]:g}-{result.span_s[1]:g} s")
        fig.tight_layout()
        return finish(fig, path, of=result)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    rows = result.rows
    groups = {}
    for r in rows:
        key = r.get("damping_ratio", r.get("controller", ""))
        groups.setdefault(key, []).append(r)
    for ax, metric, label in ((axes[0], "payload_change_vs_baseline_pct", "payload"),
                              (axes[1], "sub_change_vs_baseline_pct", "sub-component")):
        for key, rs in groups.items():
            x = np.array([r[result.parameter] for r in rs])
            y = np.array([r[metric] for r in rs])
            ci = np.array([r.get(f"{metric}_ci95", np.nan) for r in rs])
            name = f"zeta {key:g}" if isinstance(key, float) else (str(key) or result.kind)
            ax.plot(x, y, "o-", ms=3, label=name)
            if np.all(np.isfinite(ci)):
                ax.fill_between(x, y - ci, y + ci, alpha=0.2)
            if "passive_payload_rms_g" in rs[0]:
                base = np.array([r[f"baseline_{'payload' if label == 'payload' else 'sub'}_rms_g"]
                                 for r in rs])
                pas = np.array([r[f"passive_{'payload' if label == 'payload' else 'sub'}_rms_g"]
                                for r in rs])
                ax.plot(x, 100 * (pas / base - 1), "s--", ms=3, color="0.5", label="passive")
        ax.axhline(0.0, color="k", lw=0.7)
        ax.set_xlabel(result.parameter.replace("_", " "))
        ax.set_ylabel(f"{label} RMS change vs baseline (%)")
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    fig.suptitle(f"{result.kind} sweep, {result.n_seeds} seed(s), {result.span_s[0]:g}-{result.span_s[1]:g} s")
    fig.tight_layout()
    return finish(fig, path, of=result)


def plot_crossover(result, crossover, path: str | Path | None = None):
    """Baseline and passive payload PSDs with their mean crossover (thesis Fig 21).

    Parameters
    ----------
    result : VerificationResult
        The passive design's verification (its records and the baseline's).
    crossover : float
        The crossover frequency, Hz (:func:`~lvctrl.studies._sweeps.psd_crossover`).
    path : str or path, optional
        Where the figure is written, PNG (None: returned open).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (written to ``path`` and closed when a path is given).
    """
    import numpy as np

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4))
    f, p = result.records.psd("payload")
    _, pb = result.records.psd("payload", baseline=True)
    ax.semilogy(f, pb, color="0.5", label="baseline (hard mount)")
    ax.semilogy(f, p, label="passive 30 Hz, 1 %")
    ax.axvline(float(np.nanmean(crossover)), color="k", ls="--", lw=0.8,
               label=f"crossover {np.nanmean(crossover):.1f} Hz")
    ax.set_xlim(0, 150)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("payload PSD (g$^2$/Hz)")
    ax.legend()
    ax.grid(alpha=0.3)
    return finish(fig, path, of=result)


def spec_figures(specs, directory: str | Path | None = None) -> dict:
    """The figures of :class:`lvctrl.studies._specs.Specs`: the random-vibration levels over
    the MPE bands, the shock specification with its sine equivalent, and the force limit
    with the notched input and the flight's interface force; design beside the hard mount.
    With ``directory`` each is written there (``<design>_random_spec.png`` ...) and the
    paths are returned, else the open figures (a notebook shows them).

    Parameters
    ----------
    specs : Specs
        A design's specifications (:func:`~lvctrl.studies._specs.specs`).
    directory : str or path, optional
        Where the figures are written (None: returned open).

    Returns
    -------
    dict
        Name -> the open figure, or with ``directory`` the path written.
    """
    import numpy as np

    plt = pyplot()
    figs = {}
    r, b = specs.random, specs.baseline_random
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.loglog(r.bands_hz, r.mpe_g2_hz, "o", label=f"{r.design} MPE (P95/50, {r.flights} flights)")
    ax.loglog(b.bands_hz, b.mpe_g2_hz, "s", mfc="none", label="baseline MPE")
    ax.loglog(r.envelope.freq_hz, r.envelope.level, "-", lw=1, label=f"{r.design} MPE envelope "
              f"({r.envelope.grms():.2f} Grms)")
    for level, style in (("acceptance", "-"), ("qualification", "--")):
        ll = getattr(r, level)
        ax.loglog(ll.freq_hz, ll.level, style, lw=2, label=f"{level} ({ll.grms():.2f} Grms)")
    ax.axvline(r.resolved_to_hz, color="grey", lw=0.8, ls=":")
    ax.text(r.resolved_to_hz, ax.get_ylim()[0], " the flights' bands end here", rotation=90, va="bottom",
            fontsize=7, color="grey")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("PSD (g^2/Hz)")
    ax.set_title(f"{r.design}: random vibration, payload interface (NASA-STD-7001A)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    figs["random_spec"] = fig
    sh, bsh = specs.shock, specs.baseline_shock
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.loglog(sh.freq_hz, sh.p95_50_g, "-", lw=1, label=f"{sh.design} SRS P95/50")
    ax.loglog(bsh.freq_hz, bsh.p95_50_g, "--", lw=1, label="baseline SRS P95/50")
    ax.loglog(sh.spec.freq_hz, sh.spec.level, "-", lw=2, label=f"{sh.design} spec (+{sh.margin_db:g} dB)")
    ax.loglog(bsh.spec.freq_hz, bsh.spec.level, "--", lw=2, label=f"baseline spec (+{bsh.margin_db:g} dB)")
    eq = sh.sine_equivalent
    ax.loglog(eq.freq_hz, eq.level, ":", lw=2, label=f"{sh.design} sine equivalent (SRS/Q)")
    ax.set_xlabel("natural frequency (Hz)")
    ax.set_ylabel("SRS, absolute acceleration (g)")
    ax.set_title(f"shock {sh.window_s[0]:g}-{sh.window_s[1]:g} s, Q = {sh.q:g}")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    figs["shock_spec"] = fig
    fl = specs.force
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    ax1.loglog(fl.freq_hz, fl.limit_n2_hz, "-", lw=2, label=f"force limit (C^2 = {fl.c2:g})")
    ax1.loglog(fl.freq_hz, np.abs(fl.apparent_mass_kg) ** 2 * fl.input_g2_hz * 9.80665 ** 2, "--",
               label="unnotched test force |M|^2 S_AA")
    if fl.flight_interface_n2_hz is not None:
        ax1.loglog(fl.flight_bands_hz, fl.flight_interface_n2_hz, "o", label=f"{specs.design} flight interface "
                   "force P95/50")
        bfi = specs.baseline_force.flight_interface_n2_hz
        if bfi is not None:
            ax1.loglog(specs.baseline_force.flight_bands_hz, bfi, "s", mfc="none",
                       label="baseline flight interface force P95/50")
    ax1.set_ylabel("force PSD (N^2/Hz)")
    ax1.grid(True, which="both", alpha=0.3)
    ax1.legend(fontsize=8)
    ax2.loglog(fl.freq_hz, fl.input_g2_hz, "-", label="qualification input")
    ax2.loglog(fl.freq_hz, fl.notched_g2_hz, "-", lw=2, label="notched input")
    ax2.set_xlabel("frequency (Hz)")
    ax2.set_ylabel("PSD (g^2/Hz)")
    ax2.grid(True, which="both", alpha=0.3)
    ax2.legend(fontsize=8)
    f0 = "rigid (no mode with 5 % effective mass)" if fl.f0_hz is None else f"f0 = {fl.f0_hz:.1f} Hz"
    ax1.set_title(f"{specs.design}: semi-empirical force limit, payload {fl.mass_kg:.0f} kg, {f0}")
    figs["force_limit"] = fig
    if directory is None:
        return figs
    out = figure_paths(directory, specs.design, figs)
    for key, fig in figs.items():
        finish(fig, out[key], of=specs)
    return out


def comparison_failures(row) -> list[str]:
    """What a comparison row breaks, in words (empty: nothing): its verdict on the flight, the
    fairing envelope and the GN&C floor (with the lateral axis flown).

    Parameters
    ----------
    row : lvctrl.studies._compare.ComparisonRow
        One design's row.

    Returns
    -------
    list of str
    """
    out = [] if row.verdict == "stable" else [row.verdict]
    if row.envelope_ok is False:
        out.append("fairing envelope")
    if row.floor is not None and not row.floor.ok:
        low = min(row.floor.axial_min_hz, row.floor.lateral_min_hz)
        out.append(f"GN&C floor ({low:.3g} < {row.floor.floor_hz:g} Hz)")
    return out


def plot_comparison(rows, path: str | Path | None = None):
    """A comparison (:func:`~lvctrl.studies._compare.compare`'s rows) as bars: each design's payload and
    sub-component RMS with their 95 % intervals over the seeds, the baseline's as a line; a design
    that breaks anything (:func:`comparison_failures`: not stable, the fairing envelope, the
    GN&C floor) red and hatched, what it breaks written on its bar (a low bar that breaks the
    floor is not the best design).

    Parameters
    ----------
    rows : Comparison or list of ComparisonRow
        The comparison's rows.
    path : str or path, optional
        Where the figure is written, PNG (None: returned open).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (written to ``path`` and closed when a path is given).
    """
    import numpy as np

    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    names = [r.design for r in rows]
    x = np.arange(len(rows))
    base = next((r for r in rows if r.design == "baseline"), None)
    broken = [comparison_failures(r) for r in rows]
    for ax, key, label in ((axes[0], "payload_rms_g", "payload RMS (g)"),
                           (axes[1], "sub_rms_g", "sub-component RMS (g)")):
        mean = [r.stats[key].mean for r in rows]
        half = [0.0 if not np.isfinite(r.stats[key].ci95) else r.stats[key].ci95 for r in rows]
        bars = ax.bar(x, mean, yerr=half, capsize=3, color=["C3" if b else "C0" for b in broken])
        for bar, why in zip(bars, broken):
            if why:
                bar.set_hatch("//")
                ax.annotate("BREAKS: " + "; ".join(why), (bar.get_x() + bar.get_width() / 2, bar.get_height()),
                            rotation=90, fontsize=6.5, color="C3", ha="center", va="bottom",
                            xytext=(0, 3), textcoords="offset points")
        if base is not None:
            ax.axhline(base.stats[key].mean, color="k", lw=1, ls="--", label="baseline")
            ax.legend(fontsize=8)
        ax.set_xticks(x, names, rotation=30, ha="right", fontsize=8)
        ax.set_ylabel(label)
        ax.grid(axis="y", alpha=0.3)
    seeds = rows[0].n_seeds if rows else 0
    fig.suptitle(f"{len(rows)} designs over {seeds} noise seeds (mean and 95 % interval; red, hatched: breaks "
                 "the verdict, the fairing envelope or the GN&C floor)")
    fig.tight_layout()
    return finish(fig, path, of=rows)


def plot_tune_convergence(result, path: str | Path | None = None):
    """A tune (:class:`~lvctrl.studies._tuned.TuneResult`): every candidate's objective (grey:
    infeasible, not drawn to scale) and the best feasible one so far against the candidates
    evaluated.

    Parameters
    ----------
    result : TuneResult
        A tune.
    path : str or path, optional
        Where the figure is written, PNG (None: returned open).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (written to ``path`` and closed when a path is given).
    """
    import numpy as np

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 4))
    scores = np.array([c.score if c.feasible else np.nan for c in result.history])
    n = np.arange(1, scores.size + 1)
    best = np.fmin.accumulate(np.where(np.isnan(scores), np.inf, scores))
    ax.plot(n, scores, ".", color="C0", ms=3, label="feasible candidate")
    bad = np.array([not c.feasible for c in result.history])
    if bad.any():
        top = np.max(scores[~bad]) if not bad.all() else 1.0
        ax.plot(n[bad], np.full(bad.sum(), top), "x", color="0.6", ms=3, label="infeasible (at the top)")
    ax.plot(n, np.where(np.isfinite(best), best, np.nan), "-", color="C3", lw=1.5, label="best feasible")
    if result.held_out and result.feasible:
        ax.axhline(result.objective.of(result.held_out), color="C2", ls="--", lw=1, label="tuned, held-out seeds")
    return _tune_figure(fig, ax, result, "candidates evaluated",
                        f"tune of {result.start.name}: {len(result.search_seeds)} search seeds", path)


def _tune_figure(fig, ax, result, xlabel: str, title: str, path):
    """A tune figure's labels (the objective up the side), grid and legend; written to ``path``."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(result.objective.text)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return finish(fig, path, of=result)


def plot_tune_pareto(result, path: str | Path | None = None, *, against: str = "actuator_rms_n"):
    """A tune's feasible candidates: the objective against ``against``'s P95/50, with the
    non-dominated front (:meth:`~lvctrl.studies._tuned.TuneResult.pareto_front`).

    Parameters
    ----------
    result : TuneResult
        A tune (flown with ``prune=False`` for every candidate's numbers).
    path : str or path, optional
        Where the figure is written, PNG (None: returned open).
    against : str
        The run metric on the horizontal axis (its P95/50).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (written to ``path`` and closed when a path is given).
    """
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    feas = [c for c in result.history if c.feasible and f"{against}_p95" in c.stats]
    ax.plot([c.stats[f"{against}_p95"] for c in feas], [c.score for c in feas], ".", color="0.6", ms=4,
            label="feasible candidates")
    front = result.pareto_front(against)
    ax.plot([c.stats[f"{against}_p95"] for c in front], [c.score for c in front], "o-", color="C3", ms=4,
            label="front")
    for c, label, color in ((result.start_candidate, "start", "C0"), (result.best, "tuned", "C2")):
        if c is not None and c.feasible and f"{against}_p95" in c.stats:
            ax.plot(c.stats[f"{against}_p95"], c.score, "*", color=color, ms=12, label=label)
    return _tune_figure(fig, ax, result, f"{against} P95/50",
                        f"tune of {result.start.name}: the objective against {against}", path)
