r"""A real launcher in: the isolated payload's environment under a launcher's published
payload-interface environments, the design's controller in the loop (``lvctrl launch``).

A launcher file (:mod:`lvctrl.flight._launchers`) gives the environment at the payload interface;
:func:`launch` drives the payload on the design's isolator there (:mod:`lvctrl.design._interface`:
axial, and laterally the payload rocking on its ring; the controller closed exactly) with each:

- **random**: the response PSD exactly, :math:`|T(f)|^2 S(f)` on a grid refined at every
  resonance, its Grms; and Gaussian time histories synthesised to the MPE
  (:func:`lvctrl.studies._synthesis.random_history`) flown through the loop (the exact held-input
  response, :func:`lvctrl.sim._engine.lti.held_response`), the P95/50 over the seeds of the payload's and
  the sub-component's Grms, the actuator's vibration force and the stroke;
- **sine**: the steady state :math:`|T(f)| A(f)` at every frequency of the sine MPE and a swept
  sine at the guide's rate whose peak envelope stands beside it; for the test, the input notched
  where the payload's CG load factor would pass the design load factors (the guide's rule), the
  notch depth said;
- **shock**: a damped-sine history synthesised to the SRS, flown through the loop; the payload's
  SRS over the band the model holds (said);
- **quasi-static**: under each load case the isolator's static sag and force (the controller's
  static push too), the rattle space left (the stop minus the sag minus the largest dynamic
  stroke), the payload's CG load factor;
- **frequency**: the isolated system's axial and lateral fundamentals against the launcher's
  requirement and the GN&C floor.

Each environment's reduction is the response over the input per band (10-50, 50-100 Hz, above),
as a ratio and in dB.

>>> r = launch("designs/passive_30hz.toml", "falcon9-rideshare", n_seeds=2, duration_s=2.0)
>>> r.random["axial"].input_grms > r.random["axial"].exact_grms["payload"]   # the isolator filters it
True
"""

from __future__ import annotations

import functools
import math

import numpy as np

from .._provenance import content_hash, provenance
from .._validation import check_count, check_positive
from ..design._controllers import resolve_design
from ..design._interface import HARD_MOUNT, InterfaceLoop, interface_loop
from ..design._margins import BAND_TOP_HZ
from ..errors import InputError
from ..flight._launchers import Launcher, load_launcher
from ..model._vehicle import resolve_vehicle
from ..sim._engine.lti import held_response
from ._launch_results import (
    LaunchResult,
    RandomResponse,
    ShockResponse,
    SineResponse,
    StaticCase,
    band_reduction,
)
from ._mpe import tolerance_limit
from ._synthesis import random_history, shock_history, sixth_octave, sweep_history

__all__ = ["launch", "DEFAULT_STOP_MM", "RANDOM_FS_HZ", "random_response", "sine_response", "shock_response",
           "static_case", "synthesised_shock"]

G0 = 9.80665
#: the isolator's travel to its stops when the design gives none (mm): the one concrete
#: whole-spacecraft isolator travel found published, a travel-limited strut's 15.9 mm
DEFAULT_STOP_MM = 15.9
#: the random time histories' sample rate (Hz): the hold's sinc^2 at the MPE's 2000 Hz top is -0.2 dB
RANDOM_FS_HZ = 16384.0
#: the swept sine's samples per period at its top frequency
SWEEP_SAMPLES_PER_PERIOD = 40
#: the shock history's sample rate per Hz of its top frequency
SHOCK_FS_PER_HZ = 10.0


def _grid(loop: InterfaceLoop, f_lo: float, f_hi: float) -> np.ndarray:
    """A log grid over ``[f_lo, f_hi]`` refined about every lightly damped pole in it."""
    f = list(np.geomspace(f_lo, f_hi, 3000))
    for p in loop.poles():
        wn = abs(p)
        fn, zeta = wn / (2 * np.pi), -p.real / max(wn, 1e-300)
        if f_lo <= fn <= f_hi and 0 < zeta < 0.3:
            half = max(zeta, 1e-4) * fn
            f += list(np.linspace(max(f_lo, fn - 12 * half), min(f_hi, fn + 12 * half), 600))
    return np.unique(np.asarray(f))


