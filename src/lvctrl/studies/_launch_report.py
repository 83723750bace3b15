"""What ``lvctrl launch`` prints and writes: the report, the JSON fields and the CSV of a
:class:`lvctrl.studies._launch_results.LaunchResult`, the input and the isolated response side by side.

>>> band_text({"band_hz": (10.0, 50.0), "ratio": 0.2, "db": -13.98})
'10-50 Hz 0.2 (-14.0 dB)'
"""

from __future__ import annotations

import math

from .._outputs import csv_rows, number

__all__ = ["launch_report", "launch_summary", "write_launch_csv", "band_text"]


def band_text(b: dict) -> str:
    """One band's reduction: ``10-50 Hz 0.20 (-14.0 dB)``."""
    lo, hi = b["band_hz"]
    where = f"{lo:g}-{hi:g} Hz" if math.isfinite(hi) else f"> {lo:g} Hz"
    return f"{where} {number(b['ratio'], '.3g')} ({number(b['db'], '+.1f')} dB)"


def _bands(reduction: list) -> str:
    return ", ".join(band_text(b) for b in reduction) or "no band inside the table"


def _random_lines(r) -> list[str]:
    out = [f"random (MPE {r['axial'].freq_hz[0]:g}-{r['axial'].freq_hz[-1]:g} Hz; exact |T|^2 x MPE, and the P95/50 "
           f"of {r['axial'].seeds} synthesised histories)" if "axial" in r else "random"]
    for ax, x in r.items():
        ex = x.exact_grms
        sub = f", sub {ex['sub']:.3f}" if "sub" in ex else ""
        flown = (f"; flown P95/50 payload {x.flown['payload_grms']:.3f} Grms, stroke peak "
                 f"{1e3 * x.flown['stroke_peak_m']:.2f} mm" if x.flown else "")
        out.append(f"  {ax:8s} input {x.input_grms:.3f} Grms -> payload {ex['payload']:.3f} Grms{sub} "
                   f"({x.input_grms / ex['payload']:.2f}:1); vibration force {x.exact_force_rms_n:.1f} N RMS, stroke "
                   f"{1e3 * x.exact_stroke_rms_m:.3f} mm RMS{flown}")
        out.append(f"           per band: {_bands(x.reduction)}")
    return out


def _sine_lines(s, rules) -> list[str]:
    out = ["sine (steady state at every frequency; the swept sine's peak beside it)"]
    for ax, x in s.items():
        lim = "no design load factors: the test not notched" if x.limit_g is None else (
            f"CG peak {max(x.cg_g):.2f} g: the test notched to {x.limit_g:g} g, {x.notch_depth_db:.1f} dB deep"
            if x.notch_depth_db > 0 else f"CG peak {max(x.cg_g):.2f} g within {x.limit_g:g} g: no notch")
        if rules is not None and x.notch_depth_db > rules.max_notch_db:
            lim += f" (deeper than the {rules.max_notch_db:g} dB the rules allow)"
        sw = (f"; swept at {x.oct_per_min:g} oct/min: peak {x.sweep_max_g:.3f} g" if x.sweep_peak_g.size else "")
        out.append(f"  {ax:8s} input up to {max(x.input_g):.2f} g -> payload peak {x.peak_g:.3f} g{sw}; {lim}")
        out.append(f"           per band (peak over peak): {_bands(x.reduction)}")
    return out


def _shock_lines(sh) -> list[str]:
    if not sh:
        return []
    x0 = next(iter(sh.values()))
    out = [f"shock (a damped-sine history synthesised to the SRS, Q = {x0.q:g}; the payload's SRS over "
           f"{x0.band_hz[0]:g}-{x0.band_hz[1]:.0f} Hz, the band the model holds)"]
    for ax, x in sh.items():
        out.append(f"  {ax:8s} stroke peak {1e3 * x.stroke_peak_m:.2f} mm, actuator peak {x.force_peak_n:.0f} N; "
                   f"per band (SRS over SRS, peak): {_bands(x.reduction)}")
    return out


def _static_lines(res) -> list[str]:
    if not res.isolated:
        return [f"quasi-static (loads {res.loads_source})",
                "  hard-mounted: no isolator, no sag and no rattle space; the CG load factors are the cases'"]
    if not res.static:
        return ["quasi-static: no design load factors (give --loads a file with a [quasi_static])"]
    out = [f"quasi-static (loads {res.loads_source})",
           "  axial g: static + dynamic, positive in compression",
           f"  {'case':28s} {'axial g':>8s} {'lat g':>6s} {'sag mm':>7s} {'spring kN':>9s} {'actuator N':>10s} "
           f"{'rock mrad':>9s} {'left mm':>8s}"]
    for c in res.static:
        out.append(f"  {c.name[:28]:28s} {c.axial_g:8.2f} {c.lateral_g:6.2f} {1e3 * c.sag_m:7.2f} "
                   f"{1e-3 * c.spring_n:9.2f} {c.actuator_n:10.1f} {1e3 * c.rocking_rad:9.3f} "
                   f"{1e3 * c.rattle_left_m:8.2f}")
    worst = min(res.static, key=lambda c: c.rattle_left_m)
    out.append(f"  rattle space: stop {1e3 * res.stop_m:.1f} mm - sag {1e3 * abs(worst.sag_m):.2f} mm "
               f"({worst.name}) - dynamic {1e3 * res.dynamic_stroke_m:.2f} mm ({res.dynamic_by}) = "
               f"{1e3 * worst.rattle_left_m:.2f} mm" + ("  BOTTOMS OUT" if worst.rattle_left_m < 0 else ""))
    return out


