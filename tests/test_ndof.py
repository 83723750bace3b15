"""N-DoF vehicles and payloads (``[chain]``, :mod:`lvctrl.model._structure`): the thesis's chain
rewritten as an N-DoF file, frozen modes against the unreduced system and closed forms, a
payload from its own matrices, the verifier against solve_ivp, and the file's errors."""

import copy
import tomllib
from importlib import resources
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

import lvctrl
from lvctrl.design._controllers import load_design
from lvctrl.errors import FileFormatError
from lvctrl.flight._integrate import fly
from lvctrl.model._axial import AxialChain
from lvctrl.model._modes import chain_modes
from lvctrl.model._payload import payload_from_matrices
from lvctrl.model._structure import chain_from_dict, layout_from_spec
from lvctrl.model._variants import split_inert
from lvctrl.model._vehicle import load_vehicle, vehicle_from_dict
from lvctrl.sim._engine.samples import noise_draws
from lvctrl.sim._metrics.metrics import rmsg
from lvctrl.sim._verification.flying import simulate_design
from lvctrl.sim._verification.reference import reference_simulation

DESIGNS = Path(__file__).resolve().parents[1] / "designs"  # the tests run from any folder

THESIS = tomllib.loads((resources.files("lvctrl") / "data" / "thesis.toml").read_text())

#: the thesis's five components written as a [chain] (Table 1 springs, the 1779 + 1 kg payload)
CHAIN5 = {
    "masses": [{"name": "lower", "component": "lower"}, {"name": "upper", "component": "upper"},
               {"name": "inert", "component": "inert"}, {"name": "payload", "mass_kg": 1779.0},
               {"name": "sub", "mass_kg": 1.0}],
    "springs": [{"between": ["lower", "upper"], "name": "lower_upper", "stiffness_n_m": 4e8,
                 "damping_n_s_m": 9e4},
                {"between": ["upper", "inert"], "name": "upper_inert", "stiffness_n_m": 1e8,
                 "damping_n_s_m": 4.5e4},
                {"between": ["inert", "payload"], "isolator": True},
                {"between": ["payload", "sub"], "freq_hz": 50.0, "damping_ratio": 0.01}],
    "drag_at": "inert",
}


def with_chain(chain: dict, source: str = "test.toml"):
    data = copy.deepcopy(THESIS)
    data["chain"] = copy.deepcopy(chain)
    return vehicle_from_dict(data, source)


@pytest.fixture(scope="module")
def five():
    return with_chain(CHAIN5)


def _rel(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(a))


def test_thesis_as_five_dof_file_gives_the_five_dof_numbers(five):
    # acceptance: the thesis vehicle written as an N-DoF file with N = 5 gives the 5-DoF
    # numbers to 1e-12 (plants after staging and jettison too, modes, a verification)
    for t in (0.0, 27.0, 81.5, 170.0, 640.0):
        a = lvctrl.plant_at(t, isolator_hz=29.0)
        b = lvctrl.plant_at(t, isolator_hz=29.0, vehicle=five)
        assert a.output_labels == b.output_labels and a.state_labels == b.state_labels
        for x, y in ((a.A, b.A), (a.B, b.B), (a.C, b.C), (a.D, b.D)):
            assert _rel(x, y) <= 1e-12
    t = np.arange(0.0, 200.0, 2.0)
    m0 = lvctrl.modes(t, isolator_hz=29.0)
    m5 = lvctrl.modes(t, isolator_hz=29.0, vehicle=five)
    assert m5.labels == m0.labels == ("lv1", "lv2", "isolator", "sub")
    assert _rel(m0.freq_hz, m5.freq_hz) <= 1e-12
    d = load_design(str(DESIGNS / "pid_32hz.toml"))
    r0 = lvctrl.verify(d, span_s=(20.0, 30.0), seed=2, lateral=False)
    r5 = lvctrl.verify(d, span_s=(20.0, 30.0), seed=2, vehicle=five)
    for key in ("payload_rms_g", "sub_rms_g", "baseline_payload_rms_g", "peak_stroke_m", "actuator_rms_n"):
        assert getattr(r5, key) == pytest.approx(getattr(r0, key), rel=1e-12)
    # the lateral axis flies on the chain too (tests/test_lateral_ndof.py has the 1e-12 checks)
    assert r5.lateral is not None and "fairing envelope" in r5.report()


