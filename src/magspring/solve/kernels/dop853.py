"""Compiled DOP853 point integrator: Dormand & Prince's explicit Runge-Kutta 8(5,3) with its 7th-order dense output.

The method is Hairer's ``dop853`` (E. Hairer, S. P. Norsett, G. Wanner, *Solving Ordinary Differential Equations I*,
2nd ed., Springer 1993, Sec. II.5 and II.10, and the authors' Fortran/C code ``dop853``): twelve stages per step
(the first is the previous step's last, FSAL), the 8th-order solution with the combined 5th/3rd-order error
estimate::

    err = |h| E5^2 / sqrt(E5^2 + 0.01 E3^2) / sqrt(n),  E5^2 = sum (e5_i / sk_i)^2,  E3^2 = sum (e3_i / sk_i)^2,
    sk_i = atol_i + rtol max(|y_i|, |y_new,i|),

and a 7th-order continuous extension that costs three more right-hand-side evaluations. Those three are spent only
on steps in which an output sample or a terminal event falls; the other steps cost 12 evaluations when accepted
(11 new stages and the FSAL evaluation) and 11 when rejected.

Step control (Hairer's PI controller with Gustafsson's stabilisation, HNW I, IV.2, "Lund stabilization"):

    fac = err^(1/8 - 0.2 BETA) / err_old^BETA,  h_new = h / clip(fac / SAFE, 1 / FAC_MAX, 1 / FAC_MIN)

with SAFE = 0.9, FAC_MIN = 0.333 (a step shrinks at most 3x), FAC_MAX = 6 (grows at most 6x), ``err_old`` the error
of the last accepted step (initially 1e-4, floored at 1e-4) and BETA = 0.04: dop853's default is 0 (a pure I
controller); 0.04 is the value of Hairer's DOPRI5, inside the range 0..0.1 that HNW I, IV.2 gives for a smoother
step sequence (on the paper model's 20 s, 10 Hz run at rtol 1e-6 it rejects 14 of 1023 attempted steps). After a
rejection the step shrinks by ``1 / min(1 / FAC_MIN, err^(1/8) / SAFE)`` and the next accepted step does not grow.
The initial step is Hairer's ``hinit`` for order 8 (the rule of scipy's ``select_initial_step``); the last step is
stretched to end exactly at ``t_end`` when it would fall within 1 % of it (dop853's rule), never beyond
``max_step``. A step below 10 ulp(t) stops the run (status "step-too-small").

Argument convention, outputs, accumulators, batches and terminal events (contact at gap 0 or L; the paper's Eq. 9
radicand turning negative under the "stop" rule) are those of
:func:`magspring.solve.kernels.integrators._dp54_point`; events are located on the dense output by bisection to
round-off, only when the event function is <= 0 at the step's end (a sign check otherwise).
"""

from __future__ import annotations

import math

from numba import njit

from magspring.solve.kernels.dp54_tableau import _ulp
from magspring.solve.kernels.excitation import sine_at_sample, sine_rotation
from magspring.solve.kernels.layout import (
    DAMP_EQ9,
    I_EVENT_SIDE,
    I_EVENT_T,
    I_EVENT_V,
    I_NFEV,
    I_NREJ,
    I_NSTEP,
    I_PROGRESS,
    I_SETTLE_T,
    I_STATUS,
    I_T,
    NOBS,
    OMIT_AUX,
    P_DLAW,
    P_RULE,
    RULE_STOP,
    ST_CONTACT,
    ST_MAXSTEPS,
    ST_NONFINITE,
    ST_OK,
    ST_RADICAND,
    ST_STEP,
)
from magspring.solve.kernels.output import (
    _bump_check,
    _check_finite,
    _event_value,
    _record,
    _relvel,
    init_accumulators,
    init_batches,
    record_lean,
    sample_omit,
    sample_state_size,
)
from magspring.solve.kernels.rhs import rhs, rhs_hot

# --- step controller (module docstring)
SAFE = 0.9
FAC_MIN = 0.333
FAC_MAX = 6.0
BETA = 0.04
EXPO1 = 1.0 / 8.0 - 0.2 * BETA
WS_ROWS_DOP = 30  # workspace rows: 6 state vectors, the observables, 16 stages, 7 dense-output rows

