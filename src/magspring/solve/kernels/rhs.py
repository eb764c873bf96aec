"""Compiled right-hand sides: the 1-DOF (paper Eq. 10 / physical) and 2-DOF quarter-car equations of motion with their
energy-rate states."""

from __future__ import annotations

from numba import njit

from magspring.solve.kernels.excitation import excite, excite_acc
from magspring.solve.kernels.forces import bump, damping, spring_force, tyre_force
from magspring.solve.kernels.layout import (
    DAMP_CONSTANT,
    MODEL_1DOF,
    P_CE,
    P_CM,
    P_DLAW,
    P_FSIGN,
    P_GY,
    P_IND,
    P_KB,
    P_KT,
    P_KTYRE,
    P_LIFTOFF,
    P_MASS,
    P_MU,
    P_RTOT,
    P_Y0,
    S1_EB,
    S1_EE,
    S1_EM,
    S1_I,
    S1_V,
    S1_WIN,
    S1_X,
    S2_EB,
    S2_EE,
    S2_EM,
    S2_ET,
    S2_I,
    S2_VS,
    S2_VU,
    S2_WIN,
    S2_XS,
    S2_XU,
)


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def rhs_hot(model, t, s, ds, p, tab, ex, exa, exv, exd):
    """Right-hand side of the 1-DOF (paper Eq. 10 / physical) or 2-DOF quarter-car equations, inlined at the one
    call site of each integrator's stage loop (saves the call overhead); :func:`rhs` is the called version."""
    if model == MODEL_1DOF:
        _rhs_1dof(t, s, ds, p, tab, ex, exa)
    else:
        _rhs_2dof(t, s, ds, p, tab, ex, exa, exv, exd)


@njit(cache=True, nogil=True, _nrt=False)
def rhs(model, t, s, ds, p, tab, ex, exa, exv, exd):
    """Right-hand side of the 1-DOF (paper Eq. 10 / physical) or 2-DOF quarter-car equations (ds = ds/dt)."""
    rhs_hot(model, t, s, ds, p, tab, ex, exa, exv, exd)


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _rhs_1dof(t, s, ds, p, tab, ex, exa):
    _rhs_1dof_aux(s, ds, p, tab, excite_acc(t, ex, exa))


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _rhs_1dof_aux(s, ds, p, tab, a_exc):
    """1-DOF right-hand side for the excitation acceleration a_exc [m/s^2] (as it enters the equation, before
    the sign P_FSIGN); returns (net magnetic force [N], Eq. 9 radicand [1/s^2], damping [N s/m])."""
    m = p[P_MASS]
    y = p[P_Y0] + s[S1_X]
    v = s[S1_V]
    fmag, rad = spring_force(y, p, tab)
    forcing = p[P_FSIGN] * a_exc
    c, share = damping(y, rad, p)
    fb, pen, prate = bump(y, v, p)
    constant = int(p[P_DLAW]) == DAMP_CONSTANT
    # mechanical part of the damping force (constant law), or the whole Eq. 9 damping force
    force = fmag + m * p[P_GY] + fb - (p[P_CM] * v if constant else c * v)
    if p[P_IND] > 0.0:
        i = s[S1_I]
        force -= p[P_KT] * i
        ds[S1_I] = (p[P_KT] * v - p[P_RTOT] * i) / p[P_IND]
        pe = i * i * p[P_RTOT]
    elif constant:
        force -= p[P_CE] * v
        pe = p[P_CE] * v * v
    else:
        pe = share * c * v * v
    pm = p[P_CM] * v * v if constant else (1.0 - share) * c * v * v
    ds[S1_X] = v
    ds[S1_V] = force / m + forcing
    ds[S1_WIN] = m * forcing * v
    ds[S1_EM] = pm
    ds[S1_EE] = pe
    ds[S1_EB] = (abs(fb) - p[P_KB] * pen) * prate if pen > 0.0 else 0.0
    return fmag, rad, c


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _rhs_2dof(t, s, ds, p, tab, ex, exa, exv, exd):
    ms = p[P_MASS]
    mu = p[P_MU]
    gy = p[P_GY]
    xs = s[S2_XS]
    vs = s[S2_VS]
    xu = s[S2_XU]
    vu = s[S2_VU]
    y = p[P_Y0] + xs - xu
    v = vs - vu
    fmag, _rad = spring_force(y, p, tab)
    fb, pen, prate = bump(y, v, p)
    _acc, vel, dis = excite(t, ex, exa, exv, exd)
    ft, defl, _contact = tyre_force(dis, vel, xu, vu, p)
    fsusp = fmag + fb - p[P_CM] * v  # suspension force on the sprung mass (up)
    if p[P_IND] > 0.0:
        i = s[S2_I]
        fsusp -= p[P_KT] * i
        ds[S2_I] = (p[P_KT] * v - p[P_RTOT] * i) / p[P_IND]
        pe = i * i * p[P_RTOT]
    else:
        fsusp -= p[P_CE] * v
        pe = p[P_CE] * v * v
    ds[S2_XS] = vs
    ds[S2_VS] = (fsusp + ms * gy) / ms
    ds[S2_XU] = vu
    ds[S2_VU] = (ft - fsusp + mu * gy) / mu
    # road input power: tyre force times road velocity (the ledger's input)
    ds[S2_WIN] = ft * vel
    ds[S2_EM] = p[P_CM] * v * v
    ds[S2_EE] = pe
    ds[S2_EB] = (abs(fb) - p[P_KB] * pen) * prate if pen > 0.0 else 0.0
    # tyre dissipation: power into the tyre minus the rate of its elastic energy (0.5 k_t d^2 while stored)
    rate = vel - vu
    elastic = defl > 0.0 or p[P_LIFTOFF] < 0.5
    ds[S2_ET] = ft * rate - (p[P_KTYRE] * defl * rate if elastic else 0.0)
