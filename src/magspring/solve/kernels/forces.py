"""Compiled force laws: the magnet pair (exact table or closed form), the spring about its static point, the end
stops, the damping law, the tyre and the device tables (K_t(y), eddy damping, smoothed guide friction)."""

from __future__ import annotations

import math

from numba import njit

from magspring.solve.kernels.layout import (
    DAMP_EQ9,
    LAW_PAPER,
    LAW_POLY,
    LAW_TABLE,
    P_CB,
    P_CE,
    P_CET,
    P_CLR,
    P_CM,
    P_CTYRE,
    P_DG0,
    P_DIDY,
    P_DLAW,
    P_DN,
    P_DU,
    P_EFRAC,
    P_FRT,
    P_GY,
    P_H1,
    P_H2,
    P_IVREG,
    P_IVSTR,
    P_K,
    P_K1,
    P_K2,
    P_K3,
    P_KB,
    P_KT,
    P_KTT,
    P_KTYRE,
    P_L,
    P_LAW,
    P_LIFTOFF,
    P_MASS,
    P_NOTOP,
    P_NTAB,
    P_RULE,
    P_STICK,
    P_XU0,
    P_Y0,
    P_ZETA,
    RULE_ABS,
    TAB_CE,
    TAB_FR,
    TAB_KT,
)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _panel(g, du, n):
    """Table panel of gap g [m]: u = sqrt(g) [m^0.5], panel index i and local coordinate t in [0, 1] (the last
    panel is extended beyond the table; negative gaps clamp to contact)."""
    if g < 0.0:
        g = 0.0
    u = math.sqrt(g)
    x = u / du
    i = int(x)
    if i > n - 2:
        i = n - 2
    return u, i, x - i


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _ntab(p, tab):
    """Nodes of the force table: ``tab``'s width, unless device rows widened it (then P_NTAB)."""
    return int(p[P_NTAB]) if p[P_NTAB] > 0.0 else tab.shape[1]


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def pair_force(g, p, tab):
    """Repulsive pair force [N] at gap g [m] for the law in p."""
    law = int(p[P_LAW])
    if law == LAW_TABLE:
        du = p[P_DU]
        _u, i, t = _panel(g, du, _ntab(p, tab))
        t2 = t * t
        t3 = t2 * t
        return ((2 * t3 - 3 * t2 + 1) * tab[0, i] + (t3 - 2 * t2 + t) * du * tab[1, i]
                + (-2 * t3 + 3 * t2) * tab[0, i + 1] + (t3 - t2) * du * tab[1, i + 1])
    if g == 0.0:
        return math.inf  # both dipole-type laws diverge at contact (the event logic then reports it)
    k = p[P_K]
    h1 = p[P_H1]
    h2 = p[P_H2]
    if law == LAW_PAPER:
        return k * (1.0 / (g * g) + 1.0 / ((g + 2 * h1) * (g + 2 * h1)) + 2.0 / ((g + h1) * (g + h1)))
    return k * (1.0 / (g * g) - 1.0 / ((g + h1) * (g + h1)) - 1.0 / ((g + h2) * (g + h2))
                + 1.0 / ((g + h1 + h2) * (g + h1 + h2)))


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def pair_force_gradient(g, p, tab):
    """dF/dg of the pair force [N/m] (negative for repulsion)."""
    law = int(p[P_LAW])
    if law == LAW_TABLE:
        du = p[P_DU]
        u, i, t = _panel(g, du, _ntab(p, tab))
        if u < 1e-3 * du:
            u = 1e-3 * du  # dF/dg diverges like log(g) at contact: evaluate just off it
            t = 1e-3
        t2 = t * t
        dfdu = ((6 * t2 - 6 * t) / du * tab[0, i] + (3 * t2 - 4 * t + 1) * tab[1, i]
                + (-6 * t2 + 6 * t) / du * tab[0, i + 1] + (3 * t2 - 2 * t) * tab[1, i + 1])
        return dfdu / (2.0 * u)
    k = p[P_K]
    h1 = p[P_H1]
    h2 = p[P_H2]
    if law == LAW_PAPER:
        return -2.0 * k * (1.0 / g**3 + 1.0 / (g + 2 * h1) ** 3 + 2.0 / (g + h1) ** 3)
    return -2.0 * k * (1.0 / g**3 - 1.0 / (g + h1) ** 3 - 1.0 / (g + h2) ** 3 + 1.0 / (g + h1 + h2) ** 3)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def spring_stiffness(y, p, tab):
    """Tangent stiffness -dF/dy of the suspension spring at gap y [N/m] (magnitude; end stops included)."""
    if int(p[P_LAW]) == LAW_POLY:
        x = p[P_Y0] - y
        k = p[P_K1] + 2.0 * p[P_K2] * x + 3.0 * p[P_K3] * x * x
    else:
        L = p[P_L]
        gb = y if y > 1e-12 else 1e-12
        gt = L - y if L - y > 1e-12 else 1e-12
        k = -pair_force_gradient(gb, p, tab)
        if p[P_NOTOP] < 0.5:
            k -= pair_force_gradient(gt, p, tab)
    k = abs(k)
    if p[P_KB] > 0.0 and (y < p[P_CLR] or y > p[P_L] - p[P_CLR]):
        k += p[P_KB]
    return k


