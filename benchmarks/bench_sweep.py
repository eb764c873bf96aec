"""Sweep benchmarks: the batched sweep against scipy RK45, threads against Dask, and the sweep's accuracy.

Run:  python benchmarks/bench_sweep.py [--quick] [--only grid,road,road-device,dask,accuracy]

1. grid: the paper's Fig. 5 grid (examples/fig5-grid.toml: 50 x 50 sinusoids, 0.1-10 Hz x 0.1-100 m/s^2, 20 s
   each, paper model) with 1 and 2 worker threads, for the example's radicand rule "abs" and for the preset's
   "stop"; the compiled-kernel share of the time; scipy RK45 (the same settings, Python right-hand side) on a
   random subset of the grid, extrapolated to the whole grid, for the ratio.
2. road: 13 speeds (10-130 km/h) x one 10 km ISO 8608 class C road, medium-car quarter car, with 1 and 2 threads;
   the time to build the 13 road records (resampling at each speed) separately.
2b. road-device: the same 13 road points with device tables (issue 17: a position-dependent K_t(y) and guide
   friction with stiction, and optionally eddy damping) against the plain car, one batch per point as the sweep
   runs them, in the same process, best of three each; prints the time ratio (issue 17 asks <= 1.3x).
3. dask: the grid on a Dask LocalCluster (2 worker processes, 127.0.0.1) against local threads in the same run.
4. accuracy: the grid's mean electrical power (and mean |Eq. 11|) against tight-tolerance references
   (rtol 1e-9 and 1e-10, the same compiled DP5(4), which is a step-for-step clone of scipy's RK45): the largest
   relative deviation, and every point above 1 % with a diagnosis (failed, near contact, or sensitive: the two
   references disagree with each other, so the response itself depends on the tolerance).

The machine may be shared: times are the best of two runs, and the load average is printed. Not a test.
"""

from __future__ import annotations

import argparse
import functools
import os
import threading
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

import magspring as ms
from magspring.io import build as io_build
from magspring.solve import kernels as K
from magspring.studies.sweep import Parameter, SweepSpec, run_sweep
from magspring.studies.sweep import build as S
from magspring.studies.sweep import execute as SX

ROOT = Path(__file__).resolve().parents[1]
_KTIME: list[float] = []
_KLOCK = threading.Lock()
_ORIG = {"integrate_dp54": K.integrate_dp54, "integrate_rk4": K.integrate_rk4}


def _timed(fn):
    def wrapper(*a):
        t = time.perf_counter()
        try:
            return fn(*a)
        finally:
            with _KLOCK:
                _KTIME.append(time.perf_counter() - t)

    # keep the dispatcher's attributes (overloads, _cache): the JIT-compile notice reads them
    return functools.wraps(fn, assigned=(), updated=("__dict__",))(wrapper)


def _time_kernels(on: bool) -> None:
    """Wrap (or unwrap) the compiled batch entry points to add up the time spent inside them."""
    for name, fn in _ORIG.items():
        setattr(K, name, _timed(fn) if on else fn)


def _load() -> str:
    try:
        return "load average {:.2f} {:.2f} {:.2f}".format(*os.getloadavg())
    except OSError:
        return "load average n/a"


def grid_spec(n: int, rule: str = "abs") -> SweepSpec:
    spec = SweepSpec.from_toml(ROOT / "examples" / "fig5-grid.toml", validate=False)
    params = tuple(replace(p, num=n) for p in spec.parameters)
    return replace(spec, parameters=params, system={**spec.system, "radicand_rule": rule})


def _fresh() -> None:
    """Forget what an earlier run built (sweep builders, the synthetic-road cache and with it the roads' memos),
    so that every timed run pays for its own road synthesis and splines."""
    S._BUILDERS.clear()
    SX._SPECS.clear()
    io_build._synthetic_road_cached.cache_clear()


def _best(fn, repeat: int = 2):
    best, out = np.inf, None
    for _ in range(repeat):
        _fresh()
        with _KLOCK:
            _KTIME.clear()
        t = time.perf_counter()
        out = fn()
        dt = time.perf_counter() - t
        if dt < best:
            best, kern = dt, sum(_KTIME)
    return best, kern, out


