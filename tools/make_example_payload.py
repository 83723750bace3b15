"""Write ``src/lvctrl/data/ndof_payload.npz``: the example payload of ``ndof_vehicle.toml`` in
the Craig-Bampton form a spacecraft team delivers.

The payload behind it (lvctrl's choice, not the thesis's): a 1500 kg primary structure at the
isolator interface, a 279 kg instrument deck on it (38 Hz on its own), and the thesis's 1 kg
sub-component on the deck (50 Hz on its own): 1780 kg, the thesis payload's mass.  Its
fixed-interface modes (the interface held) are mass-normalised, the constraint mode is the
rigid translation, and the recovery rows give the deck's and the sub-component's physical
motion from the Craig-Bampton coordinates: ``x = [1, 0; 1, Phi] [x_b; q]``.

Run from the repository root: ``python tools/make_example_payload.py``.
"""

import numpy as np
import scipy.linalg

M_B, M_DECK, M_SUB = 1500.0, 279.0, 1.0
F_DECK_HZ, F_SUB_HZ = 38.0, 50.0


def physical():
    """Mass and stiffness of the three translations (interface, deck, sub-component)."""
    k_deck = (2 * np.pi * F_DECK_HZ) ** 2 * M_DECK
    k_sub = (2 * np.pi * F_SUB_HZ) ** 2 * M_SUB
    m = np.diag([M_B, M_DECK, M_SUB])
    k = np.array([[k_deck, -k_deck, 0.0], [-k_deck, k_deck + k_sub, -k_sub], [0.0, -k_sub, k_sub]])
    return m, k


def craig_bampton(m, k):
    """(M_cb, K_cb, recovery) with the interface first (one axial boundary DoF)."""
    lam, phi = scipy.linalg.eigh(k[1:, 1:], m[1:, 1:])  # fixed-interface modes, mass-normalised
    t = np.zeros((3, 3))
    t[:, 0] = 1.0  # the constraint mode of a single boundary DoF: the rigid translation
    t[1:, 1:] = phi
    return t.T @ m @ t, t.T @ k @ t, t[1:]


if __name__ == "__main__":
    m, k = physical()
    m_cb, k_cb, rec = craig_bampton(m, k)
    k_cb[0, :] = k_cb[:, 0] = 0.0  # zero to rounding: the rigid translation stores no energy
    np.savez("src/lvctrl/data/ndof_payload.npz", mass=m_cb, stiffness=k_cb, recovery=rec,
             recovery_names=np.array(["deck", "sub"]), damping_ratio=np.array([0.02, 0.01]),
             mode_names=np.array(["deck", "sub"]))
    print("fixed-interface modes, Hz:", np.sqrt(np.diag(k_cb)[1:]) / 2 / np.pi)
