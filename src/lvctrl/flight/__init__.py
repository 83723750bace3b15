"""The flight wing: the gravity-turn ascent, the vibration environment and the orbit check.

Imports the model wing and :mod:`lvctrl._validation`.

Its vocabulary (``from lvctrl.flight import Flight, Launcher``): the ascent, its events, the
vibration environment and the orbit reached, and the launcher files (a real launcher's published
payload environments).  The verbs are at the top, each there only:
:func:`lvctrl.fly <lvctrl.flight._integrate.fly>` and
:func:`lvctrl.load_launcher <lvctrl.flight._launchers.load_launcher>`.

>>> import lvctrl
>>> [(e.name, round(e.t_s, 1)) for e in lvctrl.fly(t_end=90.0).events()][:3]
[('lift-off', 0.0), ('Mach 1', 26.8), ('max-q', 51.0)]
"""

from .._lazy import lazy_names

#: the wing's vocabulary: name -> (module, attribute), imported on first use
_NAMES = {
    "Flight": ("_ascent", "Flight"),
    "FlightEvent": ("_ascent", "FlightEvent"),
    "write_flight_csv": ("_export", "write_flight_csv"),
    "atmosphere": ("_ascent", "atmosphere"),
    "VibrationEnvironment": ("_environment", "VibrationEnvironment"),
    "shaping_filter_zoh": ("_environment", "shaping_filter_zoh"),
    "final_orbit": ("_orbit", "final_orbit"),
    "OrbitElements": ("_orbit", "OrbitElements"),
    "Launcher": ("_launchers", "Launcher"),
    "shipped_launchers": ("_launchers", "shipped_launchers"),
}

__getattr__, __dir__, __all__ = lazy_names(__name__, _NAMES)
del lazy_names  # a face offers its vocabulary, not its tools