@njit(cache=True, nogil=True, _nrt=False, forceinline=False, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def pair_integral(g, p, tab):
    """An antiderivative Phi(g) of the pair force [J] (table: Int_0^g F; dipole laws: closed form)."""
    law = int(p[P_LAW])
    if law == LAW_TABLE:
        du = p[P_DU]
        _u, i, t = _panel(g, du, _ntab(p, tab))
        ui = i * du
        t2 = t * t
        t3 = t2 * t
        t4 = t3 * t
        t5 = t4 * t
        f0 = tab[0, i]
        f1 = tab[0, i + 1]
        d0 = du * tab[1, i]
        d1 = du * tab[1, i + 1]
        # Int F(u) 2u du over [u_i, u_i + t du] with the Hermite cubic in t
        i0 = f0 * (t4 / 2 - t3 + t) + d0 * (t4 / 4 - 2 * t3 / 3 + t2 / 2) + f1 * (-t4 / 2 + t3) + d1 * (t4 / 4 - t3 / 3)
        i1 = (f0 * (2 * t5 / 5 - 3 * t4 / 4 + t2 / 2) + d0 * (t5 / 5 - t4 / 2 + t3 / 3)
              + f1 * (-2 * t5 / 5 + 3 * t4 / 4) + d1 * (t5 / 5 - t4 / 4))
        return tab[2, i] + 2.0 * du * (ui * i0 + du * i1)
    k = p[P_K]
    h1 = p[P_H1]
    h2 = p[P_H2]
    if law == LAW_PAPER:
        return -k * (1.0 / g + 1.0 / (g + 2 * h1) + 2.0 / (g + h1))
    return -k * (1.0 / g - 1.0 / (g + h1) - 1.0 / (g + h2) + 1.0 / (g + h1 + h2))


@njit(cache=True, nogil=True, _nrt=False, forceinline=True)
def spring_force(y, p, tab):
    """Net spring force on the moving magnet, positive up [N], and the Eq. 9 radicand [1/s^2]."""
    if int(p[P_LAW]) == LAW_POLY:
        x = p[P_Y0] - y  # compression from the static point
        f = -p[P_MASS] * p[P_GY] + p[P_K1] * x + p[P_K2] * x * x + p[P_K3] * x * x * x
        return f, 0.0
    L = p[P_L]
    fb = pair_force(y, p, tab)
    ft = pair_force(L - y, p, tab) if p[P_NOTOP] < 0.5 else 0.0
    rad = (ft - fb) / (p[P_MASS] * y) if y > 0.0 else -1e300
    return fb - ft, rad


@njit(cache=True, nogil=True, _nrt=False, forceinline=False, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def spring_potential(y, p, tab):
    """Potential energy of the spring force [J] (up to a constant)."""
    if int(p[P_LAW]) == LAW_POLY:
        x = p[P_Y0] - y
        # F = -dU/dy with F(y) as in spring_force and dx/dy = -1
        return p[P_MASS] * p[P_GY] * y + p[P_K1] * x * x / 2 + p[P_K2] * x ** 3 / 3 + p[P_K3] * x ** 4 / 4
    L = p[P_L]
    if p[P_NOTOP] > 0.5:
        return -pair_integral(y, p, tab)
    return -pair_integral(y, p, tab) - pair_integral(L - y, p, tab)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def bump(y, v, p):
    """Bump-stop force on the moving part (positive up) [N], penetration [m] and penetration rate [m/s]."""
    kb = p[P_KB]
    if kb <= 0.0:
        return 0.0, 0.0, 0.0
    clr = p[P_CLR]
    L = p[P_L]
    if y < clr:
        pen = clr - y
        prate = -v
        f = kb * pen + p[P_CB] * prate
        if f < 0.0:
            f = 0.0
        return f, pen, prate
    if y > L - clr:
        pen = y - (L - clr)
        prate = v
        f = kb * pen + p[P_CB] * prate
        if f < 0.0:
            f = 0.0
        return -f, pen, prate
    return 0.0, 0.0, 0.0


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def damping(y, rad, p):
    """Total damping coefficient [N s/m] and its electrical share [-] (Eq. 9 or constant)."""
    if int(p[P_DLAW]) == DAMP_EQ9:
        rule = int(p[P_RULE])
        r = rad
        if r < 0.0:
            r = -r if rule == RULE_ABS else 0.0
        c = 2.0 * p[P_ZETA] * p[P_MASS] * math.sqrt(r)
        return c, p[P_EFRAC]
    c = p[P_CM] + p[P_CE]
    share = p[P_CE] / c if c > 0.0 else 0.0
    return c, share


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def tyre_force(z_road, v_road, xu, vu, p):
    """Tyre force on the wheel (positive up, static load included) [N], deflection [m], contact flag [-].

    Deflection ``d = d_static + z_road - x_u`` (positive = compressed), force ``k_t d + c_t d'``. With lift-off
    enabled the tyre only pushes: the force is zero when ``d <= 0`` and is clipped at zero when the damping
    term would make it pull.
    """
    defl = p[P_XU0] + z_road - xu
    rate = v_road - vu
    if p[P_LIFTOFF] > 0.5:
        if defl <= 0.0:
            return 0.0, defl, 0.0
        f = p[P_KTYRE] * defl + p[P_CTYRE] * rate
        if f < 0.0:
            f = 0.0
        return f, defl, 1.0
    return p[P_KTYRE] * defl + p[P_CTYRE] * rate, defl, 1.0


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _device_panel(y, p):
    """Panel index i and local coordinate t in [0, 1] of gap y [m] on the device grid (clamped to its ends)."""
    x = (y - p[P_DG0]) * p[P_DIDY]
    n = int(p[P_DN])
    if not x > 0.0:  # also a NaN gap: the integrator's finiteness check then stops the run
        return 0, 0.0
    if x >= n - 1:
        return n - 2, 1.0
    i = int(x)
    return i, x - i


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _device_value(tab, row, i, t):
    """Cubic Hermite interpolant of device row ``row`` (values; row + 1: slopes times the spacing) on panel i at t.

    Written as ``f0 + (f1 - f0) (3t^2 - 2t^3) + t (t - 1) (d0 (t - 1) + d1 t)`` (the Hermite basis regrouped): a
    constant table gives its value exactly.
    """
    f0 = tab[row, i]
    d0 = tab[row + 1, i]
    d1 = tab[row + 1, i + 1]
    return f0 + (tab[row, i + 1] - f0) * t * t * (3.0 - 2.0 * t) + t * (t - 1.0) * (d0 * (t - 1.0) + d1 * t)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _tanh(x):
    """tanh(x) as ``sign(x) (1 - e) / (1 + e)`` with ``e = exp(-2|x|)`` (within 2e-16 of libm's tanh and half its
    cost), and +-1 without any call where tanh is +-1 in double precision (|x| >= 20: 1 - tanh < 1e-17)."""
    if x >= 20.0:
        return 1.0
    if x <= -20.0:
        return -1.0
    e = math.exp(-2.0 * abs(x))
    t = (1.0 - e) / (1.0 + e)
    return t if x >= 0.0 else -t


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def friction_force(fc, v, p):
    """Smoothed Coulomb-Stribeck friction on the moving part [N] for Coulomb amplitude fc [N] at relative speed v
    [m/s]: ``-fc [1 + (s - 1) exp(-(v/v_s)^2)] tanh(v/v_reg)`` (magspring.physics.device).

    The exponential is skipped where ``(v/v_s)^2 >= 40`` (``exp(-40) = 4e-18``: the factor rounds to 1 for any
    stiction ratio below 25) and the tanh where it is +-1 in double precision, so a sliding contact costs a few
    multiplications, and the values are those of the formula."""
    if fc == 0.0:
        return 0.0
    f = fc * _tanh(v * p[P_IVREG])
    sr = p[P_STICK]
    if sr > 1.0:
        q = v * p[P_IVSTR]
        q2 = q * q
        if q2 < 40.0:
            f *= 1.0 + (sr - 1.0) * math.exp(-q2)
    return -f


@njit(cache=True, nogil=True, _nrt=False, forceinline=True)
def device_terms(y, v, p, tab):
    """Device terms at gap y [m] and relative speed v [m/s]: coil coupling K_t(y) [N/A] (the constant P_KT without a
    table), eddy damping c_eddy(y) [N s/m] and friction force F_f(y, v) [N] (opposing v)."""
    i, t = _device_panel(y, p)
    kt = _device_value(tab, TAB_KT, i, t) if p[P_KTT] > 0.0 else p[P_KT]
    ce = _device_value(tab, TAB_CE, i, t) if p[P_CET] > 0.0 else 0.0
    ff = friction_force(_device_value(tab, TAB_FR, i, t), v, p) if p[P_FRT] > 0.0 else 0.0
    return kt, ce, ff


@njit(cache=True, nogil=True, _nrt=False, forceinline=False, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def friction_slope(y, v, p, tab):
    """An upper bound of |dF_f/dv| [N s/m] at (y [m], v [m/s]): the friction's viscous rate, for the RK4 step
    control (it is ``s F_c / v_reg`` at v = 0 and vanishes once the contact slides)."""
    if p[P_FRT] <= 0.0:
        return 0.0
    i, t = _device_panel(y, p)
    fc = abs(_device_value(tab, TAB_FR, i, t))
    g = _tanh(v * p[P_IVREG])
    sr = p[P_STICK]
    return fc * (sr * (1.0 - g * g) * p[P_IVREG] + (sr - 1.0) * p[P_IVSTR])


@njit(cache=True, nogil=True, _nrt=False, forceinline=False)
def coil_step_omega(kt, r_tot, inductance, inv_mass):
    """The coil circuit's equivalent angular frequency for the RK4 step control [rad/s].

    The current and the relative velocity it acts on form the linear pair ``m dv/dt = -K_t i``,
    ``L di/dt = K_t v - R i`` (kt [N/A], r_tot = R_coil + R_load [ohm], inductance L [H], inv_mass = 1/m [1/kg],
    the reduced mass's inverse 1/m_s + 1/m_u in the quarter car), whose eigenvalues solve
    ``s^2 + lambda s + omega_c^2 = 0`` with ``lambda = R/L`` and ``omega_c^2 = K_t^2 / (m L)``. When they are
    complex (lambda < 2 omega_c) the pair oscillates with |s| = omega_c, which counts as it is. When they are real
    the fast root ``|s| = lambda/2 + sqrt(lambda^2/4 - omega_c^2)`` (close to R/L: the current's decay) counts as
    ``|s| / 8``, as the friction's rate does in :func:`magspring.solve.kernels.integrators.local_omega`: the step
    control's ``omega h <= 0.25`` then keeps ``|s| h <= 2``, inside RK4's real-axis stability interval (-2.78, 0).
    Without inductance (L = 0) the coil is a damper and adds nothing.
    """
    if inductance <= 0.0:
        return 0.0
    lam = r_tot / inductance
    wc2 = kt * kt * inv_mass / inductance
    disc = 0.25 * lam * lam - wc2
    if disc < 0.0:
        return math.sqrt(wc2)
    return 0.125 * (0.5 * lam + math.sqrt(disc))
