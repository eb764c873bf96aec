"""Executors: one chunk of points through the batch engine, and the chunks over local threads or a Dask cluster.

:func:`run_chunk` is the task of every executor: a top-level function of plain data (the study as tables, a chunk
id, point indices), so it pickles to Dask workers; each point records its own status. The local executor keeps a
bounded number of chunks in flight on a thread pool (the compiled kernels release the GIL); the Dask executor
warms every worker once and maps the chunks with ``client.map``. :func:`run_points_on_dask` runs arbitrary
(system, excitation) points the same way (the paper studies' scheduler option).
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import time
from collections import OrderedDict
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from magspring.errors import InputError, PhysicsError, SolverError
from magspring.studies.sweep.build import _BUILDERS_LOCK, _builder, _Point
from magspring.studies.sweep.metrics import DERIVED_METRICS, STRING_METRICS
from magspring.studies.sweep.spec import _MAX_CHUNK, SweepSpec

__all__ = ["CONNECT_TIMEOUT_S", "run_chunk", "run_points_on_dask"]

CONNECT_TIMEOUT_S = 10.0
"""How long to try reaching a Dask scheduler address [s]."""

_SPECS: OrderedDict[str, SweepSpec] = OrderedDict()


def _spec_from_payload(spec_data: Mapping[str, Any] | str, base_dir: str | None) -> SweepSpec:
    text = spec_data if isinstance(spec_data, str) else json.dumps(spec_data, sort_keys=True, default=str)
    key = hashlib.sha256(f"{base_dir}\0{text}".encode()).hexdigest()
    with _BUILDERS_LOCK:
        hit = _SPECS.get(key)
    if hit is not None:
        return hit
    if isinstance(spec_data, str):
        try:
            import tomllib
        except ModuleNotFoundError:  # Python 3.10
            import tomli as tomllib  # type: ignore[no-redef]
        data = tomllib.loads(spec_data)
    else:
        data = spec_data
    spec = SweepSpec.from_dict(data, base_dir=base_dir, validate=False)
    with _BUILDERS_LOCK:
        _SPECS[key] = spec
        while len(_SPECS) > 8:
            _SPECS.popitem(last=False)
    return spec


# ------------------------------------------------------------------------------------------------------------------
# running one chunk (the Dask task; plain data in, plain data out)
# ------------------------------------------------------------------------------------------------------------------
def run_chunk(spec_data: Mapping[str, Any] | str, chunk_id: int, indices: Sequence[int] | np.ndarray,
              base_dir: str | None = None) -> dict[str, Any]:
    """Run the points of one chunk and return their metrics as plain data (the task of every executor).

    Parameters
    ----------
    spec_data : mapping or str
        The study as tables (:meth:`SweepSpec.to_dict`) or TOML text [-].
    chunk_id : int
        Chunk id (recorded) [-].
    indices : sequence of int
        Point indices of the chunk [-].
    base_dir : str, optional
        Folder relative file names are resolved against [-].

    Returns
    -------
    dict
        ``chunk_id``, ``spec_hash``, ``points`` (int64 array), ``floats`` (metric -> float64 array, NaN where
        the summary has None), ``strings`` (``status``, ``message`` and the string metrics -> str arrays),
        ``wall_s`` [s] and ``pid``.
    """
    t0 = time.perf_counter()
    spec = _spec_from_payload(spec_data, base_dir)
    b = _builder(spec)
    r = b.r
    idx = np.asarray(indices, dtype=np.int64)
    n = len(idx)
    fl = [m for m in r.metrics if m not in STRING_METRICS]
    st = [m for m in r.metrics if m in STRING_METRICS]
    floats = {m: np.full(n, np.nan) for m in fl}
    strings: dict[str, list[str]] = {"status": [""] * n, "message": [""] * n, **{m: [""] * n for m in st}}
    groups: dict[tuple, list[tuple[int, _Point]]] = {}
    for k, i in enumerate(idx):
        try:
            pt = b.build(r.values_of(int(i)))
        except (InputError, PhysicsError, SolverError) as exc:
            strings["status"][k] = "invalid-input"
            strings["message"][k] = " ".join(str(exc).split())
            continue
        except Exception as exc:  # a bug or an unforeseen state: recorded, the other points still run
            strings["status"][k] = "error"
            strings["message"][k] = f"{type(exc).__name__}: {' '.join(str(exc).split())}"
            continue
        o = pt.options
        key = (o.duration, o.method, o.rtol, o.output_rate, o.settle, o.max_step, o.max_steps)
        groups.setdefault(key, []).append((k, pt))
    for key, members in groups.items():
        results = ([_spectral_point(m[1]) for m in members] if spec.method == "spectral"
                   else _run_group(key, [m[1] for m in members]))
        for (k, _pt), res in zip(members, results, strict=True):
            if isinstance(res, InputError) and spec.method == "spectral":
                strings["status"][k] = "invalid-input"
                strings["message"][k] = " ".join(str(res).split())
                continue
            if isinstance(res, BaseException):
                strings["status"][k] = "error"
                strings["message"][k] = f"{type(res).__name__}: {' '.join(str(res).split())}"
                continue
            s = res.summary
            strings["status"][k] = res.status
            strings["message"][k] = "" if res.status == "ok" else res.message
            for m in fl:
                v = _derived(m, _pt) if m in DERIVED_METRICS else s.get(m)
                if v is not None and not isinstance(v, str):
                    floats[m][k] = float(v)
            for m in st:
                v = s.get(m)
                strings[m][k] = "" if v is None else str(v)
    return {"chunk_id": int(chunk_id), "spec_hash": spec.hash, "points": idx, "floats": floats,
            "strings": {k: np.asarray(v, dtype=str) for k, v in strings.items()},
            "wall_s": time.perf_counter() - t0, "pid": os.getpid()}


def _derived(name: str, pt: _Point) -> float | None:
    if name == "road_bound_W":
        speed = getattr(pt.excitation, "meta", {}).get("speed_m_per_s")
        kt = getattr(pt.system, "tyre_stiffness", None)
        if pt.gd0 is None or speed is None or kt is None:
            return None
        from magspring.metrics.bound import road_bound

        return float(road_bound(gd0=pt.gd0, speed=float(speed), tyre_stiffness=float(kt)))
    return None


def _spectral_point(pt: _Point) -> Any:
    """``[study] method = "spectral"``: one point by its equivalent linearisation (no run), as a result-like record
    (``summary``, ``status``, ``message``) or the exception.

    A quarter car on an ISO 8608 road at constant speed: the Gaussian equivalent linearisation
    (:func:`magspring.spectral.equivalent.equivalent_linearisation`, Roberts & Spanos 1990) on the road's level
    ``G_d(n0)`` [m^3] and speed [m/s], waviness 2, unbounded band. Its summary uses the time-domain names:
    ``mean_load_power_W``, ``mean_electrical_power_W``, ``mean_mechanical_power_W``, ``mean_dissipated_power_W``
    (the total), ``a_w_m_s2``, ``rms_body_acceleration_m_s2``, ``rms_relative_velocity_m_s``,
    ``rms_dynamic_tyre_force_N``, ``tyre_load_ratio_rms``; the other metrics stay NaN. A point whose linearisation
    is not valid (Gaussian exceedance of the stops, contact or lift-off above the limit) keeps status ``ok`` with
    the warning as its message.
    """
    import warnings
    from types import SimpleNamespace

    from magspring.dynamics.quarter_car import QuarterCar
    from magspring.errors import PhysicsWarning
    from magspring.spectral.equivalent import equivalent_linearisation

    try:
        if not isinstance(pt.system, QuarterCar):
            raise InputError(f"[study] method = 'spectral' takes a quarter car on a road, got a "
                             f"{type(pt.system).__name__}; use method = 'time'")
        speed = (getattr(pt.excitation, "meta", {}) or {}).get("speed_m_per_s")
        if pt.gd0 is None or speed is None or (getattr(pt.excitation, "meta", {}) or {}).get("speed_profile"):
            raise InputError("[study] method = 'spectral' takes an ISO 8608 road (a class or gd0) at a constant "
                             "speed; this point's road has no synthesis level or no constant speed")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", PhysicsWarning)
            eq = equivalent_linearisation(pt.system, gd0=float(pt.gd0), speed=float(speed))
        s = eq.summary()
        s["mean_dissipated_power_W"] = s.get("mean_total_dissipation_W")
        static = float(pt.system.static_tyre_load)
        s["tyre_load_ratio_rms"] = s["rms_dynamic_tyre_force_N"] / static if static > 0 else None
        return SimpleNamespace(summary=s, status="ok", message="; ".join(eq.warnings))
    except Exception as exc:  # recorded per point, as the time-domain runs are
        return exc


def _run_group(key: tuple, points: list[_Point]) -> list[Any]:
    from magspring.solve.batch import run_batch

    duration, method, rtol, output_rate, settle, max_step, max_steps = key
    kw: dict[str, Any] = {"method": method, "workers": 1, "chunk_size": max(1, len(points))}
    for name, v in (("rtol", rtol), ("output_rate", output_rate), ("settle", settle), ("max_step", max_step),
                    ("max_steps", max_steps)):
        if v is not None:
            kw[name] = v
    try:
        return run_batch([(p.system, p.excitation) for p in points], duration, **kw)
    except Exception:
        if len(points) == 1:
            try:
                return run_batch([(points[0].system, points[0].excitation)], duration, **kw)
            except Exception as exc:
                return [exc]
        out: list[Any] = []
        for p in points:  # isolate the failing point; the others still run
            out.extend(_run_group(key, [p]))
        return out


# ------------------------------------------------------------------------------------------------------------------
# executors
# ------------------------------------------------------------------------------------------------------------------
def _payload(spec: SweepSpec) -> dict[str, Any]:
    return spec.to_dict()


def _local_executor(spec: SweepSpec, todo: list[int], workers: int, sink: Callable[[dict], None]) -> None:
    from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait

    data = _payload(spec)
    chunks = spec.chunks
    pool = ThreadPoolExecutor(max_workers=workers, thread_name_prefix="magspring-sweep")
    pending: set = set()
    it = iter(todo)
    try:
        # keep a bounded number of chunks in flight so that an interruption loses little work
        def submit() -> bool:
            cid = next(it, None)
            if cid is None:
                return False
            pending.add(pool.submit(run_chunk, data, cid, chunks[cid], spec.base_dir))
            return True

        for _ in range(2 * workers):
            if not submit():
                break
        while pending:
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for fut in done:
                pending.discard(fut)
                sink(fut.result())
                submit()
    finally:
        for fut in pending:
            fut.cancel()
        pool.shutdown(wait=True, cancel_futures=True)


def _connect(scheduler: Any) -> tuple[Any, bool]:
    try:
        from dask.distributed import Client
    except ImportError:
        raise InputError("--scheduler needs dask.distributed: pip install 'magspring[dask]' (or 'dask[distributed]')"
                         ) from None
    if isinstance(scheduler, Client):
        return scheduler, False
    if hasattr(scheduler, "scheduler_address") and not isinstance(scheduler, str):
        return Client(scheduler), True
    if not isinstance(scheduler, str) or not scheduler.strip():
        raise InputError(f"scheduler must be an address such as 'tcp://127.0.0.1:8786', a dask Client or a cluster, "
                         f"got {scheduler!r}")
    addr = scheduler.strip()
    if "://" not in addr:
        addr = f"tcp://{addr}"
    try:
        return Client(addr, timeout=f"{CONNECT_TIMEOUT_S}s"), True
    except (OSError, TimeoutError) as exc:
        raise InputError(f"cannot connect to the Dask scheduler at {addr!r} ({type(exc).__name__}: {exc}); start one "
                         f"(dask scheduler / a LocalCluster / dask-jobqueue) and pass its address") from None


def _warm_worker(spec_data: Mapping[str, Any], base_dir: str | None) -> dict[str, Any]:
    """Import magspring on a worker, build the study and run its first point briefly (loads the JIT cache)."""
    import magspring

    spec = _spec_from_payload(spec_data, base_dir)
    b = _builder(spec)
    try:
        pt = b.build(b.r.values_of(0))
        from magspring.solve.batch import run_batch

        run_batch([(pt.system, pt.excitation)], min(0.05, pt.options.duration), workers=1,
                  method=pt.options.method)
    except Exception:  # the sweep records per-point problems itself
        pass
    return {"magspring_version": magspring.__version__, "pid": os.getpid()}


def _dask_executor(spec: SweepSpec, todo: list[int], scheduler: Any, sink: Callable[[dict], None]) -> dict[str, Any]:
    from dask.distributed import as_completed

    import magspring

    client, owned = _connect(scheduler)
    try:
        data = _payload(spec)
        info = client.run(_warm_worker, data, spec.base_dir)
        bad = {w: i["magspring_version"] for w, i in info.items() if i["magspring_version"] != magspring.__version__}
        if bad:
            raise InputError(f"Dask workers run another magspring version ({bad}); this client has "
                             f"{magspring.__version__} - install the same version on the workers")
        chunks = spec.chunks
        keys = [f"magspring-sweep-{spec.hash[:12]}-chunk-{cid}" for cid in todo]
        futures = client.map(run_chunk, [data] * len(todo), todo, [chunks[c] for c in todo],
                             [spec.base_dir] * len(todo), key=keys, pure=False)
        try:
            for fut in as_completed(futures):
                sink(fut.result())
                fut.release()
        except BaseException:
            client.cancel(futures)
            raise
        return {"executor": "dask", "scheduler": str(getattr(client.scheduler, "address", scheduler)),
                "dask_workers": len(info)}
    finally:
        if owned:
            client.close()



# ------------------------------------------------------------------------------------------------------------------
# Dask for lists of points (the paper studies' scheduler option)
# ------------------------------------------------------------------------------------------------------------------
def _run_points_chunk(points: list[tuple[Any, Any]], duration: float, kwargs: dict[str, Any]) -> list[Any]:
    from magspring.solve.batch import run_batch

    return run_batch(points, duration, workers=1, chunk_size=max(1, len(points)), **kwargs)


def run_points_on_dask(points: Sequence[tuple[Any, Any]], duration: float, *, scheduler: Any,
                       chunk_size: int | None = None, **kwargs: Any) -> list[Any]:
    """:func:`magspring.solve.batch.run_batch` of arbitrary (system, excitation) points on a Dask cluster.

    Parameters
    ----------
    points : sequence of (system, excitation)
        The points (they are pickled to the workers) [-].
    duration : float
        Simulated time of every point [s].
    scheduler : str, dask Client or cluster
        Where to run [-].
    chunk_size : int, optional
        Points per task (default: about n/64) [-].
    **kwargs
        ``method``, ``rtol`` [-], ``output_rate`` [Hz], ``settle`` [s], ``max_step`` [s], ``max_steps`` [-] as
        for :func:`~magspring.solve.batch.run_batch`.

    Returns
    -------
    list of SimulationResult
        In the order of ``points``.
    """
    from dask.distributed import wait

    pts = list(points)
    if not pts:
        return []
    cs = chunk_size or int(min(_MAX_CHUNK, max(1, math.ceil(len(pts) / 64))))
    client, owned = _connect(scheduler)
    try:
        groups = [pts[i:i + cs] for i in range(0, len(pts), cs)]
        futs = client.map(_run_points_chunk, groups, [float(duration)] * len(groups), [dict(kwargs)] * len(groups),
                          pure=False)
        wait(futs)
        out: list[Any] = []
        for f in futs:
            out.extend(f.result())
        return out
    finally:
        if owned:
            client.close()

