r"""The interface every vibration model implements, and the loop algebra they share.

A vibration model (the axial chain, :class:`lvctrl.sim._loops.axial.AxialModel`, or the
lateral rocking chain, :class:`lvctrl.sim._loops.lateral.LateralModel`) is, between two
noise samples, one linear system

.. math::

    \dot z = A z + B u, \qquad z = (q, \dot q, f_M, f_A, r, x_c),

the plant states (the reduced coordinates and their rates: 8 for the thesis's five
components, 2 (N - 1) for an N-DoF structure), the two ``noisefilt``
shaping filters, the 50 Hz resonant-burn oscillator and the controller, with held
inputs ``u = (w_M, w_A, extra...)`` (the extra held inputs are the model's own:
thrust and drag axially, the gust laterally).  Its coefficients
(:class:`Coefficients`) vary slowly along the flight.

:class:`VibrationModel` is what :mod:`lvctrl.sim._engine.engine` (the exact
zero-order-hold stepper) and :mod:`lvctrl.sim._verification.reference` (the ``solve_ivp``
reference) need of a model: the closed-loop matrices for given coefficients
(:meth:`VibrationModel.matrices`), the map across a mass step
(:meth:`VibrationModel.remap`), the extra held inputs, the start state and the
names of what it records.

>>> OPEN_LOOP
'open loop'
>>> sensor_rows(["a_payload_m_s2"], ("x_lower_m", "a_payload_m_s2"))  # where a sensor reads
[1]
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace

import numpy as np

from ...errors import InputError
from ...flight._environment import filter_state_space

__all__ = ["Coefficients", "LoopMatrices", "HoldMaps", "VibrationModel", "loop_force", "assemble_loop", "OPEN_LOOP",
           "sensor_rows"]

#: Pass as a model's ``controller`` for the loop without a controller (``None`` means the
#: design's own): the open loop a digital controller closes (:mod:`lvctrl.sim._engine.sampled`).
OPEN_LOOP = "open loop"


@dataclass(frozen=True)
class Coefficients:
    """The slowly varying coefficients of a vibration model at one instant.

    ``t_s`` is the instant (just inside a hold when taken at a hold edge), the
    masses and stage those of :func:`~lvctrl.model._massprops.component_masses` there.
    """

    t_s: float
    masses_kg: np.ndarray
    stage_index: int
    motor_scale: float   # g_M T / T_ref
    aero_scale: float    # Eq. 19 S
    resonant_on: bool
    motor_log_rate: float = 0.0   # d ln(motor scale)/dt, 1/s (scaled-state form)
    aero_log_rate: float = 0.0    # d ln S / dt, 1/s
    motor_raw: bool = False       # scale 0 over the block (a coast): filter kept unscaled
    aero_raw: bool = False

    def channel_gains(self, scaled: bool) -> tuple[float, float]:
        """What multiplies each filter's output: 1 (or 0 in a coast) in the scaled form
        (the scale is in the held input), the scale itself in the direct form."""
        if scaled:
            return 0.0 if self.motor_raw else 1.0, 0.0 if self.aero_raw else 1.0
        return self.motor_scale, self.aero_scale

    def log_rates(self, scaled: bool) -> tuple[float, float]:
        """The scaled filters' log-rates (zero in the direct form and in a coast)."""
        if not scaled:
            return 0.0, 0.0
        return (0.0 if self.motor_raw else self.motor_log_rate,
                0.0 if self.aero_raw else self.aero_log_rate)


