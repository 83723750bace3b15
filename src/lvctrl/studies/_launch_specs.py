r"""The isolated payload's test levels beside the hard-mounted ones, per a launcher file's rules
(``lvctrl specs DESIGN --launcher NAME``).

A payload flown on an isolator is tested without it, on a shaker, to the environment it sees
behind the isolator: the response at its interface (the isolator's top) to the launcher's
MPE, from :func:`lvctrl.studies._launch.launch`.  Per the file's ``[rules]``:

- **random**: the response PSD :math:`|T|^2 S` (its largest value in every 1/12-octave band
  of 20-2000 Hz) enveloped by straight lines in log-log never below it
  (:func:`lvctrl.studies._levels.envelope`); each level (acceptance, protoflight,
  qualification) the envelope or the workmanship minimum, whichever is higher, raised by the
  level's margin (``random_db``; the workmanship only where the rules apply it), with its
  duration (``random_duration_s``) and which of the two governs where.  Hard-mounted, the same
  with the MPE itself in place of the envelope;
- **sine**: the payload interface's steady-state response to the notched sine MPE times the
  level's factor (``sine_factor``) at its sweep rate (``sine_oct_per_min``); hard-mounted, the
  MPE times the factor (notched, in test, at the payload's own modes: not modelled here);
- **shock**: the payload's SRS raised by the level's margin (``shock_db``) over the band the
  model holds; hard-mounted, the table raised by it.

>>> from lvctrl.studies._launch import launch
>>> lv = launch_levels(launch("designs/passive_30hz.toml", "falcon9-rideshare", n_seeds=0, sweep=False))
>>> axial = lv.random["axial"]  # the thesis's 30 Hz mount, lightly damped, raises the level
>>> axial.isolated["acceptance"].grms() > axial.hard["acceptance"].grms()
True
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field

import numpy as np

from .._outputs import atomic_open
from ..errors import InputError
from ._levels import WORKMANSHIP, LogLogSpec, envelope, governing_bands, governs_grid, spec_max

__all__ = ["launch_levels", "LaunchLevels", "RandomLevels", "SineLevels", "ShockLevels", "BAND_FRACTION"]

#: the response PSD's band maxima are taken over bands this fraction of an octave wide
BAND_FRACTION = 12
LEVELS = ("acceptance", "protoflight", "qualification")


@dataclass(frozen=True)
class RandomLevels:
    """One axis's random test levels, hard-mounted and isolated.

    Attributes
    ----------
    axis : str
    hard, isolated : dict of str to LogLogSpec
        By level (those the rules give), 20-2000 Hz.
    envelope : LogLogSpec
        The isolated response's envelope (the hard mount's is the MPE).
    governs : dict
        ``(configuration, level)`` to the bands each of the MPE (or envelope) and the
        workmanship minimum sets: ``[(f_lo, f_hi, who)]``.
    durations_s : dict
        By level, s per axis.
    """

    axis: str
    hard: dict
    isolated: dict
    envelope: LogLogSpec
    governs: dict
    durations_s: dict


@dataclass(frozen=True)
class SineLevels:
    """One axis's sine test levels (g, peak) at ``freq_hz``, hard-mounted and isolated, by level."""

    axis: str
    freq_hz: np.ndarray = field(repr=False)
    hard: dict = field(repr=False)
    isolated: dict = field(repr=False)
    oct_per_min: dict = field(default_factory=dict)
    notch_depth_db: float = 0.0


@dataclass(frozen=True)
class ShockLevels:
    """One axis's shock test levels (SRS, g) at ``freq_hz``, hard-mounted and isolated (NaN above
    the band the model holds), by level."""

    axis: str
    freq_hz: np.ndarray = field(repr=False)
    hard: dict = field(repr=False)
    isolated: dict = field(repr=False)
    band_hz: tuple = ()
    q: float = 10.0


