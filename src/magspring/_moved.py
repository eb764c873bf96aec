"""Old import paths of names that moved up a layer: one lazy re-export per old module, with a deprecation warning.

A name that moves within its layer (``studies/sweep.py`` into the package ``studies/sweep/``) is re-exported by a
plain import. A name that moves *up* a layer (a plotting function from ``studies`` to ``report``) cannot be: the lower
layer would import the upper one (``tests/test_layers.py`` forbids it). Its old module instead declares a literal
``_MOVED = {name: new_module}`` and sets ``__getattr__ = moved_names(__name__, _MOVED)`` (PEP 562): the old path
still works, resolves the name only when asked, and warns once per call site with the new path.

Examples
--------
>>> import types
>>> old = types.ModuleType("old_place")
>>> old.__getattr__ = moved_names("old_place", {"sqrt": "math"})
>>> import warnings
>>> with warnings.catch_warnings(record=True) as w:
...     warnings.simplefilter("always")
...     f = old.__getattr__("sqrt")
>>> f(4.0), w[0].category.__name__
(2.0, 'DeprecationWarning')
"""

from __future__ import annotations

import importlib
import warnings
from collections.abc import Callable, Mapping
from typing import Any

REMOVED_IN = "0.4"
"""The release that drops the old paths (one minor release after the move, as CHANGELOG.md says)."""


def moved_names(old_module: str, moves: Mapping[str, str]) -> Callable[[str], Any]:
    """A module ``__getattr__`` that resolves each moved name from its new module.

    Parameters
    ----------
    old_module : str
        Dotted name of the module the names used to live in [-].
    moves : Mapping[str, str]
        Each moved name [-] and the dotted module it now lives in [-].

    Returns
    -------
    Callable[[str], Any]
        The ``__getattr__`` to assign in the old module. It raises ``AttributeError`` for any other name and emits a
        ``DeprecationWarning`` naming the new path for a moved one.
    """
    table = dict(moves)

    def __getattr__(name: str) -> Any:
        try:
            new = table[name]
        except KeyError:
            raise AttributeError(f"module {old_module!r} has no attribute {name!r}") from None
        warnings.warn(f"{old_module}.{name} moved to {new}.{name}; import it from there (the old path is removed "
                      f"in magspring {REMOVED_IN})", DeprecationWarning, stacklevel=2)
        return getattr(importlib.import_module(new), name)

    return __getattr__


def moved_function(old: str, new_module: str, name: str) -> Callable[..., Any]:
    """The function an old method or function now delegates to, after a ``DeprecationWarning`` naming its new path.

    For a method that drew (``DesignResult.plot``) whose drawing moved up to :mod:`magspring.report`: the method
    stays, documented as deprecated, and its body is ``return moved_function(...)(self, ...)``.

    Parameters
    ----------
    old : str
        The old dotted path, as users call it (``"magspring.studies.design.DesignResult.plot"``) [-].
    new_module : str
        Dotted module that now holds the function [-].
    name : str
        The function's name in ``new_module`` [-].

    Returns
    -------
    Callable[..., Any]
        The function, imported when called.
    """
    warnings.warn(f"{old} moved to {new_module}.{name}; call that instead (the old path is removed in magspring "
                  f"{REMOVED_IN})", DeprecationWarning, stacklevel=3)
    return getattr(importlib.import_module(new_module), name)
