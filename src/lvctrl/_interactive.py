"""An interactive designer: every free number of a design on a control, the frozen loop's
views updated as it moves, the flight one click away (issue 24).

:class:`Designer` is the computation, usable without a screen: ``.set(**params)`` changes
numbers and recomputes :class:`DesignerViews` (the root locus with the closed-loop poles
labelled by mode, the Bode diagram with the margins on the band where the model holds, the
frozen RMS of payload, sub-component and actuator, the transmissibility, and the
closed loop's poles over the flight); ``.fly()`` verifies the current design on the full
flight (:func:`~lvctrl.sim._verification.verify.verify`, lateral included) and ``.save(path)`` writes its design file.
:meth:`Designer.widget` puts it on screen in Jupyter (ipywidgets, with ipympl's interactive
figures where installed): a slider for every parameter, a click on the root locus sets the
loop gain (as python-control's ``sisotool``), buttons that fly and save.

The parameters come from the design, not from code written per controller type: the
isolator's frequency and damping, the design instant, and every number of the controller's
spec (``lvctrl.design._registry.CONTROLLER_TYPES``; a PPF's filters as ``filter1_freq_hz``,
``filter1_gain`` ...), plus ``loop_gain``, a factor on the controller's output.  A loop gain
other than 1 is folded into the spec where the spec has gains (a PID's ``kp, ki, kd``, a
PPF's filter gains, a state-space controller's ``C, D``); an LQR/LQG's gains come from its
weights, so with a loop gain it is saved as the state-space controller it has become.

>>> from lvctrl.design._controllers import shipped_design
>>> d = with_parameters(shipped_design("pid_32hz"), kp=80.0)
>>> design_parameters(d)["kp"], design_parameters(d)["isolator_hz"]
(80.0, 32.0)
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ._blas import one_blas_thread
from ._provenance import content_hash
from .design._analysis import closed_loop_poles, frozen_rms, pole_table, stability_margins, transmissibility
from .design._controllers import build_controller, resolve_design, save_design
from .design._files import Design
from .design._frozen import loop_transfer
from .design._specs import StateSpaceSpec
from .errors import InputError
from .model._vehicle import resolve_vehicle

__all__ = ["Designer", "DesignerViews", "designer", "design_parameters", "with_parameters", "with_loop_gain"]

#: spec fields that are not design numbers (a digital controller's period)
NOT_TUNABLE = frozenset({"dt"})
#: the flight instants of the poles-over-the-flight view, s
FLIGHT_TIMES_S = tuple(np.linspace(0.0, 90.0, 19))
#: the root locus's gain multipliers (of the current loop)
LOCUS_GAINS = np.concatenate([[0.0], np.geomspace(1e-2, 1e2, 161)])


def _numeric(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _spec_numbers(spec, prefix: str = "") -> dict:
    """The spec's numbers by parameter name (tuples of dataclasses: ``filter1_freq_hz``)."""
    out = {}
    if spec is None or not dataclasses.is_dataclass(spec):
        return out
    for f in dataclasses.fields(spec):
        v = getattr(spec, f.name)
        if f.name in NOT_TUNABLE:
            continue
        if _numeric(v):
            out[prefix + f.name] = float(v)
        elif isinstance(v, tuple) and v and dataclasses.is_dataclass(v[0]):
            item = f.name[:-1] if f.name.endswith("s") else f.name
            for i, x in enumerate(v):
                out.update(_spec_numbers(x, f"{prefix}{item}{i + 1}_"))
    return out


def _spec_with(spec, values: dict, prefix: str = ""):
    changes = {}
    for f in dataclasses.fields(spec):
        v = getattr(spec, f.name)
        if f.name in NOT_TUNABLE:
            continue
        if _numeric(v) and prefix + f.name in values:
            changes[f.name] = float(values[prefix + f.name])
        elif isinstance(v, tuple) and v and dataclasses.is_dataclass(v[0]):
            item = f.name[:-1] if f.name.endswith("s") else f.name
            changes[f.name] = tuple(_spec_with(x, values, f"{prefix}{item}{i + 1}_") for i, x in enumerate(v))
    return dataclasses.replace(spec, **changes)


def design_parameters(design: Design) -> dict:
    """Every free number of ``design`` by name: ``isolator_hz``, ``isolator_damping``,
    ``design_time_s`` and the controller spec's numbers (module notes)."""
    out = {"isolator_hz": design.isolator.freq_hz, "isolator_damping": design.isolator.damping_ratio,
           "design_time_s": design.design_time_s}
    out.update(_spec_numbers(design.controller))
    return out