@dataclass(frozen=True, eq=False)
class LoopMatrices:
    """The closed loop of one axis at one instant, as a model gives it to the engine (or a stack
    of them, the leading axis the instants: :meth:`at` takes one).

    ``z' = a z + b u`` with the held inputs ``u = (w_M, w_A, extras...)``; the records
    ``cr z + dr u`` (rows: the model's :attr:`~VibrationModel.record_names`); the actuator force
    ``lz z + lu u``; the plant outputs ``y = yz z + yu u + ya f`` (what a digital controller or
    a law samples).  With the loop opened at the force (a saturated hold, the force held as one
    more input, the last column of ``b_sat`` and ``dr_sat``): ``a_sat``, ``b_sat``, ``cr_sat``,
    ``dr_sat``, or None where not asked for.  A digital controller's loop
    (:class:`lvctrl.sim._engine.sampled.SampledModel`) has hold maps instead of ``a``, ``b`` (None).
    """

    a: np.ndarray | None
    b: np.ndarray | None
    cr: np.ndarray
    dr: np.ndarray
    lz: np.ndarray
    lu: np.ndarray
    yz: np.ndarray | None = None
    yu: np.ndarray | None = None
    ya: np.ndarray | None = None
    a_sat: np.ndarray | None = None
    b_sat: np.ndarray | None = None
    cr_sat: np.ndarray | None = None
    dr_sat: np.ndarray | None = None

    def at(self, i: int) -> "LoopMatrices":
        """Instant ``i`` of a stack."""
        return LoopMatrices(**{f.name: None if (v := getattr(self, f.name)) is None else v[i] for f in fields(self)})

    def opened(self) -> "LoopMatrices":
        """The opened loop alone (``*_sat`` and the output rows): the closed loop's fields None."""
        return LoopMatrices(None, None, None, None, None, None, self.yz, self.yu, self.ya, self.a_sat, self.b_sat,
                            self.cr_sat, self.dr_sat)

    def keep_rows(self, rows: list) -> "LoopMatrices":
        """The same loop (or stack) recording only the record rows ``rows``."""
        def kept(x):
            return None if x is None else x[..., rows, :]

        return LoopMatrices(self.a, self.b, kept(self.cr), kept(self.dr), self.lz, self.lu, self.yz, self.yu,
                            self.ya, self.a_sat, self.b_sat, kept(self.cr_sat), kept(self.dr_sat))

    @staticmethod
    def stacked(mats: list) -> "LoopMatrices":
        """One stack of the instants ``mats`` (each field stacked, or None where the first's is)."""
        return LoopMatrices(**{f.name: None if getattr(mats[0], f.name) is None else
                               np.stack([getattr(m, f.name) for m in mats]) for f in fields(LoopMatrices)})


@dataclass(frozen=True, eq=False)
class HoldMaps:
    """The exact maps over one hold with the actuator force held (a saturated hold): the state
    after the hold ``phi [z] + gam [u; f]``, at mid-hold ``phi_h``, ``gam_h``, the mid-hold
    records ``cr zmid + dr [u; f]``, and ``ms`` the hold mean-square factors of the integrated
    records (:func:`lvctrl.sim._engine.hold.mean_square_rows`; None: none)."""

    phi: np.ndarray
    gam: np.ndarray
    phi_h: np.ndarray
    gam_h: np.ndarray
    cr: np.ndarray
    dr: np.ndarray
    ms: np.ndarray | None = None

    def keep_rows(self, rows: list) -> "HoldMaps":
        """The same maps recording only the record rows ``rows``."""
        return replace(self, cr=self.cr[rows], dr=self.dr[rows])


def sensor_rows(inputs, outputs) -> list[int]:
    """The rows of ``outputs`` (the plant's output names) a controller's ``inputs`` read, or
    a ``ValueError`` naming the first input no plant output is."""
    outputs = list(outputs)
    for name in inputs:
        if name not in outputs:
            raise InputError(f"controller: got an input {name!r}, which no plant output is; "
                             f"allowed: {', '.join(outputs)}")
    return [outputs.index(name) for name in inputs]


