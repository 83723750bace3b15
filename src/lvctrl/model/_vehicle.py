"""The launch vehicle as data: frozen, validated dataclasses and the TOML loader.

The thesis vehicle (Table 1 and the Simulink masks, see
``shared/reference/thesis-model.md``) ships as ``lvctrl/data/thesis.toml``;
:func:`load_vehicle` reads it, or a user's own file of the same form (``extends`` and a
payload of one's own: :mod:`lvctrl.model._documents`).

>>> veh = load_vehicle()
>>> veh.payload.mass_kg, len(veh.stages)
(1780.0, 4)
"""

from __future__ import annotations

import dataclasses
import functools
import tomllib
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path

from .._provenance import DefaultsWarning, vehicle_defaults
from .._validation import read_toml, require, require_fields, table_to_dataclass
from ..errors import FileFormatError, InputError
from ._documents import SHIPPED_VEHICLES, own_payload_chain, parent_document, resolve_extends
from ._rocking import RockingLayout, five_component_rocking, rocking_from_chain
from ._structure import (
    AxialLayout,
    ChainSpec,
    chain_from_dict,
    five_component_layout,
    isolator_stiffness_damping,
)

__all__ = [
    "Stage",
    "Fairing",
    "Payload",
    "Structure",
    "IsolatorDefaults",
    "Earth",
    "Atmosphere",
    "Ascent",
    "Environment",
    "Lateral",
    "Vehicle",
    "load_vehicle",
    "resolve_vehicle",
    "DEFAULT_VEHICLE_NAME",
    "SHIPPED_VEHICLES",
]

DEFAULT_VEHICLE_NAME = "thesis.toml"

@dataclass(frozen=True)
class Stage:
    """One solid-rocket stage (thesis Table 1, thrust from the St-n Thrust blocks).

    Thrust while burning is ``thrust_sl_n + (1 - P/P0) thrust_backpressure_n``,
    tailing off as ``T exp(-(t - t_to))`` over the last ``tailoff_s`` of the burn.
    The stage is the operating component pair (Lower, Upper) from the previous
    stage's separation until its own ``separation_s``.
    """

    name: str
    length_m: float
    diameter_m: float
    total_mass_kg: float
    propellant_kg: float
    case_kg: float
    nozzle_kg: float
    mass_flow_kg_s: float
    burn_time_s: float
    grain_diameter_m: float
    propellant_density_kg_m3: float
    case_density_kg_m3: float
    case_wall_m: float
    ignition_s: float
    separation_s: float
    thrust_sl_n: float
    thrust_backpressure_n: float
    tailoff_s: float

    def __post_init__(self):
        require_fields(self, "positive", "length_m", "diameter_m", "total_mass_kg", "propellant_kg",
                       "case_kg", "mass_flow_kg_s", "burn_time_s", "grain_diameter_m",
                       "propellant_density_kg_m3", "case_density_kg_m3", "case_wall_m")
        require_fields(self, "nonnegative", "nozzle_kg", "ignition_s", "thrust_sl_n",
                       "thrust_backpressure_n", "tailoff_s")
        parts = self.propellant_kg + self.case_kg + self.nozzle_kg
        require(
            abs(parts - self.total_mass_kg) <= 1e-3 * self.total_mass_kg,
            "total_mass_kg", self.total_mass_kg,
            f"propellant + case + nozzle = {parts:g} kg within 0.1 %",
        )
        burned = self.mass_flow_kg_s * self.burn_time_s
        require(
            burned <= self.propellant_kg * (1 + 1e-4),
            "mass_flow_kg_s", self.mass_flow_kg_s,
            f"at most propellant_kg / burn_time_s = {self.propellant_kg / self.burn_time_s:g} kg/s",
        )
        require(
            self.separation_s >= self.burnout_s, "separation_s", self.separation_s,
            f">= burn-out at ignition_s + burn_time_s = {self.burnout_s:g} s",
        )
        require(
            self.tailoff_s <= self.burn_time_s, "tailoff_s", self.tailoff_s,
            f"<= burn_time_s = {self.burn_time_s:g} s",
        )

    @property
    def burnout_s(self) -> float:
        """Time the propellant is exhausted, s."""
        return self.ignition_s + self.burn_time_s

    @property
    def burned_kg(self) -> float:
        """Propellant burned over the whole burn, kg (mass flow x burn time)."""
        return self.mass_flow_kg_s * self.burn_time_s


