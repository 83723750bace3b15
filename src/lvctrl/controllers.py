r"""Controllers of a design as python-control systems, and the closed loop.

Every controller is a ``control.StateSpace`` from the design's sensor signal (a
plant output name) to ``actuator_n``, the force pushing Payload away from
Inert.  Closing the loop uses ``control.interconnect`` on those names.

* **PID** (negative feedback, realisable derivative, optionally leaky integral):
  :math:`K(s) = -\left(k_p + \frac{k_i}{s + \omega_l} + k_d\,\frac{s\,\omega_f}{s + \omega_f}\right)`.
* **PPF** (Goh & Caughey; thesis Eq. 21): filters
  :math:`\ddot\eta_i + 2\zeta_i\omega_i\dot\eta_i + \omega_i^2\eta_i = \omega_i^2 y`
  and force :math:`u = \sigma\,k_{IP}\sum_i g_i \eta_i`, :math:`\sigma = +1` (physical,
  positive position feedback) or :math:`-1` (``sscont3ppf``'s ``Bc < 0``).  The
  normalised gain is the DC loop gain
  :math:`\gamma = \sigma k_{IP} \sum_i g_i \, G_{yu}(0)`; the closed loop is
  statically stable only while :math:`\gamma < 1`.
* **LQR**: ``control.lqr`` on :math:`\int z^T W z + w_u u^2\,dt` with
  :math:`z = (a_P, a_1, x_P - x_I)` from the plant's own output rows, full state
  measured.
* **LQG**: that LQR gain on the estimate of ``control.lqe`` (process noise into the
  motor and aero channels, the chosen sensor with white noise):
  :math:`\dot{\hat x} = (A - BK - LC + LDK)\hat x + L y`, :math:`u = -K\hat x`.
  python-control's ``lqe`` does not take the cross-covariance that a sensor
  with direct feed-through of the disturbances has; it is folded into the
  sensor noise (:math:`R_N + D_w Q_N D_w^T`), which makes the filter
  conservative, not wrong.
"""

from __future__ import annotations

import control
import numpy as np

from .designs import Design, LQGSpec, PIDSpec, PPFSpec, resolve_design
from .plant import STATES, plant_at
from .structure import INPUTS, isolator_stiffness_damping

__all__ = [
    "design_plant", "build_controller", "closed_loop", "loop_transfer", "pid_controller",
    "ppf_controller", "lqr_gain", "lqg_controller", "ppf_normalised_gain", "listing_closed_loop",
    "place_ppf", "DISTURBANCES", "close_loop", "lateral_design_plant", "build_lateral_controller",
    "lateral_closed_loop", "ring_force_per_rad",
]

#: Plant inputs that are disturbances (everything but the actuator).
DISTURBANCES = tuple(i for i in INPUTS if i != "actuator_n")


def design_plant(design: Design, t: float | None = None, vehicle=None) -> control.StateSpace:
    """The frozen plant with the design's isolator, at ``t`` (default: the design instant)."""
    t = design.design_time_s if t is None else t
    return plant_at(t, isolator_hz=design.isolator.freq_hz,
                    damping_ratio=design.isolator.damping_ratio, vehicle=vehicle)


def _isolator_stiffness(design: Design) -> float:
    from .vehicle import load_vehicle

    m_p = load_vehicle().payload.component_kg
    return isolator_stiffness_damping(design.isolator.freq_hz, 0.0, m_p)[0]


