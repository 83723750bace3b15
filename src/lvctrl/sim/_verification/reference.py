"""A reference integration of any vibration model with ``solve_ivp``, hold by hold.

The same closed-loop model as the engine (:mod:`lvctrl.sim._engine.engine`: the
matrices of a :class:`lvctrl.sim._engine.loop.VibrationModel`, axial or lateral), but in
the direct form (unscaled filter states, the thrust and Eq. 19 scales multiplying
their outputs) and with the coefficients varying *continuously* in time instead of
frozen over blocks, the thrust and drag varying within each hold.  Each 1/400 s
hold is integrated separately (the held noise is a step at every sample, which
an adaptive solver must not step across), with the coefficient matrices and the
extra held inputs interpolated quadratically through their values just after the
start, at the middle and just before the end of the hold (their own variation
over 2.5 ms is smooth and tiny).  A mass step between two holds is mapped by the
model's own :meth:`~lvctrl.sim._engine.loop.VibrationModel.remap`.  With force limits the
limiter is the model's 400 Hz sampled one (decided on the unsaturated force at the
middle of each hold, the limited force held over it), so that both integrate the
same equations.

Used by the tests (short windows, DOP853 at rtol 1e-10) and by the benchmarks
(90 s, also RK45 at the thesis's ode45 tolerances rtol 1e-3, atol 1e-6).

>>> from lvctrl.design._controllers import shipped_design
>>> from lvctrl.flight._integrate import fly
>>> from lvctrl.sim._engine.samples import noise_draws
>>> rec = reference_simulation(shipped_design("passive_30hz"), fly(t_end=21.0),
...                            noise_draws(8000, 8040, 0, None), 20.0)    # 40 holds from 20 s
>>> rec["a_payload_m_s2"].shape
(40,)
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from ...design._files import Design
from ...flight._ascent import Flight
from ...model._massprops import component_masses
from .._engine.hold import zoh
from .._engine.loop import Coefficients, LoopMatrices, VibrationModel
from .._engine.records import SimulationRecord
from .._loops.axial import AxialModel

__all__ = ["reference_simulation"]


def _lagrange3(tt: float, t_a: float, t_b: float) -> tuple[float, float, float]:
    """Quadratic Lagrange weights of a hold's start, middle and end at ``tt``."""
    x = (tt - t_a) / (t_b - t_a)
    return (2 * (x - 0.5) * (x - 1), -4 * x * (x - 1), 2 * x * (x - 0.5))


def _solve_hold(rhs, t_a: float, t_b: float, z: np.ndarray, method: str, rtol: float, atol: float):
    """One hold integrated by ``solve_ivp`` (dense output); an error names the time."""
    sol = solve_ivp(rhs, (t_a, t_b), z, method=method, rtol=rtol, atol=atol, dense_output=True)
    if not sol.success:
        raise RuntimeError(f"reference integration failed at t = {t_a:g} s: {sol.message}")
    return sol


def _hold_inputs(model: VibrationModel, flight: Flight, t3: np.ndarray) -> np.ndarray:
    """(n, 3, k) extra held inputs at each hold's start, middle and end (all at the middle
    for a model whose extra inputs are held per sample, ``model.extra_held``)."""
    if model.extra_held:
        t3 = np.repeat(t3[:, 1:2], 3, axis=1)
    flat = t3.ravel()
    extra = model.extra_inputs(flat, flight.thrust_n(flat), flight.drag_n(flat))
    return extra.reshape(t3.shape + (extra.shape[1],))


def _limited_force(mid: LoopMatrices, z: np.ndarray, u_mid: np.ndarray, ts: float) -> float:
    """The unsaturated loop's force at mid-hold, from the exact half-step transition of
    the mid-hold matrices (the model's sampled limiter)."""
    _, _, phi_h, gam_h = zoh(mid.a, mid.b, ts)
    z_pred = phi_h @ z + gam_h @ u_mid
    return float(mid.lz @ z_pred + mid.lu @ u_mid)


def _integrate_hold(mats: list, z: np.ndarray, t3: tuple, w: np.ndarray, ex: np.ndarray,
                    limit: float | None, ts: float, solver: tuple, gauss: int = 0):
    """One hold ``t3 = (start, middle, end)``: the matrices at its start, middle and end
    (``mats``), noise ``w`` held, the extra inputs ``ex`` (3, k) interpolated.  Returns
    (the record at mid-hold, the state at the end, whether the limiter held the force, and
    with ``gauss`` points each record's mean square over the hold by Gauss-Legendre on the
    dense output, the record rows interpolated as the matrices are)."""
    t_a, t_m, t_b = t3

    def inputs(tt):
        l0, l1, l2 = _lagrange3(tt, t_a, t_b)
        return np.concatenate([w, l0 * ex[0] + l1 * ex[1] + l2 * ex[2]])

    held = None
    u_mid = inputs(t_m)
    if limit is not None:
        ua_mid = _limited_force(mats[1], z, u_mid, ts)
        if abs(ua_mid) > limit:
            held = np.copysign(limit, ua_mid)
    key_a, key_b = ("a_sat", "b_sat") if held is not None else ("a", "b")

    def rhs(tt, y):
        l0, l1, l2 = _lagrange3(tt, t_a, t_b)
        u = inputs(tt) if held is None else np.append(inputs(tt), held)
        a = l0 * getattr(mats[0], key_a) + l1 * getattr(mats[1], key_a) + l2 * getattr(mats[2], key_a)
        b = l0 * getattr(mats[0], key_b) + l1 * getattr(mats[1], key_b) + l2 * getattr(mats[2], key_b)
        return a @ y + b @ u

    sol = _solve_hold(rhs, t_a, t_b, z, *solver)
    key_c, key_d = ("cr_sat", "dr_sat") if held is not None else ("cr", "dr")

    def record(tt, lagrange):
        zz = sol.sol(tt)
        u = inputs(tt) if held is None else np.append(inputs(tt), held)
        c = sum(li * getattr(m, key_c) for li, m in zip(lagrange, mats))
        d = sum(li * getattr(m, key_d) for li, m in zip(lagrange, mats))
        return c @ zz + d @ u

    row = record(t_m, (0.0, 1.0, 0.0))
    ms = None
    if gauss:
        x, wts = np.polynomial.legendre.leggauss(gauss)
        taus = t_a + 0.5 * (x + 1.0) * (t_b - t_a)
        ms = sum(wi * record(tt, _lagrange3(tt, t_a, t_b)) ** 2 for wi, tt in zip(wts, taus)) / 2.0
    return row, sol.y[:, -1], held is not None, ms


