"""The ``lvctrl`` command: argument parsing and calls into the library, nothing more.

>>> build_parser().parse_args(["verify", "designs/pid_32hz.toml", "--seed", "3"]).seed
3
"""

from __future__ import annotations

import argparse
import contextlib
import os
import signal
import sys
import time

from ._commands import (
    FIGURE_POINTS_PER_HOLD,
    cmd_compare,
    cmd_design,
    cmd_export,
    cmd_flight,
    cmd_launch,
    cmd_launchers,
    cmd_masses,
    cmd_modes,
    cmd_reproduce,
    cmd_specs,
    cmd_sweep,
    cmd_tune,
    cmd_verify,
)
from ._outputs import check_output_dir, check_output_file
from ._startup import own_process, prepare_process
from .errors import OutputError, WriteError

# Each command imports what it uses when it runs (inside main's error handling), so
# `lvctrl --help` starts at once and Ctrl-C during the imports is handled too.


def _add_span(p: argparse.ArgumentParser) -> None:
    p.add_argument("--span", default="0:90", help="START:END in s, the first and last instant (0:90)")
    p.add_argument("--step", type=float, default=1.0, help="time step, s (1)")
    _add_vehicle(p)


def _parser_export(sub) -> None:
    from .design._export import C_METHODS

    p = sub.add_parser("export", help="the design's controller as a C99 module for the flight computer")
    p.add_argument("design", help="design file (TOML) with a controller")
    p.add_argument("--c", required=True, help="folder for <name>.h and <name>.c")
    p.add_argument("--dt", type=float, default=None,
                   help="period of a continuous controller's discretisation, s (default the 1/400 s hold)")
    p.add_argument("--method", choices=C_METHODS, default="tustin", help="discretisation (tustin)")
    _add_vehicle(p)
    p.set_defaults(func=cmd_export)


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
    p.add_argument("--launcher", default=None,
                   help="the test levels behind the isolator under this launcher's environments and rules, beside "
                        "the hard-mounted ones (lvctrl launchers), instead of the flight's")
    p.add_argument("--loads", default=None, help="with --launcher: the file whose design load factors notch the sine")
    p.set_defaults(func=cmd_specs)


def _parser_launch(sub) -> None:
    p = sub.add_parser("launch", help="a launcher's published payload environments through the isolator and its "
                                      "controller: the isolated payload's environment")
    p.add_argument("design", nargs="?", default=None,
                   help="design file (TOML) or shipped design; omitted with --hard-mount")
    p.add_argument("--launcher", required=True, help="launcher file or shipped launcher (lvctrl launchers)")
    p.add_argument("--hard-mount", action="store_true", help="the payload hard-mounted: no isolator, no controller")
    p.add_argument("--loads", default=None,
                   help="launcher file whose [quasi_static] design load factors notch the sine and load the isolator "
                        "(default the launcher's own)")
    p.add_argument("--seeds", type=int, default=16, help="synthesised random histories, seeds 0..N-1 (16; 0 none)")
    p.add_argument("--duration", type=float, default=8.0, help="each random history's length, s (8)")
    p.add_argument("--stop-mm", type=float, default=None, help="the isolator's travel to its stops, mm (15.9)")
    p.add_argument("--no-sweep", action="store_true", help="no swept-sine history, the steady state alone")
    p.add_argument("--json", default=None, help="write the numbers as JSON")
    p.add_argument("--csv", default=None, help="write input and response per environment, axis and frequency")
    p.add_argument("--plot", default=None, help="folder for the figures (input beside the isolated response)")
    _add_vehicle(p)
    p.set_defaults(func=cmd_launch)


def _parser_launchers(sub) -> None:
    p = sub.add_parser("launchers", help="the shipped launcher files and what each holds")
    p.add_argument("launcher", nargs="?", default=None, help="one launcher file or name: its tables and sources")
    p.set_defaults(func=cmd_launchers)