def grid(quick: bool) -> dict:
    n = 20 if quick else 50
    _time_kernels(True)
    res = {}
    run_sweep(grid_spec(4), progress=False)  # warm: imports and JIT cache
    for rule in ("abs", "stop"):
        spec = grid_spec(n, rule)
        spec.validate()
        line = []
        for w in (1, 2):
            t, kern, ds = _best(lambda spec=spec, w=w: run_sweep(spec, progress=False, workers=w))
            res[(rule, w)] = t
            line.append(f"{w} worker{'s' if w > 1 else ''} {t:6.2f} s (kernel {kern:5.2f} s)")
        fails = int(ds.attrs["n_failed"])
        print(f"  {n}x{n} grid, radicand_rule={rule!r:6}: " + ", ".join(line) + f"; {fails} points not ok")
        res[(rule, "ds")] = ds
    import tempfile

    spec = grid_spec(n, "abs")
    with tempfile.TemporaryDirectory() as tmp:
        _fresh()
        t = time.perf_counter()
        run_sweep(spec, Path(tmp) / "store", progress=False, workers=2)
        print(f"  same grid written to a store (manifest, {len(spec.chunks)} chunk pieces, result.nc), 2 workers: "
              f"{time.perf_counter() - t:.2f} s")
    _time_kernels(False)
    # scipy RK45 on a random subset, the same settings
    b = S._builder(spec)
    ds = res[("abs", "ds")]
    rng = np.random.default_rng(0)
    m = 8 if quick else 24
    idx = rng.choice(spec.n_points, m, replace=False)
    t_ref, dev = 0.0, []
    for i in idx:
        pt = b.build(b.r.values_of(int(i)))
        o = pt.options
        t0 = time.perf_counter()
        r = ms.simulate(pt.system, pt.excitation, o.duration, method="reference", rtol=o.rtol,
                        output_rate=o.output_rate, settle=o.settle, store=False)
        t_ref += time.perf_counter() - t0
        v = spec.point_values(int(i))
        sw = float(ds["mean_electrical_power_W"].sel(frequency=v["frequency"], amplitude=v["amplitude"]))
        dev.append(abs(sw - r.summary["mean_electrical_power_W"]) / abs(r.summary["mean_electrical_power_W"]))
    full = t_ref / m * spec.n_points
    best = min(res[("abs", 1)], res[("abs", 2)])
    print(f"  scipy RK45 (Python RHS, same rtol/output/settle): {t_ref:.1f} s for {m} random points -> "
          f"{full:.0f} s for the grid; ratio to the sweep {full / best:.0f}x (1 worker: "
          f"{full / res[('abs', 1)]:.0f}x); max |mean power difference| on the subset {max(dev):.1e} (relative)")
    return res


def road(quick: bool) -> None:
    length = 3000.0 if quick else 10_000.0
    speeds = [f"{v}km/h" for v in range(10, 140, 10)]
    spec = SweepSpec(name="bench-road", system={"kind": "quarter-car", "preset": "medium-car"},
                     excitation={"kind": "road", "iso": "C", "seed": 1, "length": length, "dx": 0.05},
                     run={"method": "rk4", "output_rate": 100.0},
                     parameters=[Parameter(path="road.speed", values=speeds)],
                     metrics=["mean_electrical_power_W", "road_bound_W", "a_w_m_s2", "rms_dynamic_tyre_force_N"])
    run_sweep(replace(spec, excitation={**spec.excitation, "length": 200.0}), progress=False)  # warm
    _time_kernels(True)
    out = []
    for w in (1, 2):
        t, kern, ds = _best(lambda w=w: run_sweep(spec, progress=False, workers=w))
        out.append(f"{w} worker{'s' if w > 1 else ''} {t:5.2f} s (kernel {kern:5.2f} s)")
    _time_kernels(False)
    _fresh()
    b = S._builder(spec)
    t = time.perf_counter()
    for i in range(spec.n_points):
        b.build(b.r.values_of(i))
    t_build = time.perf_counter() - t
    sim = sum(length / float(v) for v in ds["speed"].values)
    print(f"  13 speeds x {length / 1000:g} km road ({sim:.0f} s simulated): " + ", ".join(out) +
          f"; building the 13 road records alone {t_build:.2f} s; statuses {ds.attrs['status_counts_json']}")
    share = ds["mean_electrical_power_W"] / ds["road_bound_W"]
    print(f"    electrical power / road bound: {float(share.min()):.2f}-{float(share.max()):.2f}")


