r"""A digital controller on either loop: the continuous plant sampled by a flight computer.

A discrete-time controller of period ``dt`` (the 1/400 s hold ``T``, or ``T / k``; a period of
several holds, ``m T``, flies as a :class:`PeriodLaw` on the engine's per-hold law path) reads
its sensors at each sample, :math:`y_i = Y_z z_i + Y_u u + Y_a f_i` (the plant's output
rows, the algebraic loop through the sensor's feed-through of the force solved exactly),
and holds its force until the next one:

.. math:: f_i = C_d x_i + D_d y_i, \qquad x_{i+1} = A_d x_i + B_d y_i,

while the continuous structure, filters and resonant burn (the open loop of the axial or
lateral model, the force a held input) move over the sub-step
exactly (zero-order hold).  One hold is ``k`` such sub-steps: a linear map of the state
``[z; x; f]`` (``f`` the force last held, which the records and the limiter read) and the
hold's inputs, composed here per block edge and handed to the engine as its transitions
(with a one-sample computation delay, ``delay``, the force of a sample is the command
computed at the one before, kept as one more state)
(:meth:`SampledModel.hold_transitions`), so the engine runs it as it runs a
continuous loop.  The record at mid-hold takes the force held just before ``T / 2``.
With a force limit the controller's period must be the hold (the limiter clamps the
hold's force); ``tests/test_any_controller.py`` checks the hold map against
python-control's own ``c2d`` and discrete ``feedback``.

>>> period_holds(1 / 200, 1 / 400), sub_steps(1 / 1600, 1 / 400)   # 200 Hz: 2 holds; 1.6 kHz: 4 a hold
(2, 4)
"""

from __future__ import annotations

import numpy as np

from ...errors import InputError
from .hold import mean_square_rows, mean_square_step, zoh
from .loop import Coefficients, HoldMaps, LoopMatrices, sensor_rows

__all__ = ["SampledModel", "sub_steps", "period_holds", "PeriodLaw"]

_ALLOWED_DT = "the {ts:g} s hold, an integer fraction of it or an integer multiple of it"


#: The most controller periods a hold may hold: the hold map is composed of one product per
#: period at every block edge (about 300 over 90 s), so a 1 ns period would be 2.5 million.
MAX_SUB_STEPS = 256


def sub_steps(dt: float, ts: float) -> int:
    """How many controller periods ``dt`` make one hold ``ts`` (1 for a period of several
    holds: :func:`period_holds`), or a ``ValueError``."""
    if period_holds(dt, ts) > 1:
        return 1
    k = int(round(ts / dt)) if dt > 0 else 0
    if k > MAX_SUB_STEPS:
        raise InputError(f"dt: got {dt:g} s, {ts / dt:.3g} controller periods per {ts:g} s hold (a hold map of as "
                         f"many products at each of about 300 block edges); allowed: at least {ts / MAX_SUB_STEPS:.3g} "
                         f"s ({MAX_SUB_STEPS} periods a hold, {MAX_SUB_STEPS / ts:g} Hz)")
    if k < 1 or abs(k * dt - ts) > 1e-9 * ts:
        raise InputError(f"dt: got {dt:g} s; allowed: " + _ALLOWED_DT.format(ts=ts))
    return k


def period_holds(dt: float, ts: float) -> int:
    """How many holds ``ts`` make one controller period ``dt`` (1 for a period of a hold or
    less), or a ``ValueError`` for a period longer than a hold but not a multiple of it."""
    if not dt > ts * (1 + 1e-9):
        return 1
    m = int(round(dt / ts))
    if abs(m * ts - dt) > 1e-9 * dt:
        raise InputError(f"dt: got {dt:g} s; allowed: " + _ALLOWED_DT.format(ts=ts))
    return m


