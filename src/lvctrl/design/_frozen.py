"""The frozen closed loop of a design at one instant: its RMS under the environment, its
margins, its poles with the modes they belong to, and its transmissibility
(:mod:`lvctrl.design._analysis` builds the tuning, the robustness over the flight and the
reports on them).

The RMS here is the frequency-domain one of the frozen closed loop,
:math:`\\sigma^2 = \\int_0^{f_{max}} \\sum_j S_j(f) |G_j(j 2\\pi f)|^2 df + \\tfrac12 |G_M(j 2\\pi 50)|^2 A^2`,
with the environment's force PSDs at the instant (:func:`~lvctrl.flight._environment.force_psd`)
and the resonant-burn line of amplitude A; it is what the time-domain RMS of a
long stationary record at that instant would converge to.

>>> from lvctrl.design._controllers import shipped_design
>>> m = stability_margins(shipped_design("pid_32hz"))
>>> round(m["phase_margin_deg"], 1), m["gain_margin_db"]  # no phase crossover: no gain margin
(76.2, inf)
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np
from scipy.optimize import linear_sum_assignment

from .._blas import one_blas_thread
from ..errors import InputError
from ..flight._environment import force_psd
from ..flight._integrate import fly
from ..model._axial import axial_chain
from ..model._listings import sscont3ppf_matrices
from ..model._modes import chain_modes, label_by_energy
from ..model._vehicle import resolve_vehicle
from ._controllers import (
    DISTURBANCES,
    as_controller,
    build_controller,
    closed_loop,
    design_plant,
    resolve_design,
)
from ._files import Design
from ._margins import loop_margins, loop_poles, model_band_top_hz, response

if TYPE_CHECKING:  # python-control is imported where a function needs it
    import control

__all__ = ["frozen_rms", "stability_margins", "pole_table", "transmissibility", "PoleRow", "closed_loop_poles",
           "frozen_grid_hz", "static_force", "StaticForce", "listing_closed_loop", "loop_transfer", "actuator_loop"]


def loop_transfer(design: Design, t: float | None = None, *, controller=None,
                  vehicle=None, feedback: str | None = None, axis: str = "axial") -> control.StateSpace:
    """Loop transfer ``L = -K G_yu`` broken at the actuator, in python-control's
    negative-feedback convention (the closed loop's characteristic equation is ``1 + L = 0``;
    margins and root locus use L).

    Any controller lvctrl flies: it drives one actuator, so L is single-input single-output
    whatever it reads (one sensor, several, or the full state).  A digital controller's loop is
    on the plant sampled by a zero-order hold at its period, its computation delay a unit delay
    (``actuator_loop``).  ``controller`` instead of the design's (:func:`~lvctrl.design._controllers.as_controller` for
    ``feedback``); the plant frozen at ``t`` (default the design instant), the controller a gain
    schedule's there.

    Parameters
    ----------
    design : Design or path
        The design (a file's path, or a loaded one).
    t : float, optional
        The frozen instant, s (default the design instant).
    controller : python-control system, optional
        Closed instead of the design's controller (see ``feedback``).
    vehicle : Vehicle or path, optional
        The vehicle (default the thesis's).
    feedback : {"negative", "positive"}, optional
        How ``controller`` was designed (:func:`~lvctrl.design._controllers.as_controller`).
    axis : {"axial", "lateral"}
        The loop broken.

    Returns
    -------
    control.StateSpace
        The loop transfer ``L``, single-input single-output (continuous, or at a digital
        controller's period).
    """
    design = resolve_design(design, vehicle)
    controller = as_controller(controller, feedback)
    ctrl = build_controller(design, axis=axis, vehicle=vehicle, t_s=t) if controller is None else controller
    if ctrl is None:
        raise InputError(f"design {design.name!r}: got no {axis} controller; allowed: a design with one "
                         "(a passive isolator has no loop to break)")
    return actuator_loop(design_plant(design, t, vehicle, axis=axis), ctrl)


def actuator_loop(plant: control.StateSpace, ctrl) -> control.StateSpace:
    """``L = -K G`` of ``plant`` (input ``actuator_n``) and the controller ``ctrl`` (lvctrl's
    ``u = K y``, its inputs named after plant outputs or, full-state, plant states): the loop
    broken at the actuator.  With a digital ``ctrl`` (``dt > 0``) the plant is sampled by a
    zero-order hold at ``dt`` (``control.c2d``) and a computation delay (``delay``) is a unit
    delay before the force."""
    import control

    u = list(plant.input_labels).index("actuator_n")
    names = list(ctrl.input_labels)
    outputs, states = list(plant.output_labels), list(plant.state_labels)
    if all(n in outputs for n in names):
        rows = [outputs.index(n) for n in names]
        c, d = np.asarray(plant.C)[rows], np.asarray(plant.D)[rows][:, [u]]
    elif all(n in states for n in names):
        c, d = np.eye(plant.nstates)[[states.index(n) for n in names]], np.zeros((len(names), 1))
    else:
        bad = next(n for n in names if n not in outputs)
        raise InputError(f"controller: got an input {bad!r}, which no plant output is; allowed: "
                         f"{', '.join(outputs)}")
    g = control.ss(plant.A, np.asarray(plant.B)[:, [u]], c, d)
    dt = float(getattr(ctrl, "dt", 0.0) or 0.0)
    k = control.ss(ctrl.A, ctrl.B, ctrl.C, ctrl.D, *([dt] if dt else []))
    if dt:
        g = control.c2d(g, dt, "zoh")
        if getattr(ctrl, "delay", False):
            g = control.series(g, control.ss([[0.0]], [[1.0]], [[1.0]], [[0.0]], dt))
    return -control.series(g, k)


def frozen_grid_hz(top_hz: float) -> np.ndarray:
    """The frequencies (Hz) a frozen RMS integrates over: 0.1 Hz steps to 120 Hz, 0.25 Hz steps
    to ``top_hz`` (the model's band, :func:`lvctrl.design._margins.model_band_top_hz`: the hard
    mount's 209 Hz mode and the held noise's content above the 200 Hz Nyquist frequency of its
    samples are in it)."""
    return np.concatenate([np.linspace(0.5, 120.0, 1196), np.arange(120.25, top_hz + 1e-9, 0.25)])


@lru_cache(maxsize=4)
def _flight(t_end: float, vehicle):
    return fly(vehicle, t_end=t_end)


def _flight_covering(t: float, vehicle):
    return _flight(float(max(90.0, np.ceil(t) + 1.0)), resolve_vehicle(vehicle))


@one_blas_thread
def frozen_rms(design: Design, t: float | None = None, *, controller=None,
               outputs=("a_payload_g", "a_sub_g"), vehicle=None, feedback: str | None = None) -> dict:
    """RMS of ``outputs`` of the frozen closed loop under the environment at ``t``
    (``controller``, ``feedback``: :func:`lvctrl.design._controllers.as_controller`).

    The environment's force PSDs (:func:`~lvctrl.flight._environment.force_psd`, the held noise's
    ``sinc^2`` included) through the closed loop, integrated over ``frozen_grid_hz`` up to
    the top of the model's band (at least 1 kHz), plus the resonant-burn line.  A digital
    controller has no frozen RMS here (a ``ValueError``): its RMS on the flight is
    :func:`~lvctrl.sim._verification.verify.verify`'s.

    Parameters
    ----------
    design : Design or path
        The design (a file's path, or a loaded one).
    t : float, optional
        The frozen instant, s (default the design instant).
    controller : python-control system, optional
        Closed instead of the design's controller (see ``feedback``).
    outputs : tuple of str
        The closed loop's outputs whose RMS is computed (``a_payload_g``, ``actuator_n``, ...).
    vehicle : Vehicle or path, optional
        The vehicle (default the thesis's).
    feedback : {"negative", "positive"}, optional
        How ``controller`` was designed (:func:`lvctrl.design._controllers.as_controller`).

    Returns
    -------
    dict
        Output name -> its RMS, in the output's unit (g, N, m).
    """
    design = resolve_design(design, vehicle)
    t = design.design_time_s if t is None else float(t)
    cl = closed_loop(design, t, controller=controller, vehicle=vehicle, feedback=feedback)
    flight = _flight_covering(t, vehicle)
    freq = frozen_grid_hz(model_band_top_hz(design_plant(design, t, vehicle)))
    psd_m, psd_a, line = force_psd(flight, t, freq)
    im, ia = DISTURBANCES.index("motor_noise_n"), DISTURBANCES.index("aero_noise_n")
    rows = [cl.output_labels.index(name) for name in outputs]
    cols = [im, ia]
    a, b, c, d = cl.A, np.asarray(cl.B)[:, cols], np.asarray(cl.C)[rows], np.asarray(cl.D)[rows][:, cols]
    s = 2j * np.pi * np.append(freq, 50.0)
    with np.errstate(all="ignore"):
        h = np.abs(response(a, b, c, d, s))  # (outputs, 2, freqs + the 50 Hz line)
    out = {}
    for k, name in enumerate(outputs):
        var = np.trapezoid(psd_m * h[k, 0, :-1] ** 2 + psd_a * h[k, 1, :-1] ** 2, freq)
        var += 0.5 * (h[k, 0, -1] * line) ** 2
        out[name] = float(np.sqrt(var)) if np.isfinite(var) else float("nan")
    return out


def stability_margins(design: Design, t: float | None = None, *, controller=None,
                      vehicle=None, feedback: str | None = None, axis: str = "axial",
                      disk: bool | None = None) -> dict:
    """Worst gain margin (dB) and phase margin (deg) over every crossover of the loop broken at
    the actuator (:func:`lvctrl.design._frozen.loop_transfer`), in the frequencies the model
    holds (:func:`lvctrl.design._margins.loop_margins`: to twice the plant's highest mode and at
    least 1 kHz, or a digital loop's Nyquist frequency).

    Any controller: continuous or digital (on the sampled plant), one sensor or several;
    ``disk`` (default: for a controller of several inputs) adds the disk margins.  Lightly damped
    modes make several crossovers; the phase margin at a gain crossover is the angle from the -1
    point, ``180 - |wrap(angle L)|``, the gain margin at a phase crossover ``-20 log10 |L|``; the
    smallest of each is returned.

    Parameters
    ----------
    design : Design
        The design whose loop is broken at the actuator.
    t : float, optional
        The flight instant, s, the plant is frozen at (default: the design instant).
    controller : control.StateSpace or control.TransferFunction, optional
        Used instead of the design's controller (see ``feedback``).
    vehicle : Vehicle, str or path, optional
        The vehicle (default the thesis vehicle).
    feedback : {"negative", "positive"}, optional
        How ``controller`` was designed (None: already lvctrl's ``u = K y``).
    axis : {"axial", "lateral"}
        The loop: the axial actuator, or the lateral controller on the differential actuators.
    disk : bool, optional
        Also the symmetric disk margins (default: for a controller of several inputs).

    Returns
    -------
    dict
        ``gain_margin_db`` and ``phase_margin_deg`` (inf where the loop has no crossover) at
        ``phase_crossover_hz`` and ``gain_crossover_hz``, the band searched ``band_hz`` and
        ``above_band``, and with ``disk`` ``disk_gain_margin_db``, ``disk_phase_margin_deg``.
    """
    design = resolve_design(design, vehicle)
    controller = as_controller(controller, feedback)
    ctrl = build_controller(design, axis=axis, vehicle=vehicle, t_s=t) if controller is None else controller
    plant = design_plant(design, t, vehicle, axis=axis)
    loop = loop_transfer(design, t, controller=ctrl, vehicle=vehicle, axis=axis)
    multi = ctrl is not None and len(ctrl.input_labels) > 1
    return loop_margins(loop, (0.0, model_band_top_hz(plant)), disk=multi if disk is None else disk)


@dataclass(frozen=True)
class StaticForce:
    """The isolator's quasi-static load at one instant (:func:`static_force`): thrust and drag
    held, the closed loop at rest relative to the accelerating vehicle.

    Attributes
    ----------
    t_s : float
        The flight instant, s.
    thrust_n, drag_n : float
        The thrust and the drag there, N.
    stroke_m : float
        The isolator's quasi-static deflection (stroke), m.
    spring_n : float
        What its passive spring carries, ``k_IP * stroke``, N.
    actuator_n : float
        The controller's static force, N (0 for a loop that does not act on a constant
        deflection: an accelerometer's, a washed-out sensor's; NaN where the controller has a
        pole at DC).
    """

    t_s: float
    thrust_n: float
    drag_n: float
    stroke_m: float
    spring_n: float
    actuator_n: float

    @property
    def pushes(self) -> bool:
        """The controller holds a static force of at least 1 % of the spring's (or 1 N)."""
        return bool(np.isfinite(self.actuator_n) and abs(self.actuator_n) >= max(1.0, 0.01 * abs(self.spring_n)))


def _dc(a, b, c, d, dt: float) -> np.ndarray:
    """The steady-state gain of a state space: ``D + C (I - A)^-1 B`` digital, ``D - C A^-1 B``
    continuous (NaN where it has a pole at DC)."""
    a, b, c, d = (np.asarray(x, dtype=float) for x in (a, b, c, d))
    if not a.size:
        return d
    m = np.eye(a.shape[0]) - a if dt else -a
    if np.linalg.cond(m) > 1e12:
        return np.full(d.shape, np.nan)
    return d + c @ np.linalg.solve(m, b)


def static_force(design: Design, t: float | None = None, *, vehicle=None) -> StaticForce:
    """The quasi-static deflection of the isolator under the thrust and drag at ``t`` and the
    static force the design's controller holds against it: the closed loop's steady state,
    ``u = K(0) (I - G_yu(0) K(0))^-1 G_yd(0) d`` with ``d`` the thrust and the drag (the
    plant is relative to the vehicle's accelerating centre of mass, so it has a steady state).
    A PPF on position pushes back against the thrust-compressed isolator; an accelerometer
    loop holds no static force (its sensor reads no constant relative acceleration).

    Parameters
    ----------
    design : Design
        The design.
    t : float, optional
        The flight instant, s (default the design instant).
    vehicle : Vehicle, str or path, optional
        The vehicle (default the thesis vehicle).

    Returns
    -------
    StaticForce
    """
    design = resolve_design(design, vehicle)
    t = design.design_time_s if t is None else float(t)
    veh = resolve_vehicle(vehicle)
    flight = _flight_covering(t, veh)
    plant = design_plant(design, t, veh)
    ins, outs = list(plant.input_labels), list(plant.output_labels)
    g = _dc(plant.A, plant.B, plant.C, plant.D, 0.0)
    load = np.zeros(len(ins))
    thrust, drag = float(flight.thrust_n(t)), float(flight.drag_n(t))
    load[ins.index("thrust_n")], load[ins.index("drag_n")] = thrust, drag
    ui = ins.index("actuator_n")
    ctrl = build_controller(design, vehicle=veh, t_s=t)
    force = 0.0
    if ctrl is not None:
        names = list(ctrl.input_labels)
        states = list(plant.state_labels)
        if all(n in outs for n in names):
            rows = [outs.index(n) for n in names]
            y_d, y_u = g[rows] @ load, g[rows, ui]
        else:  # a full-state controller: the plant's steady state
            a, b = np.asarray(plant.A, dtype=float), np.asarray(plant.B, dtype=float)
            x = -np.linalg.solve(a, b)
            idx = [states.index(n) for n in names]
            y_d, y_u = x[idx] @ load, x[idx, ui]
        dt = float(getattr(ctrl, "dt", 0.0) or 0.0)
        k = _dc(ctrl.A, ctrl.B, ctrl.C, ctrl.D, dt)[0]
        with np.errstate(all="ignore"):
            den = 1.0 - float(k @ y_u)
            force = float(k @ y_d) / den if np.all(np.isfinite(k)) and abs(den) > 1e-12 else float("nan")
    si = outs.index("stroke_m")
    stroke = float(g[si] @ load + (g[si, ui] * force if np.isfinite(force) else 0.0))
    from ._controllers import isolator_stiffness

    return StaticForce(t, thrust, drag, stroke, isolator_stiffness(design, veh) * stroke, force)


@dataclass(frozen=True)
class PoleRow:
    label: str
    freq_hz: float
    damping_ratio: float
    real_rad_s: float


def _s_plane(z: np.ndarray, dt: float) -> np.ndarray:
    """A digital loop's poles ``z`` as ``s = ln z / dt`` (continuous: as given)."""
    if not dt:
        return z
    with np.errstate(divide="ignore"):
        return np.log(z.astype(complex)) / dt


def closed_loop_poles(design: Design, t: float | None = None, *, controller=None, vehicle=None,
                      feedback: str | None = None, axis: str = "axial") -> np.ndarray:
    """The frozen closed loop's poles at ``t`` (s-plane, 1/s: a digital loop's ``ln z / dt``; a
    pole at ``z = 0`` is ``-inf``): the structure's and the controller's (the plant's alone for
    a passive design)."""
    design = resolve_design(design, vehicle)
    controller = as_controller(controller, feedback)
    ctrl = build_controller(design, axis=axis, vehicle=vehicle, t_s=t) if controller is None else controller
    plant = design_plant(design, t, vehicle, axis=axis)
    if ctrl is None:
        return plant.poles()
    loop = actuator_loop(plant, ctrl)
    return _s_plane(loop_poles(loop)[0], float(getattr(ctrl, "dt", 0.0) or 0.0))


@one_blas_thread
def pole_table(design: Design, t: float | None = None, *, controller=None,
               steps: int = 24, vehicle=None, feedback: str | None = None) -> list[PoleRow]:
    """Closed-loop poles with frequency, damping and the mode each one belongs to.

    Each closed-loop pole is followed back along the root locus ``1 + k L = 0`` of the loop
    broken at the actuator (``lvctrl.design._frozen.actuator_loop``), k from 1 to 0
    (``steps`` geometric steps, poles paired by nearest distance), to the open-loop pole it
    starts from: a plant mode (``lv1 lv2 isolator sub``, named by :mod:`~lvctrl.model._modes`) or a
    controller pole (``ctrl``).  Any controller; a digital one's poles (z-plane) are shown as
    ``s = ln z / dt``, its deadbeat poles (``z = 0``) left out.

    Parameters
    ----------
    design : Design
        The design whose loop is closed.
    t : float, optional
        The flight instant, s, the plant is frozen at (default: the design instant).
    controller : control.StateSpace or control.TransferFunction, optional
        Closed instead of the design's controller (see ``feedback``).
    steps : int
        The root locus's geometric steps from k = 1 to 0.
    vehicle : Vehicle, str or path, optional
        The vehicle (default the thesis vehicle).
    feedback : {"negative", "positive"}, optional
        How ``controller`` was designed: ``"negative"`` (``control.feedback(P, K)``) or
        ``"positive"`` (lvctrl's ``u = K y``); None: it is already ``u = K y``
        (:func:`lvctrl.design._controllers.as_controller`).

    Returns
    -------
    list of PoleRow
        One row per closed-loop pole: its frequency (Hz), damping ratio and the mode it
        belongs to, by frequency.
    """
    design = resolve_design(design, vehicle)
    t = design.design_time_s if t is None else float(t)
    controller = as_controller(controller, feedback)
    ctrl = build_controller(design, vehicle=vehicle, t_s=t) if controller is None else controller
    chain = axial_chain(t, isolator_hz=design.isolator.freq_hz,
                        damping_ratio=design.isolator.damping_ratio, vehicle=vehicle)
    f_ol, _, shapes = chain_modes(chain)
    order, _ = label_by_energy(chain, shapes, f_ol)
    names = {label: f_ol[m] for label, m in zip(chain.layout.mode_labels, order)}
    plant = design_plant(design, t, vehicle)
    dt = float(getattr(ctrl, "dt", 0.0) or 0.0) if ctrl is not None else 0.0
    if ctrl is None:
        lam, plant_poles = plant.poles(), plant.poles()
    else:
        loop = actuator_loop(plant, ctrl)
        plant_poles = np.exp(plant.poles() * dt) if dt else plant.poles()
        gains = np.concatenate([[0.0], np.geomspace(1e-4, 1.0, steps)])
        branches = loop_poles(loop, gains)
        for i in range(1, len(gains)):  # pair each gain's poles with the previous gain's
            rows_, cols = linear_sum_assignment(np.abs(branches[i - 1][:, None] - branches[i][None, :]))
            branches[i] = branches[i][cols[np.argsort(rows_)]]
        lam0, lam = branches[0], branches[-1]
        # the open-loop poles that are the plant's (the loop is the plant in series with the controller)
        rows_, cols = linear_sum_assignment(np.abs(plant_poles[:, None] - lam0[None, :]))
        is_plant = np.zeros(lam0.size, dtype=bool)
        is_plant[cols] = True
    labels = []
    starts = plant.poles() if ctrl is None else _s_plane(lam0, dt)
    for i, p in enumerate(starts):
        if ctrl is not None and not is_plant[i]:
            labels.append("ctrl")
            continue
        fp = abs(p) / (2 * np.pi)
        labels.append(min(names, key=lambda n: abs(names[n] - fp)))
    out = []
    for pole, label in sorted(zip(_s_plane(np.asarray(lam), dt), labels), key=lambda x: abs(x[0])):
        if pole.imag < 0 or not np.isfinite(pole):
            continue
        wn = abs(pole)
        out.append(PoleRow(label, float(wn / (2 * np.pi)), float(-pole.real / wn) if wn else 1.0,
                           float(pole.real)))
    return out


def transmissibility(design: Design, freq_hz, t: float | None = None, *, controller=None,
                     vehicle=None, feedback: str | None = None):
    """``|a_P / a_I|`` and ``|a_1 / a_I|`` (absolute accelerations) vs frequency (Hz).

    The LV-interface (Inert) motion drives the payload side of the isolator
    whatever moves the Inert, so the ratio is taken on the motor-noise input.

    Parameters
    ----------
    design : Design
        The design whose loop is closed.
    freq_hz : array_like of float
        The frequencies, Hz (> 0).
    t : float, optional
        The flight instant, s (default: the design instant).
    controller : control.StateSpace or control.TransferFunction, optional
        Used instead of the design's controller (see ``feedback``).
    vehicle : Vehicle, str or path, optional
        The vehicle (default the thesis vehicle).
    feedback : {"negative", "positive"}, optional
        How ``controller`` was designed (None: already lvctrl's ``u = K y``).

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        The payload's and the sub-component's transmissibility at ``freq_hz``.
    """
    design = resolve_design(design, vehicle)
    cl = closed_loop(design, t, controller=controller, vehicle=vehicle, feedback=feedback)
    f = np.asarray(freq_hz, dtype=float)
    resp = cl.frequency_response(2 * np.pi * f).complex
    i = DISTURBANCES.index("motor_noise_n")
    o = cl.output_labels.index
    # absolute = relative + CM acceleration; the CM term is the same for every component
    ext = resp[o("payload_accel_meas_m_s2"), i] - resp[o("a_payload_m_s2"), i]
    a_i = resp[o("a_inert_m_s2"), i] + ext
    return (np.abs(resp[o("a_payload_m_s2"), i] + ext) / np.abs(a_i),
            np.abs(resp[o("a_sub_m_s2"), i] + ext) / np.abs(a_i))


def listing_closed_loop(design: Design):
    """A PPF design closed on ``sscont3ppf``'s own plant, as the listing does.

    The listing's single gain G becomes the filters' gains (``Cc = [g_1 g_2 g_3 0 0 0]``
    with input 5 scaled by ``(2 pi f)^2``); positive feedback from output 3 into input 5.
    """
    import control

    design = resolve_design(design)
    if design.controller_type != "ppf" or design.controller.convention != "sscont3ppf":
        raise InputError(f"design {design.name!r} is not a PPF in the sscont3ppf convention")
    lm = sscont3ppf_matrices(design.isolator.freq_hz)
    spec = design.controller
    b5 = lm.B[:, [4]] / lm.gain  # the listing's input 5 per unit G
    sys = control.ss(lm.A, np.hstack([lm.B[:, :4], b5]), np.eye(8), np.zeros((8, 5)),
                     inputs=5, outputs=8, name="sys")
    w = np.array([2 * np.pi * f.freq_hz for f in spec.filters])
    n = w.size
    ac = np.block([[np.zeros((n, n)), np.eye(n)],
                   [-np.diag(w**2), -np.diag(2 * np.array([f.damping_ratio for f in spec.filters]) * w)]])
    bc = -np.concatenate([np.zeros(n), w**2])[:, None]
    cc = np.concatenate([[f.gain for f in spec.filters], np.zeros(n)])[None, :]
    cntrl = control.ss(ac, bc, cc, 0.0, inputs=["y_ppf"], outputs=["u_ppf"], name="cntrl")
    closed = control.interconnect(
        [sys, cntrl], connections=[["cntrl.y_ppf", "sys.y[2]"], ["sys.u[4]", "cntrl.u_ppf"]],
        inplist=[f"sys.u[{i}]" for i in range(5)], outlist=[f"sys.y[{i}]" for i in range(8)],
        name="sysfeed",
    )
    return control.ss(closed)
