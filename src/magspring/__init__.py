"""magspring: magnetic-spring vehicle suspensions with electromagnetic energy recovery.

The paper's model as printed and the physically consistent model, side by side. SI units throughout.

The public names (``ms.simulate``, ``ms.QuarterCar``...) and sub-modules (``ms.roads.iri(...)``) are attributes of
the package, loaded on first use, so ``import magspring`` imports neither numba, scipy, pandas, xarray nor
matplotlib: see :data:`SUBMODULES`.
"""

from __future__ import annotations

import importlib as _importlib
from typing import TYPE_CHECKING

# Public names -> the module that defines them, imported on first use (PEP 562), so `import magspring` (and so the
# `magspring` command before it parses its arguments) imports neither numba nor scipy: a Ctrl-C while the CLI starts
# reaches the CLI's own handler instead of a traceback from deep inside an import.
_LAZY: dict[str, str] = {
    "UnitsWarning": "magspring.errors",
    "GRADES": "magspring.constants", "MU_0": "magspring.constants", "G": "magspring.constants",
    "BumpStop": "magspring.dynamics.common",
    "PaperModel": "magspring.dynamics.paper_1dof",
    "PhysicalModel": "magspring.dynamics.physical_1dof",
    "QuarterCar": "magspring.dynamics.quarter_car",
    "ConfigError": "magspring.errors", "InputError": "magspring.errors", "PhysicsError": "magspring.errors",
    "PhysicsWarning": "magspring.errors", "SolverError": "magspring.errors",
    "SampledSignal": "magspring.excitation.signals", "Sinusoid": "magspring.excitation.signals",
    "WhiteNoise": "magspring.excitation.signals", "combine": "magspring.excitation.signals",
    "ForceTable": "magspring.physics.magnets", "contact_force": "magspring.physics.magnets",
    "magnet_force": "magspring.physics.magnets", "magnet_force_gradient": "magspring.physics.magnets",
    "MagneticSpring": "magspring.physics.spring",
    "PolynomialSpring": "magspring.physics.springs",
    "Coil": "magspring.physics.transducer", "DampingSplit": "magspring.physics.transducer",
    "Efficiency": "magspring.physics.transducer",
    "Preset": "magspring.presets", "get_preset": "magspring.presets", "preset_kind": "magspring.presets",
    "preset_names": "magspring.presets",
    "EnergyLedger": "magspring.result", "SimulationResult": "magspring.result",
    "simulate": "magspring.solve.api",
    "compare": "magspring.studies.compare",
}

if TYPE_CHECKING:  # static analysers and IDEs see the eager form
    from magspring.constants import GRADES, MU_0, G
    from magspring.dynamics.common import BumpStop
    from magspring.dynamics.paper_1dof import PaperModel
    from magspring.dynamics.physical_1dof import PhysicalModel
    from magspring.dynamics.quarter_car import QuarterCar
    from magspring.errors import ConfigError, InputError, PhysicsError, PhysicsWarning, SolverError, UnitsWarning
    from magspring.excitation.signals import SampledSignal, Sinusoid, WhiteNoise, combine
    from magspring.physics.magnets import ForceTable, contact_force, magnet_force, magnet_force_gradient
    from magspring.physics.spring import MagneticSpring
    from magspring.physics.springs import PolynomialSpring
    from magspring.physics.transducer import Coil, DampingSplit, Efficiency
    from magspring.presets import Preset, get_preset, preset_kind, preset_names
    from magspring.result import EnergyLedger, SimulationResult
    from magspring.solve.api import simulate
    from magspring.studies.compare import compare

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
    "spectral",
    "studies",
    "units",
)
"""Public sub-modules, reachable as attributes of the package (``magspring.roads``) and imported on first use."""


def __getattr__(name: str):
    # PEP 562: the public names and sub-modules are loaded on first use (see _LAZY)
    mod = _LAZY.get(name)
    if mod is not None:
        value = getattr(_importlib.import_module(mod), name)
        globals()[name] = value
        return value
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
