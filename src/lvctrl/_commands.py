"""The ``lvctrl`` commands: each ``cmd_<name>(args)`` takes the arguments
:func:`lvctrl._cli.build_parser` parsed and calls the library; the helpers read the options
the commands share (time grids, spans, free parameters, payload masses).

>>> parse_span("20:30.5")
(20.0, 30.5)
>>> masses_arg("1200:2400:3")          # --payload-mass LO:HI:N, kg
[1200.0, 1800.0, 2400.0]
"""

from __future__ import annotations

import sys
from pathlib import Path

from .errors import InputError

# Each command imports what it uses when it runs (inside main's error handling), so
# `lvctrl --help` starts at once and Ctrl-C during the imports is handled too.

#: The most instants a time grid of the CLI may have: a flight's CSV rows (763 s at 1 ms is
#: 763 001), and the instants modes or masses are computed at (90 s at 1 ms is 90 001; 100 000
#: instants of modes take about 4 s and 0.3 GB).
MAX_GRID_POINTS = 1_000_000
MAX_MODE_INSTANTS = 100_000


def time_grid(start: float, stop: float, step: float, end_s: float, max_points: int = MAX_MODE_INSTANTS):
    """``--span START:END --step`` as a time grid, each checked, at most ``max_points``."""
    from ._validation import check_grid

    if not 0.0 <= start < end_s:
        raise InputError(f"--span: got START {start!r}; allowed: 0 <= START < {end_s:g} s (the flight)")
    if not 0.0 <= stop < end_s:
        raise InputError(f"--span: got END {stop!r}; allowed: 0 <= END < {end_s:g} s (the flight)")
    return check_grid(start, stop, step, unit="s", what="instants", max_points=max_points,
                      names=("--span START", "--span END", "--step"))


def cmd_modes(args) -> int:
    from .model._modes import modes
    from .model._vehicle import load_vehicle

    veh = load_vehicle(args.vehicle)
    hist = modes(
        time_grid(*parse_span(args.span), args.step, veh.end_s),
        isolator_hz=args.isolator_hz, damping_ratio=args.damping, vehicle=veh,
        axis="lateral" if args.lateral else "axial", reading=args.reading,
    )
    if args.lateral:
        reading = args.reading or veh.lateral.reading
        print(f"# {veh.name}: lateral (rocking) modes, '{reading}' ring reading; isolator_hz = the "
              f"payload rocking on its ring ({hist.isolator_hz:g} Hz axial isolator, damping ratio "
              f"{hist.isolator_damping_ratio:g}); GN&C floor {veh.lateral.gnc_floor_hz:g} Hz")
        if veh.rocking.defaults:
            print("# [chain] lateral geometry not given, defaults taken (lvctrl.model._rocking):")
            print("\n".join(f"#   {line}" for line in veh.rocking.defaults))
    else:
        print(f"# {veh.name}: axial modes, isolator {hist.isolator_hz:g} Hz, "
              f"damping ratio {hist.isolator_damping_ratio:g}")
    print(hist.provenance.line())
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
    write_outputs((args.csv, hist.to_csv), (args.plot, hist.plot))
    return 0


def write_outputs(*outputs) -> None:
    """Each ``(path, write)`` whose path was given: ``write(path)``, then ``# wrote PATH``."""
    for path, write in outputs:
        if path:
            write(path)
            print(f"# wrote {path}")


def cmd_flight(args) -> int:
    import numpy as np

    from .flight._export import write_flight_csv
    from .flight._integrate import fly
    from .flight._orbit import final_orbit, search_orbit
    from .model._vehicle import load_vehicle

    veh = load_vehicle(args.vehicle)
    if args.csv:  # the grid checked before the flight is flown and its table printed
        time_grid(0.0, veh.end_s if args.end is None else args.end, args.step, np.inf, MAX_GRID_POINTS)
    flight = fly(veh, t_end=args.end)
    print(f"# {veh.name}: gravity-turn ascent 0-{flight.t_end_s:g} s")
    print(flight.provenance.line())
    print(f"{'event':<30} {'t_s':>8} {'alt_km':>9} {'speed_m_s':>10} {'mach':>6} {'q_kpa':>7} {'axial_g':>8}")
    for ev in flight.events():
        print(f"{ev.name:<30} {ev.t_s:8.2f} {ev.altitude_m / 1e3:9.3f} {ev.speed_m_s:10.1f} "
              f"{ev.mach:6.2f} {ev.q_pa / 1e3:7.2f} {ev.axial_g:8.3f}")
    if args.csv:
        t = time_grid(0.0, flight.t_end_s, args.step, np.inf, MAX_GRID_POINTS)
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


