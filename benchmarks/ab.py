"""A/B timing of one benchmark script on two source trees, interleaved, min of N runs per printed time.

Run:  python benchmarks/ab.py --base /path/to/old/checkout [--runs 5] bench_engine.py --quick

For a refactor that must not change performance (issue 15: "each benchmark's min of 5 runs within 5 % of the same
benchmark run before the change on the same machine, one right after the other"). Each run executes
``<tree>/benchmarks/<script> [args]`` in a fresh process with ``PYTHONPATH=<tree>/src``, base and new alternating
in ABBA order, so that drift of the machine (thermal, other load) falls on both. Every time the script prints
(``12.3 ms``, ``0.456 s``) is collected by its position; the report gives, per printed time, the min over the runs
of each tree and the ratio new/base, and flags ratios over ``--limit``. The first run of each tree is a warm-up
(JIT cache) and is not counted. Times printed by the scipy baselines are listed too: their ratio shows the noise
floor. Not a test: nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
from pathlib import Path

_TIME = re.compile(r"(?<![\w.])(\d+(?:\.\d+)?(?:e[+-]?\d+)?)\s*(ms|s)\b")


def _times(out: str) -> list[tuple[str, float]]:
    """(label, seconds) for every time printed, the label being its line with the numbers blanked."""
    found = []
    for line in out.splitlines():
        label = re.sub(r"\d+(?:\.\d+)?(?:e[+-]?\d+)?", "#", line.strip())[:110]
        for k, m in enumerate(_TIME.finditer(line)):
            value = float(m.group(1)) * (1e-3 if m.group(2) == "ms" else 1.0)
            found.append((f"{label} [{k}]", value))
    return found


def _run(tree: Path, script: str, args: list[str]) -> list[tuple[str, float]]:
    env = dict(os.environ, PYTHONPATH=str(tree / "src"), MPLBACKEND="Agg")
    proc = subprocess.run([sys.executable, str(tree / "benchmarks" / script), *args], env=env, capture_output=True,
                          text=True, cwd=tree)
    if proc.returncode:
        raise SystemExit(f"{script} failed in {tree}:\n{proc.stdout[-2000:]}\n{proc.stderr[-3000:]}")
    return _times(proc.stdout)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", required=True, type=Path, help="checkout of the revision before the change")
    ap.add_argument("--new", type=Path, default=Path(__file__).resolve().parents[1], help="checkout after (this one)")
    ap.add_argument("--runs", type=int, default=5, help="counted runs per tree (after one warm-up each)")
    ap.add_argument("--limit", type=float, default=1.05, help="flag new/base ratios above this")
    ap.add_argument("script", help="benchmark file name, e.g. bench_engine.py")
    ap.add_argument("args", nargs=argparse.REMAINDER, help="arguments for the benchmark")
    a = ap.parse_args()
    trees = {"base": a.base.resolve(), "new": a.new.resolve()}
    for tree in trees.values():
        _run(tree, a.script, a.args)  # warm-up: JIT cache, file cache
    runs: dict[str, list[list[tuple[str, float]]]] = {"base": [], "new": []}
    for i in range(a.runs):
        order = list(trees.items()) if i % 2 == 0 else list(trees.items())[::-1]  # ABBA: neither always goes first
        for name, tree in order:
            runs[name].append(_run(tree, a.script, a.args))
        print(f"  run {i + 1}/{a.runs} done", file=sys.stderr, flush=True)
    n = min(len(r) for rs in runs.values() for r in rs)
    if any(len(r) != n for rs in runs.values() for r in rs):
        print(f"warning: the runs printed different numbers of times; comparing the first {n}")
    worst = 0.0
    print(f"{a.script} {' '.join(a.args)}: min of {a.runs} runs, base {trees['base']} vs new {trees['new']}")
    for k in range(n):
        label = runs["new"][0][k][0]
        b = min(r[k][1] for r in runs["base"])
        m = min(r[k][1] for r in runs["new"])
        ratio = m / b if b > 0 else float("nan")
        flag = "  <-- slower" if ratio > a.limit else ""
        worst = max(worst, ratio) if b > 0 else worst
        print(f"  {b * 1e3:10.2f} ms -> {m * 1e3:10.2f} ms  x{ratio:5.3f}  {label}{flag}")
    print(f"worst ratio new/base: {worst:.3f} (limit {a.limit})")


if __name__ == "__main__":
    main()
