"""The figures of a flight and a design: modes over time, the trajectory, root locus, Bode and
Nyquist of a loop, a verification's spectra and histories, the lateral run, shock spectra.

>>> import control
>>> fig = plot_bode(control.tf([1.0], [1.0, 2.0, 0.0]))   # no path: the figure is returned
>>> len(fig.axes)                                          # magnitude and phase
2
"""

from __future__ import annotations

from pathlib import Path

from ._base import figure_paths, finish, pyplot

__all__ = [
    "plot_modes", "plot_flight", "root_locus_branches", "plot_root_locus", "plot_bode",
    "VERIFICATION_FIGURES", "verification_figures", "plot_verification", "plot_srs", "plot_lateral",
    "plot_nyquist", "plot_seeds",
]


def plot_modes(history, path: str | Path | None = None):
    """Tracked modal frequency vs flight time, with reference lines and mass events.

    Parameters
    ----------
    history : lvctrl.model.ModeHistory
    path : str or Path, optional
        Write the figure there (PNG, PDF, ... by suffix) and close it.

    Returns
    -------
    matplotlib.figure.Figure
    """
    plt = pyplot()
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
    return finish(fig, path, of=history)


def plot_flight(flight, path: str | Path | None = None, *, n: int = 2000):
    """Altitude, speed, Mach, dynamic pressure, axial g and the Eq. 19 scale (thesis Figs 6, 8).

    Parameters
    ----------
    flight : lvctrl.flight.Flight
    path : str or Path, optional
        Write the figure there and close it.
    n : int
        Points per curve.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (written to ``path`` and closed when a path is given).
    """
    import numpy as np

    plt = pyplot()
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
    return finish(fig, path, of=flight)


def _top_hz(loop, top_hz: float) -> float:
    """``top_hz``, or a digital loop's Nyquist frequency if that is lower."""
    dt = getattr(loop, "dt", 0) or 0
    return min(top_hz, 0.5 / float(dt) * 0.999) if dt and dt is not True else top_hz


