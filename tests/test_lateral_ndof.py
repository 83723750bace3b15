"""The lateral (rocking) model on N-DoF ``[chain]`` vehicles (:mod:`lvctrl.model._rocking`):
the thesis written as a five-mass chain against the five-component model, the rocking
modes against an independent constrained eigen-solution, the shipped example's lateral
verification, and the lateral keys' errors."""

import copy
import tomllib
from importlib import resources
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

import lvctrl
from lvctrl._cli import main
from lvctrl.design._controllers import load_design
from lvctrl.errors import FileFormatError
from lvctrl.model._bodies import body_arrays
from lvctrl.model._inertia import lateral_properties_many
from lvctrl.model._lateral import LateralChain, lateral_chain
from lvctrl.model._modes import chain_modes
from lvctrl.model._variants import split_inert
from lvctrl.model._vehicle import load_vehicle, vehicle_from_dict
from lvctrl.studies._runs import Execution

DESIGNS = Path(__file__).resolve().parents[1] / "designs"
THESIS = tomllib.loads((resources.files("lvctrl") / "data" / "thesis.toml").read_text())
NDOF = tomllib.loads((resources.files("lvctrl") / "data" / "ndof_vehicle.toml").read_text())


def _rel(a, b):
    return np.max(np.abs(np.asarray(a) - np.asarray(b))) / max(np.max(np.abs(a)), 1e-300)


@pytest.fixture(scope="module")
def five():
    # the thesis's five components as a [chain] (lvctrl.model._variants.split_inert with n = 1):
    # no lateral keys, so every body takes its component's geometry
    return split_inert(n=1)


@pytest.mark.parametrize("reading", ["ring", "thesis"])
def test_thesis_as_a_five_mass_chain_gives_the_five_component_lateral_plants(five, reading):
    # acceptance: the lateral plants of the chain equal the five-component model's to 1e-12,
    # before and after each separation and the fairing's jettison, hard mount and 29 Hz
    for t in (0.0, 27.0, 81.4, 81.5, 100.0, 169.8, 170.0, 640.0):
        for iso in (None, 29.0):
            a = lvctrl.plant_at(t, isolator_hz=iso, axis="lateral", reading=reading)
            b = lvctrl.plant_at(t, isolator_hz=iso, axis="lateral", reading=reading, vehicle=five)
            assert a.output_labels == b.output_labels and a.state_labels == b.state_labels
            for x, y in ((a.A, b.A), (a.B, b.B), (a.C, b.C), (a.D, b.D)):
                assert _rel(x, y) <= 1e-12


def test_thesis_as_a_five_mass_chain_gives_the_five_component_lateral_modes_and_verification(five):
    t = np.arange(0.0, 200.0, 2.0)
    m0 = lvctrl.modes(t, isolator_hz=29.0, axis="lateral")
    m5 = lvctrl.modes(t, isolator_hz=29.0, axis="lateral", vehicle=five)
    assert m5.labels == m0.labels == ("lv1", "lv2", "isolator", "sub")
    assert _rel(m0.freq_hz, m5.freq_hz) <= 1e-12
    d = load_design(str(DESIGNS / "pid_32hz_rocking.toml"))  # a lateral PID on the ring actuators
    r0 = lvctrl.verify(d, span_s=(45.0, 60.0), seed=3)
    r5 = lvctrl.verify(d, span_s=(45.0, 60.0), seed=3, vehicle=five)
    s0, s5 = r0.lateral.summary(), r5.lateral.summary()
    for key in ("peak_payload_top_m", "payload_top_rms_m", "peak_rocking_deg", "payload_lateral_rms_g",
                "lateral_actuator_rms_n", "lateral_isolator_min_hz"):
        assert s5[key] == pytest.approx(s0[key], rel=1e-12), key


