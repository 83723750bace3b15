"""The closed loop's exact transitions at every block edge of a span, computed at once and
kept for the session: what the runner interpolates across each block.

Each edge ``(k, side)`` (the ends of the blocks from inside, the starts after events) has its
coefficients (:func:`lvctrl.sim._engine.blocks.edge_coefficients`), the model's loop matrices there
(:meth:`lvctrl.sim._engine.loop.VibrationModel.loop_stack`, or a digital controller's hold maps)
and their exact held-input transitions (:func:`lvctrl.sim._engine.hold.zoh_many`); the saturated-hold
transitions (the force held as an input) are built only for the blocks where a limit is
reached (:meth:`Transitions.ensure_saturation`).

>>> memory_budget_bytes() > 0
True
"""

from __future__ import annotations

import collections
import functools
from dataclasses import replace
from types import SimpleNamespace

import numpy as np

from ..._kept import KeptByIdentity, KeptByKey
from ...errors import InputError
from ...model._massprops import component_masses
from .blocks import Schedule, edge_coefficients
from .hold import mean_square_rows, mean_square_step, node_transitions, point_rows, quadratic_rows, zoh_many
from .kernels import pack
from .loop import HoldMaps, LoopMatrices, VibrationModel
from .records import FrozenCheck, frozen_rates
from .samples import FlightSamples

__all__ = ["Edges", "Transitions", "SaturatedEdges", "SATURATION_RUN_MAX", "edge_transitions",
           "edge_coefficient_sets", "COEFFICIENT_SETS", "SATURATED_HOLDS", "OPENED_EDGES", "frozen_check",
           "check_edge_memory", "memory_budget_bytes", "cached_edges", "keep_edges", "clear_edge_cache",
           "EDGE_CACHE_SIZE"]


#: how many models' edge transitions a session keeps (:func:`~lvctrl.sim._engine.engine.simulate_many`'s ``cache_key``;
#: about 10 MB each over 90 s)
EDGE_CACHE_SIZE = 4

_EDGE_CACHE: "collections.OrderedDict" = collections.OrderedDict()

#: the block edges' coefficients of the latest samples and blocks (:func:`edge_coefficient_sets`)
COEFFICIENT_SETS = KeptByIdentity(8)

#: the saturated holds' transitions and factors kept by their loop's bytes (:class:`SaturatedEdges`;
#: about 30 kB each, 100 kB with several points per hold)
SATURATED_HOLDS = KeptByKey(512)

#: an edge's whole saturated hold (:class:`SaturatedEdges`), kept under what its opened loop is
#: computed from (the model's ``opened_inputs``): a later design's is found without building it
OPENED_EDGES = KeptByIdentity(512)


def clear_edge_cache() -> None:
    """Forget the kept edge transitions and coefficients (a later run computes them again)."""
    _EDGE_CACHE.clear()
    COEFFICIENT_SETS.clear()
    SATURATED_HOLDS.clear()
    OPENED_EDGES.clear()


#: what :func:`lvctrl._caches.clear_caches` calls in this module (besides its lru caches)
clear_module_caches = clear_edge_cache


def cached_edges(key, fs: FlightSamples) -> "Edges | None":
    """The :class:`Edges` kept under ``key`` for the samples ``fs`` (the same object), or None
    (also for an unhashable key: a controller given as arrays is not kept)."""
    try:
        hit = _EDGE_CACHE.get(key) if key is not None else None
    except TypeError:
        return None
    if hit is None or hit[0] is not fs:
        return None
    _EDGE_CACHE.move_to_end(key)
    return hit[1]


def keep_edges(key, fs: FlightSamples, edges: "Edges") -> None:
    """Keep ``edges`` under ``key`` (None or unhashable: not kept) for the session, the
    :data:`EDGE_CACHE_SIZE` latest."""
    if key is None:
        return
    try:
        _EDGE_CACHE[key] = (fs, edges)  # fs kept alive: its identity is part of the key
    except TypeError:
        return
    while len(_EDGE_CACHE) > EDGE_CACHE_SIZE:
        _EDGE_CACHE.popitem(last=False)