class VibrationModel:
    """The closed loop of one axis of a design: the state layout and what the engine asks.

    Subclasses set :attr:`record_names` (what :meth:`matrices`' ``Cr``, ``Dr`` rows
    record, with ``actuator_n`` among them), :attr:`plant_inputs` and
    :attr:`extra_inputs_to` (see :meth:`input_maps`), :attr:`n_plant`, :attr:`divergence_bound`
    (a bound on the first ``n_plant / 2`` states: the reduced positions, m or rad) and implement
    :meth:`matrices`, :meth:`remap` and :meth:`extra_inputs`.

    Parameters
    ----------
    design : Design
    vehicle : Vehicle
    controller : control.StateSpace or None
        The controller of this axis (inputs named after ``outputs``), or None.
    outputs : sequence of str
        The plant's output names, in which the controller's inputs are looked up.
    """

    record_names: tuple = ()
    #: the plant's input names, and those the held inputs after the noise feed
    plant_inputs: tuple = ()
    extra_inputs_to: tuple = ()
    #: the extra inputs are held per sample in the reference too (the gust), not
    #: continuous functions of time (thrust and drag)
    extra_held: bool = False
    divergence_bound: float = np.inf
    divergence_what: str = "a state"
    #: the plant's states (reduced coordinates, then their rates)
    n_plant: int = 8
    #: passed to the record: the lateral gust, and when the fairing goes (the envelope)
    gust = None
    fairing_s: float | None = None
    #: a digital controller's loop (:class:`lvctrl.sim._engine.sampled.SampledModel`): the engine asks
    #: it for hold maps (``hold_transitions``, ``period_map``) instead of continuous matrices
    is_sampled: bool = False

    def __init__(self, design, vehicle, controller, outputs):
        self.design = design
        self.vehicle = vehicle
        self.controller = controller
        a_f, b_f, c_f, d_f = filter_state_space(vehicle.environment)
        self.filt = (a_f, b_f[:, 0], c_f[0], float(d_f[0, 0]))
        self.omega_burn = 2 * np.pi * vehicle.environment.resonant_burn_hz
        self.nf = nf = a_f.shape[0]
        self.nc = 0 if controller is None else controller.nstates
        p = self.n_plant
        self.n = p + 2 * nf + 2 + self.nc
        self.sensor_rows = None
        self.output_names = tuple(outputs)
        if controller is not None:
            self.sensor_rows = sensor_rows(controller.input_labels, outputs)
        self.idx = {"plant": slice(0, p), "fm": slice(p, p + nf), "fa": slice(p + nf, p + 2 * nf),
                    "res": slice(p + 2 * nf, p + 2 + 2 * nf), "ctrl": slice(p + 2 + 2 * nf, self.n)}

    def controller_at(self, t_s, plant=None):
        """The controller at flight time(s) ``t_s``: the model's own, or a gain schedule's
        value there (:class:`lvctrl.design._schedule.ControllerSchedule`: matrices stacked
        over an array of times; ``plant``, the plant's ``(A, B, C, D)`` there, for an LQG's
        observer)."""
        ctrl = self.controller
        return ctrl.at(t_s, plant) if ctrl is not None and hasattr(ctrl, "at") else ctrl

    def controller_changes(self) -> tuple[tuple, tuple]:
        """(kinks, switches), s: where a gain schedule's controller bends (a coefficient
        block starts there) and where it jumps (an event); none for a fixed controller."""
        ctrl = self.controller
        return ctrl.changes_s() if ctrl is not None and hasattr(ctrl, "changes_s") else ((), ())

    def loop_states(self) -> np.ndarray:
        """The loop's own states (the structure's and the controller's): the shaping filters
        and the resonant burn drive the loop but are not driven by it, so the closed loop's
        poles are the eigenvalues of this block of its matrix."""
        return np.r_[np.arange(self.n_plant), np.arange(self.idx["ctrl"].start, self.n)]

    # -- what the engine asks of a model -------------------------------------------
    def matrices(self, coef: Coefficients, *, scaled: bool = True,
                 saturation: bool = False) -> LoopMatrices:
        """The closed loop's :class:`LoopMatrices` at ``coef`` (with ``saturation`` also the
        loop opened at the force, held as one more input)."""
        raise NotImplementedError

    def matrices_many(self, coefs: list, *, scaled: bool = True, saturation: bool = False) -> list[LoopMatrices]:
        """:meth:`matrices` at each of ``coefs`` (the instants of :meth:`loop_stack`)."""
        if not coefs:
            return []
        out = self.loop_stack(coefs, scaled=scaled, saturation=saturation)
        return [out.at(i) for i in range(len(coefs))]

    def loop_stack(self, coefs: list, *, scaled: bool = True, saturation: bool = False,
                   at: list | None = None, closed: bool = True) -> LoopMatrices:
        """:meth:`matrices` at each of ``coefs`` (or of ``coefs[i]`` for ``i`` in ``at``) as one
        stack (leading axis: the instants).  A model may compute them all at once, and keep what
        does not depend on its controller for the next design flown on the same ``coefs`` (the
        axial and lateral ones do).  ``closed=False`` (with ``saturation``): the opened loop
        alone (:meth:`LoopMatrices.opened`), which a model may build without the closed one (the
        axial one does)."""
        picked = coefs if at is None else [coefs[i] for i in at]
        out = LoopMatrices.stacked([self.matrices(c, scaled=scaled, saturation=saturation) for c in picked])
        return out if closed or not saturation else out.opened()

    def opened_inputs(self, coefs: list):
        """``(anchor, key)``: what this loop opened at the force on ``coefs`` is computed from,
        for :class:`~lvctrl.sim._engine.edges.SaturatedEdges` to find an earlier design's opened
        loop without building it: an object kept for the session (compared by identity) and a
        hashable key; None where the model does not say (the opened loop is then built)."""
        return None

    def remap(self, z: np.ndarray, before: Coefficients, after: Coefficients) -> None:
        """Map the structure's states in place across a mass step at one hold edge."""
        raise NotImplementedError

    def extra_inputs(self, t_s: np.ndarray, thrust_n: np.ndarray, drag_n: np.ndarray) -> np.ndarray:
        """The held inputs after the two noise channels at instants ``t_s``, shape (n, k)."""
        raise NotImplementedError

    def initial_state(self, flight, t0: float) -> np.ndarray:
        """The state at the span's start (rest; the resonant oscillator is set by the engine)."""
        return np.zeros(self.n)

    def resonant_state(self, t: float) -> np.ndarray:
        """Oscillator state (r, r') giving ``A sin(w t)`` from ``t`` on."""
        amp = self.vehicle.environment.resonant_burn_n
        w = self.omega_burn
        return np.array([amp * np.sin(w * t), amp * w * np.cos(w * t)])

    # -- shared assembly -------------------------------------------------------------
    def input_maps(self, coefs: list, scaled: bool):
        """``(Gz, Gu, e_a, rates)`` at each of ``coefs``: the plant input ``p = Gz z + Gu u
        + e_a u_a`` and the filters' log-rates.

        :attr:`plant_inputs` names the plant inputs (``motor_noise_n``, ``aero_noise_n``
        and ``actuator_n`` among them); the held inputs are ``u = (w_M, w_A, extras...)``,
        the extras passed straight to the plant inputs :attr:`extra_inputs_to`.  Each
        shaped noise enters as ``C_f f + D_f w`` times its channel gain, the resonant
        burn with the motor noise.
        """
        e, ix = len(coefs), self.idx
        inputs, extras = self.plant_inputs, self.extra_inputs_to
        _, _, c_f, d_f = self.filt
        motor, aero = inputs.index("motor_noise_n"), inputs.index("aero_noise_n")
        gains = np.array([c.channel_gains(scaled) for c in coefs])
        gz = np.zeros((e, len(inputs), self.n))
        gu = np.zeros((e, len(inputs), 2 + len(extras)))
        gz[:, motor, ix["fm"]] = gains[:, :1] * c_f
        gu[:, motor, 0] = gains[:, 0] * d_f
        gz[:, motor, ix["res"].start] = [1.0 if c.resonant_on else 0.0 for c in coefs]
        gz[:, aero, ix["fa"]] = gains[:, 1:] * c_f
        gu[:, aero, 1] = gains[:, 1] * d_f
        for j, name in enumerate(extras):
            gu[:, inputs.index(name), 2 + j] = 1.0
        e_a = np.eye(len(inputs))[inputs.index("actuator_n")]
        return gz, gu, e_a, np.array([c.log_rates(scaled) for c in coefs])

    def loop_matrices(self, ap, bp, gz, gu, e_a, y_z, y_u, y_a, rates, record, *,
                      saturation: bool, t_s: float | None = None, plant=None) -> LoopMatrices:
        """Close the loop and build the :class:`LoopMatrices` :meth:`matrices` returns.

        ``ap, bp``: the plant; its input is ``p = gz z + gu u + e_a u_a``; the plant
        outputs are ``y = y_z z + y_u u + y_a u_a``; ``rates`` the filters' log-rates.
        ``record(pz, pu, lz, lu, with_loop)`` gives the record rows ``(Cr, Dr)`` for
        the plant input ``p = Pz z + Pu u``; with the loop open (a saturated hold,
        the force held as the last input) ``Dr`` carries that one more column.  The result
        also carries the output rows ``yz``, ``yu``, ``ya`` themselves (what a digital
        controller samples, :class:`~lvctrl.sim._engine.sampled.SampledModel`).  ``t_s``: the
        instant, for a gain schedule's controller there.
        """
        ctrl, rows, ix = self.controller_at(t_s, plant), self.sensor_rows, self.idx
        lz, lu = loop_force(ctrl, rows, y_z, y_u, y_a, ix["ctrl"], self.design.name)
        m = gu.shape[-1]

        def assemble(with_loop: bool):
            a, b, pz, pu = assemble_loop(ix, ap, bp, gz, gu, e_a, lz, lu, self.filt, rates,
                                         self.omega_burn, ctrl, rows, y_z, y_u, y_a, with_loop)
            return (a, b[..., :m] if with_loop else b, *record(pz, pu, lz, lu, with_loop))

        a_cl, b_cl, cr, dr = assemble(True)
        opened = assemble(False) if saturation else (None,) * 4
        return LoopMatrices(a_cl, b_cl, cr, dr, lz, lu, y_z, y_u, y_a, *opened)


