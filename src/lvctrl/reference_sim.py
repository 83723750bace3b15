"""A reference integration of the verifier's equations with ``solve_ivp``.

The same closed-loop model as :mod:`lvctrl.verify` (the matrices of
:class:`lvctrl.simulate.AugmentedModel`), but with the coefficients varying
*continuously* in time instead of frozen over blocks, the thrust and drag
varying within each sample.  The actuator limit is the model's 400 Hz sampled
limiter in both (decided on the unsaturated force at the middle of each hold,
the limited force held over it), so that both integrate the same equations.
Each 1/400 s hold is integrated separately (the held noise is a step at every
sample, which an adaptive solver must not step across), with the coefficient
matrices interpolated quadratically through their values at the start, middle
and end of the hold (their own variation over 2.5 ms is smooth and tiny).

Used by the tests (short windows, DOP853 at rtol 1e-10) and by the benchmark
(90 s, also RK45 at the thesis's ode45 tolerances rtol 1e-3, atol 1e-6).
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from .ascent import Flight
from .designs import Design
from .massprops import component_masses
from .simulate import AugmentedModel, Coefficients, stage_change_map
from .verify import SimulationRecord, _initial_static

__all__ = ["reference_simulation", "reference_lateral"]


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


def reference_simulation(design: Design, flight: Flight, draws: np.ndarray, t0: float, *,
                         method: str = "DOP853", rtol: float = 1e-10,
                         atol: float = 1e-12) -> SimulationRecord:
    """Integrate the vibration model over ``len(draws)`` holds from ``t0`` (s)."""
    veh = flight.vehicle
    env = veh.environment
    ts = env.sample_time_s
    n = draws.shape[0]
    model = AugmentedModel(design, veh)
    scale = np.sqrt(np.array([env.motor_covariance, env.aero_covariance]) / ts)
    grid = t0 + 0.5 * ts * np.arange(2 * n + 1)  # starts, middles, ends
    # inside each hold: starts just after, ends just before, so a hold that ends at an
    # event (burn-out, ignition) interpolates its own side of the discontinuity
    eps = 1e-9
    inner = grid.copy()
    inner[0::2] += eps
    t_lo = np.minimum(inner, flight.t_end_s)
    t_hi = np.clip(grid - eps, 0.0, flight.t_end_s)
    thrust_lo, thrust_hi = flight.thrust_n(t_lo), flight.thrust_n(t_hi)
    drag_lo, drag_hi = flight.drag_n(t_lo), flight.drag_n(t_hi)
    s_m_lo = env.motor_gain * thrust_lo / env.motor_thrust_ref_n
    s_m_hi = env.motor_gain * thrust_hi / env.motor_thrust_ref_n
    s_a_lo, s_a_hi = flight.aero_scale(t_lo), flight.aero_scale(t_hi)
    limit = model.limit
    rec = np.empty((n, 11 + 2))
    sat = np.zeros(n, dtype=bool)

    z = None
    prev_masses, prev_stage = None, None
    for k in range(n):
        j0, jm, j1 = 2 * k, 2 * k + 1, 2 * k + 2
        # the hold's own stage: the masses just inside its ends
        inside = component_masses(grid[jm], veh)
        m_mid = inside.as_array()
        st = int(inside.stage_index)
        mats = []
        for j, side in ((j0, "lo"), (jm, "lo"), (j1, "hi")):
            tj = grid[j] + (eps if j == j0 else -eps if j == j1 else 0.0)
            mj = component_masses(min(tj, np.nextafter(veh.end_s, 0)), veh).as_array()
            sm = (s_m_lo if side == "lo" else s_m_hi)[j]
            sa = (s_a_lo if side == "lo" else s_a_hi)[j]
            mats.append(model.matrices(Coefficients(
                t_s=float(tj), masses_kg=mj, stage_index=st, motor_scale=float(sm),
                aero_scale=float(sa), resonant_on=bool(grid[jm] < env.resonant_burn_end_s))))
        thrust3 = (thrust_lo[j0], thrust_lo[jm], thrust_hi[j1])
        drag3 = (drag_lo[j0], drag_lo[jm], drag_hi[j1])
        if z is None:
            z = _initial_static(model, flight, t0) if t0 > 0 else np.zeros(model.n)
            if grid[jm] < env.resonant_burn_end_s:
                z[model.idx["res"]] = model.resonant_state(t0)
        elif st != prev_stage or np.max(np.abs(m_mid - prev_masses)) > 1.0:
            q, v = stage_change_map(prev_masses, m_mid, prev_stage, st, z[:4], z[4:8])
            z = z.copy()
            z[:4], z[4:8] = q, v
        w = draws[k] * scale
        t_a, t_b = grid[j0], grid[j1]

        def interp(key, tt):
            l0, l1, l2 = _lagrange3(tt, t_a, t_b)
            return l0 * mats[0][key] + l1 * mats[1][key] + l2 * mats[2][key]

        def inputs(tt):
            l0, l1, l2 = _lagrange3(tt, t_a, t_b)
            return np.array([w[0], w[1], l0 * thrust3[0] + l1 * thrust3[1] + l2 * thrust3[2],
                             l0 * drag3[0] + l1 * drag3[1] + l2 * drag3[2]])

        held = None
        if limit is not None:
            # the model's sampled limiter: the unsaturated loop's force at mid-hold, from
            # the exact half-step transition of the mid-hold matrices
            n_z, n_u = mats[1]["B"].shape
            big = np.zeros((n_z + n_u, n_z + n_u))
            big[:n_z, :n_z], big[:n_z, n_z:] = mats[1]["A"], mats[1]["B"]
            e_h = expm(big * 0.5 * ts)
            u_mid = inputs(grid[jm])
            z_pred = e_h[:n_z, :n_z] @ z + e_h[:n_z, n_z:] @ u_mid
            ua_mid = mats[1]["Lz"] @ z_pred + mats[1]["Lu"] @ u_mid
            if abs(ua_mid) > limit:
                held = np.copysign(limit, ua_mid)
                sat[k] = True

        def rhs(tt, y):
            u = inputs(tt)
            if held is not None:
                return interp("A_sat", tt) @ y + interp("B_sat", tt) @ np.append(u, held)
            return interp("A", tt) @ y + interp("B", tt) @ u

        sol = _solve_hold(rhs, t_a, t_b, z, method, rtol, atol)
        zm = sol.sol(grid[jm])
        u = inputs(grid[jm])
        mm = mats[1]
        if held is not None:
            rec[k] = mm["Cr_sat"] @ zm + mm["Dr_sat"] @ np.append(u, held)
        else:
            rec[k] = mm["Cr"] @ zm + mm["Dr"] @ u
        z = sol.y[:, -1]
        prev_masses, prev_stage = m_mid, st
    return SimulationRecord(t_s=grid[1::2], record=rec, saturated=sat, diverged_at_s=None,
                            n_blocks=n)


def reference_lateral(design: Design, flight: Flight, draws: np.ndarray, t0: float, gust, *,
                      method: str = "DOP853", rtol: float = 1e-9, atol: float = 1e-12):
    """``solve_ivp`` (default DOP853) of the lateral model of :mod:`lvctrl.lateral_sim`, hold by hold.

    The direct form (unscaled filters, the thrust and Eq. 19 scales multiplying
    their outputs), with the inertia matrix, springs and scales varying within
    each hold (quadratic through its start, middle and end).  Mass steps use the
    model's :func:`~lvctrl.lateral_sim.remap_rotations`.  Returns a
    :class:`~lvctrl.lateral_sim.LateralRecord`.
    """
    from .lateral_sim import LATERAL_RECORD, LateralModel, LateralRecord, remap_rotations

    veh = flight.vehicle
    env = veh.environment
    ts = env.sample_time_s
    n = draws.shape[0]
    model = LateralModel(design, veh)
    scale = np.sqrt(np.array([env.motor_covariance, env.aero_covariance]) / ts)
    grid = t0 + 0.5 * ts * np.arange(2 * n + 1)
    eps = 1e-9
    # each hold at just after its start, its middle and just before its end (its own side
    # of a separation or ignition on its edge)
    hi = min(flight.t_end_s, np.nextafter(veh.end_s, 0))
    t3 = np.clip(np.column_stack([grid[0:-1:2] + eps, grid[1::2], grid[2::2] - eps]), 0.0, hi)
    s_m = env.motor_gain * flight.thrust_n(t3.ravel()).reshape(t3.shape) / env.motor_thrust_ref_n
    s_a = flight.aero_scale(t3.ravel()).reshape(t3.shape)
    g_mid = gust.force(grid[1::2])
    rec = np.empty((n, len(LATERAL_RECORD)))
    z, prev_chain, prev_stage = None, None, None
    for k in range(n):
        j = (2 * k, 2 * k + 1, 2 * k + 2)
        res_on = bool(grid[j[1]] < env.resonant_burn_end_s)
        chains = [model.chain(float(t3[k, i])) for i in range(3)]
        mats = [model.matrices(c, res_on=res_on, direct_scales=(float(s_m[k, i]), float(s_a[k, i])))
                for i, c in enumerate(chains)]
        stage = int(component_masses(grid[j[1]], veh).stage_index)
        if z is None:
            z = np.zeros(model.n)
            if res_on:
                z[model.idx["res"]] = model.resonant_state(t0)
        elif (stage != prev_stage
              or np.max(np.abs(chains[0].inertia_matrix - prev_chain.inertia_matrix))
              > 1e-3 * np.max(np.abs(prev_chain.inertia_matrix))):
            z = z.copy()
            z[:4], z[4:8] = remap_rotations(prev_chain, chains[0], stage != prev_stage, z[:4], z[4:8])
        u = np.array([draws[k, 0] * scale[0], draws[k, 1] * scale[1], g_mid[k]])
        t_a, t_b = grid[j[0]], grid[j[2]]

        def rhs(tt, y):
            l0, l1, l2 = _lagrange3(tt, t_a, t_b)
            a = l0 * mats[0]["A"] + l1 * mats[1]["A"] + l2 * mats[2]["A"]
            b = l0 * mats[0]["B"] + l1 * mats[1]["B"] + l2 * mats[2]["B"]
            return a @ y + b @ u

        sol = _solve_hold(rhs, t_a, t_b, z, method, rtol, atol)
        rec[k] = mats[1]["Cr"] @ sol.sol(grid[j[1]]) + mats[1]["Dr"] @ u
        z = sol.y[:, -1]
        prev_chain, prev_stage = chains[2], stage
    return LateralRecord(t_s=grid[1::2], record=rec, gust=gust, diverged_at_s=None, n_blocks=n)
