"""A comparison of designs and its tools: :class:`Comparison` (a list of
:class:`ComparisonRow`, what :func:`lvctrl.compare <lvctrl.studies._compare.compare>` returns)
with :meth:`~Comparison.summary` (the table), :meth:`~Comparison.to_csv`,
:meth:`~Comparison.to_pandas` and :meth:`~Comparison.plot`, as python-control's
``TimeResponseList`` carries its ``plot``.

>>> sorted(n for n in dir(Comparison) if not n.startswith("_") and n not in dir(list))
['plot', 'provenance_lines', 'records', 'schedule_report', 'summary', 'to_csv', 'to_pandas']
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path

from .._outputs import csv_rows, number
from .._provenance import SHORT_HASH, Provenance
from ..sim._loops.lateral import FloorCheck
from ..sim._metrics.metrics import RUN_METRICS, change_key
from ._mpe import EnvironmentLimit
from ._runs import format_rows

__all__ = ["Comparison", "ComparisonRow", "csv_columns", "SCHEDULE_METRICS"]

#: what a scheduled design is compared with its fixed twin on
SCHEDULE_METRICS = ("payload_rms_g", "sub_rms_g", "actuator_rms_n")


def _metric_columns(axis: str) -> list[str]:
    cols = []
    for m in RUN_METRICS:
        if m.axis == axis:
            cols.append(m.name)
            if m.paired:
                cols += [change_key(m, "baseline"), change_key(m, "passive")]
    return cols


def _stat_columns(axis: str) -> list[str]:
    return [c for name in _metric_columns(axis) for c in (name, f"{name}_ci95")]


def csv_columns() -> tuple:
    """Columns of ``lvctrl compare --csv`` (the run metrics of
    :data:`~lvctrl.sim._metrics.metrics.RUN_METRICS` as it is now)."""
    return tuple(
        ["design", "controller", "isolator_hz", "seeds"] + _stat_columns("axial")
        + ["verdict", "frozen_unstable_from_s", "diverged_runs"] + _stat_columns("lateral")
        + ["envelope_m", "envelope_ok", "axial_isolator_min_hz", "lateral_isolator_min_hz",
           "gnc_floor_hz", "floor_ok", "span_s", "design_sha256", "vehicle", "vehicle_sha256", "lvctrl_version"])


@dataclass(frozen=True)
class ComparisonRow:
    """One design's line of the comparison: a :class:`~lvctrl.studies._runs.Statistic` per run metric.

    ``stats`` maps every metric name of :data:`~lvctrl.sim._metrics.metrics.RUN_METRICS`
    (lateral ones only with the lateral model) and, for paired metrics, their
    :func:`~lvctrl.sim._metrics.metrics.change_key` s to a statistic over the seeds; each shipped
    metric is an attribute too (``row.payload_rms_g`` is ``row.stats["payload_rms_g"]``, a
    :class:`~lvctrl.studies._runs.Statistic` in the unit its name ends with); one registered
    later (:func:`~lvctrl.sim._metrics.metrics.register_metric`) is in ``stats`` only.

    Attributes
    ----------
    design : str
        The design's name.
    controller : str
        Its controller's type (and the lateral one's).
    isolator_hz : float
        Its isolator's frequency, Hz.
    n_seeds : int
        The noise seeds flown (0 .. n_seeds-1).
    stats : dict
        Metric (or change) name -> :class:`~lvctrl.studies._runs.Statistic` over the seeds.
    envelope_m : float or None
        The fairing envelope, m (with the lateral model).
    envelope_ok : bool or None
        Whether every seed's payload-top displacement stayed inside it.
    floor : FloorCheck or None
        The isolator modes against the GN&C floor (with the lateral model).
    diverged_runs : int
        How many seeds' flights diverged.
    baseline_mpe : EnvironmentLimit or None
        With ``compare(mpe=True)``: the baseline's environment limits (``mpe`` the design's).
    baseline_srs : SeedSpectra or None
        With ``compare(srs_window=...)``: the baseline's shock spectra (``srs`` the design's).
    vs_fixed : dict or None
        A gain-scheduled design's changes (%) against its fixed twin (``fixed_twin``), seed by
        seed: Statistics of the payload and sub-component RMS and the force RMS.
    """

    design: str
    controller: str
    isolator_hz: float
    n_seeds: int
    stats: dict = field(repr=False)
    #: over the seeds (:func:`~lvctrl.studies._compare.seed_verdict`): ``stable``, or each finding's code with how many
    #: seeds have it, e.g. ``UNSTABLE 4/4 from 81.5 s, SATURATED 1/4``
    verdict: str = "stable"
    #: the first instant the frozen loop (axial or lateral) is unstable on the span (None: never)
    frozen_unstable_from_s: float | None = None
    diverged_runs: int = 0
    envelope_m: float | None = None
    envelope_ok: bool | None = None
    floor: FloorCheck | None = None
    #: with ``compare(mpe=True)``: the design's and the baseline's environment limits
    mpe: EnvironmentLimit | None = None
    baseline_mpe: EnvironmentLimit | None = None
    #: with ``compare(srs_window=...)``: the design's and the baseline's shock spectra
    #: (``SeedSpectra``)
    srs: object = None
    baseline_srs: object = None
    #: a gain-scheduled design beside its fixed twin in the same comparison (the same
    #: design without the schedule): the twin's name and the changes (%) against it, seed
    #: by seed, of the payload and sub-component RMS and the force RMS (Statistics)
    fixed_twin: str | None = None
    vs_fixed: dict | None = None
    #: what made the row: the design and the vehicle by name and content hash, lvctrl's
    #: version, the seeds, the span, the engine options (:class:`lvctrl._provenance.Provenance`)
    provenance: Provenance | None = None

    @property
    def lateral(self) -> bool:
        return self.floor is not None




def _metric_property(name: str) -> property:
    return property(lambda self: self.stats[name],
                    doc=f"``stats[{name!r}]``: the run metric's :class:`~lvctrl.studies._runs.Statistic` "
                        "over the seeds, in the unit its name ends with")


_FIELDS = {f.name for f in dataclasses.fields(ComparisonRow)}
for _m in RUN_METRICS:  # the shipped metrics and their changes as attributes (documented, no __getattr__)
    for _key in [_m.name] + ([change_key(_m, "baseline"), change_key(_m, "passive")] if _m.paired else []):
        if _key not in _FIELDS and not hasattr(ComparisonRow, _key):
            setattr(ComparisonRow, _key, _metric_property(_key))


def _csv_values(r: ComparisonRow) -> dict:
    vals = {"design": r.design, "controller": r.controller, "isolator_hz": r.isolator_hz,
            "seeds": r.n_seeds, "verdict": r.verdict,
            "frozen_unstable_from_s": "" if r.frozen_unstable_from_s is None else r.frozen_unstable_from_s,
            "diverged_runs": r.diverged_runs}
    for name in _metric_columns("axial") + _metric_columns("lateral"):
        st = r.stats.get(name)
        vals[name], vals[f"{name}_ci95"] = ("", "") if st is None else (st.mean, st.ci95)
    fl = r.floor
    vals.update(envelope_m=r.envelope_m if r.envelope_m is not None else "",
                envelope_ok="" if r.envelope_ok is None else r.envelope_ok,
                axial_isolator_min_hz=fl.axial_min_hz if fl else "",
                lateral_isolator_min_hz=fl.lateral_min_hz if fl else "",
                gnc_floor_hz=fl.floor_hz if fl else "", floor_ok=fl.ok if fl else "")
    p = r.provenance
    vals.update(p.columns() if p is not None else dict.fromkeys(("design_sha256", "vehicle", "vehicle_sha256",
                                                                "lvctrl_version"), ""))
    vals["span_s"] = "" if p is None or p.span_s is None else f"{p.span_s[0]:g}:{p.span_s[1]:g}"
    return vals


def _cells(r: ComparisonRow, axis: str) -> tuple[list[str], list[str]]:
    """(headers, cells) of one axis's metrics that have a table column."""
    head, cells = [], []
    for m in RUN_METRICS:
        if m.axis != axis or m.header is None:
            continue
        head.append(m.header)
        cells.append(r.stats[m.name].scaled(m.scale).text(m.fmt))
        if m.paired:
            head += ["vs base %", "vs passive %"]
            cells += [r.stats[change_key(m, k)].text(".1f") for k in ("baseline", "passive")]
    return head, cells