def with_parameters(design: Design, **params) -> Design:
    """``design`` with the named numbers (:func:`design_parameters`) changed; a ``ValueError``
    naming an unknown one, and the design's own checks on the values."""
    known = design_parameters(design)
    unknown = sorted(set(params) - set(known))
    if unknown:
        raise InputError(f"{unknown[0]}: got an unknown parameter; allowed: {', '.join(known)}")
    iso = dataclasses.replace(design.isolator, freq_hz=float(params.get("isolator_hz", design.isolator.freq_hz)),
                              damping_ratio=float(params.get("isolator_damping", design.isolator.damping_ratio)))
    ctrl = design.controller if design.controller is None else _spec_with(design.controller, params)
    return dataclasses.replace(design, isolator=iso, controller=ctrl,
                               design_time_s=float(params.get("design_time_s", design.design_time_s)))


def with_loop_gain(design: Design, k: float, vehicle=None) -> Design:
    """``design`` with its controller's output multiplied by ``k`` (module notes)."""
    k = float(k)
    if k == 1.0 or design.controller is None:
        return design
    spec = design.controller
    names = set(_spec_numbers(spec))
    if {"kp", "ki", "kd"} <= names:
        return dataclasses.replace(design, controller=dataclasses.replace(spec, kp=k * spec.kp, ki=k * spec.ki,
                                                                          kd=k * spec.kd))
    gains = {n: v * k for n, v in _spec_numbers(spec).items() if n.endswith("_gain")}
    if gains:
        return dataclasses.replace(design, controller=_spec_with(spec, gains))
    if isinstance(spec, StateSpaceSpec):
        return dataclasses.replace(design, controller=dataclasses.replace(
            spec, c=tuple(tuple(k * x for x in row) for row in spec.c),
            d=tuple(tuple(k * x for x in row) for row in spec.d)))
    import control

    ctrl = build_controller(design, vehicle=vehicle)  # u = K y, lvctrl's sign
    scaled = StateSpaceSpec.from_lti(control.ss(ctrl.A, ctrl.B, k * np.asarray(ctrl.C), k * np.asarray(ctrl.D),
                                                ctrl.dt, inputs=ctrl.input_labels, outputs=ctrl.output_labels),
                                     "positive")
    return dataclasses.replace(design, controller_type="statespace", controller=scaled, schedule=())


