r"""Controllers of a design as python-control systems, and the closed loop.

Every controller is a ``control.StateSpace`` from the design's sensor signal (a
plant output name) to ``actuator_n``, the force pushing Payload away from
Inert.  Closing the loop uses ``control.feedback`` on those names.  The types and their
builders are registered in :mod:`lvctrl.design._registry`; this module builds a
design's controller for either axis on the vehicle it is given, closes loops, and
runs the design-file checks that need the frozen plant (:func:`check_design`,
:func:`load_design`).

* **PID** (negative feedback, realisable derivative, optionally leaky integral):
  :math:`K(s) = -\left(k_p + \frac{k_i}{s + \omega_l} + k_d\,\frac{s\,\omega_f}{s + \omega_f}\right)`.
* **PPF** (Goh & Caughey; thesis Eq. 21): filters
  :math:`\ddot\eta_i + 2\zeta_i\omega_i\dot\eta_i + \omega_i^2\eta_i = \omega_i^2 y`
  and force :math:`u = \sigma\,k_{IP}\sum_i g_i \eta_i`, :math:`\sigma = +1` (physical,
  positive position feedback) or :math:`-1` (``sscont3ppf``'s ``Bc < 0``).  The
  normalised gain is the DC loop gain
  :math:`\gamma = \sigma k_{IP} \sum_i g_i \, G_{yu}(0)`; the closed loop is
  statically stable only while :math:`\gamma < 1`.
* **LQR**: ``control.lqr`` on :math:`\int z^T W z + w_u u^2\,dt` with
  :math:`z = (a_P, a_1, x_P - x_I)` from the plant's own output rows, full state
  measured.
* **LQG**: that LQR gain on the steady-state Kalman estimate (process noise into the
  motor and aero channels, the chosen sensor with white noise):
  :math:`\dot{\hat x} = (A - BK - LC + LDK)\hat x + L y`, :math:`u = -K\hat x`; the
  cross-covariance that a sensor with direct feed-through of the disturbances has
  with the process noise is solved exactly (``lvctrl.design._registry.kalman_gain``;
  python-control 0.10's ``lqe`` raises on it, and lvctrl had folded it into the sensor
  noise, a conservative filter).

>>> shipped_design("lqg_32hz").controller_type
'lqg'
"""

from __future__ import annotations

import dataclasses
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .._kept import KeptByIdentity
from ..errors import FileFormatError, InputError
from ..model._axial import INPUTS, axial_chain, isolator_stiffness_damping
from ..model._lateral import lateral_chain
from ..model._massprops import check_flight_time
from ..model._modes import MODE_LABELS
from ..model._modes import modes as mode_history
from ..model._plant import check_axis, plant_at, plant_matrices
from ..model._vehicle import resolve_vehicle
from ._files import Design, is_shipped_name, parse_design, read_design, shipped_design_path, write_design
from ._registry import (
    BuildContext,
    Realization,
    controller_type,
    lqg_controller,
    lqr_gain,
    pid_controller,
    ppf_controller,
    with_washout,
)
from ._specs import LQGSpec, PIDSpec, PPFFilter, PPFSpec, StateSpaceSpec

__all__ = [
    "design_plant", "build_controller", "as_controller", "closed_loop", "pid_controller",
    "ppf_controller", "lqr_gain", "lqg_controller", "ppf_normalised_gain",
    "place_ppf", "DISTURBANCES", "close_loop", "ring_force_per_rad", "isolator_stiffness",
    "check_design", "load_design", "resolve_design", "design_from_dict", "shipped_design", "save_design",
    "LQGSpec", "PIDSpec", "PPFSpec", "controller_realization", "LOADED_DESIGNS", "clear_module_caches",
]

if TYPE_CHECKING:  # python-control is imported where a function needs it
    import control

#: Plant inputs that are disturbances (everything but the actuator).
DISTURBANCES = tuple(i for i in INPUTS if i != "actuator_n")


def design_plant(design: Design, t: float | None = None, vehicle=None, *, axis: str = "axial"):
    """The frozen plant (axial or lateral) with the design's isolator on ``vehicle``, at
    ``t`` (default: the design instant).

    Parameters
    ----------
    design : Design
        The design whose isolator the plant carries.
    t : float, optional
        The flight instant, s (default the design instant).
    vehicle : Vehicle, str or path, optional
        The vehicle (default the thesis vehicle).
    axis : {"axial", "lateral"}
        Which plant.

    Returns
    -------
    control.StateSpace
        The frozen plant, its inputs and outputs named.
    """
    t = design.design_time_s if t is None else t
    return plant_at(t, isolator_hz=design.isolator.freq_hz,
                    damping_ratio=design.isolator.damping_ratio, vehicle=vehicle, axis=axis)