def cmd_design(args) -> int:
    from .design import _analysis as analysis
    from .design._controllers import resolve_design
    from .design._frozen import loop_transfer
    from .model._vehicle import load_vehicle

    veh = load_vehicle(args.vehicle)
    if (args.schedule is None) != (args.out is None):
        raise InputError("--schedule, --out: got one without the other; allowed: both (the instants and the "
                         "file to write the scheduled design to)")
    d = resolve_design(args.design, veh)
    if args.schedule is not None:
        from .design._controllers import save_design

        times = parse_times(args.schedule, "--schedule", analysis.MAX_SCHEDULE_POINTS)
        try:
            analysis.check_schedule_times(times, veh)
        except ValueError as err:
            raise InputError(f"--schedule: {str(err).removeprefix('times_s: ')}") from None
        d = analysis.schedule_design(d, times, mode=args.schedule_mode, vehicle=veh, progress=not args.quiet)
        save_design(d, args.out, vehicle=veh)
        print(f"# wrote {args.out}: {d.name}, {len(d.schedule)} points {d.schedule[0].t_s:g}-"
              f"{d.schedule[-1].t_s:g} s ({d.schedule_mode})")
    print(analysis.design_report(d, vehicle=veh))
    if args.bode or args.rlocus or args.nyquist:
        if d.controller_type == "none":
            raise InputError(f"--bode/--rlocus/--nyquist: got the passive design {d.name!r}; allowed: a design "
                             "with a controller (the loop is broken at its actuator)")
        from ._provenance import provenance
        from .plotting import plot_bode, plot_nyquist, plot_root_locus

        loop = loop_transfer(d, vehicle=veh)
        prov = provenance(d, veh)
        if args.bode:
            plot_bode(loop, args.bode, title=f"{d.name}: loop -K G at {d.design_time_s:g} s",
                      margins=analysis.stability_margins(d, vehicle=veh), provenance=prov)
            print(f"# wrote {args.bode}")
        if args.rlocus:
            plot_root_locus(loop, args.rlocus, provenance=prov,
                            title=f"{d.name}: root locus of 1 + k L, k from 0 to 100 (k = 1: the design)")
            print(f"# wrote {args.rlocus}")
        if args.nyquist:
            plot_nyquist(loop, args.nyquist, title=f"{d.name}: Nyquist of L at {d.design_time_s:g} s",
                         provenance=prov)
            print(f"# wrote {args.nyquist}")
    if args.robust:
        print(analysis.robustness_report(d, analysis.robustness(d, vehicle=veh, progress=not args.quiet), vehicle=veh))
    return 0


def parse_times(text: str, option: str, max_points: int) -> list[float]:
    """``START:END:STEP`` (s) as the instants START, START + STEP .. END (at most ``max_points``,
    counted before any is made)."""
    import math

    try:
        a, b, step = (float(v) for v in text.split(":"))
    except ValueError:
        raise InputError(f"{option}: got {text!r}; allowed: START:END:STEP in s (e.g. 0:90:10)") from None
    if not (all(math.isfinite(v) for v in (a, b, step)) and step > 0 and b >= a >= 0):
        raise InputError(f"{option}: got {text!r}; allowed: finite 0 <= START <= END and STEP > 0")
    n = math.floor((b - a) / step + 1e-9) + 1
    if n > max_points:
        raise InputError(f"{option}: got {text!r}, {n:.3g} instants; allowed: at most {max_points} (a larger STEP)")
    return [a + i * step for i in range(n)]


def parse_span(text: str, option: str = "--span", what: str = "START:END in s (e.g. 0:90)") -> tuple[float, float]:
    try:
        a, b = text.split(":")
        return float(a), float(b)
    except ValueError:
        raise InputError(f"{option}: got {text!r}; allowed: {what}") from None


