r"""Time-varying modes of the axial chain, tracked by shape.

At each instant the four elastic modes come from the eigenvalues of the reduced
state matrix (damped: :math:`\lambda = -\zeta\omega \pm j\omega\sqrt{1-\zeta^2}`, so
``freq_hz = |lambda| / 2 pi`` and ``zeta = -Re(lambda) / |lambda|``) and their
shapes from the position part of the eigenvectors, mapped back to all five
components.

**Tracking by shape.**  A sorted list of frequencies swaps names whenever two
modes pass each other; lvctrl instead names each mode by its shape, at every
instant, from where it stores its strain energy,
:math:`E_j = k_j (\phi_{j+1} - \phi_j)^2`: the mode with the largest share in
the sub-component spring is ``sub``, of the others the one with the largest
share in the isolator is ``isolator``, the remaining two are the launch-vehicle
modes ``lv1`` and ``lv2`` (lower and higher; they never approach each other).
So the second LV mode keeps its name as it sweeps up through the isolator
(near 10 s with a 29 Hz isolator) and through the 50 Hz sub-component (near
60 s), instead of handing it to the mode it passes.  The name follows the
character, not the continuous branch: across a strongly coupled near-crossing
(veering) the two branches exchange shapes and the labelled frequency curves
jump by the gap there.  ``ModeHistory.purity`` (the share of a mode's energy in
its own springs) and ``ModeHistory.continuity`` (the mass-weighted modal
assurance criterion between a mode's shapes at neighbouring instants,
:math:`\mathrm{MAC}_{ab} = |\phi_a^H M \phi_b|^2 / (\phi_a^H M \phi_a\,\phi_b^H M \phi_b)`)
show where that happens: purity near 0.5 and continuity well below 1.

>>> import numpy as np
>>> h = modes([0.0, 50.0], isolator_hz=30.0)
>>> h.labels
('lv1', 'lv2', 'isolator', 'sub')
>>> np.round(h.freq_hz, 1).tolist()  # Hz, at 0 and 50 s
[[12.5, 28.7, 31.7, 50.0], [14.6, 43.5, 31.6, 50.0]]
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._outputs import csv_rows
from .._provenance import provenance
from ..errors import InputError
from ._axial import FIVE_COMPONENTS, AxialChain, resolve_isolator
from ._chain import check_axis
from ._inertia import kept_lateral_properties
from ._lateral import LateralChain, chain_arrays, check_lateral
from ._massprops import check_flight_time, component_masses
from ._structure import AxialLayout, reduction
from ._vehicle import Vehicle, resolve_vehicle

__all__ = [
    "ModeHistory", "Crossing", "modes", "chain_modes", "label_by_energy", "MODE_LABELS", "mac_matrix",
]

#: Labels of the four axial elastic modes, in the order of :class:`ModeHistory` columns.
MODE_LABELS = ("lv1", "lv2", "isolator", "sub")


def chain_modes(chain: AxialChain | LateralChain) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Damped modes of one chain (axial or lateral), in ascending frequency.

    Returns
    -------
    freq_hz : ndarray, shape (N - 1,)
        Undamped natural frequencies ``|lambda| / 2 pi``, Hz (4 for the thesis's chain).
    damping_ratio : ndarray, shape (N - 1,)
    shapes : ndarray, shape (N, N - 1), complex
        Mode shapes over all N coordinates (positions, or rotations for a lateral
        chain), phase-aligned so the largest entry is real and positive, scaled to unit
        modal mass (inertia).

    An overdamped mode (a pair of real roots ``l1, l2``) has ``omega = sqrt(l1 l2)`` and a
    damping ratio ``-(l1 + l2) / (2 omega) >= 1``.
    """
    f, z, shapes = stacked_modes(chain.mass_matrix()[None], chain.stiffness_n_m[None],
                                 chain.damping_n_s_m[None], getattr(chain, "layout", FIVE_COMPONENTS))
    return f[0], z[0], shapes[0]


