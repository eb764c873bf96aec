"""magspring: magnetic-spring vehicle suspensions with electromagnetic energy recovery.

The paper's model as printed and the physically consistent model, side by side. SI units throughout.
"""

from __future__ import annotations

from magspring.constants import GRADES, MU_0, G
from magspring.dynamics.common import BumpStop
from magspring.dynamics.paper_1dof import PaperModel
from magspring.dynamics.physical_1dof import PhysicalModel
from magspring.dynamics.quarter_car import QuarterCar
from magspring.errors import ConfigError, InputError, PhysicsError, PhysicsWarning, SolverError
from magspring.excitation.signals import SampledSignal, Sinusoid, WhiteNoise, combine
from magspring.physics.magnets import ForceTable, contact_force, magnet_force, magnet_force_gradient
from magspring.physics.spring import MagneticSpring
from magspring.physics.springs import PolynomialSpring
from magspring.physics.transducer import Coil, DampingSplit, Efficiency
from magspring.presets import Preset, get_preset, preset_names
from magspring.result import EnergyLedger, SimulationResult
from magspring.solve.api import simulate

__version__ = "0.1.0"

__all__ = [
    "GRADES",
    "MU_0",
    "BumpStop",
    "Coil",
    "ConfigError",
    "DampingSplit",
    "Efficiency",
    "EnergyLedger",
    "ForceTable",
    "G",
    "InputError",
    "MagneticSpring",
    "PaperModel",
    "PhysicalModel",
    "PhysicsError",
    "PhysicsWarning",
    "PolynomialSpring",
    "Preset",
    "QuarterCar",
    "SampledSignal",
    "SimulationResult",
    "Sinusoid",
    "SolverError",
    "WhiteNoise",
    "__version__",
    "combine",
    "compare",
    "contact_force",
    "get_preset",
    "magnet_force",
    "magnet_force_gradient",
    "preset_names",
    "simulate",
]


def __getattr__(name: str):
    # magspring.compare (studies.compare.compare) is loaded on first use: it imports pandas, which `import
    # magspring` does not need
    if name == "compare":
        from magspring.studies.compare import compare

        return compare
    raise AttributeError(f"module 'magspring' has no attribute {name!r}")
