"""The sweep's dataset: chunk records -> one labelled xarray Dataset with units and provenance; its summary."""

from __future__ import annotations

import datetime as _dt
import json
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from magspring.errors import SolverError
from magspring.studies.sweep.metrics import _ALWAYS, DERIVED_METRICS, METRICS, STRING_METRICS

if TYPE_CHECKING:
    from magspring.studies.sweep.spec import SweepSpec

__all__ = ["sweep_summary"]


def _units(spec: SweepSpec) -> dict[str, tuple[str, str]]:
    out = {m: METRICS.get(m) or DERIVED_METRICS[m] for m in spec.metric_names}
    out.update(_ALWAYS)
    return out


def _assemble(spec: SweepSpec, records: Mapping[int, Mapping[str, Any]], units: Mapping[str, tuple[str, str]]):
    import xarray as xr

    import magspring

    n = spec.n_points
    r = spec._resolved
    seen = np.zeros(n, dtype=np.int64)
    fl = [m for m in r.metrics if m not in STRING_METRICS]
    st = ["status", "message", *[m for m in r.metrics if m in STRING_METRICS]]
    F = {m: np.full(n, np.nan) for m in fl}
    S = {m: np.full(n, "", dtype=object) for m in st}
    for rec in records.values():
        p = np.asarray(rec["points"], dtype=np.int64)
        seen[p] += 1
        for m in fl:
            F[m][p] = rec["floats"][m]
        for m in st:
            S[m][p] = rec["strings"][m]
    if len(records) != len(spec.chunks) or np.any(seen != 1):
        missing = int(np.sum(seen == 0))
        twice = int(np.sum(seen > 1))
        raise SolverError(f"the sweep's chunks do not cover every point exactly once ({missing} missing, {twice} "
                          f"repeated); rerun with --resume")
    dims = spec.dims
    shape = spec.shape
    data_vars: dict[str, Any] = {}
    for m in fl:
        u, ln = units[m]
        va = {"units": u, "long_name": ln}
        if m.endswith("_se"):
            va["note"] = ("batch-means standard error (magspring.solve.uncertainty: 20 contiguous batches of the "
                          "averaging window); NaN where the point has none (deterministic input such as a sine, "
                          "or a run that stopped early)")
        data_vars[m] = (dims, F[m].reshape(shape), va)
    for m in st:
        data_vars[m] = (dims, S[m].astype(str).reshape(shape), {"long_name": units[m][1]})
    coords: dict[str, Any] = {}
    for j, a in enumerate(r.axes):
        attrs = {"units": a.units, "long_name": a.path, "path": a.path}
        if a.spacing:
            attrs["spacing"] = a.spacing
        if r.samples is not None:
            attrs["bounds"] = [float(a.values[0]), float(a.values[1])]
            coords[a.name] = ("point", r.samples[:, j].copy(), attrs)
        else:
            vals = np.asarray(a.values)
            coords[a.name] = (a.name, vals.astype(str) if vals.dtype.kind in "OU" else vals, attrs)
    if r.samples is not None:
        coords["point"] = ("point", np.arange(n), {"long_name": "point index"})
    statuses, counts = np.unique(S["status"].astype(str), return_counts=True)
    status_counts = {str(s): int(c) for s, c in zip(statuses, counts, strict=True)}
    seeds: dict[str, Any] = {}
    if "seed" in spec.excitation:
        seeds["excitation.seed"] = spec.excitation["seed"]
    for a in r.axes:
        if a.key == "seed":
            seeds[a.path] = f"swept: {list(a.values)}"
    if spec.sampling is not None:
        seeds["sampling.seed"] = spec.sampling.seed
    attrs = {
        "title": f"magspring sweep: {spec.name}",
        "study": spec.name,
        "description": spec.description,
        "magspring_version": magspring.__version__,
        "numpy_version": np.__version__,
        "spec_hash": spec.hash,
        "spec_toml": spec.to_toml(),
        "system_kind": r.system_kind,
        "preset": str(spec.system.get("preset", "")),
        "excitation_kind": r.excitation_kind,
        "design": "grid" if spec.sampling is None else f"{spec.sampling.method} sampling, n = {spec.sampling.n}",
        "parameters_json": json.dumps([{"name": a.name, "path": a.path, "units": a.units, "n": len(a.values),
                                        "spacing": a.spacing} for a in r.axes]),
        "seeds_json": json.dumps(seeds),
        "metrics": list(r.metrics),
        "n_points": n,
        "n_failed": n - status_counts.get("ok", 0),
        "status_counts_json": json.dumps(status_counts),
        "n_chunks": len(spec.chunks),
        "chunk_size": spec.effective_chunk_size,
        "created_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
    }
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)


def sweep_summary(ds) -> dict[str, Any]:
    """Counts by status and the range of every numeric metric over the ok points (for the CLI summary).

    Parameters
    ----------
    ds : xarray.Dataset
        A sweep dataset [-].

    Returns
    -------
    dict
        ``n_points``, ``status_counts``, and ``metrics``: name -> ``{units, min, median, max}`` over ok points.
    """
    st = np.asarray(ds["status"].values).astype(str).reshape(-1)
    statuses, counts = np.unique(st, return_counts=True)
    ok = st == "ok"
    mets: dict[str, Any] = {}
    for name, v in ds.data_vars.items():
        if v.dtype.kind != "f":
            continue
        x = np.asarray(v.values, dtype=float).reshape(-1)[ok]
        x = x[np.isfinite(x)]
        mets[name] = {"units": v.attrs.get("units", ""), "min": float(x.min()) if x.size else None,
                      "median": float(np.median(x)) if x.size else None, "max": float(x.max()) if x.size else None}
    return {"n_points": int(st.size), "status_counts": {str(s): int(c) for s, c in zip(statuses, counts,
                                                                                         strict=True)},
            "metrics": mets}
