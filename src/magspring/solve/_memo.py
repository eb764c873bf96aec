"""A bounded memo of values derived from frozen objects, found by the object's ``id`` and held weakly.

The solve layer derives read-only data from frozen systems and excitations (a packing, a system's device parts, a
sinusoid's packed header) and reuses it for every run of the same object. A dictionary keyed by ``id`` finds it
without hashing the object (a frozen dataclass's hash walks all its fields); the entry holds a weak reference, so
the memo does not keep the object alive, the entry goes when the object does, and a recycled ``id`` is never
mistaken for the old object (the reference must still point at it). Threads may look up and insert at once.
"""

from __future__ import annotations

import threading
import weakref
from typing import Any

__all__ = ["MISSING", "ObjectMemo"]

MISSING = object()
"""What :meth:`ObjectMemo.lookup` returns for an object it does not hold (stored values may be None)."""


class ObjectMemo:
    """Values derived from objects, one per object, at most ``size`` (the oldest goes first).

    Parameters
    ----------
    size : int
        Largest number of entries [-], > 0.
    """

    def __init__(self, size: int) -> None:
        if size <= 0:
            raise ValueError(f"an ObjectMemo holds at least one entry; got size={size!r}")
        self.size = int(size)
        self.entries: dict[int, tuple[Any, Any]] = {}  # id(obj) -> (weakref to obj, value)
        self._lock = threading.Lock()

    def lookup(self, obj: Any) -> Any:
        """The value stored for ``obj``, or :data:`MISSING`."""
        hit = self.entries.get(id(obj))
        if hit is not None and hit[0]() is obj:
            return hit[1]
        return MISSING

    def store(self, obj: Any, value: Any) -> bool:
        """Remember ``value`` for ``obj`` (evicting the oldest entries beyond ``size``).

        Returns
        -------
        bool
            False when ``obj`` cannot be referenced weakly (e.g. ``__slots__`` without ``__weakref__``): nothing is
            stored then.
        """
        key = id(obj)
        entries = self.entries
        try:
            ref = weakref.ref(obj, lambda r, k=key: entries.pop(k, None) if entries.get(k, (None,))[0] is r else None)
        except TypeError:
            return False
        with self._lock:  # evict and insert as one step
            while len(entries) >= self.size:
                entries.pop(next(iter(entries)), None)
            entries[key] = (ref, value)
        return True
