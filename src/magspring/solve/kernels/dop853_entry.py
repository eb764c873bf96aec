"""Generic compiled entry point of the DOP853 integrator over a batch of packed points.

The DP5(4) driver's batch loop (:func:`magspring.solve.kernels.drivers.integrate_dp54`) with its point integrator
re-bound to :func:`~magspring.solve.kernels.dop853._dop853_point`, as the specialised entries of
:mod:`~magspring.solve.kernels.entries` are made; it serves every model (the tests compare the specialised entries
with it). A module of its own so that numba compiles it only when something asks for it. Its workspace is
:func:`~magspring.solve.kernels.drivers.workspace` with :data:`~magspring.solve.kernels.dop853.WS_ROWS_DOP` rows.
"""

from __future__ import annotations

from magspring.solve.kernels import dop853, drivers
from magspring.solve.kernels.entries import _copy

__all__: list[str] = []  # internal: the tests compare the specialised entries with integrate_dop853

integrate_dop853 = _copy(drivers.integrate_dp54, "integrate_dop853", {"_dp54_point": dop853._dop853_point})
"""Adaptive DOP853 over a batch of points; arguments as :func:`~magspring.solve.kernels.drivers.integrate_dp54`."""
