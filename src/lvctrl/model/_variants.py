"""Vehicles made from another: the thesis's Inert broken into N masses (its first
recommendation), an N-DoF ``[chain]`` the five-component model checks against.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from ..errors import InputError
from ._vehicle import Vehicle, chain_with_rocking, resolve_vehicle

__all__ = ["split_inert"]


def split_inert(vehicle: Vehicle | str | Path | None = None, n: int = 2, *,
                stiffness_n_m: float = 5.0e8, damping_n_s_m: float = 4.5e4) -> Vehicle:
    """The vehicle with its Inert component broken into ``n`` equal masses (the thesis's
    first recommendation): an N-DoF ``[chain]`` of ``N = 4 + n`` coordinates.

    The Inert's lumps are joined in series by ``n - 1`` springs of ``(n - 1) k``
    (``k = stiffness_n_m``: the lumps together as stiff as a rod of end-to-end stiffness
    k) and dampers of ``(n - 1) c``; the thesis's Lower-Upper and Upper-Inert springs, the
    isolator between the top lump and the payload, drag on the top lump.  The payload is
    the thesis's (the payload component, its sub-component on the ``[payload]`` frequency).
    ``n = 1`` gives the thesis's five components.

    Examples
    --------
    >>> v = split_inert(n=16)
    >>> v.axial_layout.n_nodes, v.axial_layout.n_states
    (20, 38)
    """
    veh = resolve_vehicle(vehicle)
    if not isinstance(n, int) or n < 1:
        raise InputError(f"n: got {n!r}; allowed: an integer >= 1 (masses in the Inert)")
    st, pay = veh.structure, veh.payload
    inert = [f"inert{i + 1}" if n > 1 else "inert" for i in range(n)]
    masses = ([{"name": "lower", "component": "lower"}, {"name": "upper", "component": "upper"}]
              + [{"name": name, "component": "inert", "share": 1.0 / n} for name in inert]
              + [{"name": "payload", "mass_kg": pay.component_kg}, {"name": "sub", "mass_kg": pay.sub_mass_kg}])
    springs = [{"between": ["lower", "upper"], "name": "lower_upper", "stiffness_n_m": st.k_lower_upper_n_m,
                "damping_n_s_m": st.c_lower_upper_n_s_m},
               {"between": ["upper", inert[0]], "name": "upper_inert", "stiffness_n_m": st.k_upper_inert_n_m,
                "damping_n_s_m": st.c_upper_inert_n_s_m}]
    springs += [{"between": [a, b], "stiffness_n_m": (n - 1) * stiffness_n_m, "damping_n_s_m": (n - 1) * damping_n_s_m}
                for a, b in zip(inert[:-1], inert[1:])]
    springs += [{"between": [inert[-1], "payload"], "isolator": True},
                {"between": ["payload", "sub"], "freq_hz": pay.sub_freq_hz, "damping_ratio": pay.sub_damping_ratio}]
    table = {"masses": masses, "springs": springs, "thrust_at": "lower", "drag_at": inert[-1]}
    chain = chain_with_rocking(table, source=f"{veh.source} (Inert in {n})", n_stages=len(veh.stages),
                               payload=pay)
    return dataclasses.replace(veh, chain=chain, name=f"{veh.name}, Inert in {n}")
