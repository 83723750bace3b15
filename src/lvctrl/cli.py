"""The ``lvctrl`` command: argument parsing and calls into the library, nothing more."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from . import __version__
from .outputs import OutputError, WriteError, check_output_dir, check_output_file

# Each command imports what it uses when it runs (inside main's error handling), so
# `lvctrl --help` starts at once and Ctrl-C during the imports is handled too.

#: The most instants a time grid of the CLI may have: a flight's CSV rows (763 s at 1 ms is
#: 763 001), and the instants modes or masses are computed at (90 s at 1 ms is 90 001; 100 000
#: instants of modes take about 4 s and 0.3 GB).
MAX_GRID_POINTS = 1_000_000
MAX_MODE_INSTANTS = 100_000


def _time_grid(start: float, stop: float, step: float, end_s: float, max_points: int = MAX_MODE_INSTANTS):
    """``--from --to --step`` as a time grid, each checked, at most ``max_points``."""
    from .validation import check_grid

    if not 0.0 <= start < end_s:
        raise ValueError(f"--from: got {start!r}; allowed: 0 <= --from < {end_s:g} s (the flight)")
    if not 0.0 <= stop < end_s:
        raise ValueError(f"--to: got {stop!r}; allowed: 0 <= --to < {end_s:g} s (the flight)")
    return check_grid(start, stop, step, unit="s", what="instants", max_points=max_points)


def _add_span(p: argparse.ArgumentParser) -> None:
    p.add_argument("--from", dest="t_from", type=float, default=0.0, help="first time, s (0)")
    p.add_argument("--to", dest="t_to", type=float, default=90.0, help="last time, s (90)")
    p.add_argument("--step", type=float, default=1.0, help="time step, s (1)")
    _add_vehicle(p)


def _cmd_modes(args) -> int:
    from .model.modes import modes
    from .model.vehicle import load_vehicle

    veh = load_vehicle(args.vehicle)
    hist = modes(
        _time_grid(args.t_from, args.t_to, args.step, veh.end_s),
        isolator_hz=args.isolator_hz, damping_ratio=args.damping, vehicle=veh,
        axis="lateral" if args.lateral else "axial", reading=args.reading,
    )
    if args.lateral:
        reading = args.reading or veh.lateral.reading
        print(f"# {veh.name}: lateral (rocking) modes, '{reading}' ring reading; isolator_hz = the "
              f"payload rocking on its ring ({hist.isolator_hz:g} Hz axial isolator, damping ratio "
              f"{hist.isolator_damping_ratio:g}); GN&C floor {veh.lateral.gnc_floor_hz:g} Hz")
        if veh.rocking.defaults:
            print("# [chain] lateral geometry not given, defaults taken (lvctrl.model.rocking):")
            print("\n".join(f"#   {line}" for line in veh.rocking.defaults))
    else:
        print(f"# {veh.name}: axial modes, isolator {hist.isolator_hz:g} Hz, "
              f"damping ratio {hist.isolator_damping_ratio:g}")
    if args.crossings:
        rows = hist.crossings()
        wm = max([9] + [len(m) for m in hist.labels])
        print(f"{'t_s':>9}  {'mode':<{wm}} {'dir':<5} {'crosses':<14} {'at_hz':>7}  note")
        for c in rows:
            note = "across a mass step (staging/jettison)" if c.at_event else ""
            print(f"{c.t_s:9.2f}  {c.mode:<{wm}} {c.direction:<5} {c.target:<14} {c.target_hz:7.2f}  {note}")
        if not rows:
            print("(no crossings in the span)")
    else:
        print(hist.table())
    _write_outputs((args.csv, hist.to_csv), (args.plot, hist.plot))
    return 0


def _write_outputs(*outputs) -> None:
    """Each ``(path, write)`` whose path was given: ``write(path)``, then ``# wrote PATH``."""
    for path, write in outputs:
        if path:
            write(path)
            print(f"# wrote {path}")


def _cmd_flight(args) -> int:
    import numpy as np

    from .flight.ascent import fly, write_flight_csv
    from .flight.orbit import final_orbit, search_orbit
    from .model.vehicle import load_vehicle

    veh = load_vehicle(args.vehicle)
    flight = fly(veh, t_end=args.t_to)
    print(f"# {veh.name}: gravity-turn ascent 0-{flight.t_end_s:g} s")
    print(f"{'event':<30} {'t_s':>8} {'alt_km':>9} {'speed_m_s':>10} {'mach':>6} {'q_kpa':>7} {'axial_g':>8}")
    for ev in flight.events():
        print(f"{ev.name:<30} {ev.t_s:8.2f} {ev.altitude_m / 1e3:9.3f} {ev.speed_m_s:10.1f} "
              f"{ev.mach:6.2f} {ev.q_pa / 1e3:7.2f} {ev.axial_g:8.3f}")
    if args.csv:
        t = _time_grid(0.0, flight.t_end_s, args.step, np.inf, MAX_GRID_POINTS)
        write_flight_csv(flight, t, args.csv)
        print(f"# wrote {args.csv}")
    if args.plot:
        from .plotting import plot_flight

        plot_flight(flight, args.plot)
        print(f"# wrote {args.plot}")
    if flight.impact_s is not None:
        print(f"# the vehicle falls back and hits the ground at t = {flight.impact_s:.2f} s")
        return 3
    if args.orbit:
        el, _ = final_orbit(veh)
        print(f"# end of the last burn: {el.summary()}")
        if not el.in_orbit:
            best, el2 = search_orbit(veh)
            print(f"# highest orbit by pitch gain and last-stage ignition: pitch gain "
                  f"{best.ascent.pitch_gain_rad:.6f} rad (file: {veh.ascent.pitch_gain_rad:g}), "
                  f"{best.stages[-1].name} ignition {best.stages[-1].ignition_s:.2f} s "
                  f"(file: {veh.stages[-1].ignition_s:g} s)")
            print(f"#   {el2.summary()}")
    return 0