@dataclass(frozen=True)
class Fairing:
    """Payload fairing, part of the Inert component until jettison."""

    mass_kg: float
    length_m: float
    diameter_m: float
    jettison_s: float

    def __post_init__(self):
        require_fields(self, "positive", "length_m", "diameter_m")
        require_fields(self, "nonnegative", "mass_kg", "jettison_s")


@dataclass(frozen=True)
class Payload:
    """The satellite (Payload component) and its Sub-component 1 (thesis Fig. 4)."""

    mass_kg: float
    length_m: float
    diameter_m: float
    sub_mass_kg: float
    sub_freq_hz: float
    sub_damping_ratio: float

    def __post_init__(self):
        require_fields(self, "positive", "mass_kg", "length_m", "diameter_m", "sub_mass_kg")
        require_fields(self, "frequency", "sub_freq_hz")
        require(
            self.sub_mass_kg < self.mass_kg, "sub_mass_kg", self.sub_mass_kg,
            f"< mass_kg = {self.mass_kg:g} (the sub-component is part of the payload)",
        )
        require_fields(self, "damping", "sub_damping_ratio")

    @property
    def component_kg(self) -> float:
        """Mass of the Payload component without its sub-component, kg."""
        return self.mass_kg - self.sub_mass_kg


@dataclass(frozen=True)
class Structure:
    """Inter-component stiffness and damping of the launch vehicle (Eq. 9)."""

    k_lower_upper_n_m: float
    k_upper_inert_n_m: float
    c_lower_upper_n_s_m: float
    c_upper_inert_n_s_m: float
    final_stage_inert_kg: float

    def __post_init__(self):
        require_fields(self, "positive", "k_lower_upper_n_m", "k_upper_inert_n_m",
                       "final_stage_inert_kg")
        require_fields(self, "nonnegative", "c_lower_upper_n_s_m", "c_upper_inert_n_s_m")


@dataclass(frozen=True)
class IsolatorDefaults:
    """The isolator used when none is named: the baseline hard mount."""

    baseline_freq_hz: float
    damping_ratio: float

    def __post_init__(self):
        require_fields(self, "frequency", "baseline_freq_hz")
        require_fields(self, "damping", "damping_ratio")


@dataclass(frozen=True)
class Earth:
    """Non-rotating spherical earth: g = g0 (R / (R + H))^2."""

    radius_m: float
    g0_m_s2: float

    def __post_init__(self):
        require_fields(self, "positive", "radius_m", "g0_m_s2")


@dataclass(frozen=True)
class Atmosphere:
    """Isothermal atmosphere: rho = rho0 exp(-beta H), P = P0 exp(-beta H)."""

    temperature_k: float
    rho0_kg_m3: float
    p0_pa: float
    scale_per_m: float
    gamma: float
    gas_constant_j_kg_k: float

    def __post_init__(self):
        require_fields(self, "positive", "temperature_k", "rho0_kg_m3", "p0_pa", "gamma",
                       "gas_constant_j_kg_k")
        require_fields(self, "nonnegative", "scale_per_m")


@dataclass(frozen=True)
class Ascent:
    """Gravity-turn parameters of the LV CG Dynamics mask."""

    drag_coefficient_kg_m: float
    hold_until_s: float
    pitch_gain_rad: float
    pitch_start_s: float
    pitch_peak_s: float
    pitch_end_s: float
    alpha0_rad: float

    def __post_init__(self):
        require_fields(self, "nonnegative", "drag_coefficient_kg_m", "hold_until_s",
                       "pitch_start_s")
        require(
            self.pitch_start_s <= self.pitch_peak_s <= self.pitch_end_s,
            "pitch_peak_s", self.pitch_peak_s,
            f"between pitch_start_s = {self.pitch_start_s:g} and pitch_end_s = {self.pitch_end_s:g}",
        )