# --- the DOP853 tableau, named as in Hairer's dop853 (c_i nodes, a_ij stage weights, b_i the 8th-order weights,
# bhh_i the 3rd-order embedded weights, er_i the 5th-order error weights, d_ij the dense-output weights; stages 14-16
# serve only the dense output). tests/test_dop853.py checks every value against scipy's dop853_coefficients.
C2, C3, C4, C5 = 0.526001519587677318785587544488e-1, 0.789002279381515978178381316732e-1, \
    0.118350341907227396726757197510, 0.281649658092772603273242802490
C6, C7, C8, C9 = 0.333333333333333333333333333333, 0.25, 0.307692307692307692307692307692, \
    0.651282051282051282051282051282
C10, C11, C14, C15, C16 = 0.6, 0.857142857142857142857142857142, 0.1, 0.2, 0.777777777777777777777777777778
A21 = 5.26001519587677318785587544488e-2
A31, A32 = 1.97250569845378994544595329183e-2, 5.91751709536136983633785987549e-2
A41, A43 = 2.95875854768068491816892993775e-2, 8.87627564304205475450678981324e-2
A51, A53, A54 = 2.41365134159266685502369798665e-1, -8.84549479328286085344864962717e-1, \
    9.24834003261792003115737966543e-1
A61, A64, A65 = 3.7037037037037037037037037037e-2, 1.70828608729473871279604482173e-1, \
    1.25467687566822425016691814123e-1
A71, A74, A75, A76 = 3.7109375e-2, 1.70252211019544039314978060272e-1, 6.02165389804559606850219397283e-2, \
    -1.7578125e-2
A81, A84, A85, A86, A87 = 3.70920001185047927108779319836e-2, 1.70383925712239993810214054705e-1, \
    1.07262030446373284651809199168e-1, -1.53194377486244017527936158236e-2, 8.27378916381402288758473766002e-3
A91, A94, A95, A96, A97, A98 = 6.24110958716075717114429577812e-1, -3.36089262944694129406857109825e0, \
    -8.68219346841726006818189891453e-1, 2.75920996994467083049415600797e1, 2.01540675504778934086186788979e1, \
    -4.34898841810699588477366255144e1
A101, A104, A105, A106, A107, A108, A109 = 4.77662536438264365890433908527e-1, -2.48811461997166764192642586468e0, \
    -5.90290826836842996371446475743e-1, 2.12300514481811942347288949897e1, 1.52792336328824235832596922938e1, \
    -3.32882109689848629194453265587e1, -2.03312017085086261358222928593e-2
A111, A114, A115, A116 = -9.3714243008598732571704021658e-1, 5.18637242884406370830023853209e0, \
    1.09143734899672957818500254654e0, -8.14978701074692612513997267357e0
A117, A118, A119, A1110 = -1.85200656599969598641566180701e1, 2.27394870993505042818970056734e1, \
    2.49360555267965238987089396762e0, -3.0467644718982195003823669022e0
A121, A124, A125, A126 = 2.27331014751653820792359768449e0, -1.05344954667372501984066689879e1, \
    -2.00087205822486249909675718444e0, -1.79589318631187989172765950534e1
A127, A128, A129, A1210, A1211 = 2.79488845294199600508499808837e1, -2.85899827713502369474065508674e0, \
    -8.87285693353062954433549289258e0, 1.23605671757943030647266201528e1, 6.43392746015763530355970484046e-1
A141, A147, A148, A149 = 5.61675022830479523392909219681e-2, 2.53500210216624811088794765333e-1, \
    -2.46239037470802489917441475441e-1, -1.24191423263816360469010140626e-1
A1410, A1411, A1412, A1413 = 1.5329179827876569731206322685e-1, 8.20105229563468988491666602057e-3, \
    7.56789766054569976138603589584e-3, -8.298e-3
A151, A156, A157, A158 = 3.18346481635021405060768473261e-2, 2.83009096723667755288322961402e-2, \
    5.35419883074385676223797384372e-2, -5.49237485713909884646569340306e-2
A1511, A1512, A1513, A1514 = -1.08347328697249322858509316994e-4, 3.82571090835658412954920192323e-4, \
    -3.40465008687404560802977114492e-4, 1.41312443674632500278074618366e-1
A161, A166, A167, A168 = -4.28896301583791923408573538692e-1, -4.69762141536116384314449447206e0, \
    7.68342119606259904184240953878e0, 4.06898981839711007970213554331e0