def _constrained_modes(veh, t, isolator_hz):
    """Rocking frequencies from an independent formulation: every body free in the plane
    (lateral translation y_b and pitch theta_b of its centre, mass m_b and inertia J_b), the
    hinges as constraints y_a + theta_a (h - c_a) = y_b + theta_b (h - c_b) solved by
    scipy.linalg.null_space, the rotational springs on theta_b - theta_a; the three zero
    eigenvalue pairs (translation and pitch of the whole vehicle) dropped."""
    rock = veh.rocking
    chain = lateral_chain(t, isolator_hz=isolator_hz, vehicle=veh, reading="ring")
    bodies = body_arrays(lateral_properties_many([t], veh), veh)
    m, c, j, h = (bodies[k][0] for k in ("mass_kg", "centre_m", "own_kg_m2", "reference_m"))
    n = m.size
    rows = []
    for b in range(1, n):
        a = rock.parent[b]
        row = np.zeros(2 * n)
        row[2 * a], row[2 * a + 1] = 1.0, h[b] - c[a]
        row[2 * b], row[2 * b + 1] = -1.0, -(h[b] - c[b])
        rows.append(row)
    null = scipy.linalg.null_space(np.array(rows))
    mass = np.diag(np.ravel(np.column_stack([m, j])))
    g = np.zeros((n - 1, 2 * n))
    g[:, 1::2] = rock.layout.incidence
    k = g.T @ np.diag(chain.stiffness_n_m) @ g
    cd = g.T @ np.diag(chain.damping_n_s_m) @ g
    mr, kr, cr = (null.T @ x @ null for x in (mass, k, cd))
    q = null.shape[1]
    a = np.block([[np.zeros((q, q)), np.eye(q)], [-np.linalg.solve(mr, kr), -np.linalg.solve(mr, cr)]])
    lam = scipy.linalg.eigvals(a)
    osc = lam[np.abs(lam) > 1e-6 * np.abs(lam).max()]
    osc = osc[osc.imag > 0]
    return np.sort(np.abs(osc)) / (2 * np.pi)


@pytest.mark.parametrize("name", ["ndof", "split16"])
def test_rocking_modes_equal_an_independent_constrained_eigensolution(name):
    # acceptance: the chain's rocking modes (momentum-reduced, path kinematics) against
    # scipy.linalg.eig of the planar bodies with the hinges as constraints, to 1e-8: the
    # shipped example's launch vehicle (a tree: the fairing on the interstage beside the upper
    # stages, its own stations and cylinders; its payload the rigid [payload] cylinder here)
    # and a 20-body chain (Inert in 16)
    veh = _with(lambda c: c.pop("payload_lateral")) if name == "ndof" else split_inert(n=16)
    for t in (0.0, 60.0, 100.0, 170.0):
        ref = _constrained_modes(veh, t, 32.0)
        got = lvctrl.modes([t], isolator_hz=32.0, axis="lateral", vehicle=veh).sorted_freq_hz[0]
        assert got.size == ref.size == veh.rocking.n_bodies - 1
        assert _rel(ref, got) <= 1e-8


def test_the_shipped_example_is_verified_laterally_from_the_command_line(capsys):
    # acceptance: `lvctrl verify designs/pid_32hz.toml --vehicle ndof` prints the lateral section
    assert main(["verify", str(DESIGNS / "pid_32hz.toml"), "--vehicle", "ndof", "--span", "40:60"]) == 0
    out = capsys.readouterr().out
    assert "fairing envelope: HOLDS" in out and "GN&C floor: HOLDS" in out
    assert "lateral rocking min" in out


def test_the_example_names_its_lateral_defaults_and_modes():
    veh = load_vehicle("ndof")
    assert veh.rocking.bodies == ("lower", "upper", "inert_low", "inert_high", "fairing", "payload")
    assert veh.rocking.parent == (-1, 0, 1, 2, 2, 3)  # the fairing on inert_low, beside inert_high
    assert veh.rocking.fairing == 4
    # what the file gives is not a default; what it leaves out is
    assert not any(line.startswith(("inert_low", "inert_high", "fairing:")) for line in veh.rocking.defaults)
    assert "spring isolator: joint at the interface ring" in veh.rocking.defaults
    hist = lvctrl.modes([30.0], isolator_hz=32.0, axis="lateral", vehicle=veh)
    assert hist.labels[:5] == ("lv1", "lv2", "lv3", "lv4", "isolator")


