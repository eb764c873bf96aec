"""``magspring warmup``: compile (or load from numba's cache) every compiled kernel once, saying which and how long.

A fresh install has an empty JIT cache: its first run compiles the kernels it uses, which takes minutes on a small
machine (measured: the first ``magspring simulate`` with an empty cache, 100 s on 2 cores; 3.5 s once cached). Run
``magspring warmup`` once after installing, e.g. in a container build, so that the first real command does not pay
for it; with a warm cache it only loads the kernels (a few seconds).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Annotated

import typer

from magspring.cli.app import app
from magspring.cli.common import console, print_json

__all__ = ["WARMUPS", "warmup_cmd"]


def _paper_sine() -> None:
    import magspring as ms

    ms.simulate(ms.PaperModel.from_preset("paper-n52"), ms.Sinusoid(amplitude=10.0, frequency=10.0), 0.05,
                method="dp54")


def _paper_sine_dop853() -> None:
    import magspring as ms

    ms.simulate(ms.PaperModel.from_preset("paper-n52"), ms.Sinusoid(amplitude=10.0, frequency=10.0), 0.05,
                method="dop853")


def _physical_noise() -> None:
    import magspring as ms

    ms.simulate(ms.PhysicalModel.from_preset("paper-n52"), ms.WhiteNoise(psd=1e-3, band=200.0, seed=0), 0.05)


def _quarter_car_road() -> None:
    import magspring as ms

    prof = ms.roads.iso8608_profile("C", length=20.0, dx=0.05, seed=0)
    ms.simulate(ms.QuarterCar.from_preset("medium-car"), prof.at_speed(10.0, unit="m/s"), 0.2)


def _full_car_road() -> None:
    from magspring import roads
    from magspring.solve.body import simulate_body
    from magspring.vehicle.corners import vehicle_body
    from magspring.vehicle.vehicles import get_vehicle

    car = vehicle_body(get_vehicle("compact-ev"), "full-car")
    left, right = (t.at_speed(10.0, unit="m/s") for t in roads.two_track_profiles("C", length=30.0, dx=0.05,
                                                                                    track_width=1.5, seed=0))
    simulate_body(car, [left, right, left, right], 0.2)  # corners: front-left, front-right, rear-left, rear-right


def _spectral_grid() -> None:
    import magspring as ms
    from magspring.spectral import quarter_car_grid

    quarter_car_grid(ms.QuarterCar.from_preset("medium-car"), gd0=1e-6, speed=10.0)


WARMUPS: dict[str, tuple[str, Callable[[], None]]] = {
    "paper-sine": ("the paper's 1-DOF model on a sinusoid (adaptive DP5(4))", _paper_sine),
    "paper-sine-dop853": ("the paper's 1-DOF model on a sinusoid (adaptive DOP853, method='auto' at rtol <= 1e-6)",
                          _paper_sine_dop853),
    "physical-noise": ("the physical 1-DOF model on white noise (fixed-step RK4)", _physical_noise),
    "quarter-car-road": ("the quarter car on a road (RK4, device tables)", _quarter_car_road),
    "full-car-road": ("the full car on two tracks (the body kernels)", _full_car_road),
    "spectral-grid": ("the spectral grid's fixed point and Lyapunov solves", _spectral_grid),
}
"""Each compiled path, with what it covers and a tiny run that compiles it [-]."""


@app.command("warmup")
def warmup_cmd(
    json_out: Annotated[bool, typer.Option("--json", help="print one JSON object")] = False,
) -> None:
    """Compile (or load from the cache) every compiled kernel once with a tiny run of each path, and say how long
    each took: run it once after installing so that the first real command does not spend minutes compiling."""
    import warnings

    from magspring.cli.info import numba_cache_status

    rows = []
    for key, (what, run) in WARMUPS.items():
        if not json_out:
            console.print(f"compiling or loading: {what} ...")
        t0 = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # tiny runs: their physics warnings are not the point
            run()
        rows.append({"path": key, "covers": what, "seconds": round(time.perf_counter() - t0, 3)})
        if not json_out:
            console.print(f"    done in {rows[-1]['seconds']:.1f} s")
    cache = numba_cache_status()
    total = sum(r["seconds"] for r in rows)
    if json_out:
        print_json({"paths": rows, "total_s": round(total, 3), "numba_cache": cache})
        return
    console.print(f"all compiled paths ready in {total:.1f} s; numba cache: {cache.get('cache_dir')} "
                  f"({cache.get('cached_index_files')} kernel index files)")
