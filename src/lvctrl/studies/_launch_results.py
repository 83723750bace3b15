"""What :func:`lvctrl.studies._launch.launch` finds: per environment and axis the input and the
isolated payload's response (:class:`RandomResponse`, :class:`SineResponse`,
:class:`ShockResponse`), each quasi-static load case (:class:`StaticCase`), and the whole
(:class:`LaunchResult`, with its report, JSON, CSV and figures); the reduction per band
(:func:`band_reduction`).

>>> band_reduction([10.0, 20.0, 60.0, 80.0], [1.0, 1.0, 1.0, 1.0], [4.0, 4.0, 1.0, 1.0], power=True)[0]["ratio"]
0.5
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .._provenance import Provenance
from ..design._interface import HARD_MOUNT

__all__ = ["LaunchResult", "RandomResponse", "SineResponse", "ShockResponse", "StaticCase", "band_reduction",
           "REDUCTION_BANDS_HZ"]

#: the bands a reduction is given in (Hz)
REDUCTION_BANDS_HZ = ((10.0, 50.0), (50.0, 100.0), (100.0, math.inf))


def _ratio(response, reference, *, power: bool) -> np.ndarray:
    out = np.full(np.shape(reference), np.nan)
    np.divide(response, reference, out=out, where=np.asarray(reference) > 0)
    return np.sqrt(out) if power else out


def band_reduction(freq_hz, response, reference, *, power: bool) -> list[dict]:
    """Per :data:`REDUCTION_BANDS_HZ`: the response over the reference (a power's ratio is taken as
    the RMS ratio) where both are given, as a ratio and in dB (negative: reduced)."""
    f = np.asarray(freq_hz, dtype=float)
    response, reference = np.asarray(response, dtype=float), np.asarray(reference, dtype=float)
    out = []
    for lo, hi in REDUCTION_BANDS_HZ:
        sel = (f >= lo) & (f < hi)
        if np.count_nonzero(sel) < 2 and not (np.count_nonzero(sel) == 1 and not power):
            continue
        if power:
            num, den = np.trapezoid(response[sel], f[sel]), np.trapezoid(reference[sel], f[sel])
            ratio = math.sqrt(num / den) if den > 0 else math.nan
        else:
            ratio = float(np.max(response[sel]) / np.max(reference[sel])) if np.max(reference[sel]) > 0 else math.nan
        out.append({"band_hz": (lo, hi), "ratio": ratio, "db": 20 * math.log10(ratio) if ratio > 0 else math.nan})
    return out


@dataclass(frozen=True)
class RandomResponse:
    """One axis's random vibration: the input MPE and the isolated response, exact and flown.

    Attributes
    ----------
    axis : str
    freq_hz : numpy.ndarray
        The frequency grid, Hz.
    input_psd_g2_hz, response_psd_g2_hz : numpy.ndarray
        The MPE and the payload's response PSD, g^2/Hz (exactly ``|T|^2 S``).
    input_grms : float
        The MPE's Grms.
    exact_grms : dict
        ``payload``, ``sub``, ``cg`` (where the payload has them) Grms, exact.
    exact_force_rms_n, exact_stroke_rms_m : float
        The actuator's vibration force and the stroke, RMS, exact.
    flown : dict
        Over the seeds' synthesised histories, the P95/50 of each flight's ``payload_grms``,
        ``force_rms_n``, ``stroke_rms_m`` and their peaks ``stroke_peak_m``, ``force_peak_n``.
    per_seed : dict
        The same, each seed's (arrays over the seeds), and its input history's ``input_grms``.
    mpe_breakpoints : tuple
        The MPE's ``(freq_hz, psd_g2_hz)`` breakpoints, as the launcher file gives them.
    seeds : int
    reduction : list of dict
        :func:`band_reduction` of the payload against the input.
    """

    axis: str
    freq_hz: np.ndarray = field(repr=False)
    input_psd_g2_hz: np.ndarray = field(repr=False)
    response_psd_g2_hz: np.ndarray = field(repr=False)
    input_grms: float
    exact_grms: dict
    exact_force_rms_n: float
    exact_stroke_rms_m: float
    flown: dict
    seeds: int
    reduction: list
    per_seed: dict = field(default_factory=dict, repr=False)
    mpe_breakpoints: tuple = ()

    @property
    def transmissibility(self) -> np.ndarray:
        """:math:`|T| = \\sqrt{S_{out}/S_{in}}` on :attr:`freq_hz` (NaN where the MPE is zero)."""
        return _ratio(self.response_psd_g2_hz, self.input_psd_g2_hz, power=True)


@dataclass(frozen=True)
class SineResponse:
    """One axis's sine environment: the steady state at every frequency, the swept sine's peak
    envelope, and the test's notched input.

    Attributes
    ----------
    axis : str
    freq_hz, input_g : numpy.ndarray
        The grid (Hz) and the sine MPE on it (g).
    response_g, cg_g, stroke_m : numpy.ndarray
        The payload's and its CG's steady-state amplitude (g) and the stroke (m) under the MPE.
    notched_input_g, notched_response_g : numpy.ndarray
        The test's input, notched where the CG would pass ``limit_g``, and the payload's
        response to it (g).
    notch_depth_db : float
        The deepest notch (0: none).
    limit_g : float or None
        The CG's design load factor the notch keeps to (None: no design load factors).
    sweep_freq_hz, sweep_peak_g : numpy.ndarray
        A swept sine of the MPE at ``oct_per_min``: its largest payload response in every 1/24
        octave (empty: not flown).
    reduction : list of dict
        The payload's peak over the input's per band (:func:`band_reduction`).
    """

    axis: str
    freq_hz: np.ndarray = field(repr=False)
    input_g: np.ndarray = field(repr=False)
    response_g: np.ndarray = field(repr=False)
    cg_g: np.ndarray = field(repr=False)
    stroke_m: np.ndarray = field(repr=False)
    notched_input_g: np.ndarray = field(repr=False)
    notched_response_g: np.ndarray = field(repr=False)
    notch_depth_db: float
    limit_g: float | None
    sweep_freq_hz: np.ndarray = field(repr=False)
    sweep_peak_g: np.ndarray = field(repr=False)
    oct_per_min: float
    reduction: list

    @property
    def transmissibility(self) -> np.ndarray:
        """:math:`|T|`, the steady-state response over the sine MPE on :attr:`freq_hz` (NaN where
        the MPE is zero)."""
        return _ratio(self.response_g, self.input_g, power=False)

    @property
    def peak_g(self) -> float:
        """The largest steady-state response over the band, g."""
        return float(np.max(self.response_g))

    @property
    def sweep_max_g(self) -> float:
        """The swept sine's largest response, g."""
        return float(np.max(self.sweep_peak_g)) if self.sweep_peak_g.size else math.nan