def _cmd_design(args) -> int:
    from .design import analysis
    from .design.controllers import load_design, loop_transfer
    from .model.vehicle import load_vehicle

    veh = load_vehicle(args.vehicle)
    if (args.schedule is None) != (args.out is None):
        raise ValueError("--schedule, --out: got one without the other; allowed: both (the instants and the "
                         "file to write the scheduled design to)")
    d = load_design(args.design, veh)
    if args.schedule is not None:
        from .design.controllers import save_design

        times = _parse_times(args.schedule, "--schedule", analysis.MAX_SCHEDULE_POINTS)
        try:
            analysis.check_schedule_times(times, veh)
        except ValueError as err:
            raise ValueError(f"--schedule: {str(err).removeprefix('times_s: ')}") from None
        d = analysis.schedule_design(d, times, mode=args.schedule_mode, vehicle=veh)
        save_design(d, args.out, vehicle=veh)
        print(f"# wrote {args.out}: {d.name}, {len(d.schedule)} points {d.schedule[0].t_s:g}-"
              f"{d.schedule[-1].t_s:g} s ({d.schedule_mode})")
    print(analysis.design_report(d, vehicle=veh))
    if args.bode or args.rlocus or args.nyquist:
        if d.controller_type == "none":
            raise ValueError(f"--bode/--rlocus/--nyquist: got the passive design {d.name!r}; allowed: a design "
                             "with a controller (the loop is broken at its actuator)")
        from .plotting import plot_bode, plot_nyquist, plot_root_locus

        loop = loop_transfer(d, vehicle=veh)
        if args.bode:
            plot_bode(loop, args.bode, title=f"{d.name}: loop -K G at {d.design_time_s:g} s",
                      margins=analysis.stability_margins(d, vehicle=veh))
            print(f"# wrote {args.bode}")
        if args.rlocus:
            plot_root_locus(loop, args.rlocus,
                            title=f"{d.name}: root locus of 1 + k L, k from 0 to 100 (k = 1: the design)")
            print(f"# wrote {args.rlocus}")
        if args.nyquist:
            plot_nyquist(loop, args.nyquist, title=f"{d.name}: Nyquist of L at {d.design_time_s:g} s")
            print(f"# wrote {args.nyquist}")
    if args.robust:
        print(analysis.robustness_report(d, analysis.robustness(d, vehicle=veh), vehicle=veh))
    return 0


def _parse_times(text: str, option: str, max_points: int) -> list[float]:
    """``START:END:STEP`` (s) as the instants START, START + STEP .. END (at most ``max_points``,
    counted before any is made)."""
    import math

    try:
        a, b, step = (float(v) for v in text.split(":"))
    except ValueError:
        raise ValueError(f"{option}: got {text!r}; allowed: START:END:STEP in s (e.g. 0:90:10)") from None
    if not (all(math.isfinite(v) for v in (a, b, step)) and step > 0 and b >= a >= 0):
        raise ValueError(f"{option}: got {text!r}; allowed: finite 0 <= START <= END and STEP > 0")
    n = math.floor((b - a) / step + 1e-9) + 1
    if n > max_points:
        raise ValueError(f"{option}: got {text!r}, {n:.3g} instants; allowed: at most {max_points} (a larger STEP)")
    return [a + i * step for i in range(n)]


def _parse_span(text: str, option: str = "--span", what: str = "START:END in s (e.g. 0:90)") -> tuple[float, float]:
    try:
        a, b = text.split(":")
        return float(a), float(b)
    except ValueError:
        raise ValueError(f"{option}: got {text!r}; allowed: {what}") from None


def _cmd_verify(args) -> int:
    from .model.vehicle import load_vehicle
    from .sim.engine import check_points_per_hold
    from .sim.results import check_window
    from .sim.verify import verify
    from .validation import check_positive

    window = None if args.srs is None else _parse_span(args.srs, "--srs")
    if window is not None:
        check_window(*window, _parse_span(args.span))
    if args.srs_csv and window is None:
        raise ValueError(f"--srs-csv: got {args.srs_csv!r} without --srs; allowed: with --srs START:END")
    check_positive("--srs-q", args.srs_q)
    points = check_points_per_hold(_points(args, FIGURE_POINTS_PER_HOLD if args.plot else 1), "--points-per-hold")
    result = verify(args.design, span_s=_parse_span(args.span), seed=args.seed,
                    coupled=args.coupled, lateral=not args.no_lateral,
                    vehicle=load_vehicle(args.vehicle), points_per_hold=points,
                    srs_window=window)
    print(result.report())
    shock = None
    if window is not None:
        shock = result.srs(window, q=args.srs_q)
        print(shock.report())
    if args.json:
        result.to_json(args.json, shock=shock)
        print(f"# wrote {args.json}")
    if args.srs_csv:
        shock.to_csv(args.srs_csv)
        print(f"# wrote {args.srs_csv}")
    if args.npz:
        result.to_npz(args.npz)
        print(f"# wrote {args.npz}")
    if args.csv:
        result.to_csv(args.csv)
        print(f"# wrote {args.csv}")
    if args.plot:
        for p in result.plot(args.plot).values():
            print(f"# wrote {p}")
        if shock is not None:
            print(f"# wrote {shock.plot(Path(args.plot) / f'{result.design}_srs.png')}")
    return 0 if result.ok else 3


