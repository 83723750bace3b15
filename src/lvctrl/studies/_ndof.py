"""The thesis's first recommendation, studied: what more degrees of freedom change.

"The first stage Inert component of this model is very large and should be broken up into
smaller degrees of freedom."  :func:`ndof_study` flies the shipped N-DoF example
(``lvctrl/data/ndof_vehicle.toml``: the Inert in three masses, a Craig-Bampton payload with a
38 Hz deck and the 50 Hz sub-component) beside the thesis's five components and the two
halves of the change on their own (the Inert split with the thesis's payload; the thesis's
Inert with the Craig-Bampton payload), with the baseline hard mount, a 30 Hz passive
isolator and ``pid_32hz`` on the same noise, and lists the modes that cross the 50 Hz
resonant burn and sub-component (:meth:`lvctrl.model._modes.ModeHistory.crossings`).
``lvctrl reproduce`` puts it in the report (:func:`render_ndof`).

>>> VARIANTS[0], sorted(ndof_variants()) == sorted(VARIANTS)
('thesis (5 masses)', True)
"""

from __future__ import annotations

import copy
import tomllib
from dataclasses import dataclass
from importlib import resources

import numpy as np

from ..design._files import read_design, shipped_design_path
from ..model._modes import modes
from ..model._vehicle import SHIPPED_VEHICLES, Vehicle, load_vehicle, vehicle_from_dict
from ..sim._verification.verify import baseline_design
from ._compare import compare
from ._sweeps import passive_sweep_design

__all__ = ["NDofStudy", "ndof_variants", "ndof_study", "render_ndof", "VARIANTS"]

#: The four vehicles, in the report's order.
VARIANTS = ("thesis (5 masses)", "Inert in three", "Craig-Bampton payload", "both (ndof_vehicle.toml)")


def ndof_variants() -> dict[str, Vehicle]:
    """The thesis vehicle, the shipped N-DoF example and the example's two changes on their
    own (built from the example's ``[chain]``: its launch vehicle with the thesis's 1779 + 1 kg
    payload, and the thesis's Inert with its Craig-Bampton payloads, axial and planar)."""
    ref = resources.files("lvctrl") / "data" / SHIPPED_VEHICLES["ndof"]
    with resources.as_file(ref) as path:
        data = tomllib.loads(path.read_text())
        source = str(path)
        both = vehicle_from_dict(copy.deepcopy(data), source)

        def variant(split: bool, matrices: bool) -> Vehicle:
            d = copy.deepcopy(data)
            ch = d["chain"]
            if not split:  # the thesis's Inert: one mass on the Upper-Inert spring
                keep = [s for s in ch["springs"] if s.get("name") == "lower_upper"]
                ch["masses"] = [m for m in ch["masses"] if m["name"] in ("lower", "upper")] \
                    + [{"name": "inert", "component": "inert"}]
                ch["springs"] = keep + [
                    {"between": ["upper", "inert"], "name": "upper_inert", "stiffness_n_m":
                     both.structure.k_upper_inert_n_m, "damping_n_s_m": both.structure.c_upper_inert_n_s_m},
                    {"between": ["inert", "payload"], "isolator": True}]
                ch["drag_at"] = "inert"
                ch.pop("fairing_at", None)  # the fairing is in the Inert again
            if not matrices:  # the thesis's payload: 1779 kg and the 1 kg sub-component at 50 Hz
                pay = both.payload
                ch.pop("payload_matrices")
                ch.pop("payload_lateral", None)  # and laterally the rigid [payload] cylinder
                ch["masses"] += [{"name": "payload", "mass_kg": pay.component_kg},
                                 {"name": "sub", "mass_kg": pay.sub_mass_kg}]
                ch["springs"] += [{"between": ["payload", "sub"], "freq_hz": pay.sub_freq_hz,
                                   "damping_ratio": pay.sub_damping_ratio}]
            return vehicle_from_dict(d, source)

        return {VARIANTS[0]: load_vehicle(), VARIANTS[1]: variant(True, False),
                VARIANTS[2]: variant(False, True), VARIANTS[3]: both}


