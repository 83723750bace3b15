"""The model wing: the vehicle and its payload, mass properties, the axial and lateral
chains, frozen-time plants and tracked modes, and the thesis listings.

Imports only :mod:`lvctrl.validation` below it.

Its vocabulary (``from lvctrl.model import plant_at``): the vehicle, frozen plants, chains,
mass properties and a payload from its own matrices; the tracked modes are
:func:`lvctrl.modes <lvctrl.model.modes.modes>`.

>>> from lvctrl.model import component_masses, plant_at
>>> component_masses(0.0).as_array().round().tolist()  # Lower, Upper, Inert, Payload, Sub, kg
[26908.0, 26112.0, 18580.0, 1779.0, 1.0]
>>> p = plant_at(27.0, isolator_hz=30.0)
>>> p.nstates, p.ninputs, p.noutputs
(8, 5, 23)
"""

from ..lazy import lazy_names

#: the wing's vocabulary: name -> (module, attribute), imported on first use
_NAMES = {
    "Vehicle": ("vehicle", "Vehicle"),
    "load_vehicle": ("vehicle", "load_vehicle"),
    "resolve_vehicle": ("vehicle", "resolve_vehicle"),
    "plant_at": ("plant", "plant_at"),
    "axial_plant": ("plant", "axial_plant"),
    "OUTPUTS": ("plant", "OUTPUTS"),
    "STATES": ("plant", "STATES"),
    "axial_chain": ("axial", "axial_chain"),
    "AxialChain": ("axial", "AxialChain"),
    "INPUTS": ("axial", "INPUTS"),
    "lateral_chain": ("lateral", "lateral_chain"),
    "lateral_plant": ("lateral", "lateral_plant"),
    "LateralChain": ("lateral", "LateralChain"),
    "ModeHistory": ("modes", "ModeHistory"),
    "Crossing": ("modes", "Crossing"),
    "MODE_LABELS": ("modes", "MODE_LABELS"),
    "component_masses": ("massprops", "component_masses"),
    "ComponentMasses": ("massprops", "ComponentMasses"),
    "COMPONENTS": ("massprops", "COMPONENTS"),
    "lateral_properties": ("inertia", "lateral_properties"),
    "payload_from_matrices": ("payload", "payload_from_matrices"),
    "PayloadMatrices": ("payload", "PayloadMatrices"),
    "payload_checks": ("payload", "payload_checks"),
    "sscont3ppf": ("listings", "sscont3ppf"),
    "freqflux2": ("listings", "freqflux2"),
}

__getattr__, __dir__, __all__ = lazy_names(__name__, _NAMES)
