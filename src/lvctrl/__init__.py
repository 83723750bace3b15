"""lvctrl: control design for whole-spacecraft launch vibration isolation.

The system of the 1999 thesis "Whole Spacecraft Vibration Isolation": a
time-varying launch-vehicle + satellite lumped-mass model, frozen-time linear
plants for controller design, and verification on the full flight.
"""

from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as _dist_version

from . import design, flight, model, sim, studies
from .design import analysis, controllers
from .design.controllers import load_design
from .design.files import Design, save_design
from .flight import environment, orbit
from .flight.ascent import Flight, FlightEvent, fly
from .model import listings as reference
from .model.axial import INPUTS, AxialChain, axial_chain
from .model.inertia import lateral_properties
from .model.lateral import LateralChain, lateral_chain, lateral_plant
from .model.massprops import COMPONENTS, ComponentMasses, component_masses
from .model.modes import MODE_LABELS, Crossing, ModeHistory, modes
from .model.plant import OUTPUTS, STATES, axial_plant, plant_at
from .model.vehicle import Vehicle, load_vehicle
from .sim import reference as reference_sim
from .sim.verify import VerificationResult, verify
from .validation import FileFormatError

try:  # one version string: the one pyproject.toml gives the installed distribution
    __version__ = _dist_version("lvctrl")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0+unknown"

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
    "reference_sim",
    "orbit",
    "model",
    "flight",
    "design",
    "sim",
    "studies",
    "__version__",
]