def _parser_tune(sub) -> None:
    p = sub.add_parser("tune", help="tune a design's free numbers on the full flight (P95/50 over seeds)")
    p.add_argument("design", help="the start design file (TOML)")
    p.add_argument("--free", required=True,
                   help="free parameters, comma-separated, each NAME or NAME=LO:HI (e.g. "
                        "kp,ki,kd,isolator_hz=20:40,isolator_damping); default bounds: gains x/÷10, "
                        "frequencies x/÷3, isolator damping 0.005-0.7")
    p.add_argument("--objective", default=None,
                   help="what is minimised: [W*]<metric>_<mean|p95> joined by + (payload_p95); metrics "
                        "payload, sub, force (total RMS), vibration_force, stroke, power, a run metric's name, "
                        "or payload_srs, sub_srs (the peak SRS over --srs-band in the --srs window); with --launcher "
                        "random (see --launcher)")
    p.add_argument("--seeds", type=int, default=8, help="search seeds 0..N-1, the same for every candidate (8)")
    p.add_argument("--held-out", type=int, default=32,
                   help="held-out seeds the result and the start are flown on afterwards (32; 0 none)")
    p.add_argument("--budget", type=int, default=400, help="the most candidates evaluated, in whole generations (400)")
    p.add_argument("--max-force-rms-n", type=float, default=None,
                   help="limit on the actuator's total RMS force, its static push included, N (P95/50)")
    p.add_argument("--max-force-vibration-rms-n", type=float, default=None,
                   help="limit on the actuator's vibration RMS force, about its mean, N (P95/50)")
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
    p.add_argument("--launcher", default=None,
                   help="tune to this launcher's environments instead of the flight (lvctrl launchers): objective "
                        "from random, random_lateral, sine, sine_lateral, shock, stroke, force (default random); "
                        "--max-stroke-mm then counts the static sag plus the dynamic peak")
    p.add_argument("--loads", default=None, help="with --launcher: the file of the design load factors")
    p.add_argument("--min-fundamental-hz", type=float, default=None,
                   help="with --launcher: the isolated system's least axial fundamental, Hz")
    p.add_argument("--stop-mm", type=float, default=None,
                   help="with --launcher: the isolator's travel to its stops, mm (15.9): the stroke stays inside it")
    p.add_argument("--cg-within-loads", action="store_true",
                   help="with --launcher: the payload CG's sine response within the design load factors (no notch)")
    p.add_argument("--max-notch-db", type=float, default=None,
                   help="with --launcher: the sine test's deepest notch to the design load factors, dB (the "
                        "launcher's rules give one: 10 dB on the rideshare plate)")
    p.add_argument("--finalists", type=int, default=5,
                   help="the search's best feasible candidates re-flown on the finalist seeds before the choice (5; 0: "
                        "the search's best, no polish)")
    p.add_argument("--finalist-seeds", type=int, default=None,
                   help="the finalists' and the polish's seeds (default twice --seeds)")
    p.add_argument("--polish", type=int, default=None,
                   help="the local polish's most candidates from the choice (default 12 per free parameter on the "
                        "flight, 40 from each of 3 starts with --launcher; 0 none)")
    p.add_argument("--workers", type=int, default=None, help="processes (default: all cores)")
    p.add_argument("--scheduler", default=None, help="Dask scheduler address (tcp://host:port)")
    p.add_argument("--checkpoint", default=None, help="file the candidates are kept in; a tune resumes from it")
    p.add_argument("--out", default="tuned.toml", help="the tuned design file (tuned.toml)")
    p.add_argument("--name", default=None, help="the tuned design's name (<start>_tuned)")
    p.add_argument("--history", default=None, help="CSV file of every candidate evaluated")
    p.add_argument("--convergence", default=None, help="figure of the best objective against candidates")
    p.add_argument("--pareto", default=None, help="figure of the objective against --pareto-against (every "
                   "candidate then flown to the end: none abandoned)")
    p.add_argument("--pareto-against", choices=("force", "stroke", "power"), default="force",
                   help="the Pareto figure's other axis (force)")
    p.add_argument("--quiet", action="store_true", help="no progress line")
    p.set_defaults(func=cmd_tune)