def root_locus_branches(loop, gains):
    """Closed-loop poles of ``1 + k L(s) = 0`` for each gain in ``gains``: (len(gains), n).

    ``A_k = A - k B (1 + k D)^{-1} C`` of the SISO state-space loop; each gain's poles
    are paired with the previous gain's by nearest distance, so a column is a branch.

    Parameters
    ----------
    loop : control.StateSpace
        The SISO loop transfer (:func:`~lvctrl.design._frozen.loop_transfer`).
    gains : array_like
        The loop-gain multipliers k (>= 0), in order.

    Returns
    -------
    numpy.ndarray
        Complex, (len(gains), n): the closed-loop poles, rad/s, a column a branch.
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


def plot_root_locus(loop, path: str | Path | None = None, *, gains=None, title: str = "", provenance=None):
    """Root locus of ``1 + k L(s)``: the branches for k from 0 to 100 times the design,
    open-loop poles (x), zeros (o) and the design's closed-loop poles (k = 1, squares).

    Parameters
    ----------
    loop : control.StateSpace
        SISO loop transfer in the negative-feedback convention
        (:func:`~lvctrl.design._frozen.loop_transfer`).
    path : str or Path, optional
        Where the figure is written (None: returned open).
    gains : array_like, optional
        Gain multipliers k (default: 0, then 1e-3 to 100 on a log grid), so that a nearly
        inert design (the thesis's PPF) still shows where its branches go.
    title : str
        The figure's title.
    provenance : lvctrl._provenance.Provenance, optional
        What made the loop (the design, the vehicle): in the footer and the file's metadata.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (closed once written to ``path``).
    """
    import numpy as np

    plt = pyplot()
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
    return finish(fig, path, of=provenance)


def plot_bode(loop, path: str | Path | None = None, *, title: str = "", margins: dict | None = None,
              provenance=None):
    """Bode diagram of the loop (``control.bode_plot``, Hz, phase wrapped to +-180 deg),
    with the margins marked where they are measured.

    Parameters
    ----------
    loop : control.StateSpace or control.TransferFunction
        The SISO loop (:func:`lvctrl.design._frozen.loop_transfer`).
    path : str or Path, optional
        Where the figure is written (None: returned, not written).
    title : str
        The figure's title.
    margins : dict, optional
        :func:`lvctrl.design._frozen.stability_margins`'s dictionary (the worst over every
        crossover, from the -1 point): the gain crossover is marked on both axes with the
        phase margin, the phase crossover with the gain margin, a gain margin at DC (a
        positive position feedback's) or at infinite frequency by a line at its level.
    provenance : lvctrl._provenance.Provenance, optional
        What made the loop: in the footer and the file's metadata.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (closed once written to ``path``).
    """
    import control
    import numpy as np

    plt = pyplot()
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
        if fp is not None and np.isfinite(fp) and fp > 0:
            for ax in (mag_ax, phase_ax):
                ax.axvline(fp, color="C2", ls="--", lw=0.9)
            mag_ax.annotate(f"gain margin {gm:.1f} dB at {fp:.2f} Hz", (fp, -gm), fontsize=8,
                            color="C2", xytext=(5, -12), textcoords="offset points")
        elif gm is not None and np.isfinite(gm):  # at an end of the axis: DC, or the feedthrough
            at_dc = fp == 0.0
            mag_ax.axhline(-gm, color="C2", ls=":", lw=0.9)
            mag_ax.annotate(f"gain margin {gm:.1f} dB " + ("at DC (the phase sits on -180 deg there)" if at_dc
                                                            else "at infinite frequency (the feedthrough)"),
                            (0.02 if at_dc else 0.98, -gm), xycoords=("axes fraction", "data"), fontsize=8,
                            color="C2", ha="left" if at_dc else "right", xytext=(0, 4), textcoords="offset points")
        elif gm is not None:
            mag_ax.annotate("gain margin infinite (no phase crossover)", (0.02, 0.04),
                            xycoords="axes fraction", fontsize=8, color="C2")
    for ax in fig.axes:
        ax.grid(alpha=0.3)
    return finish(fig, path, of=provenance)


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

    plt = pyplot()
    name = result.design
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    nyquist = result.records.sample_rate_hz / 2
    for ax, comp in zip(axes, ("payload", "sub")):
        f, p = result.records.psd(comp)
        fb, pb = result.records.psd(comp, baseline=True)
        # the report's RMS (the continuous signal's, the engine's exact hold integrals)
        rms = getattr(result, f"{comp}_rms_g", None)
        rms_b = getattr(result, f"baseline_{comp}_rms_g", None)
        if rms is None or rms_b is None:  # a point the report has no RMS for: its samples'
            rms = float(np.sqrt(np.mean(result.records.accel_g[comp] ** 2)))
            rms_b = float(np.sqrt(np.mean(result.records.baseline_accel_g[comp] ** 2)))
        ax.semilogy(fb, pb, color="0.5", lw=1.0, label=f"baseline (hard mount), RMS {rms_b:.4f} g")
        ax.semilogy(f, p, lw=1.2, label=f"{name}, RMS {rms:.4f} g")
        ax.set_xlim(0, nyquist)
        ax.set_xlabel("frequency (Hz)")
        ax.set_ylabel(f"{comp} acceleration PSD (g$^2$/Hz)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"{name}: Welch PSD over {result.span_s[0]:g}-{result.span_s[1]:g} s, records at "
                 f"{result.records.sample_rate_hz:g} Hz (content above {nyquist:g} Hz folds below it)")
    fig.tight_layout()
    return finish(fig, path, of=result)


def _spectrogram_figure(result, path: Path | None = None):
    import numpy as np

    plt = pyplot()
    name = result.design
    fig, axes = plt.subplots(2, 2, figsize=(12, 7), sharex=True, sharey=True)
    for row, comp in enumerate(("payload", "sub")):
        for col, base in enumerate((False, True)):
            ax = axes[row, col]
            f, t, sxx = result.records.spectrogram(comp, baseline=base)
            db = 10 * np.log10(np.maximum(sxx, 1e-16))
            top = float(np.max(db))
            mesh = ax.pcolormesh(t, f, db, shading="auto", cmap="viridis", vmin=top - 70,
                                 vmax=top)
            _mark_events(ax, result.events, t[0], t[-1])
            ax.set_ylim(0, result.records.sample_rate_hz / 2)
            ax.set_title(f"{comp}, {'baseline' if base else name}", fontsize=9)
            if col == 0:
                ax.set_ylabel("frequency (Hz)")
            if row == 1:
                ax.set_xlabel("flight time (s)")
    fig.colorbar(mesh, ax=axes, label="dB re 1 g$^2$/Hz")
    fig.suptitle(f"{name}: spectrograms (dashed: flight events)")
    return finish(fig, path, of=result)


def _transmission_figure(result, path: Path | None = None):
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4))
    for comp in ("payload", "sub"):
        f, tr = result.records.transmission_ratio(comp)
        ax.semilogy(f, tr, lw=1.2, label=comp)
    ax.axhline(1.0, color="k", lw=0.7)
    ax.set_xlim(0, result.records.sample_rate_hz / 2)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("PSD ratio to baseline")
    ax.set_title(f"{result.design}: transmission ratio to the hard mount, same noise")
    ax.grid(alpha=0.3)
    ax.legend()
    return finish(fig, path, of=result)


def _history_figure(result, path: Path | None = None):
    plt = pyplot()
    name = result.design
    fig, axes = plt.subplots(4, 1, figsize=(10, 9), sharex=True)
    t = result.records.t_s
    axes[0].plot(t, result.records.baseline_accel_g["payload"], color="0.6", lw=0.5, label="baseline")
    axes[0].plot(t, result.records.accel_g["payload"], lw=0.5, label=name)
    axes[0].set_ylabel("payload accel (g)")
    axes[0].legend(fontsize=8, loc="upper right")
    axes[1].plot(t, 1e3 * result.records.stroke_m, lw=0.6)
    axes[1].set_ylabel("stroke (mm)")
    axes[2].plot(t, result.records.actuator_n, lw=0.6)
    axes[2].set_ylabel("actuator force (N)")
    for comp in ("payload", "sub"):
        tt, r = result.records.sliding_rms(comp)
        axes[3].plot(tt, r, lw=1.2, label=comp)
    axes[3].set_ylabel("RMS over 1 s (g)")
    axes[3].set_xlabel("flight time (s)")
    axes[3].legend(fontsize=8)
    for i, ax in enumerate(axes):
        ax.grid(alpha=0.3)
        _mark_events(ax, result.events, t[0], t[-1], color="0.3", label=i == 0)
    fig.suptitle(f"{name}: time histories (dashed: flight events)")
    fig.tight_layout()
    return finish(fig, path, of=result)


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

    Parameters
    ----------
    result : VerificationResult
        A verification (:func:`~lvctrl.sim._verification.verify.verify`).
    directory : str or path, optional
        Where the figures are written (None: returned open).

    Returns
    -------
    dict
        Name -> the open figure, or with ``directory`` the path written.
    """
    draws = dict(VERIFICATION_FIGURES)
    if getattr(result, "lateral", None) is not None:
        draws["lateral"] = lambda r, path=None: plot_lateral(r.lateral, path, title=r.design,
                                                             provenance=getattr(r, "provenance", None))
    if directory is None:
        return {name: draw(result) for name, draw in draws.items()}
    paths = figure_paths(directory, result.design, draws)
    for name, draw in draws.items():
        draw(result, paths[name])
    return paths


def plot_verification(result, directory: str | Path) -> list[Path]:
    """:func:`verification_figures` written to ``directory``: their paths.

    Parameters
    ----------
    result : VerificationResult
        A verification.
    directory : str or path
        Where the figures are written.

    Returns
    -------
    list of Path
        The files written.
    """
    return list(verification_figures(result, directory).values())


def plot_seeds(results, path: str | Path | None = None):
    """Each seed's payload and sub-component RMS beside the baseline's on the same noise.

    Parameters
    ----------
    results : list of VerificationResult
        One design on many seeds (:class:`lvctrl.sim._verification.results.VerificationList`).
    path : str or path, optional
        The image file to write (else the figure is returned open).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (closed once written to ``path``).
    """
    import numpy as np

    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    x = np.arange(len(results))
    for ax, (key, label) in zip(axes, (("payload", "payload RMS (g)"), ("sub", "sub-component RMS (g)"))):
        ax.bar(x - 0.2, [getattr(r, f"{key}_rms_g") for r in results], 0.4, label=results[0].design if results else "")
        ax.bar(x + 0.2, [getattr(r, f"baseline_{key}_rms_g") for r in results], 0.4, color="0.6",
               label="baseline (hard mount), the same noise")
        ax.set_xticks(x, [str(r.seed) for r in results])
        ax.set_xlabel("seed")
        ax.set_ylabel(label)
        ax.grid(True, axis="y", alpha=0.3)
        ax.legend(fontsize=8)
    return finish(fig, path, of=results[0] if results else None)


def plot_srs(shock, path: str | Path | None = None):
    """Shock response spectra of a :class:`lvctrl.sim._verification.shock.ShockSpectrum`, the design's
    solid and the baseline's dashed, log-log (``lvctrl verify --srs --plot``).

    Parameters
    ----------
    shock : ShockSpectrum
        The spectra (:meth:`~lvctrl.sim._verification.results.VerificationResult.srs`).
    path : str or path, optional
        Where the figure is written, PNG (None: returned open).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (written to ``path`` and closed when a path is given).
    """
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 5))
    for name, v in shock.srs_g.items():
        base = name.startswith("baseline_")
        ax.loglog(shock.freq_hz, v, "--" if base else "-", label=name.replace("_", " "))
    ax.set_xlabel("natural frequency (Hz)")
    ax.set_ylabel("SRS, absolute acceleration (g)")
    ax.set_title(f"{shock.design}: SRS {shock.window_s[0]:g}-{shock.window_s[1]:g} s, Q = {shock.q:g}")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return finish(fig, path, of=shock)


