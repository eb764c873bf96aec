"""magspring against the fastest Python ODE stacks on the same ODE: numbalsoda (DOP853, LSODA), diffrax (JAX, CPU)
and scipy's RK45 (the baseline), timed in the same run.

Run:  python benchmarks/bench_peers.py [--quick] [--rounds 5] [--only one,grid]

The peers are optional: ``pip install -e '.[bench]'`` (numbalsoda builds from its sdist and needs cmake, a C++
compiler and gfortran; diffrax brings jax, CPU only). A missing peer is skipped with a one-line message.

1. one run (issue 21 targets): the paper model (Eq. 10, radicand rule "abs") and the physical model (paper-n52
   preset), a 20 s sinusoid at 10 Hz / 10 m/s^2, every output sample of ``magspring.simulate`` (500 Hz, 10,001
   samples), rtol 1e-6 and 1e-8. Every peer integrates the SAME ODE: the packed state of
   :mod:`magspring.solve.packing` (gap deviation, velocity, the energy states, the coil current and the device
   loss states of the physical model), from the packed parameters and table (the exact magnet force of the physical
   model is magspring's packed Hermite table in sqrt(gap), interpolated the same way). The peers integrate the state
   scaled by ``PackedSystem.scales`` (their atol is a scalar), with atol = 1e-3 rtol as magspring's default.
   - numbalsoda: a numba ``cfunc`` that calls magspring's compiled right-hand side (``kernels.rhs.rhs_hot``) on the
     packed arrays, so the equations are magspring's own and the comparison is of the integrators;
   - diffrax: the same equations written in jax (benchmarks/peers_jax.py, checked against the compiled one at 50
     states before anything is timed), Dopri5 and Dopri8 with a PID controller, ``SaveAt(ts=...)``;
   - scipy RK45: ``solve_ivp`` with the reference path's Python right-hand side (:mod:`magspring.solve.reference`)
     at magspring's rtol and atol.
   "Same accuracy" is an equal or smaller ACHIEVED error, not the same rtol: the error of a run is the largest
   scaled deviation of gap and velocity (max over the output samples of |x - x_ref| / scale) from a reference
   computed by scipy DOP853 at rtol 1e-12. Each peer's rtol is the loosest of a ladder (steps of sqrt(10)) whose
   error is <= magspring ``method="auto"``'s error at that rtol; a peer that cannot reach it is reported so.
   The limit is (the DP5(4) evaluation count of the run, ``method="dp54"``) x (the cost of one right-hand-side
   evaluation in a tight compiled loop over the run's states).
2. grid: the paper's Fig. 5 grid (examples/fig5-grid.toml: 50 x 50 sinusoids, 0.1-10 Hz x 0.1-100 m/s^2, 20 s,
   rtol 1e-6, 128 Hz, settle 5 s): ``magspring.solve.batch.run_batch`` on 2 threads against numbalsoda DOP853 in a
   numba ``prange`` loop on the same 2 threads (each point to the same 2,561 output times), agreement checked on the
   mean electrical power; the 2-core limit = (total DP5(4) evaluations) x (cost of one evaluation) / 2; scipy RK45
   on a random subset, extrapolated to the grid.

Every magspring method in ``magspring.solve.api.METHODS`` is timed (except "reference", which is scipy's RK45, the
baseline, and "rk4", the fixed-step method for sampled inputs, which has no tolerance). Timings: min and median of
>= 5 interleaved rounds (each round runs every contender once, in turn), after a warm-up; ratios are to scipy RK45
in the same run. The machine may be shared: the load average is printed. Not a test: nothing asserts a time.
"""

from __future__ import annotations

import argparse
import importlib
import math
import os
import statistics
import time
from dataclasses import dataclass, replace

import numpy as np
from numba import carray, cfunc, njit, types
from peers_jax import rhs_call
from scipy.integrate import solve_ivp

import magspring as ms
from magspring.solve import kernels as K
from magspring.solve.api import METHODS
from magspring.solve.batch import run_batch
from magspring.solve.kernels.rhs import rhs_hot
from magspring.solve.packing import initial_state, pack_excitation, pack_system
from magspring.solve.reference import _Model

