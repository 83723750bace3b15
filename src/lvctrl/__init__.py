"""lvctrl: control design for whole-spacecraft launch vibration isolation.

The system of the 1999 thesis "Whole Spacecraft Vibration Isolation": a
time-varying launch-vehicle + satellite lumped-mass model, frozen-time linear
plants for controller design, and verification on the full flight.
"""

from . import analysis, controllers, environment, reference
from ._validate import FileFormatError
from .ascent import Flight, FlightEvent, fly
from .designs import Design, load_design, save_design
from .lateral import LateralChain, lateral_chain, lateral_plant
from .lateral_massprops import lateral_properties
from .massprops import COMPONENTS, ComponentMasses, component_masses
from .modes import MODE_LABELS, Crossing, ModeHistory, modes
from .plant import OUTPUTS, STATES, axial_plant, plant_at
from .structure import INPUTS, AxialChain, axial_chain
from .vehicle import Vehicle, load_vehicle
from .verify import VerificationResult, verify

__version__ = "0.1.0"

__all__ = [
    "AxialChain",
    "LateralChain",
    "lateral_chain",
    "lateral_plant",
    "lateral_properties",
    "Design",
    "load_design",
    "save_design",
    "analysis",
    "controllers",
    "Flight",
    "FlightEvent",
    "fly",
    "environment",
    "COMPONENTS",
    "ComponentMasses",
    "Crossing",
    "FileFormatError",
    "INPUTS",
    "MODE_LABELS",
    "ModeHistory",
    "OUTPUTS",
    "STATES",
    "Vehicle",
    "VerificationResult",
    "verify",
    "axial_chain",
    "axial_plant",
    "component_masses",
    "load_vehicle",
    "modes",
    "plant_at",
    "reference",
]