def bench_device_tables(spring) -> dict:
    """Device tables for the road benchmark: K_t falling 40 % from mid-travel to the ends, guide friction 40 N
    rising to 80 N at the ends with stiction ratio 1.3, and an eddy table 100-250 N s/m."""
    from magspring.physics.device import DeviceTables

    L = float(spring.travel)
    y = np.linspace(0.0, L, 41)
    x = (y - L / 2) / (L / 2)
    kt = 75.0 * (1.0 - 0.4 * x**2)
    fric = 40.0 + 40.0 * x**4
    return {"K_t(y) + friction": DeviceTables(gap=y, k_t=kt, friction=fric, stiction_ratio=1.3, v_reg=1e-3,
                                              v_stribeck=0.01),
            "K_t(y) + friction + eddy": DeviceTables(gap=y, k_t=kt, friction=fric, c_eddy=100.0 + 150.0 * x**2,
                                                     stiction_ratio=1.3, v_reg=1e-3, v_stribeck=0.01)}


def road_device(quick: bool) -> None:
    from magspring.solve.batch import run_batch

    length = 3000.0 if quick else 10_000.0
    speeds = [f"{v}km/h" for v in range(10, 140, 10)]
    spec = SweepSpec(name="bench-road", system={"kind": "quarter-car", "preset": "medium-car"},
                     excitation={"kind": "road", "iso": "C", "seed": 1, "length": length, "dx": 0.05},
                     run={"method": "rk4", "output_rate": 100.0},
                     parameters=[Parameter(path="road.speed", values=speeds)],
                     metrics=["mean_electrical_power_W"])
    _fresh()
    b = S._builder(spec)
    pts = [b.build(b.r.values_of(i)) for i in range(spec.n_points)]  # the road records, built once for all runs

    def run(points):
        out = []
        for pt in points:  # one batch per point, as the sweep runs points of different durations
            o = pt.options
            out.extend(run_batch([(pt.system, pt.excitation)], o.duration, method=o.method,
                                 output_rate=o.output_rate, workers=1))
        return out

    variants = {"plain": pts}
    for name, dev in bench_device_tables(pts[0].system.suspension_spring).items():
        variants[name] = [replace(pt, system=replace(pt.system, device=dev)) for pt in pts]
    for v in variants.values():
        run([replace(p, options=replace(p.options, duration=1.0)) for p in v[:1]])  # warm
    best = dict.fromkeys(variants, np.inf)
    cpu = dict.fromkeys(variants, np.inf)
    res = {}
    for _ in range(3):  # alternate the variants, best of three each: the machine is shared
        for name, v in variants.items():
            t, c = time.perf_counter(), time.process_time()
            res[name] = run(v)
            best[name] = min(best[name], time.perf_counter() - t)
            cpu[name] = min(cpu[name], time.process_time() - c)  # one worker: the CPU time is the run's own
    sim = sum(p.options.duration for p in pts)
    print(f"  13 speeds x {length / 1000:g} km road ({sim:.0f} s simulated), 1 worker, kernels + summaries (road "
          f"records prebuilt): plain {best['plain']:.2f} s wall, {cpu['plain']:.2f} s CPU")
    for name in variants:
        if name == "plain":
            continue
        r = res[name]
        print(f"  {name}: CPU {cpu[name]:.2f} s -> ratio {cpu[name] / cpu['plain']:.2f} to the plain run (CPU time, "
              f"robust to other processes on a shared machine)")
        fr = [x.summary["mean_friction_power_W"] for x in r]
        pe = [x.summary["mean_electrical_power_W"] / y.summary["mean_electrical_power_W"]
              for x, y in zip(r, res["plain"], strict=True)]
        worst = max(x.ledger.residual_rel for x in r)
        print(f"    wall {best[name]:.2f} s -> ratio {best[name] / best['plain']:.2f}; statuses "
              f"{sorted({x.status for x in r})}; friction power {min(fr):.3g}-{max(fr):.3g} W, electrical power "
              f"{min(pe):.2f}-{max(pe):.2f} x the plain car's; worst ledger residual {worst:.1e}")


