"""Figures.  matplotlib is imported here, lazily, never at package import."""

from __future__ import annotations

from pathlib import Path

from .outputs import atomic_open


def _pyplot():
    import matplotlib.pyplot as plt  # falls back to Agg where there is no display

    return plt


def _finish(fig, path: str | Path | None):
    """Write ``fig`` to ``path`` (its format by the suffix, PNG without one), whole or not at
    all, and close it; None: return it open (a notebook shows it)."""
    if path is not None:
        import io

        try:
            fmt = Path(path).suffix.lstrip(".").lower() or "png"
            buf = io.BytesIO()  # drawn in memory, then written through one checked file write
            fig.savefig(buf, format=fmt, dpi=120, bbox_inches="tight")
            with atomic_open(path, "wb") as fh:  # a full disk or device raises here, named
                fh.write(buf.getvalue())
        finally:
            _pyplot().close(fig)
    return fig


def plot_modes(history, path: str | Path | None = None):
    """Tracked modal frequency vs flight time, with reference lines and mass events.

    Parameters
    ----------
    history : lvctrl.ModeHistory
    path : str or Path, optional
        Write the figure there (PNG, PDF, ... by suffix) and close it.

    Returns
    -------
    matplotlib.figure.Figure
    """
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.5))
    import numpy as np

    t = np.asarray(history.t_s, dtype=float)
    # break the curves at mass steps so a staging jump is not drawn as a ramp
    cut = np.searchsorted(t, history.event_times_s, side="left")
    for m, label in enumerate(history.labels):
        f = np.insert(history.freq_hz[:, m].astype(float), cut, np.nan)
        ax.plot(np.insert(t, cut, np.nan), f, label=label, lw=1.6)
    by_hz: dict[float, list[str]] = {}
    for name, (hz, _) in history.reference_hz.items():
        if np.ndim(hz):  # a time-varying reference (the lateral rocking) is a curve already
            continue
        by_hz.setdefault(float(hz), []).append(name.replace("_", "-"))
    for hz, names in by_hz.items():
        ax.axhline(hz, color="0.5", ls=":", lw=0.8)
        ax.annotate(f"{' / '.join(names)} {hz:g} Hz", (t[-1], hz), fontsize=7, color="0.35",
                    va="bottom", ha="right")
    for te in history.event_times_s:
        ax.axvline(te, color="k", ls="--", lw=0.7)
    ax.set_xlabel("flight time (s)")
    ax.set_ylabel("natural frequency (Hz)")
    what = ("Lateral (rocking) modes" if getattr(history, "axis", "axial") == "lateral"
            else "Axial modes")
    ax.set_title(
        f"{what}, isolator {history.isolator_hz:g} Hz, "
        f"zeta {history.isolator_damping_ratio:g}"
    )
    top = min(float(history.freq_hz.max()) * 1.05, 120.0)
    ax.set_ylim(0, max(top, 60.0))
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    return _finish(fig, path)


def plot_flight(flight, path: str | Path | None = None, *, n: int = 2000):
    """Altitude, speed, Mach, dynamic pressure, axial g and the Eq. 19 scale (thesis Figs 6, 8).

    Parameters
    ----------
    flight : lvctrl.Flight
    path : str or Path, optional
        Write the figure there and close it.
    n : int
        Points per curve.
    """
    import numpy as np

    plt = _pyplot()
    t = np.linspace(0.0, flight.t_end_s, n)
    panels = [
        ("altitude (km)", flight.altitude_m(t) / 1e3),
        ("speed (m/s)", flight.speed_m_s(t)),
        ("Mach", flight.mach(t)),
        ("dynamic pressure (kPa)", flight.dynamic_pressure_pa(t) / 1e3),
        ("axial acceleration (g)", flight.axial_g(t)),
        ("aero scale S, Eq. 19", flight.aero_scale(t)),
    ]
    fig, axes = plt.subplots(3, 2, figsize=(10, 8), sharex=True)
    events = flight.events()
    for ax, (label, y) in zip(axes.ravel(), panels):
        ax.plot(t, y, lw=1.4)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        for ev in events:
            if ev.name in ("Mach 1", "max-q") or "separation" in ev.name:
                ax.axvline(ev.t_s, color="0.6", ls="--", lw=0.7)
    for ax in axes[-1]:
        ax.set_xlabel("flight time (s)")
    fig.suptitle(f"{flight.vehicle.name}: ascent (dashed: Mach 1, max-q, separations)")
    fig.tight_layout()
    return _finish(fig, path)