def stacked_modes(mass: np.ndarray, stiffness: np.ndarray, damping: np.ndarray,
                  layout: AxialLayout = FIVE_COMPONENTS) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`chain_modes` of E structures at once: mass (inertia) matrices (E, N, N), spring
    and damper values (E, S) on ``layout``'s incidence (default the five-component chain,
    which the lateral chain shares); frequencies and damping ratios (E, N - 1), shapes
    (E, N, N - 1).

    The reduced state matrix eliminates ``layout.eliminate`` by ``(M r) . x = 0``
    (:func:`~lvctrl.model._structure.reduction`) and its eigenvalues come from one stacked
    ``numpy.linalg.eig``.
    """
    t = reduction(layout.weights(mass), layout.eliminate)
    tt = np.swapaxes(t, 1, 2)
    mr = tt @ mass @ t
    e, h = mass.shape[0], t.shape[2]
    a = np.zeros((e, 2 * h, 2 * h))
    a[:, :h, h:] = np.eye(h)
    a[:, h:, :h] = -np.linalg.solve(mr, tt @ layout.spring_matrix(stiffness) @ t)
    a[:, h:, h:] = -np.linalg.solve(mr, tt @ layout.spring_matrix(damping) @ t)
    lam, vec = np.linalg.eig(a)
    osc = lam.imag > 0
    count = osc.sum(axis=1)
    order = np.argsort(np.where(osc, np.abs(lam), np.inf), axis=1, kind="stable")[:, :h]
    vec = np.take_along_axis(vec[:, :h, :], order[:, None, :], axis=2)
    lam = np.take_along_axis(lam, order, axis=1)
    omega = np.abs(lam)
    zeta = -lam.real / np.where(omega > 0, omega, 1.0)
    for i in np.nonzero(count != h)[0]:  # overdamped modes: pairs of real roots
        omega[i], zeta[i], vec[i] = _with_overdamped(*np.linalg.eig(a[i]), h)
    shapes = t @ vec
    big = np.argmax(np.abs(shapes), axis=1)
    top = np.take_along_axis(shapes, big[:, None, :], axis=1)
    shapes = shapes * (np.abs(top) / top)
    modal_mass = np.einsum("eim,eij,ejm->em", shapes.conj(), mass, shapes).real
    shapes = shapes / np.sqrt(modal_mass)[:, None, :]
    return omega / (2 * np.pi), zeta, shapes


def _with_overdamped(lam: np.ndarray, vec: np.ndarray, h: int):
    """``(omega, zeta, position shapes)`` of one structure (the eigenvalues ``lam`` and vectors
    ``vec`` of its 2h-state matrix) some of whose modes are overdamped: a pair of real roots
    ``l1, l2`` is the mode ``omega = sqrt(l1 l2)``, ``zeta = -(l1 + l2) / (2 omega) >= 1``, its
    shape the slower root's eigenvector; the real roots are paired in order of magnitude.
    Sorted by ``omega``."""
    osc = np.nonzero(lam.imag > 0)[0]
    real = np.nonzero(np.abs(lam.imag) <= 1e-9 * np.maximum(np.abs(lam), 1.0))[0]
    real = real[np.argsort(np.abs(lam[real]))]
    if osc.size + real.size // 2 != h or real.size % 2:
        raise InputError(f"the chain has {osc.size} underdamped and {real.size} real roots, expected {h} modes "
                         f"(eigenvalues {np.sort_complex(lam)!r})")
    om, ze, shapes = [], [], []
    for k in osc:
        om.append(abs(lam[k]))
        ze.append(-lam[k].real / abs(lam[k]))
        shapes.append(vec[:h, k])
    for j in range(0, real.size, 2):
        l1, l2 = lam[real[j]].real, lam[real[j + 1]].real
        w = np.sqrt(l1 * l2)
        om.append(w)
        ze.append(-(l1 + l2) / (2 * w))
        shapes.append(vec[:h, real[j]].real.astype(complex))
    order = np.argsort(om, kind="stable")
    return np.array(om)[order], np.array(ze)[order], np.array(shapes).T[:, order]


def mac_matrix(a: np.ndarray, b: np.ndarray, masses_kg: np.ndarray) -> np.ndarray:
    """Mass-weighted MAC between the columns of ``a`` and ``b`` (both N x n).

    ``masses_kg``: the N masses, or a full N x N mass (inertia) matrix.
    """
    w = np.diag(masses_kg) if np.ndim(masses_kg) == 1 else np.asarray(masses_kg)
    cross = np.abs(a.conj().T @ w @ b) ** 2
    na = np.einsum("im,ij,jm->m", a.conj(), w, a).real
    nb = np.einsum("im,ij,jm->m", b.conj(), w, b).real
    return cross / np.outer(na, nb)


def label_by_energy(
    chain: AxialChain | LateralChain, shapes: np.ndarray, freq_hz: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Order (indices into the given modes) for the layout's labels (thesis: lv1, lv2,
    isolator, sub), and purity: the share of each labelled mode's strain energy in its own
    springs."""
    order, purity = stacked_labels(chain.stiffness_n_m[None], shapes[None], np.asarray(freq_hz)[None],
                                   getattr(chain, "layout", FIVE_COMPONENTS))
    return order[0], purity[0]