def _cmd_compare(args) -> int:
    import glob

    from .model.vehicle import load_vehicle
    from .studies.compare import compare, format_table, write_csv

    paths = []
    for pattern in args.designs:
        hits = sorted(glob.glob(pattern))
        if not hits and not Path(pattern).is_file():
            raise ValueError(f"designs: got {pattern!r}, which matches no design file; allowed: "
                             "design files (TOML) or globs that match some")
        paths += hits if hits else [pattern]
    if (args.mpe_csv or args.mpe_plot) and not args.mpe:
        raise ValueError("--mpe-csv, --mpe-plot: given without --mpe; allowed: with --mpe")
    from .sim.engine import check_points_per_hold

    points = check_points_per_hold(_points(args, FIGURE_POINTS_PER_HOLD if args.mpe else 1), "--points-per-hold")
    rows = compare(paths, seeds=args.seeds, span_s=_parse_span(args.span), workers=args.workers,
                   progress=not args.quiet, scheduler=args.scheduler, lateral=not args.no_lateral,
                   vehicle=load_vehicle(args.vehicle), mpe=args.mpe, points_per_hold=points,
                   srs_window=None if args.srs is None else _parse_span(args.srs, "--srs"), srs_q=args.srs_q)
    print(f"# {len(rows)} designs, {args.seeds} noise seeds (the same for every design), span "
          f"{args.span} s; mean ± 95 % interval")
    print(format_table(rows, markdown=args.markdown))
    from .studies.compare import format_schedule_report

    report = format_schedule_report(rows)
    if report:
        print(report)
    if args.csv:
        write_csv(rows, args.csv)
        print(f"# wrote {args.csv}")
    if args.srs is not None:
        from .studies.compare import format_srs

        print(format_srs([rows[0].baseline_srs] + [r.srs for r in rows], markdown=args.markdown))
    if args.mpe:
        from .studies.mpe import format_mpe, write_mpe_csv

        limits = [rows[0].baseline_mpe] + [r.mpe for r in rows]
        for component in limits[0].band_g2_hz:  # payload, sub and, flown laterally, payload_lateral
            print(format_mpe(limits, component, markdown=args.markdown))
        if args.mpe_csv:
            write_mpe_csv(limits, args.mpe_csv)
            print(f"# wrote {args.mpe_csv}")
        if args.mpe_plot:
            from .plotting import plot_mpe

            plot_mpe(limits, args.mpe_plot)
            print(f"# wrote {args.mpe_plot}")
    return 0


def _cmd_sweep(args) -> int:
    from .model.vehicle import load_vehicle
    from .studies.sweeps import (
        frequency_grid,
        sweep_crossover,
        sweep_hybrid,
        sweep_lateral,
        sweep_passive,
        sweep_sub,
    )
    from .validation import check_damping_ratio

    common = {"seeds": args.seeds, "span_s": _parse_span(args.span), "workers": args.workers,
              "scheduler": args.scheduler, "progress": not args.quiet,
              "vehicle": load_vehicle(args.vehicle)}
    freqs = frequency_grid(args.t_from, args.t_to, args.step)
    if args.kind == "passive":
        try:
            dampings = [float(v) for v in args.damping.split(",")]
        except ValueError:
            raise ValueError(f"--damping: got {args.damping!r}; allowed: a comma-separated list of "
                             "damping ratios") from None
        result = sweep_passive(freqs, [check_damping_ratio("--damping", z) for z in dampings], **common)
    elif args.kind == "hybrid":
        result = sweep_hybrid(args.controller, freqs, **common)
    elif args.kind == "crossover":
        result = sweep_crossover(freqs, seeds=args.seeds, span_s=common["span_s"],
                                 vehicle=common["vehicle"])
    elif args.kind == "lateral":
        try:
            zeta = float(args.damping)
        except ValueError:
            raise ValueError(f"--damping: got {args.damping!r}; allowed: one damping ratio for a "
                             "lateral sweep") from None
        result = sweep_lateral(freqs, damping_ratio=check_damping_ratio("--damping", zeta), **common)
    else:
        result = sweep_sub(freqs, isolator_hz=args.isolator_hz, **common)
    print(result.table())
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    stem = f"sweep_{args.kind}" + (f"_{args.controller}" if args.kind == "hybrid" else "")
    result.to_csv(out / f"{stem}.csv")
    result.plot(out / f"{stem}.png")
    print(f"# wrote {out / (stem + '.csv')} and {out / (stem + '.png')}")
    return 0


def _free_arg(text: str):
    """``--free kp,ki,isolator_hz=20:40``: names, each with optional ``=LO:HI`` bounds."""
    free = {}
    for item in (x.strip() for x in text.split(",")):
        if not item:
            continue
        name, eq, bounds = item.partition("=")
        if not eq:
            free[name] = None
            continue
        try:
            lo, hi = (float(b) for b in bounds.split(":"))
        except ValueError:
            raise ValueError(f"--free: got {item!r}; allowed: NAME or NAME=LO:HI (numbers)") from None
        free[name] = (lo, hi)
    return free


def _masses_arg(text: str | None):
    """``--payload-mass LO:HI:N`` (N masses, evenly spaced) or ``M1,M2,...``, kg."""
    if text is None:
        return None
    try:
        if ":" in text:
            lo, hi, count = text.split(":")
            n = int(count)
            if n < 1:
                raise ValueError
            return [float(lo)] if n == 1 else [float(lo) + i * (float(hi) - float(lo)) / (n - 1) for i in range(n)]
        return [float(m) for m in text.split(",")]
    except ValueError:
        raise ValueError(f"--payload-mass: got {text!r}; allowed: LO:HI:N (N >= 1 masses) or M1,M2,..., "
                         "kg") from None


#: the constraint options of ``lvctrl tune``: option attribute -> (constraint, scale to SI)
TUNE_LIMITS = {"max_force_rms_n": ("actuator_rms_n", 1.0), "max_force_peak_n": ("actuator_peak_n", 1.0),
               "max_stroke_mm": ("peak_stroke_m", 1e-3), "max_power_w": ("actuator_power_rms_w", 1.0),
               "max_sub_g": ("sub_rms_g", 1.0), "min_phase_margin_deg": ("min_phase_margin_deg", 1.0),
               "min_gain_margin_db": ("min_gain_margin_db", 1.0),
               "min_disk_gain_margin_db": ("min_disk_gain_margin_db", 1.0),
               "min_disk_phase_margin_deg": ("min_disk_phase_margin_deg", 1.0)}