def _top_hz(loop, top_hz: float) -> float:
    """``top_hz``, or a digital loop's Nyquist frequency if that is lower."""
    dt = getattr(loop, "dt", 0) or 0
    return min(top_hz, 0.5 / float(dt) * 0.999) if dt and dt is not True else top_hz


def root_locus_branches(loop, gains):
    """Closed-loop poles of ``1 + k L(s) = 0`` for each gain in ``gains``: (len(gains), n).

    ``A_k = A - k B (1 + k D)^{-1} C`` of the SISO state-space loop; each gain's poles
    are paired with the previous gain's by nearest distance, so a column is a branch.
    """
    import numpy as np
    from scipy.optimize import linear_sum_assignment

    a, b, c, d = (np.asarray(m, dtype=float) for m in (loop.A, loop.B, loop.C, loop.D))
    out = np.empty((len(gains), a.shape[0]), dtype=complex)
    prev = None
    for i, k in enumerate(gains):
        lam = np.linalg.eigvals(a - k * b @ c / (1.0 + k * float(d[0, 0])))
        if prev is not None:
            rows, cols = linear_sum_assignment(np.abs(prev[:, None] - lam[None, :]))
            lam = lam[cols[np.argsort(rows)]]
        out[i] = prev = lam
    return out


def plot_root_locus(loop, path: str | Path | None = None, *, gains=None, title: str = ""):
    """Root locus of ``1 + k L(s)``: the branches for k from 0 to 100 times the design,
    open-loop poles (x), zeros (o) and the design's closed-loop poles (k = 1, squares).

    Parameters
    ----------
    loop : control.StateSpace
        SISO loop transfer in the negative-feedback convention
        (:func:`lvctrl.controllers.loop_transfer`).
    gains : array_like, optional
        Gain multipliers k (default: 0, then 1e-3 to 100 on a log grid), so that a nearly
        inert design (the thesis's PPF) still shows where its branches go.
    """
    import numpy as np

    plt = _pyplot()
    gains = np.concatenate([[0.0], np.logspace(-3, 2, 400)]) if gains is None else np.asarray(gains)
    branches = root_locus_branches(loop, gains)
    design = root_locus_branches(loop, [0.0, 1.0])[-1]
    fig, ax = plt.subplots(figsize=(7.5, 6.5))
    for col in range(branches.shape[1]):
        ax.plot(branches[:, col].real, branches[:, col].imag, lw=1.0, color="C0", alpha=0.8)
    zeros = np.asarray(loop.zeros())
    zeros = zeros[np.isfinite(zeros)]
    ax.plot(zeros.real, zeros.imag, "o", mfc="none", color="C2", ms=7, label="open-loop zeros")
    ax.plot(design.real, design.imag, "s", mfc="none", color="k", ms=8, mew=1.3,
            label="closed loop, k = 1 (the design)")
    poles = branches[0]
    ax.plot(poles.real, poles.imag, "x", color="C3", ms=8, mew=1.6, zorder=5, label="open-loop poles")
    dt = getattr(loop, "dt", 0) or 0
    if dt:  # a digital loop: the z-plane, stable inside the unit circle
        theta = np.linspace(0.0, 2 * np.pi, 400)
        ax.plot(np.cos(theta), np.sin(theta), color="0.5", lw=0.7)
        ax.set_xlim(-1.2, 1.2)
        ax.set_ylim(-1.2, 1.2)
        ax.set_aspect("equal")
        ax.set_xlabel("real part of z")
        ax.set_ylabel(f"imaginary part of z (sample period {float(dt):g} s)")
    else:
        top = max(float(np.max(np.abs(poles.imag))) * 1.15, 1.0)
        ax.set_ylim(-top, top)
        ax.set_xlim(-min(0.3 * top, 2 * float(np.max(np.abs(poles.real))) + 50.0), 0.05 * top)
        ax.axvline(0.0, color="0.5", lw=0.7)
        ax.set_xlabel("real part (1/s)")
        ax.set_ylabel("imaginary part (rad/s; divide by 2\u03c0 for Hz)")
    ax.set_title(title or "root locus of 1 + k L, k from 0 to 100")
    ax.legend(fontsize=8, loc="lower left")
    ax.grid(alpha=0.3)
    return _finish(fig, path)