def _with(chain_edit, source="bad.toml"):
    data = copy.deepcopy(NDOF)
    data.pop("extends")
    data = {**copy.deepcopy(THESIS), **data}
    data["chain"]["payload_matrices"]["file"] = str(resources.files("lvctrl") / "data" / "ndof_payload.npz")
    data["chain"]["payload_lateral"]["file"] = str(resources.files("lvctrl") / "data" / "ndof_payload_lateral.npz")
    chain_edit(data["chain"])
    return vehicle_from_dict(data, source)


@pytest.mark.parametrize("edit, match", [
    (lambda c: c["masses"][2].update(station_m=[1.0, 2.0]),
     r"bad\.toml: \[chain\.masses\]\[2\] station_m: got 2 values; allowed: one number, or one per stage \(4\)"),
    (lambda c: c["masses"][3].update(station_m="high"), r"\[chain\.masses\]\[3\] station_m: got 'high'"),
    (lambda c: c["masses"][4].pop("diameter_m"), r"\[chain\.masses\]\[4\]: length_m and diameter_m go together"),
    (lambda c: c["masses"][4].update(pitch_inertia_kg_m2=-5.0), r"pitch_inertia_kg_m2: got -5.0; allowed: .*> 0"),
    (lambda c: c["springs"][2].update(rotational_damping_n_m_s_rad=1.0),
     r"\[chain\.springs\]\[2\]: rotational_damping_n_m_s_rad needs rotational_stiffness_n_m_rad"),
    (lambda c: c.update(fairing_at="payload"), r"\[chain\] fairing_at: got 'payload'; allowed: a launch-vehicle"),
])
def test_bad_lateral_keys_name_the_file_and_entry(edit, match):
    with pytest.raises(FileFormatError, match=match):
        _with(edit)


def test_a_rotation_without_inertia_is_refused_naming_the_mass():
    # a lumped payload point mass hinged at its own centre has no rotational inertia
    data = copy.deepcopy(THESIS)
    data["chain"] = {
        "masses": [{"name": "lower", "component": "lower"}, {"name": "upper", "component": "upper"},
                   {"name": "inert", "component": "inert"}, {"name": "payload", "mass_kg": 1779.0},
                   {"name": "box", "mass_kg": 1.0, "station_m": 22.9}],
        "springs": [{"between": ["lower", "upper"], "stiffness_n_m": 4e8},
                    {"between": ["upper", "inert"], "stiffness_n_m": 1e8},
                    {"between": ["inert", "payload"], "isolator": True},
                    {"between": ["payload", "box"], "freq_hz": 50.0, "station_m": 22.9}]}
    with pytest.raises(FileFormatError, match=r"pointmass\.toml: \[chain\.masses\]\[4\]: 'box' is a point "
                                              r"mass hinged at its own centre: its rotation has no inertia"):
        vehicle_from_dict(data, "pointmass.toml")  # refused when the file is read
    # the same mass with an inertia of its own is a body like any other
    data["chain"]["masses"][4]["pitch_inertia_kg_m2"] = 0.01
    veh = vehicle_from_dict(data, "pointmass.toml")
    assert lvctrl.plant_at(10.0, vehicle=veh, axis="lateral").nstates == 8


# -- a payload's own planar matrices (lvctrl.model._planar) ---------------------------------
HEIGHTS = np.array([0.0, 1.0, 2.0])


def _planar_physical():
    """A planar beam payload: nodes at 0, 1, 2 m with (y, theta), two Euler-Bernoulli
    elements (EI 1.5e7 N m^2), 700 / 879 / 201 kg and slice pitch inertias (1780 kg in all)."""
    kg = np.array([700.0, 879.0, 201.0])
    seg = np.array([0.5, 1.0, 0.5])
    m = np.diag(np.ravel(np.column_stack([kg, kg * (3 * 0.65**2 + seg**2) / 12])))
    k = np.zeros((6, 6))
    for i in range(2):
        c = 1.5e7
        ke = c * np.array([[12, 6, -12, 6], [6, 4, -6, 2], [-12, -6, 12, -6], [6, 2, -6, 4]], dtype=float)
        k[2 * i:2 * i + 4, 2 * i:2 * i + 4] += ke
    return m, k