def _cmd_tune(args) -> int:
    import os

    from .model.vehicle import load_vehicle
    from .studies.tune import tune
    from .validation import check_positive

    limits = {}
    for attr, (name, scale) in TUNE_LIMITS.items():
        value = getattr(args, attr)
        if value is not None:
            option = "--" + attr.replace("_", "-")
            limits[name] = (value if name.startswith("min_") else check_positive(option, value)) * scale
    vehicles = [load_vehicle(v) for v in args.vehicle] if args.vehicle else None
    result = tune(args.design, _free_arg(args.free), objective=args.objective, constraints=limits,
                  seeds=args.seeds, held_out=args.held_out, budget=args.budget, rng=args.seed,
                  vehicles=vehicles, span_s=_parse_span(args.span), checkpoint=args.checkpoint,
                  payload_masses_kg=_masses_arg(args.payload_mass), srs_window_s=_parse_span(args.srs, "--srs"),
                  srs_band_hz=_parse_span(args.srs_band, "--srs-band", "LO:HI in Hz (e.g. 5:640)"),
                  srs_q=args.srs_q, scheduler=args.scheduler,
                  workers=args.workers or os.cpu_count() or 1, progress=not args.quiet, name=args.name)
    print(result.report())
    _write_outputs((args.history, result.to_csv), (args.convergence, result.plot_convergence),
                   (args.pareto, lambda path: result.plot_pareto(path, against=args.pareto_against)))
    if not result.feasible:
        print(f"# no feasible candidate: {args.out} not written", file=sys.stderr)
        return 3
    result.save(args.out)
    print(f"# wrote {args.out}")
    return 0


def _cmd_reproduce(args) -> int:
    from .model.vehicle import load_vehicle
    from .sim.engine import check_points_per_hold
    from .studies.reproduce import reproduce

    points = check_points_per_hold(_points(args, 1), "--points-per-hold")
    path = reproduce(args.out, seeds=args.seeds, workers=args.workers, scheduler=args.scheduler,
                     progress=not args.quiet, vehicle=load_vehicle(args.vehicle),
                     points_per_hold=points)
    print(f"# wrote {path} and its figures")
    return 0


def _cmd_masses(args) -> int:
    from .model.massprops import COMPONENTS, component_masses
    from .model.vehicle import load_vehicle

    veh = load_vehicle(args.vehicle)
    times = _time_grid(args.t_from, args.t_to, args.step, veh.end_s)
    if args.lateral and veh.chain is not None:  # the rocking bodies of an N-DoF [chain]
        from .model.bodies import body_arrays
        from .model.inertia import lateral_properties_many

        b = body_arrays(lateral_properties_many(times, veh), veh)
        rock = veh.rocking
        print("# rocking bodies (lvctrl.model.rocking): mass, centre and hinge height from the base of stage 1, "
              "pitch inertia about the centre" + (" (the payload's in its planar matrices)" if rock.planar else ""))
        wb = max(8, *(len(n) for n in rock.bodies))
        print(f"{'t_s':>8} {'body':<{wb}} {'mass_kg':>12} {'centre_m':>9} {'hinge_m':>9} {'J_kg_m2':>12}")
        for k, t in enumerate(times):
            for i, name in enumerate(rock.bodies):
                print(f"{t:8.2f} {name:<{wb}} {b['mass_kg'][k, i]:12.2f} {b['centre_m'][k, i]:9.3f} "
                      f"{b['reference_m'][k, i]:9.3f} {b['own_kg_m2'][k, i]:12.5g}")
        return 0
    if args.lateral:
        from .model.inertia import lateral_properties

        print("# pitch inertias about the vehicle CM (Eq. 17-18, parallel axes), kg m^2; "
              "heights from the base of stage 1, m")
        cols = [f"I_{c}" for c in COMPONENTS] + ["I_V", "z_cm_m", "z_inert_m", "z_payload_m"]
        print(f"{'t_s':>8} " + " ".join(f"{c:>12}" for c in cols))
        for t in times:
            lp = lateral_properties(float(t), veh)
            vals = list(lp.inertia_about_vehicle_cm_kg_m2) + [lp.vehicle_inertia_kg_m2]
            print(f"{t:8.2f} " + " ".join(f"{v:12.5g}" for v in vals)
                  + f" {lp.vehicle_cm_m:12.4f} {lp.cm_m[2]:12.4f} {lp.cm_m[3]:12.4f}")
        return 0
    m = component_masses(times, veh)
    if veh.chain is not None:  # an N-DoF [chain]: its launch-vehicle masses, the payload as a whole
        lay = veh.axial_layout
        lv = [i for i, c in enumerate(lay.component) if c >= 0]
        mass = lay.mass_matrices(m.as_array(), m.stage_index)
        print(f"# {veh.name}: the [chain]'s launch-vehicle masses (shares of Lower, Upper, Inert), kg")
        cols = [f"{lay.nodes[i]}_kg" for i in lv] + ["payload_kg", "total_kg"]
        print(f"{'t_s':>8} " + " ".join(f"{c:>14}" for c in cols))
        for k, t in enumerate(m.t_s):
            vals = [mass[k, i, i] for i in lv] + [veh.payload.mass_kg, m.total_kg[k]]
            print(f"{t:8.2f} " + " ".join(f"{v:14.2f}" for v in vals))
        if veh.chain.payload is not None:
            _print_payload_checks(veh.chain.payload)
        return 0
    cols = [f"{c}_kg" for c in COMPONENTS] + ["total_kg"]
    print(f"{'t_s':>8} " + " ".join(f"{c:>12}" for c in cols))
    for k, t in enumerate(m.t_s):
        vals = list(m.as_array()[k]) + [m.total_kg[k]]
        print(f"{t:8.2f} " + " ".join(f"{v:12.2f}" for v in vals))
    return 0


