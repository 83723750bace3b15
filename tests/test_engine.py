"""The engine's rooms and its stepper: one precomputation run for many seeds, the typed loop
matrices, and the engine's size (the house: no room over about 600 lines)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import lvctrl
from lvctrl.sim._engine.engine import Stepper, simulate, simulate_many
from lvctrl.sim._engine.hold import zoh
from lvctrl.sim._engine.loop import LoopMatrices
from lvctrl.sim._engine.options import EarlyStop, EngineOptions
from lvctrl.sim._engine.samples import noise_draws, span_flight
from lvctrl.sim._loops.axial import AxialModel

ROOT = Path(__file__).resolve().parents[1]
DESIGNS = ROOT / "designs"
K0, K1 = 8000, 8400  # 20-21 s: the sample grid's holds


def _model_and_span(name="pid_32hz"):
    veh = lvctrl.load_vehicle()
    design = lvctrl.load_design(DESIGNS / f"{name}.toml")
    flight, fs = span_flight(veh, K0, K1)
    return AxialModel(design, veh), design, flight, fs


def test_a_stepper_runs_many_seeds_as_each_seed_alone():
    # one precomputation (blocks, edges) run for two seeds, then again for a third: each record
    # bit-equal to simulate() of that seed alone (independent call, its own precomputation)
    model, design, flight, fs = _model_and_span()
    st = Stepper(model, flight, 20.0, K1 - K0, samples=fs, saturation=True)
    lim = np.full(K1 - K0, design.actuator.limit_n)
    draws = np.stack([noise_draws(K0, K1, s, None) for s in (1, 2)])
    edges = st.edges
    recs = st.run(draws, lim) + st.run(noise_draws(K0, K1, 3, None)[None], lim)
    assert st.edges is edges
    for seed, rec in zip((1, 2, 3), recs):
        alone = simulate(model, flight, noise_draws(K0, K1, seed, None), 20.0, limits=lim)
        np.testing.assert_array_equal(rec.record, alone.record)
        np.testing.assert_array_equal(rec.saturated, alone.saturated)
    many = simulate_many(model, flight, draws, 20.0, samples=fs, limits=lim)
    np.testing.assert_array_equal(many[1].record, recs[1].record)


def test_the_stepper_refuses_what_it_was_not_built_for():
    model, design, flight, fs = _model_and_span()
    st = Stepper(model, flight, 20.0, K1 - K0, samples=fs)
    with pytest.raises(ValueError, match=r"limits: got a force limit for a stepper built with saturation=False"):
        st.run(noise_draws(K0, K1, 0, None)[None], np.full(K1 - K0, 100.0))
    with pytest.raises(ValueError, match=r"draws: got shape \(1, 10, 2\); allowed: \(seeds, 400, 2\)"):
        st.run(np.zeros((1, 10, 2)))
    with pytest.raises(ValueError, match="refresh_tol: got 0"):
        Stepper(model, flight, 20.0, K1 - K0, samples=fs, engine=EngineOptions(refresh_tol=0.0))


def test_loop_matrices_are_typed_and_their_hold_is_exact():
    # the model hands the engine a LoopMatrices; its held-input transition over a hold equals
    # scipy's expm of the augmented matrix (Van Loan's construction written out here)
    import scipy.linalg

    model, _, flight, fs = _model_and_span()
    st = Stepper(model, flight, 20.0, K1 - K0, samples=fs)
    coef = st.edges.coefs[(0, +1)]
    m = model.matrices(coef, scaled=True, saturation=True)
    assert isinstance(m, LoopMatrices)
    assert m.a_sat.shape[0] == m.a.shape[0] and m.b_sat.shape[1] == m.b.shape[1] + 1
    ts = 1 / 400
    n, k = m.b.shape
    big = np.zeros((n + k, n + k))
    big[:n, :n], big[:n, n:] = m.a, m.b
    ex = scipy.linalg.expm(big * ts)
    phi, gam, _, _ = zoh(m.a, m.b, ts)
    np.testing.assert_allclose(phi, ex[:n, :n], rtol=0, atol=1e-12 * np.max(np.abs(ex[:n, :n])))
    np.testing.assert_allclose(gam, ex[:n, n:], rtol=0, atol=1e-12 * np.max(np.abs(ex[:n, n:])))
    kept = m.keep_rows([0, 2])
    np.testing.assert_array_equal(kept.cr, m.cr[[0, 2]])
    np.testing.assert_array_equal(kept.dr_sat, m.dr_sat[[0, 2]])
    assert kept.a is m.a


def test_no_module_over_about_600_lines_and_no_function_over_80():
    # the house (issue 23): sim/_engine/engine.py was 1437 lines of six concerns and cli.py 943; every
    # module stays readable in one sitting (at most 610 lines) and every function's code (its
    # docstring aside: the numpydoc Parameters are wanted) at most 80 lines
    import ast

    long_modules, long_functions = [], []
    for path in sorted((ROOT / "src" / "lvctrl").rglob("*.py")):
        text = path.read_text()
        if text.count("\n") > 610:
            long_modules.append(f"{path.relative_to(ROOT)}: {text.count(chr(10))} lines")
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                first = node.body[0]
                doc = (first.end_lineno - first.lineno + 1 if isinstance(first, ast.Expr)
                       and isinstance(first.value, ast.Constant) and isinstance(first.value.value, str) else 0)
                code = node.end_lineno - node.lineno + 1 - doc
                if code > 80:
                    long_functions.append(f"{path.relative_to(ROOT)}:{node.name}: {code} lines")
    assert not long_modules and not long_functions, long_modules + long_functions


def test_a_run_abandoned_by_its_caller_is_the_full_runs_prefix():
    # simulate_many(abandon=...) asks after every block with each seed's hold mean squares
    # summed so far; True stops every seed there.  The records kept are the full run's first
    # holds to the last bit (the same recursion), the sums it was shown are the full run's
    # (numpy's own sum of the kept holds' mean squares), and it stopped at the first block whose
    # sums passed the caller's line: half the full run's payload mean square.
    veh = lvctrl.load_vehicle()
    design = lvctrl.load_design(DESIGNS / "pid_32hz.toml")
    k1 = K0 + 4000  # 20-30 s: several blocks
    flight, fs = span_flight(veh, K0, k1)
    model = AxialModel(design, veh)
    lim = np.full(k1 - K0, design.actuator.limit_n)
    draws = np.stack([noise_draws(K0, k1, s, None) for s in (4, 5)])
    names = ("a_payload_m_s2", "actuator_n")
    full = simulate_many(model, flight, draws, 20.0, samples=fs, limits=lim, mean_squares=names)
    col = full[0].mean_square_names.index("a_payload_m_s2")
    half = 0.5 * sum(float(r.hold_mean_square[:, col].sum()) for r in full)
    shown = []

    def abandon(sums, holds):
        assert holds == k1 - K0 and sums["a_payload_m_s2"].shape == (2,)
        shown.append({k: v.copy() for k, v in sums.items()})
        return float(sums["a_payload_m_s2"].sum()) > half

    cut = simulate_many(model, flight, draws, 20.0, samples=fs, limits=lim, mean_squares=names,
                        early=EarlyStop(abandon=abandon))
    done = cut[0].t_s.size
    assert 0 < done < k1 - K0 and all(r.t_s.size == done for r in cut)
    assert all(r.abandoned_at_s == pytest.approx(20.0 + done / 400.0, abs=1e-9) for r in cut)
    assert all(f.abandoned_at_s is None for f in full)
    for r, f in zip(cut, full):
        np.testing.assert_array_equal(r.record, f.record[:done])
        np.testing.assert_array_equal(r.hold_mean_square, f.hold_mean_square[:done])
    seen = np.array([r.hold_mean_square[:, col].sum() for r in cut])
    np.testing.assert_allclose(shown[-1]["a_payload_m_s2"], seen, rtol=1e-12)
    assert float(shown[-1]["a_payload_m_s2"].sum()) > half >= float(shown[-2]["a_payload_m_s2"].sum())
    # the payload RMS metric's floor: its value from the whole run's sums, less from a part
    from lvctrl.sim._metrics.metrics import RUN_METRICS

    g0 = lvctrl.load_vehicle().earth.g0_m_s2
    payload = next(m for m in RUN_METRICS if m.name == "payload_rms_g")
    whole = float(full[0].hold_mean_square[:, col].sum())
    assert payload.floor(whole, k1 - K0, g0) == pytest.approx(payload.of(full[0], g0), rel=1e-12)
    assert payload.floor(float(seen[0]), k1 - K0, g0) < payload.of(full[0], g0)


def test_an_edges_and_its_transitions_are_freed_without_the_cycle_collector():
    # issue 37: Edges -> Transitions -> a lambda of the Edges was a reference cycle that kept
    # every edge's matrices (about 300 MiB in a tune) alive until the cyclic collector ran
    import gc
    import weakref

    import lvctrl
    from lvctrl.sim._engine import edges

    lvctrl.clear_caches()
    gc.collect()
    gc.disable()
    try:
        lvctrl.verify(Path(__file__).resolve().parents[1] / "designs" / "pid_32hz.toml", span_s=(20.0, 21.0),
                      lateral=False)
        kept = [e for _, e in edges._EDGE_CACHE.values()]  # noqa: SLF001 - what the call kept
        for e in kept:
            for k in list(e.index)[:4]:
                t = e.transitions(*k)  # what the limiter asks for at a limited hold's edge
                if t._make_saturated is not None:  # noqa: SLF001
                    t.ensure_saturation()
        assert any(e._trans for e in kept)  # noqa: SLF001 - the transitions the cycle went through
        refs = [weakref.ref(e) for e in kept]
        del kept, e, t
        lvctrl.clear_caches()
        assert refs and all(r() is None for r in refs)  # freed by reference counting alone
    finally:
        gc.enable()


@pytest.mark.parametrize("case", ["limited", "diverging", "abandoned"])
def test_the_compiled_block_loop_flies_what_the_python_one_does(case, monkeypatch):
    # kernels.block_runner flies a run of blocks up to the next event in one C call and hands back a
    # block that needs the limiter or leaves the bound; the Python loop flies every block through
    # advance_block.  Both must give the same records, saturated holds, mean squares and stops to
    # the last bit: pid_32hz over 0-90 s (its limit reached in a few blocks, the staging events),
    # the same loop with kd = 50 N s/m and kp = 1e4 N/m (it diverges at 1.6 s: the reference is
    # the Python loop, not a number), and a run abandoned half-way by its caller
    from lvctrl.sim._engine import engine, kernels

    if kernels.block_runner is None:
        pytest.skip("the C extension is not built here")
    import dataclasses

    veh = lvctrl.load_vehicle()
    design = lvctrl.load_design(DESIGNS / "pid_32hz.toml")
    k1 = 36_000 if case != "abandoned" else 8_000
    limits = np.full(k1, design.actuator.limit_n)
    if case == "diverging":
        design = dataclasses.replace(design, controller=dataclasses.replace(design.controller, kp=1e4, kd=50.0))
        limits = None
    flight, fs = span_flight(veh, 0, k1)
    model = AxialModel(design, veh)
    draws = np.stack([noise_draws(0, k1, s, None) for s in (1, 2, 3)])
    names = ("a_payload_m_s2", "actuator_n")
    early = EarlyStop(abandon=lambda sums, holds: float(sums["a_payload_m_s2"].sum()) > 1.0) \
        if case == "abandoned" else None

    def fly():
        return simulate_many(model, flight, draws, 0.0, samples=fs, limits=limits, mean_squares=names, early=early)

    compiled = fly()
    monkeypatch.setattr(engine, "block_runner", None)
    plain = fly()
    for a, b in zip(compiled, plain):
        np.testing.assert_array_equal(a.record, b.record)
        np.testing.assert_array_equal(a.saturated, b.saturated)
        np.testing.assert_array_equal(a.hold_mean_square, b.hold_mean_square)
        assert (a.diverged_at_s, a.abandoned_at_s) == (b.diverged_at_s, b.abandoned_at_s)
    if case == "limited":
        assert all(r.saturated.any() and r.diverged_at_s is None for r in compiled)
    elif case == "diverging":
        assert all(r.diverged_at_s is not None and r.diverged_at_s < 5.0 for r in compiled)
    else:
        assert all(r.abandoned_at_s is not None and r.t_s.size < k1 for r in compiled)


def test_a_second_design_shares_the_plant_and_gets_the_loop_it_would_alone():
    # issue 37, item 3: the block edges' coefficients and the plant at them (AxialModel._shared)
    # do not depend on the controller, so a design flown after another on the same samples and
    # isolator takes them as kept; its loop must be, to the last bit, the one it gets with
    # nothing kept (the caches cleared), and one edge's loop (at=[i], a limiter's) the row of
    # the whole stack (the bits test_verify's records depend on)
    from lvctrl._caches import clear_caches
    from lvctrl.sim._engine.edges import edge_coefficient_sets
    from lvctrl.sim._loops.axial import SHARED_PLANTS

    veh = lvctrl.load_vehicle()
    pid = lvctrl.load_design(DESIGNS / "pid_32hz.toml")
    import dataclasses

    # a tune's next candidate: its gain changed, the isolator not
    gains = dataclasses.replace(pid.controller, kp=2 * pid.controller.kp)
    other = dataclasses.replace(pid, name="pid_kp2", controller=gains)
    flight, fs = span_flight(veh, 0, 36_000)

    def loop_of(design):
        stepper = Stepper(AxialModel(design, veh), flight, 0.0, 36_000, samples=fs)
        keys, _, values = edge_coefficient_sets(fs, stepper.sched, veh, 36_000)
        return stepper.model, values, stepper.model.loop_stack(values, saturation=True)

    clear_caches()
    _, _, alone = loop_of(other)
    clear_caches()
    _, first, _ = loop_of(pid)
    model, values, shared = loop_of(other)
    assert values is first  # the same list: the coefficients kept
    assert SHARED_PLANTS.get(values, (True, pid.isolator, model.n, id(veh))) is not None
    for name in ("a", "b", "cr", "dr", "lz", "lu", "a_sat", "b_sat", "cr_sat", "dr_sat"):
        assert np.array_equal(getattr(shared, name), getattr(alone, name)), name
    for i in (0, len(values) // 2, len(values) - 1):
        one = model.loop_stack(values, saturation=True, at=[i])
        for name in ("a", "b", "cr", "dr", "lz", "lu", "a_sat", "b_sat", "cr_sat", "dr_sat"):
            assert np.array_equal(getattr(one, name)[0], getattr(shared, name)[i]), (name, i)
    with pytest.raises(ValueError):  # kept for every design: read-only
        SHARED_PLANTS.get(values, (True, pid.isolator, model.n, id(veh)))[1][0][0, 0, 0] = 1.0
    # a limiter's edges ask for the opened loop alone (closed=False): the same bits, the closed
    # loop not built
    opened = model.loop_stack(values, saturation=True, at=[3, 4], closed=False)
    assert opened.a is None and opened.cr is None and opened.lz is None
    for name in ("a_sat", "b_sat", "cr_sat", "dr_sat", "yz", "yu", "ya"):
        assert np.array_equal(getattr(opened, name), getattr(shared, name)[3:5]), name
    from lvctrl.sim._loops.lateral import lateral_model  # the lateral loop gives the same contract
    lat = lateral_model(pid, veh)
    full, alone = (lat.loop_stack(values, saturation=True, at=[3, 4], closed=c) for c in (True, False))
    assert alone.a is None and alone.cr is None and full.a is not None
    for name in ("a_sat", "b_sat", "cr_sat", "dr_sat"):
        assert np.array_equal(getattr(alone, name), getattr(full, name)), name


def test_a_gains_only_design_takes_an_earlier_designs_opened_loop_bit_for_bit():
    # issue 37: the opened loop (the held force replacing the controller's output) reads the kept
    # plant and the controller's state matrices only, so a tune's next candidate with a PID's
    # gains changed finds each edge's saturated hold an earlier design built (OPENED_EDGES,
    # under AxialModel.opened_inputs) without building its loop; what it takes must be, to the
    # last bit, what it builds alone (the caches cleared); one whose state matrices differ (the
    # derivative filter's corner) must not take it
    import dataclasses

    from lvctrl._caches import clear_caches
    from lvctrl.sim._engine.edges import OPENED_EDGES

    veh = lvctrl.load_vehicle()
    pid = lvctrl.load_design(DESIGNS / "pid_32hz.toml")
    flight, fs = span_flight(veh, 0, 36_000)

    def variant(name, **fields):
        return dataclasses.replace(pid, name=name, controller=dataclasses.replace(pid.controller, **fields))

    def holds(design, at=(5, 120, 250)):
        st = Stepper(AxialModel(design, veh), flight, 0.0, 36_000, samples=fs, saturation=True)
        return {i: st.edges.saturated(i) for i in at}

    fields = ("phi", "gam", "phi_h", "gam_h", "cr", "dr", "h", "ms")
    gains = variant("pid_gains", kp=2 * pid.controller.kp, kd=0.5 * pid.controller.kd)
    clear_caches()
    alone = holds(gains)
    clear_caches()
    first = holds(pid)
    assert len(OPENED_EDGES) >= 3
    taken = holds(gains)
    for i, got in taken.items():
        assert got is first[i]  # taken, not built
        for name in fields:
            assert np.array_equal(getattr(got, name), getattr(alone[i], name)), (i, name)
        assert all(np.array_equal(a, b) for a, b in zip(got.y_rows, alone[i].y_rows))
        with pytest.raises(ValueError):  # shared by both designs: read-only
            got.cr[0, 0] = 1.0
    other = holds(variant("pid_filter", derivative_filter_hz=120.0))
    assert all(other[i] is not first[i] and not np.array_equal(other[i].phi, first[i].phi) for i in other)


def test_saturated_edges_are_built_in_runs_each_edge_as_alone():
    # issue 37: a limit is reached in stretches of the flight, so the saturated-hold transitions
    # are built for neighbouring edges in one stack (SaturatedEdges: 2 edges, doubled while a run
    # goes on, up to SATURATION_RUN_MAX); each edge's must be, to the last bit, what it gets built
    # alone (the per-edge path it replaced: the loop at [i], zoh, the mean-square factors)
    from lvctrl.sim._engine.edges import SATURATION_RUN_MAX, SaturatedEdges
    from lvctrl.sim._engine.hold import mean_square_rows, mean_square_step
    from lvctrl.sim._metrics.metrics import integrated_records

    veh = lvctrl.load_vehicle()
    design = lvctrl.load_design(DESIGNS / "pid_32hz.toml")
    flight, fs = span_flight(veh, 0, 36_000)
    model = AxialModel(design, veh)
    st = Stepper(model, flight, 0.0, 36_000, samples=fs, saturation=True,
                 mean_squares=integrated_records("axial", model.record_names))
    edges = st.edges
    sat = edges.saturated
    assert isinstance(sat, SaturatedEdges) and sat.count == len(edges.keys)
    built = []
    real_build = sat._build
    sat._build = lambda at: built.append(list(at)) or real_build(at)
    for i in range(0, 40):  # a run of blocks at their limit: edges 0, 1, 2, ... asked in order
        sat(i)
    sat(100)  # a new stretch starts again from two
    assert built[:4] == [[0, 1], [2, 3, 4, 5], list(range(6, 14)), list(range(14, 30))]
    assert built[4] == list(range(30, 30 + SATURATION_RUN_MAX)) and built[5] == [100, 101]
    rows = [model.record_names.index(r) for r in st.names]
    values = [edges.coefs[k] for k in edges.keys]
    for i in (0, 5, 31, 100):
        got = sat(i)
        one = model.loop_stack(values, scaled=True, saturation=True, at=[i]).at(0).keep_rows(rows)
        ref = zoh(one.a_sat, one.b_sat, edges.ts)
        for a, b in zip((got.phi, got.gam, got.phi_h, got.gam_h), ref):
            assert np.array_equal(a, b), i
        assert np.array_equal(got.cr, one.cr_sat) and np.array_equal(got.dr, one.dr_sat)
        h = np.hstack([one.cr_sat, one.dr_sat])[edges.ms_rows]
        ms = mean_square_rows(mean_square_step(one.a_sat[None], one.b_sat[None], edges.ts), h[None])[0]
        assert np.array_equal(got.ms, ms), i


def test_saturated_holds_kept_for_a_design_whose_opened_loop_is_the_same():
    # issue 37: a PID's gains are its controller's output rows, which the held force replaces,
    # so a design with other gains has, edge for edge, the same opened loop (a_sat, b_sat, its
    # record rows): its saturated holds are taken from SATURATED_HOLDS (the very arrays, read-only),
    # and must be, to the last bit, what the loop there gives built alone; another isolator
    # changes the loop and is computed anew
    import dataclasses

    from lvctrl._caches import clear_caches
    from lvctrl.sim._engine.edges import SATURATED_HOLDS
    from lvctrl.sim._engine.hold import mean_square_rows, mean_square_step
    from lvctrl.sim._metrics.metrics import integrated_records

    clear_caches()
    veh = lvctrl.load_vehicle()
    base = lvctrl.load_design(DESIGNS / "pid_32hz.toml")
    flight, fs = span_flight(veh, 0, 36_000)

    def saturated(design):
        model = AxialModel(design, veh)
        st = Stepper(model, flight, 0.0, 36_000, samples=fs, saturation=True,
                     mean_squares=integrated_records("axial", model.record_names))
        return model, st, [st.edges.saturated(i) for i in (40, 41, 200)]

    _, _, first = saturated(base)
    assert len(SATURATED_HOLDS) == 4  # edges 40, 41 (one stack of two), 200, 201
    gains = dataclasses.replace(base, controller=dataclasses.replace(base.controller, kp=base.controller.kp * 1.7,
                                                                     kd=base.controller.kd * 0.6))
    model, st, again = saturated(gains)
    assert len(SATURATED_HOLDS) == 4
    edges, rows = st.edges, [model.record_names.index(r) for r in st.names]
    values = [edges.coefs[k] for k in edges.keys]
    for i, a, b in zip((40, 41, 200), first, again):
        assert a.phi is b.phi and a.ms is b.ms and not b.phi.flags.writeable
        one = model.loop_stack(values, scaled=True, saturation=True, at=[i]).at(0).keep_rows(rows)
        for got, ref in zip((b.phi, b.gam, b.phi_h, b.gam_h), zoh(one.a_sat, one.b_sat, edges.ts)):
            assert np.array_equal(got, ref), i
        h = np.concatenate([b.cr, b.dr], axis=1)[edges.ms_rows]
        ms = mean_square_rows(mean_square_step(one.a_sat[None], one.b_sat[None], edges.ts), h[None])[0]
        assert np.array_equal(b.ms, ms), i
    iso = dataclasses.replace(base, isolator=dataclasses.replace(base.isolator, freq_hz=base.isolator.freq_hz * 1.1))
    _, _, other = saturated(iso)
    assert len(SATURATED_HOLDS) == 8 and not np.array_equal(other[0].phi, first[0].phi)


_ADVICE_PROBE = r"""
import numpy as np
from pathlib import Path
import lvctrl
from lvctrl.sim._engine.engine import Stepper
from lvctrl.sim._engine.pages import ordinary_pages
from lvctrl.sim._engine.samples import noise_draws, span_flight
from lvctrl.sim._loops.axial import AxialModel

