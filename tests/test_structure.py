"""The axial chain: reduction, forcing and closed-form checks."""

import control
import numpy as np
import pytest
import scipy.linalg

import lvctrl
from lvctrl import plant_at
from lvctrl.model import INPUTS, OUTPUTS, AxialChain, axial_chain, axial_plant
from lvctrl.model._modes import chain_modes

TIMES = [0.0, 27.0, 60.0, 81.0, 100.0, 160.0, 170.0, 300.0, 650.0]


def _unreduced_state_matrix(chain):
    m, k, c = chain.mass_matrix(), chain.stiffness_matrix(), chain.damping_matrix()
    minv = np.linalg.inv(m)
    return np.block([[np.zeros((5, 5)), np.eye(5)], [-minv @ k, -minv @ c]])


@pytest.mark.parametrize("t", TIMES)
def test_reduced_and_unreduced_have_the_same_elastic_frequencies(t):
    chain = axial_chain(t, isolator_hz=30.0)
    # undamped: generalized eigenproblem of the unreduced (K, M) has one zero (rigid body)
    w2 = np.sort(scipy.linalg.eig(chain.stiffness_matrix(), chain.mass_matrix(), right=False).real)
    assert abs(w2[0]) < 1e-6 * w2[1]
    mr, _, kr, _ = chain.reduced()
    w2r = np.sort(scipy.linalg.eigh(kr, mr, eigvals_only=True))
    np.testing.assert_allclose(w2r, w2[1:], rtol=1e-9)
    # damped: the unreduced 10-state system has a double zero; the rest are the plant's poles
    lam = scipy.linalg.eig(_unreduced_state_matrix(chain), right=False)
    lam = lam[np.argsort(np.abs(lam))]
    # a defective double root at 0 splits by ~sqrt(eps) |A|; elastic |lambda| > 70 rad/s
    assert np.all(np.abs(lam[:2]) < 1e-3)
    poles = plant_at(t, isolator_hz=30.0).poles()
    np.testing.assert_allclose(np.sort_complex(lam[2:]), np.sort_complex(poles), rtol=1e-8)


@pytest.mark.parametrize("t", TIMES)
def test_reduced_model_has_no_rigid_body_mode(t):
    _, _, kr, _ = axial_chain(t, isolator_hz=25.0).reduced()
    assert np.all(np.linalg.eigvalsh(kr) > 0)  # positive definite: no zero-frequency mode
    assert np.all(np.abs(plant_at(t, isolator_hz=25.0).poles()) > 2 * np.pi * 5.0)


@pytest.mark.parametrize("t", [0.0, 81.5, 200.0, 700.0])
def test_no_input_moves_the_centre_of_mass(t):
    chain = axial_chain(t, isolator_hz=30.0)
    m = chain.masses_kg
    np.testing.assert_allclose(chain.forcing_matrix().sum(axis=0), 0.0, atol=1e-12)
    sys = axial_plant(chain)
    acc = [OUTPUTS.index(f"a_{c}_m_s2") for c in lvctrl.model.COMPONENTS]
    pos = [OUTPUTS.index(f"x_{c}_m") for c in lvctrl.model.COMPONENTS]
    # sum(m_i x_i'') = 0 for every state and every input, and sum(m_i x_i) = 0
    scale = np.abs(m[:, None] * sys.D[acc]).max()
    assert np.abs(m @ sys.D[acc]).max() < 1e-12 * scale
    assert np.abs(m @ sys.C[acc]).max() < 1e-12 * np.abs(m[:, None] * sys.C[acc]).max()
    assert np.abs(m @ sys.C[pos]).max() < 1e-12 * np.abs(m[:, None] * sys.C[pos]).max()


