r"""The payload on its isolator driven at the launcher interface, the design's controller in the
loop: what a launcher's published environments (:mod:`lvctrl.flight._launchers`) act on.

A launcher's user's guide gives the environment at the payload interface, measured or predicted
for a hard-mounted payload; the isolated payload is then the payload and its isolator on a base
that moves with that acceleration :math:`a_b(t)`.  In coordinates relative to the base,
:math:`z = x - x_b`, the payload's masses (the vehicle's payload coordinates: the thesis's
payload component and sub-component, or a payload of its own matrices) obey

.. math:: M \ddot z + C \dot z + K z = -M \mathbf 1\, a_b + e\, u,

``K`` and ``C`` the payload's own springs with the isolator's between the base and the payload's
interface coordinate (``e``), ``u`` the actuator force pushing them apart; a point's absolute
acceleration is :math:`\ddot z + a_b`.  Laterally the payload is a rigid body rocking on its
isolator ring (the rocking model's ring, :mod:`lvctrl.model._lateral`): about its hinge,
:math:`J_h \ddot\theta + c\dot\theta + K_{rot}\theta = -m h\, a_y + 2 r\, u` (``h`` its centre of mass
above the ring, ``2 r u`` the differential actuators' couple).  The design's controller, built as
it flies (``u = K y``, :func:`lvctrl.design._controllers.build_controller`), reads the outputs of the
same names (``a_payload_m_s2``, ``stroke_m``, ``x_payload_m`` the payload's position on its
isolator, ``rocking_rate_rad_s`` ...) and the loop is closed exactly (the algebraic loop of an
accelerometer's feedthrough solved).  The plant is time-invariant: the loop is one state space,
:class:`InterfaceLoop`, whose frequency response and held-input time response are exact.

>>> from lvctrl.design._controllers import shipped_design
>>> loop = interface_loop(shipped_design("passive_30hz"))
>>> round(float(abs(loop.response(0.01)[loop.outputs.index("a_payload_abs_m_s2"), 0])), 6)  # moves with the base
1.0
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..model._axial import isolator_stiffness_damping
from ..model._vehicle import resolve_vehicle
from ._controllers import build_controller, resolve_design
from ._files import Design
from ._margins import response

__all__ = ["InterfaceLoop", "interface_loop", "INTERFACE_AXES", "HARD_MOUNT", "LATERAL_NAMES"]

#: the name of the hard-mounted configuration (no isolator)
HARD_MOUNT = "hard-mount"
#: the axes a launcher environment drives
INTERFACE_AXES = ("axial", "lateral")
#: a mode carrying at least this share of the payload's mass as effective mass is a fundamental
FUNDAMENTAL_SHARE = 0.05


@dataclass(frozen=True, eq=False)
class InterfaceLoop:
    """One axis of the payload on its isolator at the launcher interface, closed by the design's
    controller: ``x' = A x + B a_b``, ``y = C x + D a_b`` with ``a_b`` the interface's
    acceleration (m/s^2) and ``y`` the named :attr:`outputs`.

    Attributes
    ----------
    axis : str
        ``axial`` or ``lateral``.
    a, b, c, d : numpy.ndarray
        The closed loop's matrices (plant and controller states).
    outputs : tuple of str
        ``a_<point>_abs_m_s2`` (each payload point's absolute acceleration), ``cg_abs_m_s2`` (the
        payload centre of mass's: its load factor times g), ``stroke_m``, ``actuator_n``;
        laterally ``ay_payload_abs_m_s2``, ``cg_abs_m_s2``, ``rocking_rad``, ``payload_top_m``,
        ``actuator_n``.
    mass_kg : float
        The payload's mass on the isolator.
    passive_hz : tuple of float
        The open (passive) loop's natural frequencies, Hz, lowest first.
    design : str
        The design's name.
    passive_fundamental_hz, hard_mounted_hz : float
        The fundamental (the lowest mode carrying 5 % of the payload's mass as effective mass)
        on the passive isolator, and hard-mounted (NaN: a rigid payload), Hz.
    """

    axis: str
    a: np.ndarray = field(repr=False)
    b: np.ndarray = field(repr=False)
    c: np.ndarray = field(repr=False)
    d: np.ndarray = field(repr=False)
    outputs: tuple
    mass_kg: float
    passive_hz: tuple
    design: str = ""
    #: the passive isolator's lowest mode carrying at least 5 % of the payload's mass, Hz
    passive_fundamental_hz: float = math.nan
    #: the hard-mounted payload's (its interface held to the base), Hz; NaN: rigid
    hard_mounted_hz: float = math.nan

    def response(self, freq_hz) -> np.ndarray:
        """The frequency response (outputs, len(freq_hz)) from the interface acceleration to each
        output at ``freq_hz`` (Hz; SI units per m/s^2).

        Parameters
        ----------
        freq_hz : array_like
            Frequencies, Hz (> 0).

        Returns
        -------
        numpy.ndarray
            Complex, (outputs, len(freq_hz)): each output's unit per m/s^2 of interface acceleration.
        """
        f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
        with np.errstate(all="ignore"):
            return response(self.a, self.b, self.c, self.d, 2j * np.pi * f)[:, 0, :]

    def dc(self) -> np.ndarray:
        """The steady-state gain of each output per m/s^2 of a constant interface acceleration
        (``D - C A^-1 B``; the loop's states all settle).

        Returns
        -------
        numpy.ndarray
            Each output's steady-state gain, its unit per m/s^2.
        """
        return (self.d - self.c @ np.linalg.solve(self.a, self.b))[:, 0]

    def poles(self) -> np.ndarray:
        """The closed loop's poles, rad/s.

        Returns
        -------
        numpy.ndarray
            Complex, rad/s.
        """
        return np.linalg.eigvals(self.a) if self.a.size else np.zeros(0)

    @property
    def stable(self) -> bool:
        """Every pole in the left half-plane."""
        p = self.poles()
        return bool(p.size == 0 or np.max(p.real) < 0)

    def fundamental_hz(self) -> float:
        """The isolated system's fundamental, Hz: the passive isolator's lowest mode carrying at
        least 5 % of the payload's mass (:attr:`passive_fundamental_hz`), followed to the closed
        loop's pole nearest it (its undamped natural frequency).

        Returns
        -------
        float
            Hz.
        """
        f0 = self.passive_fundamental_hz
        p = self.poles()
        if not p.size or not math.isfinite(f0):
            return f0
        return float(np.abs(p[np.argmin(np.abs(np.abs(p) - 2 * np.pi * f0))]) / (2 * np.pi))

    def index(self, name: str) -> int:
        """The row of output ``name`` (a ``ValueError`` naming the outputs otherwise).

        Parameters
        ----------
        name : str
            An output's name (``a_payload_m_s2``, ``stroke_m``, ...).

        Returns
        -------
        int
            Its row.
        """
        if name not in self.outputs:
            raise InputError(f"output: got {name!r}; allowed: {', '.join(self.outputs)}")
        return self.outputs.index(name)


def _axial_plant(design: Design | None, veh, hard: bool = False) -> tuple:
    """(A, B [a_b, u], C, D, names, mass, (passive_hz, fundamental_hz, hard_mounted_hz)) of the
    axial base-driven payload; ``hard``: its interface coordinate held to the base (no isolator)."""
    lay = veh.axial_layout
    pay = np.nonzero(np.asarray(lay.component) < 0)[0]
    m_all = np.asarray(lay.payload_mass, dtype=float)[np.ix_(pay, pay)]
    rig_all = np.asarray(lay.rigid, dtype=float)[pay]  # the rigid-body vector (a Craig-Bampton payload's is [1, 0 ...])
    iface = int(np.nonzero(pay == lay.isolator_nodes[1])[0][0])
    kk, cc = np.zeros((pay.size, pay.size)), np.zeros((pay.size, pay.size))
    for g, kind, k, c in zip(np.asarray(lay.incidence, dtype=float), lay.kinds, lay.stiffness_n_m,
                             lay.damping_n_s_m):
        if kind == "isolator" or np.any(g[np.asarray(lay.component) >= 0]):
            continue  # the isolator, or a launch-vehicle spring: not the payload's own
        kk += k * np.outer(g[pay], g[pay])
        cc += c * np.outer(g[pay], g[pay])
    mass = float(rig_all @ m_all @ rig_all)
    rest = [i for i in range(pay.size) if i != iface]
    hard_hz = _modes(kk[np.ix_(rest, rest)], m_all[np.ix_(rest, rest)], m_all[rest] @ rig_all, mass)[1] \
        if rest else math.nan
    if hard:
        keep = rest
    else:
        keep = list(range(pay.size))
        k_iso, c_iso = isolator_stiffness_damping(design.isolator.freq_hz, design.isolator.damping_ratio,
                                                  lay.isolator_mass_kg)
        kk[iface, iface] += k_iso
        cc[iface, iface] += c_iso
    n = len(keep)
    m, kr, cr = (x[np.ix_(keep, keep)] for x in (m_all, kk, cc))
    load = m_all[keep] @ rig_all  # M r a_b: the base's acceleration on each kept coordinate
    minv = np.linalg.inv(m) if n else np.zeros((0, 0))
    e = np.zeros(n)
    if not hard:
        e[iface] = 1.0
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ kr, -minv @ cr]])
    b = np.zeros((2 * n, 2))
    b[n:, 0] = -minv @ load
    b[n:, 1] = minv @ e
    acc_c, acc_d = a[n:], b[n:]  # the relative accelerations' rows
    rows, drows, names = [], [], []
    rec_all = np.asarray(lay.recovery, dtype=float)[:, pay]
    for pt, r_all in zip(lay.points, rec_all):
        if not np.any(r_all):
            continue  # a launch-vehicle point
        r = r_all[keep]
        base = np.array([float(r_all @ rig_all), 0.0])  # the point's share of the base's motion
        rows += [r @ acc_c, r @ acc_c]
        drows += [r @ acc_d + base, r @ acc_d]  # absolute; relative to the interface
        for prefix, block in (("x", 0), ("v", 1)):  # relative to the interface, as the flight's are
            row = np.zeros(2 * n)
            row[block * n:(block + 1) * n] = r
            rows.append(row)
            drows.append(np.zeros(2))
            names.append(f"{prefix}_{pt}_m" + ("_s" if prefix == "v" else ""))
        names[-2:-2] = [f"a_{pt}_abs_m_s2", f"a_{pt}_rel_m_s2"]
    rows.append((rig_all[keep] @ m @ acc_c) / mass if n else np.zeros(0))  # the centre of mass: r^T M a / m
    drows.append(((rig_all[keep] @ m @ acc_d) if n else np.zeros(2)) / mass + np.array([1.0, 0.0]))
    names.append("cg_abs_m_s2")
    stroke = np.zeros(2 * n)
    if not hard:
        stroke[iface] = 1.0
    rows.append(stroke)
    drows.append(np.zeros(2))
    names.append("stroke_m")
    c, d = np.array(rows).reshape(len(rows), 2 * n), np.array(drows)
    if hard:
        return a, b, c, d, names, mass, ((), hard_hz, hard_hz)
    hz, fundamental = _modes(kr, m, load, mass)
    return a, b, c, d, names, mass, (hz, fundamental, hard_hz)


def _modes(kk: np.ndarray, m: np.ndarray, load: np.ndarray, mass: float) -> tuple:
    """The natural frequencies (Hz) of ``K, M`` and the lowest whose mode carries at least
    :data:`FUNDAMENTAL_SHARE` of ``mass`` as effective mass under a rigid base motion
    (``load`` = ``M r`` on these coordinates)."""
    import scipy.linalg

    w2, phi = scipy.linalg.eigh(kk, m)
    share = (phi.T @ load) ** 2 / mass  # effective mass fractions (mass-normalised phi)
    hz = np.sqrt(np.abs(w2)) / (2 * np.pi)
    big = hz[share >= FUNDAMENTAL_SHARE]
    return tuple(float(x) for x in hz), (float(big.min()) if big.size else math.nan)


def _rocking_body(veh, t: float) -> tuple:
    """``(mass, h, J_cg, top)`` of the payload as the rocking model's rigid body: its mass, its
    centre of mass above the ring and its pitch inertia there, its top above the ring."""
    from ..model._inertia import lateral_properties

    if veh.chain is None:
        lp = lateral_properties(t, veh)
        i_pay = 3
        mass = float(lp.mass_kg[i_pay] + lp.mass_kg[i_pay + 1])
        ring = float(lp.joint_m[2])
        h = float((lp.mass_kg[i_pay] * lp.cm_m[i_pay] + lp.mass_kg[i_pay + 1] * lp.cm_m[i_pay + 1]) / mass - ring)
        return mass, h, float(lp.inertia_kg_m2[i_pay] + lp.inertia_kg_m2[i_pay + 1]), float(lp.payload_top_m - ring)
    p = veh.payload  # a payload of its own: the [payload] cylinder on its ring (the rocking model's default)
    mass = float(p.mass_kg)
    return mass, 0.5 * float(p.length_m), mass * (3 * (0.5 * p.diameter_m) ** 2 + p.length_m ** 2) / 12.0, \
        float(p.length_m)


#: the lateral interface model's outputs
LATERAL_NAMES = ("ay_payload_abs_m_s2", "ay_payload_rel_m_s2", "cg_abs_m_s2", "rocking_rad", "rocking_rate_rad_s",
                 "payload_top_m", "theta_payload_rad", "omega_payload_rad_s")


def _lateral_plant(design: Design | None, veh, hard: bool = False) -> tuple:
    """(A, B [a_y, u], C, D, names, mass, (passive_hz, fundamental_hz, hard_mounted_hz)) of the
    payload rocking on its ring; ``hard``: the ring held (the rigid payload moves with the base)."""
    from ..model._lateral import lateral_chain

    t = design.design_time_s if design is not None else 0.0
    mass, h, j_cg, top = _rocking_body(veh, t)
    if hard:
        d = np.zeros((len(LATERAL_NAMES), 2))
        d[[0, 2], 0] = 1.0
        return np.zeros((0, 0)), np.zeros((0, 2)), np.zeros((len(LATERAL_NAMES), 0)), d, list(LATERAL_NAMES), mass, \
            ((), math.nan, math.nan)
    chain = lateral_chain(t, isolator_hz=design.isolator.freq_hz, damping_ratio=design.isolator.damping_ratio,
                          vehicle=veh)
    row = list(chain.rocking.layout.kinds).index("isolator")
    k_rot, c_rot = float(chain.stiffness_n_m[row]), float(chain.damping_n_s_m[row])
    couple = float(chain.forcing[chain.rocking.payload, 3])  # N m per N of differential force
    j_h = j_cg + mass * h * h
    a = np.array([[0.0, 1.0], [-k_rot / j_h, -c_rot / j_h]])
    b = np.array([[0.0, 0.0], [-mass * h / j_h, couple / j_h]])
    acc_c, acc_d = a[1], b[1]
    rows = [h * acc_c, h * acc_c, h * acc_c, np.array([1.0, 0.0]), np.array([0.0, 1.0]), np.array([top, 0.0]),
            np.array([1.0, 0.0]), np.array([0.0, 1.0])]
    drows = [h * acc_d + np.array([1.0, 0.0]), h * acc_d, h * acc_d + np.array([1.0, 0.0]), np.zeros(2),
             np.zeros(2), np.zeros(2), np.zeros(2), np.zeros(2)]
    f = math.sqrt(k_rot / j_h) / (2 * math.pi)
    return a, b, np.array(rows), np.array(drows), list(LATERAL_NAMES), mass, ((f,), f, math.nan)


def interface_loop(design, vehicle=None, axis: str = "axial", *, controller=True,
                   quasi_static: bool = False) -> InterfaceLoop:
    """The :class:`InterfaceLoop` of ``design`` on ``vehicle``'s payload (module notes).

    Parameters
    ----------
    design : Design, path, str or None
        The design: its isolator, and its controller on that axis (none: passive).  None: the
        payload hard-mounted, its interface held to the base (no isolator, no controller).
    vehicle : Vehicle, str or path, optional
        Whose payload sits on the isolator (default the thesis vehicle).
    axis : {"axial", "lateral"}
        The interface's axial acceleration, or its lateral one (the payload rocking).
    controller : bool
        Close the design's controller (False: the passive isolator alone).
    quasi_static : bool
        What the design's ideal accelerometers read: the flight model's ``a_payload_m_s2`` is the
        vibration, relative to the vehicle's centre of mass; driven by a launcher's vibration
        (False) that is the payload's absolute acceleration, under a quasi-static load factor
        (True) its acceleration relative to the interface (a constant base acceleration is not
        vibration).  The physical accelerometer (``payload_accel_meas_m_s2``) reads the absolute
        one either way.

    Returns
    -------
    InterfaceLoop

    Raises
    ------
    ValueError
        An unknown axis; a controller that reads a signal the interface model has not (a
        full-state LQR on the flight plant's states) or is digital.
    """
    if axis not in INTERFACE_AXES:
        raise InputError(f"axis: got {axis!r}; allowed: {', '.join(INTERFACE_AXES)}")
    veh = resolve_vehicle(vehicle)
    design = None if design is None else resolve_design(design, veh)
    plant = _axial_plant if axis == "axial" else _lateral_plant
    a, b, c, d, names, mass, (passive, fundamental, hard) = plant(design, veh, hard=design is None)
    k = build_controller(design, axis=axis, vehicle=veh) if controller and design is not None else None
    if k is not None and float(getattr(k, "dt", 0.0) or 0.0) > 0:
        raise InputError(f"design {design.name!r}: a digital {axis} controller; allowed: a continuous one at the "
                         "interface (its sampled-data loop is not modelled there: fly it with lvctrl verify)")
    seen = "rel" if quasi_static else "abs"
    aliases = {n.replace("_abs_m_s2", "_m_s2"): n.replace("_abs_", f"_{seen}_") for n in names
               if n.startswith("a_") and n.endswith("_abs_m_s2")}
    aliases.update(payload_accel_meas_m_s2="a_payload_abs_m_s2", ay_payload_m_s2=f"ay_payload_{seen}_m_s2")
    if k is None:
        acl, bcl = a, b[:, [0]]
        ccl = np.vstack([c, np.zeros((1, a.shape[0]))])
        dcl = np.vstack([d[:, [0]], np.zeros((1, 1))])
    else:
        ins = list(k.input_labels)
        idx = []
        for nm in ins:
            nm2 = aliases.get(nm, nm)
            if nm2 not in names:
                raise InputError(f"design {design.name!r}: its {axis} controller reads {nm!r}, which the interface "
                                 "model has not; allowed: a controller of "
                                 + ", ".join(sorted(set(names) | set(aliases))))
            idx.append(names.index(nm2))
        cy, dy = c[idx], d[idx]
        ak, bk, ck, dk = (np.asarray(x, dtype=float) for x in (k.A, k.B, k.C, k.D))
        dyu = dy[:, [1]]
        den = 1.0 - float((dk @ dyu).item())
        if abs(den) < 1e-12:
            raise InputError(f"design {design.name!r}: the {axis} interface loop's algebraic loop is singular")
        # u = (Ck xc + Dk Cy x + Dk Dya a) / den
        ux, uc, ua = (dk @ cy) / den, ck / den, (dk @ dy[:, [0]]) / den
        n, nk = a.shape[0], ak.shape[0]
        bu, ba = b[:, [1]], b[:, [0]]
        acl = np.block([[a + bu @ ux, bu @ uc], [bk @ (cy + dyu @ ux), ak + bk @ dyu @ uc]])
        bcl = np.vstack([ba + bu @ ua, bk @ (dy[:, [0]] + dyu @ ua)])
        cp = np.hstack([c + d[:, [1]] @ ux, d[:, [1]] @ uc])
        dp = d[:, [0]] + d[:, [1]] @ ua
        ccl = np.vstack([cp, np.hstack([ux, uc])])
        dcl = np.vstack([dp, ua])
        assert acl.shape == (n + nk, n + nk)
    return InterfaceLoop(axis, acl, bcl, ccl, dcl, tuple(names) + ("actuator_n",), mass, passive,
                         HARD_MOUNT if design is None else design.name, fundamental, hard)
