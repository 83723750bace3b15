"""Candidates per second of ``lvctrl.tune`` against separate ``verify`` calls of the same candidates.

Two tunes of ``designs/pid_32hz.toml`` on the flight, 8 search seeds, no held-out seeds, the
default budget of 400 candidates (3200 flights of 0-90 s each), ``--workers`` processes:

  (A) the PID gains free (kp, ki, kd): the lateral run does not depend on them, flown once;
  (B) the gains and the isolator free (kp, ki, kd, isolator_hz, isolator_damping), the issue's
      command: every candidate's lateral run is flown too.

The tune as a user runs it: the default ``SearchOptions`` (trials that certainly lose to the
member they compete with abandoned, a seed held up by its limit stopping the candidate; the
same search either way, ``lvctrl.studies._search``).  The peer, measured in the same run in
this process: separate ``lvctrl.verify(design, seeds=range(8))`` calls (lateral on, as by
default; the session's caches warm, as in a notebook) of the first ``--peer`` candidates of
each tune's own history, one after another; and, for scale, the same candidates by
``tune``'s own evaluation in this process (one worker).  The ratios printed: the peer's time
per candidate x the budget over the tune's wall time.  It also times (B) as the command a
user types, ``lvctrl tune ... --budget N``, as a whole process.  One BLAS thread
(threadpoolctl; the matrices are at most 30 x 30), which it prints.

    python benchmarks/bench_tune.py [--budget 400] [--workers 2] [--peer 20] [--no-process]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from threadpoolctl import threadpool_info, threadpool_limits

from lvctrl.design._controllers import load_design
from lvctrl.sim._engine.kernels import BACKEND
from lvctrl.sim._verification.verify import verify
from lvctrl.studies._refine import RefineOptions
from lvctrl.studies._runs import Execution
from lvctrl.studies._search import SearchOptions
from lvctrl.studies._space import apply_values
from lvctrl.studies._tune import Grader, tune

ROOT = Path(__file__).resolve().parents[1]
DESIGN = ROOT / "designs" / "pid_32hz.toml"
CASES = {"A gains": "kp,ki,kd", "B gains+isolator": "kp,ki,kd,isolator_hz,isolator_damping"}


def peer_times(result, n: int) -> tuple[float, float]:
    """Seconds per candidate of (separate verify calls, the tune's own evaluation in-process)
    over the first ``n`` distinct candidates of the tune's history."""
    seen, cands = set(), []
    for c in result.history:
        key = tuple(sorted(c.values.items()))
        if key not in seen:
            seen.add(key)
            cands.append(c.values)
        if len(cands) == n:
            break
    design = result.start
    t0 = time.perf_counter()
    for v in cands:
        verify(apply_values(design, v), seeds=list(result.search_seeds))
    t_verify = (time.perf_counter() - t0) / len(cands)
    grade = Grader(design, result.objective, result.constraints, list(result.search_seeds), (0.0, 90.0),
                    (None,), None, None)
    t0 = time.perf_counter()
    for v in cands:
        grade(v)
    return t_verify, (time.perf_counter() - t0) / len(cands)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--budget", type=int, default=400)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--peer", type=int, default=20, help="candidates the peers fly (20)")
    ap.add_argument("--no-process", action="store_true", help="skip the whole-process run")
    args = ap.parse_args()
    with threadpool_limits(limits=1):
        blas = [(i["internal_api"], i["num_threads"]) for i in threadpool_info()]
        print(f"# BLAS {blas}; recursion backend {BACKEND}; {os.cpu_count()} cores; "
              f"{args.workers} workers; budget {args.budget} x 8 seeds, 0-90 s")
        load_design(DESIGN)
        verify(DESIGN, seeds=list(range(8)))  # the flight, its samples and the baseline: cached once
        rows = []
        for label, free in CASES.items():
            t0 = time.perf_counter()
            res = tune(DESIGN, free, n_seeds=8, held_out=0,
                       search=SearchOptions(budget=args.budget, execution=Execution(workers=args.workers)),
                       refine=RefineOptions(finalists=0))  # the search itself, its budget on 8 seeds
            wall = time.perf_counter() - t0
            t_verify, t_eval = peer_times(res, args.peer)
            rows.append((label, wall, len(res.history) / wall, t_verify, t_eval,
                         t_verify * len(res.history) / wall, res.start_candidate.score, res.best.score))
    print(f"{'case':<18} {'tune s':>7} {'cand/s':>7} {'verify s/cand':>14} {'eval s/cand':>12} "
          f"{'ratio vs verify':>16} {'start':>8} {'best':>8}")
    for r in rows:
        print(f"{r[0]:<18} {r[1]:7.1f} {r[2]:7.2f} {r[3]:14.3f} {r[4]:12.3f} {r[5]:15.2f}x "
              f"{r[6]:8.4f} {r[7]:8.4f}")
    print("# ratio: separate verify calls of the same candidates (serial, this process) x the budget, "
          "over the tune's wall time; 'eval': the tune's own evaluation of one candidate, one process")
    if not args.no_process:
        exe = Path(sys.executable).with_name("lvctrl")
        cmd = [str(exe) if exe.exists() else "lvctrl", "tune", str(DESIGN), "--free", CASES["B gains+isolator"],
               "--seeds", "8", "--held-out", "0", "--budget", str(args.budget), "--workers", str(args.workers),
               "--quiet"]
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            subprocess.run(cmd + ["--out", str(Path(tmp) / "t.toml")], check=True, stdout=subprocess.DEVNULL)
            print(f"# whole process: lvctrl tune {DESIGN.relative_to(ROOT)} --free {CASES['B gains+isolator']} "
                  f"--budget {args.budget} --workers {args.workers}: "
                  f"{time.perf_counter() - t0:.1f} s")


if __name__ == "__main__":
    main()
