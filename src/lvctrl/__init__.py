"""lvctrl: control design for whole-spacecraft launch vibration isolation.

The system of the 1999 thesis "Whole Spacecraft Vibration Isolation": a
time-varying launch-vehicle + satellite lumped-mass model, frozen-time linear
plants for controller design, and verification on the full flight.

The public names below are loaded on first use (PEP 562), so ``import lvctrl`` and
the ``lvctrl`` command start quickly and import python-control, scipy.signal and
matplotlib only when a call needs them.

>>> import lvctrl
>>> d = lvctrl.design.shipped_design("pid_32hz")
>>> d.controller_type, d.isolator.freq_hz
('pid', 32.0)
"""

from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as _dist_version

from ._lazy import lazy_names

try:  # one version string: the one pyproject.toml gives the installed distribution
    __version__ = _dist_version("lvctrl")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0+unknown"

#: public name -> (module below lvctrl, attribute or None for the module itself)
_PUBLIC = {
    "model": ("model", None), "flight": ("flight", None), "design": ("design", None),
    "sim": ("sim", None), "studies": ("studies", None),
    "load_design": ("design._controllers", "load_design"),
    "Design": ("design._files", "Design"), "save_design": ("design._controllers", "save_design"),
    "Flight": ("flight._ascent", "Flight"), "FlightEvent": ("flight._ascent", "FlightEvent"),
    "fly": ("flight._ascent", "fly"),
    "INPUTS": ("model._axial", "INPUTS"), "AxialChain": ("model._axial", "AxialChain"),
    "axial_chain": ("model._axial", "axial_chain"),
    "lateral_properties": ("model._inertia", "lateral_properties"),
    "LateralChain": ("model._lateral", "LateralChain"), "lateral_chain": ("model._lateral", "lateral_chain"),
    "lateral_plant": ("model._lateral", "lateral_plant"),
    "COMPONENTS": ("model._massprops", "COMPONENTS"),
    "ComponentMasses": ("model._massprops", "ComponentMasses"),
    "component_masses": ("model._massprops", "component_masses"),
    "MODE_LABELS": ("model._modes", "MODE_LABELS"), "Crossing": ("model._modes", "Crossing"),
    "ModeHistory": ("model._modes", "ModeHistory"), "modes": ("model._modes", "modes"),
    "OUTPUTS": ("model._plant", "OUTPUTS"), "STATES": ("model._plant", "STATES"),
    "axial_plant": ("model._plant", "axial_plant"), "plant_at": ("model._plant", "plant_at"),
    "Vehicle": ("model._vehicle", "Vehicle"), "load_vehicle": ("model._vehicle", "load_vehicle"),
    "VerificationResult": ("sim._verification.results", "VerificationResult"),
    "verify": ("sim._verification.verify", "verify"),
    "EngineOptions": ("sim._engine.options", "EngineOptions"), "Controllers": ("sim._engine.options", "Controllers"),
    "compare": ("studies._compare", "compare"),
    "designer": ("_interactive", "designer"), "Designer": ("_interactive", "Designer"),
    "specs": ("studies._specs", "specs"), "tune": ("studies._tune", "tune"),
    "launch": ("studies._launch", "launch"), "tune_launch": ("studies._launch_tune", "tune_launch"),
    "LaunchResult": ("studies._launch_results", "LaunchResult"),
    "load_launcher": ("flight._launchers", "load_launcher"), "Launcher": ("flight._launchers", "Launcher"),
    "TuneResult": ("studies._tuned", "TuneResult"), "clear_caches": ("_caches", "clear_caches"),
    "SearchOptions": ("studies._search", "SearchOptions"), "Execution": ("studies._runs", "Execution"),
    "RefineOptions": ("studies._refine", "RefineOptions"),
    "ShockBand": ("studies._space", "ShockBand"),
    "schedule_design": ("design._analysis", "schedule_design"),
    "errors": ("errors", None),
    "Provenance": ("_provenance", "Provenance"), "content_hash": ("_provenance", "content_hash"),
}

__getattr__, __dir__, __all__ = lazy_names(__name__, _PUBLIC)
__all__ += ["__version__"]  # the same list __dir__ gives