def loop_force(ctrl, rows, y_z: np.ndarray, y_u: np.ndarray, y_a: np.ndarray, ctrl_slice: slice,
               name: str) -> tuple[np.ndarray, np.ndarray]:
    r"""``(Lz, Lu)`` of the actuator force ``u_a = Lz z + Lu u`` with the loop closed.

    The sensor rows ``y = y_z z + y_u u + y_a u_a`` (``rows`` of the plant outputs)
    and a controller with direct term ``D_c`` make an algebraic loop, solved
    exactly: :math:`u_a = (1 - D_c y_a)^{-1}(C_c x_c + D_c (y_z z + y_u u))`.
    Zero without a controller.  On one instant or a stack (leading axes: the instants; the
    controller's matrices one for all, or stacked the same way: a gain schedule).
    """
    lz = np.zeros(y_z.shape[:-2] + y_z.shape[-1:])
    lu = np.zeros(y_u.shape[:-2] + y_u.shape[-1:])
    if ctrl is None:
        return lz, lu
    dc = np.asarray(ctrl.D, dtype=float)[..., 0, :]
    if dc.ndim == 1:
        denom = 1.0 - y_a[..., rows] @ dc
        lz = np.einsum("p,...pn->...n", dc, y_z[..., rows, :])
    else:
        denom = 1.0 - np.einsum("...p,...p->...", y_a[..., rows], dc)
        lz = np.einsum("...p,...pn->...n", dc, y_z[..., rows, :])
    if np.any(np.abs(denom) < 1e-12):
        raise InputError(f"design {name!r}: the loop's direct path is singular (1 - Dc Dya = 0)")
    lz[..., ctrl_slice] += np.asarray(ctrl.C, dtype=float)[..., 0, :]
    lz /= np.asarray(denom)[..., None]
    lu = np.einsum("...p,...pm->...m", dc, y_u[..., rows, :]) / np.asarray(denom)[..., None]
    return lz, lu


