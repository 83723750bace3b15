"""Analysis of a design over the flight: PID tuning, robustness at every instant, a gain
schedule redesigned from a fixed design, and the reports ``lvctrl design`` prints.

The frozen loop at one instant (its RMS, margins, poles and transmissibility) is
:mod:`lvctrl.design._frozen`; its names are offered here too.

>>> from lvctrl.design._controllers import shipped_design
>>> (row,) = robustness(shipped_design("pid_32hz"), times=[27.0])   # the design instant
>>> row.stable, round(row.phase_margin_deg, 1)
(True, 76.2)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from .._blas import one_blas_thread
from .._outputs import Progress, number

# the frozen loop's names are offered here too (lvctrl.design.pole_table, as before)
from .._provenance import provenance
from ..errors import InputError, TuneError
from ..model._modes import modes
from ..model._vehicle import resolve_vehicle
from ._controllers import build_controller, design_plant, ppf_normalised_gain, resolve_design
from ._files import Design
from ._frozen import (  # noqa: F401
    PoleRow,
    closed_loop_poles,
    frozen_rms,
    pole_table,
    stability_margins,
    static_force,
    transmissibility,
)
from ._margins import growth_rate, loop_margins, margins_text, model_band_top_hz, worst_gain_margin_db  # noqa: F401
from ._specs import PIDSpec, StateSpaceSpec

__all__ = [
    "tune_pid", "robustness", "RobustnessRow", "lateral_report", "design_report", "robustness_report",
    "schedule_design", "check_schedule_times", "static_text",
]

#: How far (a factor either way) :func:`tune_pid` searches each gain from its start.
TUNE_SPAN = 1e3


@one_blas_thread
def tune_pid(design: Design, *, min_phase_margin_deg: float = 45.0,
             max_force_rms_n: float | None = None,
             start: PIDSpec | None = None, vehicle=None) -> tuple[PIDSpec, dict]:
    """PID gains minimising the frozen payload RMS (g) subject to a phase margin.

    Nelder-Mead over log(kp, ki, kd) from ``start`` (default: the design's own gains), each
    gain kept within ``TUNE_SPAN`` of its start either way; an unstable loop (or one with a
    pole beyond the model's frequency band, :func:`lvctrl.design._margins.model_band_top_hz`), a phase
    margin below ``min_phase_margin_deg`` or an actuator RMS force above ``max_force_rms_n``
    (default: a third of the design's force limit, i.e. the limit at 3 sigma; none if it has
    none) is penalised.  Without a force budget the optimum is an unbounded sky-hook.

    Returns the gains and ``frozen_rms`` (payload, sub-component, force) of the result.

    Parameters
    ----------
    design : Design
        A PID design; its plant is frozen at its design instant.
    min_phase_margin_deg : float
        The least phase margin the gains may give, deg.
    max_force_rms_n : float, optional
        The most actuator RMS force, N (default a third of the design's force limit).
    start : PIDSpec, optional
        The gains the search starts from (default the design's).
    vehicle : Vehicle, str or path, optional
        The vehicle (default the thesis vehicle).

    Returns
    -------
    (PIDSpec, dict)
        The gains and ``frozen_rms`` of the result.

    Raises
    ------
    TuneError
        If the best gains found do not give a stable loop with the phase margin (1 deg short
        at most) and the force budget (1 % over at most) at the design instant: the result is
        reported, never returned.
    """
    design = resolve_design(design, vehicle)
    if design.controller_type != "pid":
        raise InputError(f"tune_pid: got a {design.controller_type!r} design; allowed: a pid design")
    start = design.controller if start is None else start
    wf = start.derivative_filter_hz
    if max_force_rms_n is None and design.actuator.limit_n is not None:
        max_force_rms_n = design.actuator.limit_n / 3.0
    x0 = np.log(np.maximum([start.kp, start.ki, start.kd], 1e-6))
    lo, hi = x0 - np.log(TUNE_SPAN), x0 + np.log(TUNE_SPAN)

    def spec_of(x):
        x = np.clip(x, lo, hi)
        return PIDSpec(kp=float(np.exp(x[0])), ki=float(np.exp(x[1])), kd=float(np.exp(x[2])),
                       derivative_filter_hz=wf, integrator_leak_hz=start.integrator_leak_hz)

    top_hz = model_band_top_hz(design_plant(design, vehicle=vehicle))

    def grade(x):
        """(payload RMS g, phase margin deg, force RMS N) of the gains, or None if the loop is
        unstable or has a pole beyond the model's frequency band (it would rely on dynamics
        the model does not represent)."""
        ctrl = build_controller(_with_controller(design, spec_of(x)), vehicle=vehicle)
        poles = closed_loop_poles(design, controller=ctrl, vehicle=vehicle)
        if not growth_rate(poles) < 0 or np.max(np.abs(poles)) > 2 * np.pi * top_hz:
            return None
        pm = stability_margins(design, controller=ctrl, vehicle=vehicle)["phase_margin_deg"]
        rms = frozen_rms(design, controller=ctrl, outputs=("a_payload_g", "actuator_n"), vehicle=vehicle)
        if not (np.isfinite(rms["a_payload_g"]) and np.isfinite(rms["actuator_n"])):
            return None
        return rms["a_payload_g"], pm, rms["actuator_n"]

    def cost(x):
        g = grade(x)
        if g is None:
            return 1e3
        payload, pm, force = g
        over = 0.0 if max_force_rms_n is None else max(0.0, force / max_force_rms_n - 1)
        outside = float(np.sum(np.maximum(lo - x, 0) + np.maximum(x - hi, 0)))
        return payload * (1.0 + max(0.0, min_phase_margin_deg - pm) + 100 * over) + 1e3 * outside

    res = minimize(cost, x0, method="Nelder-Mead", options={"xatol": 1e-3, "fatol": 1e-7,
                                                            "maxiter": 300})
    best = spec_of(res.x)
    g = grade(np.log([best.kp, best.ki, best.kd]))
    where = f"tune_pid at t = {design.design_time_s:g} s"
    if g is None:
        raise TuneError(f"{where}: no PID gains within {TUNE_SPAN:g}x of the start give a stable loop with its "
                        f"poles inside the model's {top_hz:.4g} Hz band; allowed: an instant where the loop can be "
                        "stabilised (a schedule point elsewhere)")
    _, pm, force = g
    if pm < min_phase_margin_deg - 1.0 or (max_force_rms_n is not None and force > 1.01 * max_force_rms_n):
        raise TuneError(f"{where}: the best PID found (kp {best.kp:.4g}, ki {best.ki:.4g}, kd {best.kd:.4g}) has "
                        f"a phase margin of {pm:.1f} deg and a frozen force RMS of {force:.0f} N; allowed: at "
                        f"least {min_phase_margin_deg:g} deg"
                        + ("" if max_force_rms_n is None else f" and at most {max_force_rms_n:.0f} N"))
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
    #: the balanced disk margin of a multi-sensor controller's loop (None: one sensor)
    disk_margin: float | None = None
    #: the downward gain margin, dB (<= 0; -inf: no gain reduction destabilises the loop)
    gain_reduction_margin_db: float = -np.inf

    @property
    def governing_gain_margin_db(self) -> float:
        """The gain margin nearer 0 dB, signed: the upward one, or the reduction (negative) where
        that is the smaller change (:func:`lvctrl.design._margins.worst_gain_margin_db`)."""
        up, down = self.gain_margin_db, self.gain_reduction_margin_db
        return float(down if -down < up else up)


@one_blas_thread
def robustness(design: Design, times=None, *, min_gain_margin_db: float = 6.0,
               min_phase_margin_deg: float = 30.0, vehicle=None, controller=None,
               lateral_controller=None, feedback: str = "negative", progress: bool = False) -> list[RobustnessRow]:
    """Stability, damping of each mode and margins of the controller over the flight.

    The controller is designed at the design instant and kept (a gain schedule: its
    controller at each instant); the plant is frozen at each of ``times`` (default 0-90 s in
    1 s steps).  The margins are those of the loop broken at the actuator
    (:func:`~lvctrl.design._frozen.stability_margins`: any controller, digital ones on the sampled plant, with disk
    margins for several sensors).  A row is flagged ``UNSTABLE`` or ``LOW MARGIN`` (below the
    given margins; a multi-sensor controller also by its disk-based margins).
    ``controller``, ``lateral_controller``: python-control systems (``StateSpace`` or
    ``TransferFunction``, continuous or digital) from named plant outputs to the actuator force
    to use instead of the design's, designed for ``feedback`` (``"negative"``:
    ``control.feedback(P, K)``, the default, as :func:`lvctrl.sim._verification.verify.verify` takes them;
    ``"positive"``: lvctrl's ``u = K y``).

    Parameters
    ----------
    design : Design
        The design; its controller is designed at its design instant and kept.
    times : sequence of float, optional
        The flight instants, s, the plant is frozen at (default 0-90 s in 1 s steps).
    min_gain_margin_db, min_phase_margin_deg : float
        Below these (dB, deg) a row is flagged ``LOW MARGIN``.
    vehicle : Vehicle, str or path, optional
        The vehicle (default the thesis vehicle).
    controller, lateral_controller : control.StateSpace or control.TransferFunction, optional
        Used instead of the design's axial and lateral controllers.
    feedback : {"negative", "positive"}
        How ``controller`` and ``lateral_controller`` were designed.
    progress : bool
        A progress line on stderr, instant by instant.

    Returns
    -------
    list of RobustnessRow
        One row per instant: stable or not, each mode's frequency and damping, the margins,
        the flag.
    """
    design = resolve_design(design, vehicle)
    times = np.arange(0.0, 91.0, 1.0) if times is None else np.asarray(times, dtype=float)

    def given(k):
        return StateSpaceSpec.from_lti(k, feedback).realization().to_statespace()

    ctrl = build_controller(design, vehicle=vehicle) if controller is None else given(controller)
    lat_ctrl = (build_controller(design, axis="lateral", vehicle=vehicle) if lateral_controller is None
                else given(lateral_controller))
    rows = []
    bar = Progress("robustness", len(times), "instants", on=progress)
    for t in times:
        bar.step()
        if controller is None and design.schedule:  # a gain schedule: its controller at t
            ctrl = build_controller(design, vehicle=vehicle, t_s=t)
        poles = closed_loop_poles(design, t, controller=ctrl, vehicle=vehicle)
        poles = poles[np.isfinite(poles)]
        stable = bool(growth_rate(poles) <= 0)
        table = pole_table(design, t, controller=ctrl, steps=12, vehicle=vehicle)
        modes = {}
        for r in table:
            if r.label != "ctrl":
                modes[r.label] = min(modes.get(r.label, 1.0), r.damping_ratio)
        m = {"gain_margin_db": np.inf, "gain_reduction_margin_db": -np.inf, "phase_margin_deg": np.inf}
        if ctrl is not None:
            m = stability_margins(design, t, controller=ctrl, vehicle=vehicle)
        gm, pm = m["gain_margin_db"], m["phase_margin_deg"]
        low = (worst_gain_margin_db(m) < min_gain_margin_db or pm < min_phase_margin_deg
               or m.get("disk_gain_margin_db", np.inf) < min_gain_margin_db
               or m.get("disk_phase_margin_deg", np.inf) < min_phase_margin_deg)
        flag = "UNSTABLE" if not stable else ("LOW MARGIN" if low else "")
        lat = lateral_report(design, float(t), controller=lat_ctrl, vehicle=vehicle)
        if lat is not None:
            if not lat["stable"]:
                flag = (flag + " " if flag else "") + "LATERAL UNSTABLE"
            elif lat_ctrl is not None and (worst_gain_margin_db(lat) < min_gain_margin_db
                                           or lat.get("phase_margin_deg", np.inf) < min_phase_margin_deg):
                flag = (flag + " " if flag else "") + "LATERAL LOW MARGIN"
        zeta = -poles.real / np.maximum(np.abs(poles), 1e-300)
        rows.append(RobustnessRow(float(t), stable, growth_rate(poles), float(zeta.min()),
                                  modes, gm, pm, flag, lat, m.get("disk_margin"), m["gain_reduction_margin_db"]))
    return rows


def lateral_report(design: Design, t: float | None = None, *, controller=None,
                   vehicle=None) -> dict:
    """The lateral loop of a design at ``t`` (default its design instant).

    Returns the payload rocking mode (frequency, damping) open and closed (the
    closed-loop pole nearest the open-loop mode), whether the lateral closed loop
    is stable, and, with a lateral controller, the worst margins of the loop broken at the
    differential actuators (:func:`~lvctrl.design._frozen.stability_margins` on the lateral axis).

    Parameters
    ----------
    design : Design or path
        The design (a file's path, or a loaded one).
    t : float, optional
        The frozen instant, s (default the design instant).
    controller : python-control system, optional
        The lateral controller flown (default: built from the design).
    vehicle : Vehicle or path, optional
        The vehicle (default the thesis's).

    Returns
    -------
    dict
        The rocking mode open and closed (``*_hz``, ``*_zeta``), ``stable`` and, with a
        lateral controller, the margins.
    """
    t = design.design_time_s if t is None else t
    hist = modes([t], isolator_hz=design.isolator.freq_hz,
                 damping_ratio=design.isolator.damping_ratio, axis="lateral", vehicle=vehicle)
    k = hist.labels.index("isolator")
    f, z = float(hist.freq_hz[0, k]), float(hist.damping_ratio[0, k])
    out = {"rocking_open_hz": f, "rocking_open_zeta": z}
    if controller is None:
        controller = build_controller(design, axis="lateral", vehicle=vehicle)
    ctrl = controller
    poles = closed_loop_poles(design, t, controller=ctrl, vehicle=vehicle, axis="lateral")
    poles = poles[np.isfinite(poles)]
    s0 = -z * 2 * np.pi * f + 1j * 2 * np.pi * f * np.sqrt(max(1 - z**2, 0.0))
    p = poles[np.argmin(np.abs(poles - s0))]
    out.update(stable=bool(poles.real.max() < 0), rocking_closed_hz=float(abs(p) / (2 * np.pi)),
               rocking_closed_zeta=float(-p.real / abs(p)))
    if ctrl is not None:
        out.update(stability_margins(design, t, controller=ctrl, vehicle=vehicle, axis="lateral"))
    return out


def design_report(design: Design, vehicle=None) -> str:
    """The text ``lvctrl design`` prints: poles, margins, PPF check, lateral loop, frozen RMS.

    Parameters
    ----------
    design : Design
        The design to report on.
    vehicle : Vehicle, str or path, optional
        The vehicle it is built and frozen on (a loaded vehicle, a shipped name such as
        ``"ndof"``, or a vehicle file); default the thesis vehicle.

    Returns
    -------
    str
        The report's lines, joined.
    """
    d = resolve_design(design, vehicle)
    iso = d.isolator
    ctrl = build_controller(d, vehicle=vehicle)
    dt = float(getattr(ctrl, "dt", 0.0) or 0.0) if ctrl is not None else 0.0
    prov = provenance(d, resolve_vehicle(vehicle))
    lines = [f"# {d.name}: {d.description}", prov.line(), *prov.warnings(),
             f"# isolator {iso.describe(resolve_vehicle(vehicle).axial_layout.isolator_mass_kg)}; sensor "
             f"{d.sensor.kind}" + (f" (washout {d.sensor.washout_hz:g} Hz)" if d.sensor.washout_hz else "")
             + f"; controller {d.controller_type}" + (f" (digital, {1 / dt:g} Hz)" if dt else "")
             + f"; frozen at t = {d.design_time_s:g} s"]
    poles = closed_loop_poles(d, vehicle=vehicle, controller=ctrl)
    worst = growth_rate(poles)
    stable = worst <= 0
    lines.append("closed loop at the design instant: "
                 + (("stable" if worst < 0 else "stable (a pole on the boundary within rounding: an "
                     "integrator the plant cancels)") if stable else f"UNSTABLE (a pole at Re = {worst:.4g} 1/s)")
                 + (" (the sampled loop's poles z shown as ln z / dt)" if dt else ""))
    table = pole_table(d, vehicle=vehicle, controller=ctrl)
    wl = max([9] + [len(r.label) for r in table])
    lines.append(f"{'mode':<{wl}} {'freq_hz':>9} {'damping':>9}")
    lines += [f"{r.label:<{wl}} {r.freq_hz:9.3f} {r.damping_ratio:9.4f}" for r in table]
    if ctrl is not None:
        lines.append("margins (the loop broken at the actuator"
                     + (", on the plant sampled at the controller's period" if dt else "") + "): "
                     + margins_text(stability_margins(d, vehicle=vehicle, controller=ctrl)))
    if d.controller_type == "ppf":
        gamma = ppf_normalised_gain(d, vehicle)
        sign = " (the sscont3ppf sign)" if d.controller.convention == "sscont3ppf" else ""
        lines.append(f"PPF normalised gain {gamma:.4g}{sign}: statically "
                     + ("stable (< 1)" if gamma < 1 else "UNSTABLE (>= 1)")
                     + ("" if stable or gamma >= 1 else "; the closed loop is dynamically UNSTABLE"))
    if ctrl is not None:
        lines.append(static_text(static_force(d, vehicle=vehicle)))
    lat = lateral_report(d, vehicle=vehicle)
    what = f"{d.lateral.controller_type} on {d.lateral.sensor}" if d.lateral is not None else "passive"
    lines.append(f"lateral ({what}): rocking mode {lat['rocking_open_hz']:.3f} Hz, damping "
                 f"{lat['rocking_open_zeta']:.4f} open; closed {lat['rocking_closed_hz']:.3f} Hz, "
                 f"{lat['rocking_closed_zeta']:.4f}; closed loop "
                 f"{'stable' if lat['stable'] else 'UNSTABLE'}")
    if d.lateral is not None and "gain_margin_db" in lat:
        lines.append("lateral margins: " + margins_text(lat))
    if not stable:
        lines.append(f"frozen RMS under the environment at {d.design_time_s:g} s: none (the closed "
                     "loop is unstable: its response grows without bound)")
        return "\n".join(lines)
    if dt:
        lines.append("frozen RMS under the environment: not computed for a digital controller (its "
                     "continuous-time RMS on the flight is lvctrl verify's)")
        return "\n".join(lines)
    rms = frozen_rms(d, outputs=("a_payload_g", "a_sub_g", "actuator_n"), vehicle=vehicle)
    lines.append(f"frozen RMS under the environment at {d.design_time_s:g} s: payload "
                 f"{rms['a_payload_g']:.4f} g, sub-component {rms['a_sub_g']:.4f} g, "
                 f"actuator {rms['actuator_n']:.1f} N (vibration RMS; the static force is the line above)")
    return "\n".join(lines)


def static_text(st) -> str:
    """The ``design`` report's line on the static force (:func:`~lvctrl.design._frozen.static_force`).

    Parameters
    ----------
    st : StaticForce
        The static force of a design (:func:`~lvctrl.design._frozen.static_force`).

    Returns
    -------
    str
        One line: the isolator's quasi-static deflection and what the controller holds against it.

    >>> from lvctrl.design._frozen import StaticForce
    >>> static_text(StaticForce(27.0, 1.437e6, 6.35e3, -6.19e-4, -44512.0, 0.0))[:56]
    'static: under the 1437 kN thrust at 27 s the isolator de'
    """
    head = (f"static: under the {st.thrust_n / 1e3:.0f} kN thrust at {st.t_s:g} s the isolator deflects "
            f"{1e3 * abs(st.stroke_m):.3f} mm (its spring carries {abs(st.spring_n) / 1e3:.1f} kN)")
    if not np.isfinite(st.actuator_n):
        return head + "; the controller's static force: none defined (it has a pole at DC)"
    if not st.pushes:
        return head + "; the controller holds no static force against it"
    return (head + f"; the controller PUSHES {st.actuator_n:.0f} N statically against it "
            f"({100 * abs(st.actuator_n) / abs(st.spring_n):.1f} % of the spring's load): a force held all "
            "flight, booked as the actuator's static force beside its vibration")


def robustness_report(design: Design, rows: list[RobustnessRow], vehicle=None) -> str:
    """The table ``lvctrl design --robust`` prints for :func:`robustness`'s rows (a column per
    mode label of ``vehicle``, the one they were computed on)."""
    labels = resolve_vehicle(vehicle).axial_layout.mode_labels
    width = [max(10, len(m) + 2) for m in labels]  # aligned whatever the labels' lengths
    lateral = bool(rows) and rows[0].lateral is not None
    lines = ["", f"frozen-time robustness, controller fixed at its {design.design_time_s:g} s design",
             f"{'t_s':>6} {'stable':>6} {'min_zeta':>9} " + " ".join(f"{'z_' + m:>{w}}" for m, w in zip(labels, width))
             + f" {'gm_db':>8} {'pm_deg':>8}" + (f" {'rock_hz':>8} {'z_rock':>7}" if lateral else "")
             + "  flag"]
    for r in rows:
        z = " ".join(f"{number(r.mode_damping.get(m), '.4f', '-'):>{w}}" for m, w in zip(labels, width))
        rock = (f" {r.lateral['rocking_closed_hz']:8.3f} {r.lateral['rocking_closed_zeta']:7.4f}"
                if lateral else "")
        # an infinite margin: no crossover in the model's band; a negative one: a gain reduction
        lines.append(f"{r.t_s:6.1f} {'yes' if r.stable else 'NO':>6} {r.min_damping_ratio:9.4f} {z} "
                     f"{number(r.governing_gain_margin_db, '.2f', 'none'):>8} "
                     f"{number(r.phase_margin_deg, '.2f', 'none'):>8}"
                     f"{rock}  {r.flag}")
    flagged = [r for r in rows if r.flag]
    if flagged:
        lines.append(f"# {len(flagged)} of {len(rows)} instants flagged: "
                     + ", ".join(f"{r.t_s:g} s {r.flag}" for r in flagged[:20]))
    else:
        lines.append(f"# stable with margins at all {len(rows)} instants 0-90 s"
                     + (" (axial and lateral loops)" if design.lateral is not None else ""))
    return "\n".join(lines)


#: The most points a gain schedule may have (a 90 s flight at every 0.1 s is 901).
MAX_SCHEDULE_POINTS = 2000


def check_schedule_times(times_s, vehicle) -> np.ndarray:
    """``times_s`` as a gain schedule's instants: one or more, increasing, inside the flight, on
    the hold grid and at most ``MAX_SCHEDULE_POINTS``, or a ``ValueError`` naming the first
    that is not (before anything is redesigned or written)."""
    veh = resolve_vehicle(vehicle)
    times = np.asarray(times_s, dtype=float)
    if times.ndim != 1 or times.size == 0 or np.any(np.diff(times) <= 0) or not np.all(np.isfinite(times)):
        raise InputError(f"times_s: got {np.ravel(times)[:8].tolist()}; allowed: one or more increasing instants, s")
    if times.size > MAX_SCHEDULE_POINTS:
        raise InputError(f"times_s: got {times.size} instants; allowed: at most {MAX_SCHEDULE_POINTS}")
    from ..model._massprops import check_flight_time

    check_flight_time("times_s", times, veh)
    ts = veh.environment.sample_time_s
    off = np.abs(np.round(times / ts) * ts - times) > 1e-9
    if np.any(off):
        raise InputError(f"times_s: got {times[off][0]:g} s; allowed: instants on the {ts:g} s hold grid")
    return times


def schedule_design(design: Design, times_s, *, mode: str = "interpolate", vehicle=None,
                    name: str | None = None, progress: bool = False) -> Design:
    """``design`` redesigned at each of ``times_s``: a gain schedule
    (:mod:`lvctrl.design._schedule`) of its controller over the flight.

    - PPF: each filter follows the mode it was placed on (the tracked ``lv1``, ``lv2``,
      ``isolator`` or ``sub`` mode nearest its frequency at the design instant): at each
      instant its frequency is the design's times that mode's frequency ratio to the design
      instant (the design's own tuning kept); gains and damping kept.
    - LQR/LQG: the same weights, solved on the plant frozen at each instant.
    - PID: re-tuned at each instant by :func:`tune_pid` from the design's gains (the
      frozen payload RMS under the phase-margin and force budget; about 7 s an instant).

    Returns the design with its ``schedule`` (flown as ``mode``) and ``name`` (default
    ``<name>_scheduled``).

    Parameters
    ----------
    design : Design
        The design whose controller is redesigned (PID, PPF, LQR or LQG).
    times_s : sequence of float
        The schedule's instants, s, inside the flight.
    mode : {"interpolate", "hold"}
        How the schedule is flown between its points
        (:data:`lvctrl.design._schedule.SCHEDULE_MODES`).
    vehicle : Vehicle, str or path, optional
        The vehicle the controllers are designed on (default the thesis vehicle).
    name : str, optional
        The new design's name (default ``<name>_scheduled``).
    progress : bool
        A progress line on stderr as a PID is re-tuned instant by instant (seconds each).

    Returns
    -------
    Design
        ``design`` with its ``schedule``.
    """
    import dataclasses

    from ._schedule import SCHEDULE_MODES, SchedulePoint

    design = resolve_design(design, vehicle)
    veh = resolve_vehicle(vehicle)
    if mode not in SCHEDULE_MODES:
        raise InputError(f"mode: got {mode!r}; allowed: {', '.join(SCHEDULE_MODES)}")
    times = check_schedule_times(times_s, veh)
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
        points, failed = [], []
        bar = Progress("schedule", times.size, "instants re-tuned", on=progress)
        for t in times:
            try:
                points.append(SchedulePoint(float(t), tune_pid(dataclasses.replace(design, design_time_s=float(t)),
                                                               vehicle=veh)[0]))
            except TuneError as err:
                failed.append(str(err))
            bar.step(f"{t:g} s")
        if failed:
            raise TuneError(f"schedule: the PID could not be re-tuned at {len(failed)} of {times.size} instants, "
                            "nothing written (" + "; ".join(failed) + ")")
    else:
        raise InputError(f"design {design.name!r}: got a {kind!r} controller; allowed: ppf, lqr, lqg, pid "
                         "(a redesign rule for each; a state-space controller's points are given by hand)")
    return dataclasses.replace(design, name=name or f"{design.name}_scheduled", schedule=tuple(points),
                               schedule_mode=mode,
                               description=f"{design.description} (scheduled at {len(points)} instants, "
                               f"{times.min():g}-{times.max():g} s, {mode})")