def cmd_verify(args) -> int:
    from ._validation import check_positive
    from .model._vehicle import load_vehicle
    from .sim._verification.results import check_window
    from .sim._verification.verify import verify

    window = None if args.srs is None else parse_span(args.srs, "--srs")
    if window is not None:
        check_window(*window, parse_span(args.span))
    if args.srs_csv and window is None:
        raise InputError(f"--srs-csv: got {args.srs_csv!r} without --srs; allowed: with --srs START:END")
    check_positive("--srs-q", args.srs_q)
    engine = engine_option(args, FIGURE_POINTS_PER_HOLD if args.plot else 1)
    result = verify(args.design, span_s=parse_span(args.span), seed=args.seed,
                    coupled=args.coupled, lateral=not args.no_lateral,
                    vehicle=load_vehicle(args.vehicle), engine=engine,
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
        result.records.to_npz(args.npz)
        print(f"# wrote {args.npz}")
    if args.csv:
        result.records.to_csv(args.csv)
        print(f"# wrote {args.csv}")
    if args.plot:
        for p in result.plot(args.plot).values():
            print(f"# wrote {p}")
        if shock is not None:
            print(f"# wrote {shock.plot(Path(args.plot) / f'{result.design}_srs.png')}")
    return 0 if result.ok else 3


def cmd_compare(args) -> int:
    import glob

    from .design._files import is_shipped_name
    from .model._vehicle import load_vehicle
    from .studies._compare import compare

    paths = []
    for pattern in args.designs:
        hits = sorted(glob.glob(pattern))
        if not hits and not Path(pattern).is_file() and not is_shipped_name(pattern):
            raise InputError(f"designs: got {pattern!r}, which matches no design file; allowed: "
                             "design files (TOML), globs that match some, or shipped designs' names")
        paths += hits if hits else [pattern]
    if (args.mpe_csv or args.mpe_plot) and not args.mpe:
        raise InputError("--mpe-csv, --mpe-plot: given without --mpe; allowed: with --mpe")
    engine = engine_option(args, FIGURE_POINTS_PER_HOLD if args.mpe else 1)
    rows = compare(paths, n_seeds=args.seeds, span_s=parse_span(args.span), execution=execution_option(args),
                   lateral=not args.no_lateral,
                   vehicle=load_vehicle(args.vehicle), mpe=args.mpe, engine=engine,
                   srs_window=None if args.srs is None else parse_span(args.srs, "--srs"), srs_q=args.srs_q)
    print(f"# {len(rows)} designs, {args.seeds} noise seeds (the same for every design), span "
          f"{args.span} s; mean ± 95 % interval")
    print("\n".join(rows.provenance_lines()))
    print(rows.summary(markdown=args.markdown))
    report = rows.schedule_report()
    if report:
        print(report)
    if args.csv:
        rows.to_csv(args.csv)
        print(f"# wrote {args.csv}")
    if args.srs is not None:
        from .studies._compare import format_srs

        print(format_srs([rows[0].baseline_srs] + [r.srs for r in rows], markdown=args.markdown))
    if args.mpe:
        from .studies._mpe import format_mpe, write_mpe_csv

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


def cmd_sweep(args) -> int:
    from ._validation import check_damping_ratio
    from .model._vehicle import load_vehicle
    from .studies._sweeps import (
        frequency_grid,
        sweep_crossover,
        sweep_hybrid,
        sweep_lateral,
        sweep_passive,
        sweep_sub,
    )

    common = {"n_seeds": args.seeds, "span_s": parse_span(args.span), "execution": execution_option(args),
              "vehicle": load_vehicle(args.vehicle)}
    freqs = frequency_grid(args.from_hz, args.to_hz, args.step_hz)
    if args.kind == "passive":
        try:
            dampings = [float(v) for v in args.damping.split(",")]
        except ValueError:
            raise InputError(f"--damping: got {args.damping!r}; allowed: a comma-separated list of "
                             "damping ratios") from None
        result = sweep_passive(freqs, [check_damping_ratio("--damping", z) for z in dampings], **common)
    elif args.kind == "hybrid":
        result = sweep_hybrid(args.controller, freqs, **common)
    elif args.kind == "crossover":
        result = sweep_crossover(freqs, n_seeds=args.seeds, span_s=common["span_s"], vehicle=common["vehicle"])
    elif args.kind == "lateral":
        try:
            zeta = float(args.damping)
        except ValueError:
            raise InputError(f"--damping: got {args.damping!r}; allowed: one damping ratio for a "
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


def free_arg(text: str):
    """``--free kp,ki,isolator_hz=20:40``: names, each with optional ``=LO:HI`` bounds, each once."""
    free = {}
    for item in (x.strip() for x in text.split(",")):
        if not item:
            continue
        name, eq, bounds = item.partition("=")
        if name in free:
            raise InputError(f"--free: got {name!r} twice; allowed: each free parameter once")
        if not eq:
            free[name] = None
            continue
        try:
            lo, hi = (float(b) for b in bounds.split(":"))
        except ValueError:
            raise InputError(f"--free: got {item!r}; allowed: NAME or NAME=LO:HI (numbers)") from None
        free[name] = (lo, hi)
    return free


#: the most payload masses ``--payload-mass`` may give (each candidate flies on every one)
MAX_PAYLOAD_MASSES = 1000


def masses_arg(text: str | None):
    """``--payload-mass LO:HI:N`` (N masses, evenly spaced) or ``M1,M2,...``, kg."""
    if text is None:
        return None
    try:
        if ":" in text:
            lo, hi, count = text.split(":")
            n = int(count)
            if n < 1 or n > MAX_PAYLOAD_MASSES:
                raise ValueError
            return [float(lo)] if n == 1 else [float(lo) + i * (float(hi) - float(lo)) / (n - 1) for i in range(n)]
        return [float(m) for m in text.split(",")]
    except ValueError:
        raise InputError(f"--payload-mass: got {text!r}; allowed: LO:HI:N (1 <= N <= {MAX_PAYLOAD_MASSES} "
                         "masses) or M1,M2,..., kg") from None


#: the constraint options of ``lvctrl tune``: option attribute -> (constraint, scale to SI)
TUNE_LIMITS = {"max_force_rms_n": ("actuator_rms_n", 1.0),
               "max_force_vibration_rms_n": ("actuator_vibration_rms_n", 1.0),
               "max_force_peak_n": ("actuator_peak_n", 1.0),
               "max_stroke_mm": ("peak_stroke_m", 1e-3), "max_power_w": ("actuator_power_rms_w", 1.0),
               "max_sub_g": ("sub_rms_g", 1.0), "min_phase_margin_deg": ("min_phase_margin_deg", 1.0),
               "min_gain_margin_db": ("min_gain_margin_db", 1.0),
               "min_disk_gain_margin_db": ("min_disk_gain_margin_db", 1.0),
               "min_disk_phase_margin_deg": ("min_disk_phase_margin_deg", 1.0)}


def cmd_tune(args) -> int:
    from ._validation import check_positive
    from .model._vehicle import load_vehicle
    from .studies._refine import RefineOptions
    from .studies._space import ShockBand
    from .studies._tune import payload_variants, tune

    if args.name is not None:  # the tuned design's name, checked before the search
        from .design._files import NAME_PATTERN

        if not NAME_PATTERN.fullmatch(args.name) or ".." in args.name:
            raise InputError(f"--name: got {args.name!r}; allowed: letters, digits and _ - . + @ (it names output "
                             "files: no path separators, no '..')")
    if args.workers is not None and args.workers < 1:
        raise InputError(f"--workers: got {args.workers}; allowed: an integer >= 1")
    limits = {}
    for attr, (name, scale) in TUNE_LIMITS.items():
        value = getattr(args, attr)
        if value is not None:
            option = "--" + attr.replace("_", "-")
            limits[name] = (value if name.startswith("min_") else check_positive(option, value)) * scale
    launch_only = [o for o, v in (("--loads", args.loads), ("--min-fundamental-hz", args.min_fundamental_hz),
                                  ("--cg-within-loads", args.cg_within_loads or None), ("--stop-mm", args.stop_mm),
                                  ("--max-notch-db", args.max_notch_db))
                   if v is not None]
    if args.launcher is not None:
        flight_only = [f"--{a.replace('_', '-')}" for a in TUNE_LIMITS if getattr(args, a) is not None
                       and a not in ("max_stroke_mm", "max_force_rms_n")]
        if flight_only or (args.vehicle and len(args.vehicle) > 1) or args.payload_mass:
            given = flight_only + (["--vehicle (twice)"] if args.vehicle and len(args.vehicle) > 1 else []) + (
                ["--payload-mass"] if args.payload_mass else [])
            raise InputError(f"{given[0]}: given with --launcher; allowed there: --max-stroke-mm, --max-force-rms-n, "
                             "--min-fundamental-hz, --cg-within-loads, one --vehicle")
        return tune_to_launcher(args, search_options(args))
    if launch_only:
        raise InputError(f"{launch_only[0]}: given without --launcher; allowed: with --launcher NAME")
    vehicles = [load_vehicle(v) for v in args.vehicle] if args.vehicle else [None]
    masses = masses_arg(args.payload_mass)
    if masses is not None:
        vehicles = [case for v in vehicles for case in payload_variants(v, masses)]
    shock = ShockBand(parse_span(args.srs, "--srs"),
                      parse_span(args.srs_band, "--srs-band", "LO:HI in Hz (e.g. 5:640)"), args.srs_q)
    result = tune(args.design, free_arg(args.free), objective=args.objective or "payload_p95", constraints=limits,
                  n_seeds=args.seeds, held_out=args.held_out, vehicles=vehicles,
                  span_s=parse_span(args.span), shock=shock, search=search_options(args),
                  refine=RefineOptions(args.finalists, args.finalist_seeds, args.polish))
    return finish_tune(args, result)


def search_options(args):
    """The search's options from ``lvctrl tune``'s."""
    import os

    from .studies._search import SearchOptions

    workers = os.cpu_count() or 1 if args.workers is None else args.workers
    return SearchOptions(budget=args.budget, rng=args.seed, execution=execution_option(args, workers),
                         checkpoint=args.checkpoint, prune=args.pareto is None)  # a front: every one flown


def tune_to_launcher(args, search) -> int:
    """``lvctrl tune --launcher``: the design tuned to a launcher's environments."""
    from ._validation import check_positive
    from .model._vehicle import load_vehicle
    from .studies._launch_tune import tune_launch
    from .studies._refine import RefineOptions

    limits = {name: check_positive(f"--{name.replace('_', '-')}", getattr(args, name))
              for name in ("max_stroke_mm", "min_fundamental_hz", "max_force_rms_n") if getattr(args, name) is not None}
    if args.cg_within_loads or args.max_notch_db is not None:
        if args.cg_within_loads and args.max_notch_db is not None:
            raise InputError("--max-notch-db: given with --cg-within-loads; allowed: one of them (no notch is 0 dB)")
        db = 0.0 if args.cg_within_loads else args.max_notch_db
        if not 0.0 <= db <= 60.0:
            raise InputError(f"--max-notch-db: got {db:g}; allowed: 0 to 60 dB")
        limits["cg_within_loads"] = 10.0 ** (db / 20.0)
    vehicle = load_vehicle(args.vehicle[0]) if args.vehicle else None
    result = tune_launch(args.design, free_arg(args.free), args.launcher, objective=args.objective or "random",
                         constraints=limits, loads=args.loads, vehicle=vehicle, search=search,
                         refine=RefineOptions(polish=args.polish), stop_mm=args.stop_mm)
    return finish_tune(args, result)


def finish_tune(args, result) -> int:
    """Print a tune, write its outputs and the tuned file (exit 3: no feasible candidate)."""
    import dataclasses

    if args.name:
        prov = result.provenance and dataclasses.replace(result.provenance, design=args.name)
        result = dataclasses.replace(result, design=dataclasses.replace(result.design, name=args.name), provenance=prov)
    print(result.report())
    write_outputs((args.history, result.to_csv), (args.convergence, result.plot_convergence),
                   (args.pareto, lambda path: result.plot_pareto(path, against=args.pareto_against)))
    if not result.feasible:
        print(f"# no feasible candidate: {args.out} not written", file=sys.stderr)
        return 3
    result.save(args.out)
    print(f"# wrote {args.out}")
    return 0


def cmd_reproduce(args) -> int:
    from .model._vehicle import load_vehicle
    from .studies._reproduce import reproduce

    engine = engine_option(args, 1)
    path = reproduce(args.out, n_seeds=args.seeds, execution=execution_option(args),
                     vehicle=load_vehicle(args.vehicle), engine=engine)
    print(f"# wrote {path} and its figures")
    return 0


def cmd_masses(args) -> int:
    from .model._bodies import mass_table
    from .model._vehicle import load_vehicle

    veh = load_vehicle(args.vehicle)
    print("\n".join(mass_table(time_grid(*parse_span(args.span), args.step, veh.end_s), veh, lateral=args.lateral)))
    return 0


def cmd_export(args) -> int:
    from .design._controllers import resolve_design
    from .design._export import export_c
    from .model._vehicle import load_vehicle

    veh = load_vehicle(args.vehicle)
    design = resolve_design(args.design, veh)
    for path in export_c(design, args.c, dt_s=args.dt, method=args.method, vehicle=veh):
        print(f"# wrote {path}")
    return 0


def cmd_specs(args) -> int:
    from .design._controllers import resolve_design
    from .model._vehicle import load_vehicle
    from .plotting import spec_figures
    from .studies._specs import specs, write_specs

    veh = load_vehicle(args.vehicle)
    design = resolve_design(args.design, veh)
    if args.launcher is not None:
        return launch_specs(args, design, veh)
    window = parse_span(args.srs, "--srs")
    s = specs(design, n_seeds=args.seeds, span_s=parse_span(args.span, "--span"), srs_window=window,
              srs_q=args.srs_q, shock_margin_db=args.shock_margin_db, c2=args.c2, rolloff_n=args.rolloff_n,
              execution=execution_option(args), vehicle=veh)
    print("\n".join(s.report()))
    for path in write_specs(s, args.out) + list(spec_figures(s, args.out).values()):
        print(f"# wrote {path}")
    return 0


def launch_specs(args, design, veh) -> int:
    """``lvctrl specs --launcher``: the isolated test levels beside the hard-mounted ones."""
    from .studies._launch import launch
    from .studies._launch_specs import launch_levels

    res = launch(design, args.launcher, vehicle=veh, n_seeds=0, loads=args.loads, sweep=False)
    levels = launch_levels(res)
    print("\n".join(levels.report()))
    for path in levels.write(args.out):
        print(f"# wrote {path}")
    return 0


def cmd_launch(args) -> int:
    from .model._vehicle import load_vehicle
    from .studies._launch import launch

    if (args.design is None) != args.hard_mount:
        raise InputError("design: give a design file, or --hard-mount (not both)" if args.hard_mount else
                         "design: missing; allowed: a design file or shipped design, or --hard-mount")
    res = launch(args.design, args.launcher, vehicle=load_vehicle(args.vehicle), n_seeds=args.seeds,
                 duration_s=args.duration, loads=args.loads, stop_mm=args.stop_mm, sweep=not args.no_sweep)
    print(res.report())
    for option, write in (("json", res.to_json), ("csv", res.to_csv)):
        if getattr(args, option):
            write(getattr(args, option))
            print(f"# wrote {getattr(args, option)}")
    if args.plot:
        for path in res.plot(args.plot).values():
            print(f"# wrote {path}")
    return 0


def cmd_launchers(args) -> int:
    from .flight._launchers import load_launcher, shipped_launchers

    for name in [args.launcher] if args.launcher else shipped_launchers():
        lau = load_launcher(name)
        print(f"{lau.name:20s} {lau.title}: " + "; ".join(lau.holds()))
        if args.launcher:
            print("\n".join(f"  {line}" for line in lau.sources()))
    return 0


#: The records' points per hold of figures and environment limits unless --points-per-hold says:
#: 800 Hz, whose 400 Hz Nyquist frequency shows the hard mount's 209 Hz mode (the mid-hold
#: samples fold it to 191 Hz)
FIGURE_POINTS_PER_HOLD = 2


def execution_option(args, workers=None):
    """The :class:`~lvctrl.studies._runs.Execution` of ``--workers``, ``--scheduler``, ``--quiet``."""
    from .studies._runs import Execution
    return Execution(workers=args.workers if workers is None else workers,
                     scheduler=getattr(args, "scheduler", None), progress=not getattr(args, "quiet", True))


def engine_option(args, default_points: int):
    """The engine options of a command: ``--points-per-hold`` as given, else ``default_points``."""
    from .sim._engine.hold import check_points_per_hold
    from .sim._engine.options import EngineOptions

    points = default_points if args.points_per_hold is None else args.points_per_hold
    return EngineOptions(points_per_hold=check_points_per_hold(points, "--points-per-hold"))