def plot_bode(loop, path: str | Path | None = None, *, title: str = "", margins: dict | None = None):
    """Bode diagram of the loop (``control.bode_plot``, Hz, phase wrapped to +-180 deg),
    with the margins marked where they are measured.

    ``margins``: :func:`lvctrl.design.analysis.stability_margins`'s dictionary (the worst
    over every crossover, from the -1 point); the gain crossover is marked on both axes
    with the phase margin, the phase crossover with the gain margin.
    """
    import control
    import numpy as np

    plt = _pyplot()
    omega = 2 * np.pi * np.logspace(-1, np.log10(_top_hz(loop, 300.0)), 1500)
    control.bode_plot(loop, omega, Hz=True, dB=True, wrap_phase=True, title=title or None)
    fig = plt.gcf()
    fig.set_size_inches(8, 6)
    mag_ax, phase_ax = fig.axes[0], fig.axes[1]
    if margins is not None:
        fg, pm = margins.get("gain_crossover_hz"), margins.get("phase_margin_deg")
        fp, gm = margins.get("phase_crossover_hz"), margins.get("gain_margin_db")
        if fg is not None and np.isfinite(fg):
            for ax in (mag_ax, phase_ax):
                ax.axvline(fg, color="C3", ls="--", lw=0.9)
            mag_ax.axhline(0.0, color="C3", lw=0.6)
            phase_ax.annotate(f"phase margin {pm:.1f} deg at {fg:.2f} Hz", (fg, 0.0), fontsize=8,
                              color="C3", xytext=(5, 5), textcoords="offset points")
        if fp is not None and np.isfinite(fp):
            for ax in (mag_ax, phase_ax):
                ax.axvline(fp, color="C2", ls="--", lw=0.9)
            mag_ax.annotate(f"gain margin {gm:.1f} dB at {fp:.2f} Hz", (fp, -gm), fontsize=8,
                            color="C2", xytext=(5, -12), textcoords="offset points")
        elif gm is not None and not np.isfinite(gm):
            mag_ax.annotate("gain margin infinite (no phase crossover)", (0.02, 0.04),
                            xycoords="axes fraction", fontsize=8, color="C2")
    for ax in fig.axes:
        ax.grid(alpha=0.3)
    return _finish(fig, path)


def _mark_events(ax, events, t_lo, t_hi, color="w", label=True):
    """Dashed lines at the flight events (Mach 1, max-q, staging, ...), each named."""
    done = set()
    for name, te in events:
        if t_lo <= te <= t_hi and name not in ("lift-off",):
            ax.axvline(te, color=color, ls="--", lw=0.8, alpha=0.8)
            if label and round(te, 1) not in done:
                done.add(round(te, 1))
                ax.annotate(name.split(" + ")[0], (te, 1.0), xycoords=("data", "axes fraction"),
                            rotation=90, fontsize=6.5, color=color, ha="right", va="top",
                            xytext=(-2, -3), textcoords="offset points")


def _psd_figure(result, path: Path | None = None):
    import numpy as np

    plt = _pyplot()
    name = result.design
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    nyquist = result.sample_rate_hz / 2
    for ax, comp in zip(axes, ("payload", "sub")):
        f, p = result.psd(comp)
        fb, pb = result.psd(comp, baseline=True)
        # the report's RMS (the continuous signal's, the engine's exact hold integrals)
        rms = getattr(result, f"{comp}_rms_g", None)
        rms_b = getattr(result, f"baseline_{comp}_rms_g", None)
        if rms is None or rms_b is None:  # a point the report has no RMS for: its samples'
            rms = float(np.sqrt(np.mean(result.accel_g[comp] ** 2)))
            rms_b = float(np.sqrt(np.mean(result.baseline_accel_g[comp] ** 2)))
        ax.semilogy(fb, pb, color="0.5", lw=1.0, label=f"baseline (hard mount), RMS {rms_b:.4f} g")
        ax.semilogy(f, p, lw=1.2, label=f"{name}, RMS {rms:.4f} g")
        ax.set_xlim(0, nyquist)
        ax.set_xlabel("frequency (Hz)")
        ax.set_ylabel(f"{comp} acceleration PSD (g$^2$/Hz)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"{name}: Welch PSD over {result.span_s[0]:g}-{result.span_s[1]:g} s, records at "
                 f"{result.sample_rate_hz:g} Hz (content above {nyquist:g} Hz folds below it)")
    fig.tight_layout()
    return _finish(fig, path)


