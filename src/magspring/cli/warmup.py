"""``magspring warmup``: compile (or load from numba's cache) every compiled kernel once, saying which and how long.

A fresh install has an empty JIT cache: its first run compiles the one kernel entry it uses (each integrator is
specialised per model, :mod:`magspring.solve.kernels.entries`; 10-25 s each on 2 cores), and a study that uses
several paths compiles each once. Run ``magspring warmup`` once after installing, e.g. in a container build, so that
no real command pays for it: it runs one tiny case per compiled entry and says which kernels each compiled or loaded
and how long it took; with a warm cache it only loads them (a few seconds). On two or more cores the second half of
the entries (by their rough compile time) compiles in a second process meanwhile
(:func:`magspring.solve.jit.background_compile`), and the paths that use them load them from the cache.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Annotated

import typer

from magspring.cli.app import app
from magspring.cli.common import console, print_json

__all__ = ["PATH_ENTRIES", "WARMUPS", "warmup_cmd"]


def _paper_sine() -> None:
    import magspring as ms

    ms.simulate(ms.PaperModel.from_preset("paper-n52"), ms.Sinusoid(amplitude=10.0, frequency=10.0), 0.05,
                method="dp54")


def _dop853() -> None:
    import magspring as ms

    sine = ms.Sinusoid(amplitude=10.0, frequency=10.0)
    ms.simulate(ms.PaperModel.from_preset("paper-n52"), sine, 0.05, method="dop853")
    ms.simulate(ms.PhysicalModel.from_preset("paper-n52"), sine, 0.05, method="dop853")
    road = ms.Sinusoid(frequency=2.0, displacement=0.01)
    ms.simulate(ms.QuarterCar.from_preset("medium-car", device=None), road, 0.05, method="dop853")
    ms.simulate(ms.QuarterCar.from_preset("medium-car"), road, 0.05, method="dop853")


def _physical_sine() -> None:
    import magspring as ms

    ms.simulate(ms.PhysicalModel.from_preset("paper-n52"), ms.Sinusoid(amplitude=10.0, frequency=10.0), 0.05)


def _paper_noise() -> None:
    import magspring as ms

    ms.simulate(ms.PaperModel.from_preset("paper-n52", radicand_rule="abs"), ms.WhiteNoise(psd=1e-3, band=200.0,
                                                                                          seed=0), 0.05)


def _plain_quarter_car() -> None:
    import magspring as ms

    car = ms.QuarterCar.from_preset("medium-car", device=None)
    ms.simulate(car, ms.Sinusoid(frequency=2.0, displacement=0.01), 0.05, method="dp54")
    ms.simulate(car, ms.Sinusoid(frequency=2.0, displacement=0.01), 0.05, method="rk4")


def _physical_noise() -> None:
    import magspring as ms

    ms.simulate(ms.PhysicalModel.from_preset("paper-n52"), ms.WhiteNoise(psd=1e-3, band=200.0, seed=0), 0.05)


def _quarter_car_sine() -> None:
    import magspring as ms

    ms.simulate(ms.QuarterCar.from_preset("medium-car"), ms.Sinusoid(frequency=2.0, displacement=0.01), 0.05,
                method="dp54")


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
    "paper-noise": ("the paper's 1-DOF model on white noise (fixed-step RK4)", _paper_noise),
    "physical-sine": ("the physical 1-DOF model on a sinusoid (adaptive DP5(4), device tables)", _physical_sine),
    "physical-noise": ("the physical 1-DOF model on white noise (fixed-step RK4, device tables)", _physical_noise),
    "plain-quarter-car": ("the quarter car without device tables (DP5(4) and RK4)", _plain_quarter_car),
    "quarter-car-sine": ("the quarter car on a sinusoid (adaptive DP5(4), device tables)", _quarter_car_sine),
    "dop853": ("the adaptive DOP853 on the paper, physical and quarter-car models (method='auto' picks it for "
               "smooth systems on a sinusoid at rtol <= 1e-6)", _dop853),
    "quarter-car-road": ("the quarter car on a road (RK4, device tables)", _quarter_car_road),
    "full-car-road": ("the full car on two tracks (the body kernels)", _full_car_road),
    "spectral-grid": ("the spectral grid's fixed point and Lyapunov solves", _spectral_grid),
}
"""Each compiled path, with what it covers and a tiny run that compiles it [-]; together they compile every
specialised entry of :data:`magspring.solve.kernels.ENTRIES` and the body and spectral kernels."""

PATH_ENTRIES: dict[str, tuple[str, ...]] = {
    "paper-sine": ("integrate_dp54_1dof_plain",),
    "paper-noise": ("integrate_rk4_1dof_plain",),
    "physical-sine": ("integrate_dp54_1dof",),
    "physical-noise": ("integrate_rk4_1dof",),
    "plain-quarter-car": ("integrate_dp54_2dof_plain", "integrate_rk4_2dof_plain"),
    "quarter-car-sine": ("integrate_dp54_2dof",),
    "dop853": ("integrate_dop853_1dof_plain", "integrate_dop853_1dof", "integrate_dop853_2dof_plain",
               "integrate_dop853_2dof"),
    "quarter-car-road": ("integrate_rk4_2dof",),
    "full-car-road": (),
    "spectral-grid": (),
}
"""The specialised entries each path of :data:`WARMUPS` calls, in order [-] (the second half of them, by their
rough compile time, is compiled in a second process while this one does the first: :func:`_second_process`)."""

_OWN_SECONDS = 35.0
"""Rough compile time of what only this process can compile: the body and spectral kernels [s]."""


def _second_process(pending: list[str]) -> list[str]:
    """The entries of ``pending`` (in path order) a second process compiles: the last ones, until their rough
    compile time (:data:`magspring.solve.jit.COMPILE_SECONDS`) reaches half of the whole."""
    from magspring.solve.jit import COMPILE_SECONDS

    secs = {n: COMPILE_SECONDS.get(n, ("", 15.0))[1] for n in pending}
    half = 0.5 * (sum(secs.values()) + _OWN_SECONDS)
    child: list[str] = []
    for n in reversed(pending):
        if sum(secs[c] for c in child) + secs[n] > half:
            break
        child.insert(0, n)
    return child


def _kernels() -> dict:
    """Every compiled entry a warmup covers, by name (specialised integrators, the body kernel)."""
    from magspring.solve import kernels as K
    from magspring.solve.kernels import body as KB

    return {d.py_func.__name__: d for d in [*K.ENTRIES.values(), KB.integrate_body]}


def _run_paths(rows: list, kernels: dict, json_out: bool) -> None:
    """Run every path of :data:`WARMUPS` in turn, appending a row per path to ``rows``."""
    import warnings

    for key, (what, run) in WARMUPS.items():
        if not json_out:
            console.print(f"compiling or loading: {what} ...")
        before = {n for n, d in kernels.items() if d.overloads}
        t0 = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # tiny runs: their physics warnings are not the point
            run()
        new = sorted(n for n, d in kernels.items() if d.overloads and n not in before)
        compiled = sorted(n for n in new if sum(kernels[n].stats.cache_misses.values()))
        rows.append({"path": key, "covers": what, "seconds": round(time.perf_counter() - t0, 3), "kernels": new,
                     "compiled": compiled})
        if not json_out:
            how = (f"compiled {', '.join(compiled)}" if compiled else
                   f"loaded {', '.join(new)} from the cache" if new else "nothing new")
            console.print(f"    done in {rows[-1]['seconds']:.1f} s ({how})")


@app.command("warmup")
def warmup_cmd(
    json_out: Annotated[bool, typer.Option("--json", help="print one JSON object")] = False,
) -> None:
    """Compile (or load from the cache) every compiled kernel once with a tiny run of each path, and say how long
    each took: run it once after installing so that the first real command does not spend
    12-25 s compiling each integrator it needs."""
    from magspring.cli.info import numba_cache_status
    from magspring.solve.jit import background_compile, compile_pending

    rows = []
    kernels = _kernels()
    preloaded = sorted(n for n, d in kernels.items() if d.overloads)  # already in this process (not listed below)
    order = [n for key in WARMUPS for n in PATH_ENTRIES.get(key, ())]
    pending = [n for n in order if n in kernels and compile_pending([kernels[n]])]
    with background_compile(_second_process(pending)) as bg:
        if bg is not None and not json_out:
            console.print(f"compiling {', '.join(bg.names)} in a second process meanwhile")
        _run_paths(rows, kernels, json_out)
    cache = numba_cache_status()
    total = sum(r["seconds"] for r in rows)
    if json_out:
        print_json({"paths": rows, "total_s": round(total, 3), "numba_cache": cache, "preloaded": preloaded})
        return
    console.print(f"all compiled paths ready in {total:.1f} s; numba cache: {cache.get('cache_dir')} "
                  f"({cache.get('cached_index_files')} kernel index files)")