def _planar_cb(m, k):
    """The same payload in Craig-Bampton form, computed here with scipy (constraint modes and
    scipy.linalg.eigh's fixed-interface modes), every node's translation recovered."""
    lam, phi = scipy.linalg.eigh(k[2:, 2:], m[2:, 2:])
    t = np.zeros((6, 6))
    t[:2, :2] = np.eye(2)
    t[2:, :2] = -np.linalg.solve(k[2:, 2:], k[2:, :2])
    t[2:, 2:] = phi
    kcb = t.T @ k @ t
    kcb[:2, :] = kcb[:, :2] = 0.0
    return t.T @ m @ t, kcb, t[0::2]


def _planar_vehicle(table, source="planar.toml"):
    def edit(chain):
        chain["payload_lateral"] = table
    return _with(edit, source)


@pytest.fixture(scope="module")
def planar_pair():
    m, k = _planar_physical()
    phys = _planar_vehicle({"form": "physical", "mass": m.tolist(), "stiffness": k.tolist(),
                            "heights_m": HEIGHTS.tolist(), "names": ["interface", "deck", "top"],
                            "damping_ratio": 0.02, "top_point": "top"})
    mcb, kcb, rec = _planar_cb(m, k)
    cb = _planar_vehicle({"form": "craig-bampton", "mass": mcb.tolist(), "stiffness": kcb.tolist(),
                          "recovery": rec.tolist(), "recovery_names": ["interface", "deck", "top"],
                          "damping_ratio": 0.02, "top_point": "top", "top_height_m": 2.0,
                          "mode_names": list(phys_modes(m, k))})
    return phys, cb, (m, k)


def phys_modes(m, k):
    """The mode names lvctrl gives the physical form: the interior degree of freedom holding
    most of the mode's kinetic energy."""
    _, phi = scipy.linalg.eigh(k[2:, 2:], m[2:, 2:])
    energy = phi * (m[2:, 2:] @ phi)
    dofs = ["deck_lateral", "deck_pitch", "top_lateral", "top_pitch"]
    return [dofs[int(np.argmax(energy[:, j]))] for j in range(4)]


def _response(sys, outputs, freq_hz):
    """The frequency response of the named outputs to every input (independent of the states'
    coordinates)."""
    rows = [sys.output_labels.index(o) for o in outputs]
    out = []
    for f in freq_hz:
        s = 2j * np.pi * f
        h = sys.C @ np.linalg.solve(s * np.eye(sys.nstates) - sys.A, sys.B) + sys.D
        out.append(h[rows])
    return np.array(out)


def test_a_craig_bampton_payload_with_rotations_equals_its_physical_matrices(planar_pair):
    # acceptance: the payload as physical (y, theta) matrices and the same payload as scipy's
    # Craig-Bampton matrices give the same lateral modes and responses to 1e-9
    phys, cb, _ = planar_pair
    assert phys.rocking.layout.mode_labels == cb.rocking.layout.mode_labels
    for t in (0.0, 60.0, 100.0, 170.0):
        a = lvctrl.modes([t], isolator_hz=32.0, axis="lateral", vehicle=phys)
        b = lvctrl.modes([t], isolator_hz=32.0, axis="lateral", vehicle=cb)
        assert _rel(a.sorted_freq_hz, b.sorted_freq_hz) <= 1e-9
        assert _rel(a.freq_hz, b.freq_hz) <= 1e-9  # the same labels on the same modes
        pa = lvctrl.plant_at(t, isolator_hz=32.0, axis="lateral", vehicle=phys)
        pb = lvctrl.plant_at(t, isolator_hz=32.0, axis="lateral", vehicle=cb)
        outs = ["payload_top_m", "rocking_rad", "y_deck_m", "ay_top_m_s2", "ay_payload_g"]
        freqs = [0.5, 5.0, 20.0, 60.0]
        assert _rel(_response(pa, outs, freqs), _response(pb, outs, freqs)) <= 1e-9


