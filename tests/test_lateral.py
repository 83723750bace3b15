"""The lateral (rocking) model: Eq. 15-16 ring law, the 5-DoF chain, its plants and modes."""

import dataclasses

import numpy as np
import pytest
import scipy.linalg

import lvctrl
import lvctrl.errors
from lvctrl.model._inertia import lateral_properties
from lvctrl.model._lateral import (
    LATERAL_INPUTS,
    LATERAL_OUTPUTS,
    chain_for_properties,
    lateral_chain,
    lateral_plant_matrices,
    ring_rotational_stiffness,
)
from lvctrl.model._modes import MODE_LABELS, chain_modes, label_by_energy, modes

VEH = lvctrl.load_vehicle()
M_P = VEH.payload.component_kg
R_RING = VEH.payload.diameter_m / 2


def k_ip(f_hz):
    return (2 * np.pi * f_hz) ** 2 * M_P


def test_ring_law_against_a_discrete_ring_of_springs():
    # Eq. 15 summed over N equal springs k = K/N at angles phi_i: each stretches alpha r cos(phi)
    # at the arm r cos(phi); independent of the closed form r^2 K / 2
    k_total, r, alpha = 3.7e7, 0.65, 1e-3
    phi = 2 * np.pi * np.arange(24) / 24
    moment = np.sum(k_total / 24 * (r * np.cos(phi)) ** 2 * alpha)
    assert ring_rotational_stiffness(k_total, r) * alpha == pytest.approx(moment, rel=1e-12)
    # the thesis's Eq. 16 as printed: M = r K alpha / 2
    assert ring_rotational_stiffness(k_total, r, "thesis") == pytest.approx(r * k_total / 2)
    with pytest.raises(ValueError, match="reading"):
        ring_rotational_stiffness(k_total, r, "beam")


@pytest.mark.parametrize("f_hz", [25.0, 30.0, 200.0])
def test_interface_rotational_stiffness_in_the_chain(f_hz):
    # Eq. 16 as printed (reading "thesis"): K_rot = r K_IP / 2 = (d/4) K_IP, d the PAF diameter;
    # the integrated ring (default): r^2 K_IP / 2; dampers the same way
    thesis = lateral_chain(27.0, isolator_hz=f_hz, reading="thesis")
    assert thesis.stiffness_n_m[2] == pytest.approx(VEH.payload.diameter_m / 4 * k_ip(f_hz), rel=1e-12)
    ring = lateral_chain(27.0, isolator_hz=f_hz, damping_ratio=0.02)
    assert ring.stiffness_n_m[2] == pytest.approx(R_RING**2 / 2 * k_ip(f_hz), rel=1e-12)
    c_ip = 2 * 0.02 * 2 * np.pi * f_hz * M_P
    assert ring.damping_n_s_m[2] == pytest.approx(R_RING**2 / 2 * c_ip, rel=1e-12)


def _full_first_order(chain):
    m, c, k = chain.mass_matrix(), chain.damping_matrix(), chain.stiffness_matrix()
    n = m.shape[0]
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(m, k), -np.linalg.solve(m, c)]])
    return a


@pytest.mark.parametrize("reading", ["ring", "thesis"])
@pytest.mark.parametrize("t, f_hz", [(0.0, 30.0), (27.0, 13.2), (85.0, 200.0), (200.0, 35.0),
                                     (700.0, 30.0)])
def test_lateral_modes_are_scipy_eig_of_the_unreduced_matrices(reading, t, f_hz):
    chain = lateral_chain(t, isolator_hz=f_hz, reading=reading)
    f, zeta, _ = chain_modes(chain)
    # unreduced 5-DoF: the rigid pitch gives a double zero eigenvalue; the rest are the modes
    lam = scipy.linalg.eig(_full_first_order(chain))[0]
    lam = lam[(lam.imag > 0) & (np.abs(lam) > 1e-3)]
    np.testing.assert_allclose(np.sort(np.abs(lam)) / (2 * np.pi), f, rtol=1e-8)
    # and the frozen plant's poles are the same
    plant = lvctrl.plant_at(t, isolator_hz=f_hz, axis="lateral", reading=reading)
    p = plant.poles()
    np.testing.assert_allclose(np.sort(np.abs(p[p.imag > 0])) / (2 * np.pi), f, rtol=1e-8)
    # undamped check through the symmetric generalised problem (the LV joints' dampers are
    # not proportional, which moves |lambda| of the stiff modes by up to ~1 %)
    w2 = scipy.linalg.eigh(chain.stiffness_matrix(), chain.mass_matrix(), eigvals_only=True)
    np.testing.assert_allclose(np.sqrt(w2[1:]) / (2 * np.pi), f, rtol=2e-2)
    assert abs(w2[0]) < 1e-6 * w2[1]