def _print_payload_checks(pm) -> None:
    """The checks of a delivered payload model: mass, rigid body, modal effective masses."""
    from .model.structure import payload_checks

    c = payload_checks(pm)
    print(f"# the payload's matrices ({pm.source}): {len(pm.names)} DoF, interface first; mass properties, "
          "and the modes with the interface held")
    print(f"rigid-body mass r^T M r {c.mass_kg:.4f} kg; rigid-body check max |K r| {c.rigid_residual_n_m:.3g} N/m")
    print(f"{'mode':>14} {'freq_hz':>10} {'eff_mass_kg':>12} {'share_%':>8} {'cum_%':>7}")
    cum = 0.0
    for name, f, m in zip(c.names, c.mode_hz, c.effective_mass_kg):
        cum += m
        print(f"{name:>14} {f:10.4f} {m:12.4f} {100 * m / c.mass_kg:8.2f} {100 * cum / c.mass_kg:7.2f}")
    print(f"{'residual':>14} {'':>10} {c.residual_mass_kg:12.4f} {100 * c.residual_mass_kg / c.mass_kg:8.2f} "
          f"{'100.00':>7}")


def _cmd_export(args) -> int:
    from .design.controllers import load_design
    from .design.export import export_c
    from .model.vehicle import load_vehicle

    veh = load_vehicle(args.vehicle)
    design = load_design(args.design, veh)
    for path in export_c(design, args.c, dt_s=args.dt, method=args.method, vehicle=veh):
        print(f"# wrote {path}")
    return 0


def _parser_export(sub) -> None:
    from .design.export import C_METHODS

    p = sub.add_parser("export", help="the design's controller as a C99 module for the flight computer")
    p.add_argument("design", help="design file (TOML) with a controller")
    p.add_argument("--c", required=True, help="folder for <name>.h and <name>.c")
    p.add_argument("--dt", type=float, default=None,
                   help="period of a continuous controller's discretisation, s (default the 1/400 s hold)")
    p.add_argument("--method", choices=C_METHODS, default="tustin", help="discretisation (tustin)")
    _add_vehicle(p)
    p.set_defaults(func=_cmd_export)


def _cmd_specs(args) -> int:
    from .design.controllers import load_design
    from .model.vehicle import load_vehicle
    from .plotting import spec_figures
    from .studies.specs import specs, write_specs

    veh = load_vehicle(args.vehicle)
    design = load_design(args.design, veh)
    window = _parse_span(args.srs, "--srs")
    s = specs(design, seeds=args.seeds, span_s=_parse_span(args.span, "--span"), srs_window=window,
              srs_q=args.srs_q, shock_margin_db=args.shock_margin_db, c2=args.c2, rolloff_n=args.rolloff_n,
              workers=args.workers, scheduler=args.scheduler, vehicle=veh, progress=not args.quiet)
    print("\n".join(s.report()))
    for path in write_specs(s, args.out) + list(spec_figures(s, args.out).values()):
        print(f"# wrote {path}")
    return 0


def _parser_specs(sub) -> None:
    p = sub.add_parser("specs", help="random-vibration, shock and force-limit test specifications from the flights")
    p.add_argument("design", help="design file (TOML)")
    _add_run_options(p, seeds=20)
    p.add_argument("--srs", default="80:83", help="shock window START:END, s (80:83, staging)")
    p.add_argument("--srs-q", type=float, default=10.0, help="shock spectrum quality factor (10)")
    p.add_argument("--shock-margin-db", type=float, default=3.0, help="margin over the P95/50 SRS, dB (3)")
    p.add_argument("--c2", type=float, default=2.0, help="semi-empirical force limit C^2 (2)")
    p.add_argument("--rolloff-n", type=float, default=1.0, help="force limit roll-off exponent n (1)")
    p.add_argument("--out", default="out", help="folder for the CSV tables and figures (out/)")
    p.set_defaults(func=_cmd_specs)


