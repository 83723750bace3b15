"""The flight written out: its quantities at chosen times as a CSV table (``lvctrl flight --csv``).

>>> FLIGHT_CSV_COLUMNS[:4]
('t_s', 'altitude_m', 'speed_m_s', 'mach')
"""

from __future__ import annotations

import numpy as np

from .._outputs import csv_rows
from ._ascent import Flight

__all__ = ["FLIGHT_CSV_COLUMNS", "write_flight_csv"]

#: the CSV's columns, in order
FLIGHT_CSV_COLUMNS = (
    "t_s", "altitude_m", "speed_m_s", "mach", "q_pa", "axial_g", "mass_kg", "thrust_n",
    "drag_n", "range_m", "flight_path_deg", "density_kg_m3", "aero_scale",
)


def write_flight_csv(flight: Flight, t, path) -> None:
    """Write the flight's quantities at times ``t`` (s) as CSV, columns ``FLIGHT_CSV_COLUMNS``,
    after a first ``#`` line naming what made them (:class:`lvctrl._provenance.Provenance`).

    Parameters
    ----------
    flight : Flight
        A flown ascent (:func:`~lvctrl.flight._integrate.fly`).
    t : array_like of float
        The times, s, inside the flight.
    path : str or path
        The CSV file (written to a temporary file and renamed into place).
    """

    t = np.asarray(t, dtype=float)
    cols = [
        t, flight.altitude_m(t), flight.speed_m_s(t), flight.mach(t),
        flight.dynamic_pressure_pa(t), flight.axial_g(t), flight.mass_kg(t), flight.thrust_n(t),
        flight.drag_n(t), flight.range_m(t), np.degrees(flight.flight_path_rad(t)),
        flight.density_kg_m3(t), flight.aero_scale(t),
    ]
    with csv_rows(path, flight.provenance) as w:
        w.writerow(FLIGHT_CSV_COLUMNS)
        for row in np.column_stack(cols):
            w.writerow([f"{v:.9g}" for v in row])
