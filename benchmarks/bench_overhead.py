"""Python overhead of one ``simulate()`` call (issue 21): end to end minus the compiled kernel's own wall time.

Run:  python benchmarks/bench_overhead.py [--calls 30] [--quick]
A/B:  python benchmarks/ab.py --base /path/to/old/checkout bench_overhead.py --quick

For the paper, physical and quarter-car presets (10 Hz / 10 m/s^2 sinusoid, rtol 1e-6 and 1e-8, 5 s and 20 s) it
prints the end-to-end time and the Python overhead per call (``time - result.stats["wall_time_s"]``: validation,
packing, buffers, summary, ledger, result), min and median over ``--calls`` calls after a warm-up call, and the
ratio of scipy's RK45 (``method="reference"``, one call on the first case, same tolerance) to the end-to-end time
in the same run. With ``--batch`` it also times ``run_batch`` on 40 points of the paper model (per point). Not a test:
nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import magspring as ms


def _cases(quick: bool):
    systems = {"paper": ms.PaperModel.from_preset("paper-n52"), "physical": ms.PhysicalModel.from_preset("paper-n52"),
               "quarter-car": ms.QuarterCar.from_preset("medium-car")}
    for name, system in systems.items():
        for duration in ((5.0,) if quick else (5.0, 20.0)):
            for rtol in (1e-6, 1e-8):
                yield name, system, duration, rtol


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=30, help="timed calls per case")
    ap.add_argument("--quick", action="store_true", help="5 s runs only")
    ap.add_argument("--batch", action="store_true", help="also time run_batch per point")
    a = ap.parse_args()
    exc = ms.Sinusoid(frequency=10.0, amplitude=10.0)
    first_done = False
    print("load average (1, 5, 15 min): " + ", ".join(f"{x:.2f}" for x in os.getloadavg()))
    print(f"simulate() per call, {a.calls} calls per case (min / median); overhead = end to end - kernel wall time")
    for name, system, duration, rtol in _cases(a.quick):
        ms.simulate(system, exc, duration, rtol=rtol)  # warm-up: JIT cache load, memo
        total, over = [], []
        for _ in range(a.calls):
            t0 = time.perf_counter()
            res = ms.simulate(system, exc, duration, rtol=rtol)
            t1 = time.perf_counter()
            total.append(t1 - t0)
            over.append(t1 - t0 - res.stats["wall_time_s"])
            del res
        ref = ""
        if not first_done:  # scipy RK45 on the first case only (seconds per call on the physical models)
            first_done = True
            t0 = time.perf_counter()
            ms.simulate(system, exc, duration, rtol=rtol, method="reference")
            t_ref = time.perf_counter() - t0
            ref = f"; scipy RK45 {t_ref * 1e3:.1f} ms (x{t_ref / statistics.median(total):.0f} the median)"
        print(f"{name:12s} {duration:4.0f} s rtol {rtol:g}: end to end {min(total) * 1e3:.3f} ms / "
              f"{statistics.median(total) * 1e3:.3f} ms; python {min(over) * 1e3:.3f} ms / "
              f"{statistics.median(over) * 1e3:.3f} ms{ref}")
    if a.batch:
        from magspring.solve.batch import run_batch

        paper = ms.PaperModel.from_preset("paper-n52")
        points = [(paper, ms.Sinusoid(frequency=2.0 + 0.2 * k, amplitude=5.0)) for k in range(40)]
        run_batch(points, 5.0, rtol=1e-6, workers=1)
        times = []
        for _ in range(5):
            t0 = time.perf_counter()
            run_batch(points, 5.0, rtol=1e-6, workers=1)
            times.append((time.perf_counter() - t0) / len(points))
        t0 = time.perf_counter()
        ms.simulate(paper, points[0][1], 5.0, rtol=1e-6, method="reference", store=False)
        t_ref = time.perf_counter() - t0
        print(f"run_batch 40 paper points, 5 s, rtol 1e-6, 1 worker: per point {min(times) * 1e3:.3f} ms / "
              f"{statistics.median(times) * 1e3:.3f} ms; scipy RK45 one point {t_ref * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