def test_ring_inertia_matrix_is_the_kinetic_energy_of_the_hinged_stack():
    # independent: walk up the stack hinge by hinge, remove the CM velocity, sum 1/2 m v^2 + 1/2 J w^2
    props = lateral_properties(40.0)
    chain = chain_for_properties(props, isolator_hz=30.0, damping_ratio=0.01, vehicle=VEH)
    rng = np.random.default_rng(3)
    for _ in range(5):
        w = rng.standard_normal(5)
        v = np.zeros(5)
        v_joint = v[0] + w[0] * (props.joint_m[0] - props.cm_m[0])
        for i in range(1, 5):
            v[i] = v_joint + w[i] * (props.cm_m[i] - props.joint_m[i - 1])
            if i < 4:
                v_joint = v_joint + w[i] * (props.joint_m[i] - props.joint_m[i - 1])
        v -= props.mass_kg @ v / props.mass_kg.sum()
        ke = 0.5 * np.sum(props.mass_kg * v**2) + 0.5 * np.sum(props.inertia_kg_m2 * w**2)
        assert 0.5 * w @ chain.mass_matrix() @ w == pytest.approx(ke, rel=1e-12)


def test_rigid_pitch_is_removed_and_the_displacements_are_about_the_cm():
    props = lateral_properties(10.0)
    chain = chain_for_properties(props, isolator_hz=30.0, damping_ratio=0.01, vehicle=VEH)
    # a rigid rotation theta = 1 moves every centre by (z - z_G)
    ones = np.ones(5)
    for i, c in enumerate(lvctrl.model._massprops.COMPONENTS):
        assert chain.outputs[f"y_{c}_m"] @ ones == pytest.approx(props.cm_m[i] - props.vehicle_cm_m)
    assert np.allclose(chain.stiffness_matrix() @ ones, 0.0)
    # the reduced coordinates carry no angular momentum about the CM
    assert np.allclose(ones @ chain.mass_matrix() @ chain.reduction_matrix(), 0.0, atol=1e-6)


def test_actuator_couple_statically_tilts_the_ring_by_couple_over_k_rot():
    # a couple across one spring of a chain is carried by that spring alone:
    # rocking = 2 r u / K_rot (ring reading), r u / K_rot (thesis reading, Eq. 14's d/4 (I_R - I_L))
    for reading, arm in (("ring", 2 * R_RING), ("thesis", R_RING)):
        chain = lateral_chain(27.0, isolator_hz=30.0, reading=reading)
        _, _, kr, br = chain.reduced()
        th = chain.reduction_matrix() @ np.linalg.solve(kr, br[:, LATERAL_INPUTS.index("actuator_n")])
        assert th[3] - th[2] == pytest.approx(arm / chain.stiffness_n_m[2], rel=1e-9)


def test_thesis_forcing_subtracts_the_inertia_share():
    # Eq. 14: M_i = -(I_i / I_V) sum(external) + own, so every external column sums to zero
    chain = lateral_chain(27.0, isolator_hz=30.0, reading="thesis")
    for col in ("gust_n", "motor_noise_n", "aero_noise_n", "actuator_n"):
        assert abs(chain.forcing[:, LATERAL_INPUTS.index(col)].sum()) < 1e-9
    props = lateral_properties(27.0)
    i_cm = props.inertia_about_vehicle_cm_kg_m2
    assert np.allclose(np.diag(chain.mass_matrix()), i_cm)
    # the gust at the nozzle: its torque about the CM on Lower, less Lower's share
    l_n = props.nozzle_m - props.vehicle_cm_m
    q = chain.forcing[:, 0]
    assert q[0] == pytest.approx(l_n * (1 - i_cm[0] / i_cm.sum()), rel=1e-12)


def test_payload_rocking_approaches_the_fixed_base_closed_form():
    # with a rigid, heavy launch vehicle the payload rocks on its ring about the interface:
    # f = sqrt(K_rot / J) / 2 pi, J = J_own + m (h/2)^2 (payload of height h, centre h/2 up)
    props = lateral_properties(27.0)
    heavy = dataclasses.replace(props, mass_kg=props.mass_kg * np.array([1e4, 1e4, 1e4, 1, 1]),
                                inertia_kg_m2=props.inertia_kg_m2 * np.array([1e4, 1e4, 1e4, 1, 1]))
    stiff = VEH.replace(structure=dataclasses.replace(VEH.structure, k_lower_upper_n_m=4e14,
                                                      k_upper_inert_n_m=1e14))
    chain = chain_for_properties(heavy, isolator_hz=30.0, damping_ratio=0.0, vehicle=stiff)
    f, _, shapes = chain_modes(chain)
    order, _ = label_by_energy(chain, shapes, f)
    h = VEH.payload.length_m
    j = props.inertia_kg_m2[3] + props.mass_kg[3] * (h / 2) ** 2
    # the 1 kg sub-component rides along (at the payload centre, 0.1 m above its hinge)
    j += props.mass_kg[4] * (h / 2) ** 2
    f_fixed = np.sqrt(R_RING**2 / 2 * k_ip(30.0) / j) / (2 * np.pi)
    assert f[order[MODE_LABELS.index("isolator")]] == pytest.approx(f_fixed, rel=2e-3)


