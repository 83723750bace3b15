r"""Verify a design on the full nonlinear, time-varying flight.

Method
------
The ascent (:func:`lvctrl.fly`) gives thrust, drag, density and Mach at every
instant; the masses come from :func:`lvctrl.component_masses`.  The vibration
model (:mod:`lvctrl.simulate`) is linear between noise samples, so over each
1/400 s hold it is advanced by the exact zero-order-hold transition

.. math::

    z_{k+1} = \Phi z_k + \Gamma u_k, \qquad
    \begin{bmatrix}\Phi & \Gamma\\ 0 & I\end{bmatrix}
    = \exp\!\left(\begin{bmatrix}A & B\\ 0 & 0\end{bmatrix} T_s\right),

one small matrix-vector product per sample.  The records are taken at the
middle of each hold (exact half-step transition), like the shaped noise.

**What is exact.** For frozen coefficients the result is the exact response to
the held noise, the held thrust and drag and the 50 Hz resonant burn (an
oscillator state): no integration error at all, whatever the frequency.

**Where it approximates.** (1) The coefficients — component masses, the motor
scale ``100 T / 1.65e6`` and Eq. 19's aero scale — are frozen over blocks of
samples and refreshed whenever any of them has moved by ``refresh_tol``
(default 1 %) or ``max_block_s`` (0.25 s) has passed; within a block they take their
mid-block value.  (2) Thrust and drag are held at their mid-sample values.
(3) With a force limit, saturation is decided at the start of each sample and
the saturated force held over it (a 400 Hz sampled limiter).  (4) The
vibration forces' effect on the trajectory (cm/s, see
:mod:`lvctrl.environment`) is left out unless ``coupled=True``.
``tests/test_verify.py`` measures (1)-(2) against ``solve_ivp`` (DOP853,
rtol 1e-10) of the same equations with continuously varying coefficients.

**Refreshes are adiabatic.**  When the frozen coefficients are refreshed the
state is moved by the change of the closed-loop equilibrium under the current
thrust and drag (:func:`_equilibrium`), as it moves smoothly in the
continuously varying system; without that, each refresh would be a small
step in the static deflection and ring the lightly damped modes.

**Mass steps.** At a separation the new Lower and Upper (the next stage) start
where the Inert was and all positions are re-expressed relative to the new
centre of mass (:func:`lvctrl.simulate.stage_change_map`); a jettison only
re-centres.  A span that starts after lift-off starts from the quasi-static
deflection under the thrust and drag at its start; a span from 0 starts at
rest, as the thesis's Simulink integrators do (the ignition transient).
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import scipy.linalg

from .ascent import Flight, fly
from .designs import Design, IsolatorSpec, SensorSpec, ActuatorSpec, resolve_design
from .environment import couple, environment as make_environment
from .massprops import COMPONENTS, check_flight_time, component_masses
from .metrics import psd, rmsg, sliding_rms, spectrogram, transmission_ratio
from .simulate import RECORD, AugmentedModel, Coefficients, stage_change_map, static_state
from .vehicle import Vehicle, load_vehicle

__all__ = ["verify", "VerificationResult", "DivergenceError", "simulate_design", "baseline_design",
           "SimulationRecord"]


class DivergenceError(RuntimeError):
    """Raised by :func:`simulate_design` with ``on_divergence="raise"``."""

    def __init__(self, design: str, t_s: float, detail: str):
        self.t_s = t_s
        super().__init__(f"design {design!r} diverged at t = {t_s:.4f} s ({detail})")


def baseline_design(vehicle: Vehicle | None = None) -> Design:
    """The thesis baseline: the vehicle's hard mount, passive."""
    veh = load_vehicle() if vehicle is None else vehicle
    return Design(name="baseline", description="hard mount", design_time_s=27.0,
                  isolator=IsolatorSpec(veh.isolator.baseline_freq_hz, veh.isolator.damping_ratio),
                  sensor=SensorSpec("payload_accel"), actuator=ActuatorSpec(),
                  controller_type="none", controller=None, source="<baseline>")