def test_planar_payload_modes_equal_the_constrained_physical_eigensolution(planar_pair):
    # the whole vehicle with the payload's physical matrices assembled directly: every launch-
    # vehicle body free in the plane, the payload's nodes with their own (y, theta), the hinges
    # and the ring (the interface node's y on the body below it) as constraints, the rotational
    # springs (the isolator between the ring's body and the interface rotation) and the
    # payload's K; scipy.linalg.eig, the rigid pairs dropped; against lvctrl to 1e-8
    phys, _, (mp, kp) = planar_pair
    rock = phys.rocking
    for t in (0.0, 100.0):
        chain = lateral_chain(t, isolator_hz=32.0, vehicle=phys)
        bodies = body_arrays(lateral_properties_many([t], phys), phys)
        m, c, j, h = (bodies[k][0] for k in ("mass_kg", "centre_m", "own_kg_m2", "reference_m"))
        nb, p = rock.n_bodies, rock.payload
        lv = [b for b in range(nb) if b != p]
        dof = 2 * len(lv) + 6
        col = {b: 2 * i for i, b in enumerate(lv)}
        col[p] = 2 * len(lv)  # the payload's interface node (y, theta), then its other nodes
        mass = np.zeros((dof, dof))
        for b in lv:
            mass[col[b], col[b]], mass[col[b] + 1, col[b] + 1] = m[b], j[b]
        mass[col[p]:, col[p]:] = mp
        k = np.zeros((dof, dof))
        k[col[p]:, col[p]:] = kp
        for s in range(nb - 1):  # the body springs on the rotations (the isolator's on theta_b)
            g = np.zeros(dof)
            a_, b_ = (int(np.flatnonzero(rock.layout.incidence[s][:nb] < 0)[0]),
                      int(np.flatnonzero(rock.layout.incidence[s][:nb] > 0)[0]))
            g[col[a_] + 1], g[col[b_] + 1] = -1.0, 1.0
            k += chain.stiffness_n_m[s] * np.outer(g, g)
        rows = []
        for b in range(1, nb):
            a_ = rock.parent[b]
            row = np.zeros(dof)
            row[col[a_]], row[col[a_] + 1] = 1.0, h[b] - c[a_]
            row[col[b]] = -1.0
            if b != p:  # a body's centre; the payload's interface node sits at the hinge itself
                row[col[b] + 1] = -(h[b] - c[b])
            rows.append(row)
        null = scipy.linalg.null_space(np.array(rows))
        mr, kr = null.T @ mass @ null, null.T @ k @ null
        lam = np.sort(np.sqrt(np.abs(scipy.linalg.eigh(kr, mr, eigvals_only=True))))
        ref = lam[lam > 1e-6 * lam.max()] / (2 * np.pi)
        # undamped on both sides: lvctrl's chain with its dampers removed
        free = LateralChain(chain.inertia_matrix, chain.stiffness_n_m, 0 * chain.damping_n_s_m, chain.forcing,
                            chain.outputs, chain.reading, chain.rocking)
        got, _, _ = chain_modes(free)
        assert got.size == ref.size == dof - 2 - (nb - 1)
        assert _rel(ref, np.sort(got)) <= 1e-8


@pytest.mark.parametrize("edit, match", [
    (lambda t: t["mass"][1].__setitem__(1, 0.0), r"planar\.toml: \[chain\.payload_lateral\]: mass: the rotational "
                                                 r"block \(every theta\) is not positive definite"),
    (lambda t: t.update(heights_m=[0.0, 1.0]), r"\[chain\.payload_lateral\]: heights_m: got \[0\.0, 1\.0\]; "
                                               r"allowed: 3 heights"),
    (lambda t: t["stiffness"][0].__setitem__(0, 1e9), r"stiffness: K R = .* allowed: 0 \(a free payload\)"),
    (lambda t: t.update(top_point="nose"),
     r"top_point: got 'nose'; allowed: a recovered point \(interface, deck, top\)"),
    (lambda t: t["mass"][0].__setitem__(0, 800.0),  # 1880 kg: not the 1780 kg the trajectory flies
     r"\[chain\.payload_lateral\] mass: the translational mass M\[0, 0\] is 1880 kg"),
])
def test_bad_planar_payloads_name_the_file_and_entry(edit, match):
    m, k = _planar_physical()
    table = {"form": "physical", "mass": m.tolist(), "stiffness": k.tolist(), "heights_m": HEIGHTS.tolist(),
             "names": ["interface", "deck", "top"], "top_point": "top"}
    edit(table)
    with pytest.raises(FileFormatError, match=match):
        _planar_vehicle(table)