def _unreduced(chain):
    """Eigenvalues of the unreduced 2N-state system [[0, I], [-M^-1 K, -M^-1 C]] (scipy)."""
    m, k, c = chain.mass_matrix(), chain.stiffness_matrix(), chain.damping_matrix()
    n = m.shape[0]
    a = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-np.linalg.solve(m, k), -np.linalg.solve(m, c)]])
    lam = scipy.linalg.eigvals(a)
    osc = lam[lam.imag > 1e-6 * np.abs(lam).max()]  # the two rigid-body eigenvalues are 0
    return np.sort(np.abs(osc)) / (2 * np.pi), lam


def test_twenty_dof_modes_equal_the_unreduced_eigenvalues():
    # acceptance: frozen modes of a 20-DoF chain equal scipy.linalg.eig of the unreduced
    # system (no CM reduction; its rigid-body pair dropped) to 1e-8
    veh = split_inert(n=16)
    assert veh.axial_layout.n_nodes == 20
    for t in (0.0, 60.0, 100.0):
        chain = lvctrl.model.axial_chain(t, isolator_hz=29.0, vehicle=veh)
        f_ref, lam = _unreduced(chain)
        assert np.sum(np.abs(lam) < 1e-6 * np.abs(lam).max()) == 2  # the rigid translation (a Jordan pair)
        f, _, _ = chain_modes(chain)
        assert f.size == 19
        np.testing.assert_allclose(f, f_ref, rtol=1e-8)
        hist = lvctrl.modes([t], isolator_hz=29.0, vehicle=veh)
        np.testing.assert_allclose(hist.sorted_freq_hz[0], f_ref, rtol=1e-8)


@pytest.mark.parametrize("n", [3, 8, 20])
def test_uniform_chains_match_the_closed_forms(n):
    # free-free chain of n equal masses m and springs k (rigid body removed by the CM
    # frame): omega_j = 2 sqrt(k/m) sin(j pi / 2n), j = 1 .. n-1 (e.g. Meirovitch,
    # Fundamentals of Vibrations, the lumped string); fixed-free (the fixed-interface modes
    # of a payload chain of n interior masses on its interface):
    # omega_j = 2 sqrt(k/m) sin((2j - 1) pi / (2 (2n + 1)))
    m, k = 10.0, 4.0e6
    spec = {"masses": [{"name": "lower", "component": "lower"}, {"name": "upper", "component": "upper"}]
            + [{"name": f"i{j}", "component": "inert", "share": 1.0 / (n - 2)} for j in range(n - 2)],
            "springs": [{"between": [a, b], "stiffness_n_m": k}
                        for a, b in zip(["lower", "upper"] + [f"i{j}" for j in range(n - 3)],
                                        ["upper"] + [f"i{j}" for j in range(n - 2)])]}
    # a payload hangs on the top through the isolator: give the chain a last mass "payload"
    spec["masses"][-1]["name"] = "top"
    spec["springs"][-1]["between"][1] = "top"
    spec["masses"].append({"name": "payload", "mass_kg": 1780.0})
    spec["springs"].append({"between": ["top", "payload"], "isolator": True})
    lay = layout_from_spec(chain_from_dict(spec, source="uniform", n_stages=4, payload_kg=1780.0), n_stages=4)
    # every mass m and every spring k: the isolator too, at sqrt(k / 1780) / 2 pi on 1780 kg;
    # equal masses by replacing the payload's with m
    chain = AxialChain(masses_kg=np.full(n + 1, m), stiffness_n_m=np.full(n, k),
                       damping_n_s_m=np.zeros(n), layout=lay)
    f, zeta, _ = chain_modes(chain)
    j = np.arange(1, n + 1)
    closed = 2 * np.sqrt(k / m) * np.sin(j * np.pi / (2 * (n + 1))) / (2 * np.pi)
    np.testing.assert_allclose(f, closed, rtol=1e-10)
    assert np.all(zeta == pytest.approx(0.0, abs=1e-12))
    # fixed-free: the payload's fixed-interface modes of a chain of n interior masses
    mm = np.eye(n + 1) * m
    kk = np.zeros((n + 1, n + 1))
    for a in range(n):
        kk[a:a + 2, a:a + 2] += k * np.array([[1.0, -1.0], [-1.0, 1.0]])
    pay = payload_from_matrices(mm, kk, form="physical")
    # the fixed-interface split of K is exact: sum_j omega_j^2 g_j g_j^T = K
    np.testing.assert_allclose((pay.rows.T * pay.stiffness) @ pay.rows, kk, atol=1e-9 * k)
    closed_ff = 2 * np.sqrt(k / m) * np.sin((2 * j - 1) * np.pi / (2 * (2 * n + 1))) / (2 * np.pi)
    np.testing.assert_allclose(pay.mode_hz, closed_ff, rtol=1e-10)


