"""Frozen-time analysis of a design: RMS under the environment, margins, poles,
transmissibility, PID tuning and robustness over the flight.

The RMS here is the frequency-domain one of the frozen closed loop,
:math:`\\sigma^2 = \\int_0^{f_{max}} \\sum_j S_j(f) |G_j(j 2\\pi f)|^2 df + \\tfrac12 |G_M(j 2\\pi 50)|^2 A^2`,
with the environment's force PSDs at the instant (:func:`lvctrl.environment.force_psd`)
and the resonant-burn line of amplitude A; it is what the time-domain RMS of a
long stationary record at that instant would converge to.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import control
import numpy as np
from scipy.optimize import linear_sum_assignment, minimize

from ..blas import one_blas_thread
from ..flight.ascent import fly
from ..flight.environment import force_psd
from ..model.axial import axial_chain
from ..model.modes import MODE_LABELS, chain_modes, label_by_energy, modes
from ..model.vehicle import resolve_vehicle
from .controllers import (
    DISTURBANCES,
    as_controller,
    build_controller,
    close_loop,
    closed_loop,
    design_plant,
    loop_transfer,
    ppf_normalised_gain,
    resolve_design,
)
from .files import Design
from .registry import PIDSpec, StateSpaceSpec, controller_type

__all__ = [
    "frozen_rms", "stability_margins", "pole_table", "transmissibility", "tune_pid",
    "robustness", "RobustnessRow", "PoleRow", "loop_margins", "lateral_report", "design_report",
    "robustness_report", "margins_text", "schedule_design",
]

_FREQ_HZ = np.concatenate([np.linspace(0.5, 120.0, 1200), np.linspace(120.5, 200.0, 160)])


@lru_cache(maxsize=4)
def _flight(t_end: float, vehicle):
    return fly(vehicle, t_end=t_end)


def _flight_covering(t: float, vehicle):
    return _flight(float(max(90.0, np.ceil(t) + 1.0)), resolve_vehicle(vehicle))


@one_blas_thread
def frozen_rms(design: Design, t: float | None = None, *, controller=None,
               outputs=("a_payload_g", "a_sub_g"), vehicle=None, feedback: str | None = None) -> dict:
    """RMS of ``outputs`` of the frozen closed loop under the environment at ``t``
    (``controller``, ``feedback``: :func:`lvctrl.design.controllers.as_controller`)."""
    design = resolve_design(design, vehicle)
    t = design.design_time_s if t is None else float(t)
    cl = closed_loop(design, t, controller=controller, vehicle=vehicle, feedback=feedback)
    flight = _flight_covering(t, vehicle)
    psd_m, psd_a, line = force_psd(flight, t, _FREQ_HZ)
    resp = cl.frequency_response(2 * np.pi * _FREQ_HZ)
    mag = np.abs(resp.complex)  # (outputs, inputs, freqs)
    out = {}
    im, ia = DISTURBANCES.index("motor_noise_n"), DISTURBANCES.index("aero_noise_n")
    g50 = cl.frequency_response([2 * np.pi * 50.0]).complex[..., 0]
    for name in outputs:
        o = cl.output_labels.index(name)
        var = np.trapezoid(psd_m * mag[o, im] ** 2 + psd_a * mag[o, ia] ** 2, _FREQ_HZ)
        var += 0.5 * (abs(g50[o, im]) * line) ** 2
        out[name] = float(np.sqrt(var))
    return out


def stability_margins(design: Design, t: float | None = None, *, controller=None,
                      vehicle=None, feedback: str | None = None) -> dict:
    """Worst gain margin (dB) and phase margin (deg) over every crossover of the loop.

    ``control.stability_margins(L, returnall=True)`` lists every gain and phase
    crossover; lightly damped modes make several.  The phase margin at a gain
    crossover is the angle from the -1 point, ``180 - |wrap(angle L)|`` (python-
    control reports ``180 + angle`` from an unwrapped phase, which reads -64 deg
    where the loop is 64 deg away from -1); the gain margin at a phase
    crossover is ``-20 log10 |L|``.  The smallest of each is returned.
    """
    return loop_margins(loop_transfer(design, t, controller=controller, vehicle=vehicle, feedback=feedback))


def loop_margins(loop) -> dict:
    """Worst gain and phase margins of a loop transfer ``L`` (see :func:`stability_margins`)."""
    _, _, _, wpc, wgc, _ = control.stability_margins(loop, returnall=True)
    wgc = np.atleast_1d(wgc)
    wpc = np.atleast_1d(wpc)
    # crossovers below 0.01 Hz are the DC end of a leaky integrator / zero, not a loop
    floor = 2 * np.pi * 0.01
    wgc = wgc[np.isfinite(wgc) & (wgc > floor)]
    wpc = wpc[np.isfinite(wpc) & (wpc > floor)]
    pm, wg = np.inf, np.nan
    if wgc.size:
        ang = np.angle(loop.frequency_response(wgc).complex.ravel(), deg=True)
        margins = 180.0 - np.abs(ang)
        k = int(np.argmin(margins))
        pm, wg = float(margins[k]), float(wgc[k])
    gm, wp = np.inf, np.nan
    if wpc.size:
        mag = np.abs(loop.frequency_response(wpc).complex.ravel())
        gms = -20 * np.log10(mag)
        k = int(np.argmin(gms))
        gm, wp = float(gms[k]), float(wpc[k])
    return {"gain_margin_db": gm, "phase_margin_deg": pm,
            "phase_crossover_hz": wp / (2 * np.pi), "gain_crossover_hz": wg / (2 * np.pi)}


@dataclass(frozen=True)
class PoleRow:
    label: str
    freq_hz: float
    damping_ratio: float
    real_rad_s: float


def _scaled(ctrl, k: float):
    return control.ss(ctrl.A, ctrl.B, k * ctrl.C, k * ctrl.D, inputs=list(ctrl.input_labels),
                      outputs=list(ctrl.output_labels), states=list(ctrl.state_labels),
                      name=ctrl.name)


@one_blas_thread
def pole_table(design: Design, t: float | None = None, *, controller=None,
               steps: int = 24, vehicle=None, feedback: str | None = None) -> list[PoleRow]:
    """Closed-loop poles with frequency, damping and the mode each one belongs to.

    Each closed-loop pole is followed back along the root locus ``u = k K y``,
    k from 1 to 0 (``steps`` geometric steps, poles paired by nearest distance),
    to the open-loop pole it starts from: a plant mode (``lv1 lv2 isolator sub``,
    named by :mod:`lvctrl.modes`) or a controller pole (``ctrl``).
    """
    design = resolve_design(design, vehicle)
    t = design.design_time_s if t is None else float(t)
    controller = as_controller(controller, feedback)
    ctrl = build_controller(design, vehicle=vehicle, t_s=t) if controller is None else controller
    chain = axial_chain(t, isolator_hz=design.isolator.freq_hz,
                        damping_ratio=design.isolator.damping_ratio, vehicle=vehicle)
    f_ol, _, shapes = chain_modes(chain)
    order, _ = label_by_energy(chain, shapes, f_ol)
    plant_poles = design_plant(design, t, vehicle).poles()
    names = {}
    for label, m in zip(chain.layout.mode_labels, order):
        names[label] = f_ol[m]
    lam = list(plant_poles) + (list(ctrl.poles()) if ctrl is not None and ctrl.nstates else [])
    labels = []
    for p in plant_poles:
        fp = abs(p) / (2 * np.pi)
        labels.append(min(names, key=lambda n: abs(names[n] - fp)))
    labels += ["ctrl"] * (len(lam) - len(plant_poles))
    lam = np.array(lam)
    if ctrl is not None:
        for k in np.concatenate([np.geomspace(1e-4, 1.0, steps)]):
            new = closed_loop(design, t, controller=_scaled(ctrl, k), vehicle=vehicle).poles()
            cost = np.abs(lam[:, None] - new[None, :])
            rows_, cols = linear_sum_assignment(cost)
            lam = new[cols[np.argsort(rows_)]]
    out = []
    for pole, label in sorted(zip(lam, labels), key=lambda x: abs(x[0])):
        if pole.imag < 0:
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


@one_blas_thread
def tune_pid(design: Design, *, min_phase_margin_deg: float = 45.0,
             max_force_rms_n: float | None = None,
             start: PIDSpec | None = None, vehicle=None) -> tuple[PIDSpec, dict]:
    """PID gains minimising the frozen payload RMS (g) subject to a phase margin.

    Nelder-Mead over log(kp, ki, kd) from ``start`` (default: the design's own
    gains); an unstable loop, a phase margin below ``min_phase_margin_deg`` or
    an actuator RMS force above ``max_force_rms_n`` (default: a third of the
    design's force limit, i.e. the limit at 3 sigma; none if it has none) is
    penalised.  Without a force budget the optimum is an unbounded sky-hook.
    Returns the gains and ``frozen_rms`` (payload, sub-component, force) of the result.
    """
    design = resolve_design(design, vehicle)
    if design.controller_type != "pid":
        raise ValueError(f"tune_pid needs a pid design, got {design.controller_type!r}")
    start = design.controller if start is None else start
    wf = start.derivative_filter_hz
    if max_force_rms_n is None and design.actuator.limit_n is not None:
        max_force_rms_n = design.actuator.limit_n / 3.0
    x0 = np.log(np.maximum([start.kp, start.ki, start.kd], 1e-6))

    def spec_of(x):
        return PIDSpec(kp=float(np.exp(x[0])), ki=float(np.exp(x[1])), kd=float(np.exp(x[2])),
                       derivative_filter_hz=wf, integrator_leak_hz=start.integrator_leak_hz)

    def cost(x):
        ctrl = build_controller(_with_controller(design, spec_of(x)), vehicle=vehicle)
        cl = closed_loop(design, controller=ctrl, vehicle=vehicle)
        if np.max(cl.poles().real) >= 0:
            return 1e3
        pm = stability_margins(design, controller=ctrl, vehicle=vehicle)["phase_margin_deg"]
        rms = frozen_rms(design, controller=ctrl, outputs=("a_payload_g", "actuator_n"),
                         vehicle=vehicle)
        over = 0.0 if max_force_rms_n is None else max(0.0, rms["actuator_n"] / max_force_rms_n - 1)
        return rms["a_payload_g"] * (1.0 + max(0.0, min_phase_margin_deg - pm) + 100 * over)

    res = minimize(cost, x0, method="Nelder-Mead", options={"xatol": 1e-3, "fatol": 1e-7,
                                                            "maxiter": 300})
    best = spec_of(res.x)
    best_ctrl = build_controller(_with_controller(design, best), vehicle=vehicle)
    return best, frozen_rms(design, controller=best_ctrl,
                            outputs=("a_payload_g", "a_sub_g", "actuator_n"), vehicle=vehicle)


def _with_controller(design: Design, spec) -> Design:
    import dataclasses

    return dataclasses.replace(design, controller=spec)


@dataclass(frozen=True)
class RobustnessRow:
    t_s: float
    stable: bool
    max_real_rad_s: float
    min_damping_ratio: float
    mode_damping: dict
    gain_margin_db: float
    phase_margin_deg: float
    flag: str
    #: the lateral loop there (:func:`lateral_report`): rocking mode, stability, margins
    lateral: dict | None = None


@one_blas_thread
def robustness(design: Design, times=None, *, min_gain_margin_db: float = 6.0,
               min_phase_margin_deg: float = 30.0, vehicle=None, controller=None,
               lateral_controller=None, feedback: str = "negative") -> list[RobustnessRow]:
    """Stability, damping of each mode and margins of the controller over the flight.

    The controller is designed at the design instant and kept (a gain schedule: its
    controller at each instant); the plant is frozen at each of ``times`` (default 0-90 s in 1 s steps).  A row is
    flagged ``UNSTABLE`` or ``LOW MARGIN`` (below the given margins).
    ``controller``, ``lateral_controller``: python-control systems (``StateSpace`` or
    ``TransferFunction``) from named plant outputs to the actuator force to use instead
    of the design's, designed for ``feedback`` (``"negative"``: ``control.feedback(P, K)``,
    the default, as :func:`lvctrl.sim.verify.verify` takes them; ``"positive"``: lvctrl's
    ``u = K y``).
    """
    design = resolve_design(design, vehicle)
    times = np.arange(0.0, 91.0, 1.0) if times is None else np.asarray(times, dtype=float)

    def given(k):
        return StateSpaceSpec.from_lti(k, feedback).realization().to_statespace()

    ctrl = build_controller(design, vehicle=vehicle) if controller is None else given(controller)
    lateral = resolve_vehicle(vehicle).axial_layout.lateral  # an N-DoF [chain]: the axial loop only
    lat_ctrl = None
    if lateral:
        lat_ctrl = (build_controller(design, axis="lateral", vehicle=vehicle) if lateral_controller is None
                    else given(lateral_controller))
    single = (controller_type(design.controller_type).single_loop if controller is None
              else ctrl is not None and ctrl.ninputs == 1)
    rows = []
    for t in times:
        if controller is None and design.schedule:  # a gain schedule: its controller at t
            ctrl = build_controller(design, vehicle=vehicle, t_s=t)
        cl = closed_loop(design, t, controller=ctrl, vehicle=vehicle)
        poles = cl.poles()
        stable = bool(np.max(poles.real) < 0)
        table = pole_table(design, t, controller=ctrl, steps=12, vehicle=vehicle)
        modes = {}
        for r in table:
            if r.label != "ctrl":
                modes[r.label] = min(modes.get(r.label, 1.0), r.damping_ratio)
        if single:
            m = stability_margins(design, t, controller=ctrl, vehicle=vehicle)
            gm, pm = m["gain_margin_db"], m["phase_margin_deg"]
        else:
            gm = pm = np.inf
        flag = "UNSTABLE" if not stable else (
            "LOW MARGIN" if gm < min_gain_margin_db or pm < min_phase_margin_deg else "")
        lat = lateral_report(design, float(t), controller=lat_ctrl, vehicle=vehicle) if lateral else None
        if lat is not None:
            if not lat["stable"]:
                flag = (flag + " " if flag else "") + "LATERAL UNSTABLE"
            elif lat_ctrl is not None and (lat.get("gain_margin_db", np.inf) < min_gain_margin_db
                                           or lat.get("phase_margin_deg", np.inf) < min_phase_margin_deg):
                flag = (flag + " " if flag else "") + "LATERAL LOW MARGIN"
        zeta = -poles.real / np.maximum(np.abs(poles), 1e-300)
        rows.append(RobustnessRow(float(t), stable, float(np.max(poles.real)), float(zeta.min()),
                                  modes, gm, pm, flag, lat))
    return rows


def lateral_report(design: Design, t: float | None = None, *, controller=None,
                   vehicle=None) -> dict:
    """The lateral loop of a design at ``t`` (default its design instant).

    Returns the payload rocking mode (frequency, damping) open and closed (the
    closed-loop pole nearest the open-loop mode), whether the lateral closed loop
    is stable, and, with a lateral controller, the worst margins of
    ``L = -K G`` on the sensor -> differential-force channel.  ``controller``:
    the lateral controller to use (default: built from the design).
    """
    t = design.design_time_s if t is None else t
    hist = modes([t], isolator_hz=design.isolator.freq_hz,
                 damping_ratio=design.isolator.damping_ratio, axis="lateral", vehicle=vehicle)
    k = MODE_LABELS.index("isolator")
    f, z = float(hist.freq_hz[0, k]), float(hist.damping_ratio[0, k])
    out = {"rocking_open_hz": f, "rocking_open_zeta": z}
    if controller is None:
        controller = build_controller(design, axis="lateral", vehicle=vehicle)
    ctrl = controller
    plant = design_plant(design, t, vehicle, axis="lateral")
    poles = close_loop(plant, ctrl, name=f"{design.name}_lateral_closed").poles()
    s0 = -z * 2 * np.pi * f + 1j * 2 * np.pi * f * np.sqrt(1 - z**2)
    p = poles[np.argmin(np.abs(poles - s0))]
    out.update(stable=bool(poles.real.max() < 0), rocking_closed_hz=float(abs(p) / (2 * np.pi)),
               rocking_closed_zeta=float(-p.real / abs(p)))
    if ctrl is not None and design.lateral.output is not None:
        g = plant[plant.output_labels.index(design.lateral.output),
                  plant.input_labels.index("actuator_n")]
        out.update(loop_margins(-control.series(g, control.ss(ctrl.A, ctrl.B, ctrl.C, ctrl.D))))
    return out


def design_report(design: Design, vehicle=None) -> str:
    """The text ``lvctrl design`` prints: poles, margins, PPF check, lateral loop, frozen RMS."""
    d = resolve_design(design, vehicle)
    iso = d.isolator
    lines = [f"# {d.name}: {d.description}",
             f"# isolator {iso.freq_hz:g} Hz, damping ratio {iso.damping_ratio:g}; sensor "
             f"{d.sensor.kind}" + (f" (washout {d.sensor.washout_hz:g} Hz)" if d.sensor.washout_hz else "")
             + f"; controller {d.controller_type}; frozen at t = {d.design_time_s:g} s"]
    worst = float(closed_loop(d, vehicle=vehicle).poles().real.max())
    stable = worst < 0
    lines.append("closed loop at the design instant: "
                 + ("stable" if stable else f"UNSTABLE (a pole at Re = {worst:.4g} 1/s)"))
    lines.append(f"{'mode':<9} {'freq_hz':>9} {'damping':>9}")
    lines += [f"{r.label:<9} {r.freq_hz:9.3f} {r.damping_ratio:9.4f}"
              for r in pole_table(d, vehicle=vehicle)]
    if controller_type(d.controller_type).single_loop:
        lines.append("margins: " + margins_text(stability_margins(d, vehicle=vehicle)))
    if d.controller_type == "ppf":
        gamma = ppf_normalised_gain(d, vehicle)
        sign = " (the sscont3ppf sign)" if d.controller.convention == "sscont3ppf" else ""
        lines.append(f"PPF normalised gain {gamma:.4g}{sign}: statically "
                     + ("stable (< 1)" if gamma < 1 else "UNSTABLE (>= 1)")
                     + ("" if stable or gamma >= 1 else "; the closed loop is dynamically UNSTABLE"))
    if resolve_vehicle(vehicle).axial_layout.lateral:
        lat = lateral_report(d, vehicle=vehicle)
        what = f"{d.lateral.controller_type} on {d.lateral.sensor}" if d.lateral is not None else "passive"
        lines.append(f"lateral ({what}): rocking mode {lat['rocking_open_hz']:.3f} Hz, damping "
                     f"{lat['rocking_open_zeta']:.4f} open; closed {lat['rocking_closed_hz']:.3f} Hz, "
                     f"{lat['rocking_closed_zeta']:.4f}; closed loop "
                     f"{'stable' if lat['stable'] else 'UNSTABLE'}")
        if d.lateral is not None and "gain_margin_db" in lat:
            lines.append("lateral margins: " + margins_text(lat))
    else:
        lines.append("lateral: not modelled (the vehicle's N-DoF [chain]; the rocking model is the "
                     "five components')")
    if not stable:
        lines.append(f"frozen RMS under the environment at {d.design_time_s:g} s: none (the closed "
                     "loop is unstable: its response grows without bound)")
        return "\n".join(lines)
    rms = frozen_rms(d, outputs=("a_payload_g", "a_sub_g", "actuator_n"), vehicle=vehicle)
    lines.append(f"frozen RMS under the environment at {d.design_time_s:g} s: payload "
                 f"{rms['a_payload_g']:.4f} g, sub-component {rms['a_sub_g']:.4f} g, "
                 f"actuator {rms['actuator_n']:.1f} N")
    return "\n".join(lines)


def margins_text(m: dict) -> str:
    """Gain and phase margins as text; a margin with no crossover is said so, not "inf at nan".

    >>> margins_text({"gain_margin_db": float("inf"), "phase_crossover_hz": float("nan"),
    ...               "phase_margin_deg": 76.23, "gain_crossover_hz": 32.03})
    'gain infinite (no phase crossover), phase 76.23 deg (at 32.03 Hz)'
    """
    gm, pm = m["gain_margin_db"], m["phase_margin_deg"]
    gain = (f"gain {gm:.2f} dB (at {m['phase_crossover_hz']:.2f} Hz)" if np.isfinite(gm)
            else "gain infinite (no phase crossover)")
    phase = (f"phase {pm:.2f} deg (at {m['gain_crossover_hz']:.2f} Hz)" if np.isfinite(pm)
             else "phase infinite (no gain crossover)")
    return f"{gain}, {phase}"


def robustness_report(design: Design, rows: list[RobustnessRow], vehicle=None) -> str:
    """The table ``lvctrl design --robust`` prints for :func:`robustness`'s rows (a column per
    mode label of ``vehicle``, the one they were computed on)."""
    labels = resolve_vehicle(vehicle).axial_layout.mode_labels
    lateral = bool(rows) and rows[0].lateral is not None
    lines = ["", f"frozen-time robustness, controller fixed at its {design.design_time_s:g} s design",
             f"{'t_s':>6} {'stable':>6} {'min_zeta':>9} " + " ".join(f"{'z_' + m:>10}" for m in labels)
             + f" {'gm_db':>8} {'pm_deg':>8}" + (f" {'rock_hz':>8} {'z_rock':>7}" if lateral else "")
             + "  flag"]
    for r in rows:
        z = " ".join(f"{r.mode_damping.get(m, float('nan')):10.4f}" for m in labels)
        rock = (f" {r.lateral['rocking_closed_hz']:8.3f} {r.lateral['rocking_closed_zeta']:7.4f}"
                if lateral else "")
        lines.append(f"{r.t_s:6.1f} {'yes' if r.stable else 'NO':>6} {r.min_damping_ratio:9.4f} {z} "
                     f"{r.gain_margin_db:8.2f} {r.phase_margin_deg:8.2f}{rock}  {r.flag}")
    flagged = [r for r in rows if r.flag]
    if flagged:
        lines.append(f"# {len(flagged)} of {len(rows)} instants flagged: "
                     + ", ".join(f"{r.t_s:g} s {r.flag}" for r in flagged[:20]))
    else:
        lines.append(f"# stable with margins at all {len(rows)} instants 0-90 s"
                     + (" (axial and lateral loops)" if design.lateral is not None else ""))
    return "\n".join(lines)


def schedule_design(design: Design, times_s, *, mode: str = "interpolate", vehicle=None,
                    name: str | None = None) -> Design:
    """``design`` redesigned at each of ``times_s``: a gain schedule
    (:mod:`lvctrl.design.schedule`) of its controller over the flight.

    - PPF: each filter follows the mode it was placed on (the tracked ``lv1``, ``lv2``,
      ``isolator`` or ``sub`` mode nearest its frequency at the design instant): at each
      instant its frequency is the design's times that mode's frequency ratio to the design
      instant (the design's own tuning kept); gains and damping kept.
    - LQR/LQG: the same weights, solved on the plant frozen at each instant.
    - PID: re-tuned at each instant by :func:`tune_pid` from the design's gains (the
      frozen payload RMS under the phase-margin and force budget; about 7 s an instant).

    Returns the design with its ``schedule`` (flown as ``mode``) and ``name`` (default
    ``<name>_scheduled``).
    """
    import dataclasses

    from .schedule import SCHEDULE_MODES, SchedulePoint

    design = resolve_design(design, vehicle)
    veh = resolve_vehicle(vehicle)
    if mode not in SCHEDULE_MODES:
        raise ValueError(f"mode: got {mode!r}; allowed: {', '.join(SCHEDULE_MODES)}")
    times = np.asarray(times_s, dtype=float)
    if times.ndim != 1 or times.size == 0 or np.any(np.diff(times) <= 0):
        raise ValueError(f"times_s: got {np.ravel(times).tolist()}; allowed: one or more increasing instants, s")
    kind = design.controller_type
    if kind == "ppf":
        grid = np.union1d(np.arange(0.0, float(times.max()) + 1.0, 1.0), np.append(times, design.design_time_s))
        grid = grid[grid < veh.end_s]
        hist = modes(grid, isolator_hz=design.isolator.freq_hz, damping_ratio=design.isolator.damping_ratio,
                     vehicle=veh)
        at_design = int(np.argmin(np.abs(grid - design.design_time_s)))
        labels = [min(hist.labels, key=lambda m: abs(hist[m][at_design] - f.freq_hz))
                  for f in design.controller.filters]
        points = []
        for t in times:
            k = int(np.argmin(np.abs(grid - t)))
            filters = tuple(dataclasses.replace(f, freq_hz=float(f.freq_hz * hist[m][k] / hist[m][at_design]))
                            for f, m in zip(design.controller.filters, labels))
            points.append(SchedulePoint(float(t), dataclasses.replace(design.controller, filters=filters)))
    elif kind in ("lqr", "lqg"):
        points = [SchedulePoint(float(t), design.controller) for t in times]
    elif kind == "pid":
        points = [SchedulePoint(float(t), tune_pid(dataclasses.replace(design, design_time_s=float(t)),
                                                   vehicle=veh)[0]) for t in times]
    else:
        raise ValueError(f"design {design.name!r}: got a {kind!r} controller; allowed: ppf, lqr, lqg, pid "
                         "(a redesign rule for each; a state-space controller's points are given by hand)")
    return dataclasses.replace(design, name=name or f"{design.name}_scheduled", schedule=tuple(points),
                               schedule_mode=mode,
                               description=f"{design.description} (scheduled at {len(points)} instants, "
                               f"{times.min():g}-{times.max():g} s, {mode})")
