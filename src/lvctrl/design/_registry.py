"""The one registry of controller types: spec, sensors, loop shape, builder, TOML reader/writer.

A controller type is one :class:`ControllerType` entry in ``lvctrl.design._registry.CONTROLLER_TYPES``;
adding a type means adding its spec dataclass, its builder and its entry here (and
its tests): the design-file reader and writer (:mod:`lvctrl.design._files`), the
controller construction (:mod:`lvctrl.design._controllers`), the frozen analysis
and the CLI all go through this table.

The builders make python-control ``StateSpace`` systems from a named plant output
(the sensor) to ``actuator_n``, in the loop convention ``u = K y``
(:func:`lvctrl.design._controllers.close_loop` closes ``feedback(G, K, sign=+1)``).

>>> controller_type("ppf").name, sorted(CONTROLLER_TYPES)[:3]
('ppf', ['lqg', 'lqr', 'none'])
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Callable

import numpy as np

from .._blas import one_thread
from .._kept import KeptByKey
from .._validation import require, table_to_dataclass
from ..errors import FileFormatError, InputError
from ._realization import Realization
from ._specs import LQGSpec, PIDSpec, PPFFilter, PPFSpec, StateSpaceSpec

__all__ = [
    "ControllerType",
    "BuildContext", "CONTROLLER_TYPES", "controller_type", "pid_controller", "ppf_controller",
    "lqr_gain", "lqg_controller", "lqg_gains", "lqg_observer", "PERFORMANCE", "pid_realization",
    "ppf_realization", "SENSORS", "LATERAL_SENSORS", "with_washout", "KALMAN_GAINS", "kalman_gain",
]


# -- the builders ------------------------------------------------------------------------
def with_washout(ctrl: Realization, washout_hz: float) -> Realization:
    """``ctrl`` after a first-order washout ``s / (s + w)``, ``w = 2 pi washout_hz``, on its
    (single) sensor input: the sensor's slow part (a quasi-static acceleration) removed.
    States: the washout's, then the controller's.

    Parameters
    ----------
    ctrl : Realization
        A controller of one sensor input.
    washout_hz : float
        The washout's corner, Hz (> 0).

    Returns
    -------
    Realization
        The washout and the controller in series.
    """
    if len(ctrl.input_labels) != 1:
        raise InputError(f"washout_hz: got a controller of {len(ctrl.input_labels)} inputs; allowed: "
                         "a single-sensor controller")
    w = 2 * np.pi * washout_hz
    ak, bk, ck, dk = (np.asarray(m, dtype=float) for m in (ctrl.A, ctrl.B, ctrl.C, ctrl.D))
    n = ak.shape[0]
    # washout: x_w' = -w x_w + y, its output y - w x_w
    a = np.zeros((n + 1, n + 1))
    a[0, 0] = -w
    a[1:, 0] = -w * bk[:, 0]
    a[1:, 1:] = ak
    b = np.vstack([[[1.0]], bk])
    c = np.hstack([-w * dk, ck])
    return Realization(a, b, c, dk.copy(), ctrl.input_labels, ("washout",) + tuple(ctrl.state_labels),
                       ctrl.name)


def pid_controller(spec: PIDSpec, sensor_output: str):
    """``pid_realization`` as a ``control.StateSpace``."""
    return pid_realization(spec, sensor_output).to_statespace()


def pid_realization(spec: PIDSpec, sensor_output: str) -> Realization:
    """PID with a first-order derivative filter, negative feedback, as a state space.

    ``u = -(kp + ki/(s + w_l) + kd s w_f/(s + w_f)) y``.  States: the integral of y
    (only if ``ki > 0``) and the derivative filter (only if ``kd > 0``):
    ``s w_f / (s + w_f) = w_f - w_f^2 / (s + w_f)``.

    Parameters
    ----------
    spec : PIDSpec
        The gains ``kp``, ``ki``, ``kd``, the derivative filter and the integrator's leak.
    sensor_output : str
        The plant output the PID reads.

    Returns
    -------
    Realization
        The controller's matrices.
    """
    wf = 2 * np.pi * spec.derivative_filter_hz
    a, b, c, names = [], [], [], []
    if spec.ki > 0:
        a.append(-2 * np.pi * spec.integrator_leak_hz), b.append(1.0), c.append(-spec.ki)
        names.append("pid_integral")
    if spec.kd > 0:
        a.append(-wf), b.append(1.0), c.append(spec.kd * wf**2), names.append("pid_derivative")
    d = -(spec.kp + spec.kd * wf)
    return Realization(np.diag(a) if a else np.zeros((0, 0)),
                       np.array(b)[:, None] if b else np.zeros((0, 1)),
                       np.array(c)[None, :] if c else np.zeros((1, 0)), np.array([[d]]),
                       (sensor_output,), tuple(names), "pid")


def ppf_controller(spec: PPFSpec, k_ip_n_m: float, sensor_output: str):
    """``ppf_realization`` as a ``control.StateSpace``."""
    return ppf_realization(spec, k_ip_n_m, sensor_output).to_statespace()


def ppf_realization(spec: PPFSpec, k_ip_n_m: float, sensor_output: str) -> Realization:
    """The sum of second-order PPF filters, force out, as one state space.

    ``u = +k sum g_i w_i^2 / (s^2 + 2 z_i w_i s + w_i^2) y`` (``physical``; the
    ``sscont3ppf`` convention flips the sign as the listing's ``Bc < 0`` does).
    States are the filter coordinates then their rates (the listing's layout).

    Parameters
    ----------
    spec : PPFSpec
        The filters (frequency, damping ratio and gain of each) and the sign convention.
    k_ip_n_m : float
        The isolator stiffness the gain is normalised to, N/m.
    sensor_output : str
        The plant output the filters read.

    Returns
    -------
    Realization
        The controller's matrices.
    """
    w = np.array([2 * np.pi * f.freq_hz for f in spec.filters])
    z = np.array([f.damping_ratio for f in spec.filters])
    g = np.array([f.gain for f in spec.filters])
    n = w.size
    sign = -1.0 if spec.convention == "sscont3ppf" else 1.0
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-np.diag(w**2), -np.diag(2 * z * w)]])
    b = np.concatenate([np.zeros(n), w**2])[:, None]
    c = sign * k_ip_n_m * np.concatenate([g, np.zeros(n)])[None, :]
    return Realization(a, b, c, np.zeros((1, 1)), (sensor_output,),
                       tuple(f"eta{i}" for i in range(n)) + tuple(f"eta{i}_dot" for i in range(n)),
                       "ppf")


#: LQR performance outputs (payload and sub-component accelerations, stroke or
#: rocking angle) of the axial and the lateral plant.
PERFORMANCE = {"axial": ("a_payload_m_s2", "a_sub_m_s2", "stroke_m"),
               "lateral": ("ay_payload_m_s2", "ay_sub_m_s2", "rocking_rad")}


def _performance(plant):
    axis = "lateral" if "rocking_rad" in plant.output_labels else "axial"
    rows = [plant.output_labels.index(n) for n in PERFORMANCE[axis]]
    u = plant.input_labels.index("actuator_n")
    return plant.C[rows], plant.D[rows][:, [u]], plant.B[:, [u]]


def _riccati(solver, *args):
    """Call ``control.lqr``/``control.lqe``; if slycot reports an inaccurate solution
    (poor scaling), solve again with scipy's Riccati solver.  slycot is imported first, so
    that its own OpenBLAS, loaded then, runs one thread too (:func:`lvctrl._blas.one_thread`)."""
    try:
        import slycot  # noqa: F401 - loads its OpenBLAS before the limit is set
    except ImportError:  # pragma: no cover - a core dependency
        pass
    with one_thread():
        try:
            return solver(*args)
        except Exception as err:  # slycot raises SlycotResultWarning as an exception here
            if "slycot" not in type(err).__module__.lower():
                raise
            return solver(*args, method="scipy")


def lqr_gain(plant, spec: LQGSpec) -> np.ndarray:
    """``control.lqr`` gain K (1 x n) for the design's weights on this plant.

    Minimises the integral of ``z' W z + w_force u^2`` with ``z`` the
    ``PERFORMANCE`` outputs (cross term from their feed-through of ``u``).
    """
    cz, dz, bu = _performance(plant)
    w = np.diag([spec.w_payload_accel, spec.w_sub_accel, spec.w_stroke])
    q = cz.T @ w @ cz
    q = 0.5 * (q + q.T)  # exactly symmetric for the Riccati solver
    r = dz.T @ w @ dz + spec.w_force
    nn = cz.T @ w @ dz
    import control

    k, _, _ = _riccati(control.lqr, plant.A, bu, q, r, nn)
    return np.atleast_2d(k)


def kalman_gain(a: np.ndarray, c: np.ndarray, g: np.ndarray, d_w: np.ndarray, qn: np.ndarray,
                rn: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    r"""The steady-state Kalman filter's gain ``L`` and error covariance ``P`` with the
    sensor/process-noise cross-covariance solved exactly.

    Plant :math:`\dot x = A x + G w`, sensor :math:`y = C x + D_w w + v`, white ``w`` of
    intensity ``qn`` and ``v`` of ``rn``: the sensor noise :math:`D_w w + v` has intensity
    :math:`R = R_n + D_w Q_n D_w^T` and cross-intensity :math:`N = G Q_n D_w^T` with the
    process noise, and

    .. math:: A P + P A^T - (P C^T + N) R^{-1} (C P + N^T) + G Q_n G^T = 0, \qquad
              L = (P C^T + N) R^{-1},

    solved by ``scipy.linalg.solve_continuous_are`` (the dual problem with ``s = N``;
    python-control 0.10's ``lqe`` raises on a cross term).
    """
    import scipy.linalg

    arrays = [np.asarray(x, dtype=float) for x in (a, c, g, d_w, qn, np.atleast_2d(rn))]
    key = tuple((x.shape, x.tobytes()) for x in arrays)
    kept = KALMAN_GAINS.get(key)
    if kept is not None:  # the same plant, sensor and noise: the same solve's result
        return kept[0].copy(), kept[1].copy()
    a, c, g, d_w, qn, rn = arrays
    r = rn + d_w @ qn @ d_w.T
    nn = g @ qn @ d_w.T
    qx = g @ qn @ g.T
    qx = 0.5 * (qx + qx.T)
    p = scipy.linalg.solve_continuous_are(a.T, c.T, qx, r, s=nn)
    ell = (p @ c.T + nn) @ np.linalg.inv(r)
    KALMAN_GAINS.put(key, (ell.copy(), p.copy()))
    return ell, p


#: the latest Kalman gains solved, by the bytes of what they were solved from (:func:`kalman_gain`):
#: an LQG design whose regulator weights alone change (a tune of ``w_stroke``) keeps its filter
KALMAN_GAINS = KeptByKey(32)


def clear_module_caches() -> None:
    """Forget the kept Kalman gains (what :func:`lvctrl._caches.clear_caches` calls here)."""
    KALMAN_GAINS.clear()


def lqg_gains(plant, spec: LQGSpec, sensor_output: str, gain: np.ndarray | None = None):
    """``(K, L)``: the LQR gain (:func:`lqr_gain`, or ``gain``) and the exact Kalman gain from
    one sensor (``kalman_gain``) on ``plant``."""
    k = lqr_gain(plant, spec) if gain is None else gain
    row = plant.output_labels.index(sensor_output)
    dist = [plant.input_labels.index(n) for n in ("motor_noise_n", "aero_noise_n")]
    qn = np.diag([spec.motor_noise_psd, spec.aero_noise_psd])
    ell, _ = kalman_gain(plant.A, plant.C[[row]], plant.B[:, dist], plant.D[[row]][:, dist], qn,
                         np.atleast_2d(spec.sensor_noise_psd))
    return np.atleast_2d(k), ell


def lqg_observer(a, b_u, c, d_u, k, ell):
    """The LQG controller's state matrix ``A - B_u K - L C + L D_u K`` on the plant's model
    ``a`` (n, n), ``b_u`` (n, 1), ``c`` (1, n), ``d_u`` (1, 1) (each may carry leading axes,
    instants, as may the gains ``k`` (1, n), ``ell`` (n, 1))."""
    return a - b_u @ k - ell @ c + ell @ d_u @ k


def lqg_controller(plant, spec: LQGSpec, sensor_output: str, gain: np.ndarray | None = None):
    """LQR gain on the exact Kalman estimate from one sensor (``lqg_gains``)."""
    k, ell = lqg_gains(plant, spec, sensor_output, gain)
    row = plant.output_labels.index(sensor_output)
    u = plant.input_labels.index("actuator_n")
    import control

    a_c = lqg_observer(plant.A, plant.B[:, [u]], plant.C[[row]], plant.D[[row]][:, [u]], k, ell)
    return control.ss(a_c, ell, -k, [[0.0]], inputs=[sensor_output], outputs=["actuator_n"],
                      name="lqg")


@dataclass(frozen=True)
class BuildContext:
    """What a builder may need, each computed only when asked for.

    ``sensor_output``: the plant output the sensor reads (None: full state);
    ``ppf_scale()``: the stiffness (N/m, or N per rad laterally) a PPF gain is
    normalised to; ``plant()``: the frozen plant at the design instant; ``states``:
    its state names (a full-state controller's inputs).
    """

    sensor_output: str | None
    ppf_scale: Callable[[], float]
    plant: Callable
    states: tuple


def _build_lqr(spec, ctx: BuildContext) -> Realization:
    return Realization(np.zeros((0, 0)), np.zeros((0, len(ctx.states))), np.zeros((1, 0)),
                       -lqr_gain(ctx.plant(), spec), tuple(ctx.states), (), "lqr")


# -- the TOML side -----------------------------------------------------------------------
def _read_dataclass(cls):
    def read(rest: dict, source: str, section: str):
        return table_to_dataclass(cls, rest, source=source, section=section)
    return read


def _read_lqg(rest: dict, source: str, section: str):
    spec = table_to_dataclass(LQGSpec, rest, source=source, section=section)
    if spec.sensor_noise_psd <= 0:
        raise FileFormatError(source, f"[{section}] sensor_noise_psd",
                              f"got {spec.sensor_noise_psd!r}; allowed: > 0 for lqg")
    return spec


def _read_ppf(rest: dict, source: str, section: str):
    rest = dict(rest)
    filters = rest.pop("filters", None)
    if not isinstance(filters, list) or not filters:
        raise FileFormatError(source, f"[{section}] filters",
                              f"got {filters!r}; allowed: one or more [[{section}.filters]] tables")
    unknown = sorted(set(rest) - {"convention"})
    if unknown:
        raise FileFormatError(source, f"[{section}] {unknown[0]}",
                              "unknown key; allowed keys are convention, filters, type")
    parsed = tuple(table_to_dataclass(PPFFilter, f, source=source, section=f"{section}.filters[{i}]")
                   for i, f in enumerate(filters))
    try:
        return PPFSpec(filters=parsed, convention=rest.get("convention", "physical"))
    except ValueError as err:
        raise FileFormatError(source, f"[{section}]", str(err)) from None


def _read_statespace(rest: dict, source: str, section: str):
    unknown = sorted(set(rest) - {"A", "B", "C", "D", "inputs", "feedback", "dt", "delay"})
    if unknown:
        raise FileFormatError(source, f"[{section}] {unknown[0]}",
                              "unknown key; allowed keys are A, B, C, D, delay, dt, feedback, inputs, type")
    for key in ("B", "C", "D", "inputs"):
        if key not in rest:
            raise FileFormatError(source, f"[{section}] {key}", "missing required key")

    def matrix(key):
        value = rest.get(key, [])
        ok = isinstance(value, list) and all(isinstance(r, list) and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in r) for r in value)
        if not ok:
            raise FileFormatError(source, f"[{section}] {key}",
                                  f"got {value!r}; allowed: a matrix as a list of rows of numbers")
        return tuple(tuple(float(v) for v in r) for r in value)

    try:
        return StateSpaceSpec(matrix("A"), matrix("B"), matrix("C"), matrix("D"),
                              tuple(rest["inputs"]) if isinstance(rest["inputs"], list) else (),
                              rest.get("feedback", "negative"), rest.get("dt", 0.0), rest.get("delay", False))
    except (ValueError, TypeError) as err:
        raise FileFormatError(source, f"[{section}]", str(err)) from None


def _write_statespace(spec: StateSpaceSpec, section: str) -> list:
    return [("", {"A": [list(r) for r in spec.a], "B": [list(r) for r in spec.b],
                  "C": [list(r) for r in spec.c], "D": [list(r) for r in spec.d],
                  "inputs": list(spec.inputs), "feedback": spec.feedback, "dt": spec.dt,
                  **({"delay": True} if spec.delay else {})})]


def _read_none(rest: dict, source: str, section: str):
    if rest:
        raise FileFormatError(source, f"[{section}] {sorted(rest)[0]}",
                              "unknown key; a passive design has only type = \"none\"")
    return None


def _fields(spec, section: str) -> list:
    """(key, value) pairs of a flat spec (the writer's input)."""
    return [("", dataclasses.asdict(spec))]


def _write_ppf(spec: PPFSpec, section: str) -> list:
    out = [("", {"convention": spec.convention})]
    out += [(f"[[{section}.filters]]", dataclasses.asdict(f)) for f in spec.filters]
    return out


# -- the registry ------------------------------------------------------------------------
@dataclass(frozen=True)
class ControllerType:
    """One controller type: everything lvctrl needs to read, write, build and analyse it.

    Attributes
    ----------
    name : str
        The design file's ``type``.
    spec : type or None
        The spec dataclass a design holds (None: no parameters).
    sensors : tuple of str
        The axial sensor kinds it can use (``[sensor] kind``).
    lateral_sensors : tuple of str
        The lateral sensor kinds it can use as the ``[lateral.controller]`` (empty:
        not allowed there).
    single_loop : bool
        One sensor channel (margins, root locus, Nyquist apply).
    read, write : callable
        TOML table -> spec (``read(rest, source, section)``); spec -> list of
        ``(table header or "", {key: value})`` (``write(spec, section)``).
    build : callable
        ``build(spec, ctx: BuildContext)`` -> :class:`~lvctrl.design._realization.Realization` or None.
    """

    name: str
    spec: type | None
    sensors: tuple
    lateral_sensors: tuple
    single_loop: bool
    read: Callable
    write: Callable
    build: Callable


#: Sensor kinds and the plant output each reads ("state": full-state feedback, no output).
SENSORS = {
    # the payload's acceleration relative to the vehicle's centre of mass (the vibration:
    # no accelerometer measures it; what the thesis's loops feed back)
    "payload_accel": "a_payload_m_s2",
    # the physical accelerometer on the payload: its specific force, the quasi-static
    # thrust acceleration (1-3 g) in it; use it with a washout (``[sensor] washout_hz``)
    "payload_accel_meas": "payload_accel_meas_m_s2",
    "stroke": "stroke_m",
    "payload_position": "x_payload_m",
    # any plant output, named by ``[sensor] output_name`` (an N-DoF vehicle's ``a_deck_m_s2``,
    # ``x_inert2_m``, ...: the names of ``vehicle.axial_layout.output_names``)
    "output": "",
    "state": None,
}
#: Lateral sensor kinds and the lateral plant output each reads.
LATERAL_SENSORS = {
    "rocking": "rocking_rad",
    "rocking_rate": "rocking_rate_rad_s",
    "payload_top": "payload_top_m",
    "state": None,
}
#: The kinds that read one plant output (what an output-feedback controller can use).
_SENSING = tuple(k for k, out in SENSORS.items() if out is not None)
_LATERAL_SENSING = tuple(k for k, out in LATERAL_SENSORS.items() if out is not None)

CONTROLLER_TYPES: dict[str, ControllerType] = {t.name: t for t in (
    ControllerType("none", None, tuple(SENSORS),
                   lateral_sensors=(), single_loop=False, read=_read_none, write=lambda s, sec: [],
                   build=lambda spec, ctx: None),
    ControllerType("pid", PIDSpec, _SENSING, lateral_sensors=_LATERAL_SENSING, single_loop=True,
                   read=_read_dataclass(PIDSpec), write=_fields,
                   build=lambda spec, ctx: pid_realization(spec, ctx.sensor_output)),
    ControllerType("ppf", PPFSpec, ("stroke", "payload_position"),
                   lateral_sensors=_LATERAL_SENSING, single_loop=True,
                   read=_read_ppf, write=_write_ppf,
                   build=lambda spec, ctx: ppf_realization(spec, ctx.ppf_scale(), ctx.sensor_output)),
    ControllerType("lqr", LQGSpec, ("state",), lateral_sensors=("state",), single_loop=False,
                   read=_read_dataclass(LQGSpec), write=_fields, build=_build_lqr),
    ControllerType("lqg", LQGSpec, _SENSING, lateral_sensors=_LATERAL_SENSING, single_loop=True,
                   read=_read_lqg, write=_fields,
                   build=lambda spec, ctx: Realization.from_lti(
                       lqg_controller(ctx.plant(), spec, ctx.sensor_output))),
    ControllerType("statespace", StateSpaceSpec, _SENSING + ("state",),
                   lateral_sensors=_LATERAL_SENSING + ("state",), single_loop=False,
                   read=_read_statespace, write=_write_statespace,
                   build=lambda spec, ctx: spec.realization()),
)}


def controller_type(name: str) -> ControllerType:
    """The registry entry ``name``; a ``ValueError`` names the allowed types.

    Parameters
    ----------
    name : str
        A registered controller type (``none``, ``pid``, ``ppf``, ``lqr``, ``lqg``, ``statespace``).

    Returns
    -------
    ControllerType
        Its reader, writer and builder.
    """
    require(name in CONTROLLER_TYPES, "controller type", name, ", ".join(CONTROLLER_TYPES))
    return CONTROLLER_TYPES[name]