def isolator_stiffness(design: Design, vehicle=None) -> float:
    """``k_IP = m_P (2 pi f)^2`` (N/m) of the design's isolator on the vehicle's payload:
    the stiffness an axial PPF gain is normalised to.

    Parameters
    ----------
    design : Design
        The design whose isolator frequency is used.
    vehicle : Vehicle, str or path, optional
        The vehicle whose payload mass sits on the isolator (default the thesis vehicle).

    Returns
    -------
    float
        ``k_IP``, N/m.
    """
    m_p = resolve_vehicle(vehicle).axial_layout.isolator_mass_kg  # thesis: payload.component_kg
    return isolator_stiffness_damping(design.isolator.freq_hz, 0.0, m_p)[0]


def ring_force_per_rad(design: Design, vehicle=None) -> float:
    """``K_rot / (2 r)``: the differential force (N) whose couple equals the ring's
    restoring torque per radian; the scale of a lateral PPF gain."""
    chain = lateral_chain(design.design_time_s, isolator_hz=design.isolator.freq_hz,
                          damping_ratio=design.isolator.damping_ratio, vehicle=vehicle)
    return float(chain.stiffness_n_m[chain.layout.isolator_row] / chain.forcing[chain.rocking.payload, 3])


def build_controller(design: Design, plant=None, *, axis: str = "axial", vehicle=None,
                     t_s: float | None = None):
    """The design's controller on one axis as a ``control.StateSpace`` (None if it has none
    there): :func:`controller_realization` as a python-control system; a gain schedule's
    controller at ``t_s`` (default: the design instant).

    Parameters
    ----------
    design : Design
        The design whose controller is built.
    plant : control.StateSpace, optional
        The plant LQR/LQG gains are computed on (default the design-instant plant).
    axis : {"axial", "lateral"}
        Which of the design's controllers.
    vehicle : Vehicle, str or path, optional
        The vehicle (default the thesis vehicle).
    t_s : float, optional
        A gain schedule's instant, s (default the design instant).

    Returns
    -------
    control.StateSpace or None
        ``u = K y`` from the named plant outputs to the force; None without a controller.
    """
    ctrl = controller_realization(design, plant, axis=axis, vehicle=vehicle)
    if ctrl is not None and hasattr(ctrl, "at"):
        design = resolve_design(design, vehicle)
        ctrl = ctrl.at(design.design_time_s if t_s is None else float(t_s))
    return None if ctrl is None else ctrl.to_statespace()


def controller_realization(design: Design, plant=None, *, axis: str = "axial",
                           vehicle=None) -> Realization | None:
    """The design's controller on one axis as plain matrices (None if it has none there).

    Built through the registry (:mod:`lvctrl.design._registry`) on ``vehicle`` (the
    thesis vehicle by default): a PPF's gains scale with that vehicle's isolator
    stiffness (or ring), LQR/LQG gains are computed on ``plant`` (default: the
    design-instant plant of that vehicle) and then kept fixed, as they would be in
    flight.  The lateral controller is the design's ``[lateral]`` table, on the
    differential actuators.

    Parameters
    ----------
    design : Design
        The design whose controller is built.
    plant : control.StateSpace, optional
        The plant LQR/LQG gains are computed on (default the design-instant plant).
    axis : {"axial", "lateral"}
        Which of the design's controllers.
    vehicle : Vehicle, str or path, optional
        The vehicle (default the thesis vehicle).

    Returns
    -------
    Realization or None
        The controller's matrices and its sensor outputs; None without a controller.
    """
    check_axis(axis)
    design = resolve_design(design, vehicle)
    veh = resolve_vehicle(vehicle)
    if plant is None:  # built once per design, vehicle and axis (an LQG's Riccati solves)
        return _design_realization(design, veh, axis)
    return _realization(design, plant, axis, veh)


@lru_cache(maxsize=64)
def _design_realization(design: Design, veh, axis: str) -> Realization | None:
    """:func:`controller_realization` on the design-instant plant, kept for the session (its
    arrays read-only: every flight of the design shares them)."""
    out = _realization(design, None, axis, veh)
    for m in (getattr(out, n, None) for n in ("A", "B", "C", "D")):  # a schedule keeps its points'
        if isinstance(m, np.ndarray):
            m.flags.writeable = False
    return out


