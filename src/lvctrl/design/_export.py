r"""The controller as flight code: a design's digital controller as a self-contained C99 module.

:func:`export_c` writes ``<name>.h`` and ``<name>.c`` for the design's axial controller in
lvctrl's sign convention (``u = K y``: the force the actuator applies, N, from the sensor
signals), discretised at the period ``dt_s`` (a design whose controller is already digital
keeps its own):

.. math:: u_k = \mathrm{sat}_{F}(C x_k + D y_k), \qquad x_{k+1} = A x_k + B y_k

with ``sat_F`` the design's force limit (none when it has none).  The module keeps no
global state: the caller owns a ``<name>_state`` (``<name>_reset`` zeroes it) and calls
``<name>_step`` once a period with the sensor samples and the flight time; ``_output`` and
``_update`` are the two halves of a step for a caller that reads its sensors, applies the
force and updates in between.  A gain schedule is exported as each point's discretised
controller, interpolated element by element in flight time between the points
(``schedule_mode = "interpolate"``) or switched at them (``"hold"``), the time clamped to the
first and last points.  That equals lvctrl's own schedule where lvctrl interpolates the
matrices (state-space and LQR schedules, and any schedule whose controllers share their
``A``); a PID, PPF or LQG schedule lvctrl interpolates through its gains or re-forms on the
plant of the moment, and between the points the exported table is an approximation of it
(the header says which).  Numbers are written with 17 significant digits: the compiled
module reproduces the matrices exactly.

``tests/test_deliverables.py`` compiles the module with ``-Wall -Wextra -Werror -std=c99``,
drives it through ``ctypes`` against python-control's discrete-time response (to 1e-12),
and flies the compiled code in the loop as a law against the digital design.

>>> from lvctrl.design._controllers import shipped_design
>>> k = discrete_controller(shipped_design("pid_32hz"))  # Tustin at the 1/400 s hold
>>> k.dt, k.nstates
(0.0025, 2)
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from .._outputs import atomic_open
from ..errors import InputError
from ._controllers import build_controller, resolve_design
from ._files import Design

__all__ = ["export_c", "discrete_controller", "C_METHODS"]

#: discretisations offered for a continuous controller (python-control ``c2d`` methods)
C_METHODS = ("tustin", "zoh")


def discrete_controller(design: Design | str | Path, dt_s: float | None = None, *, method: str = "tustin",
                        t_s: float | None = None, vehicle=None, axis: str = "axial"):
    """The design's axial controller (``u = K y``) as a discrete-time ``control.StateSpace``:
    its own if it is digital, else ``control.c2d`` at ``dt_s`` (default the vehicle's 1/400 s
    hold) by ``method``; a schedule's at ``t_s``.  A ``ValueError`` for a design with no
    controller.

    Parameters
    ----------
    design : Design or path
        A design with an axial controller.
    dt_s : float, optional
        The discretisation's period, s (default the vehicle's hold).
    method : {"tustin", "zoh"}
        How a continuous controller is discretised.
    t_s : float, optional
        A gain schedule's instant, s (default the design instant).
    vehicle : Vehicle, str or path, optional
        The vehicle (default the thesis vehicle).
    axis : {"axial", "lateral"}
        The design's axial controller, or its ``[lateral]`` one (on the differential actuators).

    Returns
    -------
    control.StateSpace
        The discrete-time controller, ``u = K y``.
    """
    import control

    from .._validation import check_positive
    from ..model._vehicle import resolve_vehicle

    design = resolve_design(design, vehicle)
    k = build_controller(design, vehicle=vehicle, t_s=t_s, axis=axis)
    if k is None:
        raise InputError(f"design {design.name!r}: got no {axis} controller (type {design.controller_type!r}); "
                         "allowed: a design with a controller to export")
    if k.dt:  # already digital
        if dt_s is not None and not np.isclose(float(dt_s), float(k.dt), rtol=1e-12, atol=0.0):
            raise InputError(f"dt_s: got {dt_s:g} s for a digital controller of period {k.dt:g} s; allowed: its "
                             "own period (or none)")
        return k
    if method not in C_METHODS:
        raise InputError(f"method: got {method!r}; allowed: {', '.join(C_METHODS)}")
    dt = resolve_vehicle(vehicle).environment.sample_time_s if dt_s is None else check_positive("dt_s", dt_s)
    return control.c2d(k, dt, method)


def _c_name(name: str) -> str:
    c = re.sub(r"[^0-9A-Za-z_]", "_", name)
    return ("k_" + c) if not c or c[0].isdigit() else c


def _num(v: float) -> str:
    text = f"{float(v):.17g}"
    return text if any(ch in text for ch in ".en") else text + ".0"


def _array(values, indent: str = "    ") -> str:
    flat = [_num(v) for v in np.asarray(values, dtype=float).ravel()] or ["0.0"]
    lines, line = [], indent
    for item in flat:
        if len(line) + len(item) + 2 > 100:
            lines.append(line.rstrip())
            line = indent
        line += item + ", "
    lines.append(line.rstrip().rstrip(","))
    return "{\n" + "\n".join(lines) + "\n}"


def export_c(design: Design | str | Path, directory: str | Path, *, dt_s: float | None = None,
             method: str = "tustin", vehicle=None) -> list[Path]:
    """Write ``<name>.h`` and ``<name>.c`` (module notes) into ``directory``, and for a design
    with a ``[lateral]`` controller ``<name>_lateral.h`` and ``<name>_lateral.c`` too (the
    differential actuators' controller, no force limit of its own: its headroom is what the
    axial force leaves, the caller's to apply); return their paths (each written to a
    temporary file and renamed into place).

    Parameters
    ----------
    design : Design or path
        A design with an axial controller (fixed or scheduled; continuous or digital).
    directory : path
        Where the files go (created if missing).
    dt_s : float, optional
        The period of a continuous controller's discretisation (default the 1/400 s hold).
    method : {"tustin", "zoh"}
        How a continuous controller is discretised.
    vehicle : Vehicle or path, optional
        The vehicle the controller is built on (a PPF's gain scale, LQR/LQG gains).

    Returns
    -------
    list of pathlib.Path
        The headers and the sources written.
    """
    from .._provenance import provenance
    from ..model._vehicle import resolve_vehicle

    design = resolve_design(design, vehicle)
    made = " * made by: " + provenance(design, resolve_vehicle(vehicle)).line().removeprefix("# ").replace("*/", "* /")
    folder = Path(directory)
    modules = [("axial", _c_name(design.name))]
    if design.lateral is not None:
        modules.append(("lateral", _c_name(design.name) + "_lateral"))
    texts = [(name, _module(design, name, axis, dt_s, method, vehicle, made)) for axis, name in modules]
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    for name, (header, source) in texts:  # every module built before any file is written
        for suffix, text in ((".h", header), (".c", source)):
            path = folder / f"{name}{suffix}"
            with atomic_open(path) as fh:
                fh.write(text)
            out.append(path)
    return out


def _module(design: Design, name: str, axis: str, dt_s, method: str, vehicle, made: str) -> tuple[str, str]:
    """The header and the source of one axis's controller module."""
    points = ([p.t_s for p in design.schedule] if axis == "axial" else []) or [design.design_time_s]
    ks = [discrete_controller(design, dt_s, method=method, t_s=t, vehicle=vehicle, axis=axis) for t in points]
    k0 = ks[0]
    n = k0.nstates
    if any(k.nstates != n for k in ks):
        raise InputError(f"design {design.name!r}: its schedule's controllers have {sorted({k.nstates for k in ks})} "
                         "states; allowed: one state count at every point (a table to interpolate)")
    limit = design.actuator.force_limit_n if axis == "axial" else 0.0
    mode = design.schedule_mode if design.schedule and axis == "axial" else "fixed"
    own = bool(build_controller(design, vehicle=vehicle, t_s=points[0], axis=axis).dt)
    header = _header(name, design, k0, list(k0.input_labels), limit, mode, points,
                     "its own period" if own else method)
    what = "" if axis == "axial" else (" *\n * the lateral controller: the differential force on the two actuators "
                                       "(I_R = +u, I_L = -u), no limit of\n * its own (its headroom is what the axial "
                                       "force leaves: the caller's to apply)\n")
    header = header.replace(" *\n", " *\n" + made + "\n" + what + " *\n", 1)
    if axis == "lateral":
        header = header.replace("the actuator force between the Inert and the Payload", "the differential force")
        header = header.replace("(u = K y, the plant input actuator_n)", "(u = K y, the lateral plant's input)")
    return header, _source(name, ks, points, limit, mode)


def _header(name, design, k, inputs, limit, mode, points, method) -> str:
    up = name.upper()
    n, m = k.nstates, k.ninputs
    lines = [
        f"/* {name}.h: lvctrl design {design.name!r} as a digital controller (generated by lvctrl export).",
        " *",
        f" * period {k.dt!r} s ({1.0 / k.dt:.6g} Hz); {n} states; inputs (one sample each period, SI units):",
        *[f" *   u[{i}] {label}" for i, label in enumerate(inputs)],
        " * output: the actuator force between the Inert and the Payload, N, in lvctrl's sign",
        " *   convention (u = K y, the plant input actuator_n)"
        + (f", limited to +-{limit!r} N" if limit else "; no force limit") + ".",
        " * per period: y = sat(C x + D u); x = A x + B u  (the design's controller, "
        + ("digital at its own period" if method == "its own period" else f"discretised by {method}") + ").",
    ]
    if mode != "fixed":
        lines += [f" * gain schedule at t_s = {', '.join(f'{t:g}' for t in points)} s: the matrices "
                  + ("interpolated element by element in flight time" if mode == "interpolate"
                     else "switched at the points") + ", t clamped to the first and last point.",
                  f" * lvctrl flies a {design.controller_type} schedule "
                  + ("through its matrices: the same." if design.controller_type in ("statespace", "lqr")
                     else "through its gains (or its observer on the plant of the moment): between the points "
                          "this table approximates that.")]
    lines += [" */", f"#ifndef {up}_H", f"#define {up}_H", "",
              f"#define {up}_N_STATES {n}", f"#define {up}_N_INPUTS {m}",
              f"#define {up}_PERIOD_S {_num(k.dt)}", "",
              f"typedef struct {{ double x[{max(n, 1)}]; }} {name}_state;", "",
              "/* zero the controller's state (at power-up, or to restart it) */",
              f"void {name}_reset({name}_state *s);",
              "/* the force for this period's sensor samples u at flight time t_s (s) */",
              f"double {name}_output(const {name}_state *s, const double u[{m}], double t_s);",
              "/* advance the state by one period with this period's samples */",
              f"void {name}_update({name}_state *s, const double u[{m}], double t_s);",
              "/* _output then _update: one period; returns the force, N */",
              f"double {name}_step({name}_state *s, const double u[{m}], double t_s);", "",
              f"#endif /* {up}_H */", ""]
    return "\n".join(lines)


def _source(name, ks, points, limit, mode) -> str:
    n, m = ks[0].nstates, ks[0].ninputs
    p = len(ks)
    mats = {key: np.array([np.asarray(getattr(k, key), dtype=float) for k in ks]) for key in "ABCD"}
    shape = {"A": (n, n), "B": (n, m), "C": (1, n), "D": (1, m)}
    body = [f"/* {name}.c: generated by lvctrl export; see {name}.h */", f'#include "{name}.h"', "",
            f"#define NS {n}", f"#define NI {m}", f"#define NP {p}", ""]
    body.append(f"static const double T_S[{p}] = {_array(points)};")
    for key in "ABCD":
        size = max(int(np.prod(shape[key])), 1)
        body.append(f"static const double {key}_TAB[{p}][{size}] = {{")
        for i in range(p):
            row = _array(mats[key][i], "        ").replace("\n}", "\n    }")
            body.append("    " + row + ("," if i < p - 1 else ""))
        body.append("};")
    body += ["", "/* the weights of the table's rows at t_s: rows lo and lo + 1, w of the upper */",
             "static void weights(double t_s, int *lo, double *w)", "{",
             "    int i = 0;",
             "    *w = 0.0;",
             "    if (NP == 1 || t_s <= T_S[0]) { *lo = 0; return; }",
             "    if (t_s >= T_S[NP - 1]) { *lo = NP - 1; return; }",
             "    while (i + 1 < NP - 1 && t_s >= T_S[i + 1]) ++i;",
             "    *lo = i;",
             ("    *w = (t_s - T_S[i]) / (T_S[i + 1] - T_S[i]);" if mode == "interpolate"
              else "    *w = 0.0;  /* hold: the point's controller until the next */"),
             "}", "",
             "static double entry(const double *lo_row, const double *hi_row, int k, double w)", "{",
             "    return w == 0.0 ? lo_row[k] : lo_row[k] + w * (hi_row[k] - lo_row[k]);", "}", "",
             f"void {name}_reset({name}_state *s)", "{", "    int i;",
             f"    for (i = 0; i < {max(n, 1)}; ++i) s->x[i] = 0.0;", "}", "",
             f"double {name}_output(const {name}_state *s, const double u[NI], double t_s)", "{",
             "    int lo, hi, j;", "    double w, y = 0.0;",
             "    weights(t_s, &lo, &w);", "    hi = lo + 1 < NP ? lo + 1 : lo;",
             "    for (j = 0; j < NS; ++j) y += entry(C_TAB[lo], C_TAB[hi], j, w) * s->x[j];",
             "    for (j = 0; j < NI; ++j) y += entry(D_TAB[lo], D_TAB[hi], j, w) * u[j];"]
    if limit:
        body += [f"    if (y > {_num(limit)}) y = {_num(limit)};", f"    if (y < -{_num(limit)}) y = -{_num(limit)};"]
    body += ["    return y;", "}", "",
             f"void {name}_update({name}_state *s, const double u[NI], double t_s)", "{",
             "    int lo, hi, i, j;", f"    double w, next[{max(n, 1)}];",
             "    weights(t_s, &lo, &w);", "    hi = lo + 1 < NP ? lo + 1 : lo;",
             "    for (i = 0; i < NS; ++i) {", "        double v = 0.0;",
             "        for (j = 0; j < NS; ++j) v += entry(A_TAB[lo], A_TAB[hi], i * NS + j, w) * s->x[j];",
             "        for (j = 0; j < NI; ++j) v += entry(B_TAB[lo], B_TAB[hi], i * NI + j, w) * u[j];",
             "        next[i] = v;", "    }",
             "    for (i = 0; i < NS; ++i) s->x[i] = next[i];",
             "    (void)next;", "}", "",
             f"double {name}_step({name}_state *s, const double u[NI], double t_s)", "{",
             f"    double y = {name}_output(s, u, t_s);", f"    {name}_update(s, u, t_s);", "    return y;", "}", ""]
    return "\n".join(body)
