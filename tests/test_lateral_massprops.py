"""Lateral mass properties (groundwork for the lateral model, issue 7)."""

import numpy as np
import pytest

import lvctrl
from lvctrl.model._inertia import cylinder_inertia, hollow_cylinder_inertia, lateral_properties

VEH = lvctrl.load_vehicle()


def test_eq17_solid_and_hollow_cylinders_closed_form():
    rho, r, r_in, length = 7800.0, 0.6, 0.55, 3.0
    m, i = cylinder_inertia(rho, r, length)
    assert m == pytest.approx(rho * np.pi * r**2 * length)
    assert i == pytest.approx(m * (3 * r**2 + length**2) / 12)
    m_h, i_h = hollow_cylinder_inertia(rho, r, r_in, length)
    # thick-walled tube: I = m (3 (R^2 + r^2) + l^2) / 12
    assert m_h == pytest.approx(rho * np.pi * (r**2 - r_in**2) * length)
    assert i_h == pytest.approx(m_h * (3 * (r**2 + r_in**2) + length**2) / 12, rel=1e-12)


def test_geometry_reproduces_table1_masses():
    # the case density and wall give Table 1's case masses; the components' geometric
    # masses are the Mass Properties block's (stage 2's parts sum to 14019.3 kg, not 14020)
    for st in VEH.stages:
        r_o = st.diameter_m / 2
        m_case = st.case_density_kg_m3 * np.pi * (r_o**2 - (r_o - st.case_wall_m) ** 2) * st.length_m
        assert m_case == pytest.approx(st.case_kg, rel=1e-3)
    for t in (0.0, 40.0, 100.0, 200.0):
        lp = lateral_properties(t)
        np.testing.assert_allclose(lp.mass_kg, lvctrl.model.component_masses(t).as_array(), atol=0.8)


def test_payload_centre_matches_table3():
    # Table 3: payload CM 22.83 m (first configuration) and 13.83 m (second), measured
    # from the base of the operating stage
    assert lateral_properties(0.0).cm_m[3] == pytest.approx(22.83, abs=1e-9)
    assert lateral_properties(100.0).cm_m[3] - VEH.stages[0].length_m == pytest.approx(13.83)


def _sliced_inertia(t, n=4000):
    """Independent sum: every stage, the payload and fairing cut into thin disks/rings."""
    lp = lateral_properties(t)
    zs, ms, rs2 = [], [], []
    z0 = 0.0
    for st in VEH.stages:
        r_o, r_i = st.diameter_m / 2, st.diameter_m / 2 - st.case_wall_m
        edges = np.linspace(0, st.length_m, n + 1)
        mid, dz = 0.5 * (edges[1:] + edges[:-1]), np.diff(edges)
        # case ring slices
        ms.append(st.case_density_kg_m3 * np.pi * (r_o**2 - r_i**2) * dz)
        rs2.append(np.full(n, (r_o**2 + r_i**2) / 4))  # ring's own I per unit mass about a diameter
        zs.append(z0 + mid)
        # grain slices
        l_p = st.propellant_kg / (st.propellant_density_kg_m3 * np.pi * (r_i**2 - (st.grain_diameter_m / 2) ** 2))
        burned = st.mass_flow_kg_s * np.clip(t - st.ignition_s, 0, st.burn_time_s)
        m_p = st.propellant_kg - burned
        rb2 = r_i**2 - m_p / (st.propellant_density_kg_m3 * np.pi * l_p)
        g0, g1 = (st.length_m - l_p) / 2, (st.length_m + l_p) / 2
        inside = np.clip(np.minimum(edges[1:], g1) - np.maximum(edges[:-1], g0), 0, None)
        ms.append(st.propellant_density_kg_m3 * np.pi * (r_i**2 - rb2) * inside)
        rs2.append(np.full(n, (r_i**2 + rb2) / 4))
        zs.append(z0 + mid)
        ms.append(np.array([st.nozzle_kg]))
        rs2.append(np.zeros(1))
        zs.append(np.array([z0]))
        z0 += st.length_m
    p = VEH.payload
    edges = np.linspace(z0, z0 + p.length_m, n + 1)
    ms.append(np.full(n, p.component_kg / n))
    rs2.append(np.full(n, (p.diameter_m / 2) ** 2 / 4))
    zs.append(0.5 * (edges[1:] + edges[:-1]))
    ms.append(np.array([p.sub_mass_kg]))
    rs2.append(np.zeros(1))
    zs.append(np.array([z0 + p.length_m / 2]))
    f = VEH.fairing
    edges = np.linspace(z0 + p.length_m - f.length_m, z0 + p.length_m, n + 1)
    ms.append(np.full(n, f.mass_kg / n))
    rs2.append(np.full(n, (f.diameter_m / 2) ** 2 / 2))
    zs.append(0.5 * (edges[1:] + edges[:-1]))
    m, z, r2 = (np.concatenate(x) for x in (ms, zs, rs2))
    z_cm = (m * z).sum() / m.sum()
    # slice's own inertia about a transverse axis + parallel axis (thin slices: no dz^2 term)
    return z_cm, float(np.sum(m * r2 + m * (z - z_cm) ** 2)), lp


def test_liftoff_inertia_against_an_independent_slice_sum():
    z_cm, i_sum, lp = _sliced_inertia(0.0)
    assert lp.vehicle_cm_m == pytest.approx(z_cm, rel=1e-5)
    assert lp.vehicle_inertia_kg_m2 == pytest.approx(i_sum, rel=1e-5)


def test_time_outside_flight():
    with pytest.raises(ValueError, match="t: got 800 s, outside the flight"):
        lateral_properties(800.0)


def test_kept_lateral_properties_are_the_stack_computed_once_and_read_only():
    # what the isolator floor check and the lateral loop ask for every candidate of a search:
    # the same numbers as lateral_properties_many, one object per vehicle and instants
    from lvctrl.model._inertia import clear_module_caches, kept_lateral_properties, lateral_properties_many

    veh = lvctrl.load_vehicle()
    t = np.arange(0.0, 90.0, 1.0)
    clear_module_caches()
    kept = kept_lateral_properties(t, veh)
    assert kept_lateral_properties(list(t), veh) is kept  # the same instants, given as a list
    assert kept_lateral_properties(t[:-1], veh) is not kept
    fresh = lateral_properties_many(t, veh)
    for name, value in vars(fresh).items():
        np.testing.assert_array_equal(getattr(kept, name), value)
        if isinstance(value, np.ndarray):
            assert not getattr(kept, name).flags.writeable and value.flags.writeable
    import dataclasses

    other = dataclasses.replace(veh)  # an equal vehicle, another object: its own stack, the same numbers
    assert other is not veh and kept_lateral_properties(t, other) is not kept
    with pytest.raises(ValueError, match="times"):
        kept_lateral_properties([-1.0], veh)