def _spectrogram_figure(result, path: Path | None = None):
    import numpy as np

    plt = _pyplot()
    name = result.design
    fig, axes = plt.subplots(2, 2, figsize=(12, 7), sharex=True, sharey=True)
    for row, comp in enumerate(("payload", "sub")):
        for col, base in enumerate((False, True)):
            ax = axes[row, col]
            f, t, sxx = result.spectrogram(comp, baseline=base)
            db = 10 * np.log10(np.maximum(sxx, 1e-16))
            top = float(np.max(db))
            mesh = ax.pcolormesh(t, f, db, shading="auto", cmap="viridis", vmin=top - 70,
                                 vmax=top)
            _mark_events(ax, result.events, t[0], t[-1])
            ax.set_ylim(0, result.sample_rate_hz / 2)
            ax.set_title(f"{comp}, {'baseline' if base else name}", fontsize=9)
            if col == 0:
                ax.set_ylabel("frequency (Hz)")
            if row == 1:
                ax.set_xlabel("flight time (s)")
    fig.colorbar(mesh, ax=axes, label="dB re 1 g$^2$/Hz")
    fig.suptitle(f"{name}: spectrograms (dashed: flight events)")
    return _finish(fig, path)


def _transmission_figure(result, path: Path | None = None):
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(8, 4))
    for comp in ("payload", "sub"):
        f, tr = result.transmission_ratio(comp)
        ax.semilogy(f, tr, lw=1.2, label=comp)
    ax.axhline(1.0, color="k", lw=0.7)
    ax.set_xlim(0, result.sample_rate_hz / 2)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("PSD ratio to baseline")
    ax.set_title(f"{result.design}: transmission ratio to the hard mount, same noise")
    ax.grid(alpha=0.3)
    ax.legend()
    return _finish(fig, path)


def _history_figure(result, path: Path | None = None):
    plt = _pyplot()
    name = result.design
    fig, axes = plt.subplots(4, 1, figsize=(10, 9), sharex=True)
    t = result.t_s
    axes[0].plot(t, result.baseline_accel_g["payload"], color="0.6", lw=0.5, label="baseline")
    axes[0].plot(t, result.accel_g["payload"], lw=0.5, label=name)
    axes[0].set_ylabel("payload accel (g)")
    axes[0].legend(fontsize=8, loc="upper right")
    axes[1].plot(t, 1e3 * result.stroke_m, lw=0.6)
    axes[1].set_ylabel("stroke (mm)")
    axes[2].plot(t, result.actuator_n, lw=0.6)
    axes[2].set_ylabel("actuator force (N)")
    for comp in ("payload", "sub"):
        tt, r = result.sliding_rms(comp)
        axes[3].plot(tt, r, lw=1.2, label=comp)
    axes[3].set_ylabel("RMS over 1 s (g)")
    axes[3].set_xlabel("flight time (s)")
    axes[3].legend(fontsize=8)
    for i, ax in enumerate(axes):
        ax.grid(alpha=0.3)
        _mark_events(ax, result.events, t[0], t[-1], color="0.3", label=i == 0)
    fig.suptitle(f"{name}: time histories (dashed: flight events)")
    fig.tight_layout()
    return _finish(fig, path)


#: A verification's figures, by name: what :func:`verification_figures` draws.
VERIFICATION_FIGURES = {"psd": _psd_figure, "spectrogram": _spectrogram_figure,
                        "transmission": _transmission_figure, "history": _history_figure}