SKIP_METHODS = ("reference", "rk4")
LADDER = 10.0 ** (-np.arange(6, 25) / 2.0)  # 1e-3 ... 1e-12 in steps of sqrt(10)
ISSUE_DURATION = 20.0  # [s] the one-run case of issue 21's targets (10,001 output samples); --quick runs 5 s


def _load() -> str:
    try:
        return "load average {:.2f} {:.2f} {:.2f}".format(*os.getloadavg())
    except OSError:
        return "load average n/a"


def _optional(name: str):
    """The module, or None with a one-line message."""
    try:
        return importlib.import_module(name)
    except Exception as exc:  # ImportError, or a broken build
        print(f"  [{name} not available: {type(exc).__name__}: {exc}; skipped - pip install -e '.[bench]']")
        return None


def _rounds(contenders: dict, rounds: int) -> dict[str, tuple[float, float]]:
    """Min and median wall time [s] of each contender, ``rounds`` interleaved rounds after one warm call each (the
    order rotates from round to round, so that no contender always follows the same one)."""
    for fn in contenders.values():
        fn()
    times: dict[str, list[float]] = {k: [] for k in contenders}
    keys = list(contenders)
    for r in range(rounds):
        for k in keys[r % len(keys):] + keys[: r % len(keys)]:
            t = time.perf_counter()
            contenders[k]()
            times[k].append(time.perf_counter() - t)
    return {k: (min(v), statistics.median(v)) for k, v in times.items()}


# ------------------------------------------------------------------------------------------------------------------
# the packed ODE, for every peer
# ------------------------------------------------------------------------------------------------------------------
@dataclass
class Packed:
    """One run's packed system and excitation, and the flat ``data`` array the numbalsoda right-hand side reads."""

    system: object
    excitation: object
    duration: float
    psys: object
    pexc: object
    data: np.ndarray

    @property
    def n(self) -> int:
        return int(self.psys.n)

    @property
    def scales(self) -> np.ndarray:
        return self.psys.scales

    @property
    def u0(self) -> np.ndarray:
        return self.psys.s0 / self.psys.scales


_HDR = 10  # data header: n, model, then the sizes of p, tab rows, tab cols, ex, exa, exv, exd


def pack(system, excitation, duration: float) -> Packed:
    """Pack as :func:`magspring.simulate` does, and lay the arrays end to end for the numbalsoda cfunc:
    header | scales (n) | scratch state (n) | p | tab (row-major) | ex | exa | exv | exd."""
    psys = pack_system(system)
    pexc = pack_excitation(excitation, duration)
    psys = replace(psys, s0=initial_state(psys, pexc))
    parts = [psys.scales, np.zeros(psys.n), psys.p, psys.tab.ravel(), pexc.ex, pexc.exa, pexc.exv, pexc.exd]
    hdr = np.zeros(_HDR)
    hdr[:9] = [psys.n, psys.model, psys.p.size, psys.tab.shape[0], psys.tab.shape[1], pexc.ex.size, pexc.exa.size,
               pexc.exv.size, pexc.exd.size]
    data = np.ascontiguousarray(np.concatenate([hdr, *[np.asarray(a, dtype=float).ravel() for a in parts]]))
    return Packed(system, excitation, float(duration), psys, pexc, data)


@njit(cache=True, nogil=True)
def _segments(d):
    """Offsets of the parts of a packed ``data`` array (see :func:`pack`)."""
    n = int(d[0])
    o_sc = _HDR
    o_s = o_sc + n
    o_p = o_s + n
    o_tab = o_p + int(d[2])
    o_ex = o_tab + int(d[3]) * int(d[4])
    o_exa = o_ex + int(d[5])
    o_exv = o_exa + int(d[6])
    o_exd = o_exv + int(d[7])
    return n, o_sc, o_s, o_p, o_tab, o_ex, o_exa, o_exv, o_exd


_SIG = types.void(types.double, types.CPointer(types.double), types.CPointer(types.double),
                  types.CPointer(types.double))


