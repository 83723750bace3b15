"""A verification's shock response spectra (absolute acceleration, maximax): the design's and
the baseline's over a window, with their report, CSV and figure.

>>> import numpy as np
>>> s = ShockSpectrum("d", (80.0, 83.0), 10.0, np.array([10.0, 100.0]),
...                   {"payload": np.array([1.0, 3.0]), "baseline_payload": np.array([2.0, 6.0])})
>>> s.summary()["payload_g"], s.summary()["baseline_payload_g"]     # peaks at 100 Hz
([1.0, 3.0], [2.0, 6.0])
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..._outputs import csv_rows
from ..._provenance import Provenance

__all__ = ["ShockSpectrum"]


@dataclass(frozen=True, eq=False)
class ShockSpectrum:
    """Shock response spectra (absolute acceleration, maximax, :func:`lvctrl.sim._metrics.metrics.srs`)
    of a verification's accelerations over a window, the design's and the baseline's.

    ``srs_g`` maps ``<component>`` and ``baseline_<component>`` to the SRS in g at
    ``freq_hz``; the input is each component's acceleration relative to the vehicle's
    centre of mass (the vibration, without the quasi-static thrust acceleration), recorded at
    ``lvctrl.sim._metrics.metrics.SRS_POINTS_PER_HOLD`` points per hold over the window and a
    lead-in before it (``verify(srs_window=...)``); each oscillator starts at rest at the
    lead-in's start (``lvctrl.sim._metrics.metrics.srs_lead_s``: its memory of earlier input below
    e^-8) and its peak is taken over the window.  ``resolved`` is False for a spectrum of records
    not dense enough for it (the 400 Hz mid-hold samples alias the content above 200 Hz into
    every natural frequency): ``note`` says so.

    Attributes
    ----------
    design : str
        The design's name.
    window_s : (float, float)
        The window the peaks are taken over, s of flight.
    q : float
        The oscillators' quality factor.
    freq_hz : numpy.ndarray
        Their natural frequencies, Hz.
    srs_g : dict
        ``<component>`` and ``baseline_<component>`` -> the SRS at ``freq_hz``, g.
    resolved : bool
        Whether the records are dense enough for every natural frequency (above).
    note : str
        Why not, when not.
    records_hz : float
        The records' rate, Hz.
    provenance : Provenance or None
        What made it (the result's).
    """

    design: str
    window_s: tuple
    q: float
    freq_hz: np.ndarray
    srs_g: dict
    resolved: bool = True
    note: str = ""
    records_hz: float = 0.0
    #: what made it (:class:`lvctrl._provenance.Provenance`: the result's)
    provenance: Provenance | None = None

    def summary(self) -> dict:
        """The JSON fields.

        Returns
        -------
        dict
            The fields as JSON values (the spectra in g, the frequencies in Hz).
        """
        return {"window_s": list(self.window_s), "q": self.q, "freq_hz": self.freq_hz.tolist(),
                "records_hz": self.records_hz, "resolved": self.resolved, "note": self.note,
                **{f"{k}_g": v.tolist() for k, v in self.srs_g.items()}}

    def report(self) -> str:
        """Each spectrum's peak and where it is, design against baseline.

        Returns
        -------
        str
            One line per component.
        """
        lines = [f"SRS {self.window_s[0]:g}-{self.window_s[1]:g} s (Q = {self.q:g}, absolute "
                 f"acceleration, {self.freq_hz[0]:.3g}-{self.freq_hz[-1]:.3g} Hz, from records at "
                 f"{self.records_hz:g} Hz): peak g at Hz"]
        if self.note:
            lines.append(f"  note: {self.note}")
        for name, v in self.srs_g.items():
            i = int(np.argmax(v))
            lines.append(f"  {name:24} {v[i]:8.3f} g at {self.freq_hz[i]:7.2f} Hz")
        return "\n".join(lines)

    def to_csv(self, path: str | Path) -> None:
        """One row per natural frequency: ``freq_hz`` and each spectrum in g (after a first
        ``#`` line naming what made it, :class:`lvctrl._provenance.Provenance`).

        Parameters
        ----------
        path : str or path
            Where the CSV is written (through a temporary file renamed into place).
        """
        with csv_rows(path, self.provenance) as w:
            w.writerow(["freq_hz"] + [f"{k}_g" for k in self.srs_g])
            for i, f in enumerate(self.freq_hz):
                w.writerow([f"{f:.9g}"] + [f"{v[i]:.9g}" for v in self.srs_g.values()])

    def plot(self, path: str | Path | None = None):
        """The spectra as a figure (:func:`~lvctrl.plotting._flight.plot_srs`): returned open without a
        ``path`` (a notebook shows it), else written there and the path returned.

        Parameters
        ----------
        path : str or path, optional
            Where the figure is written (None: returned open).

        Returns
        -------
        matplotlib.figure.Figure
            The figure (written to ``path`` and closed when a path is given).
        """
        from ...plotting import plot_srs

        fig = plot_srs(self, path)
        return fig if path is None else Path(path)


#: the axial run metrics the report's lines and the JSON's fields name one by one
