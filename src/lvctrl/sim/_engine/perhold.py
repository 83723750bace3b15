"""The runner's two per-hold paths: a block's records at several points of each hold, and a
block flown hold by hold with the loop closed by a control law.

:func:`block_nodes` gives the records at K + 1 points of every hold of a block (the dense
records of a shock window, ``EngineOptions(points_per_hold=K)``) from the states at the holds'
starts; :func:`law_block` steps a digital control law once per hold, the law reading the plant
outputs at the hold's start and holding its force over the hold
(:meth:`lvctrl.sim._engine.engine.Stepper.run_law`).

>>> import lvctrl
>>> from lvctrl.sim import EngineOptions
>>> from lvctrl.sim._engine.engine import simulate
>>> from lvctrl.sim._engine.samples import noise_draws, span_flight
>>> from lvctrl.sim._loops.axial import AxialModel
>>> veh = lvctrl.load_vehicle()
>>> model = AxialModel(lvctrl.design.shipped_design("passive_30hz"), veh)
>>> flight, fs = span_flight(veh, 8000, 8040)
>>> rec = simulate(model, flight, noise_draws(8000, 8040, 0, None), 20.0, samples=fs,
...                engine=EngineOptions(points_per_hold=4))
>>> rec.nodes.shape[:2]                    # 40 holds, each at 4 + 1 points
(40, 5)
"""

from __future__ import annotations

import numpy as np

from .edges import Edges, Transitions
from .hold import quadratic_rows

__all__ = ["block_nodes", "law_block"]


def law_block(law, sens: list, ends: tuple, z: np.ndarray, b: int, e: int, draws, noise_gain, extra, fs, limits,
              rec, sat, hms, state: dict, npos: int, bound: float):
    """One block of :meth:`lvctrl.sim._engine.engine.Stepper.run_law`, hold by hold: the law reads the plant outputs at
    the hold's start and holds its force over the hold (the saturated-hold transitions of the
    block's two ends, interpolated); fills ``rec``, ``sat``, ``hms`` and advances ``state``
    (the law's ``x`` and last force ``f``).  Returns ``(z, stop)``: the states at the block's
    end, and ``(holds done, diverged_at_s)`` where the run stops (None: it goes on)."""
    for tr in ends:
        tr.ensure_saturation()
    step = [np.hstack([tr.phi_s, tr.gam_s]) for tr in ends]
    half = [np.hstack([tr.phi_hs, tr.gam_hs]) for tr in ends]
    out = [(tr.cr_s, tr.dr_s) for tr in ends]
    n0 = z.size
    ys = [(tr.y_rows[0][sens][:, :n0], tr.y_rows[1][sens], tr.y_rows[2][sens]) for tr in ends]
    facs = [tr.ms_s for tr in ends] if hms is not None else None
    length = e - b
    x, f_prev = state["x"], state["f"]
    for j in range(length):
        k = b + j
        a1 = (j + 0.5) / length
        a0 = 1.0 - a1
        u = np.concatenate([draws[k] * noise_gain[k], extra[k]])
        y_z = a0 * ys[0][0] + a1 * ys[1][0]
        y0 = y_z @ z + (a0 * ys[0][1] + a1 * ys[1][1]) @ u
        ya = a0 * ys[0][2] + a1 * ys[1][2]
        t = float(fs.edges[k])
        f = float(law.force(t, x, y0, ya, f_prev))
        if limits is not None and abs(f) > limits[k]:
            f, sat[k] = float(np.copysign(limits[k], f)), True
        x5 = np.concatenate([z, u, [f]])
        zms = a0 * (half[0] @ x5) + a1 * (half[1] @ x5)
        u5 = x5[n0:]
        rec[k] = a0 * (out[0][0] @ zms + out[0][1] @ u5) + a1 * (out[1][0] @ zms + out[1][1] @ u5)
        if facs is not None:
            v = a0 * (x5 @ facs[0]) + a1 * (x5 @ facs[1])
            hms[k] = np.sum(v.reshape(hms.shape[1], -1) ** 2, axis=1)
        z_new = a0 * (step[0] @ x5) + a1 * (step[1] @ x5)
        x = law.update(t, x, y0 + ya * f)
        f_prev = f
        state["x"], state["f"] = x, f_prev
        if not (np.max(np.abs(z[:npos])) <= bound):
            # the hold before left the bound: the records stop before it
            return z, (max(k - 1, 0), float(fs.edges[k]))
        if not np.all(np.isfinite(z_new)):
            return z, (k, float(fs.edges[k + 1]))
        z = z_new
    return z, None


def block_nodes(edges: "Edges", left_key, end_key, left: Transitions, end: Transitions, starts: np.ndarray,
                noise: np.ndarray, extra: np.ndarray, sat: np.ndarray, limits, force: np.ndarray) -> np.ndarray:
    """A block's records at K + 1 points of each hold (N, holds, K + 1, rows) from the states
    at the holds' starts: the free loop's rows (:meth:`lvctrl.sim._engine.edges.Edges.node_rows`), and in a
    saturated hold the same with the limit held as the last input."""
    seeds, length = starts.shape[:2]
    lam = (np.arange(length) + 0.5) / length
    w0, w1 = (1 - lam)[None, :, None], lam[None, :, None]
    u = np.concatenate([noise, np.broadcast_to(extra, (seeds,) + extra.shape)], axis=2)
    x = np.concatenate([starts, u], axis=2)
    q_ll, q_x, q_ee = edges.node_rows(left_key, end_key)
    y = w0 * w0 * (x @ q_ll) + w0 * w1 * (x @ q_x) + w1 * w1 * (x @ q_ee)
    y = y.reshape(seeds, length, edges.points + 1, -1)
    held = np.nonzero(sat)
    qs = quadratic_rows(left.h_s, end.h_s, left.psi_s, end.psi_s) if held[0].size else None
    for s, j in zip(*held):
        x5 = np.append(x[s, j], np.copysign(limits[s, j], force[s, j]))
        a, b = 1 - lam[j], lam[j]
        y[s, j] = (a * a * (x5 @ qs[0]) + a * b * (x5 @ qs[1]) + b * b * (x5 @ qs[2])).reshape(
            edges.points + 1, -1)
    return y