A169, A1613, A1614, A1615 = 3.56727187455281109270669543021e-1, -1.39902416515901462129418009734e-3, \
    2.9475147891527723389556272149e0, -9.15095847217987001081870187138e0
B1, B6, B7, B8 = 5.42937341165687622380535766363e-2, 4.45031289275240888144113950566, \
    1.89151789931450038304281599044, -5.8012039600105847814672114227
B9, B10, B11, B12 = 3.1116436695781989440891606237e-1, -1.52160949662516078556178806805e-1, \
    2.01365400804030348374776537501e-1, 4.47106157277725905176885569043e-2
BHH1, BHH2, BHH3 = 0.244094488188976377952755905512, 0.733846688281611857341361741547, \
    0.220588235294117647058823529412e-1
ER1, ER6, ER7, ER8 = 0.1312004499419488073250102996e-1, -0.1225156446376204440720569753e1, \
    -0.4957589496572501915214079952, 0.1664377182454986536961530415e1
ER9, ER10, ER11, ER12 = -0.3503288487499736816886487290, 0.3341791187130174790297318841, \
    0.8192320648511571246570742613e-1, -0.2235530786388629525884427845e-1
D41, D46, D47, D48, D49, D410 = -0.84289382761090128651353491142e1, 0.56671495351937776962531783590, \
    -0.30689499459498916912797304727e1, 0.23846676565120698287728149680e1, 0.21170345824450282767155149946e1, \
    -0.87139158377797299206789907490
D411, D412, D413, D414, D415, D416 = 0.22404374302607882758541771650e1, 0.63157877876946881815570249290, \
    -0.88990336451333310820698117400e-1, 0.18148505520854727256656404962e2, -0.91946323924783554000451984436e1, \
    -0.44360363875948939664310572000e1
D51, D56, D57, D58, D59, D510 = 0.10427508642579134603413151009e2, 0.24228349177525818288430175319e3, \
    0.16520045171727028198505394887e3, -0.37454675472269020279518312152e3, -0.22113666853125306036270938578e2, \
    0.77334326684722638389603898808e1
D511, D512, D513, D514, D515, D516 = -0.30674084731089398182061213626e2, -0.93321305264302278729567221706e1, \
    0.15697238121770843886131091075e2, -0.31139403219565177677282850411e2, -0.93529243588444783865713862664e1, \
    0.35816841486394083752465898540e2
D61, D66, D67, D68, D69, D610 = 0.19985053242002433820987653617e2, -0.38703730874935176555105901742e3, \
    -0.18917813819516756882830838328e3, 0.52780815920542364900561016686e3, -0.11573902539959630126141871134e2, \
    0.68812326946963000169666922661e1
D611, D612, D613, D614, D615, D616 = -0.10006050966910838403183860980e1, 0.77771377980534432092869265740, \
    -0.27782057523535084065932004339e1, -0.60196695231264120758267380846e2, 0.84320405506677161018159903784e2, \
    0.11992291136182789328035130030e2
D71, D76, D77, D78, D79, D710 = -0.25693933462703749003312586129e2, -0.15418974869023643374053993627e3, \
    -0.23152937917604549567536039109e3, 0.35763911791061412378285349910e3, 0.93405324183624310003907691704e2, \
    -0.37458323136451633156875139351e2
