"""Test levels as a specification writes them: straight lines in log-log (:class:`LogLogSpec`),
their envelope of a spectrum, the workmanship minimum, and the random-vibration and shock
specifications of one configuration (:class:`RandomSpec`, :class:`ShockSpec`) that
:func:`lvctrl.studies._specs.specs` derives from the flights (its module notes say how).

>>> WORKMANSHIP.freq_hz.tolist(), round(WORKMANSHIP.grms(), 3)
([20.0, 80.0, 500.0, 2000.0], 6.784)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..flight._launchers import loglog_grms
from ._mpe import tolerance_limit

__all__ = ["LogLogSpec", "envelope", "spec_max", "WORKMANSHIP", "DURATIONS_S", "TEST_MARGIN_DB", "RandomSpec",
           "ShockSpec", "random_spec", "shock_spec", "band_widths", "governs_grid", "governing_bands"]

#: how far above the data (dB) :func:`envelope` lets a straight line run before it breaks it
ENVELOPE_TOLERANCE_DB = 3.0
#: :func:`envelope` breaks its lines further only while it has fewer breakpoints than this
ENVELOPE_MAX_BREAKPOINTS = 8
#: test durations per axis, s (NASA-STD-7001A)
DURATIONS_S = {"acceptance": 60.0, "protoflight": 60.0, "qualification": 120.0}
#: the qualification and protoflight margin over the acceptance level, dB
TEST_MARGIN_DB = 3.0


@dataclass(frozen=True)
class LogLogSpec:
    """A specification of straight lines in log-log: ``level`` (g^2/Hz for a PSD, g for a
    shock spectrum) at the breakpoints ``freq_hz``, log-log linear between them, nothing
    outside them."""

    freq_hz: np.ndarray
    level: np.ndarray
    unit: str = "g^2/Hz"

    def __post_init__(self):
        f, v = np.asarray(self.freq_hz, dtype=float), np.asarray(self.level, dtype=float)
        if f.ndim != 1 or f.shape != v.shape or f.size < 1 or np.any(np.diff(f) <= 0) or np.any(~(v > 0)):
            raise InputError("breakpoints: got frequencies not increasing or levels not positive; allowed: "
                             "increasing frequencies with positive levels")
        object.__setattr__(self, "freq_hz", f)
        object.__setattr__(self, "level", v)

    @property
    def power(self) -> bool:
        """A PSD (a power quantity: 10 log10 dB) rather than an amplitude (20 log10)."""
        return self.unit.endswith("/Hz")

    def at(self, freq_hz) -> np.ndarray:
        """The level at ``freq_hz`` (NaN outside the breakpoints)."""
        f = np.asarray(freq_hz, dtype=float)
        with np.errstate(divide="ignore"):
            y = np.interp(np.log(f), np.log(self.freq_hz), np.log(self.level), left=np.nan, right=np.nan)
        return np.exp(y)

    def slopes_db_oct(self) -> np.ndarray:
        """The slope of each segment, dB per octave."""
        k = 10.0 if self.power else 20.0
        return k * np.log10(self.level[1:] / self.level[:-1]) / np.log2(self.freq_hz[1:] / self.freq_hz[:-1])

    def clipped(self, lo_hz: float, hi_hz: float) -> "LogLogSpec":
        """The specification between ``lo_hz`` and ``hi_hz`` only (new end breakpoints on
        its lines)."""
        lo, hi = max(lo_hz, self.freq_hz[0]), min(hi_hz, self.freq_hz[-1])
        inside = (self.freq_hz > lo) & (self.freq_hz < hi)
        f = np.concatenate([[lo], self.freq_hz[inside], [hi]])
        return LogLogSpec(f, self.at(f), self.unit)

    def scaled_db(self, db: float) -> "LogLogSpec":
        """The same shape ``db`` higher."""
        return LogLogSpec(self.freq_hz, self.level * 10.0 ** (db / (10.0 if self.power else 20.0)), self.unit)

    def grms(self) -> float:
        """The RMS of a PSD specification over its breakpoints (the exact integral of each
        power-law segment)."""
        if not self.power:
            raise InputError("grms: the specification is not a PSD")
        return loglog_grms(self.freq_hz, self.level)

    def rows(self) -> list[list[str]]:
        """The specification as a test engineer writes it: each breakpoint, its level and the
        slope to the next."""
        slopes = list(self.slopes_db_oct()) + [math.nan]
        return [[f"{f:.1f}", f"{v:.4g}", "" if math.isnan(s) else f"{s:+.2f}"]
                for f, v, s in zip(self.freq_hz, self.level, slopes)]


#: NASA-STD-7001A's minimum workmanship random vibration, 20-2000 Hz (6.8 Grms)
WORKMANSHIP = LogLogSpec(np.array([20.0, 80.0, 500.0, 2000.0]), np.array([0.01, 0.04, 0.04, 0.01]))


def _hull_between(x, y, i, j) -> list[int]:
    """Indices of the upper concave hull of points i..j (both kept)."""
    hull = []
    for k in range(i, j + 1):
        while len(hull) >= 2:
            a, b = hull[-2], hull[-1]
            # drop b if it lies on or below the chord a-k
            if (y[b] - y[a]) * (x[k] - x[a]) <= (y[k] - y[a]) * (x[b] - x[a]):
                hull.pop()
            else:
                break
        hull.append(k)
    return hull


def envelope(freq_hz, level, *, unit: str = "g^2/Hz", tolerance_db: float = ENVELOPE_TOLERANCE_DB,
             max_breakpoints: int = ENVELOPE_MAX_BREAKPOINTS) -> LogLogSpec:
    """Straight lines in log-log over the points ``(freq_hz, level)``, never below any of them.

    Starts from their upper concave hull (the fewest lines that cover them) and, while a
    point lies more than ``tolerance_db`` below the lines and fewer than
    ``max_breakpoints`` are used, breaks the lines at the point furthest below (each piece
    the concave hull of its points again); every breakpoint is a data point, so the
    envelope touches the data there and covers it everywhere.

    >>> e = envelope([10.0, 20.0, 40.0], [1.0, 4.0, 1.0])
    >>> e.freq_hz.tolist(), e.level.tolist()
    ([10.0, 20.0, 40.0], [1.0, 4.0, 1.0])
    """
    f, v = np.asarray(freq_hz, dtype=float), np.asarray(level, dtype=float)
    keep = np.isfinite(v) & (v > 0)
    f, v = f[keep], v[keep]
    if f.size < 2:
        raise InputError("level: got fewer than two positive levels; allowed: a spectrum to envelope")
    x, y = np.log(f), np.log(v)
    k = 10.0 if unit.endswith("/Hz") else 20.0
    breaks = _hull_between(x, y, 0, x.size - 1)
    while len(breaks) < max_breakpoints:
        line = np.interp(x, x[breaks], y[breaks])
        below_db = k * (line - y) / math.log(10)
        worst = int(np.argmax(below_db))
        if below_db[worst] <= tolerance_db:
            break
        at = int(np.searchsorted(breaks, worst))
        lo, hi = breaks[at - 1], breaks[at]
        left, right = _hull_between(x, y, lo, worst), _hull_between(x, y, worst, hi)
        breaks = breaks[:at - 1] + left[:-1] + right + breaks[at + 1:]
    return LogLogSpec(f[breaks], v[breaks], unit)


def spec_max(a: LogLogSpec, b: LogLogSpec) -> LogLogSpec:
    """The larger of two specifications at every frequency (over the union of their spans;
    where only one is defined, that one): breakpoints at both's and where they cross."""
    grid = np.union1d(a.freq_hz, b.freq_hz)
    pts = [grid[0]]
    for f1, f2 in zip(grid[:-1], grid[1:]):
        da = a.at([f1, f2]) if a.freq_hz[0] <= f1 and f2 <= a.freq_hz[-1] else None
        db = b.at([f1, f2]) if b.freq_hz[0] <= f1 and f2 <= b.freq_hz[-1] else None
        if da is not None and db is not None:
            s1, s2 = math.log(da[0] / db[0]), math.log(da[1] / db[1])
            if s1 * s2 < 0:  # they cross inside: a breakpoint there
                w = s1 / (s1 - s2)
                pts.append(math.exp(math.log(f1) + w * (math.log(f2) - math.log(f1))))
        pts.append(f2)
    pts = np.array(pts)
    lv = np.fmax(a.at(pts), b.at(pts))
    # a gap between the two spans (neither defined) has no level: the spans must touch
    if np.any(~np.isfinite(lv)):
        raise InputError("spec_max: the two specifications leave a gap between their spans")
    # drop breakpoints on a straight line
    x, y = np.log(pts), np.log(lv)
    keep = [0]
    for i in range(1, x.size - 1):
        j = keep[-1]
        if abs(y[i] - (y[j] + (y[i + 1] - y[j]) * (x[i] - x[j]) / (x[i + 1] - x[j]))) > 1e-12:
            keep.append(i)
    keep.append(x.size - 1)
    return LogLogSpec(pts[keep], lv[keep], a.unit)


