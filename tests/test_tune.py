"""lvctrl.tune: the search finds known optima, keeps its constraints hard, resumes from its
checkpoint, is reproducible, grades candidates as the verifier does, and refuses bad input."""

from __future__ import annotations

import json
import math
from pathlib import Path

import control
import numpy as np
import pytest
import scipy.linalg

from lvctrl._cli import main
from lvctrl.design._controllers import build_controller, load_design
from lvctrl.sim._verification.verify import verify
from lvctrl.studies._mpe import tolerance_limit
from lvctrl.studies._runs import Execution
from lvctrl.studies._search import SearchOptions, search
from lvctrl.studies._space import FreeParameter, free_parameters, parse_constraints, parse_objective
from lvctrl.studies._tune import tune
from lvctrl.studies._tuned import Candidate

DESIGNS = Path(__file__).resolve().parent.parent / "designs"
OMEGA = 2 * math.pi * 30.0   # rad/s: any natural frequency; the optimum damping does not depend on it


def sdof_variance(zeta: float) -> float:
    """Absolute-acceleration variance of a single-degree-of-freedom isolator under unit white
    base acceleration, from the Lyapunov equation of a state space (scipy), not the closed
    form: the transmissibility H = (2 zeta w s + w^2) / (s^2 + 2 zeta w s + w^2) (base
    acceleration to the mass's absolute acceleration, strictly proper) in controllable form."""
    a = np.array([[0.0, 1.0], [-OMEGA**2, -2 * zeta * OMEGA]])
    b = np.array([[0.0], [1.0]])
    c = np.array([[OMEGA**2, 2 * zeta * OMEGA]])
    p = scipy.linalg.solve_continuous_lyapunov(a, -b @ b.T)
    return float((c @ p @ c.T)[0, 0])


def sdof_grade(values: dict) -> Candidate:
    v = sdof_variance(values["zeta"])
    return Candidate(dict(values), {"variance_mean": v}, True, (), v)


def test_the_sdof_objective_is_the_closed_form():
    # closed form of int |H|^2 dw / (2 pi) for H = (2 z w s + w^2)/(s^2 + 2 z w s + w^2):
    # w (1 + 4 z^2) / (4 z), least at z = 1/2 (d/dz: 4 - 1/z^2 = 0)
    for z in (0.05, 0.3, 0.5, 0.8):
        assert sdof_variance(z) == pytest.approx(OMEGA * (1 + 4 * z * z) / (4 * z), rel=1e-9)


@pytest.mark.parametrize("lo,hi,start", [(0.02, 0.95, 0.05), (0.05, 0.9, 0.8)])
def test_search_finds_the_sdof_optimum_damping_to_one_percent(lo, hi, start):
    params = (FreeParameter("zeta", lo, hi, start, log=hi / lo >= 10),)
    history = search(params, sdof_grade, budget=200, rng=np.random.default_rng(1))
    assert len(history) == 200
    assert history[0].values["zeta"] == pytest.approx(start)   # the start is the first candidate
    best = min(history, key=lambda c: c.score)
    assert best.values["zeta"] == pytest.approx(0.5, rel=0.01)


def test_search_on_two_parameters_finds_a_known_minimum():
    # a shifted quadratic in log space and a linear one: the minimum (3, 0.25) is known
    params = (FreeParameter("a", 0.1, 100.0, 1.0, log=True), FreeParameter("b", -1.0, 1.0, 0.0, log=False))

    def grade(v):
        s = (math.log(v["a"] / 3.0)) ** 2 + (v["b"] - 0.25) ** 2
        return Candidate(dict(v), {}, True, (), s)

    best = min(search(params, grade, budget=300, rng=np.random.default_rng(0)), key=lambda c: c.score)
    assert best.values["a"] == pytest.approx(3.0, rel=0.01)
    assert best.values["b"] == pytest.approx(0.25, abs=0.01)


def test_the_same_seed_gives_the_same_search_and_another_seed_another():
    params = (FreeParameter("zeta", 0.02, 0.95, 0.05, log=True),)
    one = [c.values["zeta"] for c in search(params, sdof_grade, budget=40, rng=np.random.default_rng(7))]
    two = [c.values["zeta"] for c in search(params, sdof_grade, budget=40, rng=np.random.default_rng(7))]
    three = [c.values["zeta"] for c in search(params, sdof_grade, budget=40, rng=np.random.default_rng(8))]
    assert one == two
    assert one[1:] != three[1:]


