"""Old import path of the packing of systems for the compiled kernels, which moved to :mod:`magspring.solve.packing`.

Packing turns systems and excitations into the kernels' flat arrays, a job of the solve layer; dynamics sits below
solve (DESIGN.md section 2) and may not import it, so the old names resolve lazily, with a ``DeprecationWarning``
naming the new path (:mod:`magspring._moved`).
"""

from __future__ import annotations

from magspring._moved import moved_names

__all__: list[str] = []

_MOVED = {
    "PackedExcitation": "magspring.solve.packing",
    "PackedSystem": "magspring.solve.packing",
    "initial_state": "magspring.solve.packing",
    "pack_excitation": "magspring.solve.packing",
    "pack_system": "magspring.solve.packing",
}
__getattr__ = moved_names(__name__, _MOVED)
