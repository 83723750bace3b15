r"""The closed-loop, time-varying axial vibration model as one linear system per instant.

Between two samples of the white noise (1/400 s) everything the vibration model
contains is linear: the reduced 5-DoF chain (:mod:`~lvctrl.model._plant`), the two
``noisefilt`` high-pass filters, the 50 Hz resonant burn (an undamped
oscillator state, so the sine is exact), and the controller.  Its inputs, held
over the sample, are the two white-noise values, the thrust and the drag.  Its
coefficients — the component masses, the motor-noise scale ``100 T / 1.65e6``
and Eq. 19's aero scale — change slowly along the flight.

:class:`AxialModel` assembles, for the coefficients at one instant, the
continuous closed-loop matrices

.. math::

    \dot z = A z + B u, \qquad z = (q, \dot q, f_M, f_A, r, x_c), \quad
    u = (w_M, w_A, T, D),

and, when the actuator saturates, the same with the actuator force as a fifth
(held) input.  The algebraic loop between an accelerometer's feed-through of
the actuator force and a controller's direct term is solved exactly:
:math:`u_a = (1 - D_c D_{ya})^{-1}(C_c x_c + D_c (C_y z + D_{yu} u))`.

:class:`AxialModel` is a :class:`lvctrl.sim._engine.loop.VibrationModel`:
:func:`lvctrl.sim._engine.engine.simulate` discretises its matrices exactly (zero-order
hold) and :func:`lvctrl.sim._verification.reference.reference_simulation` integrates them with
``solve_ivp`` as a reference.

>>> from lvctrl.design._controllers import shipped_design
>>> from lvctrl.model._vehicle import resolve_vehicle
>>> model = AxialModel(shipped_design("passive_30hz"), resolve_vehicle(None))
>>> model.n, RECORD[:2]          # its states (plant, filters, burn), the first records
(18, ('a_lower_m_s2', 'a_upper_m_s2'))
"""

from __future__ import annotations

import functools

import numpy as np

from ..._kept import KeptByIdentity
from ...design._controllers import controller_realization
from ...design._files import Design
from ...model._axial import EXTERNAL_SIGN, FIVE_COMPONENTS, INPUTS, AxialChain, chain_for_masses
from ...model._massprops import COMPONENTS, component_masses
from ...model._plant import output_matrices, plant_matrices
from ...model._structure import AxialLayout, reduction
from ...model._vehicle import Vehicle
from .._engine.loop import (
    OPEN_LOOP,
    Coefficients,
    LoopMatrices,
    VibrationModel,
    assemble_loop,
    loop_force,
)

__all__ = ["AxialModel", "stage_change_map", "RECORD", "record_names", "SHARED_PLANTS", "clear_module_caches"]

#: the plant at every block edge of the latest sets of coefficients (``AxialModel._shared``)
SHARED_PLANTS = KeptByIdentity(4)

#: what :func:`lvctrl._caches.clear_caches` calls in this module
clear_module_caches = SHARED_PLANTS.clear


def record_names(points) -> tuple:
    """What an axial run records at every sample, in this order: each point's acceleration
    relative to the CM (as rmsg uses) and absolute (the specific force, as sensed), the
    isolator stroke and its rate, the actuator force."""
    return (tuple(f"a_{c}_m_s2" for c in points) + tuple(f"a_{c}_abs_m_s2" for c in points)
            + ("stroke_m", "stroke_rate_m_s", "actuator_n"))


#: What a run of the thesis's five-component chain records.
RECORD = record_names(COMPONENTS)


def _chain(veh: Vehicle, masses: np.ndarray, design: Design, stage_index: int = 0) -> AxialChain:
    return chain_for_masses(masses, isolator_hz=design.isolator.freq_hz,
                            damping_ratio=design.isolator.damping_ratio, vehicle=veh,
                            stage_index=stage_index)


