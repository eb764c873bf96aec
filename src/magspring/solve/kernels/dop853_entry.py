"""Compiled entry point of the DOP853 integrator over a batch of packed points, and its workspace.

A module of its own so that numba compiles it only when a run asks for ``method="dop853"`` (or ``"auto"`` picks
it): importing it creates the dispatcher, the first call compiles (or loads the cache).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from magspring.solve.kernels.dop853 import WS_ROWS_DOP, _dop853_point
from magspring.solve.kernels.layout import NOBS


@njit(cache=True, nogil=True, _nrt=False)
def integrate_dop853(MODEL, P, TAB, EX, EXA, EXV, EXD, S0, t_end, rtol, ATOL, max_step, DT_OUT, settle, store,
                     out_t, out_obs, ACC, INFO, SF, SS, BAT, FILT, sel, max_steps, WS):
    """Adaptive DOP853 (:func:`~magspring.solve.kernels.dop853._dop853_point`) over a batch of points; arguments as
    :func:`magspring.solve.kernels.drivers.integrate_dp54`, WS from :func:`workspace_dop853`."""
    for k in range(P.shape[0]):
        _dop853_point(MODEL[k], P[k], TAB[k], EX[k], EXA[k], EXV[k], EXD[k], S0[k], t_end, rtol, ATOL[k], max_step,
                      DT_OUT[k], settle, store, out_t, out_obs, ACC[k], INFO[k], SF[k], SS[k], BAT[k], FILT[k], sel,
                      max_steps, WS)


def workspace_dop853(n_state: int) -> np.ndarray:
    """Scratch array for one DOP853 call (one per concurrent call): shape (WS_ROWS_DOP, max(n_state, NOBS)).

    Parameters
    ----------
    n_state : int
        Size of the system's state vector [-].

    Returns
    -------
    numpy.ndarray
    """
    return np.zeros((WS_ROWS_DOP, max(int(n_state), NOBS)))
