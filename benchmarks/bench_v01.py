"""The v0.1 set of `magspring reproduce` studies at their v0.1 sizes, warm, in one process; and what came since.

Run:  python benchmarks/bench_v01.py [--rounds N]
      python benchmarks/bench_v01.py --baseline OLD/src [--pairs K] [--rounds N]

``--baseline`` times the v0.1 set of another source tree (e.g. ``git archive <commit> src | tar -x -C OLD``) against
this one, alternately in fresh processes, ``--pairs`` times: the host's speed can drift by tens of percent within
an hour, so a ratio measured in the same minutes says more than a total measured alone.

Issue 21's target: the studies v0.1 reproduced (Figs. 3, 5-13, Table 3 and the Table 3 forensics at its v0.1 size,
one combination: the paper's readings, Eq. 9 damping, the road's own features, the paper's eleven speeds) take at
most 10 s warm on 2 cores. Each study runs once untimed (the JIT cache, imports), then ``--rounds`` times; the
script prints each study's min and median wall time, their total, and the studies added since v0.1 (sensitivity,
device, spectral, pays) and the forensics grid of today's full run, which the full reproduction also pays for.
The studies return data only: no figures or report are drawn here (``benchmarks/bench_reproduce.py`` times the
command as a user runs it). Not a test: nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
import warnings

from magspring.studies.paper import STUDIES

V01 = ("fig3", "fig5", "fig6", "fig7", "fig8", "fig9", "fig10", "table3", "fig13", "forensics")
"""The studies of v0.1's reproduction (Figs. 11 and 12 are drawn by fig10's and table3's)."""
ADDED = ("sensitivity", "device", "spectral", "pays")
"""Studies added since v0.1."""
V01_FORENSICS: dict = {}
"""The forensics at its v0.1 size: :func:`magspring.studies.forensics.table3_forensics`'s own defaults (one
combination), not the full run's grid."""


def _time(name: str, kwargs: dict, rounds: int) -> tuple[float, float, float]:
    """Min and median wall time [s] of ``rounds`` runs, and the process CPU time of the fastest [s]."""
    spec = STUDIES[name]
    ts, cpu = [], []
    for _ in range(rounds):
        t0, c0 = time.perf_counter(), time.process_time()
        spec.func(**kwargs)
        ts.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return min(ts), statistics.median(ts), cpu[ts.index(min(ts))]


def _v01_only(rounds: int) -> dict[str, float]:
    """Min wall time [s] of each v0.1 study over ``rounds`` rounds, after one untimed run of each."""
    jobs = [(n, V01_FORENSICS if n == "forensics" else dict(STUDIES[n].full)) for n in V01]
    for n, kw in jobs:
        STUDIES[n].func(**kw)
    return {n: _time(n, kw, rounds)[0] for n, kw in jobs}


def _ab(baseline: str, pairs: int, rounds: int) -> None:
    """The v0.1 set of the source tree ``baseline`` against this one's, alternately in fresh processes."""
    import magspring

    here = os.path.dirname(os.path.dirname(os.path.abspath(magspring.__file__)))
    base = os.path.abspath(baseline)
    if not os.path.isfile(os.path.join(base, "magspring", "__init__.py")):
        raise SystemExit(f"--baseline {baseline!r}: no magspring package there; give the 'src' folder of a tree")

    def child(src: str) -> dict[str, float]:
        env = {**os.environ, "PYTHONPATH": src}
        out = subprocess.run([sys.executable, os.path.abspath(__file__), "--child", "--rounds", str(rounds)],
                             env=env, capture_output=True, text=True, check=True).stdout
        return json.loads(out.strip().splitlines()[-1])

    print(f"v0.1 set, baseline {base} against {here}, {pairs} pair(s) of fresh processes, {rounds} round(s) each")
    ratios = []
    for k in range(pairs):
        old, new = child(base), child(here)
        ratios.append(sum(new.values()) / sum(old.values()))
        dear = " ".join(f"{n} {old[n]:.2f}->{new[n]:.2f}" for n in V01 if old[n] > 0.2)
        print(f"  pair {k + 1}: baseline {sum(old.values()):6.2f} s, this tree {sum(new.values()):6.2f} s, ratio "
              f"{ratios[-1]:.3f} ({dear})")
    print(f"  ratio this / baseline: min {min(ratios):.3f}, median {statistics.median(ratios):.3f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=3, help="timed rounds per study (after one untimed)")
    ap.add_argument("--baseline", help="the 'src' folder of another tree: time its v0.1 set against this one's")
    ap.add_argument("--pairs", type=int, default=2, help="with --baseline: alternating pairs of runs")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    a = ap.parse_args()
    warnings.simplefilter("ignore")
    if a.child:
        print(json.dumps(_v01_only(a.rounds)))
        return
    if a.baseline:
        _ab(a.baseline, a.pairs, a.rounds)
        return
    print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}; {os.cpu_count()} CPUs")
    jobs = [(n, V01_FORENSICS if n == "forensics" else dict(STUDIES[n].full)) for n in V01]
    jobs_added = [(n, dict(STUDIES[n].full)) for n in ADDED] + [("forensics", dict(STUDIES["forensics"].full))]
    for n, kw in jobs + jobs_added:  # warm: compile or load every kernel, import every module
        STUDIES[n].func(**kw)
    total_min = total_med = 0.0
    print("v0.1 studies at their v0.1 sizes (warm):")
    for n, kw in jobs:
        mn, md, cpu = _time(n, kw, a.rounds)
        total_min += mn
        total_med += md
        # CPU / wall: how many cores the study kept busy (near 2 on an idle 2-core machine for a parallel study;
        # lower under load from other processes, or where the study runs serial Python)
        print(f"  {n:12s} min {mn:6.2f} s  median {md:6.2f} s  (CPU {cpu:6.2f} s, {cpu / max(mn, 1e-9):4.2f} cores)")
    print(f"  total        min {total_min:6.2f} s  median {total_med:6.2f} s   (target: <= 10 s on 2 cores)")
    print("since v0.1 (the full reproduction runs these too):")
    for n, kw in jobs_added:
        mn, _md, cpu = _time(n, kw, 1)
        label = "forensics, today's full grid" if n == "forensics" else n
        print(f"  {label:30s} {mn:6.2f} s  (CPU {cpu:6.2f} s, {cpu / max(mn, 1e-9):4.2f} cores)")
    print(f"done, load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
