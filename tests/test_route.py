"""One route into the engine: every entry point that flies a design reaches the engine's entry
points (``simulate_many``, ``simulate_law``) through :func:`lvctrl.sim._verification.flying.fly_seeds`."""

import importlib
import pkgutil
import sys
from pathlib import Path

import control
import numpy as np
import pytest

import lvctrl
from lvctrl.sim._engine import engine
from lvctrl.sim._verification import flying
from lvctrl.studies import sweep_passive
from lvctrl.studies._runs import Execution

DESIGNS = Path(__file__).resolve().parents[1] / "designs"
SPAN = (20.0, 21.0)


@pytest.fixture
def engine_calls(monkeypatch):
    """Wrap the engine's entry points wherever a module holds them: each call records whether
    ``fly_seeds`` is on the stack."""
    for info in pkgutil.walk_packages(lvctrl.__path__, "lvctrl."):
        if info.name.endswith("designer_widget"):
            continue  # needs ipywidgets; it flies through lvctrl._interactive
        importlib.import_module(info.name)
    calls = []
    route = flying.fly_seeds.__code__
    originals = {engine.simulate_many, engine.simulate_law}

    def wrap(fn):
        def through(*args, **kwargs):
            f, seen = sys._getframe(1), False
            while f is not None and not seen:
                seen, f = f.f_code is route, f.f_back
            calls.append((fn.__name__, seen))
            return fn(*args, **kwargs)
        return through

    for name, module in list(sys.modules.items()):
        if not name.startswith("lvctrl"):
            continue
        for attr in ("simulate_many", "simulate_law"):
            fn = getattr(module, attr, None)
            if fn in originals:
                monkeypatch.setattr(module, attr, wrap(fn))
    return calls


def _law():
    return control.nlsys(lambda t, x, u, p: x, lambda t, x, u, p: -500.0 * np.tanh(u[:1] / 0.01),
                         inputs=["v_payload_m_s"], outputs=["u"], states=1, dt=1 / 400, name="tanh")


ENTRY_POINTS = {
    "verify, one seed": lambda: lvctrl.verify(DESIGNS / "pid_32hz.toml", span_s=SPAN, seed=3),
    "verify, many seeds": lambda: lvctrl.verify(DESIGNS / "pid_32hz.toml", span_s=SPAN, seeds=[4, 5]),
    "verify, white noise": lambda: lvctrl.verify(DESIGNS / "ppf_thesis_32hz.toml", span_s=SPAN,
                                                 white_noise=np.random.default_rng(1).standard_normal((400, 2))),
    "verify, a nonlinear law": lambda: lvctrl.verify(DESIGNS / "passive_30hz.toml", span_s=SPAN, controller=_law()),
    "verify, a digital period of 4 holds": lambda: lvctrl.verify(
        DESIGNS / "passive_30hz.toml", span_s=SPAN, controller=control.ss(control.c2d(control.tf(
            [-3000.0], [1 / 60.0, 1]), 4 / 400), inputs=["v_payload_m_s"], outputs=["u"])),
    "compare": lambda: lvctrl.compare([DESIGNS / "pid_32hz.toml", DESIGNS / "lqg_32hz.toml"], n_seeds=2,
                                      span_s=SPAN, execution=Execution(workers=1)),
    "specs": lambda: lvctrl.specs(DESIGNS / "pid_32hz.toml", n_seeds=2, span_s=(20.0, 24.0),
                                  srs_window=(22.0, 23.0), execution=Execution(workers=1)),
    "sweep": lambda: sweep_passive([25.0], n_seeds=1, span_s=SPAN, execution=Execution(workers=1)),
    "tune": lambda: lvctrl.tune(DESIGNS / "pid_32hz.toml", "kp", n_seeds=2, held_out=0, span_s=SPAN,
                                refine=lvctrl.studies.RefineOptions(finalists=0),
                                search=lvctrl.studies.SearchOptions(budget=5)),
    "the designer": lambda: lvctrl.designer(DESIGNS / "pid_32hz.toml").fly(span_s=SPAN, seed=6),
}


@pytest.mark.parametrize("entry", list(ENTRY_POINTS))
def test_every_entry_point_reaches_the_engine_through_fly_seeds(entry, engine_calls):
    lvctrl.clear_caches()  # nothing flown before may stand in for this run's flights
    ENTRY_POINTS[entry]()
    # it flew (a test that cannot fail otherwise), and every flight went through the one route
    assert engine_calls, f"{entry} flew nothing"
    assert all(seen for _, seen in engine_calls), f"{entry}: {engine_calls}"


def test_a_verify_reads_each_file_once_and_realises_each_controller_once(monkeypatch):
    # issue 36: a design is resolved once on the way down: its file read once, the vehicle's
    # once, each loop's controller (the design's axial and lateral, the baseline's) realised
    # once; a second verify on another seed reads and realises nothing again
    import collections
    import tomllib

    from lvctrl.design import _controllers

    lvctrl.clear_caches()
    reads, realised = collections.Counter(), collections.Counter()
    load, realise = tomllib.load, _controllers._realization  # noqa: SLF001 - the uncached builder

    def counting_load(fh):
        reads[Path(fh.name).name] += 1
        return load(fh)

    def counting_realise(design, plant, axis, veh):
        realised[(design.name, axis)] += 1
        return realise(design, plant, axis, veh)

    monkeypatch.setattr(tomllib, "load", counting_load)
    monkeypatch.setattr(_controllers, "_realization", counting_realise)
    lvctrl.verify(DESIGNS / "lqg_32hz.toml", span_s=SPAN)
    assert reads == {"lqg_32hz.toml": 1, "thesis.toml": 1}, reads
    assert realised == {("lqg_32hz", "axial"): 1, ("lqg_32hz", "lateral"): 1, ("baseline", "axial"): 1}, realised
    lvctrl.verify(DESIGNS / "lqg_32hz.toml", span_s=SPAN, seed=1)
    # issue 37: the unchanged file is kept loaded (load_design: its path, modification time and
    # size), so neither read again nor realised again
    assert sum(realised.values()) == 3 and reads["lqg_32hz.toml"] == 1