def _add_run_options(p: argparse.ArgumentParser, *, seeds: int, span: bool = True) -> None:
    """Options of the commands that run many verifications: seeds, span, where to run."""
    p.add_argument("--seeds", type=int, default=seeds, help=f"noise seeds 0..N-1 ({seeds})")
    if span:
        p.add_argument("--span", default="0:90", help="START:END in s (0:90)")
    p.add_argument("--workers", type=int, default=None, help="processes (default: all cores)")
    p.add_argument("--scheduler", default=None, help="Dask scheduler address (tcp://host:port)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    _add_vehicle(p)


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
    p.set_defaults(func=cmd_modes)


def _parser_flight(sub) -> None:
    p = sub.add_parser("flight", help="gravity-turn ascent: event table, CSV, figure, orbit check")
    p.add_argument("--end", type=float, default=90.0, help="end of the flight flown, s (90)")
    p.add_argument("--step", type=float, default=0.1, help="CSV time step, s (0.1)")
    _add_vehicle(p)
    p.add_argument("--csv", default=None,
                   help="write t_s,altitude_m,speed_m_s,mach,q_pa,axial_g,mass_kg,thrust_n,...")
    p.add_argument("--plot", default=None, help="write altitude/speed/Mach/q/axial g/Eq. 19 figure")
    p.add_argument("--orbit", action="store_true",
                   help="fly to the end of the last burn, report the orbit, search one if none")
    p.set_defaults(func=cmd_flight)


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
                        "(lvctrl.schedule_design) and write it with --out")
    p.add_argument("--schedule-mode", default="interpolate", choices=("interpolate", "hold"),
                   help="fly the schedule interpolated between its points (default) or held")
    p.add_argument("--out", default=None, help="the scheduled design file to write (TOML)")
    p.add_argument("--quiet", action="store_true", help="no progress line (--schedule, --robust)")
    _add_vehicle(p)
    p.set_defaults(func=cmd_design)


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
    p.set_defaults(func=cmd_verify)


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
    p.set_defaults(func=cmd_compare)


def _parser_sweep(sub) -> None:
    p = sub.add_parser("sweep", help="passive, hybrid, sub-component, PSD-crossover or lateral sweeps")
    p.add_argument("kind", choices=("passive", "hybrid", "sub", "crossover", "lateral"))
    p.add_argument("--from-hz", type=float, default=25.0, help="first frequency, Hz (25)")
    p.add_argument("--to-hz", type=float, default=40.0, help="last frequency, Hz (40)")
    p.add_argument("--step-hz", type=float, default=1.0, help="frequency step, Hz (1)")
    p.add_argument("--damping", default="0.01", help="passive: isolator damping ratio(s), comma-separated")
    p.add_argument("--controller", default="pid", choices=("pid", "ppf", "lqg"), help="hybrid: controller")
    p.add_argument("--isolator-hz", type=float, default=30.0, help="sub: the passive isolator, Hz")
    _add_run_options(p, seeds=1)
    p.add_argument("--out", default="out", help="directory for the table (CSV) and figure (out)")
    p.set_defaults(func=cmd_sweep)


def _parser_reproduce(sub) -> None:
    p = sub.add_parser("reproduce", help="the thesis's chapter 3 beside lvctrl's numbers")
    p.add_argument("--out", default="out", help="directory for reproduction.md and figures (out; "
                   "the shipped report is docs/, written only when asked: --out docs)")
    _add_run_options(p, seeds=4, span=False)
    _add_points(p)
    p.set_defaults(func=cmd_reproduce)


def _parser_masses(sub) -> None:
    p = sub.add_parser("masses", help="component masses vs time (Mass Properties block)")
    _add_span(p)
    p.add_argument("--lateral", action="store_true",
                   help="pitch inertias about the vehicle CM and the CM heights instead")
    p.set_defaults(func=cmd_masses)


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