class AxialModel(VibrationModel):
    """The axial closed loop of a design for any :class:`~lvctrl.sim._engine.loop.Coefficients`.

    Held inputs ``u = (w_M, w_A, T, D)`` (the noise, thrust and drag); records
    :data:`RECORD`; diverges when a reduced position passes 10 m.

    Parameters
    ----------
    design : Design
    vehicle : Vehicle
    controller : control.StateSpace or None
        Default: the design's controller, built once at the design instant on ``vehicle``.
    """

    record_names = RECORD
    plant_inputs = INPUTS
    extra_inputs_to = ("thrust_n", "drag_n")
    divergence_bound = 10.0
    divergence_what = "a component's relative position (m)"

    def __init__(self, design: Design, vehicle: Vehicle, controller=None):
        self.layout: AxialLayout = vehicle.axial_layout
        self.n_plant = self.layout.n_states
        self.record_names = record_names(self.layout.points)
        super().__init__(design, vehicle,
                         controller_realization(design, vehicle=vehicle) if controller is None
                         else None if controller is OPEN_LOOP else controller, self.layout.output_names)
        self.limit = design.actuator.limit_n
        o = self.layout.output_names.index
        lo, hi = (self.layout.nodes[i] for i in self.layout.isolator_nodes)
        rel = [o(f"a_{c}_m_s2") for c in self.layout.points]
        self._rel = rel
        self._sel = rel + rel + [o("stroke_m"), o(f"v_{hi}_m_s")]
        self._v_lower = o(f"v_{lo}_m_s")
        #: each point's share of the CM's acceleration (1 for a physical point)
        self._abs = self.layout.recovery @ self.layout.rigid

    # -- the plant at some masses -------------------------------------------------
    def plant(self, masses: np.ndarray, stage_index: int = 0):
        """(A, B, C, D, chain) of the reduced plant, outputs ``layout.output_names`` (the thesis's
        ``lvctrl.plant.OUTPUTS``).

        Parameters
        ----------
        masses : numpy.ndarray
            The components' masses, kg.
        stage_index : int
            The operating stage.

        Returns
        -------
        tuple
            ``(A, B, C, D, chain)``: the reduced plant's matrices (SI) and its AxialChain.
        """
        chain = _chain(self.vehicle, masses, self.design, stage_index)
        return (*plant_matrices(chain, self.vehicle.earth.g0_m_s2), chain)

    def _fast_plant(self, masses: np.ndarray, stage_index: int = 0):
        """:meth:`plant` without building an AxialChain (:meth:`_plants` at one set of
        masses).  Same matrices to rounding (``tests/test_verify.py``)."""
        a, b, cp, dp, m_g = self._plants(np.asarray(masses, dtype=float)[None], [stage_index],
                                         self.vehicle.earth.g0_m_s2)
        return a[0], b[0], cp[0], dp[0], float(m_g[0])

    @functools.cached_property
    def _kcf(self) -> tuple:
        """K, C and the forcing F: they do not change in flight (the isolator and
        sub-component springs are set on the constant payload masses), only M and T do."""
        lay, iso = self.layout, self.design.isolator
        k, c = lay.spring_values(iso.freq_hz, iso.damping_ratio)
        return lay.spring_matrix(k), lay.spring_matrix(c), lay.placement()

    def matrices(self, coef: Coefficients, *, scaled: bool = True,
                 saturation: bool = False) -> LoopMatrices:
        """Closed-loop (A, B) and the record matrices (Cr, Dr) for ``coef``.

        Two exact forms of the same equations.  Direct (``scaled=False``): the
        filter states are the filters' own and the force scales multiply their
        outputs, so the scales sit inside A.  Scaled (``scaled=True``): the
        states are ``f = s x`` (s the channel's force scale), so that
        ``f' = (A_f + (ds/dt)/s) f + B_f (s w)`` and the force is
        ``C_f f + D_f (s w)``: the scale then enters only through the held input
        ``s w`` and its slowly varying log-rate.  With a zero scale (a coast) the
        channel keeps the unscaled filter and contributes no force.

        Returns
        -------
        LoopMatrices
            ``a``, ``b`` (inputs w_M, w_A, T, D), ``cr``, ``dr`` (the :data:`RECORD` rows),
            ``lz``, ``lu`` (the unsaturated actuator force ``lz z + lu u``) and, with
            ``saturation``, ``a_sat``, ``b_sat``, ``cr_sat``, ``dr_sat`` (a fifth input: the
            actuator force, for saturated holds).

        Parameters
        ----------
        coef : Coefficients
            The frozen coefficients at a block edge (masses, kg, stage, the force scales).
        scaled : bool
            The scaled form (the filters' states times their force scale) or the direct one.
        saturation : bool
            Also the saturated hold's matrices (the force an input).
        """
        ap, bp, cp, dp, m_g = self._fast_plant(coef.masses_kg, coef.stage_index)
        n, ix = self.n, self.idx
        gz, gu, e_a, rates = self.input_maps([coef], scaled)
        gz, gu, rates = gz[0], gu[0], rates[0]
        # plant outputs y = Cp xp + Dp p
        cz = np.zeros((cp.shape[0], n))
        cz[:, ix["plant"]] = cp
        d_act = self._record_actuator(dp)

        def record(pz, pu, lz, lu, with_loop):
            if with_loop:
                return self._record(cp, dp, pz, pu, m_g, lz, lu)
            cr, dr = self._record(cp, dp, pz, pu, m_g, np.zeros(n), np.zeros(4))
            return cr, np.hstack([dr, d_act[:, None]])

        return self.loop_matrices(ap, bp, gz, gu, e_a, cz + dp @ gz, dp @ gu, dp @ e_a,
                                  rates, record, saturation=saturation, t_s=coef.t_s, plant=(ap, bp, cp, dp))

    def loop_stack(self, coefs: list, *, scaled: bool = True, saturation: bool = False,
                   at: list | None = None, closed: bool = True) -> LoopMatrices:
        """:meth:`matrices` at many coefficients at once, stacked (leading axis: the instants).

        The same loop algebra (:func:`lvctrl.sim._engine.loop.loop_force`,
        :func:`lvctrl.sim._engine.loop.assemble_loop`) on stacks of matrices: one numpy call per
        step for all the block edges of a flight instead of one per edge; equal to
        :meth:`matrices` to rounding (``tests/test_verify.py``), and one edge's loop (``at``) to
        the last bit of all the edges'.  What does not depend on the controller (the plant, its
        inputs and outputs at every edge: ``_shared``) is kept for the next design flown on
        the same ``coefs`` with the same isolator (a tune's candidates).

        Parameters
        ----------
        coefs : list of Coefficients
            The coefficients at every block edge.
        scaled : bool
            The scaled form (the filters' states times their force scale) or the direct one.
        saturation : bool
            Also the saturated hold's matrices (the force an input).
        at : list of int, optional
            Only the loops at these of ``coefs`` (a limiter's few edges).
        closed : bool
            False (with ``saturation``): the opened loop alone, the closed loop's ``a``, ``b``,
            ``cr``, ``dr``, ``lz``, ``lu`` None (what a limiter's edges read; the opened loop
            does not depend on them, so its bits are the same).

        Returns
        -------
        LoopMatrices
            Each field stacked over ``coefs`` (or ``at``), each instant's :meth:`matrices`.
        """
        ix = self.idx
        ap, bp, cp, dp, m_g, gz, gu, rates, y_z, y_u, y_a, e_a = self._shared(coefs, scaled)
        if at is not None:
            ap, bp, cp, dp, m_g, gz, gu, rates, y_z, y_u, y_a = (x[at] for x in (ap, bp, cp, dp, m_g, gz, gu, rates,
                                                                                  y_z, y_u, y_a))
            coefs = [coefs[i] for i in at]
        ctrl = self.controller_at([c.t_s for c in coefs], (ap, bp, cp, dp))
        if closed or not saturation:
            lz, lu = loop_force(ctrl, self.sensor_rows, y_z, y_u, y_a, ix["ctrl"], self.design.name)
            a, b, pz, pu = assemble_loop(ix, ap, bp, gz, gu, e_a, lz, lu, self.filt, rates,
                                         self.omega_burn, ctrl, self.sensor_rows, y_z, y_u, y_a, True)
            cr, dr = self._records(cp, dp, pz, pu, m_g, lz, lu)
            b = b[..., :4]
        else:  # the opened loop reads neither the force rows nor the closed loop
            a = b = cr = dr = lz = lu = None
        if not saturation:
            return LoopMatrices(a, b, cr, dr, lz, lu)
        a_s, b_s, pz_s, pu_s = assemble_loop(ix, ap, bp, gz, gu, e_a, None, None, self.filt, rates,
                                             self.omega_burn, ctrl, self.sensor_rows, y_z, y_u, y_a, False)
        e = len(coefs)
        cr_s, dr_s = self._records(cp, dp, pz_s, pu_s, m_g, np.zeros((e, self.n)), np.zeros((e, y_u.shape[-1])))
        d_act = np.stack([self._record_actuator(d) for d in dp])
        dr_s = np.concatenate([dr_s, d_act[:, :, None]], axis=2)
        return LoopMatrices(a, b, cr, dr, lz, lu, y_z, y_u, y_a, a_s, b_s, cr_s, dr_s)

    def opened_inputs(self, coefs: list):
        """``(the kept plant at coefs, key)``: the opened loop (:meth:`loop_stack` with
        ``closed=False``) reads the plant, its inputs and outputs at the edges (``_shared``, kept
        for the session: its identity names them, with the vehicle and isolator), the filters
        and the layout (the vehicle's), and of the controller only its state matrices ``A``,
        ``B`` and sensor rows (the held force replaces its output rows, a PID's gains); None for
        a gain schedule (its matrices vary over the flight).

        Parameters
        ----------
        coefs : list of Coefficients
            The coefficients at every block edge (the list :meth:`loop_stack` is given).

        Returns
        -------
        tuple or None
            ``(anchor, key)``: the kept plant (compared by identity) and a hashable key.
        """
        ctrl = self.controller
        if ctrl is not None and hasattr(ctrl, "at"):
            return None
        own = () if ctrl is None else tuple(
            (x.tobytes(), x.shape) for x in (np.asarray(ctrl.A, dtype=float), np.asarray(ctrl.B, dtype=float))
        ) + (tuple(self.sensor_rows),)
        return self._shared(coefs, True), (self.n, own)

    def _shared(self, coefs: list, scaled: bool) -> tuple:
        """``(Ap, Bp, Cp, Dp, total mass, Gz, Gu, rates, Yz, Yu, Ya)`` at every one of ``coefs``
        and the actuator's column ``e_a`` of the plant input: the plant, its input maps and its
        outputs on the loop's states, which do not depend on the controller (only on its number
        of states), kept (:data:`SHARED_PLANTS`) for the next design flown on the same list
        ``coefs`` with the same isolator and vehicle (kept alive with them: its ``id`` is not
        reused)."""
        key = (scaled, self.design.isolator, self.n, id(self.vehicle))
        hit = SHARED_PLANTS.get(coefs, key)
        if hit is not None:
            return hit[1]
        masses = np.array([c.masses_kg for c in coefs], dtype=float)
        ap, bp, cp, dp, m_g = self._plants(masses, [c.stage_index for c in coefs], self.vehicle.earth.g0_m_s2)
        gz, gu, e_a, rates = self.input_maps(coefs, scaled)
        y_z = dp @ gz
        y_z[:, :, self.idx["plant"]] += cp
        out = (ap, bp, cp, dp, m_g, gz, gu, rates, y_z, dp @ gu, dp @ e_a, e_a)
        for x in out:
            x.setflags(write=False)  # shared: not to be changed
        SHARED_PLANTS.put(coefs, key, (self.vehicle, out))
        return out

    def _plants(self, masses: np.ndarray, stages, g0: float):
        """(A, B, C, D, total mass) of the reduced plant at each row of ``masses`` (E, 5), the
        component masses, while the stages ``stages`` (E,) operate."""
        k, c, f = self._kcf
        lay = self.layout
        e, h = masses.shape[0], lay.n_nodes - 1
        mass = lay.mass_matrices(masses, stages)
        t = reduction(lay.weights(mass), lay.eliminate)
        tt = np.swapaxes(t, 1, 2)
        mr_inv = np.linalg.inv(tt @ (mass @ t))
        ap = np.zeros((e, 2 * h, 2 * h))
        ap[:, :h, h:] = np.eye(h)
        ap[:, h:, :h] = -mr_inv @ (tt @ k @ t)
        ap[:, h:, h:] = -mr_inv @ (tt @ c @ t)
        bp = np.zeros((e, 2 * h, 5))
        bp[:, h:] = mr_inv @ (tt @ f)
        m_g = lay.total_mass(mass)
        cp, dp = output_matrices(t, ap, bp, m_g, g0, lay)
        return ap, bp, cp, dp, m_g

    def _records(self, cp, dp, pz, pu, m_g, lz, lu):
        """:meth:`_record` on stacks (leading axis: the edges)."""
        ix, sel, vi = self.idx, self._sel, self._v_lower
        e, n_p = cp.shape[0], len(self._rel)
        st = 2 * n_p + 1  # the stroke rate's row
        cr = np.zeros((e, len(self.record_names), self.n))
        cr[:, :st + 1, ix["plant"]] = cp[:, sel]
        cr[:, st, ix["plant"]] -= cp[:, vi]
        cr[:, :st + 1] += dp[:, sel] @ pz
        cr[:, st] -= np.einsum("ep,epn->en", dp[:, vi], pz)
        dr = np.zeros((e, len(self.record_names), pu.shape[2]))
        dr[:, :st + 1] = dp[:, sel] @ pu
        dr[:, st] -= np.einsum("ep,epm->em", dp[:, vi], pu)
        ab = self._abs[None, :, None]
        cr[:, n_p:2 * n_p] += ab * (np.einsum("p,epn->en", EXTERNAL_SIGN, pz) / m_g[:, None])[:, None, :]
        dr[:, n_p:2 * n_p] += ab * (np.einsum("p,epm->em", EXTERNAL_SIGN, pu) / m_g[:, None])[:, None, :]
        cr[:, st + 1], dr[:, st + 1] = lz, lu
        return cr, dr

    def _record(self, cp, dp, pz, pu, m_g, lz, lu):
        """:data:`RECORD` rows as (Cr, Dr) on the augmented state and held inputs
        (:meth:`_records` of one edge)."""
        cr, dr = self._records(cp[None], dp[None], pz[None], pu[None], np.array([m_g]), lz[None],
                               lu[None])
        return cr[0], dr[0]

    def _record_actuator(self, dp):
        """Record rows' dependence on a held actuator force (saturated samples)."""
        d_a = dp[:, INPUTS.index("actuator_n")]
        rel = d_a[self._rel]
        return np.concatenate([rel, rel, [d_a[self.layout.output_names.index("stroke_m")], 0.0, 1.0]])

    # -- what the engine asks besides the matrices ----------------------------------
    def extra_inputs(self, t_s, thrust_n, drag_n) -> np.ndarray:
        """Thrust and drag, N, held over each hold.

        Parameters
        ----------
        t_s : numpy.ndarray
            The holds' instants, s.
        thrust_n : numpy.ndarray
            The thrust at them, N.
        drag_n : numpy.ndarray
            The drag at them, N.

        Returns
        -------
        numpy.ndarray
            (holds, 2): thrust and drag, N.
        """
        del t_s  # the engine's interface gives it; the axial loop's held inputs are thrust and drag
        return np.column_stack([thrust_n, drag_n])

    def remap(self, z: np.ndarray, before: Coefficients, after: Coefficients) -> None:
        """:func:`stage_change_map` on the layout's weights just before and after the edge.

        Parameters
        ----------
        z : numpy.ndarray
            The loop's state, changed in place.
        before : Coefficients
            The coefficients just before the edge.
        after : Coefficients
            Those just after.
        """
        lay, h = self.layout, self.n_plant // 2
        w_old, w_new = (lay.weights(lay.mass_matrices(np.asarray(c.masses_kg)[None], [c.stage_index])[0])
                        for c in (before, after))
        z[:h], z[h:2 * h] = stage_change_map(w_old, w_new, before.stage_index, after.stage_index,
                                             z[:h], z[h:2 * h], lay)

    def initial_state(self, flight, t0: float) -> np.ndarray:
        """At rest at lift-off (the thesis's integrators start there: the ignition
        transient); part-way through the flight, the quasi-static deflection under the
        thrust and drag at ``t0`` (no artificial "thrust switched on" transient).

        Parameters
        ----------
        flight : Flight
            The ascent.
        t0 : float
            The start, s.

        Returns
        -------
        numpy.ndarray
            The loop's state at ``t0`` (m, m/s; filters at rest).
        """
        if t0 <= 0.0:
            return np.zeros(self.n)
        m = component_masses(t0, flight.vehicle)
        return self.static_state(m.as_array(), float(flight.thrust_n(t0)),
                                 float(flight.drag_n(t0)), int(m.stage_index))

    def static_state(self, masses_kg: np.ndarray, thrust_n: float, drag_n: float,
                     stage_index: int = 0) -> np.ndarray:
        """Quasi-static deflection ``q = Kr^-1 T' F~ (T, 0, D, 0, 0)``; rates, filters and
        controller at rest.

        Parameters
        ----------
        masses_kg : numpy.ndarray
            The components' masses, kg.
        thrust_n : float
            The thrust, N.
        drag_n : float
            The drag, N.
        stage_index : int
            The operating stage.

        Returns
        -------
        numpy.ndarray
            The loop's state: the deflections, m; everything else 0.
        """
        _, _, _, _, chain = self.plant(masses_kg, stage_index)
        _, _, kr, br = chain.reduced()
        p = np.array([thrust_n, 0.0, drag_n, 0.0, 0.0])
        z = np.zeros(self.n)
        z[:self.n_plant // 2] = np.linalg.solve(kr, br @ p)
        return z


def stage_change_map(old: np.ndarray, new: np.ndarray, old_stage: int, new_stage: int,
                     q: np.ndarray, v: np.ndarray,
                     layout: AxialLayout = FIVE_COMPONENTS) -> tuple[np.ndarray, np.ndarray]:
    """Map reduced positions/velocities across a mass step (separation, jettison).

    ``old``, ``new``: the CM constraint's weights ``M r`` before and after (the masses; for
    the lateral chain the momentum weights ``M 1``) on ``layout``'s coordinates (default the
    thesis's five components).  Full positions are rebuilt from the reduced ones with the
    old weights; at a separation the new operating stage was the lowest part of Inert, so
    its masses start where that was (:meth:`~lvctrl.model._structure.AxialLayout.node_stage_map`);
    then everything is re-expressed relative to the new centre of mass,
    ``x - r (w' . x) / (w' . r)`` (a Craig-Bampton modal coordinate, relative to the
    interface, is not moved).  Velocities likewise.
    """
    t_old = reduction(old, layout.eliminate)
    total = layout.weights_total(new)
    kept = list(layout.kept)
    out = []
    for vec in (q, v):
        x = layout.node_stage_map(old_stage, new_stage, t_old @ vec)
        x = x - layout.rigid * ((new @ x) / total)
        out.append(x[kept])
    return out[0], out[1]