def _realization(design: Design, plant, axis: str, veh) -> Realization | None:
    if axis == "axial":
        ctype, spec, sensor = design.controller_type, design.controller, design.sensor.output
        scale, states = (lambda: isolator_stiffness(design, veh)), veh.axial_layout.state_names
    else:
        if design.lateral is None:
            return None
        lat = design.lateral
        ctype, spec, sensor = lat.controller_type, lat.controller, lat.output
        scale, states = (lambda: ring_force_per_rad(design, veh)), veh.rocking.state_names
    ctx = BuildContext(sensor_output=sensor, ppf_scale=scale, states=states,
                       plant=lambda: design_plant(design, vehicle=veh, axis=axis)
                       if plant is None else plant)
    ctrl = controller_type(ctype).build(spec, ctx)
    if ctrl is None:
        return None
    if axis == "axial" and design.schedule:
        return _scheduled(design, veh, ctx)
    if axis == "axial":
        return with_washout(ctrl, design.sensor.washout_hz) if design.sensor.washout_hz else ctrl
    return Realization(ctrl.A, ctrl.B, ctrl.C, ctrl.D, ctrl.input_labels, ctrl.state_labels,
                       f"lateral_{ctrl.name}")


def _scheduled(design: Design, veh, ctx: BuildContext):
    """The design's gain schedule (:class:`lvctrl.design._schedule.ControllerSchedule`): each
    point's controller built as the fixed one is, an LQR/LQG on the plant at the point's
    instant; PID and PPF interpolated through their specs."""
    import dataclasses

    from ._schedule import ControllerSchedule, spec_interpolable

    entry = controller_type(design.controller_type)
    wash = design.sensor.washout_hz
    asked = []

    def build(spec, t=None):
        def plant():  # a builder that asks for the plant (LQR/LQG) gets the one at the point
            asked.append(True)
            return design_plant(design, t, vehicle=veh)

        r = entry.build(spec, dataclasses.replace(ctx, plant=plant))
        return with_washout(r, wash) if wash else r

    reals = [build(p.controller, p.t_s) for p in design.schedule]
    by_spec = not asked and spec_interpolable(design.controller)
    observer = None
    if design.controller_type == "lqg" and not wash:  # gains interpolated, the observer on the plant of now
        def plant_matrices_at(t):
            p = design_plant(design, t, vehicle=veh)
            return p.A, p.B, p.C, p.D

        # each point's LQG is ss(A - B_u K - L C + L D_u K, L, -K, 0): its gains are its B and -C
        observer = {"k": np.array([-r.C for r in reals]), "ell": np.array([r.B for r in reals]),
                    "row": veh.axial_layout.output_names.index(design.sensor.output),
                    "u": INPUTS.index("actuator_n"),
                    "plant_at": plant_matrices_at}
    return ControllerSchedule([p.t_s for p in design.schedule], reals, design.schedule_mode,
                              [p.controller for p in design.schedule] if by_spec else None,
                              build if by_spec else None, observer)


def as_controller(controller, feedback: str | None):
    """``controller`` in lvctrl's ``u = K y`` as a ``control.StateSpace``: as given with
    ``feedback=None`` (what :func:`build_controller` returns), else a python-control
    ``StateSpace`` or ``TransferFunction`` designed for ``feedback`` (``"negative"``:
    ``control.feedback(P, K)``; ``"positive"``: ``u = K y``), its inputs named after plant
    outputs."""
    if controller is None or feedback is None:
        return controller
    return StateSpaceSpec.from_lti(controller, feedback).realization().to_statespace()