def verification_figures(result, directory: str | Path | None = None) -> dict:
    """The figures of a verification, by name: ``psd`` (payload and sub-component, the report's
    RMS in the legends, to the records' Nyquist frequency), ``spectrogram`` (thesis Figs 13-18),
    ``transmission`` (Figs 29, 31), ``history`` (accelerations, stroke, force, sliding RMS, the
    flight events marked) and ``lateral`` (with the lateral axis).

    With ``directory`` each is written there as ``<design>_<name>.png`` (and closed) and the
    paths are returned instead; without, the open figures (a notebook shows them inline).
    """
    draws = dict(VERIFICATION_FIGURES)
    if getattr(result, "lateral", None) is not None:
        draws["lateral"] = lambda r, path=None: plot_lateral(r.lateral, path, title=r.design)
    if directory is None:
        return {name: draw(result) for name, draw in draws.items()}
    out_dir = Path(directory)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = {}
    for name, draw in draws.items():
        paths[name] = out_dir / f"{result.design}_{name}.png"
        draw(result, paths[name])
    return paths


def plot_verification(result, directory: str | Path) -> list[Path]:
    """:func:`verification_figures` written to ``directory``: their paths."""
    return list(verification_figures(result, directory).values())


def plot_mpe(limits, path: str | Path | None = None):
    """P95/50 envelopes (:class:`lvctrl.studies.mpe.EnvironmentLimit`): per component the
    1/3-octave band limits of the PSD (solid) and the maximax PSD (dashed), each design
    beside the baseline (``lvctrl compare --mpe --mpe-plot``)."""
    plt = _pyplot()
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
    return _finish(fig, path)