def advised(a):
    # the VmFlags of the mapping holding a's middle byte (numpy advises from the page after
    # the allocation's first): "hg" is madvise(MADV_HUGEPAGE)
    addr, inside = a.ctypes.data + a.nbytes // 2, False
    for line in open("/proc/self/smaps"):
        head = line.split()[0]
        if "-" in head and not head.endswith(":"):
            lo, hi = (int(x, 16) for x in head.split("-"))
            inside = lo <= addr < hi
        elif inside and line.startswith("VmFlags:"):
            return "hg" in line.split()[1:]
    raise AssertionError("no mapping holds the array")

veh = lvctrl.load_vehicle()
design = lvctrl.load_design(Path(DESIGN))
flight, fs = span_flight(veh, 8000, 8400)
st = Stepper(AxialModel(design, veh), flight, 20.0, 400, samples=fs)
big = np.empty((128, 400, 13))
with ordinary_pages():
    inside = np.empty((128, 400, 13))
after = np.empty((128, 400, 13))
rec = st.run(np.stack([noise_draws(8000, 8400, s, None) for s in range(128)]))[0].record
print(advised(big), advised(inside), advised(after), advised(rec.base), rec.base.nbytes >= 4 << 20)
"""


def test_the_flights_records_are_allocated_without_the_huge_page_advice(tmp_path):
    # numpy advises huge pages for allocations of 4 MiB or more (numpy's alloc.c,
    # madvise(MADV_HUGEPAGE)); the kernel lists the advice as "hg" in the mapping's VmFlags
    # (proc(5)).  A fresh process, so no earlier allocation left its advice where these land.
    import subprocess
    import sys

    if not Path("/proc/self/smaps").is_file():
        pytest.skip("no /proc/self/smaps here")
    script = tmp_path / "probe.py"
    script.write_text(f"DESIGN = {str(DESIGNS / 'pid_32hz.toml')!r}\n" + _ADVICE_PROBE)
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, check=True).stdout.split()
    if out[0] != "True":
        pytest.skip("numpy gives no huge-page advice on this machine")
    # advised outside the context, not inside it, advised again after it; the engine's records
    # (a 5.3 MB array of 128 seeds x 400 holds x 13 records) not
    assert out == ["True", "False", "True", "False", "True"]
