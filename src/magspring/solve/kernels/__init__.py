"""Numba kernels: right-hand sides, a step-for-step clone of scipy's RK45, and fixed-step RK4.

Everything the integrators need is packed into flat float64 arrays so that one compiled (and cached) version of
each kernel serves every system and excitation:

* ``p``   model parameters (layout: the ``P_*`` indices of :mod:`~magspring.solve.kernels.layout`;
  :mod:`magspring.solve.packing` fills it),
* ``tab`` the tabulated exact pair force, shape (3, n): force [N], dF/du [N/m^0.5], cumulative integral
  ``Int_0^g F dg'`` [J] at the nodes ``u_i = i du`` of ``u = sqrt(gap)``,
* ``ex``  excitation header (``X_*`` indices) and ``exa, exv, exd`` the sampled base acceleration [m/s^2],
  velocity [m/s] and displacement [m] (linear interpolation between samples).

One module per job: ``layout`` (codes and indices), ``forces`` (force laws, end stops, damping, tyre),
``excitation`` (the base motion at time t), ``rhs`` (equations of motion), ``observe`` (observables and stored
energies), ``output`` (samples, statistics, events and checks shared by the integrators), ``integrators`` (the
adaptive Dormand-Prince 5(4), a step-for-step clone of scipy's RK45, and fixed-step RK4 with local step control,
for one point), ``drivers`` (the generic entry points over a batch of points, and their workspace) and ``entries``
(the same entry points specialised per model at compile time, :func:`entry`; the Python front calls these, so a
run compiles only its own model's kernels). This package
re-exports their public names, so callers keep writing ``from magspring.solve import kernels as K`` and
``K.P_MASS``, ``K.integrate_dp54``.

Cache across files: numba keys each cached function by the stamp of the file that defines it only, so a change in
``forces.py`` would not invalidate ``drivers.integrate_dp54``, which inlines it (numba PR #8396, unmerged). On
import, :func:`_drop_stale_cache` compares a digest of this package's sources with the one stored beside the cache
and, when they differ, deletes the package's cache files before any kernel is loaded: edit any kernel file and
every kernel recompiles once. (An installed release never changes its files; a reinstall restamps them all.)
"""

# ruff: noqa: F401
# (the imports are re-exports: this package is the one import path of the kernels)

from __future__ import annotations

import hashlib
from pathlib import Path

