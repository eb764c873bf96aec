"""Spectral fast path against the time domain: 13 speeds x 4 ISO 8608 classes on the medium-car quarter car.

Run:  python benchmarks/bench_spectral.py [--quick] [--road-time 300]

Every point (speed, class) is computed three ways on the preset as it is (exact magnets, K_t(y), coil inductance,
guide friction, end stops), timed in the same run:

* time domain: :func:`magspring.simulate` over ``--road-time`` seconds of one seeded ISO 8608 road per class (the gap
  signal kept at 100 Hz for the RMS travel), batch-means standard errors (20 batches) for every metric. The road is
  synthesised over 0.011-10 cycle/m (dx = 0.05 m) and driven without the default 4 cycle/m low-pass, so that it is
  the w = 2 spectrum the closed forms integrate (its band deficit is below 1e-3 here);
* A, :func:`magspring.spectral.equivalent_linearisation`, one call per point, over the road's synthesis band
  (quadrature variances each iteration);
* B, :func:`magspring.spectral.quarter_car_grid`: every point in one call, w = 2 over an unbounded band (Lyapunov
  variances, the compiled fixed point, a_w from the car cascaded with the analog W_k); at its default tolerance and
  at ``tol=1e-8`` (with how far the two differ).

Metrics: mean load power [W], ISO 2631-1 a_w [m/s^2], RMS travel [m], RMS dynamic tyre force [N]. The agreement
table prints the spectral value, the time-domain value +- its standard error, the relative difference, the
difference in standard errors and the linearisation's validity (Gaussian exceedance probability of the stops,
contact or lift-off <= 1e-3). Not a test: nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import math
import time
import warnings

import numpy as np

import magspring as ms
from magspring.errors import PhysicsWarning
from magspring.spectral import equivalent_linearisation, quarter_car_grid

METRICS = (("mean_load_power_W", "P_load W"), ("a_w_m_s2", "a_w"), ("rms_travel_m", "rms travel m"),
           ("rms_dynamic_tyre_force_N", "rms F_t N"))


def _batch_se(x: np.ndarray, fun, nb: int = 20) -> float:
    """Batch-means standard error of ``fun`` over ``nb`` contiguous batches of ``x``."""
    parts = np.array_split(x, nb)
    vals = np.array([fun(p) for p in parts])
    return float(vals.std(ddof=1) / math.sqrt(nb))


def time_domain(car, roads: dict, speeds, road_time: float, settle: float = 2.0):
    out, t0 = {}, time.perf_counter()
    for cls, prof in roads.items():
        for v in speeds:
            exc = prof.at_speed(v, unit="m/s", shortest_wavelength=0.1, points_per_wavelength=4, detrend="none")
            r = ms.simulate(car, exc, road_time + settle, settle=settle, output_rate=100.0)
            s = r.summary
            keep = r.time >= settle
            gap = np.asarray(r.signals["gap"])[keep]
            rms_tr = float(np.std(gap))
            if r.status != "ok" or gap.size < 40:  # a run that ended early (contact): no means to compare
                print(f"  time domain, class {cls} at {v * 3.6:.0f} km/h: {r.status} ({r.message})")
                out[cls, v] = {k: (math.nan, math.nan) for k, _ in METRICS} | {"events": -1}
                continue
            out[cls, v] = {
                "mean_load_power_W": (s["mean_load_power_W"], s.get("mean_load_power_W_se", math.nan)),
                "a_w_m_s2": (s["a_w_m_s2"], s.get("a_w_m_s2_se", math.nan)),
                "rms_travel_m": (rms_tr, _batch_se(gap - gap.mean(), lambda p: math.sqrt(np.mean(p * p)))),
                "rms_dynamic_tyre_force_N": (s["rms_dynamic_tyre_force_N"], s.get("rms_dynamic_tyre_force_N_se",
                                                                                  math.nan)),
                "events": int(s.get("tyre_liftoff_events") or 0) + int(s.get("bump_stop_events") or 0),
            }
    return out, time.perf_counter() - t0


def path_a(car, roads: dict, speeds):
    out, t0 = {}, time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PhysicsWarning)
        for cls, prof in roads.items():
            band = tuple(prof.meta["band_cycle_per_m"])
            for v in speeds:
                eq = equivalent_linearisation(car, gd0=prof.meta["gd0_m3"], speed=v, band=band)
                s = eq.summary()
                out[cls, v] = {**{k: s[k] for k, _ in METRICS}, "valid": eq.valid,
                               "p": s["exceedance_probability"]}
    return out, time.perf_counter() - t0


def path_b(car, roads: dict, speeds, tol: float = 1e-10):
    cls = list(roads)
    gd = np.array([roads[c].meta["gd0_m3"] for c in cls])[:, None]
    V = np.asarray(speeds, dtype=float)[None, :]
    walls = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PhysicsWarning)
        for _ in range(5):  # the best of five: one call is ~10 ms, within the machine's timing noise
            t0 = time.perf_counter()
            df = quarter_car_grid(car, gd0=gd, speed=V, tol=tol)  # every point in one call: classes x speeds
            walls.append(time.perf_counter() - t0)
    wall = min(walls)
    out = {}
    for i, (c, v) in enumerate((c, v) for c in cls for v in speeds):
        row = df.iloc[i]
        out[c, v] = {**{k: float(row[k]) for k, _ in METRICS}, "valid": bool(row["valid"]),
                     "p": float(row["exceedance_probability"])}
    return out, wall


def table(title: str, spec: dict, td: dict) -> dict:
    print(f"\n{title}")
    head = f"{'class':>5} {'km/h':>5} " + " ".join(f"{lab:>32}" for _, lab in METRICS) + f" {'valid':>6} {'P_exc':>8}"
    print(head)
    print(" " * 12 + " ".join(f"{'spectral / time +- SE (rel, n SE)':>32}" for _ in METRICS))
    worst: dict[str, list] = {"valid": [], "all": []}
    for key in spec:
        s, t = spec[key], td[key]
        cells = []
        rels = []
        for m, _ in METRICS:
            tv, se = t[m]
            rel = s[m] / tv - 1.0 if math.isfinite(tv) else math.nan
            nse = (s[m] - tv) / se if se and se > 0 else math.nan
            rels.append(abs(rel) if math.isfinite(rel) else 0.0)
            cells.append(f"{s[m]:8.4g} / {tv:8.4g}+-{se:7.2g} ({rel:+5.1%},{nse:+5.1f})")
        cls, v = key
        print(f"{cls:>5} {v * 3.6:5.0f} " + " ".join(f"{c:>32}" for c in cells) + f" {s['valid']!s:>6} "
              f"{s['p']:8.1e}")
        worst["all"].append(rels)
        if s["valid"]:
            worst["valid"].append(rels)
    for name, rows in worst.items():
        if rows:
            mx = np.max(np.array(rows), axis=0)
            print(f"largest |relative difference| over the {'valid' if name == 'valid' else 'all'} points "
                  f"({len(rows)}): " + ", ".join(f"{lab} {x:.1%}" for (_, lab), x in zip(METRICS, mx, strict=True)))
    return worst


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="3 speeds x 2 classes, 60 s of road")
    ap.add_argument("--road-time", type=float, default=None, help="road time per point [s] (default 300)")
    a = ap.parse_args()
    speeds = (np.array([30.0, 80.0, 130.0]) if a.quick else np.arange(10.0, 131.0, 10.0)) / 3.6
    classes = ("B", "C") if a.quick else ("A", "B", "C", "D")
    road_time = a.road_time if a.road_time is not None else (60.0 if a.quick else 300.0)
    car = ms.QuarterCar.from_preset("medium-car")
    length = float(speeds.max()) * (road_time + 3.0) + 20.0
    roads = {c: ms.roads.iso8608_profile(c, length=length, dx=0.05, seed=1, band=(0.011, 10.0)) for c in classes}
    # warm-up: compile and import outside the timings
    ms.simulate(car, roads[classes[0]].at_speed(float(speeds[0])), 1.0)
    equivalent_linearisation(car, classes[0], speed=float(speeds[0]))
    path_b(car, {classes[0]: roads[classes[0]]}, speeds[:1])
    n = len(speeds) * len(classes)
    print(f"{len(speeds)} speeds x {len(classes)} classes = {n} points, {road_time:g} s of road per point "
          f"(seed 1), medium-car quarter car as the preset builds it")
    td, t_td = time_domain(car, roads, speeds, road_time)
    spec_a, t_a = path_a(car, roads, speeds)
    spec_b, t_b = path_b(car, roads, speeds)
    spec_c, t_c = path_b(car, roads, speeds, tol=1e-8)
    dev_c = max(abs(spec_c[k][m] / spec_b[k][m] - 1.0) for k in spec_b for m, _ in METRICS)
    table("A: equivalent_linearisation, one call per point, over the road's band, vs time domain", spec_a, td)
    table("B: quarter_car_grid, all points in one call (w = 2, unbounded band), vs time domain", spec_b, td)
    print(f"\ntime domain: {t_td:.2f} s ({t_td / n * 1e3:.0f} ms a point)")
    print(f"A: {t_a:.3f} s ({t_a / n * 1e3:.1f} ms a point): x{t_td / t_a:.0f}")
    print(f"B: {t_b * 1e3:.1f} ms, best of 5 ({t_b / n * 1e3:.2f} ms a point): x{t_td / t_b:.0f}")
    print(f"B at tol = 1e-8 (the fixed point's relative change; default 1e-10): {t_c * 1e3:.1f} ms, best of 5: "
          f"x{t_td / t_c:.0f}; its metrics differ from B's by at most {dev_c:.1e}")

if __name__ == "__main__":
    main()
