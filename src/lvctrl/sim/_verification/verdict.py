"""One verdict from the whole flight: is a design stable on the span it flew, and if not, why and when.

A design is ``stable`` when every one of these holds, on both loops (axial, and the lateral one
on the differential actuators when it is flown):

- **no divergence**: the flight never left its bounds (a reduced position, a record too large
  to represent, or, with a force limit, an actuator force over a hold beyond what the limited
  actuator can give: :func:`lvctrl.sim._engine.records.first_unphysical_hold`);
- **frozen-stable at every instant of the span**: the frozen closed loop (structure and
  controller) at every block edge of the flight, both sides of every event
  (:class:`lvctrl.sim._engine.records.FrozenCheck`; a gain schedule's controller there, a digital
  controller's hold map, a nonlinear law's linearisation);
- **not held up by its force limit**: at the limit in at most :data:`MAX_SATURATED_FRACTION`
  of the holds (a loop held up only by its limit is not called stable).

:class:`Verdict` lists what failed, each with the first instant it did and a sentence; the
report, the JSON, the comparison table and the exit status of
:func:`~lvctrl.sim._verification.verify.verify` (3) read it.

>>> v = Verdict((Finding("SATURATED", 12.5, "at its force limit in 40.0 % of the holds"),))
>>> v.stable, v.text, v.first_s
(False, 'SATURATED', 12.5)
>>> Verdict(()).text
'stable'
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Finding", "Verdict", "MAX_SATURATED_FRACTION", "loop_findings", "held_by_limit"]

#: A loop at its force limit in more than this share of the holds is not called stable.
MAX_SATURATED_FRACTION = 0.05


@dataclass(frozen=True)
class Finding:
    """One reason a design is not stable: ``code`` (``DIVERGED``, ``UNSTABLE``, ``SATURATED``,
    each prefixed ``LATERAL`` for the lateral loop), the first instant it holds (s) and what
    happened, in words."""

    code: str
    t_s: float | None
    detail: str

    def line(self) -> str:
        """The report's line: ``CODE at t = ... s: detail``."""
        when = "" if self.t_s is None else f" at t = {self.t_s:.4f} s"
        return f"{self.code}{when}: {self.detail}"

    def summary(self) -> dict:
        return {"code": self.code, "t_s": self.t_s, "detail": self.detail}


@dataclass(frozen=True)
class Verdict:
    """What failed on the flight (nothing: ``stable``), in order of time."""

    findings: tuple = ()

    @property
    def stable(self) -> bool:
        return not self.findings

    @property
    def text(self) -> str:
        """``stable``, or the codes that failed, e.g. ``UNSTABLE SATURATED``."""
        return " ".join(f.code for f in self.findings) or "stable"

    def __str__(self) -> str:
        return self.text

    @property
    def first_s(self) -> float | None:
        """The first instant anything failed (None: stable, or failed with no instant)."""
        times = [f.t_s for f in self.findings if f.t_s is not None]
        return min(times) if times else None

    def lines(self) -> list[str]:
        return [f.line() for f in self.findings]

    def summary(self) -> list[dict]:
        return [f.summary() for f in self.findings]


def held_by_limit(rec) -> bool:
    """Whether a run cut at ``diverged_at_s`` was held up by a force limit far below its own
    force (:attr:`~lvctrl.sim._engine.records.SimulationRecord.limiter_cut`) rather than diverging: not
    where its frozen loop was already unstable (then it diverged, whatever held it)."""
    if not getattr(rec, "limiter_cut", False):
        return False
    frozen = rec.frozen
    return frozen is None or frozen.stable or frozen.first_unstable_s > rec.diverged_at_s


def loop_findings(rec, *, lateral: bool = False, limited: bool = True,
                  max_saturated_fraction: float = MAX_SATURATED_FRACTION) -> list[Finding]:
    """The findings of one loop's run (a :class:`~lvctrl.sim._engine.records.SimulationRecord` with its
    ``frozen`` check and ``saturated`` holds): diverged, frozen-unstable somewhere in the span,
    held up by its force limit (``limited``: the loop has one)."""
    pre = "LATERAL " if lateral else ""
    out = []
    limiter = held_by_limit(rec)
    if rec.diverged_at_s is not None and not limiter:
        out.append(Finding(pre + "DIVERGED", float(rec.diverged_at_s),
                           (rec.diverged_what or "the loop left its bounds")
                           + "; the statistics cover the holds before that and are not a result of the design"))
    frozen = rec.frozen
    if frozen is not None and not frozen.stable:
        first, last = frozen.unstable_span_s()
        out.append(Finding(pre + "UNSTABLE", first,
                           f"the frozen closed loop is unstable from {first:.2f} s"
                           + ("" if last == first else f" to {last:.2f} s")
                           + f" (at worst a pole at Re = {frozen.worst_rate_rad_s:.4g} 1/s, at "
                           f"{frozen.worst_t_s:.2f} s)"))
    sat = np.asarray(rec.saturated, dtype=bool)
    share = float(np.mean(sat)) if sat.size else 0.0
    if rec.settled_at_s is not None or limiter or (limited and share > max_saturated_fraction):
        share_text = (f"more than {100 * max_saturated_fraction:g} % of the span's holds by {rec.settled_at_s:.2f} s "
                      "(the flight stopped there, its verdict settled)" if rec.settled_at_s is not None else
                      f"{100 * share:.1f} % of the holds" + (f" (more than {100 * max_saturated_fraction:g} %)"
                                                             if share > max_saturated_fraction else ""))
        cut = (f"; at {rec.diverged_at_s:.4f} s {rec.diverged_what}; the statistics cover the holds before that"
               if limiter else "")
        first = float(rec.t_s[int(np.argmax(sat))]) if sat.any() else float(rec.diverged_at_s)
        out.append(Finding(pre + "SATURATED", first, f"at its force limit in {share_text}: the loop is held up by "
                           f"its limit{cut}"))
    return out