def governs_grid() -> np.ndarray:
    """The 2000 frequencies (20-2000 Hz, geometric) a level's governing bands are read on."""
    return np.geomspace(WORKMANSHIP.freq_hz[0], WORKMANSHIP.freq_hz[-1], 2000)


def governing_bands(freq_hz: np.ndarray, mpe_governs: np.ndarray) -> list[tuple[float, float, str]]:
    """``[(f_lo, f_hi, "MPE" | "workmanship")]``: the runs of ``mpe_governs`` (True where the
    MPE sets the level) over ``freq_hz``."""
    out, start = [], 0
    for i in range(1, freq_hz.size + 1):
        if i == freq_hz.size or mpe_governs[i] != mpe_governs[start]:
            out.append((float(freq_hz[start]), float(freq_hz[i - 1]), "MPE" if mpe_governs[start] else "workmanship"))
            start = i
    return out


@dataclass(frozen=True)
class RandomSpec:
    """A random-vibration specification of one configuration (module notes).

    Attributes
    ----------
    design : str
        The configuration's name.
    bands_hz : numpy.ndarray
        The 1/3-octave band centres the flights resolve (Hz), from the lowest the records give:
        every mode of the model lies in them.
    mpe_g2_hz : numpy.ndarray
        The MPE (P95/50 over the flights) in each of those bands, g^2/Hz.
    envelope : LogLogSpec
        The MPE's straight-line envelope over the bands of the test range (from 20 Hz).
    acceptance, qualification, protoflight : LogLogSpec
        The test levels, 20-2000 Hz: the envelope but nowhere below the workmanship minimum;
        qualification and protoflight 3 dB above it.
    resolved_to_hz : float
        The top of the bands the flights resolve (the records' Nyquist frequency), Hz.
    flights : int
        The flights the MPE is from.
    flight_rms_g : float
        The P95/50 of the flights' RMS of the continuous signal (g): what the MPE's bands
        integrate to when they hold the flight's whole spectrum.
    held_noise_hz : float or None
        Above this (Hz) the environment's noise is its hold's images (the thesis's noise is
        held at 400 Hz): part of the model, not of a launcher's measured spectrum.
    margin_db : float
        Qualification's and protoflight's margin over acceptance, dB.
    """

    design: str
    bands_hz: np.ndarray
    mpe_g2_hz: np.ndarray
    envelope: LogLogSpec
    acceptance: LogLogSpec
    qualification: LogLogSpec
    protoflight: LogLogSpec
    resolved_to_hz: float
    flights: int
    flight_rms_g: float = math.nan
    held_noise_hz: float | None = None
    margin_db: float = TEST_MARGIN_DB

    def grms(self) -> dict:
        """The Grms of the MPE envelope and of each test level.

        Returns
        -------
        dict
            Level name (``envelope``, ``acceptance``, ...) -> its Grms, g.
        """
        return {"mpe_envelope": self.envelope.grms(), "acceptance": self.acceptance.grms(),
                "qualification": self.qualification.grms(), "protoflight": self.protoflight.grms()}

    def mpe_grms(self, lo_hz: float = 0.0, hi_hz: float = math.inf) -> float:
        """The MPE's Grms over its bands that lie in ``lo_hz``-``hi_hz`` (default all of them:
        every mode of the model), the sum of each band's level times its width.

        Parameters
        ----------
        lo_hz : float
            The lowest band centre counted, Hz.
        hi_hz : float
            The highest, Hz.

        Returns
        -------
        float
            The Grms, g.
        """
        lo_edge, hi_edge = self.bands_hz * 2 ** (-1 / 6), self.bands_hz * 2 ** (1 / 6)
        sel = (lo_edge >= lo_hz * (1 - 1e-9)) & (hi_edge <= hi_hz * (1 + 1e-9))
        return float(np.sqrt(np.sum(band_widths(self.bands_hz[sel]) * self.mpe_g2_hz[sel])))

    def governs(self) -> list[tuple[float, float, str]]:
        """Where the MPE envelope and where the workmanship minimum sets the levels:
        ``[(f_lo, f_hi, "MPE" | "workmanship")]`` over 20-2000 Hz, from 2000 points.  The same
        for every level: qualification and protoflight raise both by the one margin.

        Returns
        -------
        list of (float, float, str)
            Each frequency range, Hz, and what sets the level there.
        """
        f = governs_grid()
        mpe = self.envelope.at(f)
        return governing_bands(f, np.where(np.isfinite(mpe), mpe, 0.0) > WORKMANSHIP.at(f) * (1 + 1e-12))

    def governs_text(self) -> str:
        """:meth:`governs` as words.

        Returns
        -------
        str
            One line.
        """
        parts = self.governs()
        if len(parts) == 1:
            who = "the MPE envelope" if parts[0][2] == "MPE" else "the workmanship minimum"
            return f"{who} governs at every frequency"
        mpe = [f"{a:.0f}-{b:.0f} Hz" for a, b, w in parts if w == "MPE"]
        return "the MPE envelope governs in " + ", ".join(mpe) + ", the workmanship minimum elsewhere"

    def level_grms(self, level: str) -> dict:
        """``level``'s Grms beside the two things it is the larger of: the MPE envelope (+ the
        margin) and the workmanship minimum (+ the margin), each over 20-2000 Hz.

        Parameters
        ----------
        level : str
            ``acceptance``, ``qualification`` or ``protoflight``.

        Returns
        -------
        dict
            The level's Grms and those of the envelope (+ margin) and of the workmanship minimum, g.
        """
        margin = 0.0 if level == "acceptance" else self.margin_db
        env = self.envelope.clipped(WORKMANSHIP.freq_hz[0], WORKMANSHIP.freq_hz[-1])
        return {"level": getattr(self, level).grms(), "mpe": env.scaled_db(margin).grms(),
                "workmanship": WORKMANSHIP.scaled_db(margin).grms()}


