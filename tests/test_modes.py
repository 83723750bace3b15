"""Time-varying modes: tracking by shape, labels, crossings."""

import numpy as np
import pytest
import scipy.linalg

import lvctrl
from lvctrl import modes

T_STAGE1 = np.arange(0.0, 91.0, 1.0)


@pytest.fixture(scope="module")
def hist29():
    return modes(T_STAGE1, isolator_hz=29.0)


def test_second_lv_mode_crosses_50hz_between_55_and_65s(hist29):
    # Acceptance / thesis ch. 3: the second LV mode sweeps up through 50 Hz near 60 s
    hits = [c for c in hist29.crossings() if c.mode == "lv2" and c.target == "sub_component"]
    assert len(hits) == 1
    assert 55.0 < hits[0].t_s < 65.0 and hits[0].direction == "up"


def test_tracking_differs_from_sorting(hist29):
    # After the crossing a sorted list calls the ~50 Hz sub-component mode "third",
    # while tracking keeps the rising LV mode as lv2.
    k = int(np.searchsorted(T_STAGE1, 70.0))
    assert hist29.sorted_freq_hz[k, 2] == pytest.approx(50.02, abs=0.01)
    assert hist29["lv2"][k] > 60.0
    assert hist29["sub"][k] == pytest.approx(50.02, abs=0.01)
    # every row holds the same four frequencies, only the names differ
    np.testing.assert_allclose(np.sort(hist29.freq_hz, axis=1), hist29.sorted_freq_hz)


def test_labels_follow_the_energy(hist29):
    # the isolator mode keeps > 50 % of its strain energy in the isolator, the sub mode
    # > 99 % in its own spring, outside the veering with lv2 near 10 s
    late = hist29.t_s > 15.0
    assert np.all(hist29.purity[late, 2] > 0.5)
    assert np.all(hist29.purity[:, 3] > 0.99)
    # lv2 exchanges character with the isolator mode near 10 s: continuity dips there
    dip = int(np.argmin(hist29.continuity[:, 1]))
    assert 5.0 <= hist29.t_s[dip] <= 15.0 and hist29.continuity[dip, 1] < 0.5


@pytest.mark.parametrize("t", [5.0, 27.0, 81.0, 120.0])
def test_frequencies_and_damping_match_scipy_eig_of_unreduced_system(t):
    chain = lvctrl.model.axial_chain(t, isolator_hz=31.0, damping_ratio=0.02)
    m, k, c = chain.mass_matrix(), chain.stiffness_matrix(), chain.damping_matrix()
    # quadratic eigenproblem of the unreduced 5-DoF system as a 10x10 pencil
    a = np.block([[np.zeros((5, 5)), np.eye(5)], [-k, -c]])
    b = np.block([[np.eye(5), np.zeros((5, 5))], [np.zeros((5, 5)), m]])
    lam = scipy.linalg.eig(a, b, right=False)
    lam = lam[(lam.imag > 0) & (np.abs(lam) > 1.0)]
    lam = lam[np.argsort(np.abs(lam))]
    hist = modes([t], isolator_hz=31.0, damping_ratio=0.02)
    np.testing.assert_allclose(hist.sorted_freq_hz[0], np.abs(lam) / (2 * np.pi), rtol=1e-9)
    order = np.argsort(hist.freq_hz[0])
    np.testing.assert_allclose(hist.damping_ratio[0][order], -lam.real / np.abs(lam), rtol=1e-7)


def test_sub_component_mode_closed_form():
    # 1 kg on (2 pi 50)^2 N/m riding an 1779 kg payload: f ~ 50 Hz, zeta ~ 0.01
    hist = modes([0.0, 40.0], isolator_hz=30.0)
    np.testing.assert_allclose(hist["sub"], 50.0, rtol=1e-3)
    np.testing.assert_allclose(hist.damping_ratio[:, 3], 0.01, rtol=2e-2)


def test_mode_shapes_are_mass_normalised(hist29):
    m = lvctrl.model.component_masses(hist29.t_s).as_array()
    modal_mass = np.einsum("kim,ki,kim->km", hist29.shapes.conj(), m, hist29.shapes).real
    np.testing.assert_allclose(modal_mass, 1.0, rtol=1e-10)


def test_crossings_across_staging_are_flagged():
    hist = modes(np.arange(75.0, 90.0, 1.0), isolator_hz=40.0)
    assert hist.event_times_s == (81.5,)
    flagged = [c for c in hist.crossings() if c.at_event]
    assert all(81.0 < c.t_s <= 82.0 for c in flagged)
    # no mode is checked against its own nominal frequency
    assert not any(c.mode == "isolator" and c.target == "isolator" for c in hist.crossings())


def test_bad_times():
    with pytest.raises(ValueError, match="strictly increasing"):
        modes([2.0, 1.0])
    with pytest.raises(ValueError, match="times: got 800 s, outside the flight"):
        modes([0.0, 800.0])
    with pytest.raises(KeyError, match="mode label 'lv3' unknown"):
        modes([0.0])["lv3"]
