r"""Maximum predicted environments over many flights: the P95/50 level (issue 14).

A launch-vibration environment is signed off as a statistical limit over flights, not as
a mean: NASA-HDBK-7005 and NASA-STD-7001 take the level that at least a fraction ``p``
of flights stay below, estimated with a confidence ``gamma`` from N flights, assuming
the levels log-normal (the spread of vibration spectra over flights is).  With
:math:`y_i = \log_{10} x_i` (sample mean :math:`\bar y`, standard deviation :math:`s`)
the one-sided normal tolerance limit is

.. math:: \mathrm{P}p/\gamma = 10^{\bar y + k s}, \qquad
          k = \frac{t'_{\gamma}(N - 1, z_p \sqrt N)}{\sqrt N},

:math:`t'_\gamma(\nu, \delta)` the :math:`\gamma` quantile of the noncentral t
distribution and :math:`z_p` the standard normal :math:`p` quantile: the limit lies
above the true :math:`p` quantile in a fraction :math:`\gamma` of N-flight sets
(``tests/test_loads.py`` checks that coverage on 2000 synthetic sets).  P95/50 is the
MPE of NASA-STD-7001; P95/90 and P97.7/50 (:math:`\bar y + 2 s`) are also in use.

:func:`environment_limit` applies it per 1/3-octave band to each flight's band PSD
levels and maximax band levels (:func:`lvctrl.sim._metrics.metrics.band_spectra`) and to the
RMS; :func:`lvctrl.studies._compare.compare` with ``mpe=True`` flies the flights (design
and baseline, on the batched path) and attaches the limits to its rows.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._outputs import csv_rows
from ..errors import InputError
from ..sim._metrics.metrics import LATERAL_SPECTRA, SPECTRA_COMPONENTS
from ._runs import format_rows

__all__ = ["tolerance_factor", "tolerance_limit", "tolerance_floor", "EnvironmentLimit", "environment_limit",
           "format_mpe", "write_mpe_csv"]


@functools.lru_cache(maxsize=64)
def tolerance_factor(n: int, p: float = 0.95, confidence: float = 0.5) -> float:
    """The one-sided normal tolerance factor ``k`` for ``n`` samples (module notes).

    It is the ``confidence`` quantile of the noncentral t distribution with ``n - 1`` degrees
    of freedom and noncentrality ``z_p sqrt(n)``, over ``sqrt(n)``: ``scipy.special.nctdtrit``
    and ``ndtri``, the functions ``scipy.stats.nct.ppf`` and ``norm.ppf`` evaluate (the same
    numbers, ``tests/test_loads.py``), without importing ``scipy.stats`` (0.74 s a process).

    >>> round(tolerance_factor(10), 4)  # P95/50 of 10 flights
    1.7016
    """
    from scipy import special

    from .._validation import require

    require(isinstance(n, (int, np.integer)) and n >= 2, "n", n, "an integer >= 2 (flights)")
    require(0.0 < p < 1.0, "p", p, "0 < p < 1")
    require(0.0 < confidence < 1.0, "confidence", confidence, "0 < confidence < 1")
    return float(special.nctdtrit(n - 1, special.ndtri(p) * np.sqrt(n), confidence) / np.sqrt(n))


def tolerance_limit(values, p: float = 0.95, confidence: float = 0.5, axis: int = 0) -> np.ndarray:
    """The log-normal P``p``/``confidence`` level of positive ``values`` over ``axis``
    (the flights): ``10 ** (mean + k std)`` of their base-10 logarithms.

    Parameters
    ----------
    values : array_like
        Positive levels (g, N, ...), one per flight along ``axis``.
    p : float
        The probability level (0.95: P95).
    confidence : float
        The confidence (0.5: /50).
    axis : int
        The flights' axis.

    Returns
    -------
    numpy.ndarray
        The level, in ``values``' unit (a scalar array for one-dimensional ``values``).
    """
    v = np.asarray(values, dtype=float)
    if np.any(~(v > 0)):
        raise InputError("values: got a level <= 0 or NaN; allowed: positive levels (a log-normal limit)")
    y = np.log10(v)
    n = v.shape[axis]
    k = tolerance_factor(int(n), p, confidence)
    return 10.0 ** (y.mean(axis=axis) + k * y.std(axis=axis, ddof=1))


def tolerance_floor(lower, p: float = 0.95, confidence: float = 0.5) -> float:
    r"""The least :func:`tolerance_limit` of N levels, each at least its ``lower`` (> 0):
    what the P``p``/``confidence`` level of flights not yet flown to the end can still come
    down to (a search abandons a candidate on it).

    The limit is not monotone in each level (raising the lowest one narrows the spread), so
    this is the minimum of the convex :math:`f(y) = ar y + k s` over the box
    :math:`y_i \ge a_i = \log_{10}` ``lower``:sub:`i`.  At the minimum the levels above their
    bound share one value :math:`c` (the stationarity condition is the same for each), and
    :math:`c \le` every bound it is not raised to: :math:`y = \max(a, c)`.  With the lowest
    :math:`j` bounds raised to :math:`c \in [a_{(j)}, a_{(j+1)}]` (the other :math:`m = N - j`
    summing to :math:`S`, their squares to :math:`Q`), :math:`f' = 0` is
    :math:`(N - 1)\,SS(c) = k^2 (S - m c)^2` with :math:`S - m c \ge 0`, a quadratic in
    :math:`c`; the minimum is the least :math:`f` over those roots and the intervals' ends.

    >>> lo = [0.20, 0.21, 0.22, 0.30]
    >>> bool(tolerance_floor(lo) <= tolerance_limit(lo))        # the bounds themselves are allowed
    True
    >>> round(float(tolerance_floor([0.2, 0.2, 0.2])), 6)       # no spread: the common level
    0.2
    """
    v = np.asarray(lower, dtype=float).ravel()
    if np.any(~(v > 0)):
        raise InputError("lower: got a level <= 0 or NaN; allowed: positive levels (a log-normal limit)")
    n = v.size
    k = tolerance_factor(int(n), p, confidence)
    a = np.sort(np.log10(v))
    shift = float(a.mean())  # f(y + t) = f(y) + t: the sums below on centred values
    a = a - shift

    def f(c: float) -> float:
        y = np.maximum(a, c)
        return float(y.mean() + k * y.std(ddof=1))

    best = f(a[0])
    for j in range(1, n):
        rest, m = a[j:], n - j
        s1, s2 = float(rest.sum()), float(rest @ rest)
        qa = (n - 1) * j * m / n - k * k * m * m
        qb = -2.0 * (n - 1) * j * s1 / n + 2.0 * k * k * m * s1
        qc = (n - 1) * (s2 - s1 * s1 / n) - k * k * s1 * s1
        roots = [-qc / qb] if qa == 0.0 and qb != 0.0 else []
        disc = qb * qb - 4.0 * qa * qc
        if qa != 0.0 and disc >= 0.0:
            roots = [(-qb + sgn * np.sqrt(disc)) / (2.0 * qa) for sgn in (1.0, -1.0)]
        for c in [a[j]] + [r for r in roots if a[j - 1] <= r <= a[j] and s1 - m * r >= 0.0]:
            best = min(best, f(c))
    return float(10.0 ** (best + shift))


@dataclass(frozen=True)
class EnvironmentLimit:
    """The P``p``/``confidence`` environment of one design over ``flights`` flights.

    ``rms_g``: per component the limit of the flights' RMS (g); ``band_g2_hz`` and
    ``maximax_g2_hz``: per component the limit in each 1/3-octave band of ``bands_hz`` of
    the flights' band PSD levels and of their maximax PSD levels (g^2/Hz).  The components:
    ``payload`` and ``sub`` (axial), and ``payload_lateral`` when every flight flew its
    lateral axis (the payload's lateral acceleration).
    """

    design: str
    flights: int
    span_s: tuple
    p: float
    confidence: float
    bands_hz: np.ndarray = field(repr=False)
    rms_g: dict = field(repr=False)
    band_g2_hz: dict = field(repr=False)
    maximax_g2_hz: dict = field(repr=False)
    #: the limit in each band of the isolator's interface force PSD, N^2/Hz
    #: (:func:`lvctrl.sim._metrics.metrics.interface_masses`; None where it is not recorded)
    interface_n2_hz: np.ndarray | None = field(default=None, repr=False)
    #: what made it (:class:`lvctrl._provenance.Provenance`: the design, the vehicle, the seeds ...)
    provenance: object = field(default=None, repr=False)

    @property
    def label(self) -> str:
        """``P95/50`` and the like."""
        return f"P{100 * self.p:g}/{100 * self.confidence:g}"

    def plot(self, path: str | Path | None = None, *, beside: list | None = None):
        """The band limits as a figure (:func:`~lvctrl.plotting._studies.plot_mpe`), with the limits in
        ``beside`` (e.g. the baseline's); returned open without a ``path``."""
        from ..plotting import plot_mpe

        return plot_mpe([self] + list(beside or ()), path)


def environment_limit(design: str, flights: list[dict], span_s, p: float = 0.95,
                      confidence: float = 0.5) -> EnvironmentLimit:
    """:class:`EnvironmentLimit` of a design's flights (each a run's metrics with its
    :func:`~lvctrl.sim._metrics.metrics.band_spectra`); a flight that diverged is left out (and
    with fewer than two left there is no limit: a ``ValueError``)."""
    ok = [f for f in flights if not f.get("diverged") and f"{SPECTRA_COMPONENTS[0]}_band_g2_hz" in f]
    if len(ok) < 2:
        raise InputError(f"design {design!r}: {len(ok)} flights did not diverge; allowed: at least 2 "
                         "for an environment limit (--seeds)")
    lim = {"rms_g": {}, "band_g2_hz": {}, "maximax_g2_hz": {}}
    lateral = tuple(c for c in LATERAL_SPECTRA if all(f"{c}_band_g2_hz" in f for f in ok))
    for c in SPECTRA_COMPONENTS + lateral:
        lim["rms_g"][c] = float(tolerance_limit([f[f"{c}_rms_g"] for f in ok], p, confidence))
        lim["band_g2_hz"][c] = tolerance_limit([f[f"{c}_band_g2_hz"] for f in ok], p, confidence)
        lim["maximax_g2_hz"][c] = tolerance_limit([f[f"{c}_maximax_g2_hz"] for f in ok], p, confidence)
    if all("interface_band_n2_hz" in f for f in ok):
        lim["interface_n2_hz"] = tolerance_limit([f["interface_band_n2_hz"] for f in ok], p, confidence)
    return EnvironmentLimit(design=design, flights=len(ok), span_s=tuple(span_s), p=p,
                            confidence=confidence, bands_hz=np.asarray(ok[0]["bands_hz"], dtype=float), **lim)


def format_mpe(limits: list[EnvironmentLimit], component: str = "payload", markdown: bool = False) -> str:
    """A table: one row per 1/3-octave band, the band and maximax limits (g^2/Hz) of each
    design (the first the baseline, as :func:`~lvctrl.studies._compare.compare` orders them),
    and the RMS limit (g) in the last row."""
    head = ["band Hz"] + [f"{e.design} {kind}" for e in limits for kind in ("PSD", "maximax")]
    rows = []
    for i, fc in enumerate(limits[0].bands_hz):
        rows.append([f"{fc:.1f}"] + [f"{v[component][i]:.3e}" for e in limits
                                      for v in (e.band_g2_hz, e.maximax_g2_hz)])
    rows.append(["RMS g"] + [x for e in limits for x in (f"{e.rms_g[component]:.4f}", "")])
    title = (f"# {limits[0].label} {component} environment over {limits[0].flights} flights, "
             f"{limits[0].span_s[0]:g}-{limits[0].span_s[1]:g} s (g^2/Hz; log-normal tolerance limit)")
    if markdown:
        lines = format_rows(head, rows, markdown=True)
    else:
        widths = [max(len(h), 10) for h in head]
        lines = ["  ".join(h.rjust(w) for h, w in zip(head, widths))]
        lines += ["  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in rows]
    return "\n".join([title] + lines)


def write_mpe_csv(limits: list[EnvironmentLimit], path: str | Path) -> None:
    """One row per design, component and band: the band and maximax limits (g^2/Hz), and what
    made each (the design's content hash, the vehicle's, lvctrl's version)."""

    with csv_rows(path) as w:
        w.writerow(["design", "component", "band_hz", "limit", "flights", "psd_g2_hz", "maximax_g2_hz", "rms_g",
                    "design_sha256", "vehicle", "vehicle_sha256", "lvctrl_version"])
        for e in limits:
            made = e.provenance.columns() if e.provenance is not None else dict.fromkeys(range(4), "")
            for c in e.band_g2_hz:
                for i, fc in enumerate(e.bands_hz):
                    w.writerow([e.design, c, f"{fc:.6g}", e.label, e.flights, f"{e.band_g2_hz[c][i]:.9g}",
                                f"{e.maximax_g2_hz[c][i]:.9g}", f"{e.rms_g[c]:.9g}", *made.values()])