@dataclass(frozen=True, eq=False)
class LaunchLevels:
    """The test levels of :func:`launch_levels` (module notes).

    Attributes
    ----------
    design : str
        The design's name.
    launcher : str
        The launcher's name.
    random : dict
        Axis -> the random test levels (acceptance, qualification, protoflight: g^2/Hz over
        Hz, with their Grms).
    sine : dict
        Axis -> the sine test levels (g over Hz).
    shock : dict
        Axis -> the shock test level (SRS, g over Hz, Q = 10).
    workmanship : bool
        Whether the workmanship minimum was applied under the random levels.
    source : str
        The launcher file's rules the margins come from.
    provenance : Provenance or None
        What made them.
    """

    design: str
    launcher: str
    random: dict
    sine: dict
    shock: dict
    workmanship: bool
    source: str
    provenance: object = None

    def report(self) -> list[str]:
        """The lines ``lvctrl specs --launcher`` prints.

        Returns
        -------
        list of str
            The lines.
        """
        out = [f"test levels: {self.design} behind its isolator beside hard-mounted, per {self.launcher}'s rules "
               f"({self.source})"]
        for ax, r in self.random.items():
            out.append(f"random {ax}: level  Grms hard -> isolated  duration  (what governs, isolated)")
            for lv in r.isolated:
                gov = _governs_text(r.governs[("isolated", lv)])
                out.append(f"  {lv:13s} {r.hard[lv].grms():6.2f} -> {r.isolated[lv].grms():6.2f}  "
                           f"{r.durations_s.get(lv, math.nan):5.0f} s  {gov}")
        for ax, s in self.sine.items():
            parts = [f"{lv} {np.max(s.hard[lv]):.2f} -> {np.max(s.isolated[lv]):.2f} g at "
                     f"{s.oct_per_min.get(lv, 2.0):g} oct/min" for lv in s.isolated]
            notch = f"; the input notched {s.notch_depth_db:.1f} dB" if s.notch_depth_db > 0 else ""
            out.append(f"sine {ax} (peak): " + "; ".join(parts) + notch)
        for ax, s in self.shock.items():
            inside = s.freq_hz <= s.band_hz[1] * (1 + 1e-9)
            parts = [f"{lv} {np.max(s.hard[lv][inside]):.0f} -> {np.nanmax(s.isolated[lv]):.1f} g" for lv in s.isolated]
            out.append(f"shock {ax} (peak SRS over {s.band_hz[0]:g}-{s.band_hz[1]:.0f} Hz, Q = {s.q:g}): "
                       + "; ".join(parts))
        if not self.workmanship:
            out.append("the rules apply no workmanship minimum")
        return out

    def write(self, directory) -> list:
        """``<design>_<launcher>_random_levels.csv`` (each level's breakpoints, hard and
        isolated, with its Grms, duration and what governs), ``..._sine_levels.csv`` and
        ``..._shock_levels.csv`` (per frequency) in ``directory``; their paths.

        Parameters
        ----------
        directory : str or path
            Where the CSV files are written (each through a temporary file).

        Returns
        -------
        list of Path
            The files written.
        """
        from pathlib import Path

        folder = Path(directory)
        folder.mkdir(parents=True, exist_ok=True)
        stem = folder / f"{self.design}_{self.launcher}"
        paths = []
        head = self.provenance.line() + "\n" if self.provenance is not None else ""
        rows = [["axis", "configuration", "level", "freq_hz", "g2_hz", "grms", "duration_s", "governs"]]
        for ax, r in self.random.items():
            for conf in ("hard", "isolated"):
                for lv, spec in getattr(r, conf).items():
                    gov = _governs_text(r.governs[(conf, lv)])
                    rows += [[ax, conf, lv, f"{f:.4g}", f"{v:.5g}", f"{spec.grms():.4f}",
                              f"{r.durations_s.get(lv, math.nan):g}", gov] for f, v in zip(spec.freq_hz, spec.level)]
        paths.append(_write(f"{stem}_random_levels.csv", head, rows))
        for kind in ("sine", "shock"):
            table = getattr(self, kind)
            rows = [["axis", "freq_hz"] + [f"{conf}_{lv}_g" for conf in ("hard", "isolated") for lv in LEVELS]]
            for ax, s in table.items():
                for i, f in enumerate(s.freq_hz):
                    rows.append([ax, f"{f:.5g}"] + [_cell(getattr(s, conf).get(lv), i) for conf in ("hard", "isolated")
                                                     for lv in LEVELS])
            if table:
                paths.append(_write(f"{stem}_{kind}_levels.csv", head, rows))
        return paths


def _cell(values, i: int) -> str:
    if values is None or not math.isfinite(values[i]):
        return ""
    return f"{values[i]:.5g}"


def _write(path, head: str, rows) -> str:
    with atomic_open(path, "w", newline="") as fh:
        fh.write(head)
        csv.writer(fh).writerows(rows)
    return path


def _governs(level: LogLogSpec, data: LogLogSpec, margin_db: float) -> list:
    """Where ``data`` + margin and where the workmanship minimum + margin set ``level``."""
    f = governs_grid()
    return governing_bands(f, np.nan_to_num(data.scaled_db(margin_db).at(f)) >= level.at(f) * (1 - 1e-9))