def _finite(name: str, value) -> float:
    """``value`` as a finite float, or a ``ValueError`` naming ``name``."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        v = float("nan")
    if isinstance(value, bool) or not np.isfinite(v):
        raise InputError(f"{name}: got {value!r}; allowed: a finite number")
    return v


@dataclass(frozen=True)
class DesignerViews:
    """What the designer shows of the frozen loop at the design instant (one update)."""

    stable: bool
    poles: list
    locus_gains: np.ndarray = field(repr=False)
    locus: np.ndarray = field(repr=False)
    dt_s: float
    bode_hz: np.ndarray = field(repr=False)
    bode_db: np.ndarray = field(repr=False)
    bode_deg: np.ndarray = field(repr=False)
    margins: dict = field(repr=False)
    rms: dict
    trans_hz: np.ndarray = field(repr=False)
    trans_payload: np.ndarray = field(repr=False)
    flight_t_s: np.ndarray = field(repr=False)
    flight_max_real: np.ndarray = field(repr=False)
    flight_min_damping: np.ndarray = field(repr=False)
    compute_s: float


class Designer:
    """The interactive designer's state and computation (module notes).

    Parameters
    ----------
    design : Design or path
        The design to start from (a shipped name's file, or any design file).
    vehicle : Vehicle or path, optional
    flight_times_s : sequence of float
        The instants of the poles-over-the-flight view.
    """

    def __init__(self, design, vehicle=None, flight_times_s=FLIGHT_TIMES_S):
        self.vehicle = resolve_vehicle(vehicle)
        self.base = resolve_design(design, self.vehicle)
        self.flight_times_s = np.asarray(flight_times_s, dtype=float)
        self.params = dict(design_parameters(self.base), loop_gain=1.0)
        self.last_result = None
        self._listeners = []
        self.views = self._compute(self.design)

    # -- the design as it stands --------------------------------------------------------------
    @property
    def design(self) -> Design:
        """The current design, the loop gain folded in; once changed from the start, named
        ``<start>-<its content hash>`` and described by what changed (what it flies and is
        saved as is then never taken for the start)."""
        p = {k: v for k, v in self.params.items() if k != "loop_gain"}
        d = with_loop_gain(with_parameters(self.base, **p), self.params["loop_gain"], self.vehicle)
        start = dict(design_parameters(self.base), loop_gain=1.0)
        changed = [f"{k} {start[k]:.6g} -> {v:.6g}" for k, v in self.params.items() if v != start[k]]
        if not changed:
            return d
        return dataclasses.replace(
            d, name=f"{self.base.name[:88]}-{content_hash(d)[:8]}",
            description=f"{self.base.name} changed in the designer: {', '.join(changed)} "
                        f"(the start: {self.base.description})")

    def set(self, **params) -> DesignerViews:
        """Change the named parameters (``params``; ``loop_gain`` too), recompute and
        return the views; a bad value is refused with the design's own message and the
        state left as it was.

        Parameters
        ----------
        **params : float
            Parameter name -> value (``Designer.params``' names).

        Returns
        -------
        DesignerViews
            The views recomputed (root locus, Bode, poles, margins, frozen RMS).
        """
        unknown = sorted(set(params) - set(self.params))
        if unknown:
            raise InputError(f"{unknown[0]}: got an unknown parameter; allowed: {', '.join(self.params)}")
        new = dict(self.params, **{k: _finite(k, v) for k, v in params.items()})
        if not new["loop_gain"] > 0:
            raise InputError(f"loop_gain: got {new['loop_gain']!r}; allowed: > 0")
        old = self.params
        self.params = new
        try:
            views = self._compute(self.design)
        except Exception:
            self.params = old
            raise
        self.views = views
        for fn in self._listeners:
            fn(views)
        return views

    def gain_at(self, s_point: complex) -> float:
        """The loop-gain multiplier whose closed-loop pole is nearest ``s_point`` on the root
        locus (a click on the figure).

        Parameters
        ----------
        s_point : complex
            A point of the s-plane, rad/s.

        Returns
        -------
        float
            The multiplier (> 0) on the current loop gain.
        """
        try:
            point = complex(s_point)
        except (TypeError, ValueError):
            point = complex("nan")
        if not (np.isfinite(point.real) and np.isfinite(point.imag)):
            raise InputError(f"s_point: got {s_point!r}; allowed: a finite point of the s-plane, rad/s")
        s_point = point
        v = self.views
        dist = np.abs(v.locus - complex(s_point))
        i, _ = np.unravel_index(int(np.argmin(dist)), dist.shape)
        return float(v.locus_gains[max(i, 1)])

    def click(self, s_point: complex) -> DesignerViews:
        """Set the loop gain to put a closed-loop pole where the root locus passes nearest
        ``s_point`` (as ``sisotool``).

        Parameters
        ----------
        s_point : complex
            A point of the s-plane, rad/s.

        Returns
        -------
        DesignerViews
            The views recomputed (root locus, Bode, poles, margins, frozen RMS).
        """
        return self.set(loop_gain=self.params["loop_gain"] * self.gain_at(s_point))

    def fly(self, **verify_options):
        """:func:`~lvctrl.sim._verification.verify.verify` of the current design (lateral on unless told), kept as
        ``last_result``."""
        from .sim._verification.verify import verify

        self.last_result = verify(self.design, vehicle=self.vehicle, **verify_options)
        return self.last_result

    def save(self, path) -> Path:
        """Write the current design file (:func:`~lvctrl.design._controllers.save_design`, read back and checked).

        Parameters
        ----------
        path : str or path
            The design file to write.

        Returns
        -------
        Path
            Where it was written.
        """
        return save_design(self.design, path, vehicle=self.vehicle)

    # -- the views -----------------------------------------------------------------------------
    @one_blas_thread
    def _compute(self, d: Design) -> DesignerViews:
        from .design._controllers import controller_realization
        from .plotting import root_locus_branches

        start = time.perf_counter()
        veh = self.vehicle
        # the controller built once (an LQG's Riccati solutions, a schedule's points), then
        # taken at each instant it is needed; u = K y, as build_controller gives it
        real = controller_realization(d, vehicle=veh)
        if real is None:
            def k_at(t):
                return None
        elif hasattr(real, "at"):
            def k_at(t):
                return real.at(float(t)).to_statespace()
        else:
            fixed = real.to_statespace()

            def k_at(t):
                return fixed
        k0 = k_at(d.design_time_s)
        rows = pole_table(d, vehicle=veh, steps=12, controller=k0)
        stable = all(r.real_rad_s < 0 for r in rows)
        if k0 is not None:
            loop = loop_transfer(d, vehicle=veh, controller=k0)
            locus = root_locus_branches(loop, LOCUS_GAINS)
            dt = float(getattr(loop, "dt", 0.0) or 0.0)
            margins = stability_margins(d, vehicle=veh, controller=k0)
            top = 0.5 / dt * 0.999 if dt else 1000.0
            f = np.geomspace(0.5, top, 400)
            z = np.exp(2j * np.pi * f * dt) if dt else 2j * np.pi * f
            h = np.asarray(loop(z)).ravel()
            with np.errstate(divide="ignore"):
                db, deg = 20 * np.log10(np.abs(h)), np.degrees(np.angle(h))
        else:
            locus, dt, margins = np.empty((LOCUS_GAINS.size, 0), complex), 0.0, {}
            f, db, deg = np.geomspace(0.5, 1000.0, 2), np.full(2, np.nan), np.full(2, np.nan)
        # a digital controller has no frozen RMS (its RMS on the flight is verify's)
        rms = (frozen_rms(d, vehicle=veh, controller=k0, outputs=("a_payload_g", "a_sub_g", "actuator_n"))
               if stable and not dt else {})
        tf = np.geomspace(1.0, 500.0, 300)
        tp, _ = transmissibility(d, tf, vehicle=veh, controller=k0)
        max_re, min_z = [], []
        for t in self.flight_times_s:
            lam = closed_loop_poles(d, float(t), vehicle=veh, controller=k_at(t))
            lam = lam[np.isfinite(lam)]
            max_re.append(float(np.max(lam.real)))
            wn = np.abs(lam)
            zeta = np.where(wn > 1e-9, -lam.real / np.where(wn > 1e-9, wn, 1.0), 1.0)
            min_z.append(float(np.min(zeta)))
        return DesignerViews(stable, rows, LOCUS_GAINS, locus, dt, f, db, deg, margins, rms, tf, tp,
                             self.flight_times_s, np.array(max_re), np.array(min_z), time.perf_counter() - start)

    def summary(self) -> str:
        """The views as text: stability, margins, frozen RMS, the poles by mode.

        Returns
        -------
        str
            Several lines.
        """
        from .design._analysis import margins_text

        v = self.views
        lines = [f"{self.design.name}: frozen at {self.design.design_time_s:g} s, closed loop "
                 + ("stable" if v.stable else "UNSTABLE")]
        if v.margins:
            lines.append("margins: " + margins_text(v.margins))
        if v.rms:
            lines.append(f"frozen RMS: payload {v.rms['a_payload_g']:.4f} g, sub-component {v.rms['a_sub_g']:.4f} g, "
                         f"actuator {v.rms['actuator_n']:.1f} N")
        unstable = v.flight_t_s[v.flight_max_real > 0]
        lines.append("over the flight: " + ("stable at every instant shown" if unstable.size == 0 else
                                           "unstable at t = " + ", ".join(f"{t:g}" for t in unstable) + " s")
                     + f"; least damping {np.min(v.flight_min_damping):.4f}")
        lines += [f"  {r.label:<9} {r.freq_hz:9.3f} Hz  damping {r.damping_ratio:.4f}" for r in v.poles]
        return "\n".join(lines)

    # -- on screen -------------------------------------------------------------------------------
    def widget(self):
        """The designer as an ipywidgets box (module notes)."""
        from ._designer_widget import build_widget

        return build_widget(self)

    def _ipython_display_(self):
        from IPython.display import display

        display(self.widget())

    def on_update(self, fn) -> None:
        """Call ``fn(views)`` after every update (the widget's figures listen here).

        Parameters
        ----------
        fn : callable
            Called as ``fn(views)`` with the new DesignerViews.
        """
        self._listeners.append(fn)


def designer(design, vehicle=None) -> Designer:
    """A :class:`Designer` of ``design``; in a notebook, the last line ``lvctrl.designer(...)``
    shows it.

    Parameters
    ----------
    design : Design, path or str
        The design to start from: a loaded design, a design file or a shipped design's name.
    vehicle : Vehicle, str or path, optional
        The vehicle it is designed on (default the thesis vehicle).

    Returns
    -------
    Designer
        Its state and views (``.set``, ``.click``, ``.fly``, ``.save``; ``.widget()`` on screen).
    """
    return Designer(design, vehicle=vehicle)
