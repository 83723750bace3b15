"""The runner: a span flown block by block, every seed through the same exact transitions.

A vibration model (:class:`lvctrl.sim._engine.loop.VibrationModel`: the axial chain or the lateral
rocking chain, each with its filters, resonant burn and controller) is linear between two noise
samples; the engine's rooms hold the pieces:

- :mod:`lvctrl.sim._engine.hold`: the exact maths of one hold (zero-order-hold transitions, the
  records inside a hold, the hold's continuous-time mean squares);
- :mod:`lvctrl.sim._engine.samples`: the flight on the span's hold grid, the span and its noise;
- :mod:`lvctrl.sim._engine.blocks`: the coefficient blocks, what happens at their edges, one block advanced;
- :mod:`lvctrl.sim._engine.edges`: the loop's transitions at every block edge, kept for the session;
- :mod:`lvctrl.sim._engine.records`: what a run records and how it is judged;
- this module: :class:`Stepper`, which holds the precomputation of one model on one span
  (its blocks, held inputs and edge transitions) and runs it for any number of seeds
  (:meth:`Stepper.run`) or closed by a law stepped per hold (:meth:`Stepper.run_law`), and
  the functions :func:`simulate`, :func:`simulate_many`, :func:`simulate_law` over it.

**What is exact.** For frozen coefficients the result is the exact response to the held noise,
the held thrust, drag and gust and the 50 Hz resonant burn (an oscillator state): no
integration error at all, whatever the frequency.

**Where it approximates.** (1) The interpolation of the slowly varying coefficients within
blocks (:mod:`lvctrl.sim._engine.blocks`); (2) thrust and drag held at their mid-sample values (they
vary by < 0.3 % over a hold); (3) with a force limit, saturation is decided on the force the
unsaturated loop would have at the middle of each hold, and the limited force is then held
over that hold (a 400 Hz sampled limiter: the model's definition, shared by the reference).
``tests/test_verify.py`` and ``tests/test_lateral_sim.py`` measure (1)-(2) against
``solve_ivp`` of the same equations with continuously varying coefficients
(:mod:`lvctrl.sim._verification.reference`).

>>> import lvctrl
>>> from lvctrl.sim._loops.axial import AxialModel
>>> veh = lvctrl.load_vehicle()
>>> model = AxialModel(lvctrl.design.shipped_design("passive_30hz"), veh)
>>> flight, fs = span_flight(veh, 8000, 8040)
>>> rec = simulate(model, flight, noise_draws(8000, 8040, 0, None), 20.0, samples=fs)
>>> rec.t_s.size, rec.diverged_at_s
(40, None)
"""

from __future__ import annotations

import numpy as np

from ...errors import DivergenceError, InputError
from ...flight._ascent import Flight
from .blocks import advance_block, cross_edge, schedule
from .edges import Edges, cached_edges, check_edge_memory, edge_transitions, frozen_check, keep_edges
from .kernels import block_runner
from .loop import VibrationModel
from .options import EarlyStop, EngineOptions, engine_options
from .pages import ordinary_pages
from .perhold import block_nodes, law_block
from .records import SimulationRecord, first_unphysical_hold
from .samples import FlightSamples, flight_samples, noise_draws, span_flight  # noqa: F401 - the doctest's

__all__ = ["Stepper", "simulate", "simulate_many", "simulate_law"]


def _free_pass_buffers(sched, z: np.ndarray) -> tuple:
    """Where the compiled block loop leaves the free pass of the block it hands back
    (:func:`~lvctrl.sim._engine.kernels.block_runner`'s ``free``): end states, forces, heads."""
    longest = int(np.max(np.subtract(sched.ends, sched.starts)))
    return np.empty_like(z), np.empty(z.shape[0] * longest), np.empty(z.shape[0] * longest)


def _handed_back(free: tuple, length: int) -> tuple:
    """``(z, ua, head)`` of the handed-back block of ``length`` holds, as :func:`advance_block`'s ``flown``."""
    seeds = free[0].shape[0]
    return free[0].copy(), free[1][:seeds * length].reshape(seeds, length), free[2][:seeds * length].reshape(
        seeds, length)