class _Version(argparse.Action):
    """``--version``: the installed version, looked up only when asked (importlib.metadata)."""

    def __call__(self, parser, namespace, values, option_string=None):
        from ._version import VERSION
        print(f"lvctrl {VERSION}")  # on stdout, as argparse's own version action
        parser.exit()


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="lvctrl",
        description="Whole-spacecraft launch vibration isolation: plants, modes, designs, verification.",
    )
    parser.add_argument("--version", action=_Version, nargs=0, help="show the version and exit")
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
    _parser_launch(sub)
    _parser_launchers(sub)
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
    "launch": {"json": "file", "csv": "file", "plot": "dir"},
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
    """Ctrl-C, also through compiled code (a kernel's SystemError, a pybind11 import's unchained
    ImportError): after the first one (:data:`_CTRL_C`) whatever ends the command is its doing."""
    if _CTRL_C:
        return True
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
        # a closed descriptor (``lvctrl modes >&-``): Python starts with no stdout at all
        self._stream, self.broken = stream, stream is None

    def write(self, text: str) -> int:
        if not self.broken:
            try:
                return self._stream.write(text)
            except (OSError, ValueError):  # a closed pipe, a closed or vanished descriptor
                self._drop()
        return len(text)

    def flush(self) -> None:
        if not self.broken:
            try:
                self._stream.flush()
            except (OSError, ValueError):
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
    closed = out.broken  # no standard output from the start (``>&-``)
    sys.stdout = out
    previous = _install_ctrl_c()
    try:
        return _main(argv)
    finally:
        out.flush()
        sys.stdout = out._stream
        if previous is not None and not _CTRL_C:  # after a Ctrl-C, later ones stay ignored to the end
            # the console script's own process ignores a Ctrl-C once done (not its death)
            signal.signal(signal.SIGINT, signal.SIG_IGN if own_process() else previous)
        if out.broken:
            say("lvctrl: standard output closed; the files asked for were written" if closed else
                "lvctrl: output pipe closed; the files asked for were written")


def _on_ctrl_c(signum, frame):
    """A Ctrl-C: the KeyboardInterrupt that ends the command with one line and status 130.  A
    later one is ignored while that unwinds (the clean-up then ignores SIGINT), unless it comes
    :data:`LOST_AFTER_S` after the last: Python drops a KeyboardInterrupt raised in a weakref
    callback or a ``__del__`` ("Exception ignored in"): the command still running is stopped."""
    now = time.monotonic()
    if _CTRL_C and now - _CTRL_C[-1] < LOST_AFTER_S:
        return
    _CTRL_C.append(now)
    raise KeyboardInterrupt


#: the times (``time.monotonic``) of the Ctrl-Cs that raised; :data:`LOST_AFTER_S` (s): see above
_CTRL_C: list = []
LOST_AFTER_S = 1.0


def _install_ctrl_c():
    """Install :func:`_on_ctrl_c` for SIGINT (in the main thread, where a handler can be
    set); the handler it replaces, to put back, or None."""
    import threading

    if threading.current_thread() is not threading.main_thread():
        return None
    if signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
        return None  # SIGINT ignored by whoever started us (a background job), or handled by a host
    try:
        return signal.signal(signal.SIGINT, _on_ctrl_c)
    except (ValueError, OSError):  # no signals here (an embedded interpreter)
        return None


def say(line: str) -> None:
    """``line`` on stderr, or nowhere if stderr is closed too (``2>&-``): never an exception."""
    try:
        if sys.stderr is not None:
            print(line, file=sys.stderr)
    except (OSError, ValueError):
        pass