def stacked_labels(stiffness: np.ndarray, shapes: np.ndarray, freq_hz: np.ndarray,
                   layout: AxialLayout = FIVE_COMPONENTS) -> tuple[np.ndarray, np.ndarray]:
    """:func:`label_by_energy` of E instants at once: spring values (E, S), shapes
    (E, N, N - 1), frequencies (E, N - 1); the orders and purities (E, N - 1), columns in
    ``layout.mode_labels`` order.

    Each payload spring (in order) takes the mode with the largest share of its strain
    energy there, of the others the isolator takes the one with the largest share in the
    isolator, and the rest, sorted by frequency, are the launch-vehicle modes lv1 .. lvL.
    """
    diff = layout.incidence @ shapes.real  # (E, S springs, modes)
    energy = stiffness[:, :, None] * diff**2
    share = energy / energy.sum(axis=1, keepdims=True)
    e, n_modes = share.shape[0], share.shape[2]
    rows = np.arange(e)
    taken = np.zeros((e, n_modes), dtype=bool)
    kinds = layout.kinds
    payload_rows = [j for j, k in enumerate(kinds) if k == "payload"]
    picks = []
    for j in payload_rows + [layout.isolator_row]:
        s = np.where(taken, -np.inf, share[:, j])
        pick = np.argmax(s, axis=1)
        taken[rows, pick] = True
        picks.append(pick)
    n_lv = n_modes - len(picks)
    rest = np.sort(np.where(~taken, np.arange(n_modes), n_modes), axis=1)[:, :n_lv]
    f_rest = np.take_along_axis(freq_hz, rest, axis=1)
    lv = np.take_along_axis(rest, np.argsort(f_rest, axis=1, kind="stable"), axis=1)
    order = np.column_stack([lv, picks[-1], *picks[:-1]]) if picks[:-1] else np.column_stack([lv, picks[-1]])
    structure = [j for j, k in enumerate(kinds) if k == "structure"]
    own = [structure] * n_lv + [[layout.isolator_row]] + [[j] for j in payload_rows]
    purity = np.column_stack([share[rows, :, order[:, m]][:, own[m]].sum(axis=1) for m in range(n_modes)])
    return order, purity