def _out(loop: InterfaceLoop, name: str) -> int | None:
    return loop.outputs.index(name) if name in loop.outputs else None


def _payload_rows(loop: InterfaceLoop) -> tuple[int, int]:
    """(the payload's absolute acceleration, the stroke) rows of the loop's axis: axially the
    payload and the isolator's stroke, laterally the payload's sideways acceleration and its
    top's displacement."""
    if loop.axis == "axial":
        return _out(loop, "a_payload_abs_m_s2"), _out(loop, "stroke_m")
    return _out(loop, "ay_payload_abs_m_s2"), _out(loop, "payload_top_m")


def random_response(loop: InterfaceLoop, table, seeds: list, duration_s: float) -> RandomResponse:
    """One axis's random response (module notes): exact on a grid refined at every resonance,
    and flown on each seed's synthesised history of ``duration_s`` at :data:`RANDOM_FS_HZ`.

    Parameters
    ----------
    loop : InterfaceLoop
        The axis's loop (its payload output ``a_payload_abs_m_s2`` or ``ay_payload_abs_m_s2``).
    table : RandomTable
        The MPE.
    seeds : list of int
        The histories' seeds (empty: the exact response alone).
    duration_s : float
        Each history's length, s.

    Returns
    -------
    RandomResponse
    """
    f = _grid(loop, table.freq_hz[0], table.freq_hz[-1])
    s_in = table.at(f)
    h = loop.response(f)
    pay, i_st = _payload_rows(loop)
    names = {"payload": pay, "sub": _out(loop, "a_sub_abs_m_s2"), "cg": _out(loop, "cg_abs_m_s2")}
    exact = {k: float(np.sqrt(np.trapezoid(np.abs(h[i]) ** 2 * s_in, f))) for k, i in names.items() if i is not None}
    g2 = (G0 ** 2)  # (m/s^2)^2 per g^2: the response's SI rows on an input in g
    iu = loop.index("actuator_n")
    force = float(np.sqrt(np.trapezoid(np.abs(h[iu]) ** 2 * s_in * g2, f)))
    stroke = float(np.sqrt(np.trapezoid(np.abs(h[i_st]) ** 2 * s_in * g2, f)))
    n = int(round(duration_s * RANDOM_FS_HZ))
    flown = {}
    if seeds:
        rows = [pay, iu, i_st]
        per = {"payload_grms": [], "force_rms_n": [], "stroke_rms_m": [], "stroke_peak_m": [], "force_peak_n": [],
               "input_grms": []}
        for s in seeds:
            a_g = random_history(table.at, RANDOM_FS_HZ, n, np.random.default_rng(s))[0]
            per["input_grms"].append(float(np.sqrt(np.mean(a_g ** 2))))
            y = held_response(loop.a, loop.b, loop.c[rows], loop.d[rows], a_g * G0, RANDOM_FS_HZ)
            per["payload_grms"].append(float(np.sqrt(np.mean(y[0] ** 2))) / G0)
            per["force_rms_n"].append(float(np.sqrt(np.mean(y[1] ** 2))))
            per["stroke_rms_m"].append(float(np.sqrt(np.mean(y[2] ** 2))))
            per["stroke_peak_m"].append(float(np.max(np.abs(y[2]))))
            per["force_peak_n"].append(float(np.max(np.abs(y[1]))))
        flown = {k: (float(tolerance_limit(v)) if len(v) >= 2 and min(v) > 0 else float(max(v)))
                 for k, v in per.items()}
    resp = np.abs(h[pay]) ** 2 * s_in
    return RandomResponse(loop.axis, f, s_in, resp, table.grms(), exact, force, stroke, flown, len(seeds),
                          band_reduction(f, resp, s_in, power=True),
                          {k: np.asarray(v) for k, v in per.items()} if seeds else {},
                          (table.freq_hz, table.psd_g2_hz))