#: the highest order of the environment's Butterworth high-pass (:class:`Environment`)
MAX_HIGHPASS_ORDER = 12


@dataclass(frozen=True)
class Environment:
    """Noise Generator mask: band-limited white noise, shaping filter, scales."""

    sample_time_s: float
    motor_covariance: float
    aero_covariance: float
    seeds: tuple[int, ...]
    highpass_hz: float
    highpass_order: int
    motor_gain: float
    motor_thrust_ref_n: float
    resonant_burn_n: float
    resonant_burn_hz: float
    resonant_burn_end_s: float

    def __post_init__(self):
        require_fields(self, "positive", "sample_time_s", "highpass_hz", "motor_thrust_ref_n",
                       "resonant_burn_hz")
        require_fields(self, "nonnegative", "motor_covariance", "aero_covariance", "motor_gain",
                       "resonant_burn_n", "resonant_burn_end_s")
        # noisefilt.m's polynomial form (tf2ss, controller canonical) loses the filter's poles
        # to rounding above order 12: at 16 the flight diverges from the filter, not the design
        require(isinstance(self.highpass_order, int) and 1 <= self.highpass_order <= MAX_HIGHPASS_ORDER,
                "highpass_order", self.highpass_order,
                f"an integer from 1 to {MAX_HIGHPASS_ORDER} (noisefilt.m's Butterworth as a polynomial: above that "
                "its poles are lost to rounding)")


#: Readings of the interface ring law (Eq. 15-16), see :mod:`lvctrl.lateral`.
LATERAL_READINGS = ("ring", "thesis")


@dataclass(frozen=True)
class Lateral:
    """The lateral (rocking) model's parameters that the scan does not give (lvctrl choices).

    ``reading``: ``"ring"`` (default) integrates Eq. 15 (``K_rot = r^2 K / 2``, the
    components hinged at their joints); ``"thesis"`` is Eq. 13-16 as printed
    (``K_rot = (d/4) K``, every inertia about the vehicle CM).  The transmission
    factors ``T_N``, ``T_I`` (Eq. 12-14) are fractions of the axial motor and aero
    noise forces applied laterally at the nozzle and at the interface.  The gust
    (section 2.2.3) is a rectangular lateral force pulse at the base of Lower,
    lasting half a period of ``gust_excite_hz`` (0: the design's payload rocking
    mode at ``gust_start_s``).  ``envelope_m`` is the fairing's dynamic envelope
    for the payload top (GFO: one inch), ``gnc_floor_hz`` the lowest isolator
    mode guidance and control accept (GFO: 6 Hz).
    """

    reading: str = "ring"
    motor_transmission: float = 0.1
    aero_transmission: float = 0.1
    sub_arm_m: float = 0.1
    gust_force_n: float = 2.0e4
    gust_start_s: float = 51.0
    gust_excite_hz: float = 0.0
    envelope_m: float = 0.0254
    gnc_floor_hz: float = 6.0

    def __post_init__(self):
        require(self.reading in LATERAL_READINGS, "reading", self.reading,
                " or ".join(repr(r) for r in LATERAL_READINGS))
        require_fields(self, "positive", "sub_arm_m", "envelope_m")
        require_fields(self, "nonnegative", "motor_transmission", "aero_transmission",
                       "gust_force_n", "gust_start_s", "gust_excite_hz", "gnc_floor_hz")


