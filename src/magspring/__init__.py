"""magspring: magnetic-spring vehicle suspensions with electromagnetic energy recovery.

The paper's model as printed and the physically consistent model, side by side. SI units throughout.

The public sub-modules are attributes of the package, loaded on first use (``import magspring as ms;
ms.roads.iri(...)``), so ``import magspring`` does not import pandas, xarray or matplotlib: see
:data:`SUBMODULES`.
"""

from __future__ import annotations

import importlib as _importlib

from magspring._validate import UnitsWarning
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
from magspring.presets import Preset, get_preset, preset_kind, preset_names
from magspring.result import EnergyLedger, SimulationResult
from magspring.solve.api import simulate

__version__ = "0.2.0"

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
    "UnitsWarning",
    "WhiteNoise",
    "__version__",
    "combine",
    "compare",
    "contact_force",
    "get_preset",
    "magnet_force",
    "magnet_force_gradient",
    "preset_kind",
    "preset_names",
    "simulate",
]


SUBMODULES: tuple[str, ...] = (
    "constants",
    "dynamics",
    "errors",
    "excitation",
    "io",
    "metrics",
    "physics",
    "presets",
    "report",
    "result",
    "roads",
    "solve",
    "studies",
    "units",
)
"""Public sub-modules, reachable as attributes of the package (``magspring.roads``) and imported on first use."""


def __getattr__(name: str):
    # PEP 562: public sub-modules and magspring.compare (studies.compare.compare) are loaded on first use; they
    # import pandas, xarray or matplotlib, which `import magspring` does not need
    if name == "compare":
        from magspring.studies.compare import compare

        return compare
    if name in SUBMODULES:
        module = _importlib.import_module(f"{__name__}.{name}")  # also binds it as a package attribute
        globals()[name] = module
        return module
    raise AttributeError(
        f"module 'magspring' has no attribute {name!r}; sub-modules: {', '.join(SUBMODULES)} "
        f"(public names: magspring.__all__)"
    )


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__) | set(SUBMODULES))