def _governs_text(parts: list) -> str:
    parts = [p for p in parts if p[1] >= p[0] * 1.02] or parts  # a sliver where two levels touch says nothing
    if len(parts) == 1 or len({w for _, _, w in parts}) == 1:
        return "the MPE governs" if parts[0][2] == "MPE" else "the workmanship minimum governs everywhere"
    return "the MPE in " + ", ".join(f"{a:.0f}-{b:.0f} Hz" for a, b, w in parts if w == "MPE") + \
        ", the workmanship minimum elsewhere"


def _level(data: LogLogSpec, db: float, workmanship: bool) -> LogLogSpec:
    lo, hi = WORKMANSHIP.freq_hz[0], WORKMANSHIP.freq_hz[-1]
    base = data.clipped(lo, hi)
    return spec_max(base, WORKMANSHIP).scaled_db(db) if workmanship else base.scaled_db(db)


def _random_levels(r, rules) -> RandomLevels:
    lo, hi = WORKMANSHIP.freq_hz[0], WORKMANSHIP.freq_hz[-1]
    edges = lo * 2.0 ** (np.arange(0, BAND_FRACTION * math.log2(hi / lo) + 1e-9) / BAND_FRACTION)
    edges = np.append(edges, hi) if edges[-1] < hi * (1 - 1e-9) else edges
    k = np.searchsorted(r.freq_hz, edges)
    pts = [(math.sqrt(a * b), float(np.max(r.response_psd_g2_hz[i:j])))
           for a, b, i, j in zip(edges[:-1], edges[1:], k[:-1], k[1:]) if j > i]
    f = np.array([lo] + [p[0] for p in pts] + [hi])
    v = np.array([r.response_psd_g2_hz[0]] + [p[1] for p in pts] + [r.response_psd_g2_hz[-1]])
    f, idx = np.unique(f, return_index=True)
    env = envelope(f, np.maximum(v[idx], 1e-300))
    hard_data = _mpe_spec(r)
    wm = rules.workmanship
    hard = {lv: _level(hard_data, db, wm) for lv, db in rules.random_db.items()}
    iso = {lv: _level(env, db, wm) for lv, db in rules.random_db.items()}
    gov = {}
    for lv, db in rules.random_db.items():
        gov[("hard", lv)] = _governs(hard[lv], hard_data, db)
        gov[("isolated", lv)] = _governs(iso[lv], env, db)
    return RandomLevels(r.axis, hard, iso, env, gov, dict(rules.random_duration_s))


def _mpe_spec(r) -> LogLogSpec:
    """The MPE's own breakpoints as a specification."""
    return LogLogSpec(*r.mpe_breakpoints)


def launch_levels(res, rules=None) -> LaunchLevels:
    """The test levels behind the isolator and hard-mounted (module notes).

    Parameters
    ----------
    res : LaunchResult
        What :func:`lvctrl.studies._launch.launch` gave.
    rules : TestRules, optional
        The rules (default the launcher file's).

    Returns
    -------
    LaunchLevels

    Raises
    ------
    ValueError
        The launcher file has no ``[rules]`` and none is given.
    """
    rules = rules if rules is not None else res.rules
    if rules is None:
        raise InputError(f"launcher {res.launcher!r}: no [rules]; allowed: a launcher file with its test rules "
                         "(or one that extends falcon9-rideshare)")
    random = {ax: _random_levels(r, rules) for ax, r in res.random.items()} if rules.random_db else {}
    sine = {}
    for ax, s in res.sine.items():
        factors = rules.sine_factor or {"acceptance": 1.0}
        sine[ax] = SineLevels(ax, s.freq_hz, {lv: k * s.input_g for lv, k in factors.items()},
                              {lv: k * s.notched_response_g for lv, k in factors.items()}, dict(rules.sine_oct_per_min),
                              s.notch_depth_db)
    shock = {}
    for ax, s in res.shock.items():
        k = {lv: 10.0 ** (db / 20.0) for lv, db in rules.shock_db.items()}
        shock[ax] = ShockLevels(ax, s.freq_hz, {lv: g * s.target_g for lv, g in k.items()},
                                {lv: g * s.response_srs_g for lv, g in k.items()}, s.band_hz, s.q)
    return LaunchLevels(res.design, res.launcher, random, sine, shock, bool(rules.workmanship), rules.source,
                        res.provenance)
