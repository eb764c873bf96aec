"""Compiled entry points: the DP5(4) and RK4 integrators over a batch of packed points, and their scratch workspace."""

from __future__ import annotations

import numpy as np
from numba import njit

from magspring.solve.kernels.integrators import _dp54_point, _rk4_point
from magspring.solve.kernels.layout import NOBS


# Entry points. Each loops over parameter points (row k of every array is one point, packed exactly as a single
# run) and integrates them one after the other in compiled code; a single run is a batch of one. Results land in
# ACC[k], INFO[k], SF[k] (final state) and SS[k] (state at the start of the averaging window); a failing point
# (contact, divergence) only sets its own status in INFO[k]. BAT[k] (shape (NB + 1, NBCOL), layout ``B_*``)
# receives the batch sums of the averaging window (magspring.solve.uncertainty). Trajectories are stored only for
# a single point (store=True). One compiled function per integrator serves single runs and batches alike. FILT[k]
# holds the weighting filter's coefficients and state of point k (zero state on entry; the kernel updates it). WS is
# scratch space from :func:`workspace`: the kernels are compiled without numba's reference-counting runtime
# (``_nrt=False``), whose atomic increments and decrements on every array handed between the inlined functions
# cost the right-hand side three to five times its arithmetic; without it they cannot allocate, so the caller
# passes the scratch arrays.
@njit(cache=True, nogil=True, _nrt=False, forceinline=False)
def integrate_dp54(MODEL, P, TAB, EX, EXA, EXV, EXD, S0, t_end, rtol, ATOL, max_step, DT_OUT, settle, store,
                   out_t, out_obs, ACC, INFO, SF, SS, BAT, FILT, sel, max_steps, WS):
    """Adaptive Dormand-Prince 5(4) (the scipy RK45 clone of :func:`_dp54_point`) over a batch of points."""
    for k in range(P.shape[0]):
        _dp54_point(MODEL[k], P[k], TAB[k], EX[k], EXA[k], EXV[k], EXD[k], S0[k], t_end, rtol, ATOL[k], max_step,
                    DT_OUT[k], settle, store, out_t, out_obs, ACC[k], INFO[k], SF[k], SS[k], BAT[k], FILT[k], sel,
                    max_steps, WS)


@njit(cache=True, nogil=True, _nrt=False, forceinline=False)
def integrate_rk4(MODEL, P, TAB, EX, EXA, EXV, EXD, S0, t_end, H, DECIM, settle, store, out_t, out_obs, ACC, INFO,
                  SF, SS, BAT, FILT, sel, WS):
    """Fixed-step RK4 with local step control (:func:`_rk4_point`) over a batch of points."""
    for k in range(P.shape[0]):
        _rk4_point(MODEL[k], P[k], TAB[k], EX[k], EXA[k], EXV[k], EXD[k], S0[k], t_end, H[k], DECIM[k], settle,
                   store, out_t, out_obs, ACC[k], INFO[k], SF[k], SS[k], BAT[k], FILT[k], sel, WS)


WS_ROWS = 20  # workspace rows: 9 vectors (8 of the state's size, one of NOBS), 7 stages, 4 dense-output rows


def workspace(n_state: int, rows: int = WS_ROWS) -> np.ndarray:
    """Scratch array for one integrator call (one per concurrent call): shape (rows, max(n_state, NOBS)).

    Parameters
    ----------
    n_state : int
        Size of the system's state vector [-].
    rows : int, optional
        Rows the integrator needs [-]: :data:`WS_ROWS` (DP5(4), RK4; the default) or
        :data:`~magspring.solve.kernels.dop853.WS_ROWS_DOP` (DOP853).

    Returns
    -------
    numpy.ndarray
    """
    return np.zeros((int(rows), max(int(n_state), NOBS)))
