"""The listings as printed, and where the physical builder agrees with them."""

import control
import numpy as np
import pytest

import lvctrl
from lvctrl.model import AxialChain, axial_plant
from lvctrl.model._listings import freqflux2, sscont3ppf, sscont3ppf_matrices
from lvctrl.model._modes import chain_modes


def test_freqflux2_at_liftoff():
    t, f = freqflux2(29.0)
    # Acceptance: freqflux2(29) at t = 0
    np.testing.assert_allclose(f[0], [12.5305, 28.6159, 30.7050, 50.0215], atol=1e-3)
    assert f.shape == (816, 4) and t[0] == 0.0 and t[-1] == pytest.approx(81.5)
    assert np.all(np.diff(f, axis=1) >= 0)  # sorted per row


def test_freqflux2_equals_undamped_builder_on_its_masses():
    # The builder with freqflux2's masses and no damping gives freqflux2's numbers.
    t, f = freqflux2(29.0)
    for n in (0, 270, 600, 815):
        ml = 26907.7 - 598.8834 * t[n] / 2
        mu = 26112.35 - 598.8834 * t[n] / 2
        chain = AxialChain(
            masses_kg=np.array([ml, mu, 18580.0, 1779.0, 1.0]),
            stiffness_n_m=np.array([4e8, 1e8, (29 * 2 * np.pi) ** 2 * 1779, (50 * 2 * np.pi) ** 2]),
            damping_n_s_m=np.zeros(4),
        )
        np.testing.assert_allclose(chain_modes(chain)[0], f[n], rtol=1e-9)


def test_freqflux2_vs_mass_model():
    # lvctrl's stage-1 masses are freqflux2's to 0.05 kg and its damping is light: the
    # tracked frequencies, sorted, agree with the listing to 0.05 Hz over stage 1
    t, f = freqflux2(29.0)
    hist = lvctrl.modes(t[::50], isolator_hz=29.0)
    np.testing.assert_allclose(hist.sorted_freq_hz, f[::50], atol=0.05)


def test_sscont3ppf_masses_are_the_26s_vehicle():
    # the listing says 27 s; Lower + Upper = 19120 + 18330 is reached at 26.0 s
    m = lvctrl.model.component_masses(26.0)
    assert float(m.lower_kg + m.upper_kg) == pytest.approx(19120 + 18330, rel=1e-4)
    assert float(m.inert_kg) == 18580.0


def test_builder_has_the_listing_open_loop_eigenvalues():
    f = 32.0
    ol, _ = sscont3ppf(f)
    lm = sscont3ppf_matrices(f)
    chain = AxialChain(
        masses_kg=np.diag(lm.M),
        stiffness_n_m=np.array([4e8, 1e8, (2 * np.pi * f) ** 2 * 1779, 98696.0]),
        damping_n_s_m=np.array([9e4, 4.5e4, 9838.7, 6.2832]),
    )
    built = np.sort_complex(axial_plant(chain).poles())
    listed = np.sort_complex(ol.poles())
    # the listing rounds C(3,3) and C(4,4) (54839, 9844.9): agreement to 1e-6 relative
    np.testing.assert_allclose(built, listed, rtol=1e-6)
    # and with the listing's own (rounded) C rows, exactly
    assert np.allclose(lm.C.sum(axis=1), [0, 0, 0.3, -0.0832, 0], atol=1e-9)


def test_sscont3ppf_closed_loop_is_the_positive_feedback_of_output3_into_input5():
    ol, cl = sscont3ppf(32.0)
    lm = sscont3ppf_matrices(32.0)
    # independent block construction of feedback(sys, cntrl, [5], [3], +1)
    e3 = np.eye(8)[[2]]
    a_cl = np.block([[lm.A, lm.B[:, [4]] @ lm.Cc], [lm.Bc @ e3, lm.Ac]])
    np.testing.assert_allclose(np.sort_complex(cl.poles()), np.sort_complex(np.linalg.eigvals(a_cl)),
                               rtol=1e-10)
    assert cl.nstates == 14 and cl.ninputs == 5 and cl.noutputs == 8
    # python-control agrees: feedback on the 5th-input / 3rd-output channel, sign +1
    chan = control.feedback(ol[2, 4], control.ss(lm.Ac, lm.Bc, lm.Cc, 0), sign=+1)
    np.testing.assert_allclose(np.sort_complex(chan.poles()), np.sort_complex(cl.poles()), rtol=1e-8)
    # as printed (B without Mr^-1) the loop is stable
    assert np.all(cl.poles().real < 0)


def test_listing_b_has_no_inverse_mass():
    lm = sscont3ppf_matrices(32.0)
    br = lm.T.T @ lm.F
    np.testing.assert_allclose(lm.B[4:], br)
    # the actuator column is G (2 pi f)^2 on Payload and minus that on Inert
    act = 0.002 * (2 * np.pi * 32.0) ** 2
    np.testing.assert_allclose(lm.F[[2, 3], 4], [-act, act])


@pytest.mark.parametrize("bad", [0.0, -29.0])
def test_reference_bad_frequency(bad):
    with pytest.raises(ValueError, match=rf"f_iso_hz: got {bad}; allowed: a finite number > 0 Hz"):
        freqflux2(bad)
    with pytest.raises(ValueError, match=r"f_iso_hz: got .*; allowed: a finite number > 0 Hz"):
        sscont3ppf(bad)