@dataclass(frozen=True, eq=False)
class SimulationRecord:
    """What one time-domain run records (arrays over the samples that ran)."""

    t_s: np.ndarray
    record: np.ndarray         # (n, len(RECORD))
    saturated: np.ndarray      # (n,) bool
    diverged_at_s: float | None
    n_blocks: int

    def __getitem__(self, name: str) -> np.ndarray:
        return self.record[:, RECORD.index(name)]


def _span(span_s, veh: Vehicle, ts: float) -> tuple[int, int]:
    try:
        t0, t1 = (float(v) for v in span_s)
    except (TypeError, ValueError):
        raise ValueError(f"span_s must be (start, end) in s, got {span_s!r}") from None
    check_flight_time("span_s start", t0, veh)
    check_flight_time("span_s end", t1, veh)
    if t1 <= t0:
        raise ValueError(f"span_s = {span_s!r}: the end must come after the start")
    k0, k1 = int(round(t0 / ts)), int(round(t1 / ts))
    if abs(k0 * ts - t0) > 1e-9 or abs(k1 * ts - t1) > 1e-9:
        raise ValueError(f"span_s = {span_s!r} must lie on the {ts:g} s noise sample grid")
    return k0, k1


def _draws(k0: int, k1: int, seed, white_noise) -> np.ndarray:
    n = k1 - k0
    if white_noise is not None:
        w = np.asarray(white_noise, dtype=float)
        if w.ndim != 2 or w.shape[1] != 2 or w.shape[0] < n or not np.all(np.isfinite(w)):
            raise ValueError(
                f"white_noise must be finite with shape (n_samples >= {n}, 2) for the span, "
                f"got {w.shape}"
            )
        return w[:n]
    if isinstance(seed, np.random.Generator):
        rng = seed
        return rng.standard_normal((n, 2))
    rng = np.random.default_rng(seed)
    # the draw for sample k is the same whatever span it is simulated in
    return rng.standard_normal((k1, 2))[k0:]


def _zoh(a: np.ndarray, b: np.ndarray, ts: float):
    """Exact held-input transitions over half a sample and a whole one.

    One matrix exponential over ``ts / 2``; the whole step is its square:
    ``Phi = Phi_h^2``, ``Gamma = Gamma_h + Phi_h Gamma_h``.
    """
    n, m = b.shape
    big = np.zeros((n + m, n + m))
    big[:n, :n], big[:n, n:] = a, b
    e = scipy.linalg.expm(big * (0.5 * ts))
    phi_h, gam_h = e[:n, :n], e[:n, n:]
    return phi_h @ phi_h, gam_h + phi_h @ gam_h, phi_h, gam_h


def _blocks(masses, stage, fairing_on, res_on, s_m, s_a, tol, max_len, scale_tol=None):
    """Start indices of coefficient blocks on the sample grid, and which starts are mass steps.

    A block ends before the first sample where a mass step or a resonant-burn
    switch happens, where any mass or force scale has moved by ``tol``
    (relative; the scales against 1e-3 of their span maximum when near zero), or
    after ``max_len`` samples.
    """
    scale_tol = tol if scale_tol is None else scale_tol
    n = masses.shape[0]
    floor_m = 1e-3 * max(np.max(np.abs(s_m)), 1e-300)
    floor_a = 1e-3 * max(np.max(np.abs(s_a)), 1e-300)
    change = np.zeros(n, dtype=bool)
    change[1:] = (stage[1:] != stage[:-1]) | (fairing_on[1:] != fairing_on[:-1])
    switch = np.zeros(n, dtype=bool)
    switch[1:] = change[1:] | (res_on[1:] != res_on[:-1])
    starts, steps = [], []
    b = 0
    while b < n:
        starts.append(b)
        steps.append(bool(change[b]))
        e = min(n, b + max_len)
        w = slice(b + 1, e)
        bad = switch[w].copy()
        bad |= np.max(np.abs(masses[w] - masses[b]) / masses[b], axis=1) > tol
        bad |= np.abs(s_m[w] - s_m[b]) > scale_tol * max(abs(s_m[b]), floor_m)
        bad |= np.abs(s_a[w] - s_a[b]) > scale_tol * max(abs(s_a[b]), floor_a)
        k = int(np.argmax(bad)) if np.any(bad) else None
        b = b + 1 + k if k is not None else e
    return starts, steps