def _example_payload():
    """The example payload's physical matrices (tools/make_example_payload.py's numbers)."""
    m = np.diag([1500.0, 279.0, 1.0])
    kd, ks = (2 * np.pi * 38.0) ** 2 * 279.0, (2 * np.pi * 50.0) ** 2 * 1.0
    k = np.array([[kd, -kd, 0.0], [-kd, kd + ks, -ks], [0.0, -ks, ks]])
    return m, k


def test_shipped_example_payload_is_its_physical_model():
    # the Craig-Bampton npz shipped beside ndof_vehicle.toml: its fixed-interface modes are
    # those of the physical 3-DoF payload (scipy.linalg.eigh of K_ii, M_ii), and the vehicle's
    # frozen modes with it equal those with the physical payload (the same structure in two
    # coordinate systems) and scipy.linalg.eig of the unreduced system
    veh = load_vehicle("ndof")
    m, k = _example_payload()
    w2 = scipy.linalg.eigh(k[1:, 1:], m[1:, 1:], eigvals_only=True)
    np.testing.assert_allclose(veh.chain.payload.mode_hz, np.sqrt(w2) / (2 * np.pi), rtol=1e-9)
    data = tomllib.loads((resources.files("lvctrl") / "data" / "ndof_vehicle.toml").read_text())
    chain = data["chain"]
    chain.pop("payload_matrices")
    chain.pop("payload_lateral")  # the axial structure only
    # the same payload as lumped masses and springs: primary, deck, sub-component
    chain["masses"] += [{"name": "payload", "mass_kg": 1500.0}, {"name": "deck", "mass_kg": 279.0},
                        {"name": "sub", "mass_kg": 1.0}]
    chain["springs"] += [{"between": ["payload", "deck"], "stiffness_n_m": k[0, 0], "name": "deck"},
                         {"between": ["deck", "sub"], "stiffness_n_m": -k[1, 2], "name": "sub"}]
    chain["isolator_mass_kg"] = 1780.0
    lumped = with_chain(chain)
    for t in (10.0, 90.0):
        a = lvctrl.model.axial_chain(t, isolator_hz=25.0, damping_ratio=0.0, vehicle=veh)
        b = lvctrl.model.axial_chain(t, isolator_hz=25.0, damping_ratio=0.0, vehicle=lumped)
        # undamped (the CB payload's modal damping is not the lumped one's)
        a = AxialChain(a.masses_kg, a.stiffness_n_m, np.zeros_like(a.damping_n_s_m), a.layout)
        b = AxialChain(b.masses_kg, b.stiffness_n_m, np.zeros_like(b.damping_n_s_m), b.layout)
        fa, fb = chain_modes(a)[0], chain_modes(b)[0]
        np.testing.assert_allclose(fa, fb, rtol=1e-9)
        np.testing.assert_allclose(fa, _unreduced(b)[0], rtol=1e-8)


def test_frequency_response_equals_the_unreduced_second_order_system():
    # the frozen plant's actuator -> payload, deck and sub-component relative accelerations
    # equal (-w^2 M + j w C + K) x = F u solved without any reduction, minus the CM's
    # acceleration (1^T F u) / m_G, at 5 - 150 Hz (an independent path to plant_at's outputs)
    veh = load_vehicle("ndof")
    t = 30.0
    sys = lvctrl.plant_at(t, isolator_hz=30.0, vehicle=veh)
    chain = lvctrl.model.axial_chain(t, isolator_hz=30.0, vehicle=veh)
    lay = chain.layout
    m, k, c, f = chain.mass_matrix(), chain.stiffness_matrix(), chain.damping_matrix(), chain.placement_matrix()
    m_g = float(lay.rigid @ m @ lay.rigid)
    col = sys.input_labels.index("actuator_n")
    for hz in (5.0, 27.0, 38.0, 50.0, 150.0):
        w = 2 * np.pi * hz
        x = np.linalg.solve(-w**2 * m + 1j * w * c + k, f[:, col])
        a_cm = (lay.rigid @ f[:, col]) / m_g  # the net external force of the actuator: 0
        rel = lay.recovery @ (-w**2 * x - lay.rigid * a_cm)
        g = sys.frequency_response([w]).complex[:, col, 0]
        for p in ("payload", "deck", "sub", "fairing"):
            got = g[sys.output_labels.index(f"a_{p}_m_s2")]
            want = rel[lay.points.index(p)]
            assert abs(got - want) <= 1e-9 * abs(want), (p, hz)