def pid_controller(spec: PIDSpec, sensor_output: str) -> control.StateSpace:
    """PID with a first-order derivative filter, negative feedback, as a StateSpace.

    States: the integral of y (only if ``ki > 0``) and the derivative filter
    (only if ``kd > 0``): ``s w_f / (s + w_f) = w_f - w_f^2 / (s + w_f)``.
    """
    wf = 2 * np.pi * spec.derivative_filter_hz
    a, b, c, names = [], [], [], []
    if spec.ki > 0:
        a.append(-2 * np.pi * spec.integrator_leak_hz), b.append(1.0), c.append(-spec.ki)
        names.append("pid_integral")
    if spec.kd > 0:
        a.append(-wf), b.append(1.0), c.append(spec.kd * wf**2), names.append("pid_derivative")
    d = -(spec.kp + spec.kd * wf)
    return control.ss(np.diag(a) if a else np.zeros((0, 0)), np.array(b)[:, None] if b else
                      np.zeros((0, 1)), np.array(c)[None, :] if c else np.zeros((1, 0)), [[d]],
                      inputs=[sensor_output], outputs=["actuator_n"], states=names or None,
                      name="pid")


def ppf_controller(spec: PPFSpec, k_ip_n_m: float, sensor_output: str) -> control.StateSpace:
    """The sum of second-order PPF filters, force out, as one StateSpace.

    States are the filter coordinates then their rates (the listing's layout).
    """
    w = np.array([2 * np.pi * f.freq_hz for f in spec.filters])
    z = np.array([f.damping_ratio for f in spec.filters])
    g = np.array([f.gain for f in spec.filters])
    n = w.size
    sign = -1.0 if spec.convention == "sscont3ppf" else 1.0
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-np.diag(w**2), -np.diag(2 * z * w)]])
    b = np.concatenate([np.zeros(n), w**2])[:, None]
    c = sign * k_ip_n_m * np.concatenate([g, np.zeros(n)])[None, :]
    return control.ss(a, b, c, [[0.0]], inputs=[sensor_output], outputs=["actuator_n"],
                      states=[f"eta{i}" for i in range(n)] + [f"eta{i}_dot" for i in range(n)],
                      name="ppf")


#: LQR performance outputs (payload and sub-component accelerations, stroke or
#: rocking angle) of the axial and the lateral plant.
_PERFORMANCE = {"axial": ("a_payload_m_s2", "a_sub_m_s2", "stroke_m"),
                "lateral": ("ay_payload_m_s2", "ay_sub_m_s2", "rocking_rad")}


def _performance(plant: control.StateSpace):
    axis = "lateral" if "rocking_rad" in plant.output_labels else "axial"
    rows = [plant.output_labels.index(n) for n in _PERFORMANCE[axis]]
    u = plant.input_labels.index("actuator_n")
    return plant.C[rows], plant.D[rows][:, [u]], plant.B[:, [u]]


def lqr_gain(plant: control.StateSpace, spec: LQGSpec) -> np.ndarray:
    """``control.lqr`` gain K (1 x n) for the design's weights on this plant."""
    cz, dz, bu = _performance(plant)
    w = np.diag([spec.w_payload_accel, spec.w_sub_accel, spec.w_stroke])
    q = cz.T @ w @ cz
    q = 0.5 * (q + q.T)  # exactly symmetric for the Riccati solver
    r = dz.T @ w @ dz + spec.w_force
    nn = cz.T @ w @ dz
    k, _, _ = _riccati(control.lqr, plant.A, bu, q, r, nn)
    return np.atleast_2d(k)


def _riccati(solver, *args):
    """Call ``control.lqr``/``control.lqe``; if slycot reports an inaccurate solution
    (poor scaling), solve again with scipy's Riccati solver."""
    try:
        return solver(*args)
    except Exception as err:  # slycot raises SlycotResultWarning as an exception here
        if "slycot" not in type(err).__module__.lower():
            raise
        return solver(*args, method="scipy")


