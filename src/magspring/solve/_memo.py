"""Bounded memos of derived read-only values, oldest entry out first, safe to insert from several threads.

The solve layer derives read-only data and reuses it for every run that asks again: a frozen system's packing and
device parts, a sinusoid's packed header, the validated plan of an argument set, a packing's summary constants and
the shape of its metadata. Each memo is bounded (the oldest entry goes first when it is full) and inserts under a
lock, so that concurrent sweeps and batches may share it.

- :class:`BoundedMemo` is keyed by any hashable key; its ``get`` is the dictionary's own (no Python frame on the hot
  path).
- :class:`ObjectMemo` is keyed by an object, found by its ``id`` and held weakly: a dictionary keyed by ``id`` finds
  it without hashing the object (a frozen dataclass's hash walks all its fields); the entry holds a weak reference,
  so the memo does not keep the object alive, the entry goes when the object does, and a recycled ``id`` is never
  mistaken for the old object (the reference must still point at it).
"""

from __future__ import annotations

import threading
import weakref
from collections.abc import Hashable
from typing import Any

__all__ = ["MISSING", "BoundedMemo", "ObjectMemo"]

MISSING = object()
"""What :meth:`ObjectMemo.lookup` returns for an object it does not hold (stored values may be None)."""


class BoundedMemo:
    """Values by hashable key, at most ``size`` of them (the oldest goes first).

    Parameters
    ----------
    size : int
        Largest number of entries [-], > 0.

    Attributes
    ----------
    entries : dict
        The entries, oldest first (read them freely; insert with :meth:`put`).
    get : callable
        ``get(key, default=None)``: the stored value, or ``default`` (``entries.get``).
    """

    def __init__(self, size: int) -> None:
        if isinstance(size, bool) or not isinstance(size, int) or size <= 0:
            raise ValueError(f"a memo holds at least one entry: size must be an int > 0, got {size!r}")
        self.size = size
        self.entries: dict[Any, Any] = {}
        self.get = self.entries.get
        self._lock = threading.Lock()

    def put(self, key: Hashable, value: Any) -> None:
        """Remember ``value`` under ``key``, first evicting the oldest entries while the memo is full (one step under
        the lock: concurrent inserts never leave more than ``size`` entries)."""
        entries = self.entries
        with self._lock:
            while len(entries) >= self.size:
                entries.pop(next(iter(entries)), None)
            entries[key] = value

    def clear(self) -> None:
        """Forget every entry."""
        with self._lock:
            self.entries.clear()

    def __len__(self) -> int:
        return len(self.entries)


class ObjectMemo(BoundedMemo):
    """Values derived from objects, one per object, held weakly: a :class:`BoundedMemo` (same ``size``) whose
    ``entries`` map ``id(obj)`` to (a weak reference to obj, the value), used through :meth:`lookup` and
    :meth:`store`."""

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
        self.put(key, (ref, value))
        return True
