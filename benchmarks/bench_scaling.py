"""Sweeps scale with cores (issue 21 point 6): the Fig. 5 grid on 1 and 2 threads, interleaved, in the same run.

Run:  python benchmarks/bench_scaling.py [--n 50] [--rounds 5] [--only batch,sweep] [--ab main]

1. batch: ``magspring.solve.batch.run_batch`` on the 50 x 50 points of examples/fig5-grid.toml (built once), with
   ``workers=1`` and ``workers=2`` (threads of one process: the compiled loops release the GIL);
2. sweep: ``magspring.studies.sweep.run_sweep`` (what ``magspring sweep`` runs: building the points, the batches and
   the dataset), ``workers=1`` and ``workers=2``.

Each round runs every variant once, in turn (>= 5 rounds, min and median). Printed: wall times, the speed-up
t(1 thread) / t(2 threads) (the target is >= 1.8 on an idle 2-core machine), the process CPU time of each variant
(if the 2-thread CPU time is close to the 1-thread one, the work itself did not grow and a low speed-up is the
machine's load), a control (a compiled GIL-free loop on 1 and 2 threads, in the same rounds: how much parallelism
the machine gave at that moment) and the load average (``os.getloadavg``) before and after. The threaded results
are checked to be identical to the 1-thread ones before anything is timed. Not a test: nothing asserts a time.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import subprocess
import sys
import threading
import time
import types
from dataclasses import replace
from pathlib import Path

import numpy as np
from numba import njit

import magspring as ms
from magspring.solve.batch import run_batch
from magspring.studies.sweep import SweepSpec, run_sweep
from magspring.studies.sweep import build as S

ROOT = Path(__file__).resolve().parents[1]


def _load() -> str:
    try:
        return "load average {:.2f} {:.2f} {:.2f}".format(*os.getloadavg())
    except OSError:
        return "load average n/a"


def grid_spec(n: int) -> SweepSpec:
    spec = SweepSpec.from_toml(ROOT / "examples" / "fig5-grid.toml", validate=False)
    return replace(spec, parameters=tuple(replace(p, num=n) for p in spec.parameters))


def _interleaved(variants: dict, rounds: int) -> dict:
    """Wall and process-CPU times [s] of each variant over ``rounds`` interleaved rounds (after one warm call)."""
    for fn in variants.values():
        fn()
    wall: dict = {k: [] for k in variants}
    cpu: dict = {k: [] for k in variants}
    for _ in range(rounds):
        for k, fn in variants.items():
            t, c = time.perf_counter(), time.process_time()
            fn()
            wall[k].append(time.perf_counter() - t)
            cpu[k].append(time.process_time() - c)
    return {k: (min(wall[k]), statistics.median(wall[k]), min(cpu[k])) for k in variants}


@njit(nogil=True, cache=True)
def _spin(n):
    a = 0.0
    for i in range(n):
        a += math.sqrt(i + 1.0)
    return a


def _control(seconds: float = 0.5):
    """The machine's parallelism now: a compiled GIL-free loop of ``seconds`` on 1 thread, or two on 2 threads (the
    2-thread variant does twice the work; its "speed-up" is 2 x t1 / t2, 2.0 on an idle 2-core machine)."""
    _spin(10)
    t = time.perf_counter()
    _spin(10_000_000)
    n = int(10_000_000 * seconds / (time.perf_counter() - t))

    def run(w):
        th = [threading.Thread(target=_spin, args=(n,)) for _ in range(w)]
        for x in th:
            x.start()
        for x in th:
            x.join()

    return run


def _report(label: str, times: dict) -> None:
    (w1, m1, c1), (w2, m2, c2) = times[1], times[2]
    print(f"  {label}: 1 thread min {w1:.3f} s (median {m1:.3f}, CPU {c1:.3f} s); 2 threads min {w2:.3f} s "
          f"(median {m2:.3f}, CPU {c2:.3f} s); speed-up {w1 / w2:.2f}x at the min, {m1 / m2:.2f}x at the median; "
          f"CPU 2 threads / 1 thread {c2 / c1:.2f}")


def batch(n: int, rounds: int, ref: str | None) -> None:
    spec = grid_spec(n)
    b = S._builder(spec)
    pts = [b.build(b.r.values_of(i)) for i in range(spec.n_points)]
    o = pts[0].options
    pairs = [(p.system, p.excitation) for p in pts]
    kw = {"method": o.method, "rtol": o.rtol, "output_rate": o.output_rate, "settle": o.settle}
    one = run_batch(pairs, o.duration, workers=1, **kw)
    two = run_batch(pairs, o.duration, workers=2, **kw)
    same = all(a.status == b.status and repr(a.summary) == repr(b.summary) for a, b in zip(one, two, strict=True))
    print(f"  {n}x{n} points ({o.method}, rtol {o.rtol:g}, {o.duration:g} s each); 2-thread results identical to "
          f"1-thread: {same}; {_load()}")
    variants = {w: (lambda w=w: run_batch(pairs, o.duration, workers=w, **kw)) for w in (1, 2)}
    ctl = _control()
    variants.update({("control", w): (lambda w=w: ctl(w)) for w in (1, 2)})
    old = _batch_of(ref) if ref else None
    _amdahl("run_batch", run_batch, pairs, o.duration, kw)
    if old is not None:
        _amdahl(f"run_batch of {ref}", old, pairs, o.duration, kw)
    if old is not None:
        variants.update({(ref, w): (lambda w=w: old(pairs, o.duration, workers=w, **kw)) for w in (1, 2)})
    times = _interleaved(variants, rounds)
    _report("run_batch", times)
    c1, c2 = times[("control", 1)][0], times[("control", 2)][0]
    w1, w2 = times[1][0], times[2][0]
    print(f"  control (a compiled GIL-free loop, twice the work on 2 threads): 2 threads did {2 * c1 / c2:.2f}x the "
          f"work per second of 1 thread, in the same rounds; run_batch's speed-up over the control's "
          f"{(w1 / w2) / (2 * c1 / c2) * 2:.2f} / 2 (2.0 = as parallel as the machine allowed)")
    if old is not None:
        _report(f"run_batch of {ref}", {w: times[(ref, w)] for w in (1, 2)})


def _amdahl(label: str, fn, pairs, duration: float, kw: dict) -> None:
    """The serial share of a 1-thread run in CPU time (robust to other processes): the CPU time of the calling
    thread (which prepares the points and waits for the pool; in main's run_batch it also assembles every result
    afterwards) over the process's; the threads of the pool run everything else."""
    c, m = time.process_time(), time.thread_time()
    fn(pairs, duration, workers=1, **kw)
    serial, total = time.thread_time() - m, time.process_time() - c
    share = serial / total
    print(f"  {label}: serial share (CPU of the calling thread) {serial:.3f} s of {total:.3f} s = {share:.1%}; "
          f"Amdahl bound for 2 threads on an idle machine {1.0 / (share + (1.0 - share) / 2.0):.2f}x")