def closed_loop(design: Design, t: float | None = None, *, controller=None, vehicle=None,
                axis: str = "axial", feedback: str | None = None) -> control.StateSpace:
    """Plant at ``t`` with the design's controller (designed at the design instant).

    Inputs: the plant's disturbances; outputs: every plant output and ``actuator_n``.
    Closed with ``control.feedback(plant, K, sign=+1)`` on the named sensor and
    actuator channels (``u = K y``); ``feedback`` solves the algebraic loop that an
    acceleration sensor's feed-through and a PID's proportional path make.  On the
    lateral axis, the lateral plant and the ``[lateral]`` controller (open if none).
    ``controller`` instead of the design's: see :func:`as_controller` for ``feedback``.

    Parameters
    ----------
    design : Design
        The design whose loop is closed.
    t : float, optional
        The flight instant, s (default: the design instant).
    controller : control.StateSpace or control.TransferFunction, optional
        Closed instead of the design's controller (see ``feedback``).
    vehicle : Vehicle, str or path, optional
        The vehicle (default the thesis vehicle).
    axis : {"axial", "lateral"}
        The axial loop or the lateral one.
    feedback : {"negative", "positive"}, optional
        How ``controller`` was designed (None: already lvctrl's ``u = K y``).

    Returns
    -------
    control.StateSpace
        The closed loop, its inputs and outputs named.
    """
    design = resolve_design(design, vehicle)
    plant = design_plant(design, t, vehicle, axis=axis)
    controller = as_controller(controller, feedback)
    ctrl = build_controller(design, axis=axis, vehicle=vehicle, t_s=t) if controller is None else controller
    suffix = "_closed" if axis == "axial" else "_lateral_closed"
    # python-control names may not hold a '.' (a generated design's "passive_30hz_z0.01")
    return close_loop(plant, ctrl, name=f"{design.name}{suffix}".replace(".", "p"))


def close_loop(plant: control.StateSpace, ctrl, *, name: str) -> control.StateSpace:
    """``plant`` (axial or lateral, input ``actuator_n``) closed by ``ctrl`` (or open if None).

    Inputs: the plant's other inputs; outputs: the plant's outputs and ``actuator_n``.
    """
    import control

    if ctrl is not None and getattr(ctrl, "dt", 0):
        raise InputError(f"controller: got a digital controller (dt = {ctrl.dt:g} s); allowed here: a "
                         "continuous-time one (the frozen-time tools; lvctrl.verify flies a digital one)")
    inputs = list(plant.input_labels)
    n_out = plant.noutputs
    u_col = inputs.index("actuator_n")
    # the plant with its actuator input passed through as an extra output
    aug = control.ss(plant.A, plant.B, np.vstack([plant.C, np.zeros((1, plant.nstates))]),
                     np.vstack([plant.D, np.eye(len(inputs))[[u_col]]]),
                     states=list(plant.state_labels), inputs=inputs,
                     outputs=list(plant.output_labels) + ["actuator_n"], name="plant")
    if ctrl is None:
        closed = aug
    else:
        rows = [aug.output_labels.index(n) for n in ctrl.input_labels]
        b = np.zeros((ctrl.nstates, n_out + 1))
        b[:, rows] = ctrl.B
        c = np.zeros((len(inputs), ctrl.nstates))
        c[u_col] = ctrl.C[0]
        d = np.zeros((len(inputs), n_out + 1))
        d[u_col, rows] = ctrl.D[0]
        k_emb = control.ss(ctrl.A, b, c, d, inputs=list(aug.output_labels),
                           outputs=list(aug.input_labels), name=ctrl.name)
        closed = control.feedback(aug, k_emb, sign=+1)
        closed = control.ss(closed.A, closed.B, closed.C, closed.D,
                            states=list(plant.state_labels) + [f"{ctrl.name}.{s}" for s in
                                                               ctrl.state_labels],
                            inputs=list(aug.input_labels), outputs=list(aug.output_labels))
    keep = [i for i, n in enumerate(inputs) if n != "actuator_n"]
    sub = closed[:, keep]
    return control.ss(sub.A, sub.B, sub.C, sub.D, states=list(closed.state_labels),
                      inputs=[inputs[i] for i in keep], outputs=list(closed.output_labels),
                      name=name)


def _dc_gain(a, b, c, d) -> np.ndarray:
    """``D - C A^-1 B``: the steady-state gain of a stable state space."""
    return d - c @ np.linalg.solve(a, b) if a.size else d


