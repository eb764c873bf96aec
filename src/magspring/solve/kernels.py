"""Numba kernels: right-hand sides, a step-for-step clone of scipy's RK45, and fixed-step RK4.

Everything the integrators need is packed into flat float64 arrays so that one compiled (and cached) version of
each kernel serves every system and excitation:

* ``p``   model parameters (layout: the ``P_*`` indices below; :mod:`magspring.dynamics.packing` fills it),
* ``tab`` the tabulated exact pair force, shape (3, n): force [N], dF/du [N/m^0.5], cumulative integral
  ``Int_0^g F dg'`` [J] at the nodes ``u_i = i du`` of ``u = sqrt(gap)``,
* ``ex``  excitation header (``X_*`` indices) and ``exa, exv, exd`` the sampled base acceleration [m/s^2],
  velocity [m/s] and displacement [m] (linear interpolation between samples).

The adaptive integrator reproduces ``scipy.integrate.solve_ivp(method="RK45")`` (scipy/integrate/_ivp/rk.py):
same Dormand-Prince tableau, same initial-step selection (Hairer, Norsett & Wanner, Solving ODEs I, II.4), same
RMS error norm with ``scale = atol + max(|y|, |y_new|) rtol``, same controller (safety 0.9, factors 0.2..10,
no growth after a rejection) and the same 4th-order dense output. Terminal events (contact) are located on the
dense output by bisection to round-off.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# ---------------------------------------------------------------------------------------------------------------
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

# ---------------------------------------------------------------------------------------------------------------
# model codes
MODEL_1DOF = 0
MODEL_2DOF = 1

# force-law codes
LAW_PAPER = 0
LAW_DIPOLE = 1
LAW_TABLE = 2
LAW_POLY = 3  # conventional polynomial spring about the static point (baselines)

# damping-law codes
DAMP_CONSTANT = 0
DAMP_EQ9 = 1

# radicand rules (paper Eq. 9)
RULE_STOP = 0
RULE_ABS = 1
RULE_ZERO = 2

# parameter indices (shared by 1-DOF and 2-DOF)
P_MASS = 0  # supported (sprung) mass [kg]
P_GY = 1  # signed gravity along +y [m/s^2] (physical: -g; paper Eq. 10: +g)
P_L = 2  # travel L [m]
P_Y0 = 3  # static equilibrium gap [m]
P_LAW = 4
P_K = 5  # force prefactor [N m^2] (paper/dipole) or 0
P_H1 = 6  # moving magnet thickness [m]
P_H2 = 7  # fixed magnet thickness [m]
P_DU = 8  # table node spacing in sqrt(gap) [m^0.5]
P_CM = 9  # mechanical damping [N s/m]
P_CE = 10  # electrical damping [N s/m] (no inductance)
P_DLAW = 11
P_ZETA = 12  # total damping ratio (Eq. 9)
P_EFRAC = 13  # zeta_e / zeta (paper's electrical share)
P_RULE = 14
P_KT = 15  # coil constant [N/A]
P_RTOT = 16  # coil + load resistance [ohm]
P_IND = 17  # coil inductance [H] (> 0 adds the current state)
P_RLOAD = 18  # load resistance [ohm]
P_ZM = 19  # zeta_m (Eq. 13)
P_ZE = 20  # zeta_e (Eq. 13)
P_KB = 21  # bump-stop stiffness [N/m] (0: none)
P_CB = 22  # bump-stop damping [N s/m]
P_CLR = 23  # bump-stop clearance from each end [m]
P_FSIGN = 24  # sign of the excitation in the relative equation (physical: -1, base acceleration; paper: +1)
P_WN = 25  # small-amplitude natural frequency [rad/s] (Eq. 13 for the physical model)
P_K1 = 26  # polynomial spring k1 [N/m]
P_K2 = 27  # k2 [N/m^2]
P_K3 = 28  # k3 [N/m^3]
P_MU = 29  # unsprung mass [kg] (2-DOF)
P_KTYRE = 30  # tyre stiffness [N/m]
P_CTYRE = 31  # tyre damping [N s/m]
P_XU0 = 32  # static tyre deflection [m] (positive = compressed)
P_LIFTOFF = 33  # 1: tyre can lift off (unilateral), 0: bilateral linear tyre
P_G = 34  # |g| [m/s^2]
P_NOTOP = 35  # 1: no top magnet (the paper's two-magnet system of Eqs. 2-6), 0: three magnets
P_SIZE = 40

# excitation header
X_KIND = 0  # 0 none, 1 sine, 2 sampled, 3 sine + sampled
X_AMP = 1  # sine acceleration amplitude [m/s^2]
X_OMEGA = 2  # [rad/s]
X_PHASE = 3  # [rad]
X_T0 = 4  # first sample time [s]
X_DT = 5  # sample interval [s]
X_N = 6  # number of samples
X_SIZE = 8

# status codes
ST_OK = 0
ST_CONTACT = 1
ST_RADICAND = 2
ST_STEP = 3
ST_NONFINITE = 4
ST_MAXSTEPS = 5

# info indices
I_STATUS = 0
I_T = 1  # final time [s]
I_NSTEP = 2
I_NREJ = 3
I_NFEV = 4
I_EVENT_T = 5
I_EVENT_V = 6  # relative speed at the event [m/s]
I_EVENT_SIDE = 7  # -1 bottom contact, +1 top contact
I_NACC = 8  # accumulated output samples
I_NOUT = 9  # stored output samples
I_LIFTOFF_T = 10  # first tyre lift-off time (or -1)
I_LIFTOFF_N = 11  # output samples with the tyre off the road
I_BUMP_T = 12  # first bump-stop engagement (or -1)
I_SETTLE_T = 13  # time of the state snapshot at the start of the averaging window (or -1)
I_PROGRESS = 14  # simulated time reached so far [s] (updated during the run, for progress bars)
I_SUBSTEPS = 15  # RK4 substeps added by the local step control (beyond one per grid step)
I_RADNEG_N = 16  # averaged output samples at which the paper's Eq. 9 radicand was negative
I_LIFTOFF_EV = 17  # separate tyre lift-offs in the averaging window (counted on the output samples)
I_BUMP_N = 18  # averaged output samples on an end stop
I_BUMP_EV = 19  # separate end-stop engagements in the averaging window (counted on the output samples)
I_FLAGS = 20  # previous averaged sample: 1 tyre off the road, 2 on an end stop (for the event counts)
I_SIZE = 24

# 1-DOF state layout
S1_X, S1_V, S1_WIN, S1_EM, S1_EE, S1_EB, S1_I = 0, 1, 2, 3, 4, 5, 6
# 2-DOF state layout: sprung deviation/velocity, unsprung deviation/velocity, energies, coil current
S2_XS, S2_VS, S2_XU, S2_VU, S2_WIN, S2_EM, S2_EE, S2_EB, S2_ET, S2_I = 0, 1, 2, 3, 4, 5, 6, 7, 8, 9

# observables (1-DOF and 2-DOF share the first ones)
O_GAP = 0  # gap to the bottom magnet [m]
O_VREL = 1  # relative (suspension) velocity [m/s]
O_AREL = 2  # relative acceleration [m/s^2] (the paper's response acceleration)
O_ABASE = 3  # base acceleration [m/s^2] (1-DOF: frame; 2-DOF: road)
O_ABODY = 4  # absolute body acceleration [m/s^2]
O_EXC = 5  # raw excitation value as it enters the equation (paper: a(t) of Eq. 10) [m/s^2]
O_PELEC = 6  # electrical power (all electrical dissipation) [W]
O_PMECH = 7  # mechanical damping power [W]
O_PEQ11 = 8  # paper Eq. 11 power as printed [W]
O_PEQ13G = 9  # paper Eq. 13 with y = gap [W]
O_PEQ13D = 10  # paper Eq. 13 with y = deviation from equilibrium [W]
O_PIN = 11  # power input by the excitation [W]
O_DAMP = 12  # damping coefficient [N s/m]
O_RADIC = 13  # Eq. 9 radicand [1/s^2]
O_PLOAD = 14  # power into the load resistor [W]
O_FMAG = 15  # net magnetic force [N]
O_VBASE = 16  # base velocity [m/s]
O_TYRE = 17  # dynamic tyre force (2-DOF) [N]
O_CONTACT = 18  # tyre in contact (2-DOF) [-]
O_XU = 19  # unsprung displacement (2-DOF) [m]
O_ROAD = 20  # road / base displacement [m]
O_CURRENT = 21  # coil current [A]
O_VLOAD = 22  # load voltage [V]
O_AW = 23  # ISO 2631-1 Wk-weighted body acceleration [m/s^2] (causal IIR at the output rate)
NOBS = 24
NACC = 6  # accumulator rows: sum, sum of squares, sum of |.|, max, min, sum of 4th powers
# observables whose statistics the kernels accumulate (the summary uses only these; the others stay at 0/+-inf)
ACC_IDX = np.array([O_GAP, O_VREL, O_AREL, O_ABASE, O_ABODY, O_EXC, O_PELEC, O_PMECH, O_PEQ11, O_PEQ13G, O_PEQ13D,
                    O_PIN, O_PLOAD, O_TYRE, O_AW], dtype=np.int64)


# ---------------------------------------------------------------------------------------------------------------
@njit(cache=True, nogil=True, _nrt=False, inline="always")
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


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def pair_force(g, p, tab):
    """Repulsive pair force [N] at gap g [m] for the law in p."""
    law = int(p[P_LAW])
    if law == LAW_TABLE:
        du = p[P_DU]
        _u, i, t = _panel(g, du, tab.shape[1])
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


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def pair_force_gradient(g, p, tab):
    """dF/dg of the pair force [N/m] (negative for repulsion)."""
    law = int(p[P_LAW])
    if law == LAW_TABLE:
        du = p[P_DU]
        u, i, t = _panel(g, du, tab.shape[1])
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


@njit(cache=True, nogil=True, _nrt=False, inline="always")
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


@njit(cache=True, nogil=True, _nrt=False)
def local_omega(model, s, p, tab):
    """Fastest local angular frequency of the linearised system at state s [rad/s] (RK4 step control)."""
    if model == MODEL_1DOF:
        y = p[P_Y0] + s[S1_X]
        return math.sqrt(spring_stiffness(y, p, tab) / p[P_MASS])
    y = p[P_Y0] + s[S2_XS] - s[S2_XU]
    k = spring_stiffness(y, p, tab)
    return max(math.sqrt((k + p[P_KTYRE]) / p[P_MU]), math.sqrt(k / p[P_MASS]))


@njit(cache=True, nogil=True, _nrt=False)
def pair_integral(g, p, tab):
    """An antiderivative Phi(g) of the pair force [J] (table: Int_0^g F; dipole laws: closed form)."""
    law = int(p[P_LAW])
    if law == LAW_TABLE:
        du = p[P_DU]
        _u, i, t = _panel(g, du, tab.shape[1])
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


@njit(cache=True, nogil=True, _nrt=False, inline="always")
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


@njit(cache=True, nogil=True, _nrt=False)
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


@njit(cache=True, nogil=True, _nrt=False, inline="always")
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


@njit(cache=True, nogil=True, _nrt=False, inline="always")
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


@njit(cache=True, nogil=True, _nrt=False, inline="always")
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


@njit(cache=True, nogil=True, _nrt=False, inline="always")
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


@njit(cache=True, nogil=True, _nrt=False)
def observe(model, t, s, p, tab, ex, exa, exv, exd, work, obs):
    """Fill the observable vector obs (O_* indices) at (t, s); work is a scratch array of the state size."""
    for k in range(NOBS):
        obs[k] = 0.0
    acc, vel, dis = excite(t, ex, exa, exv, exd)
    if model == MODEL_1DOF:
        fmag, rad, c = _rhs_1dof_aux(s, work, p, tab, acc)
        m = p[P_MASS]
        x = s[S1_X]
        y = p[P_Y0] + x
        v = s[S1_V]
        arel = work[S1_V]
        abase = -p[P_FSIGN] * acc  # the frame acceleration implied by the forcing
        obs[O_GAP] = y
        obs[O_VREL] = v
        obs[O_AREL] = arel
        obs[O_ABASE] = abase
        obs[O_ABODY] = arel + abase
        obs[O_EXC] = acc
        obs[O_VBASE] = vel
        obs[O_PELEC] = work[S1_EE]
        obs[O_PMECH] = work[S1_EM]
        obs[O_PEQ11] = -m * acc * vel - m * acc * v
        obs[O_PIN] = work[S1_WIN]
        obs[O_DAMP] = c
        obs[O_RADIC] = rad if int(p[P_DLAW]) == DAMP_EQ9 else 0.0
        obs[O_FMAG] = fmag
        obs[O_ROAD] = -p[P_FSIGN] * dis
        if int(p[P_DLAW]) == DAMP_EQ9:
            r = rad
            if r < 0.0:
                r = -r if int(p[P_RULE]) == RULE_ABS else 0.0
            wn = math.sqrt(r)
        else:
            wn = p[P_WN]
        z = p[P_ZM] + p[P_ZE]
        e13 = m * p[P_ZE] * wn * wn * wn / (4.0 * z) if z > 0.0 else 0.0
        obs[O_PEQ13G] = e13 * y * y
        obs[O_PEQ13D] = e13 * x * x
        if p[P_IND] > 0.0:
            i = s[S1_I]
        elif p[P_RTOT] > 0.0:
            i = p[P_KT] * v / p[P_RTOT]
        else:
            i = 0.0
        obs[O_CURRENT] = i
        if p[P_RTOT] > 0.0:
            obs[O_PLOAD] = i * i * p[P_RLOAD]
            obs[O_VLOAD] = i * p[P_RLOAD]
        else:
            obs[O_PLOAD] = obs[O_PELEC]
        return
    # 2-DOF
    rhs(model, t, s, work, p, tab, ex, exa, exv, exd)
    ms = p[P_MASS]
    xs = s[S2_XS]
    xu = s[S2_XU]
    y = p[P_Y0] + xs - xu
    v = s[S2_VS] - s[S2_VU]
    fmag, rad = spring_force(y, p, tab)
    ft, _defl, contact = tyre_force(dis, vel, xu, s[S2_VU], p)
    obs[O_GAP] = y
    obs[O_VREL] = v
    obs[O_AREL] = work[S2_VS] - work[S2_VU]
    obs[O_ABASE] = acc
    obs[O_ABODY] = work[S2_VS]
    obs[O_EXC] = acc
    obs[O_VBASE] = vel
    obs[O_PELEC] = work[S2_EE]
    obs[O_PMECH] = work[S2_EM]
    obs[O_PEQ11] = -ms * acc * vel - ms * acc * v
    obs[O_PIN] = work[S2_WIN]
    obs[O_DAMP] = p[P_CM] + p[P_CE]
    obs[O_FMAG] = fmag
    obs[O_TYRE] = ft - p[P_KTYRE] * p[P_XU0]
    obs[O_CONTACT] = contact
    obs[O_XU] = xu
    obs[O_ROAD] = dis
    if p[P_IND] > 0.0:
        i = s[S2_I]
    elif p[P_RTOT] > 0.0:
        i = p[P_KT] * v / p[P_RTOT]
    else:
        i = 0.0
    obs[O_CURRENT] = i
    if p[P_RTOT] > 0.0:
        obs[O_PLOAD] = i * i * p[P_RLOAD]
        obs[O_VLOAD] = i * p[P_RLOAD]
    else:
        obs[O_PLOAD] = obs[O_PELEC]
    z = p[P_ZM] + p[P_ZE]
    e13 = ms * p[P_ZE] * p[P_WN] ** 3 / (4.0 * z) if z > 0.0 else 0.0
    obs[O_PEQ13G] = e13 * y * y
    obs[O_PEQ13D] = e13 * (xs - xu) * (xs - xu)


@njit(cache=True, nogil=True, _nrt=False)
def stored_energy(model, s, p, tab):
    """Stored (kinetic + spring + gravitational + inductive + bump + tyre) energy [J] at state s."""
    if model == MODEL_1DOF:
        m = p[P_MASS]
        y = p[P_Y0] + s[S1_X]
        v = s[S1_V]
        e = 0.5 * m * v * v + spring_potential(y, p, tab) - m * p[P_GY] * y
        _fb, pen, _prate = bump(y, 0.0, p)
        e += 0.5 * p[P_KB] * pen * pen
        if p[P_IND] > 0.0:
            e += 0.5 * p[P_IND] * s[S1_I] * s[S1_I]
        return e
    ms = p[P_MASS]
    mu = p[P_MU]
    xs = s[S2_XS]
    xu = s[S2_XU]
    y = p[P_Y0] + xs - xu
    e = 0.5 * ms * s[S2_VS] ** 2 + 0.5 * mu * s[S2_VU] ** 2
    e += spring_potential(y, p, tab) - ms * p[P_GY] * xs - mu * p[P_GY] * xu
    _fb, pen, _prate = bump(y, 0.0, p)
    e += 0.5 * p[P_KB] * pen * pen
    if p[P_IND] > 0.0:
        e += 0.5 * p[P_IND] * s[S2_I] * s[S2_I]
    return e


@njit(cache=True, nogil=True, _nrt=False)
def tyre_elastic_energy(s, p, t, ex, exa, exv, exd):
    """Elastic energy stored in the tyre [J] (0 when lifted off): 0.5 k_t d^2 for deflection d > 0."""
    _acc, _vel, dis = excite(t, ex, exa, exv, exd)
    defl = p[P_XU0] + dis - s[S2_XU]
    if p[P_LIFTOFF] > 0.5 and defl < 0.0:
        return 0.0
    return 0.5 * p[P_KTYRE] * defl * defl


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _gap(model, s, p):
    if model == MODEL_1DOF:
        return p[P_Y0] + s[S1_X]
    return p[P_Y0] + s[S2_XS] - s[S2_XU]


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _relvel(model, s):
    if model == MODEL_1DOF:
        return s[S1_V]
    return s[S2_VS] - s[S2_VU]


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _event_value(model, s, p, tab, which):
    """Event functions: which=0 gap (bottom contact at 0), 1 L - gap (top), 2 Eq. 9 radicand."""
    y = _gap(model, s, p)
    if which == 0:
        return y
    if which == 1:
        return p[P_L] - y
    _f, rad = spring_force(y, p, tab)
    return rad


@njit(cache=True, nogil=True, _nrt=False)
def _accumulate(obs, acc, t, settle):
    if t < settle:
        return 0
    for kk in range(ACC_IDX.size):
        k = ACC_IDX[kk]
        o = obs[k]
        acc[0, k] += o
        acc[1, k] += o * o
        acc[2, k] += abs(o)
        if o > acc[3, k]:
            acc[3, k] = o
        if o < acc[4, k]:
            acc[4, k] = o
        o2 = o * o
        acc[5, k] += o2 * o2
    return 1


@njit(cache=True, nogil=True, _nrt=False)
def _rms_norm(x, n):
    s = 0.0
    for i in range(n):
        s += x[i] * x[i]
    return math.sqrt(s / n)


@njit(cache=True, nogil=True, _nrt=False)
def _weight(x, filt):
    """One sample through the weighting filter: rows [b0, b1, b2, a0, a1, a2, z0, z1] (DF-II transposed)."""
    for j in range(filt.shape[0]):
        y = filt[j, 0] * x + filt[j, 6]
        filt[j, 6] = filt[j, 1] * x - filt[j, 4] * y + filt[j, 7]
        filt[j, 7] = filt[j, 2] * x - filt[j, 5] * y
        x = y
    return x


@njit(cache=True, nogil=True, _nrt=False)
def _record(model, t, s, p, tab, ex, exa, exv, exd, work, obs, acc, settle, store, out_t, out_obs, info, k,
            s_settle, filt, sel):
    observe(model, t, s, p, tab, ex, exa, exv, exd, work, obs)
    obs[O_AW] = _weight(obs[O_ABODY], filt) if filt.shape[0] > 0 else 0.0
    if info[I_SETTLE_T] < 0.0 and t >= settle:
        info[I_SETTLE_T] = t
        for j in range(s.size):
            s_settle[j] = s[j]
    if obs[O_RADIC] < 0.0 and t >= settle:
        info[I_RADNEG_N] += 1
    if t >= settle:
        prev = int(info[I_FLAGS])
        flags = 0
        if model == MODEL_2DOF and obs[O_CONTACT] < 0.5:
            flags |= 1
            info[I_LIFTOFF_N] += 1
            if info[I_LIFTOFF_T] < 0.0:
                info[I_LIFTOFF_T] = t
            if (prev & 1) == 0:
                info[I_LIFTOFF_EV] += 1
        if p[P_KB] > 0.0 and (obs[O_GAP] < p[P_CLR] or obs[O_GAP] > p[P_L] - p[P_CLR]):
            flags |= 2
            info[I_BUMP_N] += 1
            if (prev & 2) == 0:
                info[I_BUMP_EV] += 1
        info[I_FLAGS] = flags
    info[I_NACC] += _accumulate(obs, acc, t, settle)
    if store:
        out_t[k] = t
        for j in range(sel.size):
            out_obs[j, k] = obs[sel[j]]
        info[I_NOUT] = k + 1


@njit(cache=True, nogil=True, _nrt=False)
def _check_finite(s, n):
    for i in range(n):
        if not math.isfinite(s[i]):
            return False
    return True


@njit(cache=True, nogil=True, _nrt=False)
def _bump_check(model, s, p, t, info):
    if p[P_KB] > 0.0 and info[I_BUMP_T] < 0.0:
        y = _gap(model, s, p)
        if y < p[P_CLR] or y > p[P_L] - p[P_CLR]:
            info[I_BUMP_T] = t


@njit(cache=True, nogil=True, _nrt=False)
def init_accumulators(acc, info):
    for k in range(NOBS):
        acc[0, k] = 0.0
        acc[1, k] = 0.0
        acc[2, k] = 0.0
        acc[3, k] = -np.inf
        acc[4, k] = np.inf
        acc[5, k] = 0.0
    for i in range(I_SIZE):
        info[i] = 0.0
    info[I_LIFTOFF_T] = -1.0
    info[I_BUMP_T] = -1.0
    info[I_EVENT_T] = -1.0
    info[I_SETTLE_T] = -1.0


# ---------------------------------------------------------------------------------------------------------------
@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _dp54_point(model, p, tab, ex, exa, exv, exd, s0, t_end, rtol, atol, max_step, dt_out, settle,
                store, out_t, out_obs, acc, info, s_final, s_settle, filt, sel, max_steps, ws):
    """Adaptive Dormand-Prince 5(4), a step-for-step clone of scipy's RK45 (module docstring).

    Outputs are the observables on the grid ``k * dt_out`` (dense output), accumulated (and stored if
    ``store``). Terminal events: contact (gap 0 or L), and the Eq. 9 radicand turning negative when the
    paper model's rule is "stop". Returns the status code (also in ``info[I_STATUS]``).
    """
    n = s0.size
    init_accumulators(acc, info)
    y = ws[0, :n]
    f = ws[1, :n]
    work = ws[2, :n]
    ynew = ws[3, :n]
    ystage = ws[4, :n]
    err = ws[5, :n]
    scale = ws[6, :n]
    ytmp = ws[7, :n]
    obs = ws[8, :NOBS]
    K = ws[9:16, :n]  # stages
    Q = ws[16:20, :n]  # dense-output coefficients (transposed: Q[c, i])
    for i in range(n):
        y[i] = s0[i]
    t = 0.0
    rhs(model, t, y, f, p, tab, ex, exa, exv, exd)
    nfev = 1
    # --- initial step (scipy.integrate._ivp.common.select_initial_step, order 4)
    interval = abs(t_end)
    for i in range(n):
        scale[i] = atol[i] + abs(y[i]) * rtol
    d0 = 0.0
    d1 = 0.0
    for i in range(n):
        d0 += (y[i] / scale[i]) ** 2
        d1 += (f[i] / scale[i]) ** 2
    d0 = math.sqrt(d0 / n)
    d1 = math.sqrt(d1 / n)
    if d0 < 1e-5 or d1 < 1e-5:
        h0 = 1e-6
    else:
        h0 = 0.01 * d0 / d1
    h0 = min(h0, interval)
    for i in range(n):
        ytmp[i] = y[i] + h0 * f[i]
    rhs(model, t + h0, ytmp, work, p, tab, ex, exa, exv, exd)
    nfev += 1
    d2 = 0.0
    for i in range(n):
        d2 += ((work[i] - f[i]) / scale[i]) ** 2
    d2 = math.sqrt(d2 / n) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / 5.0)
    h_abs = min(100 * h0, h1, interval, max_step)
    # --- first output at t = 0
    kout = 0
    n_out_max = out_t.size if store else 0
    _record(model, 0.0, y, p, tab, ex, exa, exv, exd, work, obs, acc, settle, store, out_t, out_obs, info, kout,
            s_settle, filt, sel)
    kout += 1
    status = ST_OK
    rule_stop = int(p[P_DLAW]) == DAMP_EQ9 and int(p[P_RULE]) == RULE_STOP
    nstep = 0
    nrej = 0
    err_exp = -1.0 / 5.0
    while t < t_end:
        if nstep >= max_steps:
            status = ST_MAXSTEPS
            break
        min_step = 10.0 * _ulp(t)
        if h_abs > max_step:
            h_abs = max_step
        elif h_abs < min_step:
            h_abs = min_step
        accepted = False
        rejected = False
        failed = False
        h = 0.0
        t_new = t
        while not accepted:
            if h_abs < min_step:
                failed = True
                break
            h = h_abs
            t_new = t + h
            if t_new - t_end > 0:
                t_new = t_end
            h = t_new - t
            h_abs = abs(h)
            # rk_step
            for i in range(n):
                K[0, i] = f[i]
            for st in range(1, 7):
                # stages 1..5 at t + c h; stage 6 is the FSAL evaluation at (t + h, y_new)
                if st < 6:
                    for i in range(n):
                        dy = 0.0
                        for j in range(st):
                            dy += K[j, i] * RK_A[st, j]
                        ystage[i] = y[i] + dy * h
                    tst = t + RK_C[st] * h
                else:
                    for i in range(n):
                        acc5 = 0.0
                        for j in range(6):
                            acc5 += K[j, i] * RK_B[j]
                        ynew[i] = y[i] + h * acc5
                        ystage[i] = ynew[i]
                    tst = t + h
                rhs_hot(model, tst, ystage, work, p, tab, ex, exa, exv, exd)
                for i in range(n):
                    K[st, i] = work[i]
            nfev += 6
            finite = True
            for i in range(n):
                e = 0.0
                for j in range(7):
                    e += K[j, i] * RK_E[j]
                err[i] = e * h
                scale[i] = atol[i] + max(abs(y[i]), abs(ynew[i])) * rtol
                if not math.isfinite(ynew[i]) or not math.isfinite(err[i]):
                    finite = False
            if finite:
                en = 0.0
                for i in range(n):
                    en += (err[i] / scale[i]) ** 2
                error_norm = math.sqrt(en / n)
            else:
                error_norm = np.inf
            if error_norm < 1.0:
                if error_norm == 0.0:
                    factor = MAX_FACTOR
                else:
                    factor = min(MAX_FACTOR, SAFETY * error_norm ** err_exp)
                if rejected:
                    factor = min(1.0, factor)
                h_abs *= factor
                accepted = True
            else:
                if math.isfinite(error_norm):
                    h_abs *= max(MIN_FACTOR, SAFETY * error_norm ** err_exp)
                else:
                    h_abs *= MIN_FACTOR
                rejected = True
                nrej += 1
        if failed:
            status = ST_STEP
            break
        nstep += 1
        if (nstep & 1023) == 0:
            info[I_PROGRESS] = t_new
        # dense-output coefficients Q = K^T P
        for i in range(n):
            for c in range(4):
                qq = 0.0
                for j in range(7):
                    qq += K[j, i] * RK_P[j, c]
                Q[c, i] = qq
        # --- events on [t, t_new]
        ev_theta = 2.0
        ev_kind = -1
        for which in range(3):
            if which == 2 and not rule_stop:
                continue
            g_new = _event_value(model, ynew, p, tab, which)
            if g_new <= 0.0:
                lo = 0.0
                hi = 1.0
                for _it in range(80):
                    mid = 0.5 * (lo + hi)
                    _dense(y, Q, h, mid, ytmp)
                    if _event_value(model, ytmp, p, tab, which) <= 0.0:
                        hi = mid
                    else:
                        lo = mid
                    if hi - lo < 1e-16:
                        break
                if hi < ev_theta:
                    ev_theta = hi
                    ev_kind = which
        t_stop = t_new
        if ev_kind >= 0:
            t_stop = t + ev_theta * h
        # --- outputs in (t, t_stop]
        while True:
            tk = kout * dt_out
            if tk > t_stop + 1e-9 * dt_out or tk > t_end + 1e-9 * dt_out:
                break
            if store and kout >= n_out_max:
                break
            theta = (tk - t) / h if h > 0 else 1.0
            if theta > 1.0:
                theta = 1.0
            _dense(y, Q, h, theta, ytmp)
            _record(model, tk, ytmp, p, tab, ex, exa, exv, exd, work, obs, acc, settle, store, out_t, out_obs,
                    info, kout, s_settle, filt, sel)
            kout += 1
        if ev_kind >= 0:
            _dense(y, Q, h, ev_theta, ytmp)
            for i in range(n):
                y[i] = ytmp[i]
            t = t_stop
            info[I_EVENT_T] = t
            info[I_EVENT_V] = _relvel(model, y)
            if ev_kind == 2:
                status = ST_RADICAND
            else:
                status = ST_CONTACT
                info[I_EVENT_SIDE] = -1.0 if ev_kind == 0 else 1.0
            break
        for i in range(n):
            y[i] = ynew[i]
            f[i] = K[6, i]
        t = t_new
        _bump_check(model, y, p, t, info)
        if not _check_finite(y, n):
            status = ST_NONFINITE
            break
    info[I_STATUS] = status
    info[I_T] = t
    info[I_NSTEP] = nstep
    info[I_NREJ] = nrej
    info[I_NFEV] = nfev
    for i in range(n):
        s_final[i] = y[i]
    return status


@njit(cache=True, nogil=True, _nrt=False)
def _ulp(t):
    """``|nextafter(t, +inf) - t|`` for t >= 0 (scipy's min_step uses 10 times this)."""
    if t == 0.0:
        return 5e-324
    _m, e = math.frexp(t)
    return math.ldexp(1.0, e - 53)


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _dense(y, Q, h, theta, out):
    x1 = theta
    x2 = x1 * theta
    x3 = x2 * theta
    x4 = x3 * theta
    for i in range(y.size):
        out[i] = y[i] + h * (Q[0, i] * x1 + Q[1, i] * x2 + Q[2, i] * x3 + Q[3, i] * x4)


# ---------------------------------------------------------------------------------------------------------------
@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _rk4_point(model, p, tab, ex, exa, exv, exd, s0, t_end, h, decim, settle, store, out_t, out_obs, acc,
               info, s_final, s_settle, filt, sel, ws):
    """Classic fixed-step RK4 with step ``h`` [s]; observables every ``decim`` steps.

    Contact and the Eq. 9 stop rule are checked at every step; the crossing time is located on the cubic Hermite
    interpolant of the gap between the step's end points (from gap and relative velocity at both ends). When
    ``t_end`` is not a multiple of ``h`` the last step is shortened so that the run ends exactly at ``t_end``.
    """
    n = s0.size
    init_accumulators(acc, info)
    y = ws[0, :n]
    k1 = ws[1, :n]
    k2 = ws[2, :n]
    k3 = ws[3, :n]
    k4 = ws[4, :n]
    tmp = ws[5, :n]
    work = ws[6, :n]
    y_start = ws[7, :n]
    obs = ws[8, :NOBS]
    for i in range(n):
        y[i] = s0[i]
    nfull = int(math.floor(t_end / h * (1.0 + 1e-12)))
    rem = t_end - nfull * h
    nsteps = nfull + 1 if rem > 1e-9 * h else nfull
    kout = 0
    n_out_max = out_t.size if store else 0
    _record(model, 0.0, y, p, tab, ex, exa, exv, exd, work, obs, acc, settle, store, out_t, out_obs, info, kout,
            s_settle, filt, sel)
    kout += 1
    status = ST_OK
    rule_stop = int(p[P_DLAW]) == DAMP_EQ9 and int(p[P_RULE]) == RULE_STOP
    t = 0.0
    h_full = h
    nsub_total = 0
    wl_next = -1.0  # local omega at the current state, when already known [rad/s]
    t_fail = 0.0
    ngrid = 0  # grid steps begun
    for step in range(nsteps):
        ngrid += 1
        t = step * h_full
        h_grid = h_full if step < nfull else rem
        if (step & 4095) == 0:
            info[I_PROGRESS] = t
        # local step control: subdivide this grid step where the spring is much stiffer than at equilibrium
        # (near the magnets, on the end stops) so that omega_local * h <= 0.25 on every substep. omega is taken
        # at both ends of the grid step: the start (known) and the end of a first attempt; when the end is stiffer
        # than the substep allows (the step ran onto an end stop), the grid step is redone from its start with
        # finer substeps, until both ends satisfy the bound
        for i in range(n):
            y_start[i] = y[i]
        if wl_next < 0.0:
            wl_next = local_omega(model, y, p, tab)
        wl = wl_next
        nsub = 1
        if wl * h_grid > 0.25:
            nsub = int(math.ceil(wl * h_grid / 0.25))
        while True:
            if nsub > 100000:
                nsub = 100000
            h = h_grid / nsub
            nsub_total += nsub
            ev = -1
            for sub in range(nsub):
                ts = t + sub * h
                for stage in range(4):
                    if stage == 0:
                        for i in range(n):
                            tmp[i] = y[i]
                        tt = ts
                    elif stage == 3:
                        for i in range(n):
                            tmp[i] = y[i] + h * k3[i]
                        tt = ts + h
                    elif stage == 1:
                        for i in range(n):
                            tmp[i] = y[i] + 0.5 * h * k1[i]
                        tt = ts + 0.5 * h
                    else:
                        for i in range(n):
                            tmp[i] = y[i] + 0.5 * h * k2[i]
                        tt = ts + 0.5 * h
                    rhs_hot(model, tt, tmp, work, p, tab, ex, exa, exv, exd)
                    kk = k1 if stage == 0 else (k2 if stage == 1 else (k3 if stage == 2 else k4))
                    for i in range(n):
                        kk[i] = work[i]
                for i in range(n):
                    tmp[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
                if not _check_finite(tmp, n):
                    status = ST_NONFINITE
                    t_fail = ts + h
                    break
                # events at the substep end
                for which in range(3):
                    if which == 2 and not rule_stop:
                        continue
                    if _event_value(model, tmp, p, tab, which) <= 0.0:
                        ev = which
                        break
                if ev >= 0:
                    # locate the crossing on the cubic Hermite interpolant of the state over the substep
                    rhs(model, ts + h, tmp, k4, p, tab, ex, exa, exv, exd)
                    lo = 0.0
                    hi = 1.0
                    for _it in range(80):
                        mid = 0.5 * (lo + hi)
                        _hermite_state(y, k1, tmp, k4, h, mid, work)
                        if _event_value(model, work, p, tab, ev) <= 0.0:
                            hi = mid
                        else:
                            lo = mid
                        if hi - lo < 1e-16:
                            break
                    _hermite_state(y, k1, tmp, k4, h, hi, work)
                    for i in range(n):
                        y[i] = work[i]
                    t_fail = ts + hi * h
                    status = ST_RADICAND if ev == 2 else ST_CONTACT
                    break
                for i in range(n):
                    y[i] = tmp[i]
            if status == ST_OK:
                wl_next = local_omega(model, y, p, tab)
                w_chk = wl_next
            elif status == ST_NONFINITE:
                w_chk = local_omega(model, y, p, tab)  # at the last finite state: was the substep too coarse?
            else:
                break  # contact / radicand event, located on the substep's interpolant
            if nsub >= 100000 or not math.isfinite(w_chk) or w_chk * h <= 0.25 * (1.0 + 1e-12):
                break
            # the end of this attempt is stiffer than its substeps allow (it ran onto an end stop or towards a
            # magnet): redo the grid step from its start, at least twice as finely
            nsub = max(2 * nsub, int(math.ceil(w_chk * h_grid / 0.25)))
            status = ST_OK
            wl_next = -1.0
            for i in range(n):
                y[i] = y_start[i]
        if status != ST_OK:
            t = t_fail
            if status == ST_CONTACT or status == ST_RADICAND:
                info[I_EVENT_T] = t
                info[I_EVENT_V] = _relvel(model, y)
                if status == ST_CONTACT:
                    info[I_EVENT_SIDE] = -1.0 if ev == 0 else 1.0
        if status != ST_OK:
            break
        t = (step + 1) * h_full if step < nfull else t_end
        _bump_check(model, y, p, t, info)
        if step < nfull and (step + 1) % decim == 0:
            if not store or kout < n_out_max:
                _record(model, t, y, p, tab, ex, exa, exv, exd, work, obs, acc, settle, store, out_t, out_obs,
                        info, kout, s_settle, filt, sel)
                kout += 1
    info[I_STATUS] = status
    info[I_T] = t
    info[I_NSTEP] = nsub_total
    info[I_SUBSTEPS] = nsub_total - ngrid
    info[I_NFEV] = 4 * nsub_total
    for i in range(n):
        s_final[i] = y[i]
    return status


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _hermite_state(y0, f0, y1, f1, h, theta, out):
    t = theta
    t2 = t * t
    t3 = t2 * t
    h00 = 2 * t3 - 3 * t2 + 1
    h10 = t3 - 2 * t2 + t
    h01 = -2 * t3 + 3 * t2
    h11 = t3 - t2
    for i in range(y0.size):
        out[i] = h00 * y0[i] + h10 * h * f0[i] + h01 * y1[i] + h11 * h * f1[i]


# ---------------------------------------------------------------------------------------------------------------
# Entry points. Each loops over parameter points (row k of every array is one point, packed exactly as a single
# run) and integrates them one after the other in compiled code; a single run is a batch of one. Results land in
# ACC[k], INFO[k], SF[k] (final state) and SS[k] (state at the start of the averaging window); a failing point
# (contact, divergence) only sets its own status in INFO[k]. Trajectories are stored only for a single point
# (store=True). One compiled function per integrator serves single runs and batches alike. FILT[k] holds the
# weighting filter's coefficients and state of point k (zero state on entry; the kernel updates it). WS is scratch
# space from :func:`workspace`: the kernels are compiled without numba's reference-counting runtime
# (``_nrt=False``), whose atomic increments and decrements on every array handed between the inlined functions
# cost the right-hand side three to five times its arithmetic; without it they cannot allocate, so the caller
# passes the scratch arrays.
@njit(cache=True, nogil=True, _nrt=False)
def integrate_dp54(MODEL, P, TAB, EX, EXA, EXV, EXD, S0, t_end, rtol, ATOL, max_step, DT_OUT, settle, store,
                   out_t, out_obs, ACC, INFO, SF, SS, FILT, sel, max_steps, WS):
    """Adaptive Dormand-Prince 5(4) (the scipy RK45 clone of :func:`_dp54_point`) over a batch of points."""
    for k in range(P.shape[0]):
        _dp54_point(MODEL[k], P[k], TAB[k], EX[k], EXA[k], EXV[k], EXD[k], S0[k], t_end, rtol, ATOL[k], max_step,
                    DT_OUT[k], settle, store, out_t, out_obs, ACC[k], INFO[k], SF[k], SS[k], FILT[k], sel, max_steps,
                    WS)


@njit(cache=True, nogil=True, _nrt=False)
def integrate_rk4(MODEL, P, TAB, EX, EXA, EXV, EXD, S0, t_end, H, DECIM, settle, store, out_t, out_obs, ACC, INFO,
                  SF, SS, FILT, sel, WS):
    """Fixed-step RK4 with local step control (:func:`_rk4_point`) over a batch of points."""
    for k in range(P.shape[0]):
        _rk4_point(MODEL[k], P[k], TAB[k], EX[k], EXA[k], EXV[k], EXD[k], S0[k], t_end, H[k], DECIM[k], settle,
                   store, out_t, out_obs, ACC[k], INFO[k], SF[k], SS[k], FILT[k], sel, WS)


WS_ROWS = 20  # workspace rows: 9 vectors (8 of the state's size, one of NOBS), 7 stages, 4 dense-output rows


def workspace(n_state: int) -> np.ndarray:
    """Scratch array for one integrator call (one per concurrent call): shape (WS_ROWS, max(n_state, NOBS)).

    Parameters
    ----------
    n_state : int
        Size of the system's state vector [-].

    Returns
    -------
    numpy.ndarray
    """
    return np.zeros((WS_ROWS, max(int(n_state), NOBS)))