@pytest.fixture(scope="module")
def transonic():
    return (25.0, 25.5)


@pytest.mark.slow
@pytest.mark.parametrize("n_dof", [10, 20, 50])
def test_verify_on_n_dof_vehicles_agrees_with_solve_ivp(n_dof, transonic):
    # acceptance: the exact-ZOH engine on 10-, 20- and 50-DoF vehicles against a DOP853
    # (rtol 1e-10) integration of the same equations with continuously varying coefficients,
    # on the same held noise: RMS within 0.1 % on a transonic window (measured ~1e-5)
    veh = split_inert(n=n_dof - 4)
    flight = fly(veh, t_end=transonic[1] + 0.01)
    k0, k1 = int(round(transonic[0] * 400)), int(round(transonic[1] * 400))
    draws = noise_draws(k0, k1, 0, None)
    design = load_design(str(DESIGNS / "pid_32hz.toml"))
    fast = simulate_design(design, flight, draws, transonic[0])
    ref = reference_simulation(design, flight, draws, transonic[0], rtol=1e-10, atol=1e-12)
    for name in ("a_payload_m_s2", "a_sub_m_s2", "a_inert1_m_s2", "stroke_m", "actuator_n"):
        assert rmsg(fast[name]) == pytest.approx(rmsg(ref[name]), rel=1e-3), name


@pytest.mark.slow
def test_craig_bampton_example_agrees_with_solve_ivp():
    # the shipped example (a Craig-Bampton payload, modal coordinates in the state, a branch)
    # across the first staging at 81.5 s, passive and PID, within 0.1 % of DOP853
    veh = load_vehicle("ndof")
    window = (81.0, 82.0)
    flight = fly(veh, t_end=window[1] + 0.01)
    draws = noise_draws(int(window[0] * 400), int(window[1] * 400), 1, None)
    for name in ("passive_30hz", "pid_32hz"):
        design = load_design(str(DESIGNS / f"{name}.toml"))
        fast = simulate_design(design, flight, draws, window[0])
        ref = reference_simulation(design, flight, draws, window[0], rtol=1e-10, atol=1e-12)
        for rec in ("a_payload_m_s2", "a_deck_m_s2", "a_sub_m_s2", "a_fairing_m_s2", "stroke_m"):
            assert rmsg(fast[rec]) == pytest.approx(rmsg(ref[rec]), rel=1e-3), (name, rec)


def test_a_sensor_on_any_output():
    # a design may read any of the N-DoF plant's outputs: a PID on the deck's acceleration
    import dataclasses

    veh = load_vehicle("ndof")
    d = load_design(str(DESIGNS / "pid_32hz.toml"))
    deck = dataclasses.replace(d, sensor=dataclasses.replace(d.sensor, kind="output", output_name="a_deck_m_s2"))
    r = lvctrl.verify(deck, span_s=(20.0, 22.0), seed=1, vehicle=veh)
    own = lvctrl.verify(d, span_s=(20.0, 22.0), seed=1, vehicle=veh)
    assert np.isfinite(r.payload_rms_g) and r.actuator_rms_n != own.actuator_rms_n
    with pytest.raises(ValueError, match="a_deck_m_s2"):
        lvctrl.verify(deck, span_s=(20.0, 22.0), seed=1)  # the thesis vehicle has no deck


def _bad(mutate, match):
    chain = copy.deepcopy(CHAIN5)
    mutate(chain)
    with pytest.raises(FileFormatError, match=match):
        with_chain(chain, "bad.toml")


def test_chain_file_errors_name_the_entry():
    _bad(lambda c: c["masses"][2].update(share=[0.5, 1.0, 1.0, 1.0]), r"shares of 'inert' sum to 0\.5")
    _bad(lambda c: c["masses"][2].update(share=[1.0, 1.0]), r"\[chain.masses\]\[2\] share.*one per stage \(4\)")
    _bad(lambda c: c["springs"][0].update(between=["lower", "nowhere"]), r"\[chain.springs\]\[0\] between")
    _bad(lambda c: c["springs"].pop(2), "0 isolator springs")
    _bad(lambda c: c["springs"].pop(0), "3 springs and modes for 5 coordinates")
    _bad(lambda c: c["masses"][3].update(mass_kg=1700.0), r"total 1701 kg; allowed: \[payload\] mass_kg = 1780")
    _bad(lambda c: c["masses"][0].update(component="nozzle"), r"component: got 'nozzle'")
    _bad(lambda c: c.update(drag_at="sub"), r"drag_at: got 'sub'")
    _bad(lambda c: c["springs"][0].update(freq_hz=10.0), "exactly one of")


