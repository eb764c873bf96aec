"""Output-sampling cost: what one output sample costs with the full summary and with ``summary="power"``.

Run:  python benchmarks/bench_output.py [--rounds 7]

The paper model (Eq. 10), 20 s of a 10 Hz / 10 m/s^2 sinusoid at rtol 1e-6, for DOP853 and DP5(4), with and
without stored trajectories. The cost of one output sample is the difference of the kernel's time at 500 Hz and at
1 Hz output (the step sequence does not depend on the output rate) divided by the difference of the sample counts.
The contenders are timed interleaved in the same rounds (min and median); scipy's RK45 (the baseline) is timed once
on the same run, for the ratio. Not a test: nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import os
import statistics as st
import time

import magspring as ms


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=7)
    args = ap.parse_args()
    print(f"load average {os.getloadavg()[0]:.2f} (2 cores: above ~1 the timings are noisy)")
    sysm = ms.PaperModel.from_preset("paper-n52", radicand_rule="abs")
    exc = ms.Sinusoid(frequency=10.0, amplitude=10.0)
    t0 = time.perf_counter()
    ms.simulate(sysm, exc, 20.0, rtol=1e-6, method="reference", output_rate=500.0, store=False)
    t_scipy = time.perf_counter() - t0
    print(f"scipy RK45 (reference path), 20 s, store=False: {t_scipy:.3f} s")
    for method in ("dop853", "dp54"):
        for store in (True, False):
            cases = {"full": {}, "power": {"summary": "power"}}
            rec = {k: {"kernel": [], "simulate": [], "ns": []} for k in cases}
            for kw in cases.values():
                ms.simulate(sysm, exc, 1.0, rtol=1e-6, method=method, store=store, **kw)  # compile / load
            for _ in range(args.rounds):
                for name, kw in cases.items():
                    t0 = time.perf_counter()
                    a = ms.simulate(sysm, exc, 20.0, rtol=1e-6, method=method, output_rate=500.0, store=store, **kw)
                    e = time.perf_counter() - t0
                    b = ms.simulate(sysm, exc, 20.0, rtol=1e-6, method=method, output_rate=1.0, store=store, **kw)
                    ka, kb = a.stats["wall_time_s"], b.stats["wall_time_s"]
                    n = a.summary["samples_averaged"] - b.summary["samples_averaged"]
                    rec[name]["kernel"].append(ka)
                    rec[name]["simulate"].append(e)
                    rec[name]["ns"].append((ka - kb) / n * 1e9)
            for name, r in rec.items():
                print(f"{method:6s} store={store!s:5s} summary={name:5s}: kernel {min(r['kernel']) * 1e3:6.3f} / "
                      f"{st.median(r['kernel']) * 1e3:6.3f} ms (min / median), simulate "
                      f"{st.median(r['simulate']) * 1e3:6.3f} ms -> {t_scipy / st.median(r['simulate']):5.0f}x "
                      f"scipy; {st.median(r['ns']):4.0f} ns per output sample", flush=True)


if __name__ == "__main__":
    main()
