"""The studies wing: comparisons over seeds, sweeps and the chapter-3 reproduction.

Imports the sim wing and those below it.  Its runs fly independent (design, seed, span,
vehicle) tasks locally or on Dask; the comparison and the sweeps aggregate them; the
reproduction writes the chapter-3 report.

Its vocabulary (``from lvctrl.studies import sweep_passive``): the comparison's rows and
table, the sweeps, the runs they are made of, the tuner's result and the specifications;
:func:`lvctrl.compare <lvctrl.studies._compare.compare>`, :func:`lvctrl.tune <lvctrl.studies._tune.tune>` and
:func:`lvctrl.specs <lvctrl.studies._specs.specs>`, :func:`lvctrl.launch <lvctrl.studies._launch.launch>` (a
launcher's published environments through the isolator) and
:func:`lvctrl.tune_launch <lvctrl.studies._launch_tune.tune_launch>` are the entry points, each
at the top only.

>>> from lvctrl.studies import passive_sweep_design
>>> passive_sweep_design(30.0, 0.05).name
'passive_30hz_z0.05'
"""

from .._lazy import lazy_names

#: the wing's vocabulary: name -> (module, attribute), imported on first use
_NAMES = {
    "ComparisonRow": ("_comparison", "ComparisonRow"),
    "Comparison": ("_comparison", "Comparison"),
    "seed_verdict": ("_compare", "seed_verdict"),
    "Statistic": ("_runs", "Statistic"),
    "Run": ("_runs", "Run"),
    "Execution": ("_runs", "Execution"),
    "shutdown_workers": ("_runs", "shutdown_workers"),
    "saturation_stop": ("_runs", "saturation_stop"),
    "tolerance_limit": ("_mpe", "tolerance_limit"),
    "SEARCH_SEED_BASE": ("_tune", "SEARCH_SEED_BASE"),
    "run": ("_runs", "run"),
    "execute": ("_runs", "execute"),
    "SweepResult": ("_sweeps", "SweepResult"),
    "passive_sweep_design": ("_sweeps", "passive_sweep_design"),
    "psd_crossover": ("_sweeps", "psd_crossover"),
    "retuned": ("_sweeps", "retuned"),
    "sweep_crossover": ("_sweeps", "sweep_crossover"),
    "sweep_hybrid": ("_sweeps", "sweep_hybrid"),
    "sweep_lateral": ("_sweeps", "sweep_lateral"),
    "sweep_passive": ("_sweeps", "sweep_passive"),
    "sweep_sub": ("_sweeps", "sweep_sub"),
    "SearchOptions": ("_search", "SearchOptions"),
    "RefineOptions": ("_refine", "RefineOptions"),
    "ShockBand": ("_space", "ShockBand"),
    "payload_variants": ("_tune", "payload_variants"),
    "VehicleCase": ("_tune", "VehicleCase"),
    "TuneResult": ("_tuned", "TuneResult"),
    "Candidate": ("_tuned", "Candidate"),
    "Specs": ("_specs", "Specs"),
    "RandomSpec": ("_levels", "RandomSpec"),
    "ShockSpec": ("_levels", "ShockSpec"),
    "ForceLimit": ("_specs", "ForceLimit"),
    "write_specs": ("_specs", "write_specs"),
    "LaunchResult": ("_launch_results", "LaunchResult"),
    "launch_levels": ("_launch_specs", "launch_levels"),
    "LaunchLevels": ("_launch_specs", "LaunchLevels"),
    "LaunchTuneResult": ("_launch_tune", "LaunchTuneResult"),
    "run_studies": ("_reproduce", "run_studies"),
    "claims": ("_reproduce", "claims"),
}

__getattr__, __dir__, __all__ = lazy_names(__name__, _NAMES)
del lazy_names  # a face offers its vocabulary, not its tools
