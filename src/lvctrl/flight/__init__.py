"""The flight wing: the gravity-turn ascent, the vibration environment and the orbit check.

Imports the model wing and :mod:`lvctrl.validation`.

Its vocabulary (``from lvctrl.flight import fly``): the ascent, its events, the vibration
environment and the orbit reached.
"""

from ..lazy import lazy_names

#: the wing's vocabulary: name -> (module, attribute), imported on first use
_NAMES = {
    "fly": ("ascent", "fly"),
    "Flight": ("ascent", "Flight"),
    "FlightEvent": ("ascent", "FlightEvent"),
    "write_flight_csv": ("ascent", "write_flight_csv"),
    "atmosphere": ("ascent", "atmosphere"),
    "VibrationEnvironment": ("environment", "VibrationEnvironment"),
    "shaping_filter_zoh": ("environment", "shaping_filter_zoh"),
    "final_orbit": ("orbit", "final_orbit"),
    "OrbitElements": ("orbit", "OrbitElements"),
}

__getattr__, __dir__, __all__ = lazy_names(__name__, _NAMES)