@cfunc(_SIG, cache=True, nopython=True)
def rhs_scaled(t, u_, du_, d_):
    """du/dt of the scaled state u = s / scales, with magspring's compiled right-hand side on the packed arrays."""
    hdr = carray(d_, (_HDR,))
    n, o_sc, o_s, o_p, o_tab, o_ex, o_exa, o_exv, o_exd = _segments(hdr)
    total = o_exd + int(hdr[8])
    d = carray(d_, (total,))
    u = carray(u_, (n,))
    du = carray(du_, (n,))
    sc = d[o_sc:o_s]
    s = d[o_s:o_p]  # scratch: the unscaled state
    for i in range(n):
        s[i] = u[i] * sc[i]
        du[i] = 0.0
    tab = d[o_tab:o_ex].reshape((int(hdr[3]), int(hdr[4])))
    rhs_hot(int(hdr[1]), t, s, du, d[o_p:o_tab], tab, d[o_ex:o_exa], d[o_exa:o_exv], d[o_exv:o_exd], d[o_exd:total])
    for i in range(n):
        du[i] /= sc[i]


@njit(cache=True, _nrt=False)
def _rhs_cost_loop(model, T, S, p, tab, ex, exa, exv, exd, ds, count):
    """``count`` evaluations of the compiled right-hand side, cycling through the states S (rows) at times T.

    Compiled as the integrators are, without numba's reference-counting runtime (its atomic increments on every
    array view would triple the cost), ``ds`` passed in."""
    acc = 0.0
    j = 0
    for _ in range(count):
        rhs_hot(model, T[j], S[j], ds, p, tab, ex, exa, exv, exd)
        acc += ds[1]
        j += 1
        if j == T.size:
            j = 0
    return acc


def limit_loop(pk: Packed, T: np.ndarray, S: np.ndarray, count: int):
    """A callable that makes ``count`` right-hand-side evaluations in a tight compiled loop over the run's states S
    (rows) at times T: its time is the limit (count = the run's DP5(4) evaluations), timed with the contenders."""
    ps, pe = pk.psys, pk.pexc
    args = (ps.model, np.ascontiguousarray(T), np.ascontiguousarray(S), ps.p, ps.tab, pe.ex, pe.exa, pe.exv, pe.exd,
            np.zeros(ps.n))
    _rhs_cost_loop(*args, 1)
    return lambda: _rhs_cost_loop(*args, count)


def reference(pk: Packed, t_eval: np.ndarray) -> np.ndarray:
    """The rtol 1e-12 reference: scipy DOP853 on the compiled right-hand side; states (rows) at t_eval."""
    ps, pe = pk.psys, pk.pexc

    def f(t, s):
        ds = np.zeros_like(s)
        rhs_call(ps.model, t, s, ds, ps.p, ps.tab, pe.ex, pe.exa, pe.exv, pe.exd)
        return ds

    sol = solve_ivp(f, (0.0, pk.duration), ps.s0.copy(), method="DOP853", t_eval=t_eval, rtol=1e-12,
                    atol=1e-12 * ps.scales)
    if not sol.success:
        raise RuntimeError(f"the rtol 1e-12 reference failed: {sol.message}")
    return sol.y.T.copy()


def state_error(pk: Packed, S: np.ndarray, ref: np.ndarray) -> float:
    """Largest scaled deviation of gap and velocity from the reference [-] (max over samples of |x - x_ref| / scale)."""
    if S.shape != ref.shape or not np.all(np.isfinite(S[:, :2])):
        return math.inf
    return float(np.max(np.abs(S[:, :2] - ref[:, :2]) / pk.scales[:2]))


def magspring_states(pk: Packed, res) -> np.ndarray:
    """Gap deviation and velocity of a magspring result as state rows (the other columns zero)."""
    out = np.zeros((res.time.size, pk.n))
    out[:, 0] = np.asarray(res["gap"]) - float(pk.psys.p[K.P_Y0])
    out[:, 1] = np.asarray(res["velocity"])
    return out


