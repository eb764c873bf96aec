"""Compiled base excitation: acceleration, velocity and displacement of the base (or road) at time t, from the packed
header ``ex`` and the samples (linear interpolation between samples)."""

from __future__ import annotations

import math

from numba import njit

from magspring.solve.kernels.layout import X_AMP, X_DT, X_KIND, X_N, X_OMEGA, X_PHASE, X_T0

SINE_ANCHOR = 32
"""Every SINE_ANCHOR-th output sample (and any sample that does not follow the previous one) evaluates the
sinusoid's cos and sin afresh; the samples between rotate the previous sample's pair (:func:`sine_at_sample`) [-]."""


@njit(cache=True, nogil=True, _nrt=False, forceinline=True)
def excite(t, ex, exa, exv, exd):
    """Excitation at time t: (acceleration [m/s^2], velocity [m/s], displacement [m]) of the base."""
    c, sn = sine_phase(t, ex)
    return excite_cs(t, ex, exa, exv, exd, c, sn)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def sine_phase(t, ex):
    """cos and sin of the sinusoid's phase omega t + phi at time t [s] [-]; (1, 0) for an excitation without a
    sinusoid (``X_KIND`` 2), which never reads them."""
    kind = int(ex[X_KIND])
    if kind == 1 or kind == 3:
        ph = ex[X_OMEGA] * t + ex[X_PHASE]
        return math.cos(ph), math.sin(ph)
    return 1.0, 0.0


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def sine_rotation(ex, dt):
    """cos and sin of the sinusoid's phase advance omega dt over the output interval dt [s] [-]; (1, 0) without a
    sinusoid."""
    kind = int(ex[X_KIND])
    if kind == 1 or kind == 3:
        a = ex[X_OMEGA] * dt
        return math.cos(a), math.sin(a)
    return 1.0, 0.0


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def sine_at_sample(k, k_prev, c, sn, cd, sd, t, ex):
    """cos and sin of the sinusoid's phase at output sample k (time t = k dt [s]) [-].

    The sample right after sample k_prev = k - 1, whose pair was (c, sn), takes it rotated by the phase advance
    (cd, sd) = :func:`sine_rotation` (the angle-addition formulas: 4 multiplications instead of a cos and a sin);
    every :data:`SINE_ANCHOR`-th sample, and a sample that does not follow k_prev, evaluates :func:`sine_phase`
    afresh. A rotation adds at most ~2 ulp to each value, so between anchors the pair is within
    ~2 SINE_ANCHOR ulp (1.4e-14 relative) of the fresh one, whose own argument omega t + phi is rounded to
    ~|omega t| ulp (3.5e-14 at omega t = 314 rad, 5 s at 10 Hz).
    """
    if k == k_prev + 1 and k % SINE_ANCHOR != 0:
        return c * cd - sn * sd, sn * cd + c * sd
    return sine_phase(t, ex)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def excite_cs(t, ex, exa, exv, exd, c, sn):
    """:func:`excite` with the sinusoid's cos and sin of its phase at t given (c, sn [-]; :func:`sine_phase`, or
    :func:`sine_at_sample` at the output samples)."""
    kind = int(ex[X_KIND])
    acc = 0.0
    vel = 0.0
    dis = 0.0
    if kind == 1 or kind == 3:
        a = ex[X_AMP]
        w = ex[X_OMEGA]
        acc += a * c
        vel += a / w * sn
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
