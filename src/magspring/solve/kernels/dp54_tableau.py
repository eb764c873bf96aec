"""The Dormand-Prince 5(4) tableau of scipy's RK45 and the compiled helpers of its step: the stage inputs, the
4th-order dense output and its coefficients, and the ulp of scipy's smallest step.

:func:`magspring.solve.kernels.integrators._dp54_point` (the step-for-step clone of scipy's RK45) is built from these;
the DOP853 kernel shares :func:`_ulp`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# Dormand-Prince 5(4) tableau, as in scipy.integrate._ivp.rk.RK45
RK_C = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0])
RK_A = np.array(
    [
        [0.0, 0.0, 0.0, 0.0, 0.0],
        [1 / 5, 0.0, 0.0, 0.0, 0.0],
        [3 / 40, 9 / 40, 0.0, 0.0, 0.0],
        [44 / 45, -56 / 15, 32 / 9, 0.0, 0.0],
        [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0.0],
        [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
    ]
)
RK_B = np.array([35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84])
RK_E = np.array([-71 / 57600, 0.0, 71 / 16695, -71 / 1920, 17253 / 339200, -22 / 525, 1 / 40])
RK_P = np.array(
    [
        [1.0, -8048581381 / 2820520608, 8663915743 / 2820520608, -12715105075 / 11282082432],
        [0.0, 0.0, 0.0, 0.0],
        [0.0, 131558114200 / 32700410799, -68118460800 / 10900136933, 87487479700 / 32700410799],
        [0.0, -1754552775 / 470086768, 14199869525 / 1410260304, -10690763975 / 1880347072],
        [0.0, 127303824393 / 49829197408, -318862633887 / 49829197408, 701980252875 / 199316789632],
        [0.0, -282668133 / 205662961, 2019193451 / 616988883, -1453857185 / 822651844],
        [0.0, 40617522 / 29380423, -110615467 / 29380423, 69997945 / 29380423],
    ]
)
SAFETY = 0.9
MIN_FACTOR = 0.2
MAX_FACTOR = 10.0
MIN_STEP_BOUND = 2.3e-15  # >= 10 ulp(t) / t for every t > 0 (ulp(t) <= t 2^-52): min_step's cheap upper bound
# the tableau's entries as scalars, for the unrolled stage sums (the same doubles as the arrays above)
A10 = float(RK_A[1, 0])
A20, A21 = float(RK_A[2, 0]), float(RK_A[2, 1])
A30, A31, A32 = float(RK_A[3, 0]), float(RK_A[3, 1]), float(RK_A[3, 2])
A40, A41, A42, A43 = float(RK_A[4, 0]), float(RK_A[4, 1]), float(RK_A[4, 2]), float(RK_A[4, 3])
A50, A51, A52, A53, A54 = (float(RK_A[5, 0]), float(RK_A[5, 1]), float(RK_A[5, 2]), float(RK_A[5, 3]),
                           float(RK_A[5, 4]))
B0, B1, B2, B3, B4, B5 = (float(v) for v in RK_B)
E0, E1, E2, E3, E4, E5, E6 = (float(v) for v in RK_E)
C1, C2, C3, C4 = float(RK_C[1]), float(RK_C[2]), float(RK_C[3]), float(RK_C[4])


@njit(cache=True, nogil=True, _nrt=False, forceinline=False, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _rms_norm(x, n):
    s = 0.0
    for i in range(n):
        s += x[i] * x[i]
    return math.sqrt(s / n)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _dp54_dense_coefficients(K, Q, n, i0=0):
    """DP5(4) dense-output coefficients of the step's stages K (7, n): Q[c, i] = sum_j K[j, i] RK_P[j, c]
    (scipy's RK45 ``_dense_output_impl``, transposed), for the components i0 <= i < n."""
    for i in range(i0, n):
        for c in range(4):
            qq = 0.0
            for j in range(7):
                qq += K[j, i] * RK_P[j, c]
            Q[c, i] = qq


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _dp54_stage_input(st, t, y, K, h, ystage, ynew):
    """State at which DP5(4) stage ``st`` (1..6) is evaluated, into ``ystage``; returns its time. Stage 6 is the FSAL
    evaluation at (t + h, y_new), and y_new goes into ``ynew`` too. The sums are scipy's ``np.dot(K[:s].T, a[:s])``
    term by term in order (the loop over the tableau's row, unrolled)."""
    n = y.size
    if st == 1:
        for i in range(n):
            ystage[i] = y[i] + (K[0, i] * A10) * h
        return t + C1 * h
    if st == 2:
        for i in range(n):
            ystage[i] = y[i] + (K[0, i] * A20 + K[1, i] * A21) * h
        return t + C2 * h
    if st == 3:
        for i in range(n):
            ystage[i] = y[i] + (K[0, i] * A30 + K[1, i] * A31 + K[2, i] * A32) * h
        return t + C3 * h
    if st == 4:
        for i in range(n):
            ystage[i] = y[i] + (K[0, i] * A40 + K[1, i] * A41 + K[2, i] * A42 + K[3, i] * A43) * h
        return t + C4 * h
    if st == 5:
        for i in range(n):
            ystage[i] = y[i] + (K[0, i] * A50 + K[1, i] * A51 + K[2, i] * A52 + K[3, i] * A53 + K[4, i] * A54) * h
        return t + h  # (c = 1)
    for i in range(n):
        yn = y[i] + h * (K[0, i] * B0 + K[1, i] * B1 + K[2, i] * B2 + K[3, i] * B3 + K[4, i] * B4 + K[5, i] * B5)
        ynew[i] = yn
        ystage[i] = yn
    return t + h


@njit(cache=True, nogil=True, _nrt=False, forceinline=False, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _ulp(t):
    """``|nextafter(t, +inf) - t|`` for t >= 0 (scipy's min_step uses 10 times this)."""
    if t == 0.0:
        return 5e-324
    _m, e = math.frexp(t)
    return math.ldexp(1.0, e - 53)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _dense(y, Q, h, theta, out):
    """DP5(4) dense output at t + theta h (scipy's RK45 ``RkDenseOutput``), every component, into ``out``."""
    _dense_part(y, Q, h, theta, out, y.size)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True)  # (callable from Python: tests call the
# py_func of the function that calls it)
def _dense_part(y, Q, h, theta, out, m):
    """:func:`_dense` for the first m components only."""
    x1 = theta
    x2 = x1 * theta
    x3 = x2 * theta
    x4 = x3 * theta
    for i in range(m):
        out[i] = y[i] + h * (Q[0, i] * x1 + Q[1, i] * x2 + Q[2, i] * x3 + Q[3, i] * x4)