def memory_budget_bytes() -> float:
    """What one run's transitions may take: half the machine's memory (8 GB where it is not
    known)."""
    import os

    try:
        return 0.5 * os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not POSIX
        return 8e9


def check_edge_memory(n: int, m: int, rows: int, edges: int, points: int = 1, name: str = "") -> None:
    """A ``ValueError`` (before anything is computed) if the transitions and block constants of a
    loop of ``n`` states, ``m`` held inputs and ``rows`` records at ``edges`` block edges would
    not fit in :func:`memory_budget_bytes` (an N-DoF chain of hundreds of masses): per edge its
    matrix, transitions and exponential's stack (about 6 (n + m)^2 numbers), its record rows'
    polynomials (3 (n + m) rows per point) and its mean-square factors (8 per record)."""
    per_edge = 8.0 * (6 * (n + m) ** 2 + 3 * (n + m) * rows * max(points, 1) + 8 * (n + m) * rows)
    need, have = per_edge * edges, memory_budget_bytes()
    if need > have:
        n_max = int(np.sqrt(have / (8.0 * 17 * edges)))
        raise InputError(f"design {name!r}: got a loop of {n} states, whose transitions at {edges} block edges take "
                         f"about {need / 1e9:.3g} GB; allowed: about {have / 1e9:.3g} GB here (a loop of at most about "
                         f"{n_max} states: an N-DoF chain of at most about {max(n_max - 12, 2) // 2} masses)")


class Transitions:
    """Exact held-input transitions of the closed loop at one instant (one side of an event)."""

    def __init__(self, mats: LoopMatrices, transition: tuple, ts: float, make_saturated=None, points: int = 1,
                 ms_rows: list | None = None):
        """``transition``: ``zoh(A, B, ts)`` of ``mats``; ``make_saturated``: a callable
        returning the saturated hold here (the loop opened at the force: a continuous loop's
        transitions, rows and factors from :class:`SaturatedEdges`, or a digital loop's
        :class:`~lvctrl.sim._engine.loop.HoldMaps`), called only if a hold of a block that ends
        here reaches the force limit (None: no limit); ``points``: the records' points per hold
        (more than one: the saturated hold's :func:`node_transitions` too); ``ms_rows``: the
        record rows whose hold mean squares are integrated (the saturated hold's
        :func:`~lvctrl.sim._engine.hold.mean_square_rows` too)."""
        self.ts, self.points, self.ms_rows = ts, points, ms_rows
        self.phi, self.gam, self.phi_h, self.gam_h = transition
        self.cr, self.dr, self.lz, self.lu = mats.cr, mats.dr, mats.lz, mats.lu
        self._make_saturated = make_saturated
        self.has_saturation = False

    def ensure_saturation(self) -> None:
        """Build the saturated-hold transitions (the force held as an input) if not yet."""
        if not self.has_saturation:
            mats = self._make_saturated()
            if isinstance(mats, HoldMaps):  # a sampled loop gives its hold maps (lvctrl.sim._engine.sampled)
                self.phi_s, self.gam_s, self.phi_hs, self.gam_hs = mats.phi, mats.gam, mats.phi_h, mats.gam_h
                self.cr_s, self.dr_s = mats.cr, mats.dr
                self.y_rows = (None, None, None)
                self.ms_s = mats.ms  # a digital controller's loop gives its own
                self.has_saturation = True
                return
            # a continuous loop's, built with its neighbours' (SaturatedEdges)
            self.phi_s, self.gam_s, self.phi_hs, self.gam_hs = mats.phi, mats.gam, mats.phi_h, mats.gam_h
            self.cr_s, self.dr_s = mats.cr, mats.dr
            #: the plant outputs' rows ``y = Yz z + Yu u + Ya f`` (what a law stepped per hold reads)
            self.y_rows = mats.y_rows
            if self.points > 1:
                self.psi_s, self.h_s = mats.psi, mats.h
            if self.ms_rows:
                self.ms_s = mats.ms
            self.has_saturation = True