class Comparison(list):
    """The rows of a comparison (a list of :class:`ComparisonRow`, in the designs' order) with
    the tools that show them."""

    def summary(self, *, markdown: bool = False) -> str:
        """The table as fixed-width text or GitHub Markdown (mean ± 95 % half-width).

        Parameters
        ----------
        markdown : bool
            GitHub Markdown instead of fixed-width text.

        Returns
        -------
        str
            The table ``lvctrl compare`` prints.
        """
        lateral = any(r.lateral for r in self)
        head, body = [], []
        for r in self:
            h_ax, c_ax = _cells(r, "axial")
            head = ["design", "ctrl", "iso Hz"] + h_ax + ["verdict"]
            row = [r.design, r.controller, f"{r.isolator_hz:g}"] + c_ax + [r.verdict]
            if lateral:
                h_lat, c_lat = _cells(r, "lateral")
                fl = r.floor
                head += h_lat + ["envelope", "iso min Hz ax/lat", "GN&C floor"]
                row += c_lat + [f"{'ok' if r.envelope_ok else 'VIOLATED'} ({1e3 * r.envelope_m:.1f})",
                                f"{fl.axial_min_hz:.1f}/{fl.lateral_min_hz:.1f}",
                                f"{'ok' if fl.ok else 'VIOLATED'} ({fl.floor_hz:g})"]
            body.append(row)
        return "\n".join(format_rows(head, body, markdown=markdown))

    def records(self) -> list[dict]:
        """One dict per row, keyed by :func:`csv_columns` (means and 95 % half-widths).

        Returns
        -------
        list of dict
            One per design, in the comparison's order.
        """
        return [_csv_values(r) for r in self]

    def to_csv(self, path: str | Path) -> None:
        """Write the rows with :func:`csv_columns` (means and 95 % half-widths).

        Parameters
        ----------
        path : str or path
            The CSV file (written to a temporary file and renamed into place).
        """
        columns = csv_columns()
        with csv_rows(path) as w:
            w.writerow(columns)
            for vals in self.records():
                w.writerow([vals[c] if not isinstance(vals[c], float) else number(vals[c], ".6g", "")
                            for c in columns])

    def to_pandas(self):
        """The rows as a ``pandas.DataFrame`` indexed by design, the columns of :func:`csv_columns`
        (pandas must be installed: it is not one of lvctrl's dependencies).

        Returns
        -------
        pandas.DataFrame
        """
        from .._external import data_frame

        return data_frame(self.records(), csv_columns(), "design")

    def plot(self, path: str | Path | None = None):
        """The comparison as a figure (:func:`lvctrl.plotting._studies.plot_comparison`).

        Parameters
        ----------
        path : str or path, optional
            The image file to write (else the figure is returned open: a notebook shows it).

        Returns
        -------
        matplotlib.figure.Figure or pathlib.Path
            The figure, or the file written.
        """
        from ..plotting import plot_comparison

        fig = plot_comparison(list(self), path)
        return fig if path is None else Path(path)

    def provenance_lines(self) -> list[str]:
        """What made a comparison, as comment lines: lvctrl, the vehicle, the seeds, the span and
        the engine (shared by the rows), then each design's content hash.

        Returns
        -------
        list of str
        """
        provs = [r.provenance for r in self if r.provenance is not None]
        if not provs:
            return []
        shared = dataclasses.replace(provs[0], design=None, design_sha256=None)
        return [shared.line(), "# designs: " + ", ".join(f"{p.design} sha256:{p.design_sha256[:SHORT_HASH]}"
                                                         for p in provs), *shared.warnings()]

    def schedule_report(self) -> str:
        """One line per scheduled design compared with its fixed twin (empty if none): does
        scheduling help?

        Returns
        -------
        str
            The lines (empty without a scheduled design).
        """
        lines = []
        for r in self:
            if r.vs_fixed is None:
                continue
            parts = [f"{label} {r.vs_fixed[m].mean:+.1f} ± {r.vs_fixed[m].ci95:.1f} %"
                     for m, label in zip(SCHEDULE_METRICS, ("payload", "sub-component", "force"))]
            lines.append(f"# {r.design} against its fixed twin {r.fixed_twin} (seed by seed): " + ", ".join(parts))
        return "\n".join(lines)