@dataclass(frozen=True)
class NDofStudy:
    """Per vehicle (:data:`VARIANTS`): the comparison rows (baseline, passive, PID), the modes
    crossing 50 Hz with the passive isolator, and the modes at ``t_modes_s``."""

    rows: dict
    crossings: dict
    mode_table: dict
    isolator_hz: float
    t_modes_s: float
    n_seeds: int
    span_s: tuple


def ndof_study(*, n_seeds: int = 4, span_s=(0.0, 90.0), isolator_hz: float = 30.0, execution=None,
               t_modes_s: float = 30.0) -> NDofStudy:
    """Fly the baseline, a passive ``isolator_hz`` isolator (1 % damping) and ``pid_32hz`` on
    each of :func:`ndof_variants` (axial: the rocking model is the five components' only)."""
    designs = [baseline_design(), passive_sweep_design(isolator_hz, 0.01), read_design(shipped_design_path("pid_32hz"))]
    rows, cross, table = {}, {}, {}
    for name, veh in ndof_variants().items():
        rows[name] = compare(designs, n_seeds=n_seeds, span_s=span_s, vehicle=veh, lateral=False,
                             execution=execution)
        hist = modes(np.arange(0.0, min(span_s[1], veh.end_s - 1.0), 0.5), isolator_hz=isolator_hz, vehicle=veh)
        cross[name] = [c for c in hist.crossings() if c.target in ("sub_component", "resonant_burn")]
        at = modes([t_modes_s], isolator_hz=isolator_hz, vehicle=veh)
        table[name] = dict(zip(at.labels, at.freq_hz[0]))
    return NDofStudy(rows=rows, crossings=cross, mode_table=table, isolator_hz=isolator_hz,
                     t_modes_s=t_modes_s, n_seeds=n_seeds, span_s=tuple(span_s))


def render_ndof(s: NDofStudy) -> list[str]:
    """The report's section (Markdown lines)."""
    lines = ["", "## More degrees of freedom (the thesis's first recommendation)", "",
             f"`lvctrl.studies._ndof`: {s.n_seeds} seeds, {s.span_s[0]:g}-{s.span_s[1]:g} s, axial; the "
             "shipped N-DoF example (`--vehicle ndof`: the Inert in three masses with the fairing in "
             "parallel, a Craig-Bampton payload with a 38 Hz deck and the 50 Hz sub-component) beside "
             "the thesis's five masses and each half of the change alone. RMS means over the seeds "
             "(continuous-time), changes against the baseline hard mount on the same noise.", "",
             "| vehicle | baseline payload g | sub g | passive "
             f"{s.isolator_hz:g} Hz payload g | vs base % | sub g | pid_32hz payload g | vs base % | sub g |",
             "|---|---|---|---|---|---|---|---|---|"]
    for name in VARIANTS:
        b, p, d = s.rows[name]
        lines.append(
            f"| {name} | {b.payload_rms_g.mean:.3f} | {b.sub_rms_g.mean:.2f} | {p.payload_rms_g.mean:.3f} | "
            f"{p.payload_change_vs_baseline_pct.mean:+.1f} | {p.sub_rms_g.mean:.2f} | "
            f"{d.payload_rms_g.mean:.3f} | {d.payload_change_vs_baseline_pct.mean:+.1f} | {d.sub_rms_g.mean:.2f} |")
    lines += ["", f"Modes at t = {s.t_modes_s:g} s with the {s.isolator_hz:g} Hz isolator, Hz (labels by "
              "strain energy), and the modes that cross the 50 Hz resonant burn or sub-component:", ""]
    for name in VARIANTS:
        modes_txt = ", ".join(f"{k} {v:.1f}" for k, v in s.mode_table[name].items())
        cross = "; ".join(f"{c.mode} at {c.t_s:.1f} s ({c.target.replace('_', ' ')}"
                          + (", across a mass step" if c.at_event else "") + ")"
                          for c in s.crossings[name] if c.target == "sub_component") or "none"
        lines.append(f"- **{name}**: {modes_txt}. Crossing 50 Hz: {cross}.")
    return lines