# ------------------------------------------------------------------------------------------------------------------
# 1. one run
# ------------------------------------------------------------------------------------------------------------------
def _methods() -> list[str]:
    return [m for m in METHODS if m not in SKIP_METHODS]


def _match(run, target: float, start: float) -> tuple[float, float, np.ndarray] | None:
    """The loosest rtol of the ladder, from ``start`` down, whose achieved error ``run(rtol)`` is <= target."""
    for rt in LADDER[LADDER <= start * (1 + 1e-9)][:10]:
        err, S = run(rt)
        if err <= target:
            return float(rt), err, S
    return None


def one_run(name: str, system, rtol: float, rounds: int, duration: float, peers: dict) -> None:
    exc = ms.Sinusoid(frequency=10.0, amplitude=10.0)
    pk = pack(system, exc, duration)
    ms_kw = {"rtol": rtol}
    res = {m: ms.simulate(system, exc, duration, method=m, **ms_kw) for m in _methods()}
    t_eval = np.asarray(res["auto"].time)
    ref = reference(pk, t_eval)
    err = {m: state_error(pk, magspring_states(pk, r), ref) for m, r in res.items()}
    target = err["auto"]
    print(f"  {name}, rtol {rtol:.0e}: {t_eval.size} output samples; magspring's achieved error (scaled, against "
          f"scipy DOP853 at rtol 1e-12): " + ", ".join(f"{m} {e:.1e}" for m, e in err.items()))
    kernel = {m: math.inf for m in res}  # the integrator's own time (stats["wall_time_s"]), least over the rounds

    def run_ms(m):
        r = ms.simulate(system, exc, duration, method=m, **ms_kw)
        kernel[m] = min(kernel[m], r.stats["wall_time_s"])

    contenders: dict = {f"magspring {m}": (lambda m=m: run_ms(m)) for m in res}
    notes: dict[str, str] = {f"magspring {m}": f"err {e:.1e}, {res[m].stats['function_evaluations']} fev"
                             for m, e in err.items()}
    # what the peers compute: the states at the output times, no acceleration or comfort metrics
    lean_kw = {"summary": "power", "signals": ("gap", "velocity")}
    lean = ms.simulate(system, exc, duration, method="auto", **ms_kw, **lean_kw)
    contenders["magspring auto power"] = lambda: ms.simulate(system, exc, duration, method="auto", **ms_kw,
                                                             **lean_kw)
    notes["magspring auto power"] = (f"err {state_error(pk, magspring_states(pk, lean), ref):.1e}; summary='power', "
                                     f"signals gap and velocity")
    start = rtol * 100.0
    nb = peers.get("numbalsoda")
    if nb is not None:
        addr = rhs_scaled.address
        for solver_name, solver in (("DOP853", nb.dop853), ("LSODA", nb.lsoda)):
            def run_nb(rt, solver=solver):
                u, ok = solver(addr, pk.u0.copy(), t_eval, pk.data, rt, 1e-3 * rt, 50_000_000)
                S = u * pk.scales
                return (state_error(pk, S, ref) if ok else math.inf), S

            got = _match(run_nb, target, start)
            key = f"numbalsoda {solver_name}"
            if got is None:
                print(f"    {key}: no rtol down to {LADDER[LADDER <= start][:10][-1]:.0e} reaches magspring's error "
                      f"{target:.1e}; not timed")
                continue
            rt, e, _ = got
            contenders[key] = lambda solver=solver, rt=rt: solver(addr, pk.u0.copy(), t_eval, pk.data, rt,
                                                                  1e-3 * rt, 50_000_000)
            notes[key] = f"err {e:.1e} at rtol {rt:.1e}"
    if peers.get("diffrax") is not None:
        from peers_jax import Diffrax

        try:
            dx = Diffrax(pk, t_eval, ref)
        except NotImplementedError as exc_:
            print(f"    diffrax: skipped ({exc_})")
            dx = None
        if dx is not None:
            for sname in dx.solvers:
                def run_dx(rt, sname=sname):
                    S = dx.run(sname, rt)
                    return state_error(pk, S, ref), S

                got = _match(run_dx, target, start)
                key = f"diffrax {sname}"
                if got is None:
                    print(f"    {key}: no rtol reaches magspring's error {target:.1e}; not timed")
                    continue
                rt, e, _ = got
                contenders[key] = lambda sname=sname, rt=rt: dx.run(sname, rt)
                notes[key] = f"err {e:.1e} at rtol {rt:.1e}"
    # scipy RK45: the baseline, at magspring's rtol and atol with the reference path's Python right-hand side
    mdl = _Model(pk.psys, pk.pexc)
    atol = 1e-3 * rtol * pk.scales

    def scipy_rk45():
        return solve_ivp(mdl.rhs, (0.0, duration), pk.psys.s0.copy(), method="RK45", t_eval=t_eval, rtol=rtol,
                         atol=atol)

    sol = scipy_rk45()
    notes["scipy RK45"] = f"err {state_error(pk, sol.y.T, ref):.1e} at rtol {rtol:.0e}, {sol.nfev} fev"
    contenders["scipy RK45"] = scipy_rk45
    # the limit: DP5(4) evaluations x the cost of one evaluation (tight compiled loop over the run's states)
    nfev = res["dp54"].stats["function_evaluations"]
    contenders["limit"] = limit_loop(pk, t_eval, ref, nfev)
    times = _rounds(contenders, rounds)
    limit, limit_med = times.pop("limit")
    cost = limit / nfev
    base = times["scipy RK45"][0]
    auto = times["magspring auto"][0]
    for k, (tmin, tmed) in times.items():
        print(f"    {k:22s} min {tmin * 1e3:9.2f} ms  median {tmed * 1e3:9.2f} ms  scipy RK45 / this "
              f"{base / tmin:7.1f}x  this / magspring auto {tmin / auto:5.2f}  ({notes[k]})")
    print(f"    limit: {nfev} DP5(4) evaluations x {cost * 1e9:.1f} ns = {limit * 1e3:.3f} ms (median "
          f"{limit_med * 1e3:.3f} ms); magspring auto / limit {auto / limit:.2f}x (end to end; its integrator "
          f"alone {kernel['auto'] / limit:.2f}x)")
    lean_min, lean_med = times["magspring auto power"]
    where = ("" if duration == ISSUE_DURATION else
             f"; the issue's runs are {ISSUE_DURATION:g} s: at {duration:g} s the fixed Python cost of a call weighs "
             f"{ISSUE_DURATION / duration:g}x more against the limit")
    print(f"    issue 21's target (within 2x of the limit, what the peers compute): magspring auto power / limit "
          f"{lean_min / limit:.2f}x at the min, {lean_med / limit_med:.2f}x at the median{where}")


