"""Design files: a hybrid isolator (passive spring + active actuator) as TOML.

A design file holds the isolator, the instant the plant is frozen at, the
sensor, the actuator and the controller::

    name = "pid_32hz"
    design_time_s = 27.0

    [isolator]
    freq_hz = 32.0
    damping_ratio = 0.01

    [sensor]
    kind = "payload_accel"     # payload_accel | payload_accel_meas | stroke | payload_position | state
                               # | output (with output_name = "a_deck_m_s2": any plant output)
    washout_hz = 0.0           # optional: s / (s + 2 pi f) before the controller

    [actuator]                 # force between Inert and Payload
    force_limit_n = 2000.0     # optional

    [controller]
    type = "pid"               # none | pid | ppf | lqr | lqg | statespace
    ...

An optional ``[lateral]`` table adds a controller on the differential actuators
(``I_R = +u``, ``I_L = -u`` on the ring, see :mod:`lvctrl.model._lateral`), designed on
the frozen lateral plant::

    [lateral]
    sensor = "rocking_rate"    # rocking | rocking_rate | payload_top | state
    [lateral.controller]
    type = "pid"               # pid | ppf | lqr | lqg, the tables below
    ...

(units: N per rad, N per rad/s, N per m; ``lqr`` (full state, sensor ``state``) and
``lqg`` weights ``w_payload_accel``,
``w_sub_accel`` on the lateral accelerations and ``w_stroke`` on the rocking
angle, 1/rad^2; a PPF gain is normalised to the ring's ``K_rot / (2 r)``).

The controller types, their sensors and tables are registered in
:mod:`lvctrl.design._registry`.  This module reads and writes the files; the
checks that need the frozen plant (design instant inside the flight, PPF static
stability, a stabilising lateral loop) are :func:`lvctrl.design._controllers.check_design`,
which :func:`~lvctrl.design._controllers.load_design` runs.

Controller tables (units follow the sensor: N per m/s^2 for ``payload_accel``,
N per m for ``stroke`` / ``payload_position``):

* ``pid``: ``kp``, ``ki``, ``kd``, ``derivative_filter_hz``, ``integrator_leak_hz``
  (optional); the actuator force is
  ``u = -(kp + ki/(s + w_l) + kd s w_f/(s + w_f)) y`` (negative feedback).  On an
  accelerometer the integral is the payload velocity, and a pure integrator
  leaves a pole at s = 0 that nothing restores (and that an accelerometer bias
  would wind up): give it a leak well below the isolator (e.g. 0.5 Hz).
* ``ppf``: ``[[controller.filters]]`` with ``freq_hz``, ``damping_ratio``,
  ``gain`` (normalised to the isolator stiffness ``k_IP``), and ``convention``:
  ``"physical"`` (default: ``u = +k_IP sum g_i w_i^2 / (s^2 + 2 z_i w_i s + w_i^2) y``,
  positive position feedback) or ``"sscont3ppf"`` (the listing's sign, ``Bc < 0``,
  and, for the reference comparison, its plant; see :mod:`lvctrl.model._listings`).
* ``statespace``: any continuous LTI controller by its matrices ``A``, ``B``, ``C``, ``D``
  (lists of rows) from the plant outputs named in ``inputs`` to the force, designed
  for ``feedback = "negative"`` (python-control's ``control.feedback(P, K)``, the
  default) or ``"positive"`` (``u = +K y``); :meth:`lvctrl.design._specs.StateSpaceSpec.from_lti`
  makes one from a python-control system.
* ``lqr`` / ``lqg``: weights ``w_payload_accel`` (1/(m/s^2)^2), ``w_sub_accel``,
  ``w_stroke`` (1/m^2), ``w_force`` (1/N^2); ``lqg`` adds the Kalman filter's
  ``motor_noise_psd``, ``aero_noise_psd`` (N^2/Hz) and ``sensor_noise_psd``.

>>> [f for f in Design.__dataclass_fields__][:6]
['name', 'description', 'design_time_s', 'isolator', 'sensor', 'actuator']
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

from .._outputs import atomic_open
from .._validation import read_toml, require, table_to_dataclass
from ..errors import FileFormatError, InputError
from ._parts import ActuatorSpec, IsolatorSpec, LateralControl, SensorSpec
from ._registry import CONTROLLER_TYPES, LATERAL_SENSORS, SENSORS, controller_type
from ._specs import ControllerSpec

__all__ = [
    "Design", "parse_design", "read_design", "write_design", "design_to_toml", "design_to_dict", "SENSORS",
    "shipped_design_path", "CONTROLLER_TYPES", "LATERAL_SENSORS", "passive_design",
    "is_shipped_name",
]

#: What a design's name may be: it becomes part of output file names.
NAME_PATTERN = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.+@-]{0,99}")
#: What a description may not hold: it heads every report (a newline or an escape would break it)
CONTROL_CHARACTERS = re.compile(r"[\x00-\x1f\x7f-\x9f]")



@dataclass(frozen=True)
class Design:
    """A hybrid isolator design, as loaded from a design file.

    Attributes
    ----------
    name : str
        The design's name (it names output files: letters, digits and ``_ - . + @``).
    description : str
        One line heading every report.
    design_time_s : float
        The flight instant the controller is designed at, s (the frozen plant's).
    isolator : IsolatorSpec
        The passive isolator: its frequency, Hz, and damping ratio.
    sensor : SensorSpec
        What the axial controller reads.
    actuator : ActuatorSpec
        The force actuator and its limit, N.
    controller_type : str
        ``none`` (passive), ``pid``, ``ppf``, ``lqr``, ``lqg`` or ``statespace``.
    controller : PIDSpec, PPFSpec, LQGSpec, StateSpaceSpec or None
        The axial controller's parameters.
    source : str
        Where it was loaded from (``<memory>``: built in Python).
    lateral : LateralControl or None
        A controller on the differential actuators (None: the lateral loop is passive).
    schedule : tuple of SchedulePoint
        A gain schedule (below; empty: the fixed ``controller``).
    schedule_mode : {"interpolate", "hold"}
        How the schedule's points are flown between their instants.
    """

    name: str
    description: str
    design_time_s: float
    isolator: IsolatorSpec
    sensor: SensorSpec
    actuator: ActuatorSpec
    controller_type: str
    controller: ControllerSpec = None
    source: str = "<memory>"
    lateral: LateralControl | None = None
    #: a gain schedule: the controller (of ``controller_type``) at several flight instants,
    #: :class:`lvctrl.design._schedule.SchedulePoint` s in time order (empty: the fixed
    #: ``controller``), flown as ``schedule_mode`` says (:mod:`lvctrl.design._schedule`)
    schedule: tuple = ()
    schedule_mode: str = "interpolate"

    def __post_init__(self):
        """The checks that need no plant, so that no Design can be built that its own file would
        not load as (:func:`write_design` writes only what :func:`read_design` reads back)."""
        from ._schedule import SCHEDULE_MODES

        require(isinstance(self.name, str) and bool(NAME_PATTERN.fullmatch(self.name)) and ".." not in self.name,
                "name", self.name, "letters, digits and _ - . + @ (it names output files: no path separators)")
        require(isinstance(self.description, str) and not CONTROL_CHARACTERS.search(self.description), "description",
                self.description, "one line of text (no newline, tab or escape: it heads every report)")
        require(isinstance(self.design_time_s, (int, float)) and not isinstance(self.design_time_s, bool)
                and math.isfinite(self.design_time_s) and self.design_time_s >= 0, "design_time_s",
                self.design_time_s, "a time >= 0 s")
        for field_name, cls in (("isolator", IsolatorSpec), ("sensor", SensorSpec), ("actuator", ActuatorSpec)):
            require(isinstance(getattr(self, field_name), cls), field_name, getattr(self, field_name),
                    f"a {cls.__name__}")
        require(self.controller_type in CONTROLLER_TYPES, "controller_type", self.controller_type,
                ", ".join(CONTROLLER_TYPES))
        entry = controller_type(self.controller_type)
        spec_ok = self.controller is None if entry.spec is None else isinstance(self.controller, entry.spec)
        require(spec_ok, "controller", type(self.controller).__name__,
                f"a {entry.spec.__name__} for controller_type {self.controller_type!r}" if entry.spec
                else f"None for controller_type {self.controller_type!r}")
        require(self.sensor.kind in entry.sensors, "sensor", self.sensor.kind,
                f"a sensor a {self.controller_type} controller can use: {', '.join(entry.sensors)}")
        require(self.schedule_mode in SCHEDULE_MODES, "schedule_mode", self.schedule_mode, ", ".join(SCHEDULE_MODES))
        require(not self.schedule or entry.spec is not None, "schedule", len(self.schedule),
                "no points for a passive design")
        last = -math.inf
        for i, point in enumerate(self.schedule):
            require(isinstance(point.controller, type(self.controller)), f"schedule[{i}] controller",
                    type(point.controller).__name__, f"a {type(self.controller).__name__}, the design's type")
            require(math.isfinite(point.t_s) and point.t_s > last, f"schedule[{i}] t_s", point.t_s,
                    "instants in increasing order")
            last = point.t_s

    @property
    def is_passive(self) -> bool:
        return self.controller_type == "none"


def passive_design(freq_hz: float, damping_ratio: float, *, name: str | None = None,
                   description: str = "passive isolator", design_time_s: float = 27.0,
                   source: str = "<passive>") -> Design:
    """A passive isolator at ``freq_hz`` with ``damping_ratio`` and no controller: the one
    constructor of a passive design (the sweeps' isolators, the hard-mount baseline
    :func:`lvctrl.sim._verification.verify.baseline_design`, a design's passive twin in
    :func:`lvctrl.compare <lvctrl.studies._compare.compare>`).

    Parameters
    ----------
    freq_hz : float
        The isolator's frequency on the payload, Hz (> 0).
    damping_ratio : float
        Its damping ratio, in [0, 1).
    name : str, optional
        The design's name (default ``passive_<freq>hz_z<damping>``).
    description : str
        What it is.
    design_time_s : float
        Its design instant, s (a passive loop's numbers do not depend on it).
    source : str
        Where it came from (a file's path, or ``<...>``).

    Returns
    -------
    Design
        A design of ``controller_type = "none"``.

    Examples
    --------
    >>> d = passive_design(30.0, 0.01)
    >>> d.name, d.controller_type, d.isolator.freq_hz
    ('passive_30hz_z0.01', 'none', 30.0)
    """
    return Design(name=f"passive_{freq_hz:g}hz_z{damping_ratio:g}" if name is None else name,
                  description=description, design_time_s=design_time_s,
                  isolator=IsolatorSpec(float(freq_hz), float(damping_ratio)), sensor=SensorSpec("payload_accel"),
                  actuator=ActuatorSpec(), controller_type="none", controller=None, source=source)


def _lateral(table, source: str) -> LateralControl:
    if not isinstance(table, dict):
        raise FileFormatError(source, "[lateral]", f"got {table!r}; expected a table")
    unknown = sorted(set(table) - {"sensor", "controller"})
    if unknown:
        raise FileFormatError(source, f"[lateral] {unknown[0]}",
                              "unknown key; allowed keys are controller, sensor")
    sensor = table.get("sensor")
    if sensor not in LATERAL_SENSORS:
        raise FileFormatError(source, "[lateral] sensor",
                              f"got {sensor!r}; allowed: {', '.join(LATERAL_SENSORS)}")
    ctrl = table.get("controller")
    ctype = ctrl.get("type") if isinstance(ctrl, dict) else None
    lateral_types = [n for n, e in CONTROLLER_TYPES.items() if e.lateral_sensors]
    if ctype not in lateral_types:
        raise FileFormatError(source, "[lateral.controller] type",
                              f"got {ctype!r}; allowed: {', '.join(lateral_types)}")
    usable = CONTROLLER_TYPES[ctype].lateral_sensors
    if sensor not in usable:
        raise FileFormatError(source, "[lateral] sensor",
                              f"got {sensor!r} for a {ctype} controller; allowed: {', '.join(usable)}")
    _, spec = _controller(ctrl, source, None, section="lateral.controller")
    return LateralControl(sensor=sensor, controller_type=ctype, controller=spec)


def _controller(table, source: str, sensor: SensorSpec | None, section: str = "controller"):
    if not isinstance(table, dict):
        raise FileFormatError(source, f"[{section}]", f"got {table!r}; expected a table")
    ctype = table.get("type")
    if ctype not in CONTROLLER_TYPES:
        raise FileFormatError(
            source, f"[{section}] type", f"got {ctype!r}; allowed: {', '.join(CONTROLLER_TYPES)}"
        )
    entry = controller_type(ctype)
    if sensor is not None and sensor.kind not in entry.sensors:
        raise FileFormatError(
            source, "[sensor] kind",
            f"got {sensor.kind!r}, which a {ctype} controller cannot use; "
            f"allowed: {', '.join(entry.sensors)}",
        )
    rest = {k: v for k, v in table.items() if k != "type"}
    return ctype, entry.read(rest, source, section)


def _isolator(table, source: str, mass_kg: float | None) -> IsolatorSpec:
    """The ``[isolator]`` table: ``freq_hz`` and ``damping_ratio``, or ``stiffness_n_m`` and
    ``damping_n_s_m`` evaluated on ``mass_kg`` (default the thesis vehicle's payload)."""
    if not isinstance(table, dict) or "stiffness_n_m" not in table:
        extra = sorted(set(table) - {"freq_hz", "damping_ratio"}) if isinstance(table, dict) else []
        if extra:
            raise FileFormatError(source, f"[isolator] {extra[0]}", "unknown key; allowed keys are damping_ratio, "
                                  "freq_hz (a frequency), or damping_n_s_m, stiffness_n_m (a spring)")
        return table_to_dataclass(IsolatorSpec, table, source=source, section="isolator")
    extra = sorted(set(table) - {"stiffness_n_m", "damping_n_s_m"})
    if extra or "damping_n_s_m" not in table:
        raise FileFormatError(source, "[isolator]", f"got {sorted(table)!r}; allowed: freq_hz and damping_ratio "
                              "(a frequency), or stiffness_n_m and damping_n_s_m (a spring and a damper)")
    if mass_kg is None:
        from ..model._vehicle import resolve_vehicle

        mass_kg = resolve_vehicle(None).axial_layout.isolator_mass_kg
    for key in ("stiffness_n_m", "damping_n_s_m"):
        if isinstance(table[key], bool) or not isinstance(table[key], (int, float)):
            raise FileFormatError(source, f"[isolator] {key}", f"got {table[key]!r}; allowed: a number")
    try:
        return IsolatorSpec.spring(float(table["stiffness_n_m"]), float(table["damping_n_s_m"]), float(mass_kg))
    except ValueError as err:
        raise FileFormatError(source, "[isolator]", str(err)) from None


def parse_design(data: dict, source: str = "<dict>", isolator_mass_kg: float | None = None) -> Design:
    """Build and validate a :class:`Design` from a parsed design file.

    Checks the file's keys and values; the checks that need the frozen plant are
    :func:`lvctrl.design._controllers.check_design` (run by :func:`~lvctrl.design._controllers.load_design`).
    ``isolator_mass_kg``: the payload mass an isolator given as a spring is evaluated on
    (default the thesis vehicle's).
    """
    allowed = {"name", "description", "design_time_s", "isolator", "sensor", "actuator",
               "controller", "lateral", "schedule", "schedule_mode"}
    unknown = sorted(set(data) - allowed)
    if unknown:
        raise FileFormatError(source, unknown[0],
                              f"unknown key; allowed keys are {', '.join(sorted(allowed))}")
    for key in ("name", "design_time_s", "isolator", "sensor", "controller"):
        if key not in data:
            raise FileFormatError(source, key, "missing required key")
    if not isinstance(data["name"], str):
        raise FileFormatError(source, "name", f"got {data['name']!r}; expected a string")
    if not NAME_PATTERN.fullmatch(data["name"]) or ".." in data["name"]:
        raise FileFormatError(source, "name", f"got {data['name']!r}; allowed: letters, digits and "
                              "_ - . + @ (it names output files: no path separators, no '..')")
    t = data["design_time_s"]
    if isinstance(t, bool) or not isinstance(t, (int, float)) or not math.isfinite(t) or t < 0:
        raise FileFormatError(source, "design_time_s", f"got {t!r}; allowed: a time >= 0 s")
    text = data.get("description", "")
    if not isinstance(text, str) or CONTROL_CHARACTERS.search(text):
        raise FileFormatError(source, "description", f"got {text!r}; allowed: one line of text (no newline, tab or "
                              "escape: it heads every report)")
    iso = _isolator(data["isolator"], source, isolator_mass_kg)
    sensor = table_to_dataclass(SensorSpec, data["sensor"], source=source, section="sensor")
    act = table_to_dataclass(ActuatorSpec, data.get("actuator", {}), source=source,
                             section="actuator")
    ctype, spec = _controller(data["controller"], source, sensor)
    lateral = _lateral(data["lateral"], source) if "lateral" in data else None
    points, mode = _schedule(data, source, sensor, ctype)
    try:
        return Design(
            name=data["name"], description=text,
            design_time_s=float(t), isolator=iso, sensor=sensor, actuator=act,
            controller_type=ctype, controller=spec, source=source, lateral=lateral,
            schedule=points, schedule_mode=mode,
        )
    except ValueError as err:  # what only the whole design can check, named in the file
        key, _, rest = str(err).partition(": ")
        raise FileFormatError(source, key, rest or str(err)) from None


def _schedule(data: dict, source: str, sensor: SensorSpec, ctype: str) -> tuple[tuple, str]:
    """The ``[[schedule]]`` points and ``schedule_mode`` of a design file, checked."""
    from ._schedule import SCHEDULE_MODES, SchedulePoint

    mode = data.get("schedule_mode", "interpolate")
    if mode not in SCHEDULE_MODES:
        raise FileFormatError(source, "schedule_mode", f"got {mode!r}; allowed: {', '.join(SCHEDULE_MODES)}")
    table = data.get("schedule", [])
    if not isinstance(table, list) or not all(isinstance(p, dict) for p in table):
        raise FileFormatError(source, "schedule", f"got {table!r}; expected [[schedule]] tables")
    if table and ctype == "none":
        raise FileFormatError(source, "schedule", "given for a passive design; allowed: a controller to schedule")
    points, last = [], -math.inf
    for i, point in enumerate(table):
        where = f"schedule[{i}]"
        unknown = sorted(set(point) - {"t_s", "controller"})
        if unknown:
            raise FileFormatError(source, f"{where} {unknown[0]}", "unknown key; allowed keys are controller, t_s")
        t = point.get("t_s")
        if isinstance(t, bool) or not isinstance(t, (int, float)) or not math.isfinite(t) or t < 0:
            raise FileFormatError(source, f"{where} t_s", f"got {t!r}; allowed: a time >= 0 s")
        if t <= last:
            raise FileFormatError(source, f"{where} t_s", f"got {t!r} after {last:g}; allowed: instants in "
                                  "increasing order")
        if "controller" not in point:
            raise FileFormatError(source, f"{where} controller", "missing required key")
        ptype, pspec = _controller(point["controller"], source, sensor, section=f"{where}.controller")
        if ptype != ctype:
            raise FileFormatError(source, f"{where}.controller type",
                                  f"got {ptype!r}; allowed: {ctype!r}, the design's controller type")
        points.append(SchedulePoint(float(t), pspec))
        last = t
    return tuple(points), mode


def read_design(path: str | Path, isolator_mass_kg: float | None = None) -> Design:
    """Read a design file (TOML) and check its keys and values (not the plant checks);
    ``isolator_mass_kg`` as :func:`parse_design`.

    Raises
    ------
    FileNotFoundError
        If the file does not exist.
    FileFormatError
        Naming the file, the key, what was given and what is allowed.
    """
    return parse_design(read_toml(path, "design"), source=str(path), isolator_mass_kg=isolator_mass_kg)


def is_shipped_name(text: str) -> bool:
    """Whether ``text`` names a shipped design (``pid_32hz``, ``lqg_32hz`` ...: the packaged
    ``designs/*.toml`` stems)."""
    from importlib import resources

    if not text or "/" in text or "\\" in text or text.endswith(".toml"):
        return False
    return (resources.files("lvctrl") / "data" / "designs" / f"{text}.toml").is_file()


def shipped_design_path(name: str):
    """The packaged copy of a design of ``designs/`` (a ``Traversable``), by name."""
    from importlib import resources

    folder = resources.files("lvctrl") / "data" / "designs"
    ref = folder / f"{name}.toml"
    if not ref.is_file():
        names = sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))
        raise InputError(f"shipped design: got {name!r}; allowed: {', '.join(names)}")
    return ref


def _controller_table(ctype: str, spec, section: str) -> dict:
    """The ``[controller]`` table of a spec (through its registry entry's writer)."""
    table = {"type": ctype}
    for header, values in controller_type(ctype).write(spec, section):
        if header:  # an array of tables, e.g. [[controller.filters]]
            table.setdefault(header.strip("[]").rsplit(".", 1)[1], []).append(dict(values))
        else:
            table.update(values)
    return table


def design_to_dict(design: Design) -> dict:
    """The design file's tables as a dictionary (what :func:`parse_design` reads)."""
    data = {"name": design.name, "description": design.description,
            "design_time_s": float(design.design_time_s),
            "isolator": ({"freq_hz": design.isolator.freq_hz, "damping_ratio": design.isolator.damping_ratio}
                         if design.isolator.stiffness_n_m is None else
                         {"stiffness_n_m": design.isolator.stiffness_n_m,
                          "damping_n_s_m": design.isolator.damping_n_s_m}),
            "sensor": {"kind": design.sensor.kind,
                       **({"washout_hz": design.sensor.washout_hz} if design.sensor.washout_hz else {}),
                       **({"output_name": design.sensor.output_name} if design.sensor.output_name else {})},
            "actuator": {"force_limit_n": design.actuator.force_limit_n},
            "controller": _controller_table(design.controller_type, design.controller, "controller")}
    lat = design.lateral
    if lat is not None:
        data["lateral"] = {"sensor": lat.sensor, "controller": _controller_table(
            lat.controller_type, lat.controller, "lateral.controller")}
    if design.schedule:
        data["schedule_mode"] = design.schedule_mode
        data["schedule"] = [{"t_s": float(p.t_s), "controller": _controller_table(
            design.controller_type, p.controller, "schedule.controller")} for p in design.schedule]
    return data


def design_to_toml(design: Design) -> str:
    """The design file text of ``design`` (round-trips through :func:`~lvctrl.design._controllers.load_design`).

    Written by ``tomli-w``, so any text (a description with newlines or quotes) and any
    number is valid TOML.
    """
    import tomli_w

    return tomli_w.dumps(design_to_dict(design))


def write_design(design: Design, path: str | Path, *, check=None) -> Path:
    """Write ``design`` as a design file (:func:`design_to_toml`); returns the path.

    The text is read back first (:func:`parse_design`, then ``check`` of the design read, if
    given: :func:`~lvctrl.design._controllers.save_design` passes the checks that need the frozen plant), so a file
    that would not load is never written: a ``ValueError`` says why.
    """
    import tomllib

    path = Path(path)
    text = design_to_toml(design)
    try:
        back = parse_design(tomllib.loads(text), source=str(path), isolator_mass_kg=design.isolator.on_mass_kg)
        if check is not None:
            check(back)
    except ValueError as err:
        raise InputError(f"design {design.name!r}: not written to {str(path)!r}, it would not load ({err})") from None
    with atomic_open(path, "w") as fh:
        fh.write(text)
    return path