@dataclass(frozen=True)
class Crossing:
    """A tracked mode passing a reference frequency.

    Attributes
    ----------
    mode : str
        The mode (one of the history's labels).
    target : str
        The reference it passes (``isolator``, ``50 Hz``, ...).
    target_hz : float
        The reference's frequency, Hz.
    t_s : float
        When, s of flight (interpolated between the instants).
    direction : {"up", "down"}
        Whether the mode's frequency rises or falls through it.
    at_event : bool
        A mass step (staging, jettison) lies inside the interval: a jump, not a sweep.
    """

    mode: str
    target: str
    target_hz: float
    t_s: float
    direction: str  # "up" or "down"
    at_event: bool  # a mass step (staging, jettison) lies inside the interval


@dataclass(frozen=True, eq=False)
class ModeHistory:
    """Tracked modes (axial, or lateral rocking) over a set of flight instants.

    For ``axis == "lateral"`` the shapes are rotations and ``isolator`` is the
    payload rocking on the isolator ring.

    Attributes
    ----------
    t_s : ndarray, shape (n,)
    freq_hz, damping_ratio : ndarray, shape (n, 4)
        Columns in :data:`MODE_LABELS` order (tracked by shape).
    shapes : ndarray, shape (n, 5, 4), complex
        Unit-modal-mass shapes over the five components, columns as above.
    sorted_freq_hz : ndarray, shape (n, 4)
        The same frequencies sorted per row (what a plain eigen-solve gives).
    purity : ndarray, shape (n, 4)
        Share of each mode's strain energy in its own springs (LV springs for
        ``lv1``/``lv2``, the isolator, the sub-component spring).
    continuity : ndarray, shape (n, 4)
        MAC between each mode's shape and its shape at the previous instant
        (1 at the first instant); well below 1 where a label changes branch.
    isolator_hz, isolator_damping_ratio : float
    reference_hz : dict
        The frequencies crossings are reported against.
    event_times_s : tuple of float
        Mass steps inside the span (staging, jettison).
    provenance : lvctrl._provenance.Provenance
        What made it: the vehicle by name and content hash, lvctrl's version.
    labels : tuple of str
        The modes' names, the columns' order (:data:`MODE_LABELS` for the thesis's vehicle).
    axis : {"axial", "lateral"}
        Which model's modes.
    """

    t_s: np.ndarray
    freq_hz: np.ndarray
    damping_ratio: np.ndarray
    shapes: np.ndarray
    sorted_freq_hz: np.ndarray
    purity: np.ndarray
    continuity: np.ndarray
    isolator_hz: float
    isolator_damping_ratio: float
    reference_hz: dict
    event_times_s: tuple
    labels: tuple = MODE_LABELS
    axis: str = "axial"
    provenance: object = None

    def __getitem__(self, label: str) -> np.ndarray:
        """Frequency history (Hz) of the mode called ``label``."""
        if label not in self.labels:
            raise KeyError(f"mode label {label!r} unknown; allowed: {', '.join(self.labels)}")
        return self.freq_hz[:, self.labels.index(label)]

    def crossings(self) -> list[Crossing]:
        """Every instant a tracked mode passes a reference frequency.

        A mode is not checked against its own nominal (``sub`` against the
        sub-component frequency, ``isolator`` against the isolator frequency);
        the resonant-burn line is only checked while it burns.

        Returns
        -------
        list of Crossing
            In time order.
        """
        own = {"sub_component": "sub", "isolator": "isolator"}
        out = []
        for target, (hz, t_max) in self.reference_hz.items():
            for m, label in enumerate(self.labels):
                if own.get(target) == label:
                    continue
                ref = np.broadcast_to(np.asarray(hz, dtype=float), self.t_s.shape)
                d = self.freq_hz[:, m] - ref
                for k in range(len(self.t_s) - 1):
                    if d[k] == 0.0 or d[k] * d[k + 1] > 0.0:
                        continue
                    t0, t1 = self.t_s[k], self.t_s[k + 1]
                    w = d[k] / (d[k] - d[k + 1])
                    tc = t0 + (t1 - t0) * w
                    if tc >= t_max:
                        continue
                    at_event = any(t0 < te <= t1 for te in self.event_times_s)
                    out.append(Crossing(label, target, float(ref[k] + w * (ref[k + 1] - ref[k])),
                                        float(tc), "up" if d[k + 1] > d[k] else "down", at_event))
        return sorted(out, key=lambda c: (c.t_s, c.mode))

    def to_csv(self, path: str | Path) -> None:
        """Write ``t_s,lv1_hz,lv2_hz,isolator_hz,sub_hz`` and the damping ratios, after a first
        ``#`` line naming what made them.

        Parameters
        ----------
        path : str or path
            Where the CSV is written (through a temporary file renamed into place).
        """
        with csv_rows(path, self.provenance) as w:
            w.writerow(["t_s", *(f"{m}_hz" for m in self.labels),
                        *(f"{m}_zeta" for m in self.labels)])
            for k, t in enumerate(self.t_s):
                w.writerow([f"{t:.6g}", *(f"{f:.6f}" for f in self.freq_hz[k]),
                            *(f"{z:.6g}" for z in self.damping_ratio[k])])

    def table(self) -> str:
        """A fixed-width text table of the tracked frequencies (each column as wide as its
        label, at least 12 characters).

        Returns
        -------
        str
            One row per instant: ``t_s`` and each mode's frequency, Hz.
        """
        width = [max(12, len(m) + 3) for m in self.labels]
        head = f"{'t_s':>8} " + " ".join(f"{m + '_hz':>{w}}" for m, w in zip(self.labels, width))
        rows = [head, "-" * len(head)]
        for k, t in enumerate(self.t_s):
            rows.append(f"{t:8.2f} " + " ".join(f"{f:{w}.4f}" for f, w in zip(self.freq_hz[k], width)))
        return "\n".join(rows)

    def plot(self, path: str | Path | None = None):
        """Frequency vs time of each tracked mode; see :func:`~lvctrl.plotting._flight.plot_modes`.

        Parameters
        ----------
        path : str or path, optional
            Where the figure is written (None: returned open).

        Returns
        -------
        matplotlib.figure.Figure
            The figure (written to ``path`` and closed when a path is given).
        """
        from ..plotting import plot_modes

        return plot_modes(self, path)


