"""How fast the interactive designer answers a control (issue 24: at most 100 ms).

For every shipped design, 20 changes of its parameters (alternately the isolator
frequency and the first number of its controller), each a :meth:`lvctrl._interactive.Designer.set`
that recomputes every view (root locus, closed-loop poles labelled by mode, Bode with the
margins, frozen RMS, transmissibility, the closed loop's poles at 19 instants of the flight):
the median update.  The peer, in the same run: the same views by python-control's own calls
(``control.root_locus_map``, ``control.frequency_response`` of the loop and of the closed
loop on the transmissibility's and the frozen RMS's grids, ``control.stability_margins``,
``control.feedback`` and its poles at the 19 instants), without lvctrl's mode labels.  One
BLAS thread (printed).  The whole process a user waits for (``python -c`` that imports
lvctrl and builds a designer) is timed too.

    python benchmarks/bench_designer.py
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import time
from pathlib import Path

import control
import numpy as np
from threadpoolctl import threadpool_info, threadpool_limits

from lvctrl._interactive import FLIGHT_TIMES_S, LOCUS_GAINS, Designer
from lvctrl.design._controllers import build_controller, design_plant

ROOT = Path(__file__).resolve().parents[1]


def python_control_views(design) -> None:
    """The designer's views, python-control's way (the peer): the loop's root locus, Bode and
    margins, the closed loop's frequency responses for the transmissibility and the frozen RMS
    (on lvctrl's grid of the model's band), and its poles at the 19 instants."""
    from lvctrl.design._frozen import frozen_grid_hz

    k = build_controller(design)
    plant = design_plant(design)
    rms_hz = frozen_grid_hz(1000.0)
    if k is not None:
        p_siso = plant[list(k.input_labels), ["actuator_n"]]
        loop = -p_siso * k  # broken at the actuator, negative feedback
        control.root_locus_map(loop, LOCUS_GAINS)
        control.frequency_response(loop, 2 * np.pi * np.geomspace(0.5, 1000.0, 400))
        control.stability_margins(loop)
        closed = control.feedback(p_siso, k, sign=1)
    else:
        closed = plant[["a_payload_m_s2"], ["motor_noise_n"]]
    control.frequency_response(closed, 2 * np.pi * np.geomspace(1.0, 500.0, 300))
    control.frequency_response(closed, 2 * np.pi * rms_hz)
    for t in FLIGHT_TIMES_S:
        p = design_plant(design, float(t))
        if k is not None:
            control.feedback(p[list(k.input_labels), ["actuator_n"]], k, sign=1).poles()
        else:
            p.poles()


def main() -> None:
    blas = ", ".join(f"{i['internal_api']} {i['num_threads']}" for i in threadpool_info() if i["user_api"] == "blas")
    print(f"designer updates, median of 20 per design; BLAS threads: {blas} -> 1")
    print(f"{'design':28s} {'lvctrl set':>11s} {'python-control':>15s} {'ratio':>7s}")
    worst = 0.0
    with threadpool_limits(limits=1, user_api="blas"):
        for path in sorted((ROOT / "designs").glob("*.toml")):
            d = Designer(path)
            names = [n for n in d.params if n not in ("isolator_hz", "isolator_damping", "design_time_s",
                                                      "loop_gain")]
            ctrl_param = names[0] if names else "isolator_damping"
            base = dict(d.params)
            times, peer = [], []
            for i in range(20):
                change = ({"isolator_hz": base["isolator_hz"] * (1 + 0.002 * (i + 1))} if i % 2 == 0 else
                          {ctrl_param: base[ctrl_param] * (1 + 0.01 * (i + 1))} if base[ctrl_param] else
                          {"isolator_damping": 0.01 + 0.001 * i})
                t = time.perf_counter()
                d.set(**change)
                times.append(time.perf_counter() - t)
                t = time.perf_counter()
                python_control_views(d.design)
                peer.append(time.perf_counter() - t)
            m, mp = statistics.median(times), statistics.median(peer)
            worst = max(worst, m)
            print(f"{path.stem:28s} {1e3 * m:9.1f} ms {1e3 * mp:12.1f} ms {mp / m:6.2f}x")
    print(f"slowest median update {1e3 * worst:.1f} ms (target <= 100 ms: {'met' if worst <= 0.1 else 'NOT met'})")
    t = time.perf_counter()
    code = f"import lvctrl; lvctrl.designer({str(ROOT / 'designs' / 'pid_32hz.toml')!r})"
    subprocess.run([sys.executable, "-c", code], check=True)
    print(f"whole process (import lvctrl, build the designer of pid_32hz): {time.perf_counter() - t:.2f} s")


if __name__ == "__main__":
    main()