def lqg_controller(plant: control.StateSpace, spec: LQGSpec, sensor_output: str,
                   gain: np.ndarray | None = None) -> control.StateSpace:
    """LQR gain on a ``control.lqe`` estimate from one sensor."""
    k = lqr_gain(plant, spec) if gain is None else gain
    row = plant.output_labels.index(sensor_output)
    u = plant.input_labels.index("actuator_n")
    dist = [plant.input_labels.index(n) for n in ("motor_noise_n", "aero_noise_n")]
    c = plant.C[[row]]
    d_u = plant.D[[row]][:, [u]]
    d_w = plant.D[[row]][:, dist]
    qn = np.diag([spec.motor_noise_psd, spec.aero_noise_psd])
    rn = np.atleast_2d(spec.sensor_noise_psd) + d_w @ qn @ d_w.T
    g = plant.B[:, dist]
    qx = g @ qn @ g.T
    qx = 0.5 * (qx + qx.T)  # exactly symmetric for the Riccati solver
    ell, _, _ = _riccati(control.lqe, plant.A, np.eye(plant.nstates), c, qx, rn)
    bu = plant.B[:, [u]]
    a_c = plant.A - bu @ k - ell @ c + ell @ d_u @ k
    return control.ss(a_c, ell, -k, [[0.0]], inputs=[sensor_output], outputs=["actuator_n"],
                      name="lqg")


def _make_controller(ctype: str, spec, sensor: str | None, *, ppf_stiffness, plant, states):
    """A controller of type ``ctype`` from its spec: the dispatch the axial and the
    lateral loop share.  ``ppf_stiffness()`` scales a PPF's gains, ``plant()`` is the
    frozen plant LQR/LQG are designed on, ``states`` its state names (LQR's inputs)."""
    if ctype == "none":
        return None
    if ctype == "pid":
        return pid_controller(spec, sensor)
    if ctype == "ppf":
        return ppf_controller(spec, ppf_stiffness(), sensor)
    if ctype == "lqr":
        return control.ss([], [], [], -lqr_gain(plant(), spec), inputs=list(states),
                          outputs=["actuator_n"], name="lqr")
    return lqg_controller(plant(), spec, sensor)


def build_controller(design: Design, plant: control.StateSpace | None = None):
    """The design's controller as a StateSpace (None for a passive design).

    LQR/LQG gains are computed on ``plant`` (default: the design-instant plant)
    and then kept fixed, as they would be in flight.
    """
    design = resolve_design(design)
    return _make_controller(
        design.controller_type, design.controller, design.sensor.output,
        ppf_stiffness=lambda: _isolator_stiffness(design),
        plant=lambda: design_plant(design) if plant is None else plant, states=STATES)


def closed_loop(design: Design, t: float | None = None, *, controller=None,
                vehicle=None) -> control.StateSpace:
    """Plant at ``t`` with the design's controller (designed at the design instant).

    Inputs: the four disturbances; outputs: every plant output and ``actuator_n``.
    Closed with ``control.feedback(plant, K, sign=+1)`` on the named sensor and
    actuator channels (``u = K y``); ``feedback`` solves the algebraic loop that an
    acceleration sensor's feed-through and a PID's proportional path make.
    """
    design = resolve_design(design)
    plant = design_plant(design, t, vehicle)
    ctrl = build_controller(design) if controller is None else controller
    return close_loop(plant, ctrl, name=f"{design.name}_closed")


def close_loop(plant: control.StateSpace, ctrl, *, name: str) -> control.StateSpace:
    """``plant`` (axial or lateral, input ``actuator_n``) closed by ``ctrl`` (or open if None).

    Inputs: the plant's other inputs; outputs: the plant's outputs and ``actuator_n``.
    """
    inputs = list(plant.input_labels)
    n_out = plant.noutputs
    u_col = inputs.index("actuator_n")
    # the plant with its actuator input passed through as an extra output
    aug = control.ss(plant.A, plant.B, np.vstack([plant.C, np.zeros((1, plant.nstates))]),
                     np.vstack([plant.D, np.eye(len(inputs))[[u_col]]]),
                     states=list(plant.state_labels), inputs=inputs,
                     outputs=list(plant.output_labels) + ["actuator_n"], name="plant")
    if ctrl is None:
        closed = aug
    else:
        rows = [aug.output_labels.index(n) for n in ctrl.input_labels]
        b = np.zeros((ctrl.nstates, n_out + 1))
        b[:, rows] = ctrl.B
        c = np.zeros((len(inputs), ctrl.nstates))
        c[u_col] = ctrl.C[0]
        d = np.zeros((len(inputs), n_out + 1))
        d[u_col, rows] = ctrl.D[0]
        k_emb = control.ss(ctrl.A, b, c, d, inputs=list(aug.output_labels),
                           outputs=list(aug.input_labels), name=ctrl.name)
        closed = control.feedback(aug, k_emb, sign=+1)
        closed = control.ss(closed.A, closed.B, closed.C, closed.D,
                            states=list(plant.state_labels) + [f"{ctrl.name}.{s}" for s in
                                                               ctrl.state_labels],
                            inputs=list(aug.input_labels), outputs=list(aug.output_labels))
    keep = [i for i, n in enumerate(inputs) if n != "actuator_n"]
    sub = closed[:, keep]
    return control.ss(sub.A, sub.B, sub.C, sub.D, states=list(closed.state_labels),
                      inputs=[inputs[i] for i in keep], outputs=list(closed.output_labels),
                      name=name)