def sine_response(loop: InterfaceLoop, table, limit_g: float | None, sweep: bool) -> SineResponse:
    """One axis's sine response (module notes): the steady state ``|T(f)| A(f)``, the test's
    input notched where the CG's would pass ``limit_g`` (None: not notched) with the response
    to it, and with ``sweep`` a swept sine's peak in every 1/24 octave of its history.

    Parameters
    ----------
    loop : InterfaceLoop
    table : SineTable
    limit_g : float or None
        The CG's design load factor, g.
    sweep : bool
        Fly the swept sine too.

    Returns
    -------
    SineResponse
    """
    f = _grid(loop, table.freq_hz[0], table.freq_hz[-1])
    a_in = table.at(f)
    h = loop.response(f)
    pay, i_st = _payload_rows(loop)
    cg = np.abs(h[loop.index("cg_abs_m_s2")])
    notched = a_in if limit_g is None else np.minimum(a_in, limit_g / np.maximum(cg, 1e-300))
    depth = float(np.max(20 * np.log10(a_in / notched))) if limit_g is not None else 0.0
    resp = np.abs(h[pay]) * a_in
    sf, sp = np.zeros(0), np.zeros(0)
    if sweep:
        fs = SWEEP_SAMPLES_PER_PERIOD * table.freq_hz[-1]
        t, fi, a_g = sweep_history(table.at, table.freq_hz[0], table.freq_hz[-1], table.sweep_oct_per_min, fs)
        y = held_response(loop.a, loop.b, loop.c[[pay]], loop.d[[pay]], a_g * G0, fs)[0] / G0
        # the peak envelope: the largest |response| over each 1/24 octave of the sweep
        edges = table.freq_hz[0] * 2.0 ** (np.arange(0, 24 * math.log2(table.freq_hz[-1] / table.freq_hz[0]) + 1) / 24)
        k = np.searchsorted(fi, edges)
        sp = np.array([np.max(np.abs(y[a:b])) for a, b in zip(k[:-1], k[1:]) if b > a])
        sf = np.array([np.sqrt(lo * hi) for lo, hi, a, b in zip(edges[:-1], edges[1:], k[:-1], k[1:]) if b > a])
    return SineResponse(loop.axis, f, a_in, resp, cg * a_in, np.abs(h[i_st]) * a_in * G0, notched,
                        np.abs(h[pay]) * notched, depth, limit_g, sf, sp, table.sweep_oct_per_min,
                        band_reduction(f, resp, a_in, power=False))


@functools.lru_cache(maxsize=8)
def synthesised_shock(table) -> tuple:
    """``(freq_hz, target_g, fs, a_g, srs_g)``: the table's 1/6-octave points and levels, and a
    damped-sine history synthesised to them at ``fs`` (:func:`~lvctrl.studies._synthesis.shock_history`)
    with its SRS; kept per table (it does not depend on the design).

    Parameters
    ----------
    table : ShockTable

    Returns
    -------
    tuple
    """
    f = sixth_octave(table.freq_hz[0], table.freq_hz[-1])
    target = table.at(f)
    fs = SHOCK_FS_PER_HZ * f[-1]
    _, a_g, got = shock_history(f, target, table.q, fs)
    for x in (f, target, a_g, got):
        x.setflags(write=False)  # shared between calls
    return f, target, fs, a_g, got


def shock_response(loop: InterfaceLoop, table, band_top_hz: float) -> ShockResponse:
    """One axis's shock (module notes): a damped-sine history synthesised to the table flown
    through the loop, the payload's SRS at the table's 1/6-octave points up to ``band_top_hz``.

    Parameters
    ----------
    loop : InterfaceLoop
    table : ShockTable
    band_top_hz : float
        The top of the band the model holds, Hz.

    Returns
    -------
    ShockResponse
    """
    from ..sim._metrics.metrics import srs

    f, target, fs, a_g, got = synthesised_shock(table)
    pay, i_st = _payload_rows(loop)
    iu = loop.index("actuator_n")
    # a tail of rest after the shock for the oscillators' ring-down
    a_full = np.concatenate([a_g, np.zeros(int(0.2 * fs))])
    y = held_response(loop.a, loop.b, loop.c[[pay, iu, i_st]], loop.d[[pay, iu, i_st]], a_full * G0, fs)
    band = f[f <= band_top_hz * (1 + 1e-9)]
    _, resp = srs(y[0] / G0, fs, band, table.q, from_rest=True)
    full = np.full(f.size, np.nan)
    full[: band.size] = resp
    return ShockResponse(loop.axis, f, target, got, full, (float(f[0]), float(band[-1])), table.q,
                         float(np.max(np.abs(y[2]))), float(np.max(np.abs(y[1]))),
                         band_reduction(band, resp, got[: band.size], power=False))


