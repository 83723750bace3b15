r"""The lateral (rocking) response over the flight: gust, lateral noise, differential control.

The lateral chain (:mod:`lvctrl.model._lateral`) is driven by the same held white noise
as the axial verification (the same draws, through the same ``noisefilt``
filters and Eq. 19 / thrust scales, times the transmission factors), by the
50 Hz resonant burn (times ``T_N``), and by the gust pulse at the base of Lower.
As on the axial axis, everything is linear between noise samples and each
1/400 s hold is advanced by its exact zero-order-hold transition, with the
force scales carried by scaled filter states (``f = s x``, the scale entering
through the held input ``s w`` and a log-rate).

What varies slowly — the inertia matrix, the rotational springs of the
operating stage, the log-rates of the scales — is evaluated at the ends of
blocks of samples, and the transition matrices are interpolated linearly
across each block (the verifier's scheme: blocks end at every event and kink,
where a mass moves by 1 %, where a log-scale leaves its tangent by 1 %, or
after ``max_block_s`` = 1 s).  At a separation the new Lower and Upper start with the
rotation the Inert had and the rigid pitch is removed again with the new
inertias; a jettison only re-centres.  ``tests/test_lateral.py`` checks the
result against ``solve_ivp`` (DOP853) of the same equations with continuously
varying coefficients and the scale multiplying the filter output directly.

:class:`LateralModel` is a :class:`lvctrl.sim._engine.loop.VibrationModel`, run by the same
engine (:func:`lvctrl.sim._engine.engine.simulate`) as the axial one.

The gust is held per sample (its start and length rounded to the 2.5 ms grid).

**Actuator limit.** The differential force shares the two ring actuators with the
axial command (``F/2 + u`` and ``F/2 - u``), each good for half the design's
``force_limit_n``.  The axial loop has priority: the lateral loop gets a 400 Hz
sampled limiter at the headroom the axial force leaves in each hold
(:func:`actuator_headroom`), like the axial limiter (decided on the force the
unsaturated loop would have at mid-hold, then held).

>>> from lvctrl.design._controllers import shipped_design
>>> from lvctrl.model._vehicle import resolve_vehicle
>>> floor = isolator_floor(shipped_design("passive_30hz"), (0.0, 90.0), resolve_vehicle(None))
>>> floor.ok, floor.floor_hz, round(floor.lateral_min_hz, 2)   # rocking above the 6 Hz floor
(True, 6.0, 12.9)
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from ..._outputs import number
from ...design._controllers import controller_realization
from ...design._files import Design
from ...flight._ascent import Flight
from ...flight._environment import Gust, gust_for
from ...model._inertia import kept_lateral_properties, lateral_properties
from ...model._lateral import (
    LATERAL_INPUTS,
    LateralChain,
    chain_arrays,
    chain_for_properties,
    check_lateral,
    lateral_plant_matrices_many,
)
from ...model._modes import modes
from ...model._vehicle import Vehicle
from .._engine.engine import simulate_many
from .._engine.loop import OPEN_LOOP, Coefficients, LoopMatrices, VibrationModel
from .._engine.records import SimulationRecord
from .._engine.sampled import SampledModel
from .._engine.samples import FlightSamples
from .._metrics.metrics import rmsg, run_metrics
from .axial import stage_change_map

__all__ = ["LateralModel", "lateral_model", "design_gust", "LATERAL_RECORD", "actuator_headroom", "fly_lateral",
           "fly_lateral_many",
           "fairing_on_top", "isolator_floor", "lateral_summary", "LateralSummary", "FloorCheck",
           "remap_rotations"]

#: What a lateral run records at every sample (middle of each hold).
LATERAL_RECORD = ("rocking_rad", "payload_top_m", "payload_top_abs_m", "ay_payload_m_s2",
                  "actuator_n")


class LateralModel(VibrationModel):
    """The lateral closed loop of a design for the coefficients at one instant.

    State ``z = (q, q', f_M, f_A, r, x_c)`` (:class:`lvctrl.sim._engine.loop.VibrationModel`):
    the reduced rotations and rates, the two (scaled) shaping filters, the
    resonant-burn oscillator and the lateral controller; held inputs
    ``u = (s_M w_M, s_A w_A, gust)``; records :data:`LATERAL_RECORD`; diverges when a
    reduced rotation passes 1 rad.

    Parameters
    ----------
    design : Design
    vehicle : Vehicle
    controller : control.StateSpace or None
        Default: the design's lateral controller (None without a ``[lateral]`` table).
    gust : Gust, optional
        Default: :func:`design_gust`.
    """

    record_names = LATERAL_RECORD
    plant_inputs = LATERAL_INPUTS
    extra_inputs_to = ("gust_n",)
    extra_held = True
    divergence_bound = 1.0
    divergence_what = "a rotation (rad)"

    def __init__(self, design: Design, vehicle: Vehicle, controller=None, gust: Gust | None = None):
        check_lateral(vehicle)
        self.n_plant = 2 * (vehicle.rocking.layout.n_nodes - 1)
        super().__init__(design, vehicle,
                         controller_realization(design, axis="lateral", vehicle=vehicle)
                         if controller is None else None if controller is OPEN_LOOP else controller,
                         vehicle.rocking.output_names)
        self._rec_rows = [vehicle.rocking.output_names.index(n) for n in LATERAL_RECORD[:-1]]
        self.gust = design_gust(design, vehicle) if gust is None else gust
        self.fairing_s = vehicle.fairing.jettison_s
        self._chains: dict = {}

    def chain(self, t: float) -> LateralChain:
        """The lateral chain of the design's isolator at ``t``, s (kept for the model: every
        seed's states are remapped across a mass step with the same two chains).

        Parameters
        ----------
        t : float
            Flight time, s.

        Returns
        -------
        LateralChain
            The chain (inertias, kg m^2; springs, N m/rad).
        """
        known = self._chains.get(t)
        if known is None:
            props = lateral_properties(t, self.vehicle)
            known = self._chains[t] = chain_for_properties(props, isolator_hz=self.design.isolator.freq_hz,
                                                           damping_ratio=self.design.isolator.damping_ratio,
                                                           vehicle=self.vehicle)
        return known

    def matrices(self, coef: Coefficients, *, scaled: bool = True,
                 saturation: bool = False) -> LoopMatrices:
        """Closed-loop ``A``, ``B``, the record rows ``Cr``, ``Dr`` and the force ``Lz z + Lu u``
        (:class:`~lvctrl.sim._engine.loop.LoopMatrices`).

        The chain is taken at ``coef.t_s``.  With ``saturation``, also ``A_sat``,
        ``B_sat``, ``Cr_sat``, ``Dr_sat``: the same with the differential force held
        as a fourth input (a saturated hold).  Scaled filter form (held inputs
        ``s w``), or with ``scaled=False`` the direct form: unscaled filter states,
        the scales multiplying their outputs, held inputs ``w`` (what
        :mod:`lvctrl.sim._verification.reference` integrates).

        Parameters
        ----------
        coef : Coefficients
            The frozen coefficients at a block edge (masses, kg, stage, the force scales).
        scaled : bool
            The scaled form (the filters' states times their force scale) or the direct one.
        saturation : bool
            Also the saturated hold's matrices (the force an input).

        Returns
        -------
        LoopMatrices
            The loop's matrices at ``coef``.
        """
        return self._stacked([coef], scaled, saturation).at(0)

    def loop_stack(self, coefs: list, *, scaled: bool = True, saturation: bool = False,
                   at: list | None = None, closed: bool = True) -> LoopMatrices:
        """:meth:`matrices` at every edge at once: the mass properties, chains and plants of
        all the instants stacked (:func:`~lvctrl.model._inertia.lateral_properties_many`,
        :func:`~lvctrl.model._lateral.chain_arrays`), then the shared loop algebra.

        Parameters
        ----------
        coefs : list of Coefficients
            The coefficients at every block edge.
        scaled : bool
            The scaled form (the filters' states times their force scale) or the direct one.
        saturation : bool
            Also the saturated hold's matrices (the force an input).
        at : list of int, optional
            Only the loops at these of ``coefs``.
        closed : bool
            False (with ``saturation``): the opened loop alone
            (:meth:`~lvctrl.sim._engine.loop.LoopMatrices.opened`; built here with the closed one).

        Returns
        -------
        LoopMatrices
            Each field stacked over the instants.
        """
        out = self._stacked(coefs if at is None else [coefs[i] for i in at], scaled, saturation)
        return out if closed or not saturation else out.opened()

    def _stacked(self, coefs: list, scaled: bool, saturation: bool) -> LoopMatrices:
        """:meth:`matrices` of ``coefs`` as stacks (leading axis: the instants)."""
        props = kept_lateral_properties([c.t_s for c in coefs], self.vehicle)
        chains = chain_arrays(props, isolator_hz=self.design.isolator.freq_hz,
                              damping_ratio=self.design.isolator.damping_ratio, vehicle=self.vehicle)
        ap, bp, cp, dp = lateral_plant_matrices_many(chains, self.vehicle.earth.g0_m_s2)
        e, n, ix = len(coefs), self.n, self.idx
        gz, gu, e_a, rates = self.input_maps(coefs, scaled)
        cz = np.zeros((e, cp.shape[1], n))
        cz[:, :, ix["plant"]] = cp
        sel = self._rec_rows

        def record(pz, pu, lz, lu, with_loop):
            cr = np.concatenate([cz[:, sel] + dp[:, sel] @ pz,
                                 (lz if with_loop else np.zeros_like(lz))[:, None, :]], axis=1)
            dr = np.concatenate([dp[:, sel] @ pu, (lu if with_loop else np.zeros_like(lu))[:, None, :]],
                                axis=1)
            if not with_loop:
                col = np.concatenate([dp[:, sel] @ e_a, np.ones((e, 1))], axis=1)
                dr = np.concatenate([dr, col[:, :, None]], axis=2)
            return cr, dr

        return self.loop_matrices(ap, bp, gz, gu, e_a, cz + dp @ gz, dp @ gu, dp @ e_a,
                                  rates, record, saturation=saturation)

    def extra_inputs(self, t_s, thrust_n, drag_n) -> np.ndarray:
        """The gust force, N, held over each hold.

        Parameters
        ----------
        t_s : numpy.ndarray
            The holds' instants, s.
        thrust_n : numpy.ndarray
            The thrust, N (not read: the lateral loop's held input is the gust).
        drag_n : numpy.ndarray
            The drag, N (not read).

        Returns
        -------
        numpy.ndarray
            (holds, 1): the gust force, N.
        """
        del thrust_n, drag_n  # the engine's interface gives them; the lateral loop is driven by the gust
        return self.gust.force(np.asarray(t_s))[:, None]

    def remap(self, z: np.ndarray, before: Coefficients, after: Coefficients) -> None:
        """:func:`remap_rotations` between the chains just before and after the edge.

        Parameters
        ----------
        z : numpy.ndarray
            The loop's state, changed in place.
        before : Coefficients
            The coefficients just before the edge.
        after : Coefficients
            Those just after.
        """
        h = self.n_plant // 2
        z[:h], z[h:2 * h] = remap_rotations(self.chain(before.t_s), self.chain(after.t_s),
                                            after.stage_index != before.stage_index, z[:h], z[h:2 * h])


def lateral_model(design: Design, vehicle: Vehicle, controller=None, gust: Gust | None = None):
    """The lateral loop of ``design`` (``controller`` instead of its own ``[lateral]`` one):
    a :class:`LateralModel`, or with a digital controller (``dt > 0``) that loop's open loop
    sampled by it (:class:`~lvctrl.sim._engine.sampled.SampledModel`)."""
    ctrl = controller_realization(design, axis="lateral", vehicle=vehicle) if controller is None else controller
    if ctrl is not None and ctrl is not OPEN_LOOP and getattr(ctrl, "dt", 0.0) > 0:
        return SampledModel(LateralModel(design, vehicle, OPEN_LOOP, gust), ctrl)
    return LateralModel(design, vehicle, ctrl if ctrl is not None else OPEN_LOOP, gust)


def design_gust(design: Design, vehicle: Vehicle) -> Gust:
    """The vehicle's gust for this design: half a period of ``gust_excite_hz``, or of
    the design's payload rocking mode at the gust time when that is 0."""

    lat = vehicle.lateral
    f = lat.gust_excite_hz
    if f <= 0:
        f = _rocking_hz(design.isolator.freq_hz, design.isolator.damping_ratio, lat.gust_start_s,
                        vehicle)
    return gust_for(f, lat.gust_force_n, lat.gust_start_s)


@functools.lru_cache(maxsize=32)
def _rocking_hz(freq_hz: float, damping_ratio: float, t_s: float, vehicle: Vehicle) -> float:
    """The payload's rocking mode on its ring at ``t_s`` (the gust's tuning)."""
    hist = modes([t_s], isolator_hz=freq_hz, damping_ratio=damping_ratio, vehicle=vehicle,
                 axis="lateral")
    return float(hist.freq_hz[0, hist.labels.index("isolator")])


def actuator_headroom(axial_force_n: np.ndarray, limit_n: float | None) -> np.ndarray | None:
    """The differential force each hold leaves to the lateral loop (None without a limit).

    The two ring actuators carry ``F_axial / 2 + u`` and ``F_axial / 2 - u``; each may
    carry half the design's force limit.  The axial command has priority (the axial
    model does not depend on the lateral one), so ``|u| <= (limit - |F_axial|) / 2``.
    """
    if limit_n is None:
        return None
    return np.maximum(0.5 * (limit_n - np.abs(np.asarray(axial_force_n, dtype=float))), 0.0)


def remap_rotations(old: LateralChain, new: LateralChain, stage_changed: bool,
                    q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Reduced rotations and rates across a mass step (separation, jettison).

    The axial :func:`lvctrl.sim._loops.axial.stage_change_map` with the momentum weights
    ``M 1`` in place of the masses: full rotations from the old reduction; at a
    separation the new Lower and Upper (the stage that was in Inert) take Inert's
    rotation; the rigid pitch is then removed with the new inertias (``w^T Theta = 0``).
    """
    return stage_change_map(old.momentum_weights(), new.momentum_weights(), 0,
                            1 if stage_changed else 0, q, v, new.layout)


def fly_lateral(design: Design, flight: Flight, draws: np.ndarray, t0: float, *,
                samples: FlightSamples | None = None, axial_force_n: np.ndarray | None = None,
                controller=None, **engine_options) -> SimulationRecord:
    """The lateral run of ``design`` on the same draws as an axial one
    (:func:`fly_lateral_many` of one seed)."""
    return fly_lateral_many(design, flight, np.asarray(draws)[None], t0, samples=samples,
                            axial_forces_n=None if axial_force_n is None else [axial_force_n],
                            controller=controller, **engine_options)[0]


def fly_lateral_many(design: Design, flight: Flight, draws: np.ndarray, t0: float, *,
                     samples: FlightSamples | None = None, axial_forces_n: list | None = None,
                     controller=None, **engine_options) -> list[SimulationRecord]:
    """The lateral runs of ``design`` on the draws (N, n, 2) of N axial ones.

    With a lateral controller and a force limit, each seed's differential force is
    limited to the headroom its axial force leaves (:func:`actuator_headroom`); a seed
    whose axial run stopped early (diverged) flies its lateral loop unlimited.
    ``engine_options`` go to :func:`lvctrl.sim._engine.engine.simulate_many`.
    """
    model = lateral_model(design, flight.vehicle, controller)
    n = draws.shape[1]
    room = None
    if model.controller is not None and design.actuator.limit_n is not None and axial_forces_n:
        room = np.stack([actuator_headroom(f, design.actuator.limit_n) if np.size(f) == n
                         else np.full(n, np.finfo(float).max) for f in axial_forces_n])
    if controller is None:  # the design's own loop: its transitions kept for other seeds
        engine_options.setdefault("cache_key", ("lateral", design))
    return simulate_many(model, flight, draws, t0, samples=samples, limits=room, **engine_options)


def fairing_on_top(rec: SimulationRecord, vehicle: Vehicle) -> np.ndarray:
    """The payload-top displacement at the samples while the fairing is on."""
    return rec["payload_top_m"][rec.t_s < vehicle.fairing.jettison_s]


@dataclass(frozen=True)
class FloorCheck:
    """The lowest isolator modes (axial and lateral rocking) of a design over a span.

    Frozen-time modes of the passive structure (the design's isolator; a
    controller's own poles are checked by ``lvctrl design --robust``) at every
    second and on both sides of every mass step.
    """

    floor_hz: float
    axial_min_hz: float
    axial_min_at_s: float
    lateral_min_hz: float
    lateral_min_at_s: float

    @property
    def ok(self) -> bool:
        return min(self.axial_min_hz, self.lateral_min_hz) >= self.floor_hz


def isolator_floor(design: Design, span_s: tuple[float, float], vehicle: Vehicle) -> FloorCheck:
    """:class:`FloorCheck` of ``design`` over ``span_s`` against the vehicle's GN&C floor.

    It depends on the design's isolator only, and is remembered per isolator, span and
    vehicle for the session.

    Parameters
    ----------
    design : Design
        The design whose isolator (axial and rocking modes) is checked.
    span_s : (float, float)
        The flight span, s.
    vehicle : Vehicle
        The vehicle, with its GN&C floor (``[lateral] gnc_floor_hz``).

    Returns
    -------
    FloorCheck
        The floor, the lowest axial and rocking isolator frequencies over the span and when.
    """
    return _floor(design.isolator.freq_hz, design.isolator.damping_ratio,
                  tuple(float(v) for v in span_s), vehicle)


@functools.lru_cache(maxsize=32)
def _floor(freq_hz: float, damping_ratio: float, span_s: tuple, vehicle: Vehicle) -> FloorCheck:
    t0, t1 = span_s
    end = float(np.nextafter(min(t1, vehicle.end_s), 0))
    times = set(np.arange(t0, end, 1.0).tolist()) | {end}
    steps = [s.separation_s for s in vehicle.stages[:-1]] + [vehicle.fairing.jettison_s]
    for te in steps:
        if t0 < te < end:
            times |= {float(np.nextafter(te, 0)), te}
    times = np.array(sorted(times))
    out = []
    for axis in ("axial", "lateral"):
        hist = modes(times, isolator_hz=freq_hz, damping_ratio=damping_ratio, vehicle=vehicle, axis=axis)
        f = hist.freq_hz[:, hist.labels.index("isolator")]
        i = int(np.argmin(f))
        out += [float(f[i]), float(times[i])]
    return FloorCheck(vehicle.lateral.gnc_floor_hz, *out)


@dataclass(frozen=True, eq=False)
class LateralSummary:
    """What verification reports on the lateral axis (the fairing envelope, the GN&C floor)."""

    peak_payload_top_m: float       # max |payload top - fairing| while the fairing is on (0 if never)
    payload_top_peak_to_peak_m: float
    payload_top_rms_m: float
    peak_rocking_rad: float
    payload_lateral_rms_g: float
    actuator_rms_n: float
    envelope_m: float
    gust: Gust
    gust_excite_hz: float
    floor: FloorCheck
    diverged_at_s: float | None
    record: SimulationRecord
    fairing_in_span: bool = True
    actuator_peak_n: float = 0.0
    #: each of the two actuators carries half the axial command plus or minus the
    #: differential one: max ``|F_axial / 2 +- u|`` over the span, and half the design's
    #: axial force limit as its capacity (None without a limit)
    per_actuator_peak_n: float | None = None
    per_actuator_limit_n: float | None = None
    saturated_fraction: float = 0.0   # of the samples, the differential force at its headroom
    g0_m_s2: float = 9.81             # the vehicle's standard gravity, for accelerations in g

    @property
    def actuators_ok(self) -> bool:
        return (self.per_actuator_limit_n is None or self.per_actuator_peak_n is None
                or self.per_actuator_peak_n <= self.per_actuator_limit_n * (1 + 1e-9))

    @property
    def envelope_ok(self) -> bool:
        return self.diverged_at_s is None and self.peak_payload_top_m <= self.envelope_m

    def report(self, span_s: tuple) -> str:
        """The lateral lines of :func:`~lvctrl.sim._verification.verify.verify` for a run over ``span_s``."""
        fl, g = self.floor, self.gust
        if self.record.t_s.size == 0:
            return (f"lateral DIVERGED at t = {self.diverged_at_s:.4f} s, in its first hold: no statistics"
                    if self.diverged_at_s is not None else "lateral: no holds flown")
        lines = [
            f"lateral: peak payload-top displacement {1e3 * self.peak_payload_top_m:.3f} mm "
            f"(peak-to-peak {1e3 * self.payload_top_peak_to_peak_m:.3f} mm, RMS "
            f"{1e3 * self.payload_top_rms_m:.3f} mm) vs the {1e3 * self.envelope_m:.1f} mm fairing "
            f"envelope: {'HOLDS' if self.envelope_ok else 'VIOLATED'}"
            + ("" if self.fairing_in_span else " (the fairing is jettisoned before the span: no envelope)")
            + f"; peak rocking {np.degrees(self.peak_rocking_rad):.4f} deg, payload lateral RMS "
            f"{number(self.payload_lateral_rms_g, '.4f')} g"
            + (f", differential force RMS {self.actuator_rms_n:.1f} N" if self.actuator_rms_n > 0 else "")
            + f"; gust {g.force_n:g} N at {g.t_start_s:g} s for "
            f"{1e3 * g.duration_s:.1f} ms (half a period of {self.gust_excite_hz:.2f} Hz)"
            + ("" if span_s[0] <= g.t_start_s < span_s[1] else ", outside the span")]
        if self.diverged_at_s is not None:
            frozen = self.record.frozen
            what = self.record.diverged_what or "the lateral loop left its bounds"
            why = ("the frozen lateral loop is stable at every instant: the response left the small-angle rocking "
                   "model's range (a gust too large for this isolator), it did not grow from instability"
                   if frozen is None or frozen.stable else "the lateral loop is unstable on the flight")
            lines.append(f"lateral DIVERGED at t = {self.diverged_at_s:.4f} s: {what}; {why}; its statistics "
                         "cover the samples before that")
        if self.actuator_peak_n > 0 and self.per_actuator_peak_n is not None:
            cap = self.per_actuator_limit_n
            lines.append(
                f"actuators: each carries half the axial force +- the differential one: peak "
                f"{self.per_actuator_peak_n:.1f} N"
                + ("" if cap is None else f" vs {cap:.1f} N (half the force limit): "
                   + ("within" if self.actuators_ok else "EXCEEDED")
                   + "; the differential force was held at the headroom the axial force left "
                   f"in {100 * self.saturated_fraction:.2f} % of samples"))
        lines.append(
            f"isolator modes: axial min {fl.axial_min_hz:.2f} Hz (at {fl.axial_min_at_s:g} s), "
            f"lateral rocking min {fl.lateral_min_hz:.2f} Hz (at {fl.lateral_min_at_s:g} s) vs the "
            f"{fl.floor_hz:g} Hz GN&C floor: {'HOLDS' if fl.ok else 'VIOLATED'}")
        return "\n".join(lines)

    def summary(self) -> dict:
        return {
            "peak_payload_top_m": self.peak_payload_top_m,
            "payload_top_peak_to_peak_m": self.payload_top_peak_to_peak_m,
            "payload_top_rms_m": self.payload_top_rms_m,
            "peak_rocking_deg": float(np.degrees(self.peak_rocking_rad)),
            "payload_lateral_rms_g": self.payload_lateral_rms_g,
            "lateral_actuator_rms_n": self.actuator_rms_n,
            "lateral_actuator_peak_n": self.actuator_peak_n,
            "per_actuator_peak_n": self.per_actuator_peak_n,
            "per_actuator_limit_n": self.per_actuator_limit_n,
            "lateral_saturated_fraction": self.saturated_fraction,
            "envelope_m": self.envelope_m, "envelope_ok": self.envelope_ok,
            "fairing_in_span": self.fairing_in_span,
            "gust_start_s": self.gust.t_start_s, "gust_duration_s": self.gust.duration_s,
            "gust_force_n": self.gust.force_n, "gust_excite_hz": self.gust_excite_hz,
            "gnc_floor_hz": self.floor.floor_hz, "floor_ok": self.floor.ok,
            "axial_isolator_min_hz": self.floor.axial_min_hz,
            "axial_isolator_min_at_s": self.floor.axial_min_at_s,
            "lateral_isolator_min_hz": self.floor.lateral_min_hz,
            "lateral_isolator_min_at_s": self.floor.lateral_min_at_s,
            "lateral_diverged_at_s": self.diverged_at_s,
        }


def lateral_summary(rec: SimulationRecord, floor: FloorCheck, vehicle: Vehicle, *,
                    axial_force_n: np.ndarray | None = None,
                    axial_limit_n: float | None = None) -> LateralSummary:
    """Peak and RMS numbers of a lateral run; the envelope counts while the fairing is on.

    ``axial_force_n``: the axial actuator force on the same samples (from the
    axial verification), for the load on each of the two actuators.
    """
    top = rec["payload_top_m"]
    top_on = fairing_on_top(rec, vehicle)
    fairing_in_span = bool(top_on.size)
    if not fairing_in_span:
        top_on = np.zeros(1)
    g0 = vehicle.earth.g0_m_s2
    u = rec["actuator_n"]
    per = None
    if axial_force_n is not None:
        k = min(u.size, np.size(axial_force_n))
        half = 0.5 * np.asarray(axial_force_n)[:k]
        per = float(np.max(np.abs(half) + np.abs(u[:k]))) if k else 0.0
    metrics = run_metrics(rec, g0, "lateral")
    return LateralSummary(
        peak_payload_top_m=metrics["peak_payload_top_m"],
        payload_top_peak_to_peak_m=float(np.ptp(top_on)),
        payload_top_rms_m=rmsg(top) if top.size else 0.0,
        peak_rocking_rad=float(np.max(np.abs(rec["rocking_rad"]))) if top.size else 0.0,
        payload_lateral_rms_g=metrics["payload_lateral_rms_g"],
        actuator_rms_n=metrics["lateral_actuator_rms_n"],
        envelope_m=vehicle.lateral.envelope_m, gust=rec.gust,
        gust_excite_hz=0.5 / rec.gust.duration_s, floor=floor, diverged_at_s=rec.diverged_at_s,
        record=rec, fairing_in_span=fairing_in_span,
        actuator_peak_n=float(np.max(np.abs(u))) if u.size else 0.0, per_actuator_peak_n=per,
        per_actuator_limit_n=None if axial_limit_n is None else 0.5 * axial_limit_n,
        saturated_fraction=float(np.mean(rec.saturated)) if rec.saturated is not None
        and rec.saturated.size else 0.0, g0_m_s2=g0)