def _equilibrium(mats: dict, u: np.ndarray) -> np.ndarray:
    """Closed-loop equilibrium ``-A^-1 B (0, 0, T, D)`` for the held thrust and drag."""
    rhs = -mats["B"][:, 2:] @ u[2:]
    try:
        return np.linalg.solve(mats["A"], rhs)
    except np.linalg.LinAlgError:  # a pure integrator: any equilibrium will do
        return np.linalg.lstsq(mats["A"], rhs, rcond=None)[0]


def _initial_static(model: AugmentedModel, flight: Flight, t0: float) -> np.ndarray:
    """Quasi-static start at exactly ``t0``: masses, thrust and drag there."""
    m = component_masses(t0, flight.vehicle)
    coef = Coefficients(t_s=t0, masses_kg=m.as_array(), stage_index=int(m.stage_index),
                        motor_scale=0.0, aero_scale=0.0, resonant_on=False)
    return static_state(model, coef, float(flight.thrust_n(t0)), float(flight.drag_n(t0)))


def simulate_design(
    design: Design, flight: Flight, draws: np.ndarray, t0: float, *,
    refresh_tol: float = 1e-2, max_block_s: float = 0.25, scale_tol: float | None = None,
    vibes=None,
    divergence_m: float = 10.0, on_divergence: str = "stop",
) -> SimulationRecord:
    """Run one design over ``len(draws)`` samples from ``t0`` (s); see the module notes."""
    veh = flight.vehicle
    env = veh.environment
    ts = env.sample_time_s
    n = draws.shape[0]
    model = AugmentedModel(design, veh)
    t = t0 + ts * np.arange(n)
    mid = t + 0.5 * ts
    flight_t = np.minimum(mid, flight.t_end_s)
    thrust = flight.thrust_n(flight_t)
    drag = flight.drag_n(flight_t)
    cm = component_masses(mid, veh)
    masses = cm.as_array()
    stage = cm.stage_index
    fairing_on = mid < veh.fairing.jettison_s
    res_on = mid < env.resonant_burn_end_s
    s_m = env.motor_gain * thrust / env.motor_thrust_ref_n
    s_a = flight.aero_scale(flight_t)
    scale = np.sqrt(np.array([env.motor_covariance, env.aero_covariance]) / ts)
    u_all = np.column_stack([draws * scale, thrust, drag])
    starts, steps = _blocks(masses, stage, fairing_on, res_on, s_m, s_a, refresh_tol,
                            max(1, int(round(max_block_s / ts))), scale_tol)
    ends = starts[1:] + [n]
    rec = np.empty((n, len(RECORD)))
    sat = np.zeros(n, dtype=bool)
    limit = model.limit
    z = None
    diverged = None
    done = 0
    for b, e, is_step in zip(starts, ends, steps):
        km = (b + e - 1) // 2
        coef = Coefficients(t_s=float(mid[km]), masses_kg=masses[km], stage_index=int(stage[km]),
                            motor_scale=float(s_m[km]), aero_scale=float(s_a[km]),
                            resonant_on=bool(res_on[km]))
        mats = model.matrices(coef)
        if z is None:
            if t0 > 0.0:
                z = _initial_static(model, flight, t0)
            else:
                z = np.zeros(model.n)
            if res_on[0]:
                z[model.idx["res"]] = model.resonant_state(t0)
        elif is_step:
            q, v = stage_change_map(masses[b - 1], masses[b], int(stage[b - 1]), int(stage[b]),
                                    z[:4], z[4:8])
            z = z.copy()
            z[:4], z[4:8] = q, v
        else:
            # adiabatic refresh: move the state with the equilibrium under the current
            # thrust and drag, as the continuously varying system does, instead of
            # letting the jump in coefficients ring the lightly damped modes
            z = z + _equilibrium(mats, u_all[b]) - _equilibrium(prev, u_all[b])
        prev = mats
        phi, gam, phi_h, gam_h = _zoh(mats["A"], mats["B"], ts)
        u = u_all[b:e]
        gu = u @ gam.T
        zs = np.empty((e - b, model.n))
        if limit is None:
            for j in range(e - b):
                zs[j] = z
                z = phi @ z + gu[j]
        else:
            phi_s, gam_s, phi_hs, gam_hs = _zoh(mats["A_sat"], mats["B_sat"], ts)
            lz, lu = mats["Lz"], u @ mats["Lu"]
            for j in range(e - b):
                zs[j] = z
                ua = lz @ z + lu[j]
                if abs(ua) > limit:
                    sat[b + j] = True
                    z = phi_s @ z + gam_s @ np.append(u[j], np.copysign(limit, ua))
                else:
                    z = phi @ z + gu[j]
        zm = zs @ phi_h.T + u @ gam_h.T
        rec[b:e] = zm @ mats["Cr"].T + u @ mats["Dr"].T
        if limit is not None and np.any(sat[b:e]):
            js = np.nonzero(sat[b:e])[0]
            ua = np.copysign(limit, zs[js] @ mats["Lz"] + u[js] @ mats["Lu"])
            u5 = np.column_stack([u[js], ua])
            zms = zs[js] @ phi_hs.T + u5 @ gam_hs.T
            rec[b + js] = zms @ mats["Cr_sat"].T + u5 @ mats["Dr_sat"].T
        bad = ~np.all(np.isfinite(zs[:, :4]), axis=1) | (np.max(np.abs(zs[:, :4]), axis=1)
                                                          > divergence_m)
        if np.any(bad) or not np.all(np.isfinite(z)):
            j = int(np.argmax(bad)) if np.any(bad) else e - b - 1
            diverged = float(t[b + j])
            done = b + j
            if on_divergence == "raise":
                raise DivergenceError(design.name, diverged,
                                      f"a component's relative position passed {divergence_m:g} m")
            break
        done = e
    return SimulationRecord(t_s=mid[:done], record=rec[:done], saturated=sat[:done],
                            diverged_at_s=diverged, n_blocks=len(starts))