@dataclass(frozen=True)
class Vehicle:
    """A launch vehicle + satellite: everything the models read from a file.

    Attributes
    ----------
    name : str
        The vehicle's name.
    stages : tuple of Stage
        The stages in firing order: sizes, m, total, propellant and case masses, kg, motors.
    fairing : Fairing
        The fairing: its mass, kg, size, m, and jettison time, s.
    payload : Payload
        The satellite: mass, kg, size, m, its sub-component (mass, kg, Hz, damping ratio).
    structure : Structure
        The launch vehicle's axial springs, N/m, and dampers, N s/m.
    isolator : IsolatorDefaults
        The hard mount's frequency, Hz, and the isolator's default damping ratio.
    earth : Earth
        The planet's radius, m, and its gravity.
    atmosphere : Atmosphere
        The isothermal atmosphere: temperature, K, scale per m, gamma and gas constant, J/(kg K).
    ascent : Ascent
        The gravity turn: drag coefficient, kg/m, vertical hold, s, pitch-over (rad; s).
    environment : Environment
        The vibration environment: hold, s, noise, high-pass, Hz, resonant burn (N, Hz, s).
    lateral : Lateral
        The rocking model's parameters (arms, m, inertias, kg m^2, the gust).
    source : str
        The file it was read from (``<memory>``: built in Python).
    chain : ChainSpec or None
        An N-DoF axial structure (None: the thesis's five components).
    """

    name: str
    stages: tuple[Stage, ...]
    fairing: Fairing
    payload: Payload
    structure: Structure
    isolator: IsolatorDefaults
    earth: Earth
    atmosphere: Atmosphere
    ascent: Ascent
    environment: Environment
    lateral: Lateral = Lateral()
    source: str = "<memory>"
    #: the ``[chain]`` section: an N-DoF axial structure (None: the thesis's five components)
    chain: ChainSpec | None = None

    def __post_init__(self):
        if len(self.stages) < 1:
            raise InputError("stages: got 0 stages; allowed: at least one [[stages]] table")
        for i in range(1, len(self.stages)):
            prev, cur = self.stages[i - 1], self.stages[i]
            require(
                cur.ignition_s >= prev.burnout_s,
                f"stages[{i}].ignition_s", cur.ignition_s,
                f">= burn-out of {prev.name} at {prev.burnout_s:g} s (burns may not overlap)",
            )
            require(
                cur.ignition_s >= prev.separation_s,
                f"stages[{i}].ignition_s", cur.ignition_s,
                f">= separation of {prev.name} at {prev.separation_s:g} s",
            )
        require(
            self.fairing.jettison_s < self.end_s, "fairing.jettison_s", self.fairing.jettison_s,
            f"< end of the flight at {self.end_s:g} s",
        )

    @property
    def end_s(self) -> float:
        """End of the flight: separation of the last stage, s."""
        return self.stages[-1].separation_s

    @property
    def stack_mass_kg(self) -> float:
        """Lift-off mass without the payload, kg (Simulink Mass Flow initial condition)."""
        return sum(s.total_mass_kg for s in self.stages) + self.fairing.mass_kg

    @property
    def liftoff_mass_kg(self) -> float:
        """Lift-off mass including the payload, kg."""
        return self.stack_mass_kg + self.payload.mass_kg

    @functools.cached_property
    def axial_layout(self) -> AxialLayout:
        """The axial structure (:class:`lvctrl.model._structure.AxialLayout`): the ``[chain]``
        section's, or the thesis's five components with this vehicle's springs."""
        if self.chain is not None:
            return self.chain.layout
        st, pay = self.structure, self.payload
        k_sub, c_sub = isolator_stiffness_damping(pay.sub_freq_hz, pay.sub_damping_ratio, pay.sub_mass_kg)
        return five_component_layout(
            k_lower_upper_n_m=st.k_lower_upper_n_m, k_upper_inert_n_m=st.k_upper_inert_n_m,
            c_lower_upper_n_s_m=st.c_lower_upper_n_s_m, c_upper_inert_n_s_m=st.c_upper_inert_n_s_m,
            payload_kg=pay.component_kg, sub_kg=pay.sub_mass_kg, k_sub_n_m=k_sub, c_sub_n_s_m=c_sub,
            n_stages=len(self.stages), source=self.source)

    @functools.cached_property
    def rocking(self) -> RockingLayout:
        """The lateral model's bodies (:class:`lvctrl.model._rocking.RockingLayout`): the
        ``[chain]``'s, or the thesis's five components."""
        if self.chain is not None:
            return self.chain.rocking
        return five_component_rocking(self.axial_layout, self.payload.sub_freq_hz, self.payload.sub_damping_ratio)

    @property
    def own_defaults(self) -> tuple:
        """What this vehicle's lateral model took as defaults because its file does not give
        it (:mod:`lvctrl.model._rocking`), leaving out those of the launch-vehicle masses that are
        whole thesis components and of the springs between them: their geometry is the
        five-component model's own, not a default (empty without a ``[chain]``)."""
        if self.chain is None:
            return ()
        whole = {m.name for m in self.chain.masses if m.component in ("lower", "upper", "inert")
                 and all(abs(x - 1.0) < 1e-12 for x in (m.share or (1.0,)))}
        between = {s.name for s in self.chain.springs
                   if not s.isolator and set(s.between) <= whole}
        own = ({f"{n}:" for n in whole} | {f"spring {n}:" for n in between})
        return tuple(d for d in self.chain.rocking.defaults if not d.startswith(tuple(own)))

    def replace(self, **changes) -> "Vehicle":
        """Return a copy with top-level fields replaced (validated again).

        Parameters
        ----------
        **changes : object
            Top-level fields and their new values (``payload=...``).

        Returns
        -------
        Vehicle
            The copy, checked as a file's vehicle is.
        """
        return dataclasses.replace(self, **changes)