def test_plant_labels_and_bad_arguments():
    p = lvctrl.plant_at(27.0, isolator_hz=30.0, axis="lateral")
    assert tuple(p.input_labels) == LATERAL_INPUTS
    assert tuple(p.output_labels) == LATERAL_OUTPUTS
    with pytest.raises(ValueError, match="axis"):
        lvctrl.plant_at(27.0, axis="torsion")
    with pytest.raises(ValueError, match="reading"):
        lvctrl.plant_at(27.0, reading="thesis")
    with pytest.raises(ValueError, match="reading"):
        lateral_chain(27.0, reading="beam")
    with pytest.raises(ValueError, match="outside|flight"):
        lateral_chain(-1.0)
    with pytest.raises(ValueError, match="isolator_hz"):
        lateral_chain(1.0, isolator_hz=0.0)


def test_payload_top_output_is_rocking_times_height_on_the_ring():
    a, b, c, d = lateral_plant_matrices(lateral_chain(27.0, isolator_hz=30.0))
    o = LATERAL_OUTPUTS.index
    np.testing.assert_allclose(c[o("payload_top_m")], VEH.payload.length_m * c[o("rocking_rad")],
                               atol=1e-12)


def test_lateral_modes_tracked_over_the_flight():
    hist = lvctrl.modes(np.arange(0.0, 80.0, 1.0), isolator_hz=30.0, axis="lateral")
    assert hist.axis == "lateral"
    iso = hist["isolator"]
    # the rocking mode is the payload on its ring: most of its strain energy there
    assert np.all(hist.purity[:, MODE_LABELS.index("isolator")] > 0.5)
    assert np.all((iso > 10.0) & (iso < 20.0))
    assert np.all(hist.continuity[1:, MODE_LABELS.index("sub")] > 0.99)
    with pytest.raises(ValueError, match="axis"):
        lvctrl.modes([0.0], axis="torsion")


def test_vehicle_lateral_section_is_validated(tmp_path, thesis_text):
    vehicle_text = thesis_text
    text = vehicle_text.replace('reading = "ring"', 'reading = "beam"')
    path = tmp_path / "v.toml"
    path.write_text(text)
    with pytest.raises(lvctrl.errors.FileFormatError, match=r"v\.toml.*reading.*beam.*'ring' or 'thesis'"):
        lvctrl.load_vehicle(path)
    # the section is optional: without it the defaults apply
    start = vehicle_text.index("[lateral]")
    path.write_text(vehicle_text[:start])
    assert lvctrl.load_vehicle(path).lateral == VEH.lateral


@pytest.mark.parametrize("axis", ["axial", "lateral"])
def test_modes_of_many_instants_are_scipy_eig_at_each(axis):
    # modes() builds every instant's chain in one stack and solves one stacked eig; at each
    # instant (all four stages, both sides of the fairing jettison) the frequencies must be
    # those of scipy.linalg.eig of that instant's unreduced 5-DoF first-order system
    times = np.concatenate([np.linspace(0.0, 700.0, 57), [81.49, 81.5, 169.79, 169.8]])
    times = np.sort(times)
    hist = modes(times, isolator_hz=30.0, damping_ratio=0.05, axis=axis)
    for k, t in enumerate(times):
        chain = (lateral_chain(t, isolator_hz=30.0, damping_ratio=0.05) if axis == "lateral"
                 else lvctrl.model.axial_chain(t, isolator_hz=30.0, damping_ratio=0.05))
        lam = scipy.linalg.eig(_full_first_order(chain))[0]
        lam = lam[(lam.imag > 0) & (np.abs(lam) > 1e-3)]
        np.testing.assert_allclose(hist.sorted_freq_hz[k], np.sort(np.abs(lam)) / (2 * np.pi), rtol=1e-8)


def test_stacked_lateral_plants_equal_the_one_instant_ones():
    from lvctrl.model._inertia import lateral_properties_many
    from lvctrl.model._lateral import chain_arrays, lateral_plant_matrices, lateral_plant_matrices_many

    times = np.array([0.0, 12.5, 81.49, 81.5, 150.0, 169.8, 300.0, 650.0])
    for reading in ("ring", "thesis"):
        stacked = lateral_plant_matrices_many(
            chain_arrays(lateral_properties_many(times, VEH), isolator_hz=25.0, damping_ratio=0.1,
                         vehicle=VEH, reading=reading), VEH.earth.g0_m_s2)
        for k, t in enumerate(times):
            one = lateral_plant_matrices(lateral_chain(t, isolator_hz=25.0, damping_ratio=0.1,
                                                       vehicle=VEH, reading=reading), VEH.earth.g0_m_s2)
            for a, b in zip(stacked, one):
                np.testing.assert_allclose(a[k], b, rtol=1e-12, atol=1e-12 * np.max(np.abs(b)))