def ppf_normalised_gain(design: Design, vehicle=None) -> float:
    r"""DC loop gain :math:`\gamma = K(0) G_{yu}(0)` of a PPF design (static stability: < 1).

    Parameters
    ----------
    design : Design
        A PPF design.
    vehicle : Vehicle or path, optional
        The vehicle (default the thesis's).

    Returns
    -------
    float
        The DC loop gain (dimensionless).
    """
    from ._registry import ppf_realization

    veh = resolve_vehicle(vehicle)
    ctrl = ppf_realization(design.controller, isolator_stiffness(design, veh), design.sensor.output)
    chain = axial_chain(design.design_time_s, isolator_hz=design.isolator.freq_hz,
                        damping_ratio=design.isolator.damping_ratio, vehicle=veh)
    a, b, c, d = plant_matrices(chain, veh.earth.g0_m_s2)
    row, col = veh.axial_layout.output_names.index(design.sensor.output), INPUTS.index("actuator_n")
    g0 = _dc_gain(a, b[:, [col]], c[[row]], d[[row]][:, [col]])[0, 0]
    return float(_dc_gain(ctrl.A, ctrl.B, ctrl.C, ctrl.D)[0, 0] * g0)


def check_design(design: Design, vehicle=None) -> Design:
    """The design-file checks that need the frozen plant of ``vehicle``.

    The design instant lies inside the flight; a PPF is statically stable (normalised
    gain < 1); a ``[lateral]`` controller stabilises the lateral loop at the design
    instant.  Raises :class:`~lvctrl.errors.FileFormatError` naming the file and
    key; returns ``design``.
    """
    veh = resolve_vehicle(vehicle)
    try:
        check_flight_time("design_time_s", design.design_time_s, veh)
    except ValueError as err:
        raise FileFormatError(design.source, "design_time_s",
                              str(err).removeprefix("design_time_s: ")) from None
    ts = veh.environment.sample_time_s
    for i, point in enumerate(design.schedule):
        try:
            check_flight_time("t_s", point.t_s, veh)
        except ValueError as err:
            raise FileFormatError(design.source, f"schedule[{i}] t_s", str(err).removeprefix("t_s: ")) from None
        if abs(round(point.t_s / ts) * ts - point.t_s) > 1e-9:
            raise FileFormatError(design.source, f"schedule[{i}] t_s",
                                  f"got {point.t_s:g}; allowed: an instant on the {ts:g} s hold grid")
    if design.schedule:
        try:
            controller_realization(design, vehicle=veh)
        except ValueError as err:
            raise FileFormatError(design.source, "schedule", str(err).removeprefix("schedule: ")) from None
    if design.lateral is not None:
        worst = float(closed_loop(design, vehicle=veh, axis="lateral").poles().real.max())
        if worst >= 0:
            raise FileFormatError(
                design.source, "[lateral.controller]",
                f"the lateral closed loop is unstable at design_time_s = {design.design_time_s:g} s "
                f"(a pole at Re = {worst:.4g} 1/s); allowed: a stabilising controller",
            )
    if design.controller_type == "ppf":
        gamma = ppf_normalised_gain(design, veh)
        if gamma >= 1.0:
            raise FileFormatError(
                design.source, "[controller] filters",
                f"normalised PPF gain {gamma:.4g} >= 1; allowed: < 1 (the closed loop is "
                "statically stable only below 1)",
            )
    return design


def save_design(design: Design, path: str | Path, *, vehicle=None) -> Path:
    """Write ``design`` as a design file and return the path; what is written is read back and
    checked first (every check of :func:`load_design` on ``vehicle``, default the thesis vehicle),
    so a file that would not load is never written (a ``ValueError`` says why).

    Parameters
    ----------
    design : Design
        The design to write.
    path : str or path
        The file to write (its folder must exist).
    vehicle : Vehicle, str or path, optional
        The vehicle the written file is checked on (default the thesis vehicle).

    Returns
    -------
    pathlib.Path
        The file written.
    """
    return write_design(design, path, check=lambda d: check_design(d, vehicle))


def design_from_dict(data: dict, source: str = "<dict>", vehicle=None) -> Design:
    """A design from a parsed design file, with every check (:func:`check_design` on ``vehicle``)."""
    veh = resolve_vehicle(vehicle)
    return check_design(parse_design(data, source, veh.axial_layout.isolator_mass_kg), veh)


def load_design(path: str | Path, vehicle=None) -> Design:
    """Load and validate a design file (TOML) for ``vehicle`` (default: the thesis vehicle).

    Parameters
    ----------
    path : str or path
        The design file (TOML).
    vehicle : Vehicle, str or path, optional
        The vehicle its checks are made on (default the thesis vehicle).

    Returns
    -------
    Design
        The validated design.

    Raises
    ------
    FileNotFoundError
        If the file does not exist.
    FileFormatError
        Naming the file, the key, what was given and what is allowed.
    """
    veh = resolve_vehicle(vehicle)
    try:
        st = Path(path).stat()
        key = (str(path), str(Path(path).resolve()), st.st_mtime_ns, st.st_size)
    except (OSError, TypeError, ValueError):  # read_design names what is wrong with it
        key = None
    hit = None if key is None else LOADED_DESIGNS.get(veh, key)
    if hit is not None:
        return hit
    design = check_design(read_design(path, veh.axial_layout.isolator_mass_kg), veh)
    if key is not None:
        LOADED_DESIGNS.put(veh, key, design)
    return design


