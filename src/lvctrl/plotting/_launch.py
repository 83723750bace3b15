"""Figures of a launch (:class:`lvctrl.studies._launch_results.LaunchResult`): per environment the
launcher's input beside the isolated payload's response, each axis in its own panel.

>>> sorted(LAUNCH_FIGURES)
['random', 'shock', 'sine', 'transmissibility']
"""

from __future__ import annotations

from pathlib import Path

from ._base import figure_paths, finish, pyplot

__all__ = ["launch_figures", "LAUNCH_FIGURES"]

#: the figures :func:`launch_figures` draws, each when the launcher file gives that environment
LAUNCH_FIGURES = ("random", "sine", "shock", "transmissibility")


def _panels(plt, n: int, title: str):
    fig, axes = plt.subplots(1, n, figsize=(6 * n, 4.5), squeeze=False)
    fig.suptitle(title)
    return fig, list(axes[0])


def _dress(ax, title: str, xlabel: str, ylabel: str) -> None:
    """One panel's title, axis labels, grid and legend, as every launch figure has them."""
    ax.set_title(title)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)


def _random(plt, res):
    fig, axes = _panels(plt, len(res.random), f"{res.design} on {res.launcher}: random vibration")
    for ax, (axis, r) in zip(axes, res.random.items()):
        ax.loglog(r.freq_hz, r.input_psd_g2_hz, "k-", lw=2, label=f"MPE at the interface ({r.input_grms:.2f} Grms)")
        ax.loglog(r.freq_hz, r.response_psd_g2_hz, "-", label=f"isolated payload ({r.exact_grms['payload']:.2f} Grms)")
        _dress(ax, axis, "frequency (Hz)", "PSD (g^2/Hz)")
    return fig


def _sine(plt, res):
    fig, axes = _panels(plt, len(res.sine), f"{res.design} on {res.launcher}: sine")
    for ax, (axis, s) in zip(axes, res.sine.items()):
        ax.semilogx(s.freq_hz, s.input_g, "k-", lw=2, label="sine MPE at the interface")
        if s.notch_depth_db > 0:
            ax.semilogx(s.freq_hz, s.notched_input_g, "k--", lw=1,
                        label=f"the test's input, notched ({s.notch_depth_db:.1f} dB deep)")
        ax.semilogx(s.freq_hz, s.response_g, "-", label=f"isolated payload, steady state ({s.peak_g:.2f} g)")
        if s.sweep_peak_g.size:
            ax.semilogx(s.sweep_freq_hz, s.sweep_peak_g, ".", ms=4,
                        label=f"swept at {s.oct_per_min:g} oct/min, peak ({s.sweep_max_g:.2f} g)")
        if s.limit_g is not None:
            ax.semilogx(s.freq_hz, s.cg_g, ":", lw=1, label=f"the CG's ({max(s.cg_g):.2f} g)")
            ax.axhline(s.limit_g, color="grey", lw=0.8, ls=":", label=f"design load factor {s.limit_g:g} g (CG)")
        _dress(ax, axis, "frequency (Hz)", "acceleration amplitude (g)")
    return fig


def _shock(plt, res):
    fig, axes = _panels(plt, len(res.shock), f"{res.design} on {res.launcher}: shock")
    for ax, (axis, s) in zip(axes, res.shock.items()):
        ax.loglog(s.freq_hz, s.target_g, "k-", lw=2, label="SRS at the interface (table)")
        ax.loglog(s.freq_hz, s.input_srs_g, "k:", lw=1, label="synthesised input's SRS")
        ax.loglog(s.freq_hz, s.response_srs_g, "-", label="isolated payload's SRS")
        ax.axvline(s.band_hz[1], color="grey", lw=0.8, ls=":")
        _dress(ax, f"{axis}, Q = {s.q:g} (the model holds {s.band_hz[0]:g}-{s.band_hz[1]:.0f} Hz)",
               "natural frequency (Hz)", "SRS, absolute acceleration (g)")
    return fig


def _transmissibility(plt, res):
    axes_names = list(dict.fromkeys([*res.random, *res.sine]))
    fig, axes = _panels(plt, len(axes_names), f"{res.design} on {res.launcher}: transmissibility |T|")
    for ax, axis in zip(axes, axes_names):
        if axis in res.random:
            r = res.random[axis]
            ax.loglog(r.freq_hz, r.transmissibility, "-", label="random: sqrt(response PSD / MPE)")
        if axis in res.sine:
            s = res.sine[axis]
            ax.loglog(s.freq_hz, s.transmissibility, "--", label="sine: steady state / MPE")
        ax.axhline(1.0, color="grey", lw=0.8, ls=":")
        _dress(ax, axis, "frequency (Hz)", "|T|, payload interface over launcher interface")
    return fig


def launch_figures(res, directory: str | Path | None = None) -> dict:
    """The input beside the isolated response, per environment the launcher file gives, and
    the transmissibility the random and the sine each imply (one curve where the loop is linear).

    Parameters
    ----------
    res : LaunchResult
        What :func:`lvctrl.studies._launch.launch` gave.
    directory : str or path, optional
        Write each figure there (``<design>_launch_random.png`` ...) and return the paths;
        None: return the open figures (a notebook shows them).

    Returns
    -------
    dict
        By :data:`LAUNCH_FIGURES` name: a figure, or its path.
    """
    plt = pyplot()
    draw = {"random": (_random, res.random), "sine": (_sine, res.sine), "shock": (_shock, res.shock),
            "transmissibility": (_transmissibility, {**res.random, **res.sine})}
    figs = {name: fn(plt, res) for name, (fn, data) in draw.items() if data}
    if directory is None:
        return figs
    out = figure_paths(directory, f"{res.design}_launch", figs)
    for key, fig in figs.items():
        finish(fig, out[key], of=res)
    return out