def _parser_tune(sub) -> None:
    p = sub.add_parser("tune", help="tune a design's free numbers on the full flight (P95/50 over seeds)")
    p.add_argument("design", help="the start design file (TOML)")
    p.add_argument("--free", required=True,
                   help="free parameters, comma-separated, each NAME or NAME=LO:HI (e.g. "
                        "kp,ki,kd,isolator_hz=20:40,isolator_damping); default bounds: gains x/÷10, "
                        "frequencies x/÷3, isolator damping 0.005-0.7")
    p.add_argument("--objective", default="payload_p95",
                   help="what is minimised: [W*]<metric>_<mean|p95> joined by + (payload_p95); metrics "
                        "payload, sub, force, stroke, power, a run metric's name, or payload_srs, sub_srs (the "
                        "peak SRS over --srs-band in the --srs window)")
    p.add_argument("--seeds", type=int, default=8, help="search seeds 0..N-1, the same for every candidate (8)")
    p.add_argument("--held-out", type=int, default=32,
                   help="held-out seeds the result and the start are flown on afterwards (32; 0 none)")
    p.add_argument("--budget", type=int, default=400, help="the most candidates evaluated, in whole generations (400)")
    p.add_argument("--max-force-rms-n", type=float, default=None, help="actuator RMS force limit, N (P95/50)")
    p.add_argument("--max-force-peak-n", type=float, default=None, help="actuator peak force limit, N (P95/50)")
    p.add_argument("--max-stroke-mm", type=float, default=None, help="peak isolator stroke limit, mm (P95/50)")
    p.add_argument("--max-power-w", type=float, default=None, help="actuator RMS power limit, W (P95/50)")
    p.add_argument("--max-sub-g", type=float, default=None, help="sub-component RMS limit, g (P95/50)")
    p.add_argument("--min-phase-margin-deg", type=float, default=None,
                   help="least frozen phase margin at 0, 10, ... 90 s, deg")
    p.add_argument("--min-gain-margin-db", type=float, default=None,
                   help="least frozen gain margin at 0, 10, ... 90 s, dB")
    p.add_argument("--min-disk-gain-margin-db", type=float, default=None,
                   help="least symmetric disk margin's gain margin at 0, 10, ... 90 s, dB")
    p.add_argument("--min-disk-phase-margin-deg", type=float, default=None,
                   help="least symmetric disk margin's phase margin at 0, 10, ... 90 s, deg")
    p.add_argument("--span", default="0:90", help="START:END in s (0:90)")
    p.add_argument("--srs", default="80:83", help="the shock metrics' window START:END, s (80:83, staging)")
    p.add_argument("--srs-band", default="5:640", help="the shock metrics' band LO:HI, Hz (5:640)")
    p.add_argument("--srs-q", type=float, default=10.0, help="the shock metrics' quality factor (10)")
    p.add_argument("--vehicle", action="append", default=None,
                   help="vehicle TOML file or shipped name (thesis, ndof); several times: the worst counts")
    p.add_argument("--payload-mass", default=None, metavar="LO:HI:N",
                   help="score each vehicle with its payload at N masses LO..HI kg (or M1,M2,...), the "
                        "isolator the same spring and damper on each; the worst counts")
    p.add_argument("--seed", type=int, default=0, help="the search's random seed (0)")
    p.add_argument("--workers", type=int, default=None, help="processes (default: all cores)")
    p.add_argument("--scheduler", default=None, help="Dask scheduler address (tcp://host:port)")
    p.add_argument("--checkpoint", default=None, help="file the candidates are kept in; a tune resumes from it")
    p.add_argument("--out", default="tuned.toml", help="the tuned design file (tuned.toml)")
    p.add_argument("--name", default=None, help="the tuned design's name (<start>_tuned)")
    p.add_argument("--history", default=None, help="CSV file of every candidate evaluated")
    p.add_argument("--convergence", default=None, help="figure of the best objective against candidates")
    p.add_argument("--pareto", default=None, help="figure of the objective against --pareto-against")
    p.add_argument("--pareto-against", choices=("force", "stroke", "power"), default="force",
                   help="the Pareto figure's other axis (force)")
    p.add_argument("--quiet", action="store_true", help="no progress line")
    p.set_defaults(func=_cmd_tune)


