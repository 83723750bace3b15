"""The simulation wing: one stepping engine (exact zero-order-hold blocks) for the axial
and lateral vibration models, the verifier built on it, the ``solve_ivp`` reference and
the run metrics.

Imports the design, flight and model wings.

Its vocabulary (``from lvctrl.sim import fly_seeds, RUN_METRICS``): the verifier's result, the
baseline, the one function that flies a design (:func:`~lvctrl.sim._verification.flying.fly_seeds`: every
verification, study, tune, spec and designer run reaches the engine through it), the models
and the run metrics; :func:`lvctrl.verify <lvctrl.sim._verification.verify.verify>` flies a design beside its
baseline and grades it.  The engine itself (:mod:`lvctrl.sim._engine.engine`) flies a model.

>>> from lvctrl.sim import RUN_METRICS, baseline_design
>>> baseline_design().isolator.freq_hz  # the hard mount, Hz
200.0
>>> [m.name for m in RUN_METRICS][:3]
['payload_rms_g', 'sub_rms_g', 'peak_stroke_m']
"""

from .._lazy import lazy_names

#: the wing's vocabulary: name -> (module, attribute), imported on first use
_NAMES = {
    "VerificationResult": ("_verification.results", "VerificationResult"),
    "VerificationList": ("_verification.results", "VerificationList"),
    "ShockSpectrum": ("_verification.shock", "ShockSpectrum"),
    "FlightRecords": ("_metrics.histories", "FlightRecords"),
    "baseline_design": ("_verification.verify", "baseline_design"),
    "fly_seeds": ("_verification.flying", "fly_seeds"),
    "EngineOptions": ("_engine.options", "EngineOptions"),
    "Controllers": ("_engine.options", "Controllers"),
    "EarlyStop": ("_engine.options", "EarlyStop"),
    "SimulationRecord": ("_engine.records", "SimulationRecord"),
    "AxialModel": ("_loops.axial", "AxialModel"),
    "LateralModel": ("_loops.lateral", "LateralModel"),
    "isolator_floor": ("_loops.lateral", "isolator_floor"),
    "RUN_METRICS": ("_metrics.metrics", "RUN_METRICS"),
    "RunMetric": ("_metrics.metrics", "RunMetric"),
    "register_metric": ("_metrics.metrics", "register_metric"),
    "rmsg": ("_metrics.metrics", "rmsg"),
    "psd": ("_metrics.metrics", "psd"),
    "srs": ("_metrics.metrics", "srs"),
    "srs_frequencies": ("_metrics.metrics", "srs_frequencies"),
    "span_flight": ("_engine.samples", "span_flight"),
    "noise_draws": ("_engine.samples", "noise_draws"),
}

__getattr__, __dir__, __all__ = lazy_names(__name__, _NAMES)
del lazy_names  # a face offers its vocabulary, not its tools