def test_the_shipped_example_flies_its_planar_payload():
    veh = load_vehicle("ndof")
    assert veh.rocking.planar is not None and veh.rocking.planar.points == ("interface", "deck", "top")
    hist = lvctrl.modes([30.0], isolator_hz=32.0, axis="lateral", vehicle=veh)
    assert hist.labels[:5] == ("lv1", "lv2", "lv3", "lv4", "isolator")
    assert set(hist.labels[5:]) == {"top_lateral", "deck_lateral", "deck_pitch", "top_pitch"}
    sys = lvctrl.plant_at(30.0, isolator_hz=32.0, axis="lateral", vehicle=veh)
    assert "ay_top_m_s2" in sys.output_labels and "q_lq1" in sys.state_labels
    with pytest.raises(ValueError, match="allowed: 'ring'"):
        lvctrl.plant_at(30.0, axis="lateral", vehicle=veh, reading="thesis")


def test_compare_and_its_lateral_mpe_on_the_example_are_verify_s_flights():
    # compare on the N-DoF example flies the lateral axis as verify does: the same seeds give
    # the same payload-top peaks, and the lateral MPE's RMS limit is the log-normal tolerance
    # limit (lvctrl.studies._mpe.tolerance_limit) of verify's per-seed lateral RMS
    from lvctrl import compare
    from lvctrl.studies._mpe import tolerance_limit

    veh = load_vehicle("ndof")
    d = load_design(str(DESIGNS / "pid_32hz_rocking.toml"))
    (row,) = compare([d], n_seeds=3, span_s=(40.0, 60.0), vehicle=veh, mpe=True, execution=Execution(workers=1))
    flown = [lvctrl.verify(d, seed=s, span_s=(40.0, 60.0), vehicle=veh).lateral for s in range(3)]
    assert row.peak_payload_top_m.mean == pytest.approx(np.mean([f.peak_payload_top_m for f in flown]), rel=1e-9)
    lim = tolerance_limit([f.payload_lateral_rms_g for f in flown])
    assert row.mpe.rms_g["payload_lateral"] == pytest.approx(float(lim), rel=1e-9)
    assert "payload_lateral" in row.baseline_mpe.band_g2_hz  # the hard mount's beside it


def test_a_physical_payload_names_its_modes_after_the_users_nodes():
    # the axial payload's fixed-interface modes are named after the coordinate holding most of
    # their kinetic energy: the 38 Hz deck mode "deck", the 50 Hz one "sub" (tools/
    # make_example_payload.py's payload); a Craig-Bampton model's stay payload_mode1, ...
    from lvctrl.model._payload import payload_from_matrices

    m = np.diag([1500.0, 279.0, 1.0])
    kd, ks = (2 * np.pi * 38.0) ** 2 * 279.0, (2 * np.pi * 50.0) ** 2 * 1.0
    k = np.array([[kd, -kd, 0.0], [-kd, kd + ks, -ks], [0.0, -ks, ks]])
    phys = payload_from_matrices(m, k, names=["payload", "deck", "sub"])
    assert phys.mode_names == ("deck", "sub")
    lam, phi = scipy.linalg.eigh(k[1:, 1:], m[1:, 1:])
    t = np.zeros((3, 3))
    t[:, 0], t[1:, 1:] = 1.0, phi
    cb = payload_from_matrices(t.T @ m @ t, np.diag([0.0, *lam]), form="craig-bampton", recovery=t[1:],
                               recovery_names=["deck", "sub"])
    assert cb.mode_names == ("payload_mode1", "payload_mode2")
    # and a mode table keeps its columns aligned with long labels
    veh = load_vehicle("ndof")
    lines = lvctrl.modes([0.0, 30.0], isolator_hz=30.0, axis="lateral", vehicle=veh).table().splitlines()
    assert len({len(line) for line in lines}) == 1