def plot_srs(shock, path: str | Path | None = None):
    """Shock response spectra of a :class:`lvctrl.sim.results.ShockSpectrum`, the design's
    solid and the baseline's dashed, log-log (``lvctrl verify --srs --plot``)."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(8, 5))
    for name, v in shock.srs_g.items():
        base = name.startswith("baseline_")
        ax.loglog(shock.freq_hz, v, "--" if base else "-", label=name.replace("_", " "))
    ax.set_xlabel("natural frequency (Hz)")
    ax.set_ylabel("SRS, absolute acceleration (g)")
    ax.set_title(f"{shock.design}: SRS {shock.window_s[0]:g}-{shock.window_s[1]:g} s, Q = {shock.q:g}")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return _finish(fig, path)


def plot_lateral(lateral, path: str | Path | None = None, *, title: str = ""):
    """Payload-top displacement against the fairing envelope, rocking angle and lateral
    acceleration over the flight, the gust marked (``lvctrl verify --plot``)."""
    import numpy as np

    plt = _pyplot()
    rec = lateral.record
    t = rec.t_s
    fig, axes = plt.subplots(3, 1, figsize=(10, 7.5), sharex=True)
    env = 1e3 * lateral.envelope_m
    axes[0].plot(t, 1e3 * rec["payload_top_m"], lw=0.5)
    for sign in (1, -1):
        axes[0].axhline(sign * env, color="r", ls="--", lw=0.8)
    peak = 1e3 * lateral.peak_payload_top_m
    axes[0].set_ylim(-max(1.2 * peak, 0.1 * env), max(1.2 * peak, 0.1 * env))
    axes[0].set_ylabel("payload top vs fairing (mm)")
    axes[0].set_title(f"envelope ±{env:.1f} mm (off scale when far): "
                      f"{'holds' if lateral.envelope_ok else 'VIOLATED'}", fontsize=9)
    axes[1].plot(t, np.degrees(rec["rocking_rad"]), lw=0.5)
    axes[1].set_ylabel("rocking (deg)")
    axes[2].plot(t, rec["ay_payload_m_s2"] / lateral.g0_m_s2, lw=0.5)
    axes[2].set_ylabel("payload lateral accel (g)")
    axes[2].set_xlabel("flight time (s)")
    g = lateral.gust
    for ax in axes:
        ax.grid(alpha=0.3)
        if t.size and t[0] <= g.t_start_s <= t[-1]:
            ax.axvspan(g.t_start_s, g.t_start_s + g.duration_s, color="orange", alpha=0.4)
    fig.suptitle(f"{title}: lateral (rocking) response, gust shaded")
    fig.tight_layout()
    return _finish(fig, path)


def plot_nyquist(loop, path: str | Path | None = None, *, title: str = ""):
    """Nyquist diagram of the loop (``control.nyquist_plot``), with the -1 point."""
    import control
    import numpy as np

    plt = _pyplot()
    fig = plt.figure(figsize=(6.5, 6))
    omega = 2 * np.pi * np.logspace(-2, np.log10(_top_hz(loop, 500.0)), 4000)
    control.nyquist_plot(loop, omega, ax=fig.gca())
    ax = fig.gca()
    ax.set_title(title or "Nyquist diagram of L(j\u03c9) (+: the -1 point)")
    ax.set_xlabel("real part of L")
    ax.set_ylabel("imaginary part of L")
    ax.grid(alpha=0.3)
    return _finish(fig, path)


def plot_sweep(result, path: str | Path | None = None):
    """Payload and sub-component RMS change vs the swept parameter (thesis Figs 19-20, 26-28).

    A crossover sweep plots the crossover frequency against the isolator's instead.
    """
    import numpy as np

    plt = _pyplot()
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
        return _finish(fig, path)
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
        fig.suptitle(f"lateral sweep, {result.seeds} seed(s), {result.span_s[0]:g}-{result.span_s[1]:g} s")
        fig.tight_layout()
        return _finish(fig, path)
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
    fig.suptitle(f"{result.kind} sweep, {result.seeds} seed(s), {result.span_s[0]:g}-{result.span_s[1]:g} s")
    fig.tight_layout()
    return _finish(fig, path)


def plot_crossover(result, crossover, path: str | Path | None = None):
    """Baseline and passive payload PSDs with their mean crossover (thesis Fig 21)."""
    import numpy as np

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
    return _finish(fig, path)


def spec_figures(specs, directory: str | Path | None = None) -> dict:
    """The figures of :class:`lvctrl.studies.specs.Specs`: the random-vibration levels over
    the MPE bands, the shock specification with its sine equivalent, and the force limit
    with the notched input and the flight's interface force; design beside the hard mount.
    With ``directory`` each is written there (``<design>_random_spec.png`` ...) and the
    paths are returned, else the open figures (a notebook shows them)."""
    import numpy as np

    plt = _pyplot()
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
    ax.text(r.resolved_to_hz, ax.get_ylim()[0], " flight model resolves to here", rotation=90, va="bottom",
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
    folder = Path(directory)
    folder.mkdir(parents=True, exist_ok=True)
    out = {}
    for key, fig in figs.items():
        out[key] = folder / f"{specs.design}_{key}.png"
        _finish(fig, out[key])
    return out


def plot_comparison(rows, path: str | Path | None = None):
    """A comparison (:func:`lvctrl.compare`'s rows) as bars: each design's payload and
    sub-component RMS with their 95 % intervals over the seeds, the baseline's as a line."""
    import numpy as np

    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    names = [r.design for r in rows]
    x = np.arange(len(rows))
    base = next((r for r in rows if r.design == "baseline"), None)
    for ax, key, label in ((axes[0], "payload_rms_g", "payload RMS (g)"),
                           (axes[1], "sub_rms_g", "sub-component RMS (g)")):
        mean = [r.stats[key].mean for r in rows]
        half = [0.0 if not np.isfinite(r.stats[key].ci95) else r.stats[key].ci95 for r in rows]
        ax.bar(x, mean, yerr=half, capsize=3, color=["C3" if r.verdict != "stable" else "C0" for r in rows])
        if base is not None:
            ax.axhline(base.stats[key].mean, color="k", lw=1, ls="--", label="baseline")
            ax.legend(fontsize=8)
        ax.set_xticks(x, names, rotation=30, ha="right", fontsize=8)
        ax.set_ylabel(label)
        ax.grid(axis="y", alpha=0.3)
    seeds = rows[0].seeds if rows else 0
    fig.suptitle(f"{len(rows)} designs over {seeds} noise seeds (mean and 95 % interval; red: not stable)")
    fig.tight_layout()
    return _finish(fig, path)


def plot_tune_convergence(result, path: str | Path | None = None):
    """A tune (:class:`lvctrl.studies.tune.TuneResult`): every candidate's objective (grey:
    infeasible, not drawn to scale) and the best feasible one so far against the candidates
    evaluated."""
    import numpy as np

    plt = _pyplot()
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
    return _finish(fig, path)


def plot_tune_pareto(result, path: str | Path | None = None, *, against: str = "actuator_rms_n"):
    """A tune's feasible candidates: the objective against ``against``'s P95/50, with the
    non-dominated front (:meth:`lvctrl.studies.tune.TuneResult.pareto_front`)."""
    plt = _pyplot()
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