def lateral_design_plant(design: Design, t: float | None = None, vehicle=None) -> control.StateSpace:
    """The frozen lateral plant with the design's isolator ring, at ``t`` (default: design instant)."""
    t = design.design_time_s if t is None else t
    return plant_at(t, isolator_hz=design.isolator.freq_hz,
                    damping_ratio=design.isolator.damping_ratio, vehicle=vehicle, axis="lateral")


def ring_force_per_rad(design: Design, vehicle=None) -> float:
    """``K_rot / (2 r)``: the differential force (N) whose couple equals the ring's
    restoring torque per radian; the scale of a lateral PPF gain."""
    from .lateral import lateral_chain

    chain = lateral_chain(design.design_time_s, isolator_hz=design.isolator.freq_hz,
                          damping_ratio=design.isolator.damping_ratio, vehicle=vehicle)
    return float(chain.stiffness_n_m[2] / chain.forcing[3, 3])


def build_lateral_controller(design: Design, plant: control.StateSpace | None = None, vehicle=None):
    """The design's ``[lateral]`` controller (None without one), on the differential actuators."""
    from .lateral import LATERAL_STATES

    design = resolve_design(design)
    lat = design.lateral
    if lat is None:
        return None
    ctrl = _make_controller(
        lat.controller_type, lat.controller, lat.output,
        ppf_stiffness=lambda: ring_force_per_rad(design, vehicle),
        plant=lambda: lateral_design_plant(design, vehicle=vehicle) if plant is None else plant,
        states=LATERAL_STATES)
    return control.ss(ctrl.A, ctrl.B, ctrl.C, ctrl.D, inputs=list(ctrl.input_labels),
                      outputs=["actuator_n"], states=list(ctrl.state_labels) or None,
                      name=f"lateral_{ctrl.name}")


def lateral_closed_loop(design: Design, t: float | None = None, *, controller=None,
                        vehicle=None) -> control.StateSpace:
    """The lateral plant at ``t`` closed by the design's lateral controller (open if none)."""
    design = resolve_design(design)
    plant = lateral_design_plant(design, t, vehicle)
    ctrl = build_lateral_controller(design, vehicle=vehicle) if controller is None else controller
    return close_loop(plant, ctrl, name=f"{design.name}_lateral_closed")


def loop_transfer(design: Design, t: float | None = None, *, controller=None,
                  vehicle=None) -> control.StateSpace:
    """Loop transfer L = -K G_yu in python-control's negative-feedback convention.

    The closed loop is ``feedback(G, K, sign=+1)`` for ``u = K y``, i.e. the
    characteristic equation ``1 + L = 0``; margins and root locus use L.
    Single-sensor designs only (not LQR).
    """
    design = resolve_design(design)
    if design.controller_type in ("none", "lqr"):
        raise ValueError(
            f"design {design.name!r} ({design.controller_type}) has no single-channel loop; "
            "allowed: pid, ppf, lqg"
        )
    plant = design_plant(design, t, vehicle)
    ctrl = build_controller(design) if controller is None else controller
    g_yu = plant[plant.output_labels.index(design.sensor.output), INPUTS.index("actuator_n")]
    return -control.series(g_yu, control.ss(ctrl.A, ctrl.B, ctrl.C, ctrl.D))