def assemble_loop(ix: dict, ap, bp, gz, gu, e_a, lz, lu, filt, rates, omega_burn, ctrl, rows,
                  y_z, y_u, y_a, with_loop: bool):
    """Augmented ``(A, B, Pz, Pu)`` of plant + shaping filters + resonant burn + controller.

    The plant input is ``p = Pz z + Pu u`` (plus ``e_a u_a`` when the actuator force
    is held as the last column of ``B``, ``with_loop=False``; with the loop
    closed that column is zero).  ``ix`` names the state slices ``plant``, ``fm``,
    ``fa``, ``res``, ``ctrl``; ``filt`` is the filter's (A, b, c, d); ``rates`` the
    scaled filters' log-rates.  On one instant or a stack (leading axes: the
    instants; ``e_a`` and the controller are the same for all).
    """
    a_f, b_f, _, _ = filt
    n, m = gz.shape[-1], gu.shape[-1]
    lead = gz.shape[:-2]
    rates = np.asarray(rates, dtype=float)
    pz = gz + (e_a[:, None] * lz[..., None, :] if with_loop else 0.0)
    pu = gu + (e_a[:, None] * lu[..., None, :] if with_loop else 0.0)
    a = np.zeros(lead + (n, n))
    b = np.zeros(lead + (n, m + 1))
    pl = ix["plant"]
    a[..., pl, pl] = ap
    a[..., pl, :] += bp @ pz
    b[..., pl, :m] = bp @ pu
    if not with_loop:
        b[..., pl, m] = bp @ e_a
    eye = np.eye(a_f.shape[0])
    a[..., ix["fm"], ix["fm"]] = a_f + rates[..., 0, None, None] * eye
    b[..., ix["fm"], 0] = b_f
    a[..., ix["fa"], ix["fa"]] = a_f + rates[..., 1, None, None] * eye
    b[..., ix["fa"], 1] = b_f
    r = ix["res"].start
    a[..., r, r + 1] = 1.0
    a[..., r + 1, r] = -omega_burn**2
    if ctrl is not None:
        ys_z = y_z[..., rows, :] + (y_a[..., rows, None] * lz[..., None, :] if with_loop else 0.0)
        ys_u = y_u[..., rows, :] + (y_a[..., rows, None] * lu[..., None, :] if with_loop else 0.0)
        cb = np.asarray(ctrl.B, dtype=float)
        a[..., ix["ctrl"], ix["ctrl"]] += np.asarray(ctrl.A, dtype=float)
        a[..., ix["ctrl"], :] += cb @ ys_z
        b[..., ix["ctrl"], :m] = cb @ ys_u
        if not with_loop:
            b[..., ix["ctrl"], m] = (cb @ y_a[..., rows, None])[..., 0]
    return a, b, pz, pu
