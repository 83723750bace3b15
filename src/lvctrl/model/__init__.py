"""The model wing: the vehicle and its payload, mass properties, the axial and lateral
chains, frozen-time plants and tracked modes, and the thesis listings.

Imports only :mod:`lvctrl._validation` below it.

Its vocabulary (``from lvctrl.model import Vehicle, axial_plant``): the vehicle, frozen
plants, chains, mass properties and a payload from its own matrices.  The verbs are at the top,
each there only: :func:`lvctrl.load_vehicle <lvctrl.model._vehicle.load_vehicle>`,
:func:`lvctrl.plant_at <lvctrl.model._plant.plant_at>` (the frozen plant at any instant) and
:func:`lvctrl.modes <lvctrl.model._modes.modes>` (the tracked modes).

>>> from lvctrl.model import axial_chain, axial_plant, component_masses
>>> component_masses(0.0).as_array().round().tolist()  # Lower, Upper, Inert, Payload, Sub, kg
[26908.0, 26112.0, 18580.0, 1779.0, 1.0]
>>> p = axial_plant(axial_chain(27.0, isolator_hz=30.0))
>>> p.nstates, p.ninputs, p.noutputs
(8, 5, 23)
"""

from .._lazy import lazy_names

#: the wing's vocabulary: name -> (module, attribute), imported on first use
_NAMES = {
    "Vehicle": ("_vehicle", "Vehicle"),
    "resolve_vehicle": ("_vehicle", "resolve_vehicle"),
    "axial_plant": ("_plant", "axial_plant"),
    "OUTPUTS": ("_plant", "OUTPUTS"),
    "STATES": ("_plant", "STATES"),
    "axial_chain": ("_axial", "axial_chain"),
    "AxialChain": ("_axial", "AxialChain"),
    "INPUTS": ("_axial", "INPUTS"),
    "lateral_chain": ("_lateral", "lateral_chain"),
    "lateral_plant": ("_lateral", "lateral_plant"),
    "LateralChain": ("_lateral", "LateralChain"),
    "ModeHistory": ("_modes", "ModeHistory"),
    "Crossing": ("_modes", "Crossing"),
    "MODE_LABELS": ("_modes", "MODE_LABELS"),
    "component_masses": ("_massprops", "component_masses"),
    "ComponentMasses": ("_massprops", "ComponentMasses"),
    "COMPONENTS": ("_massprops", "COMPONENTS"),
    "lateral_properties": ("_inertia", "lateral_properties"),
    "payload_from_matrices": ("_payload", "payload_from_matrices"),
    "PayloadMatrices": ("_payload", "PayloadMatrices"),
    "payload_checks": ("_payload", "payload_checks"),
    "sscont3ppf": ("_listings", "sscont3ppf"),
    "freqflux2": ("_listings", "freqflux2"),
}

__getattr__, __dir__, __all__ = lazy_names(__name__, _NAMES)
del lazy_names  # a face offers its vocabulary, not its tools