def test_a_six_dof_interface_craig_bampton_model_gives_its_pitch_plane(planar_pair):
    # a coupled-loads model's 6-DoF interface: the planar model embedded twice, in the
    # (T1, R2) plane and, turned over as a rotation about the first axis moves points above
    # the interface the other way, in (T2, R1); either plane gives the planar model's modes
    # (1e-12: the same numbers selected), the second after lvctrl turns its rotation over
    _, cb, (m, k) = planar_pair
    mcb, kcb, rec = _planar_cb(m, k)
    nq = mcb.shape[0] - 2
    for plane, sign in (([0, 4], 1.0), ([1, 3], -1.0)):
        m6, k6 = np.zeros((6 + nq, 6 + nq)), np.zeros((6 + nq, 6 + nq))
        idx = plane + list(range(6, 6 + nq))
        s = np.r_[1.0, sign, np.ones(nq)]
        m6[np.ix_(idx, idx)] = mcb * np.outer(s, s)
        k6[np.ix_(idx, idx)] = kcb * np.outer(s, s)
        others = [i for i in range(6) if i not in plane]
        m6[others, others] = [1780.0, 1780.0, 600.0, 600.0][:len(others)]  # held: any positive masses
        r6 = np.zeros((3, 6 + nq))
        r6[:, idx] = rec * s
        veh = _planar_vehicle({"form": "craig-bampton", "interface_dofs": 6, "plane_dofs": plane,
                               "mass": m6.tolist(), "stiffness": k6.tolist(), "recovery": r6.tolist(),
                               "recovery_names": ["interface", "deck", "top"], "damping_ratio": 0.02,
                               "top_point": "top", "top_height_m": 2.0,
                               "mode_names": list(cb.rocking.planar.mode_names)})
        a = lvctrl.modes([0.0, 100.0], isolator_hz=32.0, axis="lateral", vehicle=veh)
        b = lvctrl.modes([0.0, 100.0], isolator_hz=32.0, axis="lateral", vehicle=cb)
        assert _rel(a.freq_hz, b.freq_hz) <= 1e-12
    with pytest.raises(FileFormatError, match=r"plane_dofs: got \[2, 2\]"):
        _planar_vehicle({"form": "craig-bampton", "interface_dofs": 6, "plane_dofs": [2, 2],
                         "mass": m6.tolist(), "stiffness": k6.tolist()})


def test_the_lateral_sweep_runs_on_the_example():
    # lvctrl sweep lateral --vehicle ndof: per isolator the lowest rocking mode over the span
    # (modes() at every second of it and its last instant) and the flights' payload-top peaks
    # (verify's, the same seeds)
    from lvctrl.studies._sweeps import sweep_lateral

    veh = load_vehicle("ndof")
    out = sweep_lateral([12.0, 30.0], n_seeds=1, span_s=(40.0, 45.0), vehicle=veh, execution=Execution(workers=1))
    for row in out.rows:
        t = np.r_[np.arange(40.0, 45.0), np.nextafter(45.0, 0)]
        h = lvctrl.modes(t, isolator_hz=row["isolator_hz"], damping_ratio=0.01, axis="lateral", vehicle=veh)
        assert row["rocking_min_hz"] == pytest.approx(h.freq_hz[:, h.labels.index("isolator")].min(), rel=1e-12)
        d = lvctrl.studies.passive_sweep_design(row["isolator_hz"], 0.01)
        lat = lvctrl.verify(d, seed=0, span_s=(40.0, 45.0), vehicle=veh).lateral
        assert row["peak_payload_top_m"] == pytest.approx(lat.peak_payload_top_m, rel=1e-9)
    assert not out.rows[0]["floor_ok"] and out.rows[1]["floor_ok"]  # 12 Hz rocks below 6 Hz here