_SECTIONS = {
    "fairing": Fairing,
    "payload": Payload,
    "structure": Structure,
    "isolator": IsolatorDefaults,
    "earth": Earth,
    "atmosphere": Atmosphere,
    "ascent": Ascent,
    "environment": Environment,
}


def vehicle_from_dict(data: dict, source: str = "<dict>") -> Vehicle:
    """Build a :class:`Vehicle` from a parsed TOML document (its ``extends`` resolved first,
    :func:`~lvctrl.model._documents.resolve_extends`).

    Raises
    ------
    FileFormatError
        Naming ``source``, the offending key, the value given and what is allowed; a value the
        file takes from the vehicle it extends is blamed on that file.
    """
    try:
        return _vehicle(data, source)
    except FileFormatError as err:
        if not isinstance(data, dict) or "extends" not in data:
            raise
        blame = _parents_fault(data, source, err)
        if blame is None:
            raise
        raise blame from None


def _parents_fault(data: dict, source: str, err: FileFormatError) -> FileFormatError | None:
    """The error, named in the file ``data`` extends, when that file alone fails the same way
    (the value is the parent's, not the child's); else None."""
    try:
        parent, parent_source = parent_document(data, source)
        _vehicle(parent, parent_source)
    except FileFormatError as theirs:
        if theirs.key == err.key:
            return FileFormatError(theirs.source, theirs.key, str(theirs).split(f"{theirs.key}: ", 1)[-1]
                                   + f" (in the vehicle {source} extends)")
    return None