#: the most edges :class:`SaturatedEdges` builds in one stacked call
SATURATION_RUN_MAX = 32


class SaturatedEdges:
    """A continuous loop's saturated-hold transitions (the loop opened at the force, the force
    held as an input: ``zoh`` of its ``a_sat``, ``b_sat``, its records, output rows and
    mean-square factors) at the block edges that need them, built on first need in stacks of
    neighbouring edges.

    A limit is reached in stretches of a flight: a tune's candidates that reach it do so at
    about 50 of the ~290 edges, in one to nine stretches of neighbouring edges.  A stack of
    edges costs about what one edge does (the loop algebra, the matrix exponentials and the
    mean-square factors are one numpy call each; scipy's ``expm`` of a stack is each slice's
    own, and the stacked products each slice's, so every edge's numbers are the ones it gets
    built alone, to the last bit).  So a request builds its edge and the next; one that
    continues a run of built edges (its edge one or two after a built one) doubles the next
    build, up to :data:`SATURATION_RUN_MAX` edges, and one that does not starts again from two.

    The opened loop does not see what a tune changes most (a PID's gains are its controller's
    output rows, which the held force replaces), so one edge's saturated hold is often the one
    an earlier design had there: its transitions, node transitions and mean-square factors are
    kept (:data:`SATURATED_HOLDS`, under the bytes of its ``a_sat``, ``b_sat`` and record rows,
    the hold and the rows integrated: all they are computed from) and only the others computed.

    Where the model names what its opened loop is computed from (``inputs``, its
    :meth:`~lvctrl.sim._engine.loop.VibrationModel.opened_inputs`: the kept plant and the
    controller's state matrices), an edge's whole saturated hold is also kept under that
    (:data:`OPENED_EDGES`), so a tune's next gains-only candidate takes it without building the
    opened loop at all.

    ``build(at)``: the loop at the edges ``at`` with its ``*_sat`` matrices, stacked, its rows
    kept (:meth:`~lvctrl.sim._engine.loop.VibrationModel.loop_stack`); ``count`` the edges;
    ``points``, ``ms_rows`` as :class:`Transitions` takes them (a built edge's ``ms`` only with
    ``ms_rows``: the rows of the records whose mean squares are integrated); ``inputs``
    ``(anchor, key)`` or None, and ``rows`` the record rows ``build`` keeps (part of the key)."""

    def __init__(self, build, count: int, ts: float, points: int, ms_rows: list | None, inputs=None,
                 rows: tuple = ()):
        self._build, self.count, self.ts, self.points, self.ms_rows = build, count, ts, points, ms_rows
        self._inputs = None if inputs is None else (inputs[0], (inputs[1], tuple(rows), ts, points,
                                                                 tuple(ms_rows or ())))
        self._done: dict = {}
        self._width = 2

    def __call__(self, i: int, ms_kept=None) -> "SimpleNamespace":
        """Edge ``i``'s saturated hold: ``phi``, ``gam``, ``phi_h``, ``gam_h``, ``cr``, ``dr``,
        ``y_rows``, ``psi`` and ``h`` (several points per hold), ``ms``.  ``ms_kept``, what
        :meth:`Edges.transitions` passes every builder (a digital loop's needs it), is this
        object's own ``ms_rows`` and not read."""
        if i not in self._done:
            going = (i - 1) in self._done or (i - 2) in self._done
            self._width = min(2 * self._width, SATURATION_RUN_MAX) if going else 2
            self._fill([j for j in range(i, min(i + self._width, self.count)) if j not in self._done])
        return self._done[i]

    def _fill(self, at: list) -> None:
        if self._inputs is not None:  # an earlier design's, of the same opened loop
            anchor, key = self._inputs
            for i in at:
                hit = OPENED_EDGES.get(anchor, (key, i))
                if hit is not None:
                    self._done[i] = hit
            at = [i for i in at if i not in self._done]
            if not at:
                return
        mats = self._build(at)
        a, b = mats.a_sat, mats.b_sat
        h = np.concatenate([mats.cr_sat, mats.dr_sat], axis=2)
        rows = tuple(self.ms_rows) if self.ms_rows else ()
        keys = [(a[j].tobytes(), b[j].tobytes(), h[j].tobytes(), a.shape[1:], b.shape[1:], h.shape[1:], self.ts,
                 self.points, rows) for j in range(len(at))]
        held = [SATURATED_HOLDS.get(key) for key in keys]
        new = [j for j, got in enumerate(held) if got is None]
        if new:  # each slice's numbers are its own, whatever else is in the stack
            an, bn = a[new], b[new]
            phi, gam, phi_h, gam_h = zoh_many(an, bn, self.ts)
            psi = node_transitions(an, bn, self.ts, self.points) if self.points > 1 else None
            ms = mean_square_rows(mean_square_step(an, bn, self.ts), h[new][:, list(rows)]) if rows else None
            for q, j in enumerate(new):
                held[j] = tuple(None if x is None else x[q].copy() for x in (phi, gam, phi_h, gam_h, psi, ms))
                for x in held[j]:
                    if x is not None:
                        x.flags.writeable = False  # shared by every design that meets this hold
                SATURATED_HOLDS.put(keys[j], held[j])
        for j, i in enumerate(at):
            phi, gam, phi_h, gam_h, psi, ms = held[j]
            cr, dr, yz, yu, ya, hj = (_read_only(x[j]) for x in (mats.cr_sat, mats.dr_sat, mats.yz, mats.yu,
                                                                   mats.ya, h))
            self._done[i] = SimpleNamespace(phi=phi, gam=gam, phi_h=phi_h, gam_h=gam_h, cr=cr, dr=dr,
                                            y_rows=(yz, yu, ya), psi=psi, h=hj, ms=ms)
            if self._inputs is not None:
                OPENED_EDGES.put(self._inputs[0], (self._inputs[1], i), self._done[i])