class PeriodLaw:
    """A linear digital controller whose period is ``m`` holds (``dt = m T``), as the
    engine's per-hold law (:func:`lvctrl.sim._engine.engine.simulate_law`): at every m-th hold it
    samples its sensors (the loop through an accelerometer's feed-through of the force
    solved in closed form), computes its force and updates its state; in between it holds
    both.  ``ctrl``: a :class:`~lvctrl.design._realization.Realization` in lvctrl's ``u = K y``."""

    def __init__(self, ctrl, outputs, hold_s: float):
        self.m = period_holds(ctrl.dt, hold_s)
        if getattr(ctrl, "delay", False):
            raise InputError("computation_delay: got True with a period of several holds; allowed: False "
                             "(the force is computed at its sample and held for the period)")
        self.sensor_index = sensor_rows(ctrl.input_labels, outputs)
        self.a, self.b = np.asarray(ctrl.A, dtype=float), np.asarray(ctrl.B, dtype=float)
        self.c, self.d = np.asarray(ctrl.C, dtype=float)[0], np.asarray(ctrl.D, dtype=float)[0]
        self.name = getattr(ctrl, "name", "controller")
        self.count, self.held = 0, 0.0
        #: the controller itself: its frozen loop is the one checked
        self.frozen = ctrl

    def initial_state(self) -> np.ndarray:
        self.count, self.held = 0, 0.0
        return np.zeros(self.a.shape[0])

    def force(self, t: float, x: np.ndarray, y0: np.ndarray, ya: np.ndarray, guess: float) -> float:
        if self.count % self.m == 0:
            den = 1.0 - self.d @ ya
            if abs(den) < 1e-12:
                raise InputError(f"controller {self.name!r}: the loop's direct path is singular (1 - Dd Dya = 0)")
            self.held = float((self.c @ x + self.d @ y0) / den)
        return self.held

    def update(self, t: float, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        sample = self.count % self.m == 0
        self.count += 1
        return self.a @ x + self.b @ y if sample else x


class SampledModel:
    """The loop of ``base`` (an axial or lateral model built open, ``controller=OPEN_LOOP``)
    closed by the discrete-time controller ``ctrl`` (a
    :class:`~lvctrl.design._realization.Realization` with ``dt > 0``, lvctrl's ``u = K y``).
    Everything but the state layout and the transitions is the open loop's."""

    #: the engine asks for hold maps, not continuous matrices
    #: (:attr:`~lvctrl.sim._engine.loop.VibrationModel.is_sampled`)
    is_sampled = True

    def __init__(self, base, ctrl):
        self.base = base
        design, vehicle = base.design, base.vehicle
        self.limit = design.actuator.limit_n
        ts = vehicle.environment.sample_time_s
        self.k = sub_steps(ctrl.dt, ts)
        #: holds per controller period (more than 1: only :meth:`period_map` is built here;
        #: the flight runs such a controller as a :class:`PeriodLaw`)
        self.period_holds = period_holds(ctrl.dt, ts)
        if self.limit is not None and self.k > 1:
            raise InputError(f"dt: got {ctrl.dt:g} s with a force limit; allowed: the {ts:g} s hold "
                             "(the limiter clamps the force of a whole hold), or no limit")
        self.sensor_index = sensor_rows(ctrl.input_labels, base.output_names)
        self.controller = self.dctrl = ctrl
        #: a one-sample computation delay: the force computed from a sample is applied at
        #: the next one (its command kept as a state ``c`` in between)
        self.delay = bool(getattr(ctrl, "delay", False))
        self.n0, nd = base.n, ctrl.nstates
        self.n = self.n0 + nd + (2 if self.delay else 1)
        self.idx = dict(base.idx, ctrl=slice(self.n0, self.n0 + nd))

    def __getattr__(self, name):  # record names, inputs, remap, extra inputs ...: the open loop's
        if name == "base":
            raise AttributeError(name)
        return getattr(self.base, name)

    def initial_state(self, flight, t0: float) -> np.ndarray:
        return np.concatenate([self.base.initial_state(flight, t0), np.zeros(self.n - self.n0)])

    def loop_states(self) -> np.ndarray:
        """The structure's states, the controller's and the held force (and command): the
        block of the hold map whose eigenvalues decide the loop's stability."""
        return np.r_[np.arange(self.n_plant), np.arange(self.n0, self.n)]

    def _pieces(self, coef: Coefficients):
        """The open loop at ``coef`` with the force held, the sensor rows and the force law
        ``f = F_xi xi + F_u u`` on ``xi = [z; x; f]``."""
        mats = self.base.matrices(coef, scaled=True, saturation=True)
        rows = self.sensor_index
        ys_z, ys_u, ys_a = mats.yz[rows][:, : self.n0], mats.yu[rows], mats.ya[rows]
        c = self.dctrl
        cd, dd = np.asarray(c.C, dtype=float)[0], np.asarray(c.D, dtype=float)[0]
        nd = c.nstates
        if self.delay:  # the force is the command kept from the last sample: no algebraic loop
            f_xi = np.zeros(self.n)
            f_xi[self.n0 + nd] = 1.0
            return mats, (ys_z, ys_u, ys_a), f_xi, np.zeros(ys_u.shape[1]), nd
        den = 1.0 - dd @ ys_a
        if abs(den) < 1e-12:
            raise InputError(f"design {self.design.name!r}: the loop's direct path is singular (1 - Dd Dya = 0)")
        f_xi = np.concatenate([dd @ ys_z, cd, [0.0]]) / den
        f_u = (dd @ ys_u) / den
        return mats, (ys_z, ys_u, ys_a), f_xi, f_u, nd

    def _sub_map(self, mats, sens, f_xi, f_u, nd, dt, *, held=None):
        """One controller period: ``xi' = M xi + N u`` (``held``: the force fixed at that
        value, a saturated hold: ``N`` then acts on ``[u, f]``) and the half-period's
        ``[z; x; f]`` maps (the same form)."""
        n0, m = self.n0, mats.b_sat.shape[1] - 1
        phi, gam, phi_h, gam_h = zoh(mats.a_sat, mats.b_sat, dt)
        ys_z, ys_u, ys_a = sens
        ad, bd = np.asarray(self.dctrl.A, dtype=float), np.asarray(self.dctrl.B, dtype=float)
        cd, dd = np.asarray(self.dctrl.C, dtype=float)[0], np.asarray(self.dctrl.D, dtype=float)[0]
        big = self.n
        cols = m + (1 if held is not None else 0)

        def step(p, g):
            mm, nn = np.zeros((big, big)), np.zeros((big, cols))
            if held is None:  # f = F_xi xi + F_u u
                fx, fu = f_xi, f_u
            else:  # f = the held input (the last of [u, f])
                fx, fu = np.zeros(big), np.zeros(m)
            mm[:n0, :n0] = p
            mm[:n0] += np.outer(g[:, m], fx)
            nn[:n0, :m] = g[:, :m] + np.outer(g[:, m], fu)
            # the controller's update from the sensor at the period's start
            y_xi = np.zeros((len(self.sensor_index), big))
            y_xi[:, :n0] = ys_z
            y_xi += np.outer(ys_a, fx)
            y_u = ys_u + np.outer(ys_a, fu)
            sl = slice(n0, n0 + nd)
            mm[sl, sl] += ad
            mm[sl] += bd @ y_xi
            nn[sl, :m] = bd @ y_u
            mm[big - 1] = fx
            nn[big - 1, :m] = fu
            if held is not None:
                nn[:n0, m] = g[:, m]
                nn[sl, m] = bd @ ys_a
                nn[big - 1, m] = 1.0
            if self.delay:  # the command for the next sample, from this sample's sensor
                ic = n0 + nd
                mm[ic] = dd @ y_xi
                mm[ic, sl] += cd
                nn[ic, :m] = dd @ y_u
                if held is not None:
                    nn[ic, m] = dd @ ys_a
            return mm, nn

        full = step(phi, gam)
        half = step(phi_h, gam_h)
        # over half a period the controller has not updated yet: keep x (and the command)
        kept = slice(n0, n0 + nd + (1 if self.delay else 0))
        half[0][kept] = 0.0
        half[0][kept, kept] = np.eye(kept.stop - kept.start)
        half[1][kept] = 0.0
        return full, half

    def _hold(self, coef: Coefficients, held=None):
        mats, sens, f_xi, f_u, nd = self._pieces(coef)
        ts = self.vehicle.environment.sample_time_s
        (mm, nn), (mh, nh) = self._sub_map(mats, sens, f_xi, f_u, nd, ts / self.k, held=held)
        phi, gam = np.eye(self.n), np.zeros_like(nn)
        steps = [(phi, gam)]
        for _ in range(self.k):
            phi, gam = mm @ phi, mm @ gam + nn
            steps.append((phi, gam))
        if self.k % 2 == 0:
            phi_h, gam_h = steps[self.k // 2]
        else:
            p_s, g_s = steps[(self.k - 1) // 2]
            phi_h, gam_h = mh @ p_s, mh @ g_s + nh
        return mats, phi, gam, phi_h, gam_h

    def _rows(self, mats, held: bool) -> tuple[np.ndarray, np.ndarray]:
        """Record rows on ``[z; x; f]`` at mid-hold (``f`` the force held then)."""
        m = mats.b_sat.shape[1] - 1
        cr = np.zeros((mats.cr_sat.shape[0], self.n))
        cr[:, : self.n0] = mats.cr_sat
        if held:
            return cr, mats.dr_sat
        cr[:, -1] = mats.dr_sat[:, m]
        return cr, mats.dr_sat[:, :m]

    def mean_square_factors(self, coef: Coefficients, rows: list, held: bool = False) -> np.ndarray | None:
        """The hold mean-square factors (:func:`lvctrl.sim._engine.hold.mean_square_rows`) of the record
        rows ``rows`` (of ``record_names``) on ``[xi; u]`` (``held``: ``[xi; u; limit]``, the
        force held at the limit), or None unless the period is the hold.

        Over the hold the structure moves with the force computed at its start,
        ``f = F_xi xi + F_u u`` (or the limit), held: the open loop's factors on
        ``[z; u; f]`` mapped back through that law."""
        if self.k != 1 or self.period_holds != 1:
            return None
        mats, _, f_xi, f_u, _ = self._pieces(coef)
        a, b = mats.a_sat, mats.b_sat
        n0, m = self.n0, b.shape[1] - 1
        h = np.hstack([mats.cr_sat, mats.dr_sat])[rows]
        c_open = mean_square_rows(mean_square_step(a[None], b[None], self.vehicle.environment.sample_time_s),
                                  h[None])[0]
        law = np.zeros((n0 + m + 1, self.n + m + (1 if held else 0)))
        law[:n0, :n0] = np.eye(n0)
        law[n0:n0 + m, self.n:self.n + m] = np.eye(m)
        if held:
            law[n0 + m, self.n + m] = 1.0
        else:
            law[n0 + m, :self.n], law[n0 + m, self.n:] = f_xi, f_u
        return law.T @ c_open

    def period_map(self, coef: Coefficients) -> np.ndarray:
        """The state map over one controller period at ``coef`` (the hold map for a period
        of a hold or less; for ``dt = m T`` one sub-step of ``dt``): its eigenvalues decide
        the frozen loop's stability."""
        if self.period_holds == 1:
            return self._hold(coef)[1]
        mats, sens, f_xi, f_u, nd = self._pieces(coef)
        return self._sub_map(mats, sens, f_xi, f_u, nd, self.dctrl.dt)[0][0]

    def hold_transitions(self, coefs: list, ts: float) -> tuple[list, tuple]:
        """Per coefficient set the engine's :class:`~lvctrl.sim._engine.loop.LoopMatrices` (record rows
        ``cr, dr`` on ``[z; x; f]``, the force ``lz, lu``; no continuous ``a``, ``b``) and the
        stacked hold transitions ``(Phi, Gamma, Phi_h, Gamma_h)``."""
        if self.period_holds > 1:
            raise InputError(f"dt: got {self.dctrl.dt:g} s, {self.period_holds} holds; the hold maps are of "
                             "one hold: a longer period flies as a PeriodLaw (lvctrl.sim._verification.verify does)")
        out, stacks = [], [[], [], [], []]
        for coef in coefs:
            mats, phi, gam, phi_h, gam_h = self._hold(coef)
            cr, dr = self._rows(mats, False)
            lz = np.zeros(self.n)
            lz[-1] = 1.0
            out.append(LoopMatrices(None, None, cr, dr, lz, np.zeros(dr.shape[1])))
            for s, v in zip(stacks, (phi, gam, phi_h, gam_h)):
                s.append(v)
        return out, tuple(np.array(s) for s in stacks)

    def saturated_transitions(self, coef: Coefficients) -> HoldMaps:
        """A hold at the force limit: the force held as the last input (the maps and record rows
        on ``[u, f]``)."""
        mats, phi, gam, phi_h, gam_h = self._hold(coef, held=True)
        cr, dr = self._rows(mats, True)
        return HoldMaps(phi, gam, phi_h, gam_h, cr, dr)

    def matrices(self, coef: Coefficients, *, scaled: bool = True, saturation: bool = False) -> LoopMatrices:
        raise NotImplementedError("a sampled loop has hold maps, not continuous matrices: "
                                  "SampledModel.hold_transitions")