def random_spec(design: str, bands_hz, mpe_g2_hz, flights: int, *, resolved_to_hz: float,
                margin_db: float = TEST_MARGIN_DB, flight_rms_g: float = math.nan,
                held_noise_hz: float | None = None) -> RandomSpec:
    """:class:`RandomSpec` from a P95/50 band spectrum (g^2/Hz per 1/3-octave band): the
    bands of the standard's range (from 20 Hz) whose upper edge the flights resolve
    (``resolved_to_hz``) are enveloped; above, the workmanship minimum governs.  Every band is
    kept (``bands_hz``, ``mpe_g2_hz``): those below 20 Hz carry the launcher's low modes, the
    sine and transient environment's, and the MPE's Grms is over all of them."""
    bands, mpe = np.asarray(bands_hz, dtype=float), np.asarray(mpe_g2_hz, dtype=float)
    inside = bands * 2 ** (1 / 6) <= resolved_to_hz * (1 + 1e-9)
    bands, mpe = bands[inside], mpe[inside]
    use = bands >= WORKMANSHIP.freq_hz[0] * 2 ** (-1 / 6)
    if np.count_nonzero(use) < 2:
        raise InputError(f"bands_hz: got {np.count_nonzero(use)} bands from 20 Hz to {resolved_to_hz:g} Hz; "
                         "allowed: at least two (a spectrum to envelope)")
    env = envelope(bands[use], mpe[use])
    acc = spec_max(env.clipped(WORKMANSHIP.freq_hz[0], WORKMANSHIP.freq_hz[-1]), WORKMANSHIP)
    return RandomSpec(design, bands, mpe, env, acc, acc.scaled_db(margin_db), acc.scaled_db(margin_db),
                      float(resolved_to_hz), flights, float(flight_rms_g), held_noise_hz, float(margin_db))


