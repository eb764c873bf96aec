"""Compiled base excitation: acceleration, velocity and displacement of the base (or road) at time t, from the packed
header ``ex`` and the samples (linear interpolation between samples)."""

from __future__ import annotations

import math

from numba import njit

from magspring.solve.kernels.layout import X_AMP, X_DT, X_KIND, X_N, X_OMEGA, X_PHASE, X_T0


@njit(cache=True, nogil=True, _nrt=False, forceinline=True)
def excite(t, ex, exa, exv, exd):
    """Excitation at time t: (acceleration [m/s^2], velocity [m/s], displacement [m]) of the base."""
    kind = int(ex[X_KIND])
    acc = 0.0
    vel = 0.0
    dis = 0.0
    if kind == 1 or kind == 3:
        a = ex[X_AMP]
        w = ex[X_OMEGA]
        ph = w * t + ex[X_PHASE]
        c = math.cos(ph)
        acc += a * c
        vel += a / w * math.sin(ph)
        dis -= a / (w * w) * c
    if kind == 2 or kind == 3:
        n = int(ex[X_N])
        x = (t - ex[X_T0]) / ex[X_DT]
        i = math.floor(x)
        if i < 0:
            i = 0
            fr = 0.0
        elif i >= n - 1:
            i = n - 2
            fr = 1.0
        else:
            fr = x - i
        acc += exa[i] + fr * (exa[i + 1] - exa[i])
        # displacement: cubic Hermite through the displacement samples with the velocity samples as slopes, and
        # velocity its exact derivative, so that the road's power (tyre force x velocity) and the tyre's elastic
        # energy (from the displacement) are consistent to round-off
        dt = ex[X_DT]
        f2 = fr * fr
        f3 = f2 * fr
        d0 = exd[i]
        d1 = exd[i + 1]
        v0 = exv[i] * dt
        v1 = exv[i + 1] * dt
        dis += (2 * f3 - 3 * f2 + 1) * d0 + (f3 - 2 * f2 + fr) * v0 + (-2 * f3 + 3 * f2) * d1 + (f3 - f2) * v1
        vel += ((6 * f2 - 6 * fr) * d0 + (3 * f2 - 4 * fr + 1) * v0 + (-6 * f2 + 6 * fr) * d1
                + (3 * f2 - 2 * fr) * v1) / dt
    return acc, vel, dis


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def excite_acc(t, ex, exa):
    """Base acceleration only [m/s^2] (the 1-DOF right-hand side needs nothing else)."""
    kind = int(ex[X_KIND])
    acc = 0.0
    if kind == 1 or kind == 3:
        acc += ex[X_AMP] * math.cos(ex[X_OMEGA] * t + ex[X_PHASE])
    if kind == 2 or kind == 3:
        n = int(ex[X_N])
        x = (t - ex[X_T0]) / ex[X_DT]
        i = math.floor(x)
        if i < 0:
            return acc + exa[0]
        if i >= n - 1:
            return acc + exa[n - 1]
        acc += exa[i] + (x - i) * (exa[i + 1] - exa[i])
    return acc