def test_payload_matrix_errors():
    m, k = _example_payload()
    with pytest.raises(ValueError, match="mass: not symmetric"):
        payload_from_matrices(m + np.triu(np.ones((3, 3)), 1), k)
    with pytest.raises(ValueError, match="K r"):
        payload_from_matrices(m, k + np.eye(3))
    with pytest.raises(ValueError, match="positive definite"):
        payload_from_matrices(-m, k)
    with pytest.raises(ValueError, match="shape"):
        payload_from_matrices(m[:2], k)
    with pytest.raises(ValueError, match="damping_ratio"):
        payload_from_matrices(m, k, damping_ratio=[0.1, 1.5])
    with pytest.raises(ValueError, match="boundary row"):
        payload_from_matrices(m, k, form="craig-bampton")  # physical K read as CB: K e_b != 0


CHAIN_TEXT = """
[chain]
drag_at = "inert"
[[chain.masses]]
name = "lower"
component = "lower"
[[chain.masses]]
name = "upper"
component = "upper"
[[chain.masses]]
name = "inert"
component = "inert"
[[chain.springs]]
between = ["lower", "upper"]
stiffness_n_m = 4e8
[[chain.springs]]
between = ["upper", "inert"]
stiffness_n_m = 1e8
[[chain.springs]]
between = ["inert", "payload"]
isolator = true
[chain.payload_matrices]
"""


def test_payload_files(tmp_path):
    # a payload from an .npz or two CSV files next to the vehicle file; errors name the file
    m, k = _example_payload()
    base = (resources.files("lvctrl") / "data" / "thesis.toml").read_text() + CHAIN_TEXT
    np.savez(tmp_path / "p.npz", mass=m, stiffness=k)
    (tmp_path / "v.toml").write_text(base + 'file = "p.npz"\nform = "physical"\ndamping_ratio = 0.02\n')
    v = load_vehicle(tmp_path / "v.toml")
    assert v.axial_layout.points == ("lower", "upper", "inert", "payload", "p1", "p2", "sub")
    np.savetxt(tmp_path / "m.csv", m, delimiter=",")
    np.savetxt(tmp_path / "k.csv", k, delimiter=",")
    (tmp_path / "w.toml").write_text(base + 'mass_file = "m.csv"\nstiffness_file = "k.csv"\n'
                                     'names = ["payload", "deck", "sub"]\n')
    w = load_vehicle(tmp_path / "w.toml")
    assert w.axial_layout.points == ("lower", "upper", "inert", "payload", "deck", "sub")
    np.testing.assert_allclose(w.chain.payload.mode_hz, v.chain.payload.mode_hz, rtol=1e-12)
    (tmp_path / "x.toml").write_text(base + 'file = "missing.npz"\n')
    with pytest.raises(FileFormatError, match=r"x.toml: \[chain.payload_matrices\] file: .*missing.npz.* not exist"):
        load_vehicle(tmp_path / "x.toml")
    np.savez(tmp_path / "bad.npz", mass=m, stiffness=k + np.eye(3))
    (tmp_path / "y.toml").write_text(base + 'file = "bad.npz"\n')
    with pytest.raises(FileFormatError, match=r"y.toml: \[chain.payload_matrices\]: stiffness: K r"):
        load_vehicle(tmp_path / "y.toml")


def test_frozen_analysis_on_an_n_dof_vehicle():
    # lvctrl design on the example: the pole table names the example's modes, the lateral
    # loop is reported (its rocking bodies), the robustness table has a column per mode label
    from lvctrl.design import _analysis as analysis

    veh = load_vehicle("ndof")
    d = load_design(str(DESIGNS / "pid_32hz.toml"))
    rows = analysis.pole_table(d, vehicle=veh)
    labels = {r.label for r in rows} - {"ctrl"}
    assert labels == set(veh.axial_layout.mode_labels)  # every plant mode found, by its label
    text = analysis.design_report(d, vehicle=veh)
    assert "lateral (passive): rocking mode" in text and "closed loop at the design instant: stable" in text
    rob = analysis.robustness(d, [10.0, 60.0], vehicle=veh)
    assert all(r.stable and r.lateral is not None and r.lateral["stable"] for r in rob)
    table = analysis.robustness_report(d, rob, vehicle=veh)
    assert "z_deck" in table and "rock_hz" in table
