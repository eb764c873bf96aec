"""Python front of the compiled DOP853 integrator (:mod:`magspring.solve.kernels.dop853`): allocate, run, unpack."""

from __future__ import annotations

import numpy as np

from magspring.solve import kernels as K
from magspring.solve.compiled import RawRun, _buffers, _one_point, _run, _sel, _stored
from magspring.solve.packing import PackedExcitation, PackedSystem

__all__ = ["run_dop853"]


def run_dop853(sys: PackedSystem, exc: PackedExcitation, duration: float, *, rtol: float, atol: np.ndarray,
               max_step: float, dt_out: float, settle: float, store: bool, max_steps: int,
               progress: bool = False, sos: np.ndarray | None = None, sel: np.ndarray | None = None) -> RawRun:
    """Run the adaptive DOP853 kernel (Hairer's dop853: order 8, 7th-order dense output, PI step control).

    Parameters
    ----------
    sys : PackedSystem
        The packed system [-].
    exc : PackedExcitation
        The packed excitation [-].
    duration : float
        End time [s].
    rtol : float
        Relative tolerance [-].
    atol : numpy.ndarray
        Absolute tolerance per state component, in each component's SI unit [-].
    max_step : float
        Largest step [s].
    dt_out : float
        Output (and averaging) interval [s].
    settle : float
        Start of the averaging window [s].
    store : bool
        Store the trajectories [-].
    max_steps : int
        Step limit [-].
    progress : bool, optional
        Show a progress bar for runs longer than half a second [-].
    sos : numpy.ndarray, optional
        ISO 2631 Wk weighting filter sections at ``1/dt_out`` [-] (None: not computed).
    sel : numpy.ndarray, optional
        Indices of the observables to store [-] (default: all).

    Returns
    -------
    RawRun
    """
    from magspring.solve.kernels.dop853_entry import workspace_dop853

    sel = _sel(sel)
    n_out = int(np.floor(duration / dt_out + 1e-9)) + 1
    out_t, out_obs, *blank = _buffers(store, n_out, sys.n, sel.size)
    one = _one_point(sys, exc, *blank, sos)
    point = [one[key] for key in ("MODEL", "P", "TAB", "EX", "EXA", "EXV", "EXD", "S0")]
    results = [one[key] for key in ("ACC", "INFO", "SF", "SS", "BAT", "FILT")]
    tol = np.ascontiguousarray(atol, dtype=float)[None, :]
    args = (*point, float(duration), float(rtol), tol, float(max_step), np.array([float(dt_out)]), float(settle),
            bool(store), out_t, out_obs, *results, sel, int(max_steps), workspace_dop853(sys.n))
    wall = _run(K.entry("dop853", sys.model, sys.p[K.P_DEV] > 0.0), args, one["INFO"][0], duration, progress)
    acc, info, s_final, s_settle, batches = (r[0] for r in results[:5])
    time, obs = _stored(out_t, out_obs, int(info[K.I_NOUT]) if store else 0)
    return RawRun(time, obs, acc, info, s_final, s_settle, wall, dt_out, sos is not None, sel, batches)