D711, D712, D713, D714, D715, D716 = 0.10409964950896230045147246184e3, 0.29840293426660503123344363579e2, \
    -0.43533456590011143754432175058e2, 0.96324553959188282948394950600e2, -0.39177261675615439165231486172e2, \
    -0.14972683625798562581422125276e3


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _stage_input(st, y, K, h, out):
    """State at which stage ``st`` (0-based: K[st] is Hairer's k_{st+1}) is evaluated, into ``out``; returns its node
    c. Stages 1-11 are the step's, 13-15 the dense output's (12, the FSAL stage, is evaluated at y_new)."""
    n = y.size
    if st == 1:
        for i in range(n):
            out[i] = y[i] + h * A21 * K[0, i]
        return C2
    if st == 2:
        for i in range(n):
            out[i] = y[i] + h * (A31 * K[0, i] + A32 * K[1, i])
        return C3
    if st == 3:
        for i in range(n):
            out[i] = y[i] + h * (A41 * K[0, i] + A43 * K[2, i])
        return C4
    if st == 4:
        for i in range(n):
            out[i] = y[i] + h * (A51 * K[0, i] + A53 * K[2, i] + A54 * K[3, i])
        return C5
    if st == 5:
        for i in range(n):
            out[i] = y[i] + h * (A61 * K[0, i] + A64 * K[3, i] + A65 * K[4, i])
        return C6
    if st == 6:
        for i in range(n):
            out[i] = y[i] + h * (A71 * K[0, i] + A74 * K[3, i] + A75 * K[4, i] + A76 * K[5, i])
        return C7
    if st == 7:
        for i in range(n):
            out[i] = y[i] + h * (A81 * K[0, i] + A84 * K[3, i] + A85 * K[4, i] + A86 * K[5, i] + A87 * K[6, i])
        return C8
    if st == 8:
        for i in range(n):
            out[i] = y[i] + h * (A91 * K[0, i] + A94 * K[3, i] + A95 * K[4, i] + A96 * K[5, i] + A97 * K[6, i]
                                 + A98 * K[7, i])
        return C9
    if st == 9:
        for i in range(n):
            out[i] = y[i] + h * (A101 * K[0, i] + A104 * K[3, i] + A105 * K[4, i] + A106 * K[5, i]
                                 + A107 * K[6, i] + A108 * K[7, i] + A109 * K[8, i])
        return C10
    if st == 10:
        for i in range(n):
            out[i] = y[i] + h * (A111 * K[0, i] + A114 * K[3, i] + A115 * K[4, i] + A116 * K[5, i]
                                 + A117 * K[6, i] + A118 * K[7, i] + A119 * K[8, i] + A1110 * K[9, i])
        return C11
    if st == 11:
        for i in range(n):
            out[i] = y[i] + h * (A121 * K[0, i] + A124 * K[3, i] + A125 * K[4, i] + A126 * K[5, i]
                                 + A127 * K[6, i] + A128 * K[7, i] + A129 * K[8, i] + A1210 * K[9, i]
                                 + A1211 * K[10, i])
        return 1.0
    if st == 13:
        for i in range(n):
            out[i] = y[i] + h * (A141 * K[0, i] + A147 * K[6, i] + A148 * K[7, i] + A149 * K[8, i]
                                 + A1410 * K[9, i] + A1411 * K[10, i] + A1412 * K[11, i] + A1413 * K[12, i])
        return C14
    if st == 14:
        for i in range(n):
            out[i] = y[i] + h * (A151 * K[0, i] + A156 * K[5, i] + A157 * K[6, i] + A158 * K[7, i]
                                 + A1511 * K[10, i] + A1512 * K[11, i] + A1513 * K[12, i] + A1514 * K[13, i])
        return C15
    for i in range(n):
        out[i] = y[i] + h * (A161 * K[0, i] + A166 * K[5, i] + A167 * K[6, i] + A168 * K[7, i] + A169 * K[8, i]
                             + A1613 * K[12, i] + A1614 * K[13, i] + A1615 * K[14, i])
    return C16


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _solution_and_error(y, K, h, atol, rtol, ynew):
    """The 8th-order solution ``y_new`` and the scaled error norm ``err`` of the step (module docstring); inf when
    y_new or the error is not finite."""
    n = y.size
    e5 = 0.0
    e3 = 0.0
    for i in range(n):
        bk = (B1 * K[0, i] + B6 * K[5, i] + B7 * K[6, i] + B8 * K[7, i] + B9 * K[8, i] + B10 * K[9, i]
              + B11 * K[10, i] + B12 * K[11, i])
        yn = y[i] + h * bk
        ynew[i] = yn
        sk = atol[i] + rtol * max(abs(y[i]), abs(yn))
        d3 = (bk - BHH1 * K[0, i] - BHH2 * K[8, i] - BHH3 * K[11, i]) / sk
        d5 = (ER1 * K[0, i] + ER6 * K[5, i] + ER7 * K[6, i] + ER8 * K[7, i] + ER9 * K[8, i] + ER10 * K[9, i]
              + ER11 * K[10, i] + ER12 * K[11, i]) / sk
        e3 += d3 * d3
        e5 += d5 * d5
    if not (math.isfinite(e5) and math.isfinite(e3)):
        return math.inf
    den = e5 + 0.01 * e3
    if den <= 0.0:
        return 0.0
    return abs(h) * e5 / math.sqrt(den * n)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _dense_coefficients(y, ynew, K, h, R):
    """The continuous extension's coefficients R[0..6] (Hairer's rcont2..rcont8; rcont1 is y itself)."""
    _dense_coefficients_part(y, ynew, K, h, R, 0, y.size)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True)  # (callable from Python: tests call the