def test_reduced_accelerations_solve_the_unreduced_equations():
    # M x'' = F~ u - K x - C x' at x = T q for random q, q', u (Eq. 10 directly)
    rng = np.random.default_rng(7)
    chain = axial_chain(40.0, isolator_hz=32.0)
    sys = axial_plant(chain)
    acc = [OUTPUTS.index(f"a_{c}_m_s2") for c in lvctrl.model.COMPONENTS]
    t = chain.reduction_matrix()
    for _ in range(5):
        x = rng.standard_normal(8) * 1e-4
        u = rng.standard_normal(5) * 1e3
        a = sys.C[acc] @ x + sys.D[acc] @ u
        rhs = chain.forcing_matrix() @ u - chain.stiffness_matrix() @ t @ x[:4] \
            - chain.damping_matrix() @ t @ x[4:]
        np.testing.assert_allclose(chain.mass_matrix() @ a, rhs, rtol=1e-8, atol=1e-9 * np.abs(rhs).max())


def test_two_mass_closed_form():
    # A rigid launch vehicle (very stiff LV springs) and a negligible sub-component:
    # the isolator mode is sqrt(k (1/m_P + 1/m_LV)) with zeta = c / (2 sqrt(k mu))
    m_lv = np.array([1000.0, 2000.0, 3000.0])
    m_p, k, c = 500.0, 2.0e7, 3.0e3
    chain = AxialChain(
        masses_kg=np.array([*m_lv, m_p, 1e-6]),
        stiffness_n_m=np.array([1e15, 1e15, k, (2 * np.pi * 400) ** 2 * 1e-6]),
        damping_n_s_m=np.array([0.0, 0.0, c, 0.0]),
    )
    mu = 1.0 / (1.0 / m_p + 1.0 / m_lv.sum())
    f, zeta, _ = chain_modes(chain)
    assert f[0] == pytest.approx(np.sqrt(k / mu) / (2 * np.pi), rel=1e-6)
    assert zeta[0] == pytest.approx(c / (2 * np.sqrt(k * mu)), rel=1e-6)
    assert f[1] == pytest.approx(400.0, rel=1e-6)


def test_static_responses_closed_form():
    # At DC everything accelerates together at F / m_G.
    t = 27.0
    chain = axial_chain(t, isolator_hz=30.0)
    sys = plant_at(t, isolator_hz=30.0)
    mg = chain.total_mass_kg
    gain = control.dcgain(sys)
    o, i = OUTPUTS.index, INPUTS.index
    # accelerometer on the payload reads the specific force T / m_G
    assert gain[o("payload_accel_meas_m_s2"), i("thrust_n")] == pytest.approx(1.0 / mg, rel=1e-9)
    assert gain[o("payload_accel_meas_m_s2"), i("drag_n")] == pytest.approx(-1.0 / mg, rel=1e-9)
    assert gain[o("payload_accel_meas_g"), i("thrust_n")] == pytest.approx(1.0 / mg / 9.81, rel=1e-9)
    # relative accelerations vanish at DC
    assert abs(gain[o("a_payload_m_s2"), i("thrust_n")]) < 1e-12 / mg
    # the isolator carries the inertia of payload + sub: stroke = -(m_P + m_1)/m_G / k_IP per N
    k_ip = chain.stiffness_n_m[2]
    m_top = chain.masses_kg[3] + chain.masses_kg[4]
    assert gain[o("stroke_m"), i("thrust_n")] == pytest.approx(-m_top / mg / k_ip, rel=1e-8)
    # the actuator pushes payload away from inert: stroke = F / k_IP, the CM does not move
    assert gain[o("stroke_m"), i("actuator_n")] == pytest.approx(1.0 / k_ip, rel=1e-8)
    assert abs(gain[o("payload_accel_meas_m_s2"), i("actuator_n")]) < 1e-15


def test_chain_validation():
    with pytest.raises(ValueError, match=r"masses_kg: got .*; allowed: all > 0 kg"):
        AxialChain(np.array([1.0, -1, 1, 1, 1]), np.ones(4), np.zeros(4))
    with pytest.raises(ValueError, match="stiffness_n_m: got .*; allowed: 4 finite numbers"):
        AxialChain(np.ones(5), np.ones(3), np.zeros(4))
