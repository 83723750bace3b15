"""lvctrl: control design for whole-spacecraft launch vibration isolation.

The system of the 1999 thesis "Whole Spacecraft Vibration Isolation": a
time-varying launch-vehicle + satellite lumped-mass model, frozen-time linear
plants for controller design, and verification on the full flight.

Each public name is importable one way.  The top level offers the verbs - load and save,
fly, the frozen plant and its modes, verify, compare, tune, launch, specs, the designer - and
the wings (``lvctrl.model``, ``lvctrl.flight``, ``lvctrl.design``, ``lvctrl.sim``,
``lvctrl.studies``, ``lvctrl.plotting``) the nouns and the parts (``lvctrl.design.Design``,
``lvctrl.sim.EngineOptions``); the modules behind them are private.  The names are loaded on
first use (PEP 562), so ``import lvctrl`` and the ``lvctrl`` command start quickly and import
python-control, scipy.signal and matplotlib only when a call needs them.

>>> import lvctrl
>>> d = lvctrl.design.shipped_design("pid_32hz")
>>> d.controller_type, d.isolator.freq_hz
('pid', 32.0)
"""

from ._lazy import lazy_names

#: public name -> (module below lvctrl, attribute or None for the module itself)
_PUBLIC = {
    "model": ("model", None), "flight": ("flight", None), "design": ("design", None),
    "sim": ("sim", None), "studies": ("studies", None), "plotting": ("plotting", None),
    "load_design": ("design._controllers", "load_design"),
    "save_design": ("design._controllers", "save_design"),
    "fly": ("flight._integrate", "fly"),
    "modes": ("model._modes", "modes"),
    "plant_at": ("model._plant", "plant_at"),
    "load_vehicle": ("model._vehicle", "load_vehicle"),
    "verify": ("sim._verification.verify", "verify"),
    "compare": ("studies._compare", "compare"),
    "designer": ("_interactive", "designer"), "Designer": ("_interactive", "Designer"),
    "specs": ("studies._specs", "specs"), "tune": ("studies._tune", "tune"),
    "launch": ("studies._launch", "launch"), "tune_launch": ("studies._launch_tune", "tune_launch"),
    "load_launcher": ("flight._launchers", "load_launcher"), "clear_caches": ("_caches", "clear_caches"),
    "schedule_design": ("design._analysis", "schedule_design"),
    "errors": ("errors", None),
    "Provenance": ("_provenance", "Provenance"), "content_hash": ("_provenance", "content_hash"),
    "__version__": ("_version", "VERSION"),  # importlib.metadata only when asked (25 ms)
}

__getattr__, __dir__, __all__ = lazy_names(__name__, _PUBLIC)
del lazy_names  # a face offers its vocabulary, not its tools
