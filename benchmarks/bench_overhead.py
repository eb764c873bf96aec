"""Python overhead of one ``simulate()`` call (issue 21): end to end minus the compiled kernel's own wall time.

Run:  python benchmarks/bench_overhead.py [--calls 30] [--quick]
A/B:  python benchmarks/ab.py --base /path/to/old/checkout bench_overhead.py --quick

For the paper, physical and quarter-car presets (10 Hz / 10 m/s^2 sinusoid, rtol 1e-6 and 1e-8, 5 s and 20 s) it
prints the end-to-end time and the Python overhead per call (``time - result.stats["wall_time_s"]``: validation,
packing, buffers, summary, ledger, result), min and median over ``--calls`` calls after a warm-up call, and the
ratio of scipy's RK45 (``method="reference"``, one call on the first case, same tolerance) to the end-to-end time
in the same run. With ``--batch`` it also times ``run_batch`` on 40 points of the paper model (per point). Not a test:
nothing here asserts a time.

``--issue`` times the issue's own case instead (paper and physical presets, 5 s at 10 Hz / 10 m/s^2, rtol 1e-6,
``method="auto"``, ``summary="power"``, ``signals=("gap", "velocity")``; 300 calls by default) and ``--build-result``
the result assembly per point of a batch: ``run_batch`` on a 400-point grid like Fig. 5's (paper and physical
models of ``studies.paper_lab``, 20 frequencies 0.1-10 Hz x 10 amplitudes 0.1-100 m/s^2, 20 s, settle 5 s, rtol
1e-6) once, recording each point's ``build_result`` arguments, then ``build_result`` on all 400 again, per point.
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
    ap.add_argument("--issue", action="store_true", help="the issue's case: summary='power', signals=(gap, velocity)")
    ap.add_argument("--build-result", action="store_true", help="build_result per point of a 400-point batch")
    a = ap.parse_args()
    exc = ms.Sinusoid(frequency=10.0, amplitude=10.0)
    if a.issue or a.build_result:
        if a.issue:
            _issue_case(exc, a.calls if a.calls != 30 else 300)
        if a.build_result:
            _build_result_per_point()
        return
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


def _issue_case(exc, calls: int) -> None:
    """Issue 21's case: end to end, kernel and Python overhead per call, and scipy RK45 once for the ratio."""
    kw = {"method": "auto", "rtol": 1e-6, "summary": "power", "signals": ("gap", "velocity")}
    print("load average (1, 5, 15 min): " + ", ".join(f"{x:.2f}" for x in os.getloadavg()))
    print(f"simulate() 5 s, 10 Hz / 10 m/s^2, {kw}: {calls} calls (min / median)")
    for name, system in (("paper", ms.PaperModel.from_preset("paper-n52")),
                         ("physical", ms.PhysicalModel.from_preset("paper-n52"))):
        res = ms.simulate(system, exc, 5.0, **kw)  # warm-up: JIT cache load, memo
        total, kern = [], []
        for _ in range(calls):
            t0 = time.perf_counter()
            res = ms.simulate(system, exc, 5.0, **kw)
            total.append(time.perf_counter() - t0)
            kern.append(res.stats["wall_time_s"])
        over = [t - k for t, k in zip(total, kern, strict=True)]
        t0 = time.perf_counter()
        ms.simulate(system, exc, 5.0, rtol=1e-6, method="reference", summary="power", signals=("gap", "velocity"))
        t_ref = time.perf_counter() - t0
        print(f"{name:9s} ({res.method}): end to end {min(total) * 1e3:.3f} ms / "
              f"{statistics.median(total) * 1e3:.3f} ms; kernel {min(kern) * 1e3:.3f} ms / "
              f"{statistics.median(kern) * 1e3:.3f} ms; python "
              f"{min(over) * 1e3:.4f} ms / {statistics.median(over) * 1e3:.4f} ms; scipy RK45 {t_ref * 1e3:.1f} ms "
              f"(x{t_ref / statistics.median(total):.0f} the median)")


def _build_result_per_point(passes: int = 10) -> None:
    """build_result per point of a 400-point Fig. 5-like batch (its arguments recorded from one run_batch)."""
    import numpy as np

    from magspring.solve import batch
    from magspring.studies.paper_lab import paper_model, physical_model

    fs, amps = np.geomspace(0.1, 10.0, 20), np.geomspace(0.1, 100.0, 10)
    points = [(m, ms.Sinusoid(frequency=float(f), amplitude=float(x))) for m in (paper_model(), physical_model())
              for f in fs for x in amps]
    recorded = []
    original = batch.build_result

    def record(*args, **kw):
        recorded.append((args, kw))
        return original(*args, **kw)

    batch.build_result = record
    try:
        t0 = time.perf_counter()
        batch.run_batch(points, 20.0, settle=5.0, rtol=1e-6, workers=2)
        wall = time.perf_counter() - t0
    finally:
        batch.build_result = original
    per = []
    for _ in range(passes):
        t0 = time.perf_counter()
        for args, kw in recorded:
            original(*args, **kw)
        per.append((time.perf_counter() - t0) / len(recorded))
    t0 = time.perf_counter()
    ms.simulate(points[0][0], points[0][1], 20.0, settle=5.0, rtol=1e-6, method="reference", store=False)
    t_ref = time.perf_counter() - t0
    print(f"build_result per point of a {len(recorded)}-point batch (20 s, rtol 1e-6; run_batch {wall:.3f} s on 2 "
          f"workers), {passes} passes: {min(per) * 1e6:.1f} us / {statistics.median(per) * 1e6:.1f} us (min / median);"
          f" scipy RK45 one point {t_ref * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