def launch(design, launcher, *, vehicle=None, n_seeds: int = 16, duration_s: float = 8.0, loads=None,
           stop_mm: float | None = None, sweep: bool = True) -> LaunchResult:
    """Fly ``design``'s isolated payload through ``launcher``'s published environments (module notes).

    Parameters
    ----------
    design : Design, path, str or None
        The design: its isolator, its controllers (axial, and ``[lateral]`` on the rocking).
        None: the payload hard-mounted (:data:`lvctrl.design._interface.HARD_MOUNT`).
    launcher : Launcher, str or path
        A launcher file or a shipped one's name (``lvctrl launchers``).
    vehicle : Vehicle, str or path, optional
        Whose payload sits on the isolator (default the thesis vehicle).
    n_seeds : int
        The random environment's synthesised histories (seeds 0 .. n_seeds - 1; 0: the exact
        response alone).
    duration_s : float
        Each random history's length, s.
    loads : Launcher, str or path, optional
        The file whose ``[quasi_static]`` design load factors the sine notching and the static
        cases take (default the launcher's own).
    stop_mm : float, optional
        The isolator's travel to its stops, mm (default :data:`DEFAULT_STOP_MM`).
    sweep : bool
        Also fly the swept sine (its peak envelope beside the steady state).

    Returns
    -------
    LaunchResult
    """
    veh = resolve_vehicle(vehicle)
    d = None if design is None else resolve_design(design, veh)
    name = HARD_MOUNT if d is None else d.name
    lau = load_launcher(launcher)
    qs_from = lau if loads is None else load_launcher(loads)
    n_seeds = check_count("n_seeds", n_seeds, 0, 1000)
    duration_s = check_positive("duration_s", duration_s, "s")
    if duration_s * RANDOM_FS_HZ > 2e7:
        raise InputError(f"duration_s: got {duration_s:g} s; allowed: at most {2e7 / RANDOM_FS_HZ:g} s a history")
    stop = (DEFAULT_STOP_MM if stop_mm is None else check_positive("stop_mm", stop_mm, "mm")) * 1e-3
    loops = {ax: interface_loop(d, veh, ax) for ax in ("axial", "lateral")}
    static_loops = {ax: interface_loop(d, veh, ax, quasi_static=True) for ax in ("axial", "lateral")}
    notes = []
    for ax, loop in loops.items():
        if not loop.stable:
            raise InputError(f"design {name!r}: its {ax} loop at the launcher interface is unstable (a pole at "
                             f"Re = {np.max(loops[ax].poles().real):.4g} 1/s); allowed: a design whose loop is stable "
                             "there (its controller was designed on the flight's plant)")
    band_top = max(BAND_TOP_HZ, 2.0 * max(float(np.max(np.abs(lp.poles()), initial=0.0)) / (2 * np.pi)
                                          for lp in loops.values()))
    limits = dict(zip(("axial", "lateral"), qs_from.quasi_static.limits())) if qs_from.quasi_static else {}
    if not limits:
        notes.append(f"no design load factors in {qs_from.name}: the sine input is not notched and no static case is "
                     "flown (give --loads, or loads=, a file with a [quasi_static])")
    seeds = list(range(n_seeds))
    random = {ax: random_response(loops[ax], t, seeds, duration_s) for ax, t in lau.random.items()}
    sine = {ax: sine_response(loops[ax], t, limits.get(ax), sweep) for ax, t in lau.sine.items()}
    shock = {}
    if lau.shock is not None:
        shock = {ax: shock_response(loops[ax], lau.shock, band_top) for ax in ("axial", "lateral")}
        if band_top < lau.shock.freq_hz[-1]:
            notes.append(f"the payload's SRS is given to {band_top:.0f} Hz, the top of the band the lumped model holds "
                         f"(the table runs to {lau.shock.freq_hz[-1]:.0f} Hz)")
    notes += _gaps(lau, loops["lateral"] if d is not None else None)
    candidates = [(0.0, "none")]
    if "axial" in random:
        candidates.append((3.0 * random["axial"].exact_stroke_rms_m, "random, 3 sigma"))
    if "axial" in sine:
        candidates.append((float(np.max(sine["axial"].stroke_m)), "sine, steady state"))
    if "axial" in shock:
        candidates.append((shock["axial"].stroke_peak_m, "shock, peak"))
    dyn, dyn_by = max(candidates)
    static = tuple(static_case(static_loops, c, stop, dyn)
                   for c in (qs_from.quasi_static.compression_positive() if limits and d is not None else ()))
    req = lau.frequency or qs_from.frequency
    fundamentals = {"axial": loops["axial"].fundamental_hz(), "lateral": loops["lateral"].fundamental_hz(),
                    "hard_axial": _hz(loops["axial"].hard_mounted_hz),
                    "hard_lateral": _hz(loops["lateral"].hard_mounted_hz),
                    "required_axial": req.axial_min_hz if req else None,
                    "required_lateral": req.lateral_min_hz if req else None,
                    "gnc_floor": veh.lateral.gnc_floor_hz}
    return LaunchResult(name, lau.name, random, sine, shock, static,
                        f"{qs_from.name}: {qs_from.quasi_static.source}" if limits else "none", fundamentals, stop, dyn,
                        dyn_by, loops["axial"].mass_kg, lau.title, lau.source, content_hash(lau), lau.rules,
                        provenance(d, veh, seeds=seeds, engine=None), tuple(notes))


