r"""The lateral (rocking) response over the flight: gust, lateral noise, differential control.

The lateral chain (:mod:`lvctrl.lateral`) is driven by the same held white noise
as the axial verification (the same draws, through the same ``noisefilt``
filters and Eq. 19 / thrust scales, times the transmission factors), by the
50 Hz resonant burn (times ``T_N``), and by the gust pulse at the base of Lower.
As in :mod:`lvctrl.verify`, everything is linear between noise samples and each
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

The gust is held per sample (its start and length rounded to the 2.5 ms grid).

**Actuator limit.** The differential force shares the two ring actuators with the
axial command (``F/2 + u`` and ``F/2 - u``), each good for half the design's
``force_limit_n``.  The axial loop has priority: the lateral loop gets a 400 Hz
sampled limiter at the headroom the axial force leaves in each hold
(:func:`actuator_headroom`), like the axial limiter (decided on the force the
unsaturated loop would have at mid-hold, then held).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .ascent import Flight
from .controllers import build_lateral_controller
from .designs import Design
from .environment import Gust, gust_for
from .lateral import LATERAL_INPUTS, LATERAL_OUTPUTS, LateralChain, chain_for_properties, lateral_plant_matrices
from .lateral_massprops import lateral_properties
from .metrics import rmsg
from .simulate import AugmentedLayout, assemble_loop, loop_force, stage_change_map
from .vehicle import Vehicle

__all__ = ["LateralModel", "LateralRecord", "simulate_lateral", "design_gust", "LATERAL_RECORD",
           "actuator_headroom", "fly_lateral", "fairing_on_top", "isolator_floor", "lateral_summary", "LateralSummary", "FloorCheck"]

#: What a lateral run records at every sample (middle of each hold).
LATERAL_RECORD = ("rocking_rad", "payload_top_m", "payload_top_abs_m", "ay_payload_m_s2",
                  "actuator_n")


@dataclass(frozen=True, eq=False)
class LateralRecord:
    """Arrays over the samples that ran."""

    t_s: np.ndarray
    record: np.ndarray  # (n, len(LATERAL_RECORD))
    gust: Gust
    diverged_at_s: float | None
    n_blocks: int
    saturated: np.ndarray | None = None  # (n,) bool: the differential force held at its headroom

    def __getitem__(self, name: str) -> np.ndarray:
        return self.record[:, LATERAL_RECORD.index(name)]


class LateralModel(AugmentedLayout):
    """Closed-loop lateral matrices of a design for the coefficients at one instant.

    State ``z = (q, q', f_M, f_A, r, x_c)`` (:class:`lvctrl.simulate.AugmentedLayout`):
    the reduced rotations and rates, the two (scaled) shaping filters, the
    resonant-burn oscillator and the lateral controller; held inputs
    ``u = (s_M w_M, s_A w_A, gust)``.
    """

    def __init__(self, design: Design, vehicle: Vehicle, controller=None):
        super().__init__(design, vehicle,
                         build_lateral_controller(design, vehicle=vehicle)
                         if controller is None else controller, LATERAL_OUTPUTS)
        self._rec_rows = [LATERAL_OUTPUTS.index(n) for n in LATERAL_RECORD[:-1]]

    def chain(self, t: float) -> LateralChain:
        props = lateral_properties(t, self.vehicle)
        return chain_for_properties(props, isolator_hz=self.design.isolator.freq_hz,
                                    damping_ratio=self.design.isolator.damping_ratio,
                                    vehicle=self.vehicle)

    def matrices(self, chain: LateralChain, *, res_on: bool, motor_raw: bool = False,
                 aero_raw: bool = False, motor_log_rate: float = 0.0, aero_log_rate: float = 0.0,
                 direct_scales: tuple[float, float] | None = None,
                 saturation: bool = False) -> dict:
        """Closed-loop ``A``, ``B``, the record rows ``Cr``, ``Dr`` and the force ``Lz z + Lu u``.

        With ``saturation``, also ``A_sat``, ``B_sat``, ``Cr_sat``, ``Dr_sat``: the
        same with the differential force held as a fourth input (a saturated hold).

        Scaled filter form (held inputs ``s w``), or with ``direct_scales = (s_M, s_A)``
        the direct form: unscaled filter states, the scales multiplying their
        outputs, held inputs ``w`` (what :mod:`lvctrl.reference_sim` integrates).
        """
        ap, bp, cp, dp = lateral_plant_matrices(chain, self.vehicle.earth.g0_m_s2)
        _, _, c_f, d_f = self.filt
        n, ix = self.n, self.idx
        n_in = len(LATERAL_INPUTS)
        gz = np.zeros((n_in, n))
        gu = np.zeros((n_in, 3))
        if direct_scales is not None:
            gm, ga = direct_scales
            motor_log_rate = aero_log_rate = 0.0
        else:
            gm = 0.0 if motor_raw else 1.0
            ga = 0.0 if aero_raw else 1.0
        gu[0, 2] = 1.0
        gz[1, ix["fm"]], gu[1, 0] = gm * c_f, gm * d_f
        if res_on:
            gz[1, ix["res"].start] = 1.0
        gz[2, ix["fa"]], gu[2, 1] = ga * c_f, ga * d_f
        e_a = np.zeros(n_in)
        e_a[LATERAL_INPUTS.index("actuator_n")] = 1.0
        cz = np.zeros((cp.shape[0], n))
        cz[:, ix["plant"]] = cp
        y_z, y_u, y_a = cz + dp @ gz, dp @ gu, dp @ e_a
        ctrl = self.controller
        rows = self.sensor_rows if ctrl is not None else None
        lz, lu = loop_force(ctrl, rows, y_z, y_u, y_a, ix["ctrl"], self.design.name)
        rates = (0.0 if motor_raw else motor_log_rate, 0.0 if aero_raw else aero_log_rate)
        sel = self._rec_rows

        def assemble(with_loop: bool):
            """A, B and record rows with the loop closed, or the force held as a 4th input."""
            a, b, pz, pu = assemble_loop(ix, ap, bp, gz, gu, e_a, lz, lu, self.filt, rates,
                                         self.omega_burn, ctrl, rows, y_z, y_u, y_a, with_loop)
            cr = np.vstack([cz[sel] + dp[sel] @ pz, lz if with_loop else np.zeros(n)])
            dr = np.vstack([dp[sel] @ pu, lu if with_loop else np.zeros(3)])
            if not with_loop:
                dr = np.hstack([dr, np.append(dp[sel] @ e_a, 1.0)[:, None]])
                return a, b, cr, dr
            return a, b[:, :3], cr, dr

        a_cl, b_cl, cr, dr = assemble(True)
        out = {"A": a_cl, "B": b_cl, "Cr": cr, "Dr": dr, "Lz": lz, "Lu": lu}
        if saturation:
            out["A_sat"], out["B_sat"], out["Cr_sat"], out["Dr_sat"] = assemble(False)
        return out

def design_gust(design: Design, vehicle: Vehicle) -> Gust:
    """The vehicle's gust for this design: half a period of ``gust_excite_hz``, or of
    the design's payload rocking mode at the gust time when that is 0."""
    from .modes import MODE_LABELS, modes

    lat = vehicle.lateral
    f = lat.gust_excite_hz
    if f <= 0:
        hist = modes([lat.gust_start_s], isolator_hz=design.isolator.freq_hz,
                     damping_ratio=design.isolator.damping_ratio, vehicle=vehicle, axis="lateral")
        f = float(hist.freq_hz[0, MODE_LABELS.index("isolator")])
    return gust_for(f, lat.gust_force_n, lat.gust_start_s)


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

    The axial :func:`lvctrl.simulate.stage_change_map` with the momentum weights
    ``M 1`` in place of the masses: full rotations from the old reduction; at a
    separation the new Lower and Upper (the stage that was in Inert) take Inert's
    rotation; the rigid pitch is then removed with the new inertias (``w^T Theta = 0``).
    """
    return stage_change_map(old.momentum_weights(), new.momentum_weights(), 0,
                            1 if stage_changed else 0, q, v)


def simulate_lateral(
    design: Design, flight: Flight, draws: np.ndarray, t0: float, *, samples=None,
    gust: Gust | None = None, max_block_s: float = 1.0, refresh_tol: float = 1e-2,
    scale_tol: float = 1e-2, divergence_rad: float = 1.0, controller=None,
    headroom_n: np.ndarray | None = None,
) -> LateralRecord:
    """Lateral response of ``design`` over ``len(draws)`` samples from ``t0`` (s).

    ``draws`` are the standard-normal noise draws of the axial verification
    (shape (n, 2)); ``samples`` its :class:`lvctrl.verify.FlightSamples`.
    ``headroom_n`` (one per sample): the largest differential force each hold
    allows, for the sampled limiter (see :func:`actuator_headroom`); None: no limit.
    """
    from .verify import _run_blocks, _schedule, _Transitions, flight_samples

    veh = flight.vehicle
    ts = veh.environment.sample_time_s
    n = draws.shape[0]
    model = LateralModel(design, veh, controller)
    fs = samples if samples is not None else flight_samples(flight, t0, n)
    gust = design_gust(design, veh) if gust is None else gust
    sched = _schedule(flight, fs, draws, t0, refresh_tol=refresh_tol, scale_tol=scale_tol,
                      max_block_s=max_block_s)
    u_all = np.column_stack([sched.noise, gust.force(fs.mid)])
    eps = 1e-9
    end_m = float(np.nextafter(veh.end_s, 0))

    limited = headroom_n is not None and model.controller is not None
    if limited:
        headroom_n = np.asarray(headroom_n, dtype=float)
        if headroom_n.shape != (n,) or np.any(headroom_n < 0) or not np.all(np.isfinite(headroom_n)):
            raise ValueError(f"headroom_n must be {n} finite values >= 0 N, got shape {headroom_n.shape}")

    def transitions(k: int, side: int):
        """(transitions, chain) at edge k from inside hold k (side +1) or hold k - 1 (side -1)."""
        j = k if side > 0 else k - 1
        chain = model.chain(float(np.clip(fs.edges[k] + side * eps, 0.0, end_m)))
        rate_m, rate_a = sched.log_rates(fs, k, side, ts)
        mats = model.matrices(chain, res_on=bool(fs.res_on[j]), motor_raw=bool(sched.raw_m[j]),
                              aero_raw=bool(sched.raw_a[j]), motor_log_rate=rate_m,
                              aero_log_rate=rate_a, saturation=limited)
        return _Transitions(mats, ts, 1.0 if limited else None), chain

    def remap(e, before, after, z):
        z[:4], z[4:8] = remap_rotations(before, after, fs.stage[e] != fs.stage[e - 1], z[:4], z[4:8])

    rec = np.empty((n, len(LATERAL_RECORD)))
    sat = np.zeros(n, dtype=bool)
    z = np.zeros(model.n)
    if fs.res_on[0]:
        z[model.idx["res"]] = model.resonant_state(t0)
    done, diverged = _run_blocks(
        sched, fs, transitions, u_all, z, rec, sat, limits=headroom_n if limited else None,
        actuator_col=LATERAL_RECORD.index("actuator_n"), bound=divergence_rad,
        filters=(model.idx["fm"], model.idx["fa"]), remap=remap)
    return LateralRecord(t_s=fs.mid[:done], record=rec[:done], gust=gust, diverged_at_s=diverged,
                         n_blocks=len(sched.starts), saturated=sat[:done])


def fly_lateral(design: Design, flight: Flight, draws: np.ndarray, t0: float, *, samples,
                axial_force_n: np.ndarray) -> LateralRecord:
    """The lateral run beside an axial one on the same draws: the differential force
    limited to the headroom the axial force leaves (:func:`actuator_headroom`).  If
    the axial run stopped early (diverged), the lateral loop runs unlimited."""
    room = actuator_headroom(axial_force_n, design.actuator.limit_n)
    if room is not None and room.size != draws.shape[0]:
        room = None
    return simulate_lateral(design, flight, draws, t0, samples=samples, headroom_n=room)


def fairing_on_top(rec: LateralRecord, vehicle: Vehicle) -> np.ndarray:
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
    """:class:`FloorCheck` of ``design`` over ``span_s`` against the vehicle's GN&C floor."""
    from .modes import MODE_LABELS, modes

    t0, t1 = span_s
    end = float(np.nextafter(min(t1, vehicle.end_s), 0))
    times = set(np.arange(t0, end, 1.0).tolist()) | {end}
    steps = [s.separation_s for s in vehicle.stages[:-1]] + [vehicle.fairing.jettison_s]
    for te in steps:
        if t0 < te < end:
            times |= {float(np.nextafter(te, 0)), te}
    times = np.array(sorted(times))
    k = MODE_LABELS.index("isolator")
    out = []
    for axis in ("axial", "lateral"):
        f = modes(times, isolator_hz=design.isolator.freq_hz,
                  damping_ratio=design.isolator.damping_ratio, vehicle=vehicle,
                  axis=axis).freq_hz[:, k]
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
    record: LateralRecord
    fairing_in_span: bool = True
    actuator_peak_n: float = 0.0
    #: each of the two actuators carries half the axial command plus or minus the
    #: differential one: max |F_axial / 2 +- u| over the span, and half the design's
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


def lateral_summary(rec: LateralRecord, floor: FloorCheck, vehicle: Vehicle, *,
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
    return LateralSummary(
        peak_payload_top_m=float(np.max(np.abs(top_on))),
        payload_top_peak_to_peak_m=float(np.ptp(top_on)),
        payload_top_rms_m=rmsg(top), peak_rocking_rad=float(np.max(np.abs(rec["rocking_rad"]))),
        payload_lateral_rms_g=rmsg(rec["ay_payload_m_s2"]) / g0, actuator_rms_n=rmsg(u),
        envelope_m=vehicle.lateral.envelope_m, gust=rec.gust,
        gust_excite_hz=0.5 / rec.gust.duration_s, floor=floor, diverged_at_s=rec.diverged_at_s,
        record=rec, fairing_in_span=fairing_in_span,
        actuator_peak_n=float(np.max(np.abs(u))) if u.size else 0.0, per_actuator_peak_n=per,
        per_actuator_limit_n=None if axial_limit_n is None else 0.5 * axial_limit_n,
        saturated_fraction=float(np.mean(rec.saturated)) if rec.saturated is not None
        and rec.saturated.size else 0.0, g0_m_s2=g0)