def _frequency_lines(fz: dict) -> list[str]:
    out = []
    for ax in ("axial", "lateral"):
        req = fz.get(f"required_{ax}")
        if req:
            verdict = "meets" if not math.isfinite(fz[ax]) or fz[ax] >= req else "BELOW"  # rigid: no mode
            against = f"{verdict} the launcher's {req:g} Hz"
        else:
            against = "the launcher file states no requirement"
        hard = fz.get(f"hard_{ax}", "rigid")
        hard = f"{hard:.2f} Hz" if isinstance(hard, float) else "no mode carries 5 % of its mass"
        mine = f"{fz[ax]:.2f} Hz" if math.isfinite(fz[ax]) else "none (rigid)"
        out.append(f"  {ax:8s} fundamental {mine} (hard-mounted payload: {hard}); "
                   f"{against}" + (f"; GN&C floor {fz['gnc_floor']:g} Hz" if ax == "lateral" else ""))
    return ["frequency (the isolated system's fundamentals)"] + out


def launch_report(res) -> str:
    """The text ``lvctrl launch`` prints (:class:`~lvctrl.studies._launch_results.LaunchResult`)."""
    lines = []
    if res.provenance is not None:
        lines.append(res.provenance.line())
    lines.append(f"# launcher {res.launcher} sha256:{res.launcher_sha256[:12]} ({res.launcher_source})")
    lines.append(f"launch: {res.design} on {res.launcher_title}, payload {res.mass_kg:.1f} kg "
                 + ("on the isolator" if res.isolated else "hard-mounted"))
    lines += _random_lines(res.random) if res.random else ["random: none in the launcher file"]
    lines += _sine_lines(res.sine, res.rules) if res.sine else ["sine: none in the launcher file"]
    lines += _shock_lines(res.shock) or ["shock: none in the launcher file"]
    lines += _static_lines(res)
    lines += _frequency_lines(res.fundamentals_hz)
    lines += [f"note: {n}" for n in res.notes]
    return "\n".join(lines)


def launch_summary(res) -> dict:
    """The JSON fields of a launch: scalars per environment and axis, the provenance."""
    out = {"design": res.design, "launcher": {"name": res.launcher, "sha256": res.launcher_sha256,
                                              "source": res.launcher_source},
           "payload_mass_kg": res.mass_kg, "random": {}, "sine": {}, "shock": {},
           "quasi_static": {"loads": res.loads_source, "stop_m": res.stop_m, "dynamic_stroke_m": res.dynamic_stroke_m,
                            "dynamic_stroke_from": res.dynamic_by,
                            "cases": [dict(vars(c)) for c in res.static]},
           "fundamentals_hz": dict(res.fundamentals_hz), "notes": list(res.notes)}
    for ax, x in res.random.items():
        out["random"][ax] = {"input_grms": x.input_grms, "exact_grms": dict(x.exact_grms),
                             "force_rms_n": x.exact_force_rms_n, "stroke_rms_m": x.exact_stroke_rms_m,
                             "flown_p95_50": dict(x.flown), "seeds": x.seeds, "reduction": x.reduction}
    for ax, x in res.sine.items():
        out["sine"][ax] = {"peak_g": x.peak_g, "sweep_peak_g": x.sweep_max_g, "notch_depth_db": x.notch_depth_db,
                           "limit_g": x.limit_g, "oct_per_min": x.oct_per_min, "reduction": x.reduction}
    for ax, x in res.shock.items():
        out["shock"][ax] = {"band_hz": list(x.band_hz), "q": x.q, "stroke_peak_m": x.stroke_peak_m,
                            "force_peak_n": x.force_peak_n, "reduction": x.reduction}
    for env in ("random", "sine", "shock"):
        for v in out[env].values():
            v["reduction"] = [dict(b, band_hz=[b["band_hz"][0], b["band_hz"][1]]) for b in v["reduction"]]
    if res.provenance is not None:
        out["provenance"] = res.provenance.summary()
    return out


def _rows(res):
    """(environment, axis, freq_hz, input, response, unit, notched_input, transmissibility)"""
    for ax, x in res.random.items():
        for row in zip(x.freq_hz, x.input_psd_g2_hz, x.response_psd_g2_hz, x.transmissibility):
            yield "random", ax, *row[:3], "g^2/Hz", math.nan, row[3]
    for ax, x in res.sine.items():
        for f, i, n, o, t in zip(x.freq_hz, x.input_g, x.notched_input_g, x.response_g, x.transmissibility):
            yield "sine", ax, f, i, o, "g", n, t
    for ax, x in res.shock.items():
        for f, i, o in zip(x.freq_hz, x.input_srs_g, x.response_srs_g):
            yield "shock", ax, f, i, o, "g", math.nan, math.nan


def _num(v) -> str:
    return f"{v:.6g}" if math.isfinite(v) else ""


def write_launch_csv(res, path) -> None:
    """One row per environment, axis and frequency: ``environment, axis, freq_hz, input,
    response, unit, notched_input`` (the sine's input after its notch), ``transmissibility``
    (:math:`|T|`: the sine's response over its input, the random's :math:`\\sqrt{}` of the PSDs'
    ratio; a shock's SRS ratio is not one, left empty), after a first ``#`` line naming what
    made them; written whole or not at all."""
    with csv_rows(path, res.provenance, f" | launcher {res.launcher} sha256:{res.launcher_sha256[:12]}") as w:
        w.writerow(["environment", "axis", "freq_hz", "input", "response", "unit", "notched_input",
                    "transmissibility"])
        for env, ax, f, i, o, unit, notched, t in _rows(res):
            w.writerow([env, ax, _num(f), _num(i), _num(o), unit, _num(notched), _num(t)])