def dask_bench(quick: bool) -> None:
    import logging

    from dask.distributed import Client, LocalCluster

    n = 20 if quick else 50
    spec = grid_spec(n, "abs")
    t0 = time.perf_counter()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, protocol="tcp", host="127.0.0.1",
                      dashboard_address=None, silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
        t_start = time.perf_counter() - t0
        t = time.perf_counter()
        cold = run_sweep(spec, scheduler=client, progress=False)
        t_cold = time.perf_counter() - t
        t_dask = t_local = np.inf
        for _ in range(3):  # alternate, best of three each: the machine is shared
            _fresh()
            t = time.perf_counter()
            ref = run_sweep(spec, progress=False, workers=2)
            t_local = min(t_local, time.perf_counter() - t)
            t = time.perf_counter()
            warm = run_sweep(spec, scheduler=client, progress=False)
            t_dask = min(t_dask, time.perf_counter() - t)
    same = all(np.array_equal(ref[v].values, warm[v].values, equal_nan=True) for v in ref.data_vars
               if ref[v].dtype.kind == "f") and bool((ref["status"] == cold["status"]).all())
    print(f"  {n}x{n} grid on a LocalCluster (2 worker processes): cluster start {t_start:.1f} s, first sweep "
          f"(warms the workers) {t_cold:.2f} s; best of 3: Dask {t_dask:.2f} s, local threads {t_local:.2f} s -> "
          f"ratio {t_dask / t_local:.2f}; identical results: {same}")


def accuracy(quick: bool) -> None:
    n = 20 if quick else 50
    base = grid_spec(n, "abs")
    extra = ["gap_margin_m", "min_gap_m", "max_travel_m", "eq9_radicand_negative_fraction"]
    metrics = tuple(dict.fromkeys([*base.metric_names, *extra]))
    spec = replace(base, metrics=metrics)
    ds = run_sweep(spec, progress=False)
    refs = {rt: run_sweep(replace(spec, run={**spec.run, "rtol": rt}), progress=False) for rt in (1e-9, 1e-10)}
    ref = refs[1e-10]
    print(f"  {n}x{n} grid at rtol {spec.run['rtol']:g} against rtol 1e-10 (and 1e-9):")
    for key in ("mean_electrical_power_W", "mean_abs_eq11_power_W"):
        a, r9, r10 = (np.asarray(x[key].values, dtype=float) for x in (ds, refs[1e-9], ref))
        dev = np.abs(a - r10) / np.abs(r10)
        spread = np.abs(r9 - r10) / np.abs(r10)
        ok = np.isfinite(dev)
        print(f"    {key}: max relative deviation {np.nanmax(dev):.2e}, 99th percentile "
              f"{np.nanpercentile(dev[ok], 99):.1e}, median {np.nanmedian(dev):.1e}; points > 1 %: "
              f"{int(np.sum(dev > 0.01))}")
        for i, j in zip(*np.nonzero(dev > 0.01), strict=True):
            f = float(ds["frequency"][i])
            amp = float(ds["amplitude"][j])
            margin = float(ref["gap_margin_m"][i, j])
            travel = float(ref["max_travel_m"][i, j])
            neg = float(ref["eq9_radicand_negative_fraction"][i, j])
            st = (str(ds["status"][i, j].values), str(ref["status"][i, j].values))
            if st != ("ok", "ok"):
                why = f"status {st[0]} vs {st[1]}"
            elif spread[i, j] > 0.1 * dev[i, j]:
                why = (f"sensitive: the references differ by {spread[i, j]:.1%} among themselves (response depends "
                       f"on the tolerance; radicand negative {neg:.0%} of the time)")
            elif margin < 0.02:
                why = f"near contact: {margin * 1e3:.1f} mm from a magnet"
            else:
                why = "tolerance-limited (converges as rtol shrinks)"
            print(f"      f = {f:.3g} Hz, a = {amp:.3g} m/s^2: {dev[i, j]:.1%} ({a[i, j]:.4g} vs {r10[i, j]:.4g}), "
                  f"margin {margin * 1e3:.0f} mm, travel {travel * 1e3:.0f} mm; {why}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smaller grid and road")
    ap.add_argument("--only", default="grid,road,road-device,dask,accuracy", help="comma-separated sections")
    args = ap.parse_args()
    only = set(args.only.split(","))
    print(f"magspring {ms.__version__}, {os.cpu_count()} CPUs, {_load()}")
    if "grid" in only:
        print("1. sinusoid grid (paper model)")
        grid(args.quick)
    if "road" in only:
        print("2. speed sweep on a road (quarter car)")
        road(args.quick)
    if "road-device" in only:
        print("2b. the same speed sweep with device tables (position-dependent K_t, friction)")
        road_device(args.quick)
    if "dask" in only:
        print("3. Dask LocalCluster vs local threads")
        dask_bench(args.quick)
    if "accuracy" in only:
        print("4. accuracy of the sweep")
        accuracy(args.quick)
    print(f"done, {_load()}")


if __name__ == "__main__":
    main()
