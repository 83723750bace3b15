r"""The closed-loop, time-varying axial vibration model as one linear system per instant.

Between two samples of the white noise (1/400 s) everything the vibration model
contains is linear: the reduced 5-DoF chain (:mod:`lvctrl.plant`), the two
``noisefilt`` high-pass filters, the 50 Hz resonant burn (an undamped
oscillator state, so the sine is exact), and the controller.  Its inputs, held
over the sample, are the two white-noise values, the thrust and the drag.  Its
coefficients — the component masses, the motor-noise scale ``100 T / 1.65e6``
and Eq. 19's aero scale — change slowly along the flight.

:class:`AugmentedModel` assembles, for the coefficients at one instant, the
continuous closed-loop matrices

.. math::

    \dot z = A z + B u, \qquad z = (q, \dot q, f_M, f_A, r, x_c), \quad
    u = (w_M, w_A, T, D),

and, when the actuator saturates, the same with the actuator force as a fifth
(held) input.  The algebraic loop between an accelerometer's feed-through of
the actuator force and a controller's direct term is solved exactly:
:math:`u_a = (1 - D_c D_{ya})^{-1}(C_c x_c + D_c (C_y z + D_{yu} u))`.

:mod:`lvctrl.verify` discretises these matrices exactly (zero-order hold) and
:mod:`lvctrl.reference_sim` integrates them with ``solve_ivp`` as a reference.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.signal

from .controllers import build_controller
from .designs import Design
from .environment import noisefilt
from .massprops import COMPONENTS
from .plant import OUTPUTS, output_matrices, plant_matrices
from .structure import EXTERNAL_SIGN, INPUTS, AxialChain, chain_for_masses, reduction_for_weights
from .vehicle import Vehicle

__all__ = ["AugmentedModel", "AugmentedLayout", "Coefficients", "stage_change_map",
           "RECORD", "static_state"]

#: What a verification records at every sample, in this order.
RECORD = (
    tuple(f"a_{c}_m_s2" for c in COMPONENTS)          # relative (CM frame), as rmsg uses
    + tuple(f"a_{c}_abs_m_s2" for c in COMPONENTS)    # absolute specific force, as sensed
    + ("stroke_m", "stroke_rate_m_s", "actuator_n")
)


@dataclass(frozen=True)
class Coefficients:
    """The slowly varying coefficients of the vibration model at one instant."""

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


def _chain(veh: Vehicle, masses: np.ndarray, design: Design) -> AxialChain:
    return chain_for_masses(masses, isolator_hz=design.isolator.freq_hz,
                            damping_ratio=design.isolator.damping_ratio, vehicle=veh)


class AugmentedLayout:
    """The augmented state ``z = (q, q', f_M, f_A, r, x_c)`` of a closed loop.

    The 8 plant states (4 reduced coordinates and their rates), the two shaping
    filters, the resonant-burn oscillator and the controller: shared by the
    axial (:class:`AugmentedModel`) and the lateral
    (:class:`lvctrl.lateral_sim.LateralModel`) verifier.  ``outputs`` are the
    plant's output names, in which the controller's sensors are looked up.
    """

    def __init__(self, design: Design, vehicle: Vehicle, controller, outputs):
        self.design = design
        self.vehicle = vehicle
        self.controller = controller
        a_f, b_f, c_f, d_f = scipy.signal.tf2ss(*noisefilt(vehicle.environment))
        self.filt = (a_f, b_f[:, 0], c_f[0], float(d_f[0, 0]))
        self.omega_burn = 2 * np.pi * vehicle.environment.resonant_burn_hz
        self.nf = nf = a_f.shape[0]
        self.nc = 0 if controller is None else controller.nstates
        self.n = 8 + 2 * nf + 2 + self.nc
        if controller is not None:
            self.sensor_rows = [outputs.index(name) for name in controller.input_labels]
        self.idx = {"plant": slice(0, 8), "fm": slice(8, 8 + nf), "fa": slice(8 + nf, 8 + 2 * nf),
                    "res": slice(8 + 2 * nf, 10 + 2 * nf), "ctrl": slice(10 + 2 * nf, self.n)}

    def resonant_state(self, t: float) -> np.ndarray:
        """Oscillator state (r, r') giving ``A sin(w t)`` from ``t`` on."""
        amp = self.vehicle.environment.resonant_burn_n
        w = self.omega_burn
        return np.array([amp * np.sin(w * t), amp * w * np.cos(w * t)])


class AugmentedModel(AugmentedLayout):
    """Builds the closed-loop matrices of a design for any :class:`Coefficients`.

    Parameters
    ----------
    design : Design
    vehicle : Vehicle
    controller : control.StateSpace or None
        Default: the design's controller, built once at the design instant.
    """

    def __init__(self, design: Design, vehicle: Vehicle, controller=None):
        super().__init__(design, vehicle,
                         build_controller(design) if controller is None else controller, OUTPUTS)
        self.limit = design.actuator.limit_n

    # -- the plant at some masses -------------------------------------------------
    def plant(self, masses: np.ndarray):
        """(A, B, C, D, chain) of the reduced plant, outputs :data:`lvctrl.plant.OUTPUTS`."""
        chain = _chain(self.vehicle, masses, self.design)
        return (*plant_matrices(chain, self.vehicle.earth.g0_m_s2), chain)

    def _fast_plant(self, masses: np.ndarray):
        """:meth:`plant` without building an AxialChain: K and C do not change in flight
        (the isolator and sub-component springs are set on the constant payload
        masses), only M and the reduction T do.  Same matrices to rounding
        (``tests/test_verify.py``)."""
        if not hasattr(self, "_kc"):
            ch = _chain(self.vehicle, masses, self.design)
            self._kc = (ch.stiffness_matrix(), ch.damping_matrix(), ch.placement_matrix())
        k, c, f = self._kc
        m = masses
        t = reduction_for_weights(m)
        mr = t.T @ (m[:, None] * t)
        mr_inv = np.linalg.inv(mr)
        a21 = -mr_inv @ (t.T @ k @ t)
        a22 = -mr_inv @ (t.T @ c @ t)
        b2 = mr_inv @ (t.T @ f)
        a = np.zeros((8, 8))
        a[:4, 4:] = np.eye(4)
        a[4:, :4], a[4:, 4:] = a21, a22
        b = np.zeros((8, 5))
        b[4:] = b2
        cp, dp = output_matrices(t, a, b, float(m.sum()), self.vehicle.earth.g0_m_s2)
        return a, b, cp, dp, float(m.sum())

    def matrices(self, coef: Coefficients, *, saturation: bool | None = None,
                 scaled: bool = False):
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
        dict with ``A``, ``B`` (inputs w_M, w_A, T, D), ``A_sat``, ``B_sat`` (a
        fifth input: the actuator force, for saturated samples), ``Cr``, ``Dr``,
        ``Dr_sat`` (the :data:`RECORD` rows), ``Lz``, ``Lu`` (the unsaturated
        actuator force ``Lz z + Lu u``).  The ``_sat`` entries are built only
        when the design has a force limit (or ``saturation=True``).
        """
        saturation = self.limit is not None if saturation is None else saturation
        ap, bp, cp, dp, m_g = self._fast_plant(coef.masses_kg)
        _, _, c_f, d_f = self.filt
        n, ix = self.n, self.idx
        # plant input p (thrust, motor, drag, aero, actuator) = Gz z + Gu u + e_a u_a
        gz = np.zeros((5, n))
        gu = np.zeros((5, 4))
        if scaled:
            gm = 0.0 if coef.motor_raw else 1.0
            ga = 0.0 if coef.aero_raw else 1.0
        else:
            gm, ga = coef.motor_scale, coef.aero_scale
        gz[1, ix["fm"]] = gm * c_f
        gu[1, 0] = gm * d_f
        if coef.resonant_on:
            gz[1, ix["res"].start] = 1.0
        gz[3, ix["fa"]] = ga * c_f
        gu[3, 1] = ga * d_f
        rate_m = coef.motor_log_rate if scaled and not coef.motor_raw else 0.0
        rate_a = coef.aero_log_rate if scaled and not coef.aero_raw else 0.0
        gu[0, 2] = 1.0
        gu[2, 3] = 1.0
        e_a = np.zeros(5)
        e_a[4] = 1.0
        # plant outputs y = Cp xp + Dp p
        cz = np.zeros((cp.shape[0], n))
        cz[:, ix["plant"]] = cp
        y_z = cz + dp @ gz
        y_u = dp @ gu
        y_a = dp @ e_a
        ctrl = self.controller
        rows = self.sensor_rows if ctrl is not None else None
        lz, lu = loop_force(ctrl, rows, y_z, y_u, y_a, ix["ctrl"], self.design.name)

        def assemble(with_loop: bool):
            return assemble_loop(ix, ap, bp, gz, gu, e_a, lz, lu, self.filt, (rate_m, rate_a),
                                 self.omega_burn, ctrl, rows, y_z, y_u, y_a, with_loop)

        a_cl, b_cl, pz, pu = assemble(True)
        cr, dr = self._record(cp, dp, pz, pu, m_g, lz, lu)
        out = {"A": a_cl, "B": b_cl[:, :4], "Cr": cr, "Dr": dr, "Lz": lz, "Lu": lu}
        if saturation:
            a_ol, b_ol, pz_ol, pu_ol = assemble(False)
            cr_ol, dr_ol = self._record(cp, dp, pz_ol, pu_ol, m_g, np.zeros(n), np.zeros(4))
            out.update(A_sat=a_ol, B_sat=b_ol, Cr_sat=cr_ol,
                       Dr_sat=np.hstack([dr_ol, self._record_actuator(dp)[:, None]]))
        return out

    _REL = [OUTPUTS.index(f"a_{c}_m_s2") for c in COMPONENTS]
    _SEL = _REL + _REL + [OUTPUTS.index("stroke_m"), OUTPUTS.index("v_payload_m_s")]
    _V_INERT = OUTPUTS.index("v_inert_m_s")

    def _record(self, cp, dp, pz, pu, m_g, lz, lu):
        """:data:`RECORD` rows as (Cr, Dr) on the augmented state and held inputs."""
        ix = self.idx
        sel = self._SEL
        cr = np.zeros((len(RECORD), self.n))
        cr[:12, ix["plant"]] = cp[sel]
        cr[11, ix["plant"]] -= cp[self._V_INERT]
        cr[:12] += dp[sel] @ pz
        cr[11] -= dp[self._V_INERT] @ pz
        dr = np.zeros((len(RECORD), pu.shape[1]))
        dr[:12] = dp[sel] @ pu
        dr[11] -= dp[self._V_INERT] @ pu
        cr[5:10] += (EXTERNAL_SIGN @ pz) / m_g
        dr[5:10] += (EXTERNAL_SIGN @ pu) / m_g
        cr[12], dr[12] = lz, lu
        return cr, dr

    def _record_actuator(self, dp):
        """Record rows' dependence on a held actuator force (saturated samples)."""
        o = OUTPUTS.index
        d_a = dp[:, INPUTS.index("actuator_n")]
        rel = d_a[[o(f"a_{c}_m_s2") for c in COMPONENTS]]
        return np.concatenate([rel, rel, [d_a[o("stroke_m")], 0.0, 1.0]])

def loop_force(ctrl, rows, y_z: np.ndarray, y_u: np.ndarray, y_a: np.ndarray, ctrl_slice: slice,
               name: str) -> tuple[np.ndarray, np.ndarray]:
    r"""``(Lz, Lu)`` of the actuator force ``u_a = Lz z + Lu u`` with the loop closed.

    The sensor rows ``y = y_z z + y_u u + y_a u_a`` (``rows`` of the plant outputs)
    and a controller with direct term ``D_c`` make an algebraic loop, solved
    exactly: :math:`u_a = (1 - D_c y_a)^{-1}(C_c x_c + D_c (y_z z + y_u u))`.
    Zero without a controller.
    """
    n = y_z.shape[1]
    lz, lu = np.zeros(n), np.zeros(y_u.shape[1])
    if ctrl is None:
        return lz, lu
    dc = ctrl.D[0]
    denom = 1.0 - float(dc @ y_a[rows])
    if abs(denom) < 1e-12:
        raise ValueError(f"design {name!r}: the loop's direct path is singular (1 - Dc Dya = 0)")
    cc = np.zeros(n)
    cc[ctrl_slice] = ctrl.C[0]
    return (cc + dc @ y_z[rows]) / denom, (dc @ y_u[rows]) / denom


def assemble_loop(ix: dict, ap, bp, gz, gu, e_a, lz, lu, filt, rates, omega_burn, ctrl, rows,
                  y_z, y_u, y_a, with_loop: bool):
    """Augmented ``(A, B, Pz, Pu)`` of plant + shaping filters + resonant burn + controller.

    The plant input is ``p = Pz z + Pu u`` (plus ``e_a u_a`` when the actuator force
    is held as the last column of ``B``, ``with_loop=False``; with the loop
    closed that column is zero).  ``ix`` names the state slices ``plant``, ``fm``,
    ``fa``, ``res``, ``ctrl``; ``filt`` is the filter's (A, b, c, d); ``rates`` the
    scaled filters' log-rates.  Shared by the axial and the lateral verifier.
    """
    a_f, b_f, _, _ = filt
    n, m = gz.shape[1], gu.shape[1]
    nf = a_f.shape[0]
    pz = gz + (np.outer(e_a, lz) if with_loop else 0.0)
    pu = gu + (np.outer(e_a, lu) if with_loop else 0.0)
    a = np.zeros((n, n))
    b = np.zeros((n, m + 1))
    a[ix["plant"], ix["plant"]] = ap
    a[ix["plant"]] += bp @ pz
    b[ix["plant"], :m] = bp @ pu
    if not with_loop:
        b[ix["plant"], m] = bp @ e_a
    a[ix["fm"], ix["fm"]] = a_f + rates[0] * np.eye(nf)
    b[ix["fm"], 0] = b_f
    a[ix["fa"], ix["fa"]] = a_f + rates[1] * np.eye(nf)
    b[ix["fa"], 1] = b_f
    r = ix["res"].start
    a[r, r + 1] = 1.0
    a[r + 1, r] = -omega_burn**2
    if ctrl is not None:
        ys_z = y_z[rows] + (np.outer(y_a[rows], lz) if with_loop else 0.0)
        ys_u = y_u[rows] + (np.outer(y_a[rows], lu) if with_loop else 0.0)
        a[ix["ctrl"], ix["ctrl"]] += ctrl.A
        a[ix["ctrl"]] += ctrl.B @ ys_z
        b[ix["ctrl"], :m] = ctrl.B @ ys_u
        if not with_loop:
            b[ix["ctrl"], m] = (ctrl.B @ y_a[rows][:, None])[:, 0]
    return a, b, pz, pu


def static_state(model: AugmentedModel, coef: Coefficients, thrust_n: float,
                 drag_n: float) -> np.ndarray:
    """Quasi-static deflection of the chain under the thrust and drag at an instant.

    ``q = Kr^-1 T' F~ (T, 0, D, 0, 0)``, velocities zero; filters and controller
    at rest.  Used to start a span part-way through the flight without an
    artificial "thrust switched on" transient.
    """
    ap, bp, _, _, chain = model.plant(coef.masses_kg)
    _, _, kr, br = chain.reduced()
    p = np.array([thrust_n, 0.0, drag_n, 0.0, 0.0])
    z = np.zeros(model.n)
    z[:4] = np.linalg.solve(kr, br @ p)
    return z


def stage_change_map(old: np.ndarray, new: np.ndarray, old_stage: int, new_stage: int,
                     q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Map reduced positions/velocities across a mass step (separation, jettison).

    ``old``, ``new``: the masses (or, for the lateral chain, the momentum weights
    ``M 1``) before and after.  Full positions are rebuilt from the reduced ones
    with the old weights; at a
    separation the new Lower and Upper are the stage that was inside Inert, so
    they start where Inert was; then everything is re-expressed relative to the
    new centre of mass.  Velocities likewise.
    """
    t_old = reduction_for_weights(old)
    out = []
    for vec in (q, v):
        x = t_old @ vec
        if new_stage != old_stage:
            x[0] = x[1] = x[2]
        x = x - (new @ x) / new.sum()
        out.append(x[[0, 2, 3, 4]])
    return out[0], out[1]