@dataclass(frozen=True, eq=False)
class VerificationResult:
    """A design verified on the flight, with the baseline on the same noise.

    The scalar fields are those of the JSON report; arrays are over the
    samples (mid-hold instants ``t_s``, 400 Hz).
    """

    design: str
    seed: object
    span_s: tuple
    payload_rms_g: float
    sub_rms_g: float
    baseline_payload_rms_g: float
    baseline_sub_rms_g: float
    peak_stroke_m: float
    actuator_rms_n: float
    actuator_peak_n: float
    actuator_power_rms_w: float
    saturated_fraction: float
    stable: bool
    diverged_at_s: float | None
    t_s: np.ndarray = field(repr=False)
    accel_g: dict = field(repr=False)        # relative, by component
    accel_abs_g: dict = field(repr=False)    # absolute specific force, by component
    stroke_m: np.ndarray = field(repr=False)
    actuator_n: np.ndarray = field(repr=False)
    power_w: np.ndarray = field(repr=False)
    baseline_accel_g: dict = field(repr=False)
    sample_rate_hz: float = 400.0
    events: tuple = ()

    @property
    def payload_change_vs_baseline_pct(self) -> float:
        return 100.0 * (self.payload_rms_g / self.baseline_payload_rms_g - 1.0)

    @property
    def sub_change_vs_baseline_pct(self) -> float:
        return 100.0 * (self.sub_rms_g / self.baseline_sub_rms_g - 1.0)

    def psd(self, component: str = "payload", *, baseline: bool = False, nperseg: int = 1024):
        """Welch PSD (g^2/Hz) of a component's relative acceleration."""
        src = self.baseline_accel_g if baseline else self.accel_g
        return psd(src[component], self.sample_rate_hz, nperseg)

    def spectrogram(self, component: str = "payload", *, baseline: bool = False, nperseg: int = 256):
        """(f Hz, t s, Sxx g^2/Hz); t is flight time."""
        src = self.baseline_accel_g if baseline else self.accel_g
        f, tt, sxx = spectrogram(src[component], self.sample_rate_hz, nperseg)
        return f, tt + self.t_s[0] - 0.5 / self.sample_rate_hz, sxx

    def transmission_ratio(self, component: str = "payload", nperseg: int = 1024):
        """PSD ratio to the baseline on the same noise (thesis Figs 29, 31)."""
        return transmission_ratio(self.accel_g[component], self.baseline_accel_g[component],
                                  self.sample_rate_hz, nperseg)

    def sliding_rms(self, component: str = "payload", window_s: float = 1.0):
        """(flight time s, RMS g) over consecutive windows."""
        tt, r = sliding_rms(self.accel_g[component], self.sample_rate_hz, window_s)
        return tt + self.t_s[0] - 0.5 / self.sample_rate_hz, r

    def summary(self) -> dict:
        """The JSON fields."""
        return {
            "design": self.design, "seed": self.seed if not isinstance(self.seed, np.random.Generator)
            else "generator", "span_s": list(self.span_s),
            "payload_rms_g": self.payload_rms_g, "sub_rms_g": self.sub_rms_g,
            "baseline_payload_rms_g": self.baseline_payload_rms_g,
            "baseline_sub_rms_g": self.baseline_sub_rms_g,
            "payload_change_vs_baseline_pct": self.payload_change_vs_baseline_pct,
            "sub_change_vs_baseline_pct": self.sub_change_vs_baseline_pct,
            "peak_stroke_m": self.peak_stroke_m, "actuator_rms_n": self.actuator_rms_n,
            "actuator_peak_n": self.actuator_peak_n,
            "actuator_power_rms_w": self.actuator_power_rms_w,
            "saturated_fraction": self.saturated_fraction,
            "stable": self.stable, "diverged_at_s": self.diverged_at_s,
        }

    def to_json(self, path: str | Path) -> None:
        Path(path).write_text(json.dumps(self.summary(), indent=2) + "\n")

    def to_npz(self, path: str | Path) -> None:
        arrays = {"t_s": self.t_s, "stroke_m": self.stroke_m, "actuator_n": self.actuator_n,
                  "power_w": self.power_w}
        for c in COMPONENTS:
            arrays[f"a_{c}_g"] = self.accel_g[c]
            arrays[f"a_{c}_abs_g"] = self.accel_abs_g[c]
            arrays[f"baseline_a_{c}_g"] = self.baseline_accel_g[c]
        np.savez_compressed(path, **arrays)

    def to_csv(self, path: str | Path) -> None:
        cols = ["t_s"] + [f"a_{c}_g" for c in COMPONENTS] + [f"a_{c}_abs_g" for c in COMPONENTS] \
            + ["stroke_m", "actuator_n", "power_w"]
        data = np.column_stack([self.t_s] + [self.accel_g[c] for c in COMPONENTS]
                               + [self.accel_abs_g[c] for c in COMPONENTS]
                               + [self.stroke_m, self.actuator_n, self.power_w])
        with open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(cols)
            w.writerows([[f"{v:.9g}" for v in row] for row in data])

    def plot(self, directory: str | Path) -> list[Path]:
        """PSD, spectrogram, transmission-ratio and time-history figures; returns the paths."""
        from .plotting import plot_verification

        return plot_verification(self, directory)