def _read_only(x: np.ndarray) -> np.ndarray:
    """A read-only copy of ``x`` (what :data:`OPENED_EDGES` shares between designs)."""
    x = x.copy()
    x.flags.writeable = False
    return x


def frozen_check(model, coefs: list, hold_s: float) -> FrozenCheck:
    """:class:`~lvctrl.sim._engine.records.FrozenCheck` of ``model``'s loop at each of ``coefs``: a continuous loop's
    matrices, or a digital controller's (:class:`lvctrl.sim._engine.sampled.SampledModel`) map over
    its period (several holds: ``period_holds``)."""
    t = np.round([c.t_s for c in coefs], 6)
    order = np.argsort(t, kind="stable")
    coefs = [coefs[i] for i in order]
    keep = model.loop_states()
    if model.is_sampled:
        maps = np.array([model.period_map(c) for c in coefs])
        rates = frozen_rates(maps, keep, hold_s * model.period_holds)
    else:
        rates = frozen_rates(model.loop_stack(coefs, scaled=True).a, keep)
    return FrozenCheck(t[order], rates)


def edge_coefficient_sets(fs: FlightSamples, sched: Schedule, veh, n: int) -> tuple[list, dict, list]:
    """``(keys, coefs, values)``: the block edges ``(k, side)`` a span's blocks need (the block
    ends from inside, the starts after events), their :class:`~lvctrl.sim._engine.loop.Coefficients`
    by key and in key order.  They depend on the samples and the blocks alone, so they are kept
    (:data:`COEFFICIENT_SETS`) for every design flown on the same ``fs``: the same list, on which
    a model keeps what of its loop does not depend on the controller
    (:meth:`~lvctrl.sim._engine.loop.VibrationModel.loop_stack`)."""
    key = (id(veh), n, tuple(sched.starts), tuple(sched.events))
    hit = COEFFICIENT_SETS.get(fs, key)
    if hit is not None:  # veh is kept alive with it: its id is not reused
        return hit[1]
    eps = 1e-9
    end_m = float(np.nextafter(veh.end_s, 0))
    # masses at both sides of every block edge, in one vectorised call
    edge_idx = np.array(sorted(set(sched.starts) | {n}))
    t_sides = np.concatenate([fs.edges[edge_idx] + eps, fs.edges[edge_idx] - eps])
    m_sides = component_masses(np.clip(t_sides, 0.0, end_m), veh)
    m_arr, m_stage = m_sides.as_array(), m_sides.stage_index
    side_of = {}
    for i, k in enumerate(edge_idx):
        side_of[(int(k), +1)] = (m_arr[i], m_stage[i])
        side_of[(int(k), -1)] = (m_arr[i + len(edge_idx)], m_stage[i + len(edge_idx)])
    needed = [(0, +1)] + [(e, -1) for e in sched.ends]
    needed += [(e, +1) for bi, e in enumerate(sched.ends[:-1]) if sched.event_after(bi)]
    coefs = {key: edge_coefficients(fs, sched, key[0], key[1], *side_of[(int(key[0]), key[1])],
                                    end_m, eps) for key in needed}
    out = (list(coefs), coefs, list(coefs.values()))
    COEFFICIENT_SETS.put(fs, key, (veh, out))
    return out


