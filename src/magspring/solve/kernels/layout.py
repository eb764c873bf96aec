"""The compiled kernels' array layouts: the model, law and status codes and the indices into each packed array.

The indices address ``p`` (``P_*``), ``ex`` (``X_*``), ``info`` (``I_*``), the 1-DOF and 2-DOF states (``S1_*``,
``S2_*``) and the observables (``O_*``).

:mod:`magspring.solve.packing` fills the arrays in this layout; the kernels read them; :mod:`magspring.solve.compiled`
and :mod:`magspring.solve.batch` read the results. Numba freezes these module-level values into the compiled code.
"""

from __future__ import annotations

import numpy as np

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
# device tables (magspring.physics.device.DeviceTables; all 0 without them): rows TAB_* of ``tab`` hold each table
# and its node slopes (times the node spacing) on the uniform gap grid y_j = P_DG0 + j P_DDY, j < P_DN
P_DEV = 36  # 1: device tables present (two more energy states: eddy and friction loss)
P_SED = 37  # state index of the eddy-loss energy [J]
P_SFR = 38  # state index of the friction-loss energy [J]
P_KTT = 39  # 1: K_t(y) from the table (row TAB_KT), 0: the constant P_KT
P_CET = 40  # 1: eddy damping table (row TAB_CE)
P_FRT = 41  # 1: Coulomb friction table (row TAB_FR)
P_DG0 = 42  # first grid node [m]
P_DDY = 43  # grid spacing [m]
P_DN = 44  # number of grid nodes
P_STICK = 45  # stiction ratio mu_s / mu_k [-]
P_VREG = 46  # friction regularisation velocity [m/s]
P_VSTR = 47  # Stribeck velocity [m/s]
P_NTAB = 48  # nodes of the force table (rows 0-2) when device rows widen ``tab`` (0: tab.shape[1])
P_DIDY = 49  # 1 / P_DDY [1/m]
P_GTOT = 50  # 1 / P_RTOT [1/ohm] (device path: K_t(y)^2 / R_tot without a division)
P_IVREG = 51  # 1 / P_VREG [s/m]
P_IVSTR = 52  # 1 / P_VSTR [s/m]
P_OMIT = 53  # observable groups a run does not compute (OMIT_* bits; 0: all, the default) [-]
P_SIZE = 56

# rows of ``tab`` holding the device tables: value row, then its slope row (d/dy times P_DDY)
TAB_KT = 3  # coil coupling K_t [N/A]
TAB_CE = 5  # eddy damping [N s/m]
TAB_FR = 7  # Coulomb friction amplitude [N]
TAB_ROWS_DEVICE = 9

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

# observable groups (issue 21: compute only what is asked). p[P_OMIT] holds the groups a run leaves out:
# OMIT_FORCE: the observables that need the right-hand side at the sample (accelerations, dissipated powers, damping
# coefficient, load power; and the weighting filter, which filters the body acceleration); OMIT_AW: the ISO 2631 Wk
# filter alone. The state group (gap, velocities, excitation, Eq. 11/13 powers, magnet force, radicand, tyre force
# and contact, coil current and voltage) is always computed: the summary's extremes and the event counters read it.
# An omitted observable is 0 in the output vector and is neither accumulated nor batched (its accumulators stay at
# their initial values). OMIT_BATCH leaves out the batch sums of the averaging window. The sum of 4th powers
# (accumulator row 5, for the VDV) is kept for O_AW alone.
OMIT_FORCE = 1
OMIT_AW = 2
OMIT_BATCH = 4  # no batch sums (magspring.solve.uncertainty reads them for random input only)
OBS_GROUP = np.zeros(NOBS, dtype=np.int64)  # OMIT_* bit of each observable (0: the state group, always computed)
OBS_GROUP[[O_AREL, O_ABODY, O_PELEC, O_PMECH, O_PIN, O_DAMP, O_PLOAD]] = OMIT_FORCE
OBS_GROUP[O_AW] = OMIT_FORCE | OMIT_AW
# OMIT_AUX (set by the kernels themselves, :func:`~magspring.solve.kernels.output.sample_omit`, never by a caller):
# in a run without the force group, the state-group observables that no summary reads (OBS_AUX: excitation, base
# velocity and displacement, magnet force, unsprung displacement, coil current and voltage) when no stored signal
# is one of them; the output samples then compute only POWER_ACC (and the radicand and tyre contact, for the event
# counters) from the position and velocity components of the state (LEAN_STATE of them: see lean_state_size).
OMIT_AUX = 8
OBS_AUX = np.zeros(NOBS, dtype=np.int64)  # 1: an auxiliary observable (OMIT_AUX)
OBS_AUX[[O_EXC, O_FMAG, O_VBASE, O_ROAD, O_CURRENT, O_VLOAD, O_XU]] = 1
NACC = 6  # accumulator rows: sum, sum of squares, sum of |.|, max, min, sum of 4th powers (O_AW only)
# observables whose statistics the kernels accumulate (the summary uses only these; the others stay at 0/+-inf)
ACC_IDX = np.array([O_GAP, O_VREL, O_AREL, O_ABASE, O_ABODY, O_EXC, O_PELEC, O_PMECH, O_PEQ11, O_PEQ13G, O_PEQ13D,
                    O_PIN, O_PLOAD, O_TYRE, O_AW], dtype=np.int64)
# the accumulated observables of a lean sample (OMIT_FORCE | OMIT_AUX): ACC_IDX less the force group and OBS_AUX
POWER_ACC = np.array([k for k in ACC_IDX if OBS_GROUP[k] == 0 and OBS_AUX[k] == 0], dtype=np.int64)
LEAN_STATE_1DOF = 2  # state components a lean 1-DOF sample reads: S1_X, S1_V
LEAN_STATE_2DOF = 4  # ... a lean quarter-car sample: S2_XS, S2_VS, S2_XU, S2_VU

# batch means (the standard error of every time average; magspring.solve.uncertainty): the averaging window
# [settle, t_end] is cut into NB contiguous batches of equal length; per batch the kernels keep the sample count,
# the time and state at its first output sample (the energy integrals differenced between batch starts give each
# batch's mean powers) and the sum, sum of squares and sum of |.| of the observables in BATCH_IDX.
# Array BAT, shape (NB + 1, NBCOL): rows 0..NB-1 the batches, row NB the header [settle, NB / window, batch].
NB = 20
B_N = 0  # samples in the batch
B_T = 1  # time of its first sample [s] (-1: none yet)
B_S = 2  # state at its first sample (B_SMAX columns; the 2-DOF state has up to 12 components)
B_SMAX = 12
B_SUM = B_S + B_SMAX  # then 3 columns per BATCH_IDX entry: sum, sum of squares, sum of |.|
BATCH_IDX = np.array([O_GAP, O_VREL, O_AREL, O_ABASE, O_ABODY, O_PEQ11, O_PEQ13G, O_PEQ13D, O_TYRE, O_AW],
                     dtype=np.int64)
NBCOL = B_SUM + 3 * BATCH_IDX.size