def test_an_infeasible_candidate_is_never_the_best():
    # the objective falls with zeta, but zeta < 0.4 breaks a (made-up) constraint: the best
    # feasible candidate is just above 0.4, and every candidate below is graded worse than it
    def grade(v):
        z = v["zeta"]
        if z < 0.4:
            return Candidate(dict(v), {}, False, ("zeta < 0.4",), 1e6 * (1 + 0.4 - z))
        return Candidate(dict(v), {}, True, (), z)

    history = search((FreeParameter("zeta", 0.02, 0.95, 0.8, log=True),), grade, budget=150,
                     rng=np.random.default_rng(3))
    assert any(not c.feasible for c in history)          # the search did go there
    best = min(history, key=lambda c: c.score)
    assert best.feasible and best.values["zeta"] == pytest.approx(0.4, rel=0.02)


def test_an_interrupted_search_resumes_from_its_checkpoint(tmp_path):
    params = (FreeParameter("zeta", 0.02, 0.95, 0.05, log=True),)
    full = search(params, sdof_grade, budget=60, rng=np.random.default_rng(5))
    calls = {"n": 0}

    def dies(values):
        calls["n"] += 1
        if calls["n"] > 25:
            raise KeyboardInterrupt
        return sdof_grade(values)

    ck = tmp_path / "ck.json"
    with pytest.raises(KeyboardInterrupt):
        search(params, dies, budget=60, rng=np.random.default_rng(5), checkpoint=ck, fingerprint="f")
    kept = len(json.loads(ck.read_text())["evaluations"])
    assert 0 < kept < 60                                   # whole generations kept, not the rest
    calls["n"] = -10**9
    counted = {"n": 0}

    def counts(values):
        counted["n"] += 1
        return sdof_grade(values)

    resumed = search(params, counts, budget=60, rng=np.random.default_rng(5), checkpoint=ck, fingerprint="f")
    assert [c.values for c in resumed] == [c.values for c in full]
    assert [c.score for c in resumed] == [c.score for c in full]
    assert counted["n"] == len({tuple(c.values.values()) for c in full}) - kept  # only the missing ones
    with pytest.raises(ValueError, match="checkpoint .*written by a different tune"):
        search(params, counts, budget=60, rng=np.random.default_rng(5), checkpoint=ck, fingerprint="other")


def _sdof_against(values: dict, beat: float | None = None) -> Candidate:
    """sdof_grade, abandoned as a flight would be when its score is above ``beat``: its score
    then a lower bound between the two (what the flight's floor would give)."""
    c = sdof_grade(values)
    if beat is not None and c.score > beat * 1.01:
        return Candidate(dict(values), {}, False, ("abandoned",), 0.5 * (beat * 1.01 + c.score), 1.0)
    return c


def test_a_pruned_search_asks_for_the_same_candidates_and_ends_at_the_same_best():
    # differential evolution keeps a trial only if it scores at most the member it competes
    # with; a trial abandoned above that member's score is dropped as its finished score would
    # be: the same candidates in the same order, the same best.  The solver's population is
    # checked against the members the trials were graded against after every generation.
    params = (FreeParameter("zeta", 0.02, 0.95, 0.05, log=True),)
    plain = search(params, sdof_grade, budget=60, rng=np.random.default_rng(5))
    pruned = search(params, _sdof_against, budget=60, rng=np.random.default_rng(5), prune=True)
    assert [c.values for c in pruned] == [c.values for c in plain]
    dropped = [(p, q) for p, q in zip(pruned, plain) if p.abandoned_at_s is not None]
    assert dropped and all(p.score < q.score for p, q in dropped)          # a lower bound, below the score
    assert all(p.score == q.score for p, q in zip(pruned, plain) if p.abandoned_at_s is None)
    assert min(c.score for c in pruned) == min(c.score for c in plain)
    # a bar that lies (an abandoned score below the member it had to beat) is caught, not used
    def lies(values, beat=None):
        c = sdof_grade(values)
        return Candidate(dict(values), {}, False, ("abandoned",), 0.5 * beat, 1.0) if beat is not None else c

    with pytest.raises(RuntimeError, match="abandoned candidate was kept"):
        search(params, lies, budget=60, rng=np.random.default_rng(5), prune=True)
    c = dropped[0][0]
    assert Candidate.from_summary(json.loads(json.dumps(c.summary()))) == c


