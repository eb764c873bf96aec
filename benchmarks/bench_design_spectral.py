"""Design search: the spectral pre-screen against today's default search (differential evolution), same budget.

Run:  python benchmarks/bench_design_spectral.py [--quick] [--large N] [--fresh N] [--rounds N]

Times in the same run, on the default problem (400 kg corner, ISO class C, 30/80/130 km/h, seed 1):

1. the default search, :func:`magspring.studies.design.optimise_design` (differential evolution, every candidate
   simulated in the time domain);
2. ``prescreen="spectral"``: the same differential evolution (same settings) on the spectral evaluator, then
   ``confirm=5`` time-domain confirmations;
3. ``prescreen="spectral"`` on a Latin hypercube of the same budget (``screen_size`` = the designs the default
   search evaluated);
4. (``--large N``, default 4096; 0 skips) the Latin-hypercube pre-screen of N candidates.

Prints both best designs (variables, power and a_w, spectral beside time domain for the confirmed ones), the wall
times and the ratios, and (``--fresh N``, default 10) both best designs re-simulated on N fresh roads of the same class:
a search that ranks on one road record picks its winner partly by that record's luck, and the fresh roads show what
each design does on average. Not a test: nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from magspring.studies.design import optimise_design

SPEEDS = np.array([30.0, 80.0, 130.0]) / 3.6


def _show(label: str, res, wall: float) -> None:
    p = res.params
    o = res.optimiser
    print(f"{label}: {wall:.2f} s, {o['evaluations']} designs in the archive, {o['runs']} time-domain runs; "
          f"feasible={res.feasible}")
    print(f"    R = {p['radius_m'] * 1e3:.0f} mm, h = {p['thickness_m'] * 1e3:.0f} mm, "
          f"L = {p['travel_m'] * 1e3:.0f} mm, K_t = {p['k_t_N_per_A']:.1f} N/A, R_L = {p['r_load_ohm']:.2f} ohm, "
          f"c_m = {p['c_mech_N_s_per_m']:.0f} N s/m, "
          f"{res.limits['grade']}: P_load = {res.mean_load_power_W:.2f} W, a_w = {res.a_w_m_s2:.3f} m/s^2, "
          f"magnets {res.statics['magnet_mass_kg']:.0f} kg")
    if res.prescreen is not None:
        st = o["prescreen"]
        print(f"    screen: {st['unique_candidates']} candidates, {st['screened']} pass the statics, "
              f"{st['spectral_feasible']} feasible spectrally; spectral search "
              f"{st['spectral_s']:.2f} s, time-domain confirmation {st['time_domain_s']:.2f} s")
        print(f"    calibration of the screen (time-domain bound / spectral, mean over the confirmed): "
              f"{st.get('calibration')}, {st.get('confirmation_rounds')} confirmation round(s)")
        conf = res.prescreen[res.prescreen["confirmed"]]
        for _, r in conf.iterrows():
            print(f"    rank {r['rank']:4d}: R,h,L = {r.radius_m * 1e3:.0f},{r.thickness_m * 1e3:.0f},"
                  f"{r.travel_m * 1e3:.0f} mm  P_load spectral {r.spectral_mean_load_power_W:7.2f} / time "
                  f"{r.time_mean_load_power_W:7.2f} W  a_w {r.spectral_a_w_m_s2:.3f} / {r.time_a_w_m_s2:.3f}  "
                  f"feasible {r.spectral_feasible} / {r.time_feasible}")


def _fresh(label: str, res, seeds: range) -> np.ndarray:
    """The best design re-simulated on fresh roads of the same class (:meth:`DesignResult.verify`): the search ranks
    on one record, so its winner's figures carry that record's luck; these do not."""
    p, rh, aw = [], [], []
    for s in seeds:
        v = res.verify(seed=s)
        p.append(v["mean_load_power_W"])
        rh.append(v["constraints"]["road_holding"]["value"])
        aw.append(v["constraints"]["comfort"]["value"])
    p, rh, aw = np.array(p), np.array(rh), np.array(aw)
    k = len(seeds)
    lim = res.constraints["road_holding"]["limit"]
    print(f"    {label} on {k} fresh roads: P_load {p.mean():.2f} +- {p.std(ddof=1) / np.sqrt(k):.2f} W, "
          f"a_w {aw.mean():.3f} +- {aw.std(ddof=1) / np.sqrt(k):.3f}, road holding {rh.mean():.4f} +- "
          f"{rh.std(ddof=1) / np.sqrt(k):.4f} (limit {lim:.4f}; violated on {int((rh > lim).sum())} of {k})")
    return p


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="maxiter=3 for the default search")
    ap.add_argument("--large", type=int, default=4096, help="candidates of the large pre-screen (0: skip)")
    ap.add_argument("--fresh", type=int, default=10, help="fresh roads to re-simulate both best designs on (0: skip)")
    ap.add_argument("--rounds", type=int, default=1, help="interleaved rounds of the two searches (min and median)")
    a = ap.parse_args()
    kw = {"maxiter": 3} if a.quick else {}
    common = {"baselines": False}
    optimise_design(400.0, "C", SPEEDS, duration=3.0, maxiter=0, popsize=2, allow_infeasible=True,
                    **common)  # warm-up: imports, compile
    t_des, t_pss = [], []
    for _ in range(max(1, a.rounds)):  # interleaved: the machine may be shared
        t0 = time.perf_counter()
        de = optimise_design(400.0, "C", SPEEDS, **kw, **common)
        t_des.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        ps = optimise_design(400.0, "C", SPEEDS, prescreen="spectral", confirm=5, **kw, **common)
        t_pss.append(time.perf_counter() - t0)
    t_de, t_ps = min(t_des), min(t_pss)
    if a.rounds > 1:
        r = [d / p for d, p in zip(t_des, t_pss, strict=True)]
        print(f"{a.rounds} interleaved rounds: default min {t_de:.2f} s median {np.median(t_des):.2f} s; pre-screen "
              f"min {t_ps:.2f} s median {np.median(t_pss):.2f} s; ratio of the mins x{t_de / t_ps:.1f}, median of "
              f"the per-round ratios x{np.median(r):.1f}")
    n = int(ps.optimiser["prescreen"]["unique_candidates"])
    _show("default search (differential evolution, every candidate simulated)", de, t_de)
    _show(f"spectral pre-screen: the same differential evolution on the spectral evaluator ({n} candidates), "
          f"5 confirmed", ps, t_ps)
    print(f"ratio default / spectral pre-screen (same search settings): x{t_de / t_ps:.1f}")
    dp = ps.mean_load_power_W / de.mean_load_power_W - 1.0
    print(f"best design: pre-screen {ps.mean_load_power_W:.2f} W vs default {de.mean_load_power_W:.2f} W "
          f"({dp:+.1%}); a_w {ps.a_w_m_s2:.3f} vs {de.a_w_m_s2:.3f} m/s^2 (on the search's own road record)")
    seeds = range(11, 11 + a.fresh)
    tol_w = 2.0 * np.hypot(de.mean_load_power_W_se, ps.mean_load_power_W_se)
    print(f"the searches' tolerance: the record's standard error of the objective, default "
          f"{de.mean_load_power_W_se:.2f} W, pre-screen {ps.mean_load_power_W_se:.2f} W;"
          f" two designs closer than 2 x their combined SE = "
          f"{tol_w:.2f} W cannot be told apart on the search's record")
    if a.fresh:
        p_de = _fresh("default search's best", de, seeds)
        p_ps = _fresh("pre-screen's best", ps, seeds)
        d = p_ps - p_de  # paired: the same fresh roads
        dm, dse = float(d.mean()), float(d.std(ddof=1) / np.sqrt(d.size))
        same = abs(dm) <= tol_w
        print(f"pre-screen's best - default's best on the same {d.size} fresh roads: {dm:+.2f} +- {dse:.2f} W "
              f"({dm / p_de.mean():+.1%}); {'within' if same else 'OUTSIDE'} the searches' tolerance ({tol_w:.2f} W)")
    n_de = int(de.optimiser["evaluations"])
    t0 = time.perf_counter()
    lhs = optimise_design(400.0, "C", SPEEDS, prescreen="spectral", screen_size=n_de, confirm=5, **common)
    t_lhs = time.perf_counter() - t0
    _show(f"spectral pre-screen of a Latin hypercube, same budget ({n_de} candidates), 5 confirmed", lhs, t_lhs)
    print(f"ratio default / Latin-hypercube pre-screen: x{t_de / t_lhs:.1f}; best {lhs.mean_load_power_W:.2f} W "
          f"({lhs.mean_load_power_W / de.mean_load_power_W - 1:+.1%})")
    if a.large:
        t0 = time.perf_counter()
        big = optimise_design(400.0, "C", SPEEDS, prescreen="spectral", screen_size=int(a.large), confirm=5,
                              **common)
        t_big = time.perf_counter() - t0
        _show(f"spectral pre-screen of a Latin hypercube, {a.large} candidates, 5 confirmed", big, t_big)
        print(f"ratio default / large pre-screen: x{t_de / t_big:.1f}; best {big.mean_load_power_W:.2f} W vs "
              f"default {de.mean_load_power_W:.2f} W ({big.mean_load_power_W / de.mean_load_power_W - 1:+.1%})")

if __name__ == "__main__":
    main()