# py_func of the function that calls it)
def _dense_coefficients_part(y, ynew, K, h, R, i0, i1):
    """:func:`_dense_coefficients` of the components i0 <= i < i1 only."""
    for i in range(i0, i1):
        dy = ynew[i] - y[i]
        bspl = h * K[0, i] - dy
        R[0, i] = dy
        R[1, i] = bspl
        R[2, i] = dy - h * K[12, i] - bspl
        k1 = K[0, i]
        k6 = K[5, i]
        k7 = K[6, i]
        k8 = K[7, i]
        k9 = K[8, i]
        k10 = K[9, i]
        k11 = K[10, i]
        k12 = K[11, i]
        k13 = K[12, i]
        k14 = K[13, i]
        k15 = K[14, i]
        k16 = K[15, i]
        R[3, i] = h * (D41 * k1 + D46 * k6 + D47 * k7 + D48 * k8 + D49 * k9 + D410 * k10 + D411 * k11 + D412 * k12
                       + D413 * k13 + D414 * k14 + D415 * k15 + D416 * k16)
        R[4, i] = h * (D51 * k1 + D56 * k6 + D57 * k7 + D58 * k8 + D59 * k9 + D510 * k10 + D511 * k11 + D512 * k12
                       + D513 * k13 + D514 * k14 + D515 * k15 + D516 * k16)
        R[5, i] = h * (D61 * k1 + D66 * k6 + D67 * k7 + D68 * k8 + D69 * k9 + D610 * k10 + D611 * k11 + D612 * k12
                       + D613 * k13 + D614 * k14 + D615 * k15 + D616 * k16)
        R[6, i] = h * (D71 * k1 + D76 * k6 + D77 * k7 + D78 * k8 + D79 * k9 + D710 * k10 + D711 * k11 + D712 * k12
                       + D713 * k13 + D714 * k14 + D715 * k15 + D716 * k16)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _dense8(y, R, theta, out):
    """The 7th-order continuous extension at ``t + theta h`` (Hairer's contd8), into ``out``."""
    _dense8_part(y, R, theta, out, y.size)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True)  # (callable from Python: tests call the
