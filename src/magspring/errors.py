"""Exceptions and warnings raised by magspring.

Every error says what was wrong, the offending value, and how to fix it. They subclass the built-in
``ValueError``/``RuntimeError`` so callers that catch those keep working.
"""

from __future__ import annotations

__all__ = ["ConfigError", "InputError", "PhysicsError", "PhysicsWarning", "SolverError", "UnitsWarning"]


class InputError(ValueError):
    """A parameter or argument has an invalid value, type or unit."""


class ConfigError(InputError):
    """A configuration or study file is malformed (unknown key, wrong table, impossible range)."""


class PhysicsError(ValueError):
    """The requested physical state does not exist (no static equilibrium, magnets in contact)."""


class SolverError(RuntimeError):
    """An integrator failed (step size underflow, non-finite state, too many steps)."""


class PhysicsWarning(UserWarning):
    """A result is computed but rests on a questionable physical assumption (e.g. the paper's Eq. 9 radicand)."""


class UnitsWarning(UserWarning):
    """A value is accepted but has a size no suspension has: probably typed in mm, g... instead of SI units."""