def test_an_interrupted_pruned_search_resumes_to_the_same_candidates(tmp_path):
    # the checkpoint keeps abandoned candidates with their bounds; the resumed search rebuilds
    # the population from the replayed scores and goes on as the uninterrupted one did.  Resumed
    # without pruning, an abandoned candidate is flown again to the end (its bound is no score).
    params = (FreeParameter("zeta", 0.02, 0.95, 0.05, log=True),)
    whole = search(params, _sdof_against, budget=60, rng=np.random.default_rng(5), prune=True)
    calls = {"n": 0}

    def dies(values, beat=None):
        calls["n"] += 1
        if calls["n"] > 30:
            raise KeyboardInterrupt
        return _sdof_against(values, beat)

    ck = tmp_path / "ck.json"
    with pytest.raises(KeyboardInterrupt):
        search(params, dies, budget=60, rng=np.random.default_rng(5), checkpoint=ck, fingerprint="f", prune=True)
    kept = [e["candidate"] for e in json.loads(ck.read_text())["evaluations"]]
    assert 0 < len(kept) < 60 and any(c["abandoned_at_s"] is not None for c in kept)
    resumed = search(params, _sdof_against, budget=60, rng=np.random.default_rng(5), checkpoint=ck,
                     fingerprint="f", prune=True)
    assert [(c.values, c.score, c.abandoned_at_s) for c in resumed] == [
        (c.values, c.score, c.abandoned_at_s) for c in whole]
    plain = search(params, sdof_grade, budget=60, rng=np.random.default_rng(5), checkpoint=ck, fingerprint="f")
    assert all(c.abandoned_at_s is None for c in plain)
    assert [c.score for c in plain] == [c.score for c in search(params, sdof_grade, budget=60,
                                                                 rng=np.random.default_rng(5))]


def test_a_pruned_tune_on_the_flight_is_the_full_tune():
    # the same tune with and without abandoning: the same candidates, the same best; each
    # abandoned candidate's score a lower bound of its finished one (flown to the end here)
    kw = dict(n_seeds=4, held_out=0, span_s=(20.0, 40.0))
    full = tune(DESIGNS / "pid_32hz.toml", "kp,ki,kd", search=SearchOptions(budget=30, prune=False), **kw)
    cut = tune(DESIGNS / "pid_32hz.toml", "kp,ki,kd", search=SearchOptions(budget=30), **kw)
    assert [c.values for c in cut.history] == [c.values for c in full.history]
    assert cut.best == full.best and full.abandoned == 0 < cut.abandoned
    for c, f in zip(cut.history, full.history):
        if c.abandoned_at_s is None:
            assert c.score == f.score
        else:
            assert 20.0 < c.abandoned_at_s < 40.0 and c.score < f.score and "abandoned at" in c.violations[0]
    assert f"{cut.abandoned} abandoned" in cut.report()
    # a front of the candidates flown to the end says what it leaves out; the full tune's has them all
    with pytest.warns(RuntimeWarning, match=f"{cut.abandoned} of the {len(cut.history)} candidates were abandoned"):
        front = cut.pareto_front()
    assert set(id(c) for c in front) <= set(id(c) for c in cut.history if c.abandoned_at_s is None)
    assert full.pareto_front()