def edge_transitions(model: VibrationModel, fs: FlightSamples, sched: Schedule, veh, n: int,
                      ts: float, saturation: bool, rows: list, points: int = 1, ms_rows: list | None = None):
    """The :class:`Edges` of a span's blocks: every edge's matrices and exact
    transitions computed at once (the block ends from inside, the starts after events);
    the saturated-hold ones only for blocks where a limit is reached."""
    keys, coefs, values = edge_coefficient_sets(fs, sched, veh, n)
    sampled = model.is_sampled  # a digital controller (lvctrl.sim._engine.sampled)
    if sampled:
        listed, stacked = model.hold_transitions(values, ts)
        mats = LoopMatrices.stacked(listed).keep_rows(rows)
    else:
        mats = model.loop_stack(values, scaled=True).keep_rows(rows)
        a, b = mats.a, mats.b
        # the half-hold transitions are the squares of the mean squares' step: one exponential
        step = mean_square_step(a, b, ts)
        stacked = zoh_many(a, b, ts, step)

    def make_saturated(i, ms_kept=None):
        """A digital loop's hold maps opened at the force at edge ``i`` (of ``keys``), built there
        alone: only the edges of the blocks in which a force reaches its limit need it."""
        out = model.saturated_transitions(values[i]).keep_rows(rows)
        if ms_kept:  # the sampled loop's own factors, on [xi; u; limit]
            out = replace(out, ms=model.mean_square_factors(values[i], [rows[r] for r in ms_kept], held=True))
        return out

    def saturated_stack(at):
        """The continuous loop opened at the force at the edges ``at``, stacked."""
        return model.loop_stack(values, scaled=True, saturation=True, at=at, closed=False).keep_rows(rows)

    def sampled_factors(ms_kept):
        """A digital controller's hold mean-square factors at every edge, or None where its
        loop does not give them (:meth:`lvctrl.sim._engine.sampled.SampledModel.mean_square_factors`)."""
        got = [model.mean_square_factors(coefs[k], [rows[i] for i in ms_kept]) for k in keys]
        return None if any(g is None for g in got) else np.stack(got)

    edges = Edges(keys, coefs, mats, stacked, ts, None, points, ms_rows, None if sampled else step,
                  sampled_factors if sampled else None)
    if saturation:  # the Edges' own rows of the mean squares (a record zero everywhere dropped)
        edges.saturated = make_saturated if sampled else SaturatedEdges(
            saturated_stack, len(keys), ts, points, edges.ms_rows, model.opened_inputs(values), rows)
    if model.controller is not None:  # the frozen loop's stability at every edge (the passive structure is)
        edges.frozen_source = (stacked[0], model.loop_states(), ts) if sampled else (a, model.loop_states(), None)
    return edges


