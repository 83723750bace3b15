"""Component masses vs time against the thesis numbers and closed forms."""

import numpy as np
import pytest

from lvctrl import load_vehicle
from lvctrl.model import component_masses

VEH = load_vehicle()


def test_liftoff_mass():
    # Table 1: 53020 + 14020 + 3370 + 985 + 205 (fairing) + 1780 (payload)
    assert float(component_masses(0.0).total_kg) == pytest.approx(73380.0, abs=1e-9)


# freqflux2.m declarations: MLi, MUi, MIi per stage, at the stage's start.
@pytest.mark.parametrize(
    "t_start, ml, mu, mi",
    [
        (0.0, 26907.7, 26112.35, 18580.0),
        (81.5, 7127.35, 6891.95, 4560.0),
        (166.8, 1744.35, 1625.65, 1190.0),  # st2ig, fairing still on
        (635.0, 518.9, 466.1, None),  # st3ig
    ],
)
def test_freqflux2_initial_masses(t_start, ml, mu, mi):
    m = component_masses(t_start)
    # stage 2: freqflux2 sums Table 1's parts (14019.3 kg), lvctrl the 14020 kg total:
    # 0.35 kg each on Lower and Upper (documented in lvctrl.massprops)
    assert float(m.lower_kg) == pytest.approx(ml, abs=0.36)
    assert float(m.upper_kg) == pytest.approx(mu, abs=0.36)
    if mi is not None:
        assert float(m.inert_kg) == pytest.approx(mi, abs=1e-9)
    else:
        # freqflux2's 985 kg counts stage 4 twice; the Simulink "St3" step gives 100 kg
        assert float(m.inert_kg) == pytest.approx(100.0)
    assert float(m.payload_kg) == 1779.0 and float(m.sub_kg) == 1.0


def test_linear_burn_each_half_loses_half_the_flow():
    t = np.array([0.0, 10.0, 27.0, 60.0])
    m = component_masses(t)
    # closed form: Upper = (53020 - 795.3)/2 - 598.8834 t / 2, Lower = Upper + 795.3
    upper = (53020.0 - 795.3) / 2 - 598.8834 * t / 2
    np.testing.assert_allclose(m.upper_kg, upper, rtol=1e-12)
    np.testing.assert_allclose(m.lower_kg, upper + 795.3, rtol=1e-12)


def _simulink_total(t):
    """Tot Mass as the Simulink block builds it: 71600 + integral of mdot + steps + plm."""
    veh = VEH
    total = 71600.0 + 1780.0
    for st in veh.stages:
        total -= st.mass_flow_kg_s * np.clip(t - st.ignition_s, 0.0, st.burn_time_s)
    steps = [(81.5, 4211.0), (154.7, 1868.0), (169.8, 205.0), (635.0, 345.0)]
    for t_step, dm in steps:
        if t >= t_step:
            total -= dm
    return total


@pytest.mark.parametrize("t", [0.0, 45.0, 81.49, 81.5, 120.0, 154.7, 160.0, 169.0, 169.8, 200.0,
                               400.0, 634.9, 635.0, 700.0, 763.0])
def test_total_mass_is_the_simulink_tot_mass(t):
    # Simulink's steps (-4211, -1868 kg) and mdot * burn differ by mdot rounding:
    # 598.8834 * 81.5 = 48808.997 kg, 166.0109 * 73.2 = 12151.998 kg; lvctrl drops what is left
    assert float(component_masses(t).total_kg) == pytest.approx(_simulink_total(t), abs=0.01)


def test_staging_drop_and_fairing():
    before, after = component_masses(np.array([81.5 - 1e-9, 81.5])).total_kg
    # the "Sto Mass" step; lvctrl drops what mdot * burn leaves (4211.003 kg, see above)
    assert before - after == pytest.approx(4211.0, abs=0.01)
    before, after = component_masses(np.array([169.8 - 1e-9, 169.8])).inert_kg
    assert before - after == pytest.approx(205.0)  # fairing at st2ig + 3


def test_components_sum_to_total_except_final_inert():
    t = np.linspace(0.0, 763.0, 500)
    m = component_masses(t)
    extra = np.where(m.stage_index == 3, 100.0, 0.0)
    np.testing.assert_allclose(m.component_sum_kg, m.total_kg + extra, rtol=1e-12)


def test_vectorised_matches_scalar():
    t = np.linspace(0.0, 763.9, 97)
    vec = component_masses(t).as_array()
    loop = np.array([component_masses(float(tk)).as_array() for tk in t])
    np.testing.assert_array_equal(vec, loop)
    assert component_masses(np.ones((2, 3))).lower_kg.shape == (2, 3)


@pytest.mark.parametrize("bad", [-0.1, 764.0, 1e4, np.nan])
def test_time_outside_flight(bad):
    with pytest.raises(ValueError, match=r"t: got .* outside the flight; allowed: 0 <= t < 764 s"
                                         r"|t: got .*; allowed: finite times in s"):
        component_masses(bad)
