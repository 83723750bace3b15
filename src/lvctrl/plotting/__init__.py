"""Figures.  matplotlib is imported in each function, lazily, never at package import:
:mod:`~lvctrl.plotting._flight` (a flight and a design) and :mod:`~lvctrl.plotting._studies`
(the studies), :mod:`~lvctrl.plotting._launch` (a launcher's environments), on :mod:`~lvctrl.plotting._base`.

>>> import lvctrl.plotting as plotting
>>> sorted(plotting.VERIFICATION_FIGURES)     # the figures lvctrl verify --plot writes
['history', 'psd', 'spectrogram', 'transmission']
"""

from ._flight import (
    VERIFICATION_FIGURES,
    plot_bode,
    plot_flight,
    plot_lateral,
    plot_modes,
    plot_nyquist,
    plot_root_locus,
    plot_seeds,
    plot_srs,
    plot_verification,
    root_locus_branches,
    verification_figures,
)
from ._launch import LAUNCH_FIGURES, launch_figures
from ._studies import (
    comparison_failures,
    plot_comparison,
    plot_crossover,
    plot_mpe,
    plot_sweep,
    plot_tune_convergence,
    plot_tune_pareto,
    spec_figures,
)

__all__ = [
    "plot_modes", "plot_flight", "root_locus_branches", "plot_root_locus", "plot_bode",
    "VERIFICATION_FIGURES", "verification_figures", "plot_verification", "plot_srs", "plot_seeds", "plot_lateral",
    "plot_nyquist", "plot_mpe", "plot_sweep", "plot_crossover", "spec_figures", "plot_comparison",
    "plot_tune_convergence", "plot_tune_pareto", "LAUNCH_FIGURES", "launch_figures", "comparison_failures",
]
