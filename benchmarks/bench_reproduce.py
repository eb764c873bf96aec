"""`magspring reproduce` benchmark: the whole paper reproduction, as a user runs it, timed end to end.

Run:  python benchmarks/bench_reproduce.py [--quick-only]

Runs the real command line (``python -m magspring reproduce --out DIR``) in a fresh process, once with ``--quick``
and once in full, into temporary folders, and prints the wall time of each and the time of every study as the
report records it. The JIT cache is warmed first by a ``--quick`` run that is not timed (a cold compile costs
about another minute, once). The issue's targets: full run under 90 s, ``--quick`` under 15 s on a 2-core machine.
Not a test: nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def _run(args: list[str], out: Path) -> float:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "magspring", "reproduce", "--out", str(out), *args], check=True,
                   capture_output=True, text=True)
    return time.perf_counter() - t0


def _study_times(out: Path) -> str:
    """The slowest studies' wall times from the run's ``manifest.json``."""
    man = json.loads((out / "manifest.json").read_text())
    rows = sorted(man["studies"], key=lambda r: -float(r["elapsed_s"]))
    bad = [r["name"] for r in rows if r["status"] == "failed"]
    return (", ".join(f"{r['name']} {float(r['elapsed_s']):.1f} s" for r in rows[:5])
            + (f"; FAILED: {', '.join(bad)}" if bad else ""))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick-only", action="store_true", help="time only the --quick run")
    args = ap.parse_args()
    print(f"{os.cpu_count()} CPUs, load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        _run(["--quick"], tmp / "warm")  # JIT cache and imports warm; not timed
        t = _run(["--quick"], tmp / "quick")
        print(f"magspring reproduce --quick: {t:.1f} s wall (target < 15 s); slowest: {_study_times(tmp / 'quick')}",
              flush=True)
        if not args.quick_only:
            t = _run([], tmp / "full")
            print(f"magspring reproduce (full): {t:.1f} s wall (target < 90 s); slowest: {_study_times(tmp / 'full')}")
    print(f"done, load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