def _vehicle(data: dict, source: str) -> Vehicle:
    """:func:`vehicle_from_dict` without the blame on a parent."""
    child_payload = data.get("payload") if isinstance(data.get("payload"), dict) else {}
    data = resolve_extends(data, source)
    data = own_payload_chain(data, source, gives_mass="mass_kg" in child_payload)
    allowed = {"name", "stages", *_SECTIONS}
    optional = {"lateral", "chain"}
    unknown = sorted(set(data) - allowed - optional)
    if unknown:
        raise FileFormatError(
            source, unknown[0],
            f"unknown top-level key; allowed keys are {', '.join(sorted(allowed | optional))}"
        )
    for key in sorted(allowed):
        if key not in data:
            raise FileFormatError(source, key, "missing required key")
    if not isinstance(data["name"], str):
        raise FileFormatError(source, "name", f"got {data['name']!r}; expected a string")
    if not isinstance(data["stages"], list) or not data["stages"]:
        raise FileFormatError(
            source, "stages", f"got {data['stages']!r}; expected one or more [[stages]] tables"
        )
    stages = tuple(
        table_to_dataclass(Stage, table, source=source, section=f"stages[{i}]")
        for i, table in enumerate(data["stages"])
    )
    sections = {
        key: table_to_dataclass(cls, data[key], source=source, section=key)
        for key, cls in _SECTIONS.items()
    }
    if "lateral" in data:
        sections["lateral"] = table_to_dataclass(Lateral, data["lateral"], source=source,
                                                 section="lateral")
    if "chain" in data:
        base = Path(source).parent if Path(source).is_file() else None
        sections["chain"] = chain_with_rocking(data["chain"], source=source, n_stages=len(stages),
                                               payload=sections["payload"], base_dir=base)
    try:
        veh = Vehicle(name=data["name"], stages=stages, source=source, **sections)
    except ValueError as err:
        raise FileFormatError(source, "vehicle", str(err)) from None
    taken = vehicle_defaults(veh)
    if taken:
        import warnings

        warnings.warn(DefaultsWarning(f"vehicle {veh.name!r} ({source}) takes {len(taken)} defaults for what its "
                                      f"file does not give (the lateral model's; the N-DoF guide lists them): "
                                      f"{'; '.join(taken)}"),
                      stacklevel=2)
    return veh


def chain_with_rocking(table: dict, *, source: str, n_stages: int, payload: Payload,
                       base_dir: Path | None = None) -> ChainSpec:
    """:func:`~lvctrl.model._structure.chain_from_dict` and its rocking bodies
    (:func:`~lvctrl.model._rocking.rocking_from_chain`), both checked."""
    chain = chain_from_dict(table, source=source, n_stages=n_stages, payload_kg=payload.mass_kg, base_dir=base_dir)
    return dataclasses.replace(chain, rocking=rocking_from_chain(chain, table, n_stages=n_stages, source=source,
                                                                  payload=payload, base_dir=base_dir))


@lru_cache(maxsize=1)
def _default_vehicle() -> Vehicle:
    ref = resources.files("lvctrl") / "data" / DEFAULT_VEHICLE_NAME
    with ref.open("rb") as fh:
        data = tomllib.load(fh)
    return vehicle_from_dict(data, source=f"lvctrl/data/{DEFAULT_VEHICLE_NAME}")


def load_vehicle(path: str | Path | None = None) -> Vehicle:
    """Load a vehicle file; with no path, the thesis vehicle shipped with lvctrl.

    Parameters
    ----------
    path : str or Path, optional
        A TOML file with the sections of ``lvctrl/data/thesis.toml`` (and optionally an
        N-DoF ``[chain]``, :mod:`lvctrl.model._structure`), or the name of a shipped vehicle,
        :data:`~lvctrl.model._documents.SHIPPED_VEHICLES` (``"thesis"``, ``"ndof"``).

    Returns
    -------
    Vehicle

    Raises
    ------
    FileNotFoundError
        If ``path`` does not exist.
    FileFormatError
        If the file is not TOML, or a key is missing, unknown or out of range.
    """
    if path is None or path == "thesis":
        return _default_vehicle()
    if isinstance(path, str) and path in SHIPPED_VEHICLES and not Path(path).exists():
        ref = resources.files("lvctrl") / "data" / SHIPPED_VEHICLES[path]
        with resources.as_file(ref) as real:
            return vehicle_from_dict(read_toml(real, "vehicle"), source=str(real))
    return vehicle_from_dict(read_toml(path, "vehicle"), source=str(path))


def resolve_vehicle(vehicle: Vehicle | str | Path | None) -> Vehicle:
    """Accept a Vehicle, a path to a vehicle file, or None for the default.

    Parameters
    ----------
    vehicle : Vehicle, str, path or None
        A loaded vehicle (returned as is), a shipped name such as ``"ndof"``, a vehicle file,
        or None for the thesis vehicle.

    Returns
    -------
    Vehicle
        The loaded, validated vehicle.
    """
    if isinstance(vehicle, Vehicle):
        return vehicle
    return load_vehicle(vehicle)