# -- on the flight --------------------------------------------------------------------------
@pytest.mark.slow  # over 3 s: a tune on the flight
def test_a_tune_on_the_flight_grades_as_verify_and_never_loses_to_its_start(tmp_path):
    res = tune(DESIGNS / "pid_32hz.toml", "kp,ki", n_seeds=2, held_out=0,
               constraints={"actuator_rms_n": 1300.0}, search=SearchOptions(budget=10))
    # the search's 10, then the polish's 12 per free parameter on the finalist seeds
    assert res.feasible and 10 < len(res.history) <= 10 + 24 and len(res.finalist_seeds) == 4
    # the limit is hard: every candidate over it (P95/50 actuator RMS) is infeasible, and some were
    over = [c for c in res.history if c.stats.get("actuator_rms_n_p95", 0.0) > 1300.0]
    assert over and not any(c.feasible for c in over)
    assert all(c.stats["actuator_rms_n_p95"] <= 1300.0 for c in res.history if c.feasible)
    # the start is among the finalists, re-flown on the finalist seeds: the choice never loses to it
    start_again = [f for s, f in res.finalists if s.values == res.start_candidate.values]
    assert start_again and res.best.score <= start_again[0].score
    # the start is graded as verify flies it: P95/50 of the payload RMS over seeds 0 and 1
    start = verify(DESIGNS / "pid_32hz.toml", seeds=[0, 1], lateral=False)
    assert res.start_candidate.stats["payload_rms_g_p95"] == pytest.approx(
        tolerance_limit(np.array([r.payload_rms_g for r in start])), rel=1e-12)
    # the tuned file loads back and flies to the numbers the search saw
    path = res.save(tmp_path / "t.toml")
    made, how = path.read_text().splitlines()[:2]
    assert made.startswith("# lvctrl ") and how.startswith("# tuned on the flight by lvctrl.tune")
    again = verify(load_design(path), seeds=list(res.finalist_seeds), lateral=False)
    assert tolerance_limit(np.array([r.payload_rms_g for r in again])) == pytest.approx(
        res.best.stats["payload_rms_g_p95"], rel=1e-9)


@pytest.mark.slow  # over 3 s: a tune on the flight
def test_a_users_own_controller_is_tuned_through_its_function():
    # the user's controller is pid_32hz's own, scaled by g (negative-feedback convention):
    # at g = 1 the candidate is pid_32hz itself, so the start equals verify of the design
    design = load_design(DESIGNS / "pid_32hz.toml")
    k = build_controller(design)

    def controller(g):
        return control.ss(k.A, k.B, -g * k.C, -g * k.D, inputs=k.input_labels, outputs=k.output_labels)

    res = tune(design, {"g": (0.5, 2.0, 1.0)}, controller=controller, n_seeds=2, held_out=0,
               search=SearchOptions(budget=5))
    ref = verify(design, seeds=[0, 1], lateral=False)
    assert res.start_candidate.stats["payload_rms_g_mean"] == pytest.approx(
        np.mean([r.payload_rms_g for r in ref]), rel=1e-9)
    assert res.parameters[0].name == "g" and res.feasible


def test_a_constraint_no_candidate_meets_is_reported_not_hidden(tmp_path, capsys):
    out = tmp_path / "t.toml"
    rc = main(["tune", str(DESIGNS / "pid_32hz.toml"), "--free", "kp", "--seeds", "2", "--held-out", "0",
               "--budget", "5", "--max-force-rms-n", "1", "--workers", "1", "--quiet", "--out", str(out)])
    assert rc == 3 and not out.exists()
    text = capsys.readouterr()
    assert "NO FEASIBLE CANDIDATE" in text.out and "actuator_rms_n P95/50" in text.out


# -- bad input ------------------------------------------------------------------------------
@pytest.mark.parametrize("kwargs,message", [
    ({"free": "kq"}, r"free 'kq': not a parameter of design 'pid_32hz'; allowed: .*kp"),
    ({"free": {"kp": (100.0, 200.0)}}, r"free 'kp': bounds 100:200 exclude the start 77.79"),
    ({"free": {"isolator_damping": (0.005, 1.5)}}, r"free 'isolator_damping': bounds"),
    ({"free": "kp", "objective": "thrust_p95"}, r"objective: 'thrust' is not a run metric; allowed: payload"),
    ({"free": "kp", "objective": "payload_max"}, r"objective: 'payload_max'; allowed: <metric>_mean or"),
    ({"free": "kp", "constraints": {"speed": 3.0}}, r"constraints: 'speed' is not a run metric"),
    ({"free": "kp", "budget": 0}, r"budget: got 0; allowed: an integer >= 5"),
    ({"free": "kp", "n_seeds": 1}, r"n_seeds: got 1; allowed: an integer >= 2"),
    ({"free": "kp", "held_out": 1}, r"held_out: got 1; allowed: 0 \(none\) or at least 2"),
    ({"free": {"g": None}, "controller": lambda g: g}, r"free 'g': a user controller's parameter needs bounds"),
    ({"free": "kp", "search": {"workers": 2}}, r"search: got \{'workers': 2\}; allowed: a SearchOptions or None"),
    ({"free": {"g": (0.5, 2.0)}, "controller": lambda g: g, "search": SearchOptions(execution=Execution(workers=2))},
     r"controller: .* cannot go to worker processes .*; allowed: a function defined at a module's top level"),
])
def test_bad_tune_input_is_one_clear_error(kwargs, message):
    with pytest.raises(ValueError, match=message):
        if "budget" in kwargs:  # the search's budget, checked where its options are made
            kwargs = {**kwargs, "search": SearchOptions(budget=kwargs.pop("budget"))}
        tune(DESIGNS / "pid_32hz.toml", **kwargs)