@dataclass(frozen=True)
class ShockSpec:
    """A shock specification of one configuration: the flights' P95/50 SRS plus the margin,
    enveloped, and its sine equivalent.

    Attributes
    ----------
    design : str
        The configuration's name.
    window_s : (float, float)
        The window the SRS are taken over, s of flight.
    q : float
        The oscillators' quality factor.
    freq_hz : numpy.ndarray
        Their natural frequencies, Hz.
    p95_50_g : numpy.ndarray
        The flights' P95/50 SRS, g.
    margin_db : float
        The margin added, dB.
    spec : LogLogSpec
        The enveloped specification.
    flights : int
        The flights it is from.
    """

    design: str
    window_s: tuple
    q: float
    freq_hz: np.ndarray
    p95_50_g: np.ndarray
    margin_db: float
    spec: LogLogSpec
    flights: int

    @property
    def sine_equivalent(self) -> LogLogSpec:
        """``SRS / Q`` of the specification (``pyyeti.srs.srs(..., eqsine=True)``), g."""
        return LogLogSpec(self.spec.freq_hz, self.spec.level / self.q, "g")


def shock_spec(design: str, window_s, q: float, freq_hz, seeds_g, *, margin_db: float = 3.0,
               p: float = 0.95, confidence: float = 0.5) -> ShockSpec:
    """:class:`ShockSpec` from every flight's SRS (flights x frequencies, g)."""
    lim = tolerance_limit(np.asarray(seeds_g, dtype=float), p, confidence)
    spec = envelope(freq_hz, lim * 10.0 ** (margin_db / 20.0), unit="g")
    return ShockSpec(design, tuple(window_s), float(q), np.asarray(freq_hz, dtype=float), lim, float(margin_db),
                     spec, int(np.shape(seeds_g)[0]))


def band_widths(centres_hz) -> np.ndarray:
    """The widths of 1/3-octave bands about their centres (base 2)."""
    c = np.asarray(centres_hz, dtype=float)
    return c * (2 ** (1 / 6) - 2 ** (-1 / 6))