#: the design files :func:`load_design` keeps loaded, the 16 latest, by vehicle (a file changed
#: on disk, its modification time or size with it, is read again): a notebook's verify of a
#: file's path parsed and checked it on every call (2 ms of a 35 ms one-seed verify)
LOADED_DESIGNS = KeptByIdentity(16)

#: what :func:`lvctrl._caches.clear_caches` calls in this module
clear_module_caches = LOADED_DESIGNS.clear


def resolve_design(design: Design | str | Path, vehicle=None) -> Design:
    """Accept a loaded :class:`~lvctrl.design._files.Design`, a path to a design file, or the name
    of a shipped design (``"pid_32hz"``: :func:`shipped_design`, when no file of that name is
    here), loaded for ``vehicle``; anything else is a ``ValueError`` naming ``design``."""
    if isinstance(design, Design):
        if design.isolator.stiffness_n_m is None:
            return design
        # an isolator given as a spring: its frequency on this vehicle's payload
        iso = design.isolator.on(resolve_vehicle(vehicle).axial_layout.isolator_mass_kg)
        return design if iso is design.isolator else dataclasses.replace(design, isolator=iso)
    if not isinstance(design, (str, Path)):
        raise InputError(f"design: got {type(design).__name__} {design!r:.60}; allowed: a Design, a design file's "
                         "path or a shipped design's name")
    if isinstance(design, str) and is_shipped_name(design) and not Path(design).exists():
        return shipped_design(design, vehicle)
    return load_design(design, vehicle)


def shipped_design(name: str, vehicle=None) -> Design:
    """A design shipped with lvctrl (the files of ``designs/``, packaged), by name.

    ``baseline``, ``passive_30hz``, ``ppf_thesis_32hz``, ``pid_32hz``, ``lqg_32hz``, ...

    Parameters
    ----------
    name : str
        The design's name (its file's stem in ``designs/``).
    vehicle : Vehicle, str or path, optional
        The vehicle it is checked on (default the thesis vehicle).

    Returns
    -------
    Design
        The loaded design.
    """
    from importlib import resources

    with resources.as_file(shipped_design_path(name)) as path:
        return load_design(path, vehicle)


def place_ppf(design: Design, modes=("isolator",), *, gain: float = 0.1,
              damping_ratio: float = 0.1, convention: str = "physical", vehicle=None) -> PPFSpec:
    """PPF filters tuned to named modes of the design's frozen plant on ``vehicle``.

    One filter per label in ``modes`` (``lv1``, ``lv2``, ``isolator``, ``sub``),
    at that mode's natural frequency at the design instant, each with the given
    normalised ``gain`` and ``damping_ratio``.

    Parameters
    ----------
    design : Design or path
        The design whose frozen plant names the modes.
    modes : tuple of str
        The modes a filter is tuned to, each one of ``lvctrl.model.MODE_LABELS``.
    gain : float
        Each filter's normalised gain.
    damping_ratio : float
        Each filter's damping ratio, in [0, 1).
    convention : {"physical", "sscont3ppf"}
        How the PPF gain is normalised (:class:`~lvctrl.design._specs.PPFSpec`).
    vehicle : Vehicle or path, optional
        The vehicle (default the thesis's).

    Returns
    -------
    PPFSpec
        The controller spec, one filter per mode.
    """
    design = resolve_design(design, vehicle)
    bad = [m for m in modes if m not in MODE_LABELS]
    if bad:
        raise InputError(f"modes: got {bad[0]!r}; allowed: {', '.join(MODE_LABELS)}")
    hist = mode_history([design.design_time_s], isolator_hz=design.isolator.freq_hz,
                        damping_ratio=design.isolator.damping_ratio, vehicle=vehicle)
    return PPFSpec(filters=tuple(PPFFilter(freq_hz=float(hist[m][0]), damping_ratio=damping_ratio,
                                           gain=gain) for m in modes), convention=convention)