class Edges:
    """The closed loop's exact transitions at every block edge of a span (each side of an
    event), stacked: ``phi``, ``gam``, ``phi_h``, ``gam_h`` (E, ...) in ``keys`` order, the
    record rows and force rows; ``coefs`` the coefficients of each key ``(k, side)``."""

    def __init__(self, keys: list, coefs: dict, mats: LoopMatrices, stacked: tuple, ts: float, make_saturated,
                 points: int = 1, ms_rows: list | None = None, step: np.ndarray | None = None,
                 factors=None):
        """``mats``: the loop at every edge, stacked in ``keys`` order; ``ms_rows``: the record
        rows whose hold mean squares are integrated
        (:func:`~lvctrl.sim._engine.hold.mean_square_rows` of every edge from its ``step``, or ``factors(rows)`` (a
        digital controller's loop, stacked or None), ``ms``; None or empty: none)."""
        self.keys, self.coefs, self.ts, self.points = keys, coefs, ts, points
        self.index = {k: i for i, k in enumerate(keys)}
        self.phi, self.gam, self.phi_h, self.gam_h = stacked
        self.cr, self.dr, self.lz, self.lu = mats.cr, mats.dr, mats.lz, mats.lu
        # a record that is zero at every edge (the baseline's force) needs no integral
        ms_rows = [i for i in (ms_rows or ()) if np.any(self.cr[:, i]) or np.any(self.dr[:, i])]
        self.ms_rows = ms_rows or None
        self._mats, self._trans = mats, {}
        #: edge i's saturated hold, ``saturated(i, ms_rows)`` (None: no limit): a digital loop's
        #: :class:`~lvctrl.sim._engine.loop.HoldMaps`, a continuous loop's :class:`SaturatedEdges`
        self.saturated = make_saturated
        if points > 1:  # the transitions to j T / K and the record rows on [z, u]
            self.psi = node_transitions(mats.a, mats.b, ts, points)
            self.h = np.concatenate([self.cr, self.dr], axis=2)
        if self.ms_rows is None:
            self.ms = None
        elif step is not None:
            self.ms = mean_square_rows(step, np.concatenate([self.cr, self.dr], axis=2)[:, self.ms_rows])
        else:
            self.ms = None if factors is None else factors(self.ms_rows)
            if self.ms is None:
                self.ms_rows = None
        self._own_rows: dict = {}
        self._constants: dict = {}
        #: (stacked loop matrices, the loop's own states, the hold for a digital loop's maps or
        #: None): what :meth:`frozen` checks; None for a loop without a controller
        self.frozen_source = None
        self._frozen = None

    def frozen(self) -> "FrozenCheck | None":
        """:class:`~lvctrl.sim._engine.records.FrozenCheck` of the loop at every edge (computed once), or None without a
        controller."""
        if self._frozen is None and self.frozen_source is not None:
            mats, keep, hold_s = self.frozen_source
            t = np.round([self.coefs[k].t_s for k in self.keys], 6)  # the edge, not a side's epsilon
            order = np.argsort(t, kind="stable")
            self._frozen = FrozenCheck(t[order], frozen_rates(mats, keep, hold_s)[order])
        return self._frozen

    def transitions(self, k: int, side: int) -> Transitions:
        """The :class:`Transitions` at edge ``k`` from side ``side`` (for the limiter)."""
        key = (k, side)
        if key not in self._trans:
            i = self.index[key]
            # a partial, not a lambda of self: Edges -> Transitions -> Edges was a reference
            # cycle that kept every edge's matrices alive until the cyclic collector ran
            make = functools.partial(self.saturated, i, self.ms_rows) if self.saturated else None
            self._trans[key] = Transitions(self._mats.at(i), (self.phi[i], self.gam[i], self.phi_h[i],
                                                              self.gam_h[i]), self.ts, make, self.points,
                                           self.ms_rows)
        return self._trans[key]

    def node_rows(self, left: tuple, end: tuple) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The three matrices (n + m, (K + 1) rows) of a block's records at its holds' K + 1
        points from ``[z, u]`` at each hold's start: ``w0^2 Q_LL + w0 w1 Q_X + w1^2 Q_EE``, the
        rows and the transitions to ``j T / K`` of the block's ends interpolated as the
        mid-hold record's are (:meth:`packs`)."""
        i, e = self.index[left], self.index[end]
        for j in (i, e):  # an end's own rows, shared by the blocks on either side of it
            if j not in self._own_rows:
                self._own_rows[j] = point_rows(self.h[j], self.psi[j])
        return quadratic_rows(self.h[i], self.h[e], self.psi[i], self.psi[e], self._own_rows[i],
                               self._own_rows[e])

    def block_constants(self, lefts: list, ends: list, limited: bool) -> tuple:
        """:meth:`packs` and :meth:`ms_packs` (None without mean squares) of the blocks,
        computed once per set of blocks (an Edges kept for another seed reuses them)."""
        key = (tuple(lefts), tuple(ends), bool(limited))
        if key not in self._constants:
            self._constants[key] = (self.packs(lefts, ends, limited),
                                    None if self.ms is None else self.ms_packs(lefts, ends))
        return self._constants[key]

    def packs(self, lefts: list, ends: list, limited: bool) -> np.ndarray:
        """The constants of every block (its ends ``lefts[b]``, ``ends[b]``), one
        :func:`lvctrl.sim._engine.kernels.pack` row per block, computed for all blocks at once.

        The record rows at mid-hold interpolate the half-step transitions and the rows
        themselves: ``rec = w0^2 X P_LL + w0 w1 X P_X + w1^2 X P_EE + u (w0 D_L + w1 D_E)``,
        ``X = [z, u]``; the mid-hold force (with a limit) is ``lz Phi_h z + (Gamma_h^T lz +
        Lu) u``, interpolated the same way.
        """
        li = np.array([self.index[k] for k in lefts])
        ei = np.array([self.index[k] for k in ends])
        tr = lambda a: np.swapaxes(a, 1, 2)  # noqa: E731
        hl = np.concatenate([tr(self.phi_h[li]), tr(self.gam_h[li])], axis=1)  # [Phi_h; Gamma_h]^T
        he = np.concatenate([tr(self.phi_h[ei]), tr(self.gam_h[ei])], axis=1)
        cl, ce = tr(self.cr[li]), tr(self.cr[ei])
        b, n, m = li.size, self.phi.shape[1], self.gam.shape[2]
        if limited:
            lz0 = np.einsum("bi,bij->bj", self.lz[li], self.phi_h[li])
            lz1 = np.einsum("bi,bij->bj", self.lz[ei], self.phi_h[ei]) - lz0
            q0 = np.einsum("bij,bi->bj", self.gam_h[li], self.lz[li]) + self.lu[li]
            q1 = np.einsum("bij,bi->bj", self.gam_h[ei], self.lz[ei]) + self.lu[ei]
        else:
            lz0 = lz1 = np.zeros((b, n))
            q0 = q1 = np.zeros((b, m))
        # the record rows w0^2 P_LL + w0 w1 P_X + w1^2 P_EE (w0 = 1 - lam, w1 = lam) as
        # P0 + lam (P1 + lam P2), the inputs' w0 D_L + w1 D_E as D0 + lam dD: fewer products a hold
        p_ll, p_x, p_ee = hl @ cl, he @ cl + hl @ ce, he @ ce
        d_l, d_e = tr(self.dr[li]), tr(self.dr[ei])
        return pack(tr(self.phi[li]), tr(self.phi[ei] - self.phi[li]), tr(self.gam[li]),
                    tr(self.gam[ei] - self.gam[li]), p_ll, p_x - 2.0 * p_ll, p_ll - p_x + p_ee, d_l, d_e - d_l,
                    lz0, lz1, q0, q1)

    def ms_packs(self, lefts: list, ends: list) -> np.ndarray:
        """(blocks, 2, n + m, o G): each block's mean-square factors at its start and their
        change to its end (:func:`~lvctrl.sim._engine.hold.mean_square_rows`; the recursion interpolates them
        linearly, ``C_L + lam dC``)."""
        li = np.array([self.index[k] for k in lefts])
        ei = np.array([self.index[k] for k in ends])
        return np.ascontiguousarray(np.stack([self.ms[li], self.ms[ei] - self.ms[li]], axis=1))