def _stacked_chains(t: np.ndarray, iso_hz: float, zeta: float, veh: Vehicle, axis: str,
                    reading: str | None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mass (inertia) matrices (E, 5, 5), springs and dampers (E, 4) of the axial or lateral
    chain at each of ``t``: what :func:`~lvctrl.model._axial.axial_chain` and
    :func:`~lvctrl.model._lateral.lateral_chain` give one instant at a time."""
    if axis == "lateral":
        arr = chain_arrays(kept_lateral_properties(t, veh), isolator_hz=iso_hz, damping_ratio=zeta,
                           vehicle=veh, reading=reading)
        mass, k, c = arr["inertia_matrix"], arr["stiffness_n_m"], arr["damping_n_s_m"]
    else:
        lay = veh.axial_layout
        cm = component_masses(t, veh)
        mass = lay.mass_matrices(cm.as_array(), cm.stage_index)
        k1, c1 = lay.spring_values(iso_hz, zeta)
        k, c = np.broadcast_to(k1, (t.size, k1.size)), np.broadcast_to(c1, (t.size, c1.size))
    if not (np.all(np.isfinite(mass)) and np.all(k > 0) and np.all(c >= 0)):
        raise InputError(f"vehicle {veh.name!r}: the {axis} chain has a non-finite mass or a spring "
                         "<= 0 (or damper < 0) in the times asked; allowed: finite masses, springs > 0")
    return mass, k, c


def _event_times(veh: Vehicle) -> list[float]:
    times = [s.separation_s for s in veh.stages[:-1]] + [veh.fairing.jettison_s]
    return sorted(set(times))


def modes(
    times,
    *,
    isolator_hz: float | None = None,
    damping_ratio: float | None = None,
    vehicle: Vehicle | str | None = None,
    axis: str = "axial",
    reading: str | None = None,
) -> ModeHistory:
    """Natural frequencies, damping ratios and shapes of the axial or lateral modes over time.

    Parameters
    ----------
    times : array_like
        Increasing flight times, s, in ``[0, vehicle.end_s)``.  Tracking
        compares neighbouring instants, so sample finely enough that shapes
        change little from one to the next (1 s is ample over stage 1).
    isolator_hz : float, optional
        Isolator frequency, Hz (> 0); default the baseline hard mount.
    damping_ratio : float, optional
        Isolator damping ratio in [0, 1).
    vehicle : Vehicle or path, optional
    axis : {"axial", "lateral"}
        ``"lateral"``: the rocking chain of ``lvctrl.lateral`` (the vehicle's
        ``[lateral] reading``), labelled the same way by where each mode stores
        its strain energy (``isolator``: the payload rocking on its ring).
    reading : {"ring", "thesis"}, optional
        Lateral only: the interface ring law (default the vehicle's).

    Returns
    -------
    ModeHistory
    """
    check_axis(axis, reading)
    veh = resolve_vehicle(vehicle)
    iso_hz, zeta_iso = resolve_isolator(veh, isolator_hz, damping_ratio)
    t = np.atleast_1d(check_flight_time("times", times, veh))
    if t.ndim != 1 or t.size == 0:
        raise InputError(f"times: got shape {t.shape}; allowed: a non-empty 1-D sequence of times in s")
    if np.any(np.diff(t) <= 0):
        raise InputError(f"times: got {t!r}; allowed: strictly increasing times")
    if axis == "lateral":
        check_lateral(veh)
    mass, k, c = _stacked_chains(t, iso_hz, zeta_iso, veh, axis, reading)
    layout = veh.axial_layout if axis == "axial" else veh.rocking.layout
    sorted_freq, z, s = stacked_modes(mass, k, c, layout)
    order, purity = stacked_labels(k, s, sorted_freq, layout)
    freq = np.take_along_axis(sorted_freq, order, axis=1)
    zeta = np.take_along_axis(z, order, axis=1)
    shapes = np.take_along_axis(s, order[:, None, :], axis=2)
    # the diagonal of the mass-weighted MAC (mac_matrix) between neighbouring instants
    continuity = np.ones(freq.shape)
    a, b, w = shapes[:-1], shapes[1:], mass[1:]
    cross = np.abs(np.einsum("eim,eij,ejm->em", a.conj(), w, b)) ** 2
    na = np.einsum("eim,eij,ejm->em", a.conj(), w, a).real
    nb = np.einsum("eim,eij,ejm->em", b.conj(), w, b).real
    continuity[1:] = cross / (na * nb)
    env = veh.environment
    reference = {
        "sub_component": (veh.payload.sub_freq_hz, np.inf),
        "resonant_burn": (env.resonant_burn_hz, env.resonant_burn_end_s),
        # the isolator: the axial isolator frequency, or, laterally, the payload's own
        # rocking on its ring (the mode labelled isolator) at each instant
        "isolator": (iso_hz if axis == "axial" else freq[:, layout.mode_labels.index("isolator")].copy(),
                     np.inf),
        "gnc_floor": (veh.lateral.gnc_floor_hz, np.inf),
    }
    events = tuple(te for te in _event_times(veh) if t[0] < te <= t[-1])
    return ModeHistory(
        t_s=t, freq_hz=freq, damping_ratio=zeta, shapes=shapes, sorted_freq_hz=sorted_freq,
        purity=purity, continuity=continuity,
        isolator_hz=iso_hz, isolator_damping_ratio=zeta_iso,
        reference_hz=reference, event_times_s=events, axis=axis, labels=layout.mode_labels,
        provenance=provenance(None, veh),
    )