def _main(argv) -> int:
    try:
        args = build_parser().parse_args(argv)
    except UsageError as err:
        say(f"lvctrl: error: {err}")
        return 2
    where = f"lvctrl {args.command}"
    import warnings

    def one_line(message, category, filename, lineno, file=None, line=None):  # a warning: one line, no source
        say(f"{where}: warning: {message}")

    warnings.showwarning = one_line
    try:
        check_outputs(args)
        from threadpoolctl import threadpool_limits

        with threadpool_limits(limits=1):  # small dense matrices: BLAS threads only contend
            code = args.func(args)
        # a Ctrl-C whose KeyboardInterrupt Python dropped (_on_ctrl_c): done, outputs whole, but 130
        return _interrupted_exit(where) if _CTRL_C else code
    except KeyboardInterrupt:
        return _interrupted_exit(where)
    except OutputError as err:
        say(f"{where}: error: {err}")
        return 2
    except (ValueError, FileNotFoundError, OverflowError, FloatingPointError, MemoryError) as err:
        say(f"{where}: error: {_as_option(str(err)) or type(err).__name__}")
        return 2
    except WriteError as err:
        name = f" {err.filename!r}" if getattr(err, "filename", None) else ""
        say(f"{where}: error: cannot write{name}: {err.strerror or err}")
        return 1
    except OSError as err:
        name = f" on {err.filename!r}" if getattr(err, "filename", None) else ""
        say(f"{where}: error: file-system error{name}: {err.strerror or err}")
        return 1
    except Exception as err:  # a Ctrl-C through compiled code (anything else is raised)
        if _interrupted(err):
            return _interrupted_exit(where)
        raise


def _interrupted_exit(where: str) -> int:
    """Ctrl-C: later ones ignored while the workers are stopped (not waited for); one line, 130."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    runs = sys.modules.get("lvctrl.studies._runs")  # no import: one the Ctrl-C cut short is half done
    if runs is not None:  # not imported: no worker pool was started
        with contextlib.suppress(Exception):  # the interrupt's one line comes first
            runs.terminate_workers()
    say(f"{where}: interrupted")
    return 130


def _quiet_stdout() -> None:
    """After a closed pipe: stdout to /dev/null, so the interpreter's final flush does not raise again."""
    with contextlib.suppress(OSError, ValueError):
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())


#: library parameters that are a command's options under another name: an error the library
#: raises names its parameter (``n_seeds: got 0``), the command's user reads the option
OPTION_OF = {"n_seeds": "--seeds", "held_out": "--held-out", "masses_kg": "--payload-mass", "window_s": "--srs",
             "shock.window_s": "--srs", "band_hz": "--srs-band", "q": "--srs-q", "workers": "--workers",
             "rng": "--seed", "shock_margin_db": "--shock-margin-db", "c2": "--c2", "rolloff_n": "--rolloff-n",
             "srs_q": "--srs-q", "srs_window": "--srs", "span_s": "--span", "budget": "--budget",
             "scheduler": "--scheduler"}


def _as_option(message: str) -> str:
    """``message`` with a leading library parameter named as the command's option."""
    name, sep, rest = message.partition(": ")
    return f"{OPTION_OF[name]}: {rest}" if sep and name in OPTION_OF else message


def run() -> int:
    """The command (:func:`lvctrl.__main__.run` calls it): :func:`main`, a Ctrl-C during start-up
    handled.  After a Ctrl-C (130) the process ends at once, streams flushed, without the
    interpreter's finalization, which a pool's threads caught mid-call could abort (outputs are
    renamed into place whole).  The process is prepared before numpy and scipy load
    (:func:`lvctrl._startup.prepare_process`: one OpenBLAS thread, numpy's unused submodules deferred)."""
    prepare_process()
    try:
        code = main()
    except (KeyboardInterrupt, Exception) as err:  # also through compiled code (numpy's ImportError)
        if not _interrupted(err):  # a KeyboardInterrupt itself, or an error it caused
            raise
        code = _interrupted_exit("lvctrl")
    if code == 130:
        for stream in (s for s in (sys.stdout, sys.stderr) if s is not None):
            with contextlib.suppress(OSError, ValueError):
                stream.flush()
        os._exit(130)
    return code