# py_func of the function that calls it)
def _dense8_part(y, R, theta, out, m):
    """:func:`_dense8` for the first m components only."""
    s = theta
    s1 = 1.0 - theta
    for i in range(m):
        out[i] = y[i] + s * (R[0, i] + s1 * (R[1, i] + s * (R[2, i] + s1 * (R[3, i] + s * (
            R[4, i] + s1 * (R[5, i] + s * R[6, i]))))))


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _first_event(model, y, ynew, R, p, tab, rule_stop, ytmp, m):
    """The earliest terminal event in the step: (kind, theta) with kind 0 bottom contact, 1 top contact, 2 Eq. 9
    radicand, located on the dense output by bisection to round-off (theta in (0, 1]); (-1, 2.0) when no event
    function is <= 0 at the step's end (no bisection then). The dense output is evaluated for the first m components
    (at least the gap's: the event functions read no other)."""
    kind = -1
    first = 2.0
    for which in range(3 if rule_stop else 2):
        if _event_value(model, ynew, p, tab, which) > 0.0:
            continue
        lo, hi = 0.0, 1.0
        for _it in range(64):  # halvings down to adjacent doubles (~54 from [0, 1])
            mid = 0.5 * (lo + hi)
            if mid <= lo or mid >= hi:
                break
            _dense8_part(y, R, mid, ytmp, m)
            if _event_value(model, ytmp, p, tab, which) > 0.0:
                lo = mid
            else:
                hi = mid
        if hi < first:
            first, kind = hi, which
    return kind, first


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _stop_at_event(model, y, R, kind, theta, t_event, info):
    """Move y onto the event's state (dense output at theta), record its time, speed and side; returns the status."""
    _dense8(y, R, theta, y)  # y[i] is read before it is overwritten, component by component
    info[I_EVENT_T] = t_event
    info[I_EVENT_V] = _relvel(model, y)
    if kind == 2:
        return ST_RADICAND
    info[I_EVENT_SIDE] = 1.0 if kind == 1 else -1.0
    return ST_CONTACT


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _dop853_point(model, p, tab, ex, exa, exv, exd, s0, t_end, rtol, atol, max_step, dt_out, settle,
                  store, out_t, out_obs, acc, info, s_final, s_settle, bat, filt, sel, max_steps, ws):
    """Adaptive DOP853 (module docstring) for one point, with the argument convention of ``_dp54_point``.

    Outputs are the observables on the grid ``k * dt_out`` (dense output), accumulated (and stored if ``store``).
    Terminal events: contact (gap 0 or L), and the Eq. 9 radicand turning negative when the paper model's rule is
    "stop". Returns the status code (also in ``info[I_STATUS]``). ``ws`` has at least WS_ROWS_DOP rows.
    """
    n = s0.size
    init_accumulators(acc, info)
    init_batches(bat, settle, t_end)
    y = ws[0, :n]
    work = ws[1, :n]
    ynew = ws[2, :n]
    ystage = ws[3, :n]
    ytmp = ws[4, :n]
    obs = ws[5, :NOBS]
    # whole rows, the first n columns used (C-contiguous for numba, as in _dp54_point)
    K = ws[6:22]  # stages k1..k16 (K[12] = f(t + h, y_new), the next step's k1)
    R = ws[22:29]  # dense-output coefficients rcont2..rcont8
    omit = sample_omit(p, store, sel, obs)
    nd = sample_state_size(model, n, omit, p)  # state components an output sample reads
    lean = (omit & OMIT_AUX) != 0  # the samples compute only the power summary's observables (record_lean)
    for i in range(n):
        y[i] = s0[i]
    t = 0.0
    rhs(model, t, y, work, p, tab, ex, exa, exv, exd)
    for i in range(n):
        K[0, i] = work[i]
    nfev = 1
    # --- initial step (Hairer's hinit, order 8)
    dnf = 0.0
    dny = 0.0
    for i in range(n):
        sk = atol[i] + abs(y[i]) * rtol
        dnf += (K[0, i] / sk) ** 2
        dny += (y[i] / sk) ** 2
    if not (dnf > 1e-10 and dny > 1e-10):  # (also when either is NaN)
        h = 1e-6
    else:
        h = 0.01 * math.sqrt(dny / dnf)
    h = min(h, max_step, t_end)
    for i in range(n):
        ytmp[i] = y[i] + h * K[0, i]
    rhs(model, t + h, ytmp, work, p, tab, ex, exa, exv, exd)
    nfev += 1
    der2 = 0.0
    for i in range(n):
        sk = atol[i] + abs(y[i]) * rtol
        der2 += ((work[i] - K[0, i]) / sk) ** 2
    der2 = math.sqrt(der2) / h
    der12 = max(abs(der2), math.sqrt(dnf))
    if not der12 > 1e-15:  # (also NaN: a non-finite derivative at the Euler step)
        h1 = max(1e-6, abs(h) * 1e-3)
    else:
        h1 = (0.01 / der12) ** (1.0 / 8.0)
    h = min(100.0 * h, h1, max_step, t_end)
    rule_stop = int(p[P_DLAW]) == DAMP_EQ9 and int(p[P_RULE]) == RULE_STOP
    status, nstep, nrej = ST_OK, 0, 0
    facold = 1e-4  # error of the last accepted step (PI controller)
    rejected = False
    # --- first output at t = 0
    n_out_max = out_t.size if store else 0
    _record(model, 0.0, y, p, tab, ex, exa, exv, exd, work, obs, acc, settle, store, out_t, out_obs, info, 0,
            s_settle, bat, filt, sel, omit)
    kout = 1
    t_last_out = t_end + 1e-9 * dt_out
    # the sinusoid's cos and sin at the lean samples: rotated from the previous sample's (sine_at_sample)
    cd, sd = sine_rotation(ex, dt_out)
    rc, rs = 1.0, 0.0
    krot = kout - 2  # the sample (rc, rs) belong to: none yet
    while t < t_end:
        if nstep >= max_steps:
            status = ST_MAXSTEPS
            break
        if h > max_step:
            h = max_step
        if t + 1.01 * h >= t_end:  # dop853: stretch (or cut) the step to end exactly at t_end
            h = min(t_end - t, max_step)
        if not h >= 10.0 * _ulp(t):  # too small, or NaN
            status = ST_STEP
            break
        t_new = t + h
        if t_new > t_end:
            t_new = t_end
        # --- the step's stages k2..k12, its solution and error; then (accepted) the FSAL stage k13 and, when an
        # output sample or an event falls in the step, the dense-output stages k14..k16: one right-hand-side call
        # site for all of them (it is inlined)
        err = 0.0
        dense = False
        ev_kind = -1
        accepted = True
        for st in range(1, 16):
            if st == 12:
                err = _solution_and_error(y, K, h, atol, rtol, ynew)
                if not err <= 1.0:
                    accepted = False
                    break
                for i in range(n):
                    ystage[i] = ynew[i]
                tst = t_new
            elif st == 13:
                # an output sample in (t, t_new], or an event function <= 0 at the step's end: dense output needed
                dense = kout * dt_out <= min(t_new + 1e-9 * dt_out, t_last_out) and (not store or kout < n_out_max)
                for which in range(3 if rule_stop else 2):
                    if _event_value(model, ynew, p, tab, which) <= 0.0:
                        dense = True
                if not dense:
                    break
                tst = t + _stage_input(st, y, K, h, ystage) * h
            else:
                tst = t + _stage_input(st, y, K, h, ystage) * h
            rhs_hot(model, tst, ystage, K[st], p, tab, ex, exa, exv, exd)  # (straight into its stage row)
        if not accepted:
            nfev += 11
            nrej += 1
            if math.isfinite(err):
                h = h / min(1.0 / FAC_MIN, err ** EXPO1 / SAFE) if err > 0.0 else h * FAC_MIN
            else:
                h = h * FAC_MIN
            rejected = True
            continue
        nfev += 15 if dense else 12
        nstep += 1
        if (nstep & 1023) == 0:
            info[I_PROGRESS] = t_new
        # --- next step size (PI controller)
        fac = err ** EXPO1 / facold ** BETA
        fac = max(1.0 / FAC_MAX, min(1.0 / FAC_MIN, fac / SAFE))
        h_next = h / fac
        facold = max(err, 1e-4)
        if rejected:
            h_next = min(h_next, h)
        rejected = False
        t_stop = t_new
        ev_theta = 2.0
        if dense:
            # the coefficients of the components the samples read (nr of them so far; all n at an event)
            _dense_coefficients_part(y, ynew, K, h, R, 0, nd)
            nr = nd
            # --- events on [t, t_new], located on the dense output
            ev_kind, ev_theta = _first_event(model, y, ynew, R, p, tab, rule_stop, ytmp, nd)
            if ev_kind >= 0:
                t_stop = t + ev_theta * h
            # --- outputs in (t, t_stop]
            while True:
                tk = kout * dt_out
                if tk > t_stop + 1e-9 * dt_out or tk > t_last_out:
                    break
                if store and kout >= n_out_max:
                    break
                theta = (tk - t) / h
                if theta > 1.0:
                    theta = 1.0
                nk = n if info[I_SETTLE_T] < 0.0 and tk >= settle else nd  # the window's first sample: all of it
                if nr < nk:
                    _dense_coefficients_part(y, ynew, K, h, R, nr, nk)
                    nr = nk
                _dense8_part(y, R, theta, ytmp, nk)
                if lean and nk < n:  # a lean sample that does not open the window (sample_state_size)
                    rc, rs = sine_at_sample(kout, krot, rc, rs, cd, sd, tk, ex)
                    krot = kout
                    record_lean(model, tk, ytmp, p, tab, ex, exa, exv, exd, obs, acc, settle, store, out_t,
                                out_obs, info, kout, sel, omit, rc, rs)
                else:
                    _record(model, tk, ytmp, p, tab, ex, exa, exv, exd, work, obs, acc, settle, store, out_t,
                            out_obs, info, kout, s_settle, bat, filt, sel, omit)
                kout += 1
            if ev_kind >= 0 and nr < n:
                _dense_coefficients_part(y, ynew, K, h, R, nr, n)
        if ev_kind >= 0:
            t = t_stop
            status = _stop_at_event(model, y, R, ev_kind, ev_theta, t, info)
            break
        y, ynew = ynew, y  # the accepted solution becomes the state (the buffers swap: no copy)
        for i in range(n):
            K[0, i] = K[12, i]
        t = t_new
        h = h_next
        _bump_check(model, y, p, t, info)
        if not _check_finite(y, n):
            status = ST_NONFINITE
            break
    info[I_NFEV], info[I_NREJ], info[I_NSTEP] = nfev, nrej, nstep
    info[I_T], info[I_STATUS] = t, status
    for i in range(n):
        s_final[i] = y[i]
    return status
