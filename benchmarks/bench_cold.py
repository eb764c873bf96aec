"""Cold start: the first run of a fresh install (empty numba cache), what it compiles and how long it takes.

Run:  python benchmarks/bench_cold.py [--only readme,quarter-car]

Each case runs in a new process with an empty ``NUMBA_CACHE_DIR``: wall and CPU time of the whole process, and the
compile time of each kernel it compiled (numba's ``numba:compile`` events, outermost kernels only; nested ones are
inside their caller's time). The baseline in the same run is scipy's RK45 (``method="reference"``) on the same
system and excitation in a fresh process, also with an empty cache (scipy integrates; the generic compiled
observables evaluate its samples, so it compiles those). Not a test: nothing here asserts a time (issue 21's
target: the first ``magspring simulate`` within 15 s on 2 cores, compilation included).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

CASES = {
    "readme": ("ms.PhysicalModel.from_preset('paper-n52')", "ms.Sinusoid(frequency=10.0, amplitude=10.0)", 20.0),
    "paper": ("ms.PaperModel.from_preset('paper-n52', radicand_rule='abs')",
              "ms.Sinusoid(frequency=10.0, amplitude=10.0)", 20.0),
    "quarter-car": ("ms.QuarterCar.from_preset('medium-car')",
                    "ms.roads.iso8608_profile('C', length=600.0, dx=0.05, seed=1).at_speed(100 / 3.6)", 20.0),
}

CHILD = """
import json, sys, time, warnings
warnings.simplefilter("ignore")
t0 = time.perf_counter(); c0 = time.process_time()
from numba.core import event as ev
done = []
class L(ev.Listener):
    depth = 0
    def on_start(self, e):
        self.depth += 1; e.data["t0"] = time.perf_counter()
    def on_end(self, e):
        self.depth -= 1
        if self.depth == 0:
            done.append((e.data["dispatcher"].py_func.__name__, time.perf_counter() - e.data["t0"]))
ev.register("numba:compile", L())
import magspring as ms
r = ms.simulate({system}, {excitation}, {duration}, method={method!r})
assert r.status == "ok", r.message
print(json.dumps({{"wall": time.perf_counter() - t0, "cpu": time.process_time() - c0, "kernels": done}}))
"""


def run(case: str, method: str) -> dict:
    system, excitation, duration = CASES[case]
    code = CHILD.format(system=system, excitation=excitation, duration=duration, method=method)
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        t0 = time.perf_counter()
        out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
        res = json.loads(out.stdout.strip().splitlines()[-1])
        res["process_wall"] = time.perf_counter() - t0
    return res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", default=",".join(CASES), help="comma-separated cases: " + ", ".join(CASES))
    args = ap.parse_args()
    for case in args.only.split(","):
        ref = run(case, "reference")
        new = run(case, "auto")
        top = ", ".join(f"{n} {s:.1f} s" for n, s in sorted(new["kernels"], key=lambda k: -k[1])[:4])
        print(f"{case:12s} first simulate, empty cache: {new['process_wall']:6.1f} s wall ({new['cpu']:.1f} s CPU in "
              f"the run); scipy RK45 in a fresh process {ref['process_wall']:6.1f} s -> ratio "
              f"{new['process_wall'] / ref['process_wall']:.2f}; compiled: {top}", flush=True)


if __name__ == "__main__":
    main()