@dataclass(frozen=True)
class ShockResponse:
    """One axis's shock: the synthesised input's SRS against the table and the payload's SRS."""

    axis: str
    freq_hz: np.ndarray = field(repr=False)
    target_g: np.ndarray = field(repr=False)
    input_srs_g: np.ndarray = field(repr=False)
    response_srs_g: np.ndarray = field(repr=False)
    band_hz: tuple
    q: float
    stroke_peak_m: float
    force_peak_n: float
    reduction: list


@dataclass(frozen=True)
class StaticCase:
    """One quasi-static load case: the isolator's static sag and force, the rattle space left.

    ``axial_g`` is the case's static load factor with its dynamic part added in its direction,
    positive in compression; ``sag_m`` the isolator's stroke (negative: squeezed); ``spring_n``
    and ``actuator_n`` what the spring and the actuator carry of ``mass x axial_g x g``;
    ``rocking_rad`` the payload's tilt under ``lateral_g``; ``rattle_left_m`` the stop less the
    sag and the largest dynamic stroke; ``cg_load_factor_g`` the CG's axial load factor (its
    magnitude).
    """

    name: str
    axial_g: float
    lateral_g: float
    sag_m: float
    spring_n: float
    actuator_n: float
    rocking_rad: float
    rattle_left_m: float
    cg_load_factor_g: float


@dataclass(frozen=True, eq=False)
class LaunchResult:
    """What :func:`lvctrl.studies._launch.launch` found (module notes).

    Attributes
    ----------
    design, launcher : str
    random, sine, shock : dict of str to RandomResponse, SineResponse, ShockResponse
        By axis (those the launcher file gives).
    static : tuple of StaticCase
    loads_source : str
        Where the design load factors the sine notching and the static cases used come from.
    fundamentals_hz : dict
        ``axial``, ``lateral``: the isolated system's, and ``required_axial``,
        ``required_lateral`` (the launcher's, or None), ``gnc_floor``.
    stop_m : float
        The isolator's travel to its stops.
    dynamic_stroke_m : float
        The largest dynamic stroke over the environments (random 3-sigma, the sine's peak, the
        shock's).
    dynamic_by : str
        Which environment sets :attr:`dynamic_stroke_m`.
    mass_kg : float
        The payload's mass on the isolator.
    launcher_title, launcher_source, launcher_sha256 : str
        What the launcher is, its file, and its numbers' hash
        (:func:`lvctrl._provenance.content_hash`).
    rules : TestRules or None
        The launcher file's test rules.
    provenance : Provenance
    notes : tuple of str
        What the launcher file does not give, and what the model does not cover.
    """

    design: str
    launcher: str
    random: dict
    sine: dict
    shock: dict
    static: tuple
    loads_source: str
    fundamentals_hz: dict
    stop_m: float
    dynamic_stroke_m: float
    dynamic_by: str
    mass_kg: float
    launcher_title: str
    launcher_source: str
    launcher_sha256: str
    rules: object = None
    provenance: Provenance | None = None
    notes: tuple = ()

    @property
    def isolated(self) -> bool:
        """The payload sits on an isolator (False: hard-mounted)."""
        return self.design != HARD_MOUNT

    def report(self) -> str:
        """The text ``lvctrl launch`` prints.

        Returns
        -------
        str
            Several lines.
        """
        from ._launch_report import launch_report

        return launch_report(self)

    def summary(self) -> dict:
        """The JSON fields.

        Returns
        -------
        dict
            The fields as JSON values (units in the names).
        """
        from ._launch_report import launch_summary

        return launch_summary(self)

    def to_json(self, path) -> None:
        """Write :meth:`summary` as JSON, whole or not at all.

        Parameters
        ----------
        path : str or path
            Where the JSON is written.
        """
        import json

        from .._outputs import atomic_open, finite_or_none

        with atomic_open(path, "w") as fh:
            fh.write(json.dumps(finite_or_none(self.summary()), indent=2, allow_nan=False) + "\n")

    def to_csv(self, path) -> None:
        """One row per environment, axis and frequency: input and response, after a first ``#``
        line naming what made them.

        Parameters
        ----------
        path : str or path
            Where the CSV is written (through a temporary file renamed into place).
        """
        from ._launch_report import write_launch_csv

        write_launch_csv(self, path)

    def plot(self, directory=None) -> dict:
        """The input beside the isolated response, per environment (PSD, sine, SRS).

        Parameters
        ----------
        directory : str or path, optional
            Where the figures are written as PNG files (None: returned open).

        Returns
        -------
        dict
            Figure name -> matplotlib figure (or the path written).
        """
        from ..plotting import launch_figures

        return launch_figures(self, directory)