from magspring.solve.kernels.dop853 import WS_ROWS_DOP
from magspring.solve.kernels.dp54_tableau import MAX_FACTOR, MIN_FACTOR, RK_A, RK_B, RK_C, RK_E, RK_P, SAFETY
from magspring.solve.kernels.drivers import WS_ROWS, integrate_dp54, integrate_rk4, workspace
from magspring.solve.kernels.entries import ENTRIES, entry
from magspring.solve.kernels.excitation import excite, excite_acc
from magspring.solve.kernels.forces import (
    bump,
    damping,
    device_terms,
    friction_force,
    friction_slope,
    pair_force,
    pair_force_gradient,
    pair_integral,
    spring_force,
    spring_potential,
    spring_stiffness,
    tyre_force,
)
from magspring.solve.kernels.integrators import local_omega
from magspring.solve.kernels.layout import (
    ACC_IDX,
    B_N,
    B_S,
    B_SMAX,
    B_SUM,
    B_T,
    BATCH_IDX,
    DAMP_CONSTANT,
    DAMP_EQ9,
    I_BUMP_EV,
    I_BUMP_N,
    I_BUMP_T,
    I_EVENT_SIDE,
    I_EVENT_T,
    I_EVENT_V,
    I_FLAGS,
    I_LIFTOFF_EV,
    I_LIFTOFF_N,
    I_LIFTOFF_T,
    I_NACC,
    I_NFEV,
    I_NOUT,
    I_NREJ,
    I_NSTEP,
    I_PROGRESS,
    I_RADNEG_N,
    I_SETTLE_T,
    I_SIZE,
    I_STATUS,
    I_SUBSTEPS,
    I_T,
    LAW_DIPOLE,
    LAW_PAPER,
    LAW_POLY,
    LAW_TABLE,
    MODEL_1DOF,
    MODEL_2DOF,
    NACC,
    NB,
    NBCOL,
    NOBS,
    O_ABASE,
    O_ABODY,
    O_AREL,
    O_AW,
    O_CONTACT,
    O_CURRENT,
    O_DAMP,
    O_EXC,
    O_FMAG,
    O_GAP,
    O_PELEC,
    O_PEQ11,
    O_PEQ13D,
    O_PEQ13G,
    O_PIN,
    O_PLOAD,
    O_PMECH,
    O_RADIC,
    O_ROAD,
    O_TYRE,
    O_VBASE,
    O_VLOAD,
    O_VREL,
    O_XU,
    OBS_AUX,
    OBS_GROUP,
    OMIT_AUX,
    OMIT_AW,
    OMIT_BATCH,
    OMIT_FORCE,
    P_CB,
    P_CE,
    P_CET,
    P_CLR,
    P_CM,
    P_CTYRE,
    P_DDY,
    P_DEV,
    P_DG0,
    P_DIDY,
    P_DLAW,
    P_DN,
    P_DU,
    P_EFRAC,
    P_FRT,
    P_FSIGN,
    P_G,
    P_GTOT,
    P_GY,
    P_H1,
    P_H2,
    P_IND,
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
    P_MU,
    P_NOTOP,
    P_NTAB,
    P_OMIT,
    P_RLOAD,
    P_RTOT,
    P_RULE,
    P_SED,
    P_SFR,
    P_SIZE,
    P_STICK,
    P_VREG,
    P_VSTR,
    P_WN,
    P_XU0,
    P_Y0,
    P_ZE,
    P_ZETA,
    P_ZM,
    POWER_ACC,
    RULE_ABS,
    RULE_STOP,
    RULE_ZERO,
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
    ST_CONTACT,
    ST_MAXSTEPS,
    ST_NONFINITE,
    ST_OK,
    ST_RADICAND,
    ST_STEP,
    TAB_CE,
    TAB_FR,
    TAB_KT,
    TAB_ROWS_DEVICE,
    X_AMP,
    X_DT,
    X_KIND,
    X_N,
    X_OMEGA,
    X_PHASE,
    X_SIZE,
    X_T0,
)
from magspring.solve.kernels.observe import (
    observe,
    observe_1dof,
    observe_2dof,
    observe_state,
    stored_energy,
    tyre_elastic_energy,
)
from magspring.solve.kernels.output import batch_sample, init_accumulators, init_batches
from magspring.solve.kernels.rhs import rhs, rhs_1dof, rhs_2dof, rhs_hot

_HERE = Path(__file__).resolve().parent
_STAMP = "magspring-kernel-sources.sha256"


def _drop_stale_cache(here: Path = _HERE) -> bool:
    """Delete this package's numba cache files when any of its sources changed since they were written.

    Parameters
    ----------
    here : pathlib.Path
        The package folder [-]; its ``__pycache__`` holds numba's in-tree cache (``*.nbi`` index, ``*.nbc`` code).

    Returns
    -------
    bool
        True if stale cache files were deleted [-]. A cache folder that cannot be written (a read-only install,
        where numba caches elsewhere and the sources never change) is left alone.
    """
    digest = hashlib.sha256()
    for src in sorted(here.glob("*.py")):
        digest.update(src.name.encode() + b"\0" + src.read_bytes() + b"\0")
    want = digest.hexdigest()
    cache = here / "__pycache__"
    stamp = cache / _STAMP
    try:
        if stamp.read_text(encoding="ascii").strip() == want:
            return False
    except OSError:
        pass
    dropped = False
    try:
        cache.mkdir(exist_ok=True)
        for f in [*cache.glob("*.nbi"), *cache.glob("*.nbc")]:
            f.unlink(missing_ok=True)
            dropped = True
        tmp = stamp.with_suffix(".tmp")
        tmp.write_text(want + "\n", encoding="ascii")
        tmp.replace(stamp)
    except OSError:
        return dropped
    return dropped


# no kernel is dispatched while these modules import (numba loads a cache at the first call): safe here
_drop_stale_cache()
