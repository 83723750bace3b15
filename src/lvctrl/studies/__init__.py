"""The studies wing: comparisons over seeds, sweeps and the chapter-3 reproduction.

Imports the sim wing and those below it.  ``runs`` flies independent
(design, seed, span, vehicle) tasks locally or on Dask; ``compare`` and ``sweeps``
aggregate them; ``reproduce`` writes the chapter-3 report.
"""

from .compare import ComparisonRow, Statistic, compare, format_table, seed_verdict, write_csv
from .sweeps import (
                     SweepResult,
                     passive_design,
                     psd_crossover,
                     retuned,
                     sweep_crossover,
                     sweep_hybrid,
                     sweep_lateral,
                     sweep_passive,
                     sweep_sub,
)

__all__ = ["compare", "ComparisonRow", "Statistic", "format_table", "seed_verdict",
           "write_csv", "SweepResult", "passive_design", "psd_crossover", "retuned",
           "sweep_crossover", "sweep_hybrid", "sweep_lateral", "sweep_passive", "sweep_sub"]