# ------------------------------------------------------------------------------------------------------------------
# 2. the Fig. 5 grid
# ------------------------------------------------------------------------------------------------------------------
def fig5_points(n: int):
    """The (system, excitation) points of examples/fig5-grid.toml at n x n, built as ``magspring sweep`` builds them,
    and the run options."""
    from pathlib import Path

    from magspring.studies.sweep import SweepSpec
    from magspring.studies.sweep import build as S

    spec = SweepSpec.from_toml(Path(__file__).resolve().parents[1] / "examples" / "fig5-grid.toml", validate=False)
    spec = replace(spec, parameters=tuple(replace(p, num=n) for p in spec.parameters))
    b = S._builder(spec)
    pts = [b.build(b.r.values_of(i)) for i in range(spec.n_points)]
    return [(p.system, p.excitation) for p in pts], pts[0].options


_GRID_FN = None


def _grid_kernel(nb):
    """numbalsoda DOP853 over the points in a numba ``prange`` loop; the mean electrical power of each point."""
    global _GRID_FN
    if _GRID_FN is None:
        from numba import prange

        dop853 = nb.dop853

        @njit(parallel=True)
        def grid(addr, U0, T, D, rtol, atol, i_settle, i_ee, sc_ee, out, ok):
            for k in prange(U0.shape[0]):
                u, good = dop853(addr, U0[k].copy(), T, D[k].copy(), rtol, atol, 2_000_000)
                out[k] = (u[T.size - 1, i_ee] - u[i_settle, i_ee]) * sc_ee / (T[T.size - 1] - T[i_settle])
                ok[k] = good

        _GRID_FN = grid
    return _GRID_FN


