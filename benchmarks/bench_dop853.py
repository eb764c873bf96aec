"""DOP853 benchmark: the compiled DOP853 and DP5(4) kernels against scipy's RK45 and DOP853, measured in one run.

Run:  python benchmarks/bench_dop853.py [--rounds 5] [--scipy-rounds 1] [--duration 20]

For the paper model (Eq. 10, radicand rule "abs") and the physical model (tabulated exact force), driven by a 20 s
sinusoid at 10 Hz / 10 m/s^2, at rtol 1e-6 and 1e-8 (atol: simulate's default), prints for each integrator the
achieved error (largest |gap - gap_ref| over the output samples, against a DP5(4) run at rtol 1e-12), the
right-hand-side evaluations, the wall time of ``simulate()`` and of the integrator alone (min and median over
interleaved rounds) and the ratios to scipy RK45 measured in the same run. A second table gives the integrators'
cost per attempted step and per evaluation with the output sampling switched down to 1 Hz (store=False), i.e.
the steps' own cost, DOP853 against DP5(4) interleaved. scipy runs take seconds each (a Python right-hand side), so
they run ``--scipy-rounds`` times (default 1). Not a test: nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace

import numpy as np
from scipy.integrate import solve_ivp

import magspring as ms
from magspring.solve.packing import initial_state, pack_excitation, pack_system
from magspring.solve.reference import _Model

MODELS = (("paper model (Eq. 10)", lambda: ms.PaperModel.from_preset("paper-n52", radicand_rule="abs")),
          ("physical model", lambda: ms.PhysicalModel.from_preset("paper-n52")))
EXC = ms.Sinusoid(frequency=10.0, amplitude=10.0)


def _gap_of(psys, y):
    return psys.y0 + (y[0] if psys.model == 0 else y[0] - y[2])


def _scipy(method, sysm, dur, rtol, atol, t_eval):
    psys = pack_system(sysm)
    pexc = pack_excitation(EXC, dur)
    psys = replace(psys, s0=initial_state(psys, pexc))
    mdl = _Model(psys, pexc)
    t0 = time.perf_counter()
    sol = solve_ivp(mdl.rhs, (0.0, dur), psys.s0.copy(), method=method, rtol=rtol, atol=atol, t_eval=t_eval)
    return time.perf_counter() - t0, _gap_of(psys, sol.y), sol.nfev


def _stat(v):
    return f"{min(v) * 1e3:8.2f} / {np.median(v) * 1e3:8.2f}"


def accuracy_and_time(dur: float, rounds: int, scipy_rounds: int) -> None:
    print(f"{'':34s} {'error [m]':>10s} {'evals':>7s}  {'simulate() ms min/med':>21s}  {'kernel ms min/med':>19s}"
          f"  {'x RK45 (sim)':>12s}")
    for name, make in MODELS:
        sysm = make()
        ref = ms.simulate(sysm, EXC, dur, rtol=1e-12, method="dp54")
        for rtol in (1e-6, 1e-8):
            ms.simulate(sysm, EXC, 0.1, rtol=rtol, method="dop853")  # compile / load the caches
            ms.simulate(sysm, EXC, 0.1, rtol=rtol, method="dp54")
            wall = {"dop853": [], "dp54": []}
            kern = {"dop853": [], "dp54": []}
            res = {}
            for _ in range(rounds):  # interleaved
                for m in ("dop853", "dp54"):
                    t0 = time.perf_counter()
                    r = ms.simulate(sysm, EXC, dur, rtol=rtol, method=m)
                    wall[m].append(time.perf_counter() - t0)
                    kern[m].append(r.stats["wall_time_s"])
                    res[m] = r
            atol = np.asarray(res["dp54"].stats["atol"])
            sc = {"RK45": [], "DOP853": []}
            sc_out = {}
            for _ in range(scipy_rounds):
                for m in ("RK45", "DOP853"):
                    ts, g, nfev = _scipy(m, sysm, dur, rtol, atol, ref.time)
                    sc[m].append(ts)
                    sc_out[m] = (g, nfev)
            t_rk45 = min(sc["RK45"])
            print(f"{name}, rtol {rtol:.0e}  (auto -> {ms.simulate(sysm, EXC, 0.1, rtol=rtol).method})")
            for m in ("dop853", "dp54"):
                r = res[m]
                err = float(np.max(np.abs(r["gap"] - ref["gap"])))
                print(f"  magspring {m:22s} {err:10.2e} {r.stats['function_evaluations']:7d}  {_stat(wall[m]):>21s}"
                      f"  {_stat(kern[m]):>19s}  {t_rk45 / min(wall[m]):11.0f}x")
            for m in ("RK45", "DOP853"):
                g, nfev = sc_out[m]
                err = float(np.max(np.abs(g - ref["gap"])))
                print(f"  scipy {m:26s} {err:10.2e} {nfev:7d}  {_stat(sc[m]):>21s}  {'':>19s}"
                      f"  {t_rk45 / min(sc[m]):11.2f}x")
            ev = res["dop853"].stats["function_evaluations"] / res["dp54"].stats["function_evaluations"]
            print(f"  dop853 / dp54: evaluations {ev:.2f}, "
                  f"simulate() {min(wall['dop853']) / min(wall['dp54']):.2f} (min) "
                  f"{np.median(wall['dop853']) / np.median(wall['dp54']):.2f} (median), kernel "
                  f"{min(kern['dop853']) / min(kern['dp54']):.2f} (min)", flush=True)


def step_cost(dur: float, rounds: int) -> None:
    print("\ncost of the steps themselves (output at 1 Hz, store=False) and of one output sample (the default rate,"
          " store=False, minus the 1 Hz run, per sample: observables, filter, accumulators, and for DOP853 the dense"
          " output's 3 evaluations on steps that hold a sample); min / median over interleaved rounds")
    for name, make in MODELS:
        sysm = make()
        for rtol in (1e-6, 1e-8):
            per_step = {"dop853": [], "dp54": []}
            per_eval = {"dop853": [], "dp54": []}
            per_sample = {"dop853": [], "dp54": []}
            share = {"dop853": [], "dp54": []}
            for _ in range(rounds):
                for m in ("dop853", "dp54"):
                    r = ms.simulate(sysm, EXC, dur, rtol=rtol, method=m, output_rate=1.0, store=False)
                    full = ms.simulate(sysm, EXC, dur, rtol=rtol, method=m, store=False)
                    s = r.stats
                    per_step[m].append(s["wall_time_s"] / (s["steps"] + s["rejected_steps"]) * 1e9)
                    per_eval[m].append(s["wall_time_s"] / s["function_evaluations"] * 1e9)
                    n_samples = round(dur / full.stats["output_interval_s"]) + 1 - (round(dur) + 1)
                    extra = full.stats["wall_time_s"] - s["wall_time_s"]
                    per_sample[m].append(extra / n_samples * 1e9)
                    share[m].append(extra / full.stats["wall_time_s"])
            for m in ("dop853", "dp54"):
                print(f"  {name}, rtol {rtol:.0e}, {m:6s}: {min(per_step[m]):5.0f} / {np.median(per_step[m]):5.0f} ns"
                      f" per attempted step, {min(per_eval[m]):5.1f} / {np.median(per_eval[m]):5.1f} ns per evaluation;"
                      f" {np.median(per_sample[m]):5.0f} ns per output sample ({np.median(share[m]):.0%} of the run)",
                      flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=5, help="interleaved rounds of the compiled runs (>= 5)")
    ap.add_argument("--scipy-rounds", type=int, default=1, help="rounds of the scipy runs (seconds each)")
    ap.add_argument("--duration", type=float, default=20.0, help="simulated time [s]")
    args = ap.parse_args()
    print(f"sinusoid 10 Hz, 10 m/s^2, {args.duration:g} s; error against DP5(4) at rtol 1e-12")
    accuracy_and_time(args.duration, args.rounds, args.scipy_rounds)
    step_cost(args.duration, args.rounds)


if __name__ == "__main__":
    main()