def _add_run_options(p: argparse.ArgumentParser, *, seeds: int, span: bool = True) -> None:
    """Options of the commands that run many verifications: seeds, span, where to run."""
    p.add_argument("--seeds", type=int, default=seeds, help=f"noise seeds 0..N-1 ({seeds})")
    if span:
        p.add_argument("--span", default="0:90", help="START:END in s (0:90)")
    p.add_argument("--workers", type=int, default=None, help="processes (default: all cores)")
    p.add_argument("--scheduler", default=None, help="Dask scheduler address (tcp://host:port)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    _add_vehicle(p)


#: The records' points per hold of figures and environment limits unless --points-per-hold says:
#: 800 Hz, whose 400 Hz Nyquist frequency shows the hard mount's 209 Hz mode (the mid-hold
#: samples fold it to 191 Hz)
FIGURE_POINTS_PER_HOLD = 2


def _points(args, default: int):
    """``--points-per-hold`` as given, else ``default``."""
    return default if args.points_per_hold is None else args.points_per_hold


def _add_points(p: argparse.ArgumentParser, default_text: str = "1, the mid-hold samples") -> None:
    p.add_argument("--points-per-hold", type=int, default=None, metavar="K",
                   help="records at K points of every 1/400 s hold (1, 2, 4, 8, 16, 32): arrays, PSDs and "
                        "spectrograms at K x 400 Hz (the RMS is the continuous signals' whatever K); default "
                        + default_text)


def _add_vehicle(p: argparse.ArgumentParser) -> None:
    p.add_argument("--vehicle", default=None,
                   help="vehicle TOML file, or a shipped one: thesis (default), ndof (an N-DoF example)")


def _parser_modes(sub) -> None:
    p = sub.add_parser("modes", help="time-varying axial (or lateral) modal frequencies, tracked by shape")
    _add_span(p)
    p.add_argument("--lateral", action="store_true",
                   help="the lateral (rocking) chain of Eq. 13 instead of the axial one")
    p.add_argument("--reading", choices=("ring", "thesis"), default=None,
                   help="lateral: ring law r^2 K/2 (ring, default) or Eq. 16 as printed (thesis)")
    p.add_argument("--isolator-hz", type=float, default=None,
                   help="isolator frequency, Hz (default: the 200 Hz hard mount)")
    p.add_argument("--damping", type=float, default=None,
                   help="isolator damping ratio in [0, 1) (default 0.01)")
    p.add_argument("--csv", default=None, help="write t_s,lv1_hz,lv2_hz,isolator_hz,sub_hz")
    p.add_argument("--plot", default=None, help="write a frequency-vs-time figure (PNG, PDF)")
    p.add_argument("--crossings", action="store_true",
                   help="list when a mode crosses the sub-component, resonant-burn, isolator or GN&C-floor frequency")
    p.set_defaults(func=_cmd_modes)


def _parser_flight(sub) -> None:
    p = sub.add_parser("flight", help="gravity-turn ascent: event table, CSV, figure, orbit check")
    p.add_argument("--to", dest="t_to", type=float, default=90.0, help="end time, s (90)")
    p.add_argument("--step", type=float, default=0.1, help="CSV time step, s (0.1)")
    _add_vehicle(p)
    p.add_argument("--csv", default=None,
                   help="write t_s,altitude_m,speed_m_s,mach,q_pa,axial_g,mass_kg,thrust_n,...")
    p.add_argument("--plot", default=None, help="write altitude/speed/Mach/q/axial g/Eq. 19 figure")
    p.add_argument("--orbit", action="store_true",
                   help="fly to the end of the last burn, report the orbit, search one if none")
    p.set_defaults(func=_cmd_flight)


def _parser_design(sub) -> None:
    p = sub.add_parser("design", help="poles, margins, PPF check and robustness of a design file")
    p.add_argument("design", help="design file (TOML), e.g. designs/ppf_thesis_32hz.toml")
    p.add_argument("--bode", default=None, help="write the loop's Bode diagram (PNG)")
    p.add_argument("--rlocus", default=None, help="write the loop's root locus (PNG)")
    p.add_argument("--nyquist", default=None, help="write the loop's Nyquist diagram (PNG)")
    p.add_argument("--robust", action="store_true",
                   help="stability, mode damping and margins (axial and rocking) at every second 0-90 s")
    p.add_argument("--schedule", default=None, metavar="START:END:STEP",
                   help="redesign the controller at these instants (s) as a gain schedule "
                        "(lvctrl.schedule) and write it with --out")
    p.add_argument("--schedule-mode", default="interpolate", choices=("interpolate", "hold"),
                   help="fly the schedule interpolated between its points (default) or held")
    p.add_argument("--out", default=None, help="the scheduled design file to write (TOML)")
    _add_vehicle(p)
    p.set_defaults(func=_cmd_design)


def _parser_verify(sub) -> None:
    p = sub.add_parser("verify", help="fly a design through the full nonlinear flight")
    p.add_argument("design", help="design file (TOML)")
    p.add_argument("--seed", type=int, default=0, help="noise seed (0)")
    p.add_argument("--span", default="0:90", help="START:END in s (0:90)")
    p.add_argument("--coupled", action="store_true",
                   help="put the vibration forces into the ascent's speed equation")
    p.add_argument("--plot", default=None, help="directory for PSD, spectrogram, ratio, history")
    p.add_argument("--json", default=None, help="write the summary as JSON")
    p.add_argument("--npz", default=None, help="write the time histories (.npz)")
    p.add_argument("--csv", default=None, help="write the time histories (.csv)")
    p.add_argument("--no-lateral", action="store_true",
                   help="skip the lateral (rocking) model: fairing envelope and GN&C floor checks")
    p.add_argument("--srs", default=None, metavar="START:END",
                   help="shock response spectra of the payload and sub-component over this window, s "
                        "(e.g. 80:83 for staging), in the report, the JSON and --plot")
    p.add_argument("--srs-q", type=float, default=10.0, help="SRS quality factor (10)")
    p.add_argument("--srs-csv", default=None, help="write the SRS table (.csv); needs --srs")
    _add_points(p, f"1, the mid-hold samples ({FIGURE_POINTS_PER_HOLD} with --plot: figures to "
                f"{FIGURE_POINTS_PER_HOLD * 200} Hz)")
    _add_vehicle(p)
    p.set_defaults(func=_cmd_verify)


def _parser_compare(sub) -> None:
    p = sub.add_parser("compare", help="comparison table of designs over noise seeds")
    p.add_argument("designs", nargs="+", help="design files or globs, e.g. 'designs/*.toml'")
    _add_run_options(p, seeds=4)
    p.add_argument("--markdown", action="store_true", help="print a Markdown table")
    p.add_argument("--csv", default=None, help="write the table as CSV")
    p.add_argument("--no-lateral", action="store_true",
                   help="leave out the lateral columns (payload-top displacement, GN&C floor)")
    p.add_argument("--mpe", action="store_true",
                   help="also the P95/50 maximum predicted environment of each design and the baseline "
                        "over the seeds: per 1/3-octave band (PSD and 1 s maximax PSD) and RMS")
    p.add_argument("--mpe-csv", default=None, help="write the P95/50 table (.csv); needs --mpe")
    p.add_argument("--mpe-plot", default=None, help="figure of the P95/50 envelopes (.png); needs --mpe")
    p.add_argument("--srs", default=None, metavar="START:END",
                   help="also each design's and the baseline's shock response spectra over this window, s "
                        "(e.g. 80:83): each seed's peak, mean ± 95 %% interval")
    p.add_argument("--srs-q", type=float, default=10.0, help="SRS quality factor (10)")
    _add_points(p, f"1, the mid-hold samples ({FIGURE_POINTS_PER_HOLD} with --mpe: bands to "
                f"{FIGURE_POINTS_PER_HOLD * 200} Hz)")
    p.set_defaults(func=_cmd_compare)


def _parser_sweep(sub) -> None:
    p = sub.add_parser("sweep", help="passive, hybrid, sub-component, PSD-crossover or lateral sweeps")
    p.add_argument("kind", choices=("passive", "hybrid", "sub", "crossover", "lateral"))
    p.add_argument("--from", dest="t_from", type=float, default=25.0, help="first frequency, Hz")
    p.add_argument("--to", dest="t_to", type=float, default=40.0, help="last frequency, Hz")
    p.add_argument("--step", type=float, default=1.0, help="frequency step, Hz")
    p.add_argument("--damping", default="0.01", help="passive: isolator damping ratio(s), comma-separated")
    p.add_argument("--controller", default="pid", choices=("pid", "ppf", "lqg"), help="hybrid: controller")
    p.add_argument("--isolator-hz", type=float, default=30.0, help="sub: the passive isolator, Hz")
    _add_run_options(p, seeds=1)
    p.add_argument("--out", default="out", help="directory for the table (CSV) and figure (out)")
    p.set_defaults(func=_cmd_sweep)


def _parser_reproduce(sub) -> None:
    p = sub.add_parser("reproduce", help="the thesis's chapter 3 beside lvctrl's numbers")
    p.add_argument("--out", default="out", help="directory for reproduction.md and figures (out; "
                   "the shipped report is docs/, written only when asked: --out docs)")
    _add_run_options(p, seeds=4, span=False)
    _add_points(p)
    p.set_defaults(func=_cmd_reproduce)


def _parser_masses(sub) -> None:
    p = sub.add_parser("masses", help="component masses vs time (Mass Properties block)")
    _add_span(p)
    p.add_argument("--lateral", action="store_true",
                   help="pitch inertias about the vehicle CM and the CM heights instead")
    p.set_defaults(func=_cmd_masses)


class UsageError(ValueError):
    """A command line argparse refused: one line, naming the command and how to get help."""


class _Parser(argparse.ArgumentParser):
    """argparse with no abbreviations (``--seed`` is not ``--seeds``) and its errors as one
    line (:class:`UsageError`) instead of a usage block."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)

    def error(self, message: str):
        raise UsageError(f"{message} (see {self.prog} --help)")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="lvctrl",
        description="Whole-spacecraft launch vibration isolation: plants, modes, designs, verification.",
    )
    parser.add_argument("--version", action="version", version=f"lvctrl {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    _parser_modes(sub)
    _parser_flight(sub)
    _parser_design(sub)
    _parser_verify(sub)
    _parser_compare(sub)
    _parser_sweep(sub)
    _parser_reproduce(sub)
    _parser_masses(sub)
    _parser_export(sub)
    _parser_specs(sub)
    _parser_tune(sub)
    return parser


#: Output options of each command: "file" (its folder is created if need be) or "dir".
OUTPUTS = {
    "modes": {"csv": "file", "plot": "file"},
    "flight": {"csv": "file", "plot": "file"},
    "design": {"bode": "file", "rlocus": "file", "nyquist": "file", "out": "file"},
    "verify": {"json": "file", "npz": "file", "csv": "file", "plot": "dir", "srs_csv": "file"},
    "compare": {"csv": "file", "mpe_csv": "file", "mpe_plot": "file"},
    "sweep": {"out": "dir"},
    "reproduce": {"out": "dir"},
    "export": {"c": "dir"},
    "specs": {"out": "dir"},
    "tune": {"out": "file", "history": "file", "convergence": "file", "pareto": "file",
             "checkpoint": "file"},
}


def check_outputs(args) -> None:
    """Check every output location of the command before anything is computed."""
    for attr, kind in OUTPUTS.get(args.command, {}).items():
        value = getattr(args, attr, None)
        if value is None:
            continue
        option = f"--{attr.replace('_', '-')}"
        if kind == "dir":
            check_output_dir(value, option)
        else:
            check_output_file(value, option)


def _interrupted(err: BaseException) -> bool:
    """Ctrl-C, also when it surfaces through a compiled kernel as a SystemError."""
    while err is not None:
        if isinstance(err, KeyboardInterrupt):
            return True
        err = err.__cause__ or err.__context__
    return False


class _Stdout:
    """``sys.stdout`` that survives its reader going away (``lvctrl verify ... | head``): after a
    closed pipe the rest of the output is dropped, the command goes on (its files are written)
    and keeps its exit status; :attr:`broken` says it happened."""

    def __init__(self, stream):
        self._stream, self.broken = stream, False

    def write(self, text: str) -> int:
        if not self.broken:
            try:
                return self._stream.write(text)
            except BrokenPipeError:
                self._drop()
        return len(text)

    def flush(self) -> None:
        if not self.broken:
            try:
                self._stream.flush()
            except BrokenPipeError:
                self._drop()

    def _drop(self) -> None:
        self.broken = True
        _quiet_stdout()

    def __getattr__(self, name):
        return getattr(self._stream, name)


def main(argv: list[str] | None = None) -> int:
    """Run one ``lvctrl`` command; exit status 0 ok, 2 bad input or output location,
    3 a design that diverged or is not stable, 1 a file-system failure while writing,
    130 interrupted.  Every error is one line on stderr, never a traceback; a closed output
    pipe drops the rest of the output, not the files or the status."""
    out = _Stdout(sys.stdout)
    sys.stdout = out
    try:
        return _main(argv)
    finally:
        out.flush()
        sys.stdout = out._stream
        if out.broken:
            print("lvctrl: output pipe closed; the files asked for were written", file=sys.stderr)


def _main(argv) -> int:
    try:
        args = build_parser().parse_args(argv)
    except UsageError as err:
        print(f"lvctrl: error: {err}", file=sys.stderr)
        return 2
    where = f"lvctrl {args.command}"
    try:
        check_outputs(args)
        from threadpoolctl import threadpool_limits

        with threadpool_limits(limits=1):  # small dense matrices: BLAS threads only contend
            return args.func(args)
    except KeyboardInterrupt:
        return _interrupted_exit(where)
    except OutputError as err:
        print(f"{where}: error: {err}", file=sys.stderr)
        return 2
    except (ValueError, FileNotFoundError, OverflowError, FloatingPointError, MemoryError) as err:
        print(f"{where}: error: {err or type(err).__name__}", file=sys.stderr)
        return 2
    except WriteError as err:
        name = f" {err.filename!r}" if getattr(err, "filename", None) else ""
        print(f"{where}: error: cannot write{name}: {err.strerror or err}", file=sys.stderr)
        return 1
    except OSError as err:
        name = f" on {err.filename!r}" if getattr(err, "filename", None) else ""
        print(f"{where}: error: file-system error{name}: {err.strerror or err}", file=sys.stderr)
        return 1
    except SystemError as err:
        if _interrupted(err):
            return _interrupted_exit(where)
        raise


def _interrupted_exit(where: str) -> int:
    """Ctrl-C: further ones ignored while the worker processes are stopped (not waited for),
    one line, status 130."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    from .studies.runs import terminate_workers

    terminate_workers()
    print(f"{where}: interrupted", file=sys.stderr)
    return 130


def _quiet_stdout() -> None:
    """After a closed pipe: point stdout at /dev/null so the interpreter's final flush
    does not raise again."""
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass


def run() -> int:
    """The console-script entry point: :func:`main` with Ctrl-C during start-up handled."""
    try:
        return main()
    except KeyboardInterrupt:
        import signal

        signal.signal(signal.SIGINT, signal.SIG_IGN)
        print("lvctrl: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(run())
