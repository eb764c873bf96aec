"""Compiled right-hand sides: the 1-DOF (paper Eq. 10 / physical) and 2-DOF quarter-car equations of motion with their
energy-rate states.

With device tables (P_DEV, :mod:`magspring.physics.device`) the coil coupling is K_t(y) (force ``-K_t(y) i``, EMF
``K_t(y) v``; ``-K_t(y)^2 v / R_tot`` without inductance), the eddy force ``-c_eddy(y) v`` and the smoothed
friction ``F_f(y, v)`` act on the relative motion, and two more energy states (indices P_SED, P_SFR) integrate
their losses ``c_eddy v^2`` and ``-F_f v``, so the ledger still closes. Without them every operation of the plain
path is as before (bit-for-bit results)."""

from __future__ import annotations

from numba import njit

from magspring.solve.kernels.excitation import excite, excite_acc
from magspring.solve.kernels.forces import bump, damping, device_terms, spring_force, tyre_force
from magspring.solve.kernels.layout import (
    DAMP_CONSTANT,
    MODEL_1DOF,
    P_CE,
    P_CM,
    P_DEV,
    P_DLAW,
    P_FSIGN,
    P_GTOT,
    P_GY,
    P_IND,
    P_KB,
    P_KT,
    P_KTT,
    P_KTYRE,
    P_LIFTOFF,
    P_MASS,
    P_MU,
    P_RTOT,
    P_SED,
    P_SFR,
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


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def rhs_hot(model, t, s, ds, p, tab, ex, exa, exv, exd):
    """Right-hand side of the 1-DOF (paper Eq. 10 / physical) or 2-DOF quarter-car equations, inlined by LLVM
    (``forceinline``) at the one call site of each integrator's stage loop; :func:`rhs` is the called version."""
    if model == MODEL_1DOF:
        _rhs_1dof(t, s, ds, p, tab, ex, exa)
    else:
        _rhs_2dof(t, s, ds, p, tab, ex, exa, exv, exd)


@njit(cache=True, nogil=True, _nrt=False, forceinline=False, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def rhs(model, t, s, ds, p, tab, ex, exa, exv, exd):
    """Right-hand side of the 1-DOF (paper Eq. 10 / physical) or 2-DOF quarter-car equations (ds = ds/dt)."""
    rhs_hot(model, t, s, ds, p, tab, ex, exa, exv, exd)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def rhs_1dof(model, t, s, ds, p, tab, ex, exa, exv, exd):
    """The 1-DOF right-hand side alone, with the signature of :func:`rhs` (``model`` is not read): the
    specialised entry points (:mod:`~magspring.solve.kernels.entries`) bind it in place of ``rhs``/``rhs_hot``."""
    _rhs_1dof(t, s, ds, p, tab, ex, exa)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def rhs_2dof(model, t, s, ds, p, tab, ex, exa, exv, exd):
    """The 2-DOF quarter-car right-hand side alone, with the signature of :func:`rhs` (``model`` is not read)."""
    _rhs_2dof(t, s, ds, p, tab, ex, exa, exv, exd)


@njit(cache=True, nogil=True, _nrt=False, forceinline=False, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def rhs_1dof_call(model, t, s, ds, p, tab, ex, exa, exv, exd):
    """:func:`rhs_1dof` as a called function (not inlined): bound in place of ``rhs`` at the integrators' cold call
    sites (initial step, event location), as :func:`rhs` is to :func:`rhs_hot`."""
    rhs_1dof(model, t, s, ds, p, tab, ex, exa, exv, exd)


@njit(cache=True, nogil=True, _nrt=False, forceinline=False, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def rhs_2dof_call(model, t, s, ds, p, tab, ex, exa, exv, exd):
    """:func:`rhs_2dof` as a called function (not inlined), bound in place of ``rhs``."""
    rhs_2dof(model, t, s, ds, p, tab, ex, exa, exv, exd)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _rhs_1dof(t, s, ds, p, tab, ex, exa):
    _rhs_1dof_aux(s, ds, p, tab, excite_acc(t, ex, exa))


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _rhs_1dof_aux(s, ds, p, tab, a_exc):
    """1-DOF right-hand side for the excitation acceleration a_exc [m/s^2] (as it enters the equation, before
    the sign P_FSIGN); returns (net magnetic force [N], Eq. 9 radicand [1/s^2], damping [N s/m], coil coupling
    K_t [N/A]), which the output samples reuse (:func:`~.observe.observe_1dof`)."""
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
    dev = p[P_DEV] > 0.0
    if dev:
        kt, ceddy, ffric = device_terms(y, v, p, tab)
    else:
        kt = p[P_KT]
        ceddy = ffric = 0.0
    if p[P_IND] > 0.0:
        i = s[S1_I]
        force -= kt * i
        ds[S1_I] = (kt * v - p[P_RTOT] * i) / p[P_IND]
        pe = i * i * p[P_RTOT]
    elif constant:
        ce = kt * kt * p[P_GTOT] if dev and p[P_KTT] > 0.0 else p[P_CE]
        force -= ce * v
        pe = ce * v * v
    else:
        pe = share * c * v * v
    if dev:
        fe = ceddy * v
        force += ffric - fe
        ds[int(p[P_SED])] = fe * v
        ds[int(p[P_SFR])] = -ffric * v
        if constant:  # the linear damping coefficient, for the observables (the current's share without inductance)
            c = p[P_CM] + ceddy + (0.0 if p[P_IND] > 0.0 else kt * kt * p[P_GTOT] if p[P_KTT] > 0.0 else p[P_CE])
    pm = p[P_CM] * v * v if constant else (1.0 - share) * c * v * v
    ds[S1_X] = v
    ds[S1_V] = force / m + forcing
    ds[S1_WIN] = m * forcing * v
    ds[S1_EM] = pm
    ds[S1_EE] = pe
    ds[S1_EB] = (abs(fb) - p[P_KB] * pen) * prate if pen > 0.0 else 0.0
    return fmag, rad, c, kt


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _rhs_2dof(t, s, ds, p, tab, ex, exa, exv, exd):
    _rhs_2dof_parts(t, s, ds, p, tab, ex, exa, exv, exd)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _rhs_2dof_parts(t, s, ds, p, tab, ex, exa, exv, exd):
    """The quarter car's right-hand side into ds; returns what the output samples reuse
    (:func:`~.observe.observe_2dof`): the road (acceleration [m/s^2], velocity [m/s], displacement [m]), the net
    magnetic force [N], the tyre force [N] and contact [-], the coil coupling K_t [N/A] and the eddy damping
    [N s/m]."""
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
    acc, vel, dis = excite(t, ex, exa, exv, exd)
    ft, defl, contact = tyre_force(dis, vel, xu, vu, p)
    fsusp = fmag + fb - p[P_CM] * v  # suspension force on the sprung mass (up)
    dev = p[P_DEV] > 0.0
    if dev:
        kt, ceddy, ffric = device_terms(y, v, p, tab)
    else:
        kt = p[P_KT]
        ceddy = ffric = 0.0
    if p[P_IND] > 0.0:
        i = s[S2_I]
        fsusp -= kt * i
        ds[S2_I] = (kt * v - p[P_RTOT] * i) / p[P_IND]
        pe = i * i * p[P_RTOT]
    else:
        ce = kt * kt * p[P_GTOT] if dev and p[P_KTT] > 0.0 else p[P_CE]
        fsusp -= ce * v
        pe = ce * v * v
    if dev:
        fe = ceddy * v
        fsusp += ffric - fe
        ds[int(p[P_SED])] = fe * v
        ds[int(p[P_SFR])] = -ffric * v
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
    return acc, vel, dis, fmag, ft, contact, kt, ceddy