def grid_case(n: int, rounds: int, peers: dict, scipy_points: int) -> None:
    import numba

    pts, o = fig5_points(n)
    dur, rtol, rate, settle = o.duration, o.rtol, o.output_rate, o.settle
    threads = min(2, numba.config.NUMBA_NUM_THREADS)
    numba.set_num_threads(threads)
    kw = {"rtol": rtol, "output_rate": rate, "settle": settle, "workers": threads}
    res = {}
    for m in _methods():
        try:
            res[m] = run_batch(pts, dur, method=m, **kw)
        except ms.InputError as exc:
            print(f"  [magspring {m}: {exc}; skipped on the grid]")
    ok = np.array([r.status == "ok" for r in res["auto"]])
    p_ms = np.array([r.summary["mean_electrical_power_W"] if r.status == "ok" else np.nan for r in res["auto"]])
    nfev = sum(r.stats["function_evaluations"] for r in res["dp54"])
    print(f"  {n}x{n} grid, rtol {rtol:g}, {rate:g} Hz, settle {settle:g} s, {threads} threads: {int(ok.sum())} points "
          f"ok in magspring, {len(pts) - int(ok.sum())} not (contact; their runs stop there)")
    contenders: dict = {f"magspring {m} batch": (lambda m=m: run_batch(pts, dur, method=m, **kw)) for m in res}
    notes = {f"magspring {m} batch": f"{sum(r.stats['function_evaluations'] for r in res[m])} fev" for m in res}
    T = np.arange(int(round(dur * rate)) + 1) / rate
    i_settle = int(np.searchsorted(T, settle - 1e-12))
    packs = [pack(s, e, dur) for s, e in pts]
    sizes = {p.data.size for p in packs}
    nb = peers.get("numbalsoda")
    if nb is not None and len(sizes) == 1:
        D = np.stack([p.data for p in packs])
        U0 = np.stack([p.u0 for p in packs])
        sc_ee = float(packs[0].scales[K.S1_EE])
        fn = _grid_kernel(nb)
        out, good = np.zeros(len(pts)), np.zeros(len(pts), dtype=np.bool_)

        def nb_grid(rt):
            fn(rhs_scaled.address, U0, T, D, rt, 1e-3 * rt, i_settle, K.S1_EE, sc_ee, out, good)
            return out.copy(), good.copy()

        # agreement: the mean electrical power of magspring's ok points, relative; the rtol matched as for one run
        # (the loosest whose median and largest deviation from magspring's dp54 at rtol 1e-10 are no larger than
        # magspring's own)
        tight = run_batch(pts, dur, method="dp54", **{**kw, "rtol": 1e-10})
        p_ref = np.array([r.summary["mean_electrical_power_W"] if r.status == "ok" else np.nan for r in tight])
        sel = ok & np.isfinite(p_ref) & (np.abs(p_ref) > 0)
        d_ms = np.abs(p_ms[sel] - p_ref[sel]) / np.abs(p_ref[sel])
        dev_ms, max_ms = float(np.median(d_ms)), float(np.max(d_ms))
        chosen = None
        for rt in LADDER[LADDER <= rtol * 100 * (1 + 1e-9)][:8]:
            pw, gd = nb_grid(rt)
            d = np.abs(pw[sel] - p_ref[sel]) / np.abs(p_ref[sel])
            if np.all(gd[sel]) and float(np.median(d)) <= dev_ms and float(np.max(d)) <= max_ms:
                chosen = (float(rt), float(np.median(d)), float(np.max(d)))
                break
        print(f"    agreement (mean electrical power, relative, against magspring dp54 at rtol 1e-10, ok points; "
              f"a peer's median and max must not exceed magspring's): magspring auto median {dev_ms:.1e} max "
              f"{max_ms:.1e}" + ("" if chosen is None else
                                                      f"; numbalsoda DOP853 median {chosen[1]:.1e} max "
                                                      f"{chosen[2]:.1e} at rtol {chosen[0]:.1e}"))
        if chosen is None:
            print("    numbalsoda DOP853: no rtol of the ladder matches magspring's deviation; not timed")
        else:
            contenders["numbalsoda DOP853 prange"] = lambda rt=chosen[0]: nb_grid(rt)
            notes["numbalsoda DOP853 prange"] = f"rtol {chosen[0]:.1e}, all points run (no contact event)"
    elif nb is not None:
        print("    numbalsoda: the points' packed sizes differ; skipped")
    # scipy RK45 on a random subset (same subset every round), extrapolated to the grid
    rng = np.random.default_rng(0)
    idx = rng.choice(np.flatnonzero(ok), min(scipy_points, int(ok.sum())), replace=False)

    def scipy_subset():
        for i in idx:
            ms.simulate(*pts[i], dur, method="reference", rtol=rtol, output_rate=rate, settle=settle, store=False)

    contenders["scipy RK45 (subset)"] = scipy_subset
    # the 2-core limit: the grid's DP5(4) evaluations x the cost of one, over the threads; the cost is measured on
    # the states of a few points' tight-tolerance trajectories (gap and velocity vary over the grid)
    some = [packs[int(i)] for i in idx[:4]]
    trajs = [reference(p, T) for p in some]
    per = max(1, nfev // len(some))
    loops = [limit_loop(p, T, S, per) for p, S in zip(some, trajs, strict=True)]
    contenders["limit"] = lambda: [f() for f in loops]
    times = _rounds(contenders, rounds)
    tl = times.pop("limit")[0]
    cost = tl / (per * len(some))
    tsub = times.pop("scipy RK45 (subset)")
    base = tsub[0] / len(idx) * len(pts)
    notes_s = f"{len(idx)} random ok points in {tsub[0]:.2f} s -> {base:.0f} s for the grid"
    limit = nfev * cost / threads
    auto = times["magspring auto batch"][0]
    for k, (tmin, tmed) in times.items():
        print(f"    {k:26s} min {tmin:7.3f} s  median {tmed:7.3f} s  scipy RK45 / this {base / tmin:6.0f}x  "
              f"this / magspring auto {tmin / auto:5.2f}  ({notes[k]})")
    print(f"    scipy RK45 (magspring's reference path, Python right-hand side): {notes_s}")
    print(f"    2-core limit: {nfev} DP5(4) evaluations x {cost * 1e9:.1f} ns / {threads} = {limit:.3f} s; magspring "
          f"auto / limit {auto / limit:.1f}x")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true",
                    help="5 s runs and a 20 x 20 grid (a quick look; issue 21's targets are on the 20 s runs and "
                         "the 50 x 50 grid)")
    ap.add_argument("--rounds", type=int, default=5, help="interleaved timing rounds (>= 5 for a report)")
    ap.add_argument("--only", default="one,grid", help="comma-separated sections: one, grid")
    args = ap.parse_args()
    only = set(args.only.split(","))
    print(f"magspring {ms.__version__}, {os.cpu_count()} CPUs, {_load()}; methods timed: {', '.join(_methods())}")
    peers = {"numbalsoda": _optional("numbalsoda"), "diffrax": _optional("diffrax")}
    dur = 5.0 if args.quick else 20.0
    if "one" in only:
        print(f"1. one run: {dur:g} s sinusoid at 10 Hz, 10 m/s^2")
        for name, system in (("paper model (Eq. 10)", ms.PaperModel.from_preset("paper-n52", radicand_rule="abs")),
                             ("physical model", ms.PhysicalModel.from_preset("paper-n52"))):
            for rtol in (1e-6, 1e-8):
                one_run(name, system, rtol, args.rounds, dur, peers)
    if "grid" in only:
        print("2. the Fig. 5 grid (examples/fig5-grid.toml)")
        grid_case(20 if args.quick else 50, args.rounds, peers, 4 if args.quick else 8)
    print(f"done, {_load()}")


if __name__ == "__main__":
    main()