def test_the_command_refuses_bad_input_in_one_line(tmp_path, capsys):
    design = str(DESIGNS / "pid_32hz.toml")
    for argv, text in ((["--free", "kp", "--budget", "0"], "budget: got 0"),
                       (["--free", "kp=1:x"], "--free: got 'kp=1:x'; allowed: NAME or NAME=LO:HI"),
                       (["--free", "kp", "--max-stroke-mm", "-2"], "--max-stroke-mm"),
                       (["--free", "kp", "--out", str(tmp_path)], "--out: got")):
        assert main(["tune", design, *argv]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and text in err[0], err


def test_default_bounds_and_constraint_names():
    d = load_design(DESIGNS / "passive_30hz.toml")
    (f, z) = free_parameters(d, "isolator_hz,isolator_damping")
    assert (f.lo, f.hi, f.log) == (10.0, 90.0, False)      # a factor 3 either way: not a decade
    assert (z.lo, z.hi, z.log) == (0.005, 0.7, True)
    assert parse_constraints({"stroke": 0.01, "min_phase_margin_deg": 30}) == {
        "peak_stroke_m": 0.01, "min_phase_margin_deg": 30.0}
    assert parse_objective("0.5*payload_p95+sub_mean").of(
        {"payload_rms_g_p95": 2.0, "sub_rms_g_mean": 3.0}) == pytest.approx(4.0)


def test_a_flight_stopped_once_saturated_has_the_full_flights_verdict():
    # a PID at ten times pid_32hz's gains rides its 6 kN limit: flown to the end it is
    # SATURATED (more than MAX_SATURATED_FRACTION of the holds at the limit); stopped once that
    # share is certain, the verdict is the same, it stops before the end, and its first
    # saturated hold is the full flight's
    from lvctrl.sim._engine.options import EarlyStop
    from lvctrl.sim._verification.verdict import MAX_SATURATED_FRACTION
    from lvctrl.studies._compare import seed_verdict
    from lvctrl.studies._runs import Run, run, saturation_stop
    from lvctrl.studies._space import apply_values

    d = apply_values(load_design(DESIGNS / "pid_32hz.toml"), {"kp": 777.9, "ki": 374699.0})
    full = run(Run(d, (0, 1), (0.0, 90.0)))
    quick = run(Run(d, (0, 1), (0.0, 90.0), early=EarlyStop(saturation_stop((0.0, 90.0)))))
    assert [c for c, _ in full[0]["findings"]] == ["SATURATED"]
    assert full[0]["saturated_fraction"] > MAX_SATURATED_FRACTION
    assert seed_verdict(full)[0].split()[0] == seed_verdict(quick)[0].split()[0] == "SATURATED"
    # the first seed to settle stops every seed there: the design is not stable whatever the
    # others do (they are stopped, "abandoned", at the same instant, with no verdict of their own)
    first = min((q for q in quick if q["settled_at_s"] is not None), key=lambda q: q["settled_at_s"])
    assert first["settled_at_s"] < 90.0
    assert all(q["settled_at_s"] == first["settled_at_s"] or q["abandoned_at_s"] == first["settled_at_s"]
               for q in quick)
    i = quick.index(first)
    assert [t for _, t in full[i]["findings"]] == [t for _, t in first["findings"]]
    # a loop that never reaches its limit flies the whole span either way, to the same numbers
    ok = load_design(DESIGNS / "pid_32hz.toml")
    stop = EarlyStop(saturation_stop((0.0, 90.0)))
    a, b = run(Run(ok, (0,), (0.0, 90.0))), run(Run(ok, (0,), (0.0, 90.0), early=stop))
    assert a[0]["payload_rms_g"] == b[0]["payload_rms_g"] and not a[0]["findings"]
    assert b[0]["settled_at_s"] is None


def test_a_schedule_is_tuned_through_its_points_not_its_base_controller():
    # a scheduled design flies its points (lvctrl.design._schedule); its base [controller] does
    # not, so freeing it would search a parameter that changes nothing
    from lvctrl.design._controllers import shipped_design
    from lvctrl.studies._space import tunable_names

    d = shipped_design("lqg_32hz_scheduled")
    names = tunable_names(d)
    assert "w_force" not in names and "w_force@0" in names and "w_force@90" in names
    with pytest.raises(ValueError, match=r"free 'w_force': not a parameter of design 'lqg_32hz_scheduled'"):
        free_parameters(d, "w_force")
    (p,) = free_parameters(d, "w_force@60")
    assert p.start == d.schedule[[q.t_s for q in d.schedule].index(60.0)].controller.w_force


def test_a_start_infeasible_before_its_flight_is_reported_and_the_file_saved(tmp_path):
    # a robust tune's start may break the GN&C floor on a heavier payload: it is not flown, has
    # no statistics, and the report and the tuned file's provenance say so instead of a number
    from lvctrl.studies._tuned import TuneResult

    d = load_design(DESIGNS / "passive_30hz.toml")
    (p,) = free_parameters(d, "isolator_damping")
    why = ("GN&C floor: isolator mode 4.55 Hz < 6 Hz",)
    start = Candidate({"isolator_damping": 0.01}, {}, False, why, 2.4e6)
    stats = {"payload_rms_g_mean": 0.3, "payload_rms_g_p95": 0.32}
    best = Candidate({"isolator_damping": 0.2}, stats, True, (), 0.32)
    res = TuneResult(d, d, (p,), parse_objective("payload_p95"), {}, (0, 1), (100000, 100001), best,
                     (start, best), dict(stats, feasible=True, violations=[]),
                     {"feasible": False, "violations": list(why)}, start, 1.0)
    text = res.report()
    assert "start on the search seeds: INFEASIBLE: GN&C floor" in text
    assert "start on the 2 held-out seeds: INFEASIBLE: GN&C floor" in text
    assert "tuned on the 2 held-out seeds: feasible" in text
    saved = res.save(tmp_path / "t.toml").read_text()
    assert ("# objective on the search seeds 0.32 (start on the search seeds none (not flown to the end: "
            "infeasible))") in saved
    assert load_design(tmp_path / "t.toml").isolator.damping_ratio == d.isolator.damping_ratio


@pytest.mark.slow
def test_a_shock_band_objective_is_the_verified_flights_srs_peak():
    # objective payload_srs_p95: each flight's peak payload SRS in 10-100 Hz over the staging
    # window, P95/50 over the seeds; independently, VerificationResult.srs of verify's own
    # dense records over the same window (lvctrl.sim._verification.results), peak in the band
    from lvctrl.studies._space import ShockBand

    band = ShockBand((80.0, 83.0), (10.0, 100.0))
    res = tune(DESIGNS / "passive_30hz.toml", "isolator_damping", objective="payload_srs_p95", n_seeds=2,
               held_out=0, shock=band, search=SearchOptions(budget=5))
    peaks = []
    for r in verify(DESIGNS / "passive_30hz.toml", seeds=[0, 1], lateral=False, srs_window=band.window_s):
        shock = r.srs(band.window_s)
        peaks.append(band.peak_g(shock.freq_hz, shock.srs_g["payload"]))
    assert res.start_candidate.stats["payload_srs_g_p95"] == pytest.approx(tolerance_limit(np.array(peaks)),
                                                                          rel=1e-6)
    assert res.best.score <= res.start_candidate.score


@pytest.mark.parametrize("kwargs,message", [
    ({"band_hz": (0.0, 10.0)}, r"band_hz: got \(0.0, 10.0\); allowed: \(lo, hi\) Hz, 0 < lo < hi"),
    ({"window_s": "80:83"}, r"window_s: got '80:83'; allowed: two numbers"),
    ({"q": 0.1}, r"q: got 0.1; allowed: a quality factor > 0.5"),
])
def test_a_bad_shock_band_is_one_clear_error(kwargs, message):
    from lvctrl.studies._space import ShockBand

    with pytest.raises(ValueError, match=message):
        ShockBand(**kwargs)
    # a window outside the span is refused by the tune, which knows the span
    with pytest.raises(ValueError, match=r"shock.window_s: got 85:95 s; allowed: START < END inside the verified"):
        tune(DESIGNS / "passive_30hz.toml", "isolator_damping", objective="payload_srs_p95",
             shock=ShockBand(window_s=(85.0, 95.0)))


@pytest.mark.slow
def test_a_tune_on_a_dask_cluster_is_the_serial_tune():
    # the same seeded search asks for the same candidates wherever they are flown
    distributed = pytest.importorskip("dask.distributed")
    kw = {"n_seeds": 2, "held_out": 0, "span_s": (20.0, 30.0)}
    serial = tune(DESIGNS / "pid_32hz.toml", "kp", search=SearchOptions(budget=5), **kw)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        on_cluster = tune(DESIGNS / "pid_32hz.toml", "kp",
                          search=SearchOptions(budget=5, execution=Execution(scheduler=client)), **kw)
    assert [c.summary() for c in on_cluster.history] == [c.summary() for c in serial.history]
    with pytest.raises(ValueError, match=r"scheduler: got 'tcp://127.0.0.1:9', which does not answer"):
        tune(DESIGNS / "pid_32hz.toml", "kp",
             search=SearchOptions(budget=5, execution=Execution(scheduler="tcp://127.0.0.1:9")), **kw)


def test_the_polish_finds_a_bowls_bottom_and_the_finalists_keep_the_start():
    # Nelder-Mead in the unit cube of two log-searched parameters, on a bowl whose bottom is at
    # kp = 100, ki = 1000 (closed form): within 0.5 % of it in 80 points
    from lvctrl.studies._refine import finalists, polish
    from lvctrl.studies._space import FreeParameter
    from lvctrl.studies._tuned import Candidate

    params = (FreeParameter("kp", 10.0, 1000.0, 30.0, True), FreeParameter("ki", 100.0, 10000.0, 300.0, True))

    def grade(values):
        s = math.log(values["kp"] / 100.0) ** 2 + 2 * math.log(values["ki"] / 1000.0) ** 2
        return Candidate(dict(values), {"s": s}, True, (), s)

    start = grade({"kp": 30.0, "ki": 300.0})
    seen = polish(params, grade, start, budget=80)
    best = min(seen, key=lambda c: c.score)
    assert len(seen) <= 80
    assert best.values["kp"] == pytest.approx(100.0, rel=5e-3) and best.values["ki"] == pytest.approx(1000.0, rel=5e-3)
    # the finalists: the k best distinct feasible ones, the start added when it is not among them
    hist = [start] + [grade({"kp": 100.0 * (1 + i / 10), "ki": 1000.0}) for i in range(6)] + [seen[0]]
    picked = finalists(hist, grade, k=3)
    assert len(picked) == 4 and [s.values for s, _ in picked][-1] == start.values
    assert [f.score for _, f in picked] == sorted(f.score for _, f in picked)


def test_the_searchs_latin_hypercube_is_scipys_and_moves_the_generator_as_it_does():
    # lvctrl.studies._search.latin_hypercube (written here, so a tune need not import
    # scipy.stats: 0.74 s) must give scipy.stats.qmc.LatinHypercube's points with its defaults,
    # every bit, and leave the seeded generator where scipy leaves it (the search's evolution
    # draws from it next): so a seeded tune asks for the same candidates as before
    from scipy.stats import qmc

    from lvctrl.studies._search import latin_hypercube

    for n, d in ((29, 3), (49, 5), (1, 1), (7, 12)):
        ours, theirs = np.random.default_rng(20261225), np.random.default_rng(20261225)
        got = latin_hypercube(n, d, ours)
        want = qmc.LatinHypercube(d=d, rng=theirs).random(n)
        assert got.shape == (n, d) and np.array_equal(got, want), (n, d)
        assert np.array_equal(ours.random(4), theirs.random(4)) and \
            np.array_equal(ours.spawn(1)[0].random(3), theirs.spawn(1)[0].random(3))
        # one point in each of the n strata of every dimension
        assert all(sorted(np.floor(got[:, j] * n).astype(int).tolist()) == list(range(n)) for j in range(d))
