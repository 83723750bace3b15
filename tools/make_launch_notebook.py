"""Write ``notebooks/launch_rideshare.ipynb``: a rideshare payload on Falcon 9 rideshare,
hard-mounted, on the best passive isolator and on a tuned hybrid (run from the repository root:
``python tools/make_launch_notebook.py``; the notebook's outputs are made by running it)."""

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

CELLS = [
    ("md", """# A real launcher in: a rideshare payload on Falcon 9, hard-mounted, passive and hybrid

A launcher's payload user's guide publishes the environment at the payload interface: a random
MPE, a sine MPE, a shock SRS, the design load factors and the test rules.  This notebook puts
a 180 kg rideshare-class payload (with a 12 kg instrument at 120 Hz on its bracket) on the
Falcon 9 rideshare plate's environments (`lvctrl launchers falcon9-rideshare`: each table
with the guide's table number and a confidence) and asks the question an engineer choosing an
isolator asks: what does the payload see behind it, inside the rattle space the static sag
leaves, with its fundamental against the requirement, and to what levels can it then be
tested?  Hard-mounted first, then the best passive isolator and a hybrid, each tuned to the
launcher (`lvctrl.tune_launch`, the numbers exact: no seeds)."""),
    ("code", """import os
from pathlib import Path

%matplotlib inline
import numpy as np

import lvctrl
from lvctrl.studies import launch_levels
from lvctrl.studies import RefineOptions, SearchOptions

OUT = Path(os.environ.get("LVCTRL_NOTEBOOK_OUT", "out"))
OUT.mkdir(parents=True, exist_ok=True)
# the payload (docs/examples/rideshare_180kg.toml) and the mission: the rideshare guide's
# environments with a frequency requirement of the mission's own (docs/examples/rideshare_mission.toml)
(OUT / "rideshare_180kg.toml").write_text('''extends = "thesis"
name = "rideshare-180kg"
[payload]
mass_kg = 180.0
length_m = 0.9
diameter_m = 0.7
sub_mass_kg = 12.0
sub_freq_hz = 120.0
sub_damping_ratio = 0.02
''')
(OUT / "rideshare_mission.toml").write_text('''extends = "falcon9-rideshare"
name = "rideshare-mission"
title = "Falcon 9 rideshare plate, with an example frequency requirement"
[frequency]
axial_min_hz = 25.0
lateral_min_hz = 10.0
source = "a spacecraft-design textbook's example requirement, not the rideshare guide's"
confidence = "secondary"
''')
veh = lvctrl.load_vehicle(OUT / "rideshare_180kg.toml")
mission = lvctrl.load_launcher(OUT / "rideshare_mission.toml")
for line in mission.sources():
    print(line[:150])"""),
    ("md", """## Hard-mounted

The payload's interface held to the plate: the payload sees the MPE itself (5.57 Grms), its
instrument the MPE through its own 120 Hz mode.  The rideshare guide's own design load
factors (its Figure 3-1) could not be read in the copy found, so the Falcon 9 standard-mass
envelope (`falcon9`, Figure 4-1) stands in for them: it notches the sine test and loads the
isolator statically."""),
    ("code", """KW = dict(vehicle=veh, loads="falcon9", n_seeds=4, duration_s=4.0)
hard = lvctrl.launch(None, mission, **KW)
print(hard.report())"""),
    ("md", """## The best passive isolator

Its frequency and damping tuned to the least random Grms of the payload, the stroke (the
static sag under the worst load case plus the largest dynamic stroke) within 12 mm of the
15.9 mm travel, and the payload CG's sine response no more than 10 dB over the design load
factors (the deepest notch the rideshare rules allow the sine test)."""),
    ("code", """NOTCH = 10 ** (10 / 20)  # the sine test notched at most 10 dB (the rideshare rules' deepest)
passive = lvctrl.tune_launch(lvctrl.design.shipped_design("passive_30hz"),
                             {"isolator_hz": (4.0, 60.0), "isolator_damping": (0.01, 0.9)}, mission,
                             objective="random", constraints={"max_stroke_mm": 12.0, "cg_within_loads": NOTCH},
                             loads="falcon9", vehicle=veh, search=SearchOptions(budget=100),
                             refine=RefineOptions(polish=40))
print(passive.report())
passive.save(OUT / "nb_rideshare_passive.toml")"""),
    ("md", """## A tuned hybrid

The PID on the payload accelerometer (its integral a sky-hook damper), its gains and the
isolator free, the actuator's vibration force within 100 N RMS."""),
    ("code", """hybrid = lvctrl.tune_launch(lvctrl.design.shipped_design("pid_32hz"),
                            {"kp": (0.1, 300.0), "ki": (100.0, 1e5), "kd": (1e-4, 1.0),
                             "isolator_hz": (4.0, 60.0), "isolator_damping": (0.01, 0.9)}, mission,
                            objective="random", constraints={"max_stroke_mm": 12.0, "max_force_rms_n": 100.0,
                                                              "cg_within_loads": NOTCH},
                            loads="falcon9", vehicle=veh, search=SearchOptions(budget=300),
                            refine=RefineOptions(polish=80))
print(hybrid.report())
hybrid.save(OUT / "nb_rideshare_hybrid.toml")"""),
    ("md", """## Side by side: each environment's reduction, the rattle space, the fundamental

The random and sine reductions per band (the payload over the input: below 1 is isolation),
the shock's, the stroke and what is left of the travel, and the fundamentals against the
mission's requirement."""),
    ("code", """runs = {"hard mount": hard, "passive": lvctrl.launch(passive.design, mission, **KW),
        "hybrid": lvctrl.launch(hybrid.design, mission, **KW)}
print(f"{'':12s} {'Grms':>6s} {'sub':>6s} {'rnd 10-50':>9s} {'rnd 50-100':>10s} {'sine pk':>7s} {'sine 10-50':>10s} "
      f"{'shock':>6s} {'left mm':>7s} {'f_ax Hz':>7s} {'f_lat Hz':>8s}")
for name, r in runs.items():
    ra, sa = r.random["axial"], r.sine["axial"]
    left = min((c.rattle_left_m for c in r.static), default=float("nan"))
    print(f"{name:12s} {ra.exact_grms['payload']:6.3f} {ra.exact_grms['sub']:6.3f} {ra.reduction[0]['ratio']:9.3f} "
          f"{ra.reduction[1]['ratio']:10.3f} {sa.peak_g:7.3f} {sa.reduction[0]['ratio']:10.3f} "
          f"{r.shock['axial'].reduction[0]['ratio']:6.3f} {1e3 * left:7.2f} {r.fundamentals_hz['axial']:7.2f} "
          f"{r.fundamentals_hz['lateral']:8.2f}")
for name in ("passive", "hybrid"):
    runs[name].plot()"""),
    ("md", """## The test levels before and after

The payload tested without its isolator, to what it sees behind it: the rideshare rules
(acceptance the MPE, protoflight +3 dB, qualification +6 dB; the NASA-STD-7001B workmanship
floor under every level)."""),
    ("code", """import dataclasses

res = lvctrl.launch(hybrid.design, mission, vehicle=veh, loads="falcon9", n_seeds=0, sweep=False)
print("\\n".join(launch_levels(res).report()[1:]))
print("without the workmanship floor (a mission whose rules do not apply it):")
bare = dataclasses.replace(res.rules, workmanship=False)
print("\\n".join(launch_levels(res, rules=bare).report()[1:5]))"""),
    ("md", """## Why not 5:1 or 10:1 everywhere: the rattle space

SoftRide's published claim is about 5:1 in 10-50 Hz and the hybrid VALPE-2 flight's "up to
10:1".  Behind a 12 mm stroke the isolator cannot go below about 14 Hz: the sag under the
6 g of the design load factors is ``6 g / (2 pi f)^2`` (7.7 mm at 14 Hz), so the isolator's
resonance sits inside the 10-50 Hz band and the sine there is amplified, not reduced.  The
front below tunes the passive isolator again for travels of 8 to 32 mm (the stroke limit the
travel): what the reduction costs in rattle space, and where the GN&C floor (the payload's
rocking mode at 6 Hz at least) and the 10 dB notch take over from the travel."""),
    ("code", """print(f"{'travel mm':>9s} {'Grms':>6s} {'10-50 Hz':>8s} {'f_ax Hz':>7s} {'f_lat Hz':>8s} {'stroke mm':>9s} "
      f"{'notch dB':>8s}")
for travel in (8.0, 12.0, 16.0, 24.0, 32.0):
    t = lvctrl.tune_launch(lvctrl.design.shipped_design("passive_30hz"),
                           {"isolator_hz": (2.0, 60.0), "isolator_damping": (0.01, 0.9)}, mission, objective="random",
                           constraints={"max_stroke_mm": travel, "cg_within_loads": NOTCH}, loads="falcon9",
                           vehicle=veh, search=SearchOptions(budget=60), stop_mm=travel,
                           refine=RefineOptions(polish=30))
    st = t.best.stats
    r = lvctrl.launch(t.design, mission, vehicle=veh, loads="falcon9", n_seeds=0, sweep=False)
    print(f"{travel:9.0f} {st['random_grms_exact']:6.3f} {1 / r.random['axial'].reduction[0]['ratio']:6.1f}:1 "
          f"{st['fundamental_hz_exact']:7.2f} {st['lateral_fundamental_hz_exact']:8.2f} {st['stroke_mm_exact']:9.2f} "
          f"{20 * np.log10(max(st['cg_load_ratio_exact'], 1.0)):8.1f}")"""),
]


def main() -> None:
    nb = new_notebook()
    nb.cells = [new_markdown_cell(src) if kind == "md" else new_code_cell(src) for kind, src in CELLS]
    nb.metadata["kernelspec"] = {"display_name": "Python 3", "language": "python", "name": "python3"}
    nbformat.validate(nb)
    nbformat.write(nb, "notebooks/launch_rideshare.ipynb")


if __name__ == "__main__":
    main()