class Stepper:
    """One model on one span, precomputed: its coefficient blocks, held inputs and exact edge
    transitions (as pyyeti's ``SolveUnc`` precomputes a system and then runs it); run for any
    number of seeds (:meth:`run`) or closed by a law stepped per hold (:meth:`run_law`).

    Parameters
    ----------
    model : VibrationModel
        The closed loop of one axis (a :class:`lvctrl.sim._engine.sampled.SampledModel` for a digital
        controller; built with ``controller=OPEN_LOOP`` for :meth:`run_law`).
    flight : Flight
    t0 : float
        The span's start, s, on the hold grid.
    n : int
        The span's holds.
    samples : FlightSamples, optional
        The flight on this span's grid (computed if not given; share it between runs).
    saturation : bool
        Whether a run will have a force limit (the saturated holds' transitions are then
        built where a limit is reached).
    engine : EngineOptions, optional
        When the frozen coefficients are refreshed and the records' points per hold
        (:class:`lvctrl.sim._engine.options.EngineOptions`; default its defaults).
    records : tuple of str, optional
        The record names to keep (default all of ``model.record_names``; ``actuator_n`` is
        always kept, the limiter needs it).
    mean_squares : tuple of str
        The records whose continuous-time mean square over every hold is integrated exactly.
    cache_key : hashable, optional
        Names the model (e.g. its design and axis): the edges' transitions and the blocks'
        constants are kept for the session and reused by a later stepper of the same key on
        the same ``samples`` (:func:`lvctrl.sim._engine.edges.cached_edges`).
    """

    def __init__(self, model: VibrationModel, flight: Flight, t0: float, n: int, *,
                 samples: FlightSamples | None = None, saturation: bool = False,
                 engine: EngineOptions | None = None, records: tuple | None = None, mean_squares: tuple = (),
                 cache_key=None):
        opts = engine_options(engine)
        self.points = points = opts.points_per_hold
        if points > 1 and model.is_sampled:
            raise InputError(f"points_per_hold: got {points} with a digital controller; allowed: 1 (its records "
                             "at several points per hold are not built)")
        self.model, self.flight, self.t0, self.n = model, flight, float(t0), n
        self.saturation = bool(saturation)
        self.fs = fs = samples if samples is not None else flight_samples(flight, t0, n)
        self.sched = schedule(flight, fs, t0, refresh_tol=opts.refresh_tol, scale_tol=opts.scale_tol,
                              max_block_s=opts.max_block_s, controller_changes=model.controller_changes())
        self.extra = np.ascontiguousarray(model.extra_inputs(fs.mid, fs.thrust, fs.drag), dtype=float)
        names = tuple(model.record_names)
        if records is not None:
            unknown = sorted(set(records) - set(names))
            if unknown:
                raise InputError(f"records: got {unknown[0]!r}; allowed: {', '.join(names)}")
            keep = set(records) | {"actuator_n"}
            names = tuple(r for r in names if r in keep)
        self.names = names
        rows = [model.record_names.index(r) for r in names]
        asked = _integrated(mean_squares, names, "the records kept, " if records is not None else "")
        key = None if cache_key is None or samples is None else (
            cache_key, self.t0, n, opts.refresh_tol, opts.scale_tol, opts.max_block_s, self.saturation, names,
            asked, points)
        edges = cached_edges(key, fs)
        if edges is None:
            check_edge_memory(model.n, 2 + self.extra.shape[1], len(names), len(self.sched.starts) + 16, points,
                              model.design.name)
            with np.errstate(over="ignore", invalid="ignore"):  # a loop that overflows diverges at once
                edges = edge_transitions(model, fs, self.sched, flight.vehicle, n, flight.vehicle.environment
                                         .sample_time_s, self.saturation, rows, points,
                                         [names.index(r) for r in asked])
            keep_edges(key, fs, edges)
        self.edges: Edges = edges
        #: the records integrated (not a digital controller's, not one zero all through)
        self.ms_names = () if edges.ms_rows is None else tuple(names[i] for i in edges.ms_rows)
        self.lefts, self.ends = self.sched.block_edges
        # the compiled block loop's runs: per block, the end (exclusive) of the run of blocks from it
        # to the next event (the C loop flies one in a call), and the blocks' first holds
        nb, events = len(self.sched.starts), self.sched.events
        self.runs = [nb] * nb
        for bi in range(nb - 2, -1, -1):  # the next block after an event, or the span's end
            self.runs[bi] = bi + 1 if events[bi] else self.runs[bi + 1]
        self.hold_starts = np.asarray(list(self.sched.starts) + [self.sched.ends[-1]], dtype=np.int64)

    def blocks(self):
        """The span's blocks in order: ``(bi, b, e, left, end)``, the block's holds ``b .. e - 1``
        and the :class:`~lvctrl.sim._engine.edges.Transitions` at its two ends (the one block loop both
        runs take; :meth:`cross` carries the states across its end)."""
        for bi, (b, e) in enumerate(zip(self.sched.starts, self.sched.ends)):
            yield bi, b, e, self.edges.transitions(*self.lefts[bi]), self.edges.transitions(*self.ends[bi])

    def cross(self, bi: int, z: np.ndarray) -> None:
        """Carry the states ``z`` across the end of block ``bi`` (:func:`lvctrl.sim._engine.blocks.cross_edge`)."""
        m = self.model
        cross_edge(self.sched, self.fs, self.edges.coefs, bi, self.lefts, self.ends, z,
                   lambda zz, before, after: m.remap(zz, before, after), (m.idx["fm"], m.idx["fa"]))

    def initial_state(self) -> np.ndarray:
        """The model's state at the span's start (the resonant oscillator set if it burns)."""
        z = self.model.initial_state(self.flight, self.t0)
        if self.fs.res_on[0]:
            z[self.model.idx["res"]] = self.model.resonant_state(self.t0)
        return z

    def _limits(self, limits, seeds: int) -> np.ndarray | None:
        n = self.n
        if limits is None:
            return None
        if not self.saturation:
            raise InputError("limits: got a force limit for a stepper built with saturation=False")
        limits = np.broadcast_to(np.asarray(limits, dtype=float), (seeds, n)) if np.ndim(limits) == 0 or (
            np.ndim(limits) <= 2 and np.shape(limits)[-1] == n) else np.asarray(limits, dtype=float)
        if limits.shape != (seeds, n) or np.any(limits < 0) or not np.all(np.isfinite(limits)):
            raise InputError(f"limits: got shape {np.shape(limits)}; allowed: {n} finite values >= 0 N "
                             "(one per hold)")
        return limits

    def _record(self, rec, sat, hms, limits, done, diverged, on_divergence, **extra) -> SimulationRecord:
        """One seed's :class:`SimulationRecord`, cut at the first unphysical hold."""
        m, fs = self.model, self.fs
        what = None if diverged is None else f"{m.divergence_what} passed {m.divergence_bound:g}"
        done, diverged, what, limiter = first_unphysical_hold(
            rec[:done], None if hms is None else hms[:done], self.ms_names,
            None if limits is None else limits[:done], fs.edges, done, diverged, what, sat[:done])
        if diverged is not None and on_divergence == "raise" and not limiter:
            raise DivergenceError(m.design.name, diverged, what)
        nodes, k_a = extra.pop("nodes", None), extra.pop("node_start", 0)
        return SimulationRecord(t_s=fs.mid[:done], record=rec[:done], saturated=sat[:done], diverged_at_s=diverged,
                                n_blocks=len(self.sched.starts), names=self.names, gust=m.gust,
                                fairing_s=m.fairing_s, nodes=None if nodes is None else nodes[:max(done - k_a, 0)],
                                node_start=k_a, hold_mean_square=None if hms is None else hms[:done],
                                mean_square_names=self.ms_names, diverged_what=what, limiter_cut=limiter, **extra)

    def run(self, draws: np.ndarray, limits: np.ndarray | None = None, *, on_divergence: str = "stop",
            node_range: tuple | None = None, early: EarlyStop | None = None) -> list[SimulationRecord]:
        """The span flown for each of the noise realisations ``draws`` (N, n, 2) with the force
        limits ``limits`` (N, n) or (n,), N per hold (None: none); see :func:`simulate_many`."""
        if early is not None and not isinstance(early, EarlyStop):
            raise InputError(f"early: got {early!r}; allowed: an EarlyStop or None")
        early = early or EarlyStop()
        _check_divergence(on_divergence)
        draws = np.asarray(draws, dtype=float)
        if draws.ndim != 3 or draws.shape[1:] != (self.n, 2):
            raise InputError(f"draws: got shape {draws.shape}; allowed: (seeds, {self.n}, 2)")
        seeds, n, points = draws.shape[0], self.n, self.points
        limits = self._limits(limits, seeds)
        k_a, k_b = (0, n) if node_range is None else (max(0, int(node_range[0])), min(n, int(node_range[1])))
        if points > 1 and k_b <= k_a:
            raise InputError(f"node_range: got {node_range!r}; allowed: holds k_a < k_b within 0 .. {n}")
        with ordinary_pages():  # first touched by the recursion: no wait for a huge page
            hms = np.empty((seeds, n, len(self.ms_names))) if self.ms_names else None
            rec = np.empty((seeds, n, len(self.names)))
            sat = np.zeros((seeds, n), dtype=bool)
            nodes = np.empty((seeds, k_b - k_a, points + 1, len(self.names))) if points > 1 else None
        z = np.tile(self.initial_state(), (seeds, 1))
        with np.errstate(over="ignore", invalid="ignore"):  # a diverging seed is cut where it diverged
            results, settled, dropped = self._run_blocks(draws, z, rec, sat, limits, nodes, hms, k_a,
                                                         None if limits is None else early.saturated_holds,
                                                         early.abandon)
        frozen = self.edges.frozen()
        return [self._record(rec[s], sat[s], None if hms is None else hms[s], None if limits is None else limits[s],
                             done, diverged, on_divergence, frozen=frozen,
                             nodes=None if nodes is None else nodes[s], node_start=k_a, settled_at_s=settled[s],
                             abandoned_at_s=dropped[s])
                for s, (done, diverged) in enumerate(results)]

    def _run_blocks(self, draws, z, rec, sat, limits, nodes, mean_square, node_start, saturated_holds=None,
                    abandon=None):
        """Advance the span block by block, every seed through the same transitions; fills
        ``rec`` (N, holds, rows), ``sat`` (N, holds) (and ``nodes`` (N, holds', K + 1, rows) of
        the holds from ``node_start`` on, ``mean_square`` (N, holds, o)); returns, per seed,
        (holds done, the time the first of the reduced positions left the model's bound or
        became non-finite, or None), per seed the time it stopped at with more than
        ``saturated_holds`` holds at the limit (or None), and per seed the time it was stopped at
        because ``abandon`` asked for it or (with ``saturated_holds``) another seed settled or
        diverged (or None)."""
        sched, fs, edges, extra = self.sched, self.fs, self.edges, self.extra
        seeds, n = draws.shape[0], draws.shape[1]
        bound, npos = self.model.divergence_bound, self.model.n_plant // 2
        actuator_col = self.names.index("actuator_n")
        out, settled, n_sat = [(n, None)] * seeds, [None] * seeds, np.zeros(seeds, dtype=int)
        sums = None if abandon is None or not self.ms_names else np.zeros((seeds, len(self.ms_names)))
        active = np.arange(seeds)
        with np.errstate(over="ignore", invalid="ignore"):
            packs, ms_packs = edges.block_constants(self.lefts, self.ends, limits is not None)
        compiled = block_runner is not None and nodes is None  # the C block loop (not for dense records)
        free = _free_pass_buffers(sched, z) if compiled else None
        runner = None if not compiled else block_runner(
            self.hold_starts, packs, z, draws, sched.noise_gain, self.extra, rec, ms_packs, mean_square,
            None if limits is None else np.ascontiguousarray(limits), bound, npos, free)
        bi, nblocks, forced = 0, len(sched.starts), False
        while bi < nblocks:
            if compiled and not forced and active.size == seeds:
                bi, forced, stop = self._compiled_run(runner, bi, z, mean_square, sums, abandon)
                if stop == "end":
                    break
                if stop is not None:
                    return stop
                continue
            # the block as the compiled loop left it, flown freely (its records in place)
            flown = _handed_back(free, sched.ends[bi] - sched.starts[bi]) if forced else None
            forced = False
            b, e = sched.starts[bi], sched.ends[bi]
            left, end = self.edges.transitions(*self.lefts[bi]), self.edges.transitions(*self.ends[bi])
            every = active.size == seeds  # then views, written in place; else copies, put back
            sel = slice(None) if every else active
            rec_b = rec[:, b:e] if every else np.empty((active.size, e - b, rec.shape[2]))
            sat_b = sat[:, b:e] if every else np.zeros((active.size, e - b), dtype=bool)
            ms_b = None if ms_packs is None else mean_square[:, b:e] if every else \
                np.empty((active.size, e - b, mean_square.shape[2]))
            lo, hi = (b, b) if nodes is None else (max(b, node_start), min(e, node_start + nodes.shape[1]))
            starts = np.empty((active.size, e - b, z.shape[1])) if hi > lo else None
            z_new, head = advance_block(packs[bi], left, end, draws[sel, b:e], sched.noise_gain[b:e],
                                        extra[b:e], z[sel], None if limits is None else limits[sel, b:e],
                                        actuator_col, rec_b, sat_b, starts,
                                        None if ms_packs is None else ms_packs[bi], ms_b, npos=npos, flown=flown)
            if not every:
                rec[active, b:e], sat[active, b:e] = rec_b, sat_b
                if ms_b is not None:
                    mean_square[active, b:e] = ms_b
            if starts is not None:
                block = block_nodes(edges, self.lefts[bi], self.ends[bi], left, end, starts,
                                     draws[sel, b:e] * sched.noise_gain[b:e], extra[b:e], sat_b,
                                     None if limits is None else limits[sel, b:e], rec_b[..., actuator_col])
                nodes[sel, lo - node_start:hi - node_start] = block[:, lo - b:hi - b]
            z[sel] = z_new
            bad = ~(head <= bound)  # also NaN
            stopped = np.any(bad, axis=1) | ~np.all(np.isfinite(z_new), axis=1)
            for i in np.nonzero(stopped)[0]:
                # the hold that left the bound (ended outside it) is not kept: the records stop
                # before it, at the last hold that ended inside the bound
                j = int(np.argmax(bad[i])) if np.any(bad[i]) else e - b
                out[active[i]] = (max(b + j - 1, 0), float(fs.edges[b + j]))
            if saturated_holds is not None:
                n_sat[active] += np.count_nonzero(sat_b, axis=1)  # this block's, each active seed
                held = ~stopped & (n_sat[active] > saturated_holds)
                for i in np.nonzero(held)[0]:
                    out[active[i]], settled[active[i]] = (e, None), float(fs.edges[e])
                stopped |= held
                if np.any(stopped) and e < n:  # the design's verdict settled: not stable, whatever the rest do
                    dropped = [None] * seeds
                    for i in np.nonzero(~stopped)[0]:
                        out[active[i]], dropped[active[i]] = (e, None), float(fs.edges[e])
                    return out, settled, dropped
            active = active[~stopped]
            if sums is not None and active.size == seeds:  # every seed still flying: may it stop?
                sums += ms_b.sum(axis=1)
                if e < n and abandon(dict(zip(self.ms_names, sums.T)), n):
                    return [(e, None)] * seeds, settled, [float(fs.edges[e])] * seeds
            if e == n or active.size == 0:
                break
            self._cross_active(bi, z, active, seeds)
            bi += 1
        return out, settled, [None] * seeds

    def _compiled_run(self, runner, bi, z, mean_square, sums, abandon):
        """Blocks ``bi ..`` to the next event (``self.runs[bi]``) flown in one call of the compiled
        block loop for every seed (``runner``, the flight's
        :func:`~lvctrl.sim._engine.kernels.block_runner`); it stops before a block that needs the
        limiter or leaves the bound, which the caller then flies (``forced``; that block's free
        pass left in the runner's ``free``).  Returns ``(next block, forced, stop)``: ``stop``
        None to go on, ``"end"`` at the span's end, or the result of an ``abandon``."""
        sched, n, seeds, b1 = self.sched, self.n, z.shape[0], self.runs[bi]
        done = runner(bi, b1)
        for bj in range(bi, done):
            e = sched.ends[bj]
            if sums is not None:  # every seed still flying: may it stop?
                sums += mean_square[:, sched.starts[bj]:e].sum(axis=1)
                if e < n and abandon(dict(zip(self.ms_names, sums.T)), n):
                    return done, False, ([(e, None)] * seeds, [None] * seeds, [float(self.fs.edges[e])] * seeds)
        if done > bi and sched.ends[done - 1] == n:
            return done, False, "end"
        if done == b1:
            self.cross(b1 - 1, z)
        return done, done < b1, None

    def _cross_active(self, bi: int, z: np.ndarray, active: np.ndarray, seeds: int) -> None:
        if active.size == seeds:
            self.cross(bi, z)
            return
        zs = z[active]  # a copy: carried, then put back
        self.cross(bi, zs)
        z[active] = zs

    def run_law(self, draws: np.ndarray, law, limits: np.ndarray | None = None, *, on_divergence: str = "stop",
                frozen_model=None) -> SimulationRecord:
        """The span flown once (``draws`` (n, 2)) with the model's open loop closed by ``law``, a
        digital control law stepped once per hold; see :func:`simulate_law`."""
        _check_divergence(on_divergence)
        draws = np.asarray(draws, dtype=float)
        if draws.ndim != 2 or draws.shape != (self.n, 2):
            raise InputError(f"draws: got shape {draws.shape}; allowed: ({self.n}, 2)")
        n, model, fs, sched, extra = self.n, self.model, self.fs, self.sched, self.extra
        lim = self._limits(limits, 1)
        limits = None if lim is None else lim[0]
        ms_rows = self.edges.ms_rows or []
        sens = list(law.sensor_index)
        rec = np.empty((n, len(self.names)))
        sat = np.zeros(n, dtype=bool)
        hms = np.empty((n, len(ms_rows))) if ms_rows else None
        z = self.initial_state()
        state = {"x": law.initial_state(), "f": 0.0}
        done, diverged = n, None
        with np.errstate(over="ignore", invalid="ignore"):  # a law that overflows diverges there
            for bi, b, e, left, end in self.blocks():
                z, stop = law_block(law, sens, (left, end), z, b, e, draws, sched.noise_gain, extra, fs, limits,
                                     rec, sat, hms, state, model.n_plant // 2, model.divergence_bound)
                if stop is not None:
                    done, diverged = stop
                    break
                if e == n:
                    break
                self.cross(bi, z)
        frozen = None
        if frozen_model is not None:  # the law's linearisation closing the same open loop, at every edge
            frozen = frozen_check(frozen_model, [self.edges.coefs[key] for key in self.edges.keys], self.edges.ts)
        return self._record(rec, sat, hms, limits, done, diverged, on_divergence, frozen=frozen)


def simulate(model: VibrationModel, flight: Flight, draws: np.ndarray, t0: float, *,
             samples: FlightSamples | None = None, limits: np.ndarray | None = None,
             engine: EngineOptions | None = None, on_divergence: str = "stop") -> SimulationRecord:
    """Run ``model`` over ``len(draws)`` holds from ``t0`` (s); see the module notes.

    Parameters
    ----------
    model : VibrationModel
        The closed loop of one axis (axial or lateral).
    flight : Flight
    draws : ndarray, shape (n, 2)
        Standard-normal noise draws, one row per hold.
    t0 : float
        Start, s, on the hold grid.
    samples : FlightSamples, optional
        The flight on this span's grid (computed if not given; share it between runs).
    limits : ndarray, shape (n,), optional
        The sampled limiter's force limit in each hold, N; None: no limit.
    engine : EngineOptions, optional
        When the frozen coefficients are refreshed (:class:`~lvctrl.sim._engine.options.EngineOptions`).
    on_divergence : {"stop", "raise"}
        A run whose first four states leave ``model.divergence_bound`` stops there
        (``diverged_at_s`` set) or raises :class:`~lvctrl.errors.DivergenceError`.

    Returns
    -------
    SimulationRecord
        The records at every hold's middle (cut where the run diverged), the saturated holds,
        the hold mean squares and the frozen loop's stability at every block edge.
    """
    draws = np.asarray(draws, dtype=float)
    return simulate_many(model, flight, draws[None], t0, samples=samples,
                         limits=None if limits is None else np.asarray(limits, dtype=float)[None],
                         engine=engine, on_divergence=on_divergence)[0]


def _check_divergence(on_divergence: str) -> None:
    if on_divergence not in ("stop", "raise"):
        raise InputError(f"on_divergence: got {on_divergence!r}; allowed: 'stop', 'raise'")


def _integrated(mean_squares, names: tuple, kept: str = "") -> tuple:
    """The records of ``names`` whose hold mean squares ``mean_squares`` asks for, in
    ``names``' order, or a ``ValueError`` naming the first that is not among them."""
    asked = set(mean_squares)
    unknown = sorted(asked - set(names))
    if unknown:
        raise InputError(f"mean_squares: got {unknown[0]!r}; allowed: {kept}{', '.join(names)}")
    return tuple(r for r in names if r in asked)



def simulate_many(model: VibrationModel, flight: Flight, draws: np.ndarray, t0: float, *,
                  samples: FlightSamples | None = None, limits: np.ndarray | None = None,
                  engine: EngineOptions | None = None, on_divergence: str = "stop",
                  records: tuple | None = None, mean_squares: tuple = (), cache_key=None,
                  node_range: tuple | None = None, early: EarlyStop | None = None) -> list[SimulationRecord]:
    """:func:`simulate` of N noise realisations at once: ``draws`` (N, n, 2) (a
    :class:`Stepper` built and run).

    ``engine.points_per_hold`` (K, a power of two; default 1, the middle of each hold): each
    record also at K + 1 points of every hold, ``j T / K`` (``SimulationRecord.nodes``,
    ``.fine`` at K times the hold rate, ``.mean_square`` of a record not integrated the
    continuous-time mean square over each hold by Romberg's rule).

    ``cache_key``: a hashable naming the model (e.g. its design and axis): the edges'
    transitions and the blocks' constants, which do not depend on the noise, are kept for
    the session (:data:`lvctrl.sim._engine.edges.EDGE_CACHE_SIZE` sets) and reused by a later run of
    the same key on the same ``samples`` (another seed).

    ``mean_squares``: the record names whose continuous-time mean square over every hold
    is integrated exactly (``SimulationRecord.hold_mean_square``; see
    :mod:`lvctrl.sim._engine.hold`), whatever K.  A digital controller faster than the hold
    (:mod:`lvctrl.sim._engine.sampled`) has no such integral here: its records' mean squares are the
    samples'.

    ``node_range``: ``(k_a, k_b)``, the holds whose records at K points are
    kept (``SimulationRecord.window``; a shock spectrum's window): only those holds' nodes are
    computed and the records' RMS stay the exact hold integrals' (None: every hold's).

    ``early``: when the flights stop before the span's end
    (:class:`~lvctrl.sim._engine.options.EarlyStop`): with ``limits``, a seed stops once more
    than ``early.saturated_holds`` of its holds were at the limit
    (``SimulationRecord.settled_at_s``; a search's "held up by its limit"), and once one seed
    stopped so or diverged, so does every other (``abandoned_at_s``); ``early.abandon`` stops
    every seed when it says so.

    ``records``: the record names to keep (default all of ``model.record_names``;
    ``actuator_n`` is always kept, the limiter needs it): a study that only wants a few
    metrics of many flights records only what they are made of.

    The flight, the coefficient blocks and every transition are shared (computed once);
    the state is advanced seed by seed through them; each seed has its own limiter
    (``limits`` (N, n) or (n,)) and its own divergence.  Each record equals the one
    :func:`simulate` gives for that seed alone.

    Parameters
    ----------
    model : VibrationModel
        The closed loop of one axis (axial or lateral).
    flight : Flight
        The ascent the coefficients follow.
    draws : numpy.ndarray, shape (N, n, 2)
        Each seed's standard-normal draws, one row per hold.
    t0 : float
        Start, s, on the hold grid.
    samples : FlightSamples, optional
        The flight on this span's grid (computed if not given).
    limits : numpy.ndarray, shape (N, n) or (n,), optional
        The sampled limiter's force limit in each hold, N; None: no limit.
    engine : EngineOptions, optional
        When the frozen coefficients are refreshed, and the records' points per hold K (above;
        :class:`~lvctrl.sim._engine.options.EngineOptions`).
    on_divergence : {"stop", "raise"}
        As :func:`simulate`.
    records : tuple of str, optional
        The record names to keep (above).
    mean_squares : tuple of str
        The records whose hold mean squares are integrated exactly (above).
    cache_key : hashable, optional
        Keeps the edges' transitions for the session under this name (above).
    node_range : (int, int), optional
        The holds whose records at K points are kept (above).
    early : EarlyStop, optional
        When the flights stop before the span's end (above; default never).

    Returns
    -------
    list of SimulationRecord
        One per seed, in the draws' order, each :func:`simulate`'s for that seed alone.
    """
    engine = engine_options(engine)
    _check_divergence(on_divergence)
    draws = np.asarray(draws, dtype=float)
    if draws.ndim != 3 or draws.shape[2] != 2:
        raise InputError(f"draws: got shape {draws.shape}; allowed: (seeds, holds, 2)")
    stepper = Stepper(model, flight, t0, draws.shape[1], samples=samples, saturation=limits is not None,
                      engine=engine, records=records, mean_squares=mean_squares, cache_key=cache_key)
    return stepper.run(draws, limits, on_divergence=on_divergence, node_range=node_range, early=early)


def simulate_law(model: VibrationModel, flight: Flight, draws: np.ndarray, t0: float, law, *,
                 samples: FlightSamples | None = None, limits: np.ndarray | None = None,
                 engine: EngineOptions | None = None, mean_squares: tuple = (), on_divergence: str = "stop",
                 frozen_model=None) -> SimulationRecord:
    """Run ``model``'s open loop (built with ``controller=OPEN_LOOP``) closed by ``law``, a
    digital control law stepped once per hold in Python: any law, nonlinear or adaptive.

    At each hold's start the law reads the plant outputs ``y = Yz z + Yu u + Ya f`` (its
    ``sensor_index`` rows; the force ``f`` it is about to hold appears in ``y`` through an
    accelerometer's feed-through, a scalar loop ``law.force`` solves) and returns the
    force, held over the hold (clamped at ``limits``, N per hold, if given: a saturated
    hold), then advances its own state (``law.update``).  The plant moves over the hold
    exactly with the force held: the engine's transitions of the loop opened at the force
    (:meth:`lvctrl.sim._engine.edges.Transitions.ensure_saturation`), interpolated across each block as
    the engine interpolates them, the records at mid-hold and the hold mean squares
    (``mean_squares``) the engine's own.  ``law`` has ``sensor_index``, ``initial_state()``,
    ``force(t, x, y0, ya, f_guess)`` (``y = y0 + ya f``) and ``update(t, x, y)``
    (:class:`lvctrl.sim._loops.nonlinear.NonlinearLaw` adapts a python-control ``nlsys``).
    About 85 us of Python per hold (a 90 s flight in about 3 s; the law itself is called two or
    three times a hold when its sensor feels the force).  ``frozen_model``: the law's
    linearisation closing the same open loop, whose frozen stability is checked at every edge.

    Parameters
    ----------
    model : VibrationModel
        The open loop (built with ``controller=OPEN_LOOP``).
    flight : Flight
        The ascent the coefficients follow.
    draws : numpy.ndarray, shape (n, 2)
        The standard-normal draws, one row per hold.
    t0 : float
        Start, s, on the hold grid.
    law : object
        The control law (above).
    samples : FlightSamples, optional
        The flight on this span's grid (computed if not given).
    limits : numpy.ndarray, shape (n,), optional
        The force limit in each hold, N; None: no limit.
    engine : EngineOptions, optional
        When the frozen coefficients are refreshed (its ``points_per_hold`` 1: a law's records
        are at mid-hold).
    mean_squares : tuple of str
        The records whose hold mean squares are integrated exactly.
    on_divergence : {"stop", "raise"}
        As :func:`simulate`.
    frozen_model : VibrationModel, optional
        The law's linearisation closing the same open loop (its frozen stability checked).

    Returns
    -------
    SimulationRecord
        As :func:`simulate`'s.
    """
    engine = engine_options(engine)
    if engine.points_per_hold != 1:
        raise InputError(f"engine: got points_per_hold={engine.points_per_hold} for a law stepped per hold; "
                         "allowed: 1 (its records are at mid-hold)")
    _check_divergence(on_divergence)
    draws = np.asarray(draws, dtype=float)
    if draws.ndim != 2 or draws.shape[1] != 2:
        raise InputError(f"draws: got shape {draws.shape}; allowed: (holds, 2)")
    stepper = Stepper(model, flight, t0, draws.shape[0], samples=samples, saturation=True,
                      engine=engine, mean_squares=mean_squares)
    return stepper.run_law(draws, law, limits, on_divergence=on_divergence, frozen_model=frozen_model)