def _gaps(lau: Launcher, lateral: InterfaceLoop | None) -> list[str]:
    """What the launcher file does not give, and what the lateral model does not hold."""
    out = []
    if lateral is not None and lateral.a.size:
        far = abs(lateral.response(1e4)[lateral.index("cg_abs_m_s2"), 0])
        out.append("laterally the payload is the rocking model's rigid body on its ring, which moves with the "
                   f"interface: above the rocking mode its CG follows {far:.2f} of the interface's lateral "
                   "acceleration (J_cg / J_ring; the model has no lateral shear compliance)")
    for ax in ("axial", "lateral"):
        for env in ("random", "sine"):
            if ax not in getattr(lau, env):
                out.append(f"{lau.name} gives no {ax} {env} environment")
    return out


def _hz(f: float):
    """A hard-mounted fundamental for the report: Hz, or ``"rigid"``."""
    return round(float(f), 3) if math.isfinite(f) else "rigid"


def static_case(loops: dict, case, stop: float, dynamic_m: float) -> StaticCase:
    """A load case through the quasi-static loops (``{"axial": ..., "lateral": ...}``, built with
    ``quasi_static=True``): the steady state under the case's load factors (its axial one signed
    positive in compression, its dynamic part added in its direction:
    :attr:`~lvctrl.flight._launchers.LoadCase.axial_worst_g`), the rattle space
    ``stop - |sag| - dynamic_m`` left (m).

    Parameters
    ----------
    loops : dict
    case : LoadCase
    stop, dynamic_m : float
        The travel to the stops and the largest dynamic stroke, m.

    Returns
    -------
    StaticCase
    """
    ax, lat = loops["axial"], loops["lateral"]
    a0 = case.axial_worst_g * G0  # positive = compression: the base pushes the payload, which lags (z < 0)
    dc = ax.dc()
    sag = float(dc[ax.index("stroke_m")] * a0)
    act = float(dc[ax.index("actuator_n")] * a0)
    spring = ax.mass_kg * a0 - act  # the payload at rest moves with the base: spring + actuator = m a0
    rock = float(lat.dc()[lat.index("rocking_rad")] * case.lateral_g * G0)
    return StaticCase(case.name, case.axial_worst_g, case.lateral_g, sag, spring, act, rock,
                      stop - abs(sag) - dynamic_m, case.axial_limit_g)