def ppf_normalised_gain(design: Design) -> float:
    r"""DC loop gain :math:`\gamma = K(0) G_{yu}(0)` of a PPF design (static stability: < 1)."""
    design = resolve_design(design) if not isinstance(design, Design) else design
    ctrl = ppf_controller(design.controller, _isolator_stiffness(design), design.sensor.output)
    plant = design_plant(design)
    g0 = control.dcgain(plant[plant.output_labels.index(design.sensor.output),
                              INPUTS.index("actuator_n")])
    return float(np.real(control.dcgain(ctrl)) * np.real(g0))


def listing_closed_loop(design: Design) -> control.StateSpace:
    """A PPF design closed on ``sscont3ppf``'s own plant, as the listing does.

    The listing's single gain G becomes the filters' gains (``Cc = [g_1 g_2 g_3 0 0 0]``
    with input 5 scaled by ``(2 pi f)^2``); positive feedback from output 3 into input 5.
    """
    from .reference import sscont3ppf_matrices

    design = resolve_design(design)
    if design.controller_type != "ppf" or design.controller.convention != "sscont3ppf":
        raise ValueError(f"design {design.name!r} is not a PPF in the sscont3ppf convention")
    lm = sscont3ppf_matrices(design.isolator.freq_hz)
    spec = design.controller
    b5 = lm.B[:, [4]] / lm.gain  # the listing's input 5 per unit G
    sys = control.ss(lm.A, np.hstack([lm.B[:, :4], b5]), np.eye(8), np.zeros((8, 5)),
                     inputs=5, outputs=8, name="sys")
    w = np.array([2 * np.pi * f.freq_hz for f in spec.filters])
    n = w.size
    ac = np.block([[np.zeros((n, n)), np.eye(n)],
                   [-np.diag(w**2), -np.diag(2 * np.array([f.damping_ratio for f in spec.filters]) * w)]])
    bc = -np.concatenate([np.zeros(n), w**2])[:, None]
    cc = np.concatenate([[f.gain for f in spec.filters], np.zeros(n)])[None, :]
    cntrl = control.ss(ac, bc, cc, 0.0, inputs=["y_ppf"], outputs=["u_ppf"], name="cntrl")
    closed = control.interconnect(
        [sys, cntrl], connections=[["cntrl.y_ppf", "sys.y[2]"], ["sys.u[4]", "cntrl.u_ppf"]],
        inplist=[f"sys.u[{i}]" for i in range(5)], outlist=[f"sys.y[{i}]" for i in range(8)],
        name="sysfeed",
    )
    return control.ss(closed)


def place_ppf(design: Design, modes=("isolator",), *, gain: float = 0.1,
              damping_ratio: float = 0.1, convention: str = "physical") -> PPFSpec:
    """PPF filters tuned to named modes of the design's frozen plant.

    One filter per label in ``modes`` (``lv1``, ``lv2``, ``isolator``, ``sub``),
    at that mode's natural frequency at the design instant, each with the given
    normalised ``gain`` and ``damping_ratio``.
    """
    from .modes import MODE_LABELS, modes as mode_history

    design = resolve_design(design)
    bad = [m for m in modes if m not in MODE_LABELS]
    if bad:
        raise ValueError(f"modes: got {bad[0]!r}; allowed: {', '.join(MODE_LABELS)}")
    hist = mode_history([design.design_time_s], isolator_hz=design.isolator.freq_hz,
                        damping_ratio=design.isolator.damping_ratio)
    from .designs import PPFFilter

    return PPFSpec(filters=tuple(PPFFilter(freq_hz=float(hist[m][0]), damping_ratio=damping_ratio,
                                           gain=gain) for m in modes), convention=convention)
