"""Compiled batched Sylvester solves for :mod:`magspring.spectral.batch` (numba, cached; imported on first use).

``A1 X + X A2' + R = 0`` for a stack of small matrices, each by its Kronecker form
``(A1 (x) I + I (x) A2) vec(X) = -vec(R)`` (row-major ``vec``; Laub, *Matrix Analysis for Scientists and
Engineers*, 2005, ch. 13) and LAPACK's LU. A numba loop over the stack avoids NumPy's per-matrix call overhead,
which dominates for 5 x 5 and 8 x 5 systems.
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["sylvester_batch"]


@numba.njit(cache=True, nogil=True)
def sylvester_batch(A1: np.ndarray, A2: np.ndarray, R: np.ndarray) -> np.ndarray:  # pragma: no cover - compiled
    """Solve ``A1[b] X + X A2[b]' + R[b] = 0`` for every ``b`` [-].

    Parameters
    ----------
    A1 : ndarray, shape (N, m, m)
        Left matrices [1/s].
    A2 : ndarray, shape (N, n, n)
        Right matrices [1/s].
    R : ndarray, shape (N, m, n)
        Constant terms [SI].

    Returns
    -------
    ndarray, shape (N, m, n)
        ``X`` [SI].
    """
    N, m, n = R.shape
    out = np.empty((N, m, n))
    K = np.empty((m * n, m * n))
    rhs = np.empty(m * n)
    for b in range(N):
        K[:] = 0.0
        for i in range(m):
            for l in range(n):
                r = i * n + l
                rhs[r] = -R[b, i, l]
                for j in range(m):
                    K[r, j * n + l] += A1[b, i, j]
                for j in range(n):
                    K[r, i * n + j] += A2[b, l, j]
        x = np.linalg.solve(K, rhs)
        for i in range(m):
            for l in range(n):
                out[b, i, l] = x[i * n + l]
    return out