def _g(rec: SimulationRecord, g0: float, kind: str) -> dict:
    suffix = "_m_s2" if kind == "rel" else "_abs_m_s2"
    return {c: rec[f"a_{c}{suffix}"] / g0 for c in COMPONENTS}


def verify(
    design: Design | str | Path,
    *,
    span_s: tuple[float, float] = (0.0, 90.0),
    seed=0,
    white_noise: np.ndarray | None = None,
    coupled: bool = False,
    refresh_tol: float = 1e-2,
    max_block_s: float = 0.25,
    vehicle: Vehicle | str | None = None,
) -> VerificationResult:
    """Fly ``design`` through the flight and measure what the payload sees.

    Parameters
    ----------
    design : Design or path
        A design file or a loaded design.
    span_s : (float, float)
        Start and end of the simulated window, s, on the 1/400 s grid.
    seed : int or numpy.random.Generator
        Noise seed (default 0).  With an int the draw of sample k is the same
        for any span; the same seed gives the same numbers.
    white_noise : ndarray, shape (n_samples, 2), optional
        Raw unit-variance draws for the span's samples, overriding ``seed``.
    coupled : bool
        Put the vibration forces into the ascent's speed equation ("Vibes").
    refresh_tol, max_block_s : float
        When the frozen coefficients are refreshed (see the module notes).
    vehicle : Vehicle or path, optional

    Returns
    -------
    VerificationResult
        With the baseline (hard mount) simulated on the same noise.  A design
        that diverges is reported with ``stable = False`` and ``diverged_at_s``;
        its records stop there (no NaN).
    """
    design = resolve_design(design)
    veh = load_vehicle(vehicle) if not isinstance(vehicle, Vehicle) else vehicle
    ts = veh.environment.sample_time_s
    k0, k1 = _span(span_s, veh, ts)
    t0 = k0 * ts
    draws = _draws(k0, k1, seed, white_noise)
    flight = fly(veh, t_end=min(k1 * ts + ts, np.nextafter(veh.end_s, 0)))
    vibes = None
    if coupled:
        env = make_environment(flight, span_s=(t0, k1 * ts), white_noise=draws)
        flight = fly(veh, t_end=flight.t_end_s, vibes=couple(flight, env), rtol=1e-8, atol=1e-6)
    kw = {"refresh_tol": refresh_tol, "max_block_s": max_block_s}
    rec = simulate_design(design, flight, draws, t0, **kw)
    base = simulate_design(baseline_design(veh), flight, draws, t0, **kw)
    g0 = veh.earth.g0_m_s2
    n = rec.t_s.size
    acc = _g(rec, g0, "rel")
    acc_abs = _g(rec, g0, "abs")
    bacc = {c: v[:n] for c, v in _g(base, g0, "rel").items()}
    stroke = rec["stroke_m"]
    force = rec["actuator_n"]
    power = force * rec["stroke_rate_m_s"]
    if n == 0:
        raise ValueError(f"design {design.name!r} diverged at the first sample")
    events = tuple((e.name, e.t_s) for e in flight.events() if t0 <= e.t_s <= k1 * ts)
    return VerificationResult(
        design=design.name, seed=seed if white_noise is None else "white_noise",
        span_s=(t0, k1 * ts),
        payload_rms_g=rmsg(acc["payload"]), sub_rms_g=rmsg(acc["sub"]),
        baseline_payload_rms_g=rmsg(bacc["payload"]), baseline_sub_rms_g=rmsg(bacc["sub"]),
        peak_stroke_m=float(np.max(np.abs(stroke))), actuator_rms_n=rmsg(force),
        actuator_peak_n=float(np.max(np.abs(force))), actuator_power_rms_w=rmsg(power),
        saturated_fraction=float(np.mean(rec.saturated)),
        stable=rec.diverged_at_s is None, diverged_at_s=rec.diverged_at_s,
        t_s=rec.t_s, accel_g=acc, accel_abs_g=acc_abs, stroke_m=stroke, actuator_n=force,
        power_w=power, baseline_accel_g=bacc, sample_rate_hz=1.0 / ts, events=events,
    )