def plot_lateral(lateral, path: str | Path | None = None, *, title: str = "", provenance=None):
    """Payload-top displacement against the fairing envelope, rocking angle and lateral
    acceleration over the flight, the gust marked (``lvctrl verify --plot``).

    Parameters
    ----------
    lateral : lvctrl.sim._loops.lateral.LateralSummary
        A verification's lateral run.
    path : str or Path, optional
        Where the figure is written (None: returned open).
    title : str
        The figure's title (the design's name).
    provenance : lvctrl._provenance.Provenance, optional
        What made the run: in the footer and the file's metadata.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (closed once written to ``path``).
    """
    import numpy as np

    plt = pyplot()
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
    return finish(fig, path, of=provenance)


def plot_nyquist(loop, path: str | Path | None = None, *, title: str = "", provenance=None):
    """Nyquist diagram of the loop (``control.nyquist_plot``), with the -1 point.

    Parameters
    ----------
    loop : control.StateSpace or control.TransferFunction
        The SISO loop (:func:`lvctrl.design._frozen.loop_transfer`).
    path : str or Path, optional
        Where the figure is written (None: returned open).
    title : str
        The figure's title.
    provenance : lvctrl._provenance.Provenance, optional
        What made the loop: in the footer and the file's metadata.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (closed once written to ``path``).
    """
    import control
    import numpy as np

    plt = pyplot()
    fig = plt.figure(figsize=(6.5, 6))
    omega = 2 * np.pi * np.logspace(-2, np.log10(_top_hz(loop, 500.0)), 4000)
    control.nyquist_plot(loop, omega, ax=fig.gca())
    ax = fig.gca()
    ax.set_title(title or "Nyquist diagram of L(j\u03c9) (+: the -1 point)")
    ax.set_xlabel("real part of L")
    ax.set_ylabel("imaginary part of L")
    ax.grid(alpha=0.3)
    return finish(fig, path, of=provenance)