def reference_simulation(model: VibrationModel | Design, flight: Flight, draws: np.ndarray,
                         t0: float, *, limits: np.ndarray | None = None, method: str = "DOP853",
                         rtol: float = 1e-10, atol: float = 1e-12, gauss_points: int = 0) -> SimulationRecord:
    """Integrate ``model`` over ``len(draws)`` holds from ``t0`` (s).

    Parameters
    ----------
    model : VibrationModel or Design
        A model (e.g. ``LateralModel(design, vehicle, gust=...)``), or a design for its
        axial model (:class:`~lvctrl.sim._loops.axial.AxialModel`, its force limit applied).
    limits : ndarray, shape (n,), optional
        The sampled limiter's limit per hold, N (the engine's ``limits``).
    method, rtol, atol
        ``solve_ivp``'s.
    gauss_points : int
        With more than 0, also each hold's continuous-time mean square of every record
        (``hold_mean_square``) by Gauss-Legendre on that many points of the dense output.
    """
    if isinstance(model, Design):
        model = AxialModel(model, flight.vehicle)
        if model.limit is not None and limits is None:
            limits = np.full(draws.shape[0], float(model.limit))
    veh = flight.vehicle
    env = veh.environment
    ts = env.sample_time_s
    n = draws.shape[0]
    scale = np.sqrt(np.array([env.motor_covariance, env.aero_covariance]) / ts)
    grid = t0 + 0.5 * ts * np.arange(2 * n + 1)  # starts, middles, ends
    # each hold just after its start, its middle and just before its end: a hold that
    # ends at an event (burn-out, ignition) interpolates its own side of it
    eps = 1e-9
    hi = min(flight.t_end_s, float(np.nextafter(veh.end_s, 0)))
    t3 = np.clip(np.column_stack([grid[0:-1:2] + eps, grid[1::2], grid[2::2] - eps]), 0.0, hi)
    s_m = env.motor_gain * flight.thrust_n(t3.ravel()).reshape(t3.shape) / env.motor_thrust_ref_n
    s_a = flight.aero_scale(t3.ravel()).reshape(t3.shape)
    extra = _hold_inputs(model, flight, t3)
    cm = component_masses(t3.ravel(), veh)
    masses = cm.as_array().reshape(t3.shape + (-1,))
    stages = cm.stage_index.reshape(t3.shape)
    rec = np.empty((n, len(model.record_names)))
    hms = np.empty((n, len(model.record_names))) if gauss_points else None
    sat = np.zeros(n, dtype=bool)
    z, prev_end = None, None
    for k in range(n):
        res_on = bool(grid[2 * k + 1] < env.resonant_burn_end_s)
        coefs = [Coefficients(t_s=float(t3[k, i]), masses_kg=masses[k, i], stage_index=int(stages[k, 1]),
                              motor_scale=float(s_m[k, i]), aero_scale=float(s_a[k, i]),
                              resonant_on=res_on) for i in range(3)]
        mats = [model.matrices(c, scaled=False, saturation=limits is not None) for c in coefs]
        if z is None:
            z = model.initial_state(flight, t0)
            if res_on:
                z[model.idx["res"]] = model.resonant_state(t0)
        elif (coefs[0].stage_index != prev_end.stage_index
              or np.max(np.abs(coefs[0].masses_kg - prev_end.masses_kg)) > 1.0):
            z = z.copy()
            model.remap(z, prev_end, coefs[0])
        rec[k], z, sat[k], ms = _integrate_hold(
            mats, z, tuple(grid[2 * k:2 * k + 3]), draws[k] * scale, extra[k],
            None if limits is None else float(limits[k]), ts, (method, rtol, atol), gauss_points)
        if hms is not None:
            hms[k] = ms
        prev_end = Coefficients(t_s=float(t3[k, 2]), masses_kg=masses[k, 2],
                                stage_index=int(stages[k, 2]),
                                motor_scale=0.0, aero_scale=0.0, resonant_on=res_on)
    return SimulationRecord(t_s=grid[1::2], record=rec, saturated=sat, diverged_at_s=None,
                            n_blocks=n, names=model.record_names, gust=model.gust,
                            fairing_s=model.fairing_s, hold_mean_square=hms,
                            mean_square_names=tuple(model.record_names) if gauss_points else ())