def _batch_of(ref: str):
    """``run_batch`` of another git revision's solve/batch.py (for an A/B in the same process), or None."""
    try:
        src = subprocess.run(["git", "-C", str(ROOT), "show", f"{ref}:src/magspring/solve/batch.py"],
                             capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError) as exc:
        print(f"  [no solve/batch.py at {ref!r}: {exc}; A/B skipped]")
        return None
    mod = types.ModuleType(f"_batch_{ref}")
    sys.modules[mod.__name__] = mod
    exec(compile(src, f"{ref}:src/magspring/solve/batch.py", "exec"), mod.__dict__)
    return mod.run_batch


def sweep(n: int, rounds: int) -> None:
    spec = grid_spec(n)
    spec.validate()
    one = run_sweep(spec, progress=False, workers=1)
    two = run_sweep(spec, progress=False, workers=2)
    same = all(np.array_equal(one[v].values, two[v].values, equal_nan=one[v].dtype.kind == "f")
               for v in one.data_vars)
    print(f"  run_sweep (magspring sweep) of the same grid; 2-thread dataset identical to 1-thread: {same}; "
          f"{_load()}")
    times = _interleaved({w: (lambda w=w: run_sweep(spec, progress=False, workers=w)) for w in (1, 2)}, rounds)
    _report("run_sweep", times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=50, help="grid points per axis")
    ap.add_argument("--rounds", type=int, default=5, help="interleaved rounds (>= 5 for a report)")
    ap.add_argument("--only", default="batch,sweep", help="comma-separated sections: batch, sweep")
    ap.add_argument("--ab", default="", help="also time run_batch of this git revision (e.g. main), interleaved")
    args = ap.parse_args()
    only = set(args.only.split(","))
    print(f"magspring {ms.__version__}, {os.cpu_count()} CPUs, {_load()}")
    if "batch" in only:
        print("1. run_batch, Fig. 5 grid")
        batch(args.n, args.rounds, args.ab or None)
    if "sweep" in only:
        print("2. run_sweep, Fig. 5 grid")
        sweep(args.n, args.rounds)
    print(f"done, {_load()}")


if __name__ == "__main__":
    main()
