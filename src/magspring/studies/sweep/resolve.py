"""The resolved view of a study: each swept field's table, key, unit and SI values; the grid or samples; the chunks.

:func:`_resolve` checks a :class:`~magspring.studies.sweep.spec.SweepSpec` statically (paths against the run-config
schema of :mod:`magspring.io.schema`, values parsed to SI, ranges expanded, names and metrics checked) without
building any system; :func:`_layout` cuts its points into chunks that depend only on the spec.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from magspring.errors import ConfigError
from magspring.io.schema import (
    EXCITATION_FIELDS,
    EXCITATION_KINDS,
    RUN_FIELDS,
    SUBTABLES,
    SYSTEM_FIELDS,
    SYSTEM_KINDS,
    SYSTEM_TABLES,
    Context,
    parse_value,
    suggest,
)
from magspring.studies.sweep.metrics import _ALWAYS, DERIVED_METRICS, METRICS, _check_metrics

if TYPE_CHECKING:
    from magspring.studies.sweep.spec import SweepSpec

_RUN_KEYS = ("duration", "method", "rtol", "output_rate", "settle", "max_step", "max_steps")
_RUN_NOT_IN_SWEEPS = {"atol": "the batch engine uses the default absolute tolerances (1e-3 x rtol x scale)",
                      "step": "the batch engine chooses the RK4 step from the input and the fastest mode",
                      "store": "sweeps never keep trajectories"}
_ROAD_DURATION_KEYS = ("speed", "length", "dx", "file", "repeat")


@dataclass(frozen=True)
class _Axis:
    name: str
    path: str
    table: tuple[str, ...]  # ("system",), ("system", "spring"), ("excitation",), ("run",)
    key: str
    parser: str
    units: str
    values: tuple[Any, ...]  # SI values (grid) or the two bounds (sampled)
    spacing: str | None
    role: str  # "system", "excitation", "run"



@dataclass
class _Resolved:
    axes: list[_Axis]
    shape: tuple[int, ...]
    samples: np.ndarray | None  # (n, d) SI values of a sampled design
    system_kind: str
    excitation_kind: str
    metrics: tuple[str, ...]
    key_axes: tuple[int, ...]  # axes that split points into groups (run options / road duration)

    def values_of(self, i: int) -> tuple[Any, ...]:
        if self.samples is not None:
            return tuple(float(v) for v in self.samples[i])
        idx = np.unravel_index(i, self.shape)
        return tuple(a.values[int(k)] for a, k in zip(self.axes, idx, strict=True))



def _field_spec(path: str, sys_kind: str, exc_kind: str) -> tuple[tuple[str, ...], str, tuple[str, str], str]:
    """(table path, key, (parser, unit), role) of a parameter path, or a ConfigError naming the valid paths."""
    parts = path.split(".")
    root = parts[0]
    if root == "road":
        if exc_kind != "road":
            raise ConfigError(f"parameter {path!r}: road.* paths need [excitation] kind = \"road\" (this study's "
                              f"excitation is {exc_kind!r}); use excitation.* paths")
        parts = ["excitation", *parts[1:]]
        root = "excitation"
    if root == "system":
        fields = SYSTEM_FIELDS[sys_kind]
        tables = SYSTEM_TABLES[sys_kind]
        if len(parts) == 2:
            key = parts[1]
            if key == "preset":
                return ("system",), key, ("str", ""), "system"
            if key in fields:
                return ("system",), key, fields[key], "system"
            valid = ["preset", *fields, *(f"{t}.<field>" for t in tables)]
            raise ConfigError(f"parameter {path!r}: unknown system field {key!r} for kind {sys_kind!r}"
                              f"{suggest(key, list(fields))}; valid: system.{', system.'.join(valid)}")
        if len(parts) == 3:
            tab, key = parts[1], parts[2]
            if tab not in tables:
                raise ConfigError(f"parameter {path!r}: unknown table [system.{tab}] for kind {sys_kind!r}"
                                  f"{suggest(tab, tables)}; valid tables: {', '.join(tables)}")
            spec = SUBTABLES[tab]
            if key not in spec:
                raise ConfigError(f"parameter {path!r}: unknown key {key!r} in [system.{tab}]"
                                  f"{suggest(key, list(spec))}; valid keys: {', '.join(spec)}")
            return ("system", tab), key, spec[key], "system"
    elif root == "excitation" and len(parts) == 2:
        key = parts[1]
        spec = EXCITATION_FIELDS[exc_kind]
        if key not in spec:
            raise ConfigError(f"parameter {path!r}: unknown field {key!r} for excitation kind {exc_kind!r}"
                              f"{suggest(key, list(spec))}; valid: excitation.{', excitation.'.join(spec)}")
        return ("excitation",), key, spec[key], "excitation"
    elif root == "run" and len(parts) == 2:
        key = parts[1]
        if key not in _RUN_KEYS:
            why = f" ({_RUN_NOT_IN_SWEEPS[key]})" if key in _RUN_NOT_IN_SWEEPS else suggest(key, _RUN_KEYS)
            raise ConfigError(f"parameter {path!r}: run option {key!r} cannot be swept{why}; valid: "
                              f"run.{', run.'.join(_RUN_KEYS)}")
        return ("run",), key, RUN_FIELDS[key], "run"
    raise ConfigError(f"parameter path {path!r} is not a field path; write system.<field>, system.<table>.<field>, "
                      f"excitation.<field>, road.<field> or run.<option> (e.g. excitation.frequency, "
                      f"system.spring.radius, road.speed)")


def _unit_of(unit: str) -> str:
    u = unit.strip()
    return u[1:-1] if u.startswith("[") and u.endswith("]") else u


def _resolve(spec: SweepSpec) -> _Resolved:
    sys_kind = spec.system.get("kind", "physical")
    if sys_kind not in SYSTEM_KINDS:
        raise ConfigError(f"unknown [system] kind {sys_kind!r}{suggest(str(sys_kind), SYSTEM_KINDS)}; valid kinds: "
                          f"{', '.join(SYSTEM_KINDS)}")
    exc_kind = spec.excitation.get("kind")
    if exc_kind is None:
        raise ConfigError("the study has no [excitation] kind; add [excitation] kind = \"sine\", \"noise\" or "
                          "\"road\" (and its fixed fields)")
    if exc_kind not in EXCITATION_KINDS:
        raise ConfigError(f"unknown [excitation] kind {exc_kind!r}{suggest(str(exc_kind), EXCITATION_KINDS)}; valid "
                          f"kinds: {', '.join(EXCITATION_KINDS)}")
    for k in spec.run:
        if k in _RUN_NOT_IN_SWEEPS:
            raise ConfigError(f"[run] {k} does not apply to sweeps ({_RUN_NOT_IN_SWEEPS[k]}); remove it")
        if k not in _RUN_KEYS:
            raise ConfigError(f"unknown key {k!r} in [run]{suggest(k, _RUN_KEYS)}; valid keys for a sweep: "
                              f"{', '.join(_RUN_KEYS)}")
    if spec.run.get("method") == "reference":
        raise ConfigError("[run] method = \"reference\" (scipy) is not available in sweeps; use auto, dp54, dop853 "
                          "or rk4")
    ctx = Context(None, Path(spec.base_dir) if spec.base_dir else None)
    axes: list[_Axis] = []
    seen_paths: dict[tuple, str] = {}
    names: list[str] = []
    sampled = spec.sampling is not None
    for prm in spec.parameters:
        table, key, pspec, role = _field_spec(prm.path, sys_kind, exc_kind)
        if (table, key) in seen_paths:
            raise ConfigError(f"parameters {seen_paths[(table, key)]!r} and {prm.path!r} set the same field; give "
                              f"it once")
        seen_paths[(table, key)] = prm.path
        if key == "kind":
            raise ConfigError(f"parameter {prm.path!r}: the kind cannot be swept (it changes the schema); run one "
                              f"study per kind")
        parser, unit = pspec
        label = f"parameter {prm.path!r}"
        ctx.labels[(".".join(table), key)] = label
        numeric = parser not in ("str", "bool", "path")

        def conv(v: Any, what: str, parser=parser, unit=unit, table=table, key=key, label=label) -> Any:
            if isinstance(v, (list, dict)):
                raise ConfigError(f"{label}: {what} must be a single value, got {v!r}")
            return parse_value(ctx, ".".join(table), key, v, (parser, unit))

        if sampled:
            if prm.form != "bounds":
                raise ConfigError(f"{label}: a study with [sampling] draws every parameter from bounds = [low, high]; "
                                  f"replace its {prm.form} by bounds (or remove [sampling] for a grid)")
            if not numeric:
                raise ConfigError(f"{label}: only numeric fields can be sampled; {prm.path} takes "
                                  f"{parser} values - sweep it on a grid instead")
            if parser == "int":
                raise ConfigError(f"{label}: integer fields cannot be sampled from bounds; give them on a grid")
            if len(prm.bounds or ()) != 2:
                raise ConfigError(f"{label}: bounds must be [low, high], got {list(prm.bounds or ())!r}")
            lo, hi = (conv(b, "each bound") for b in prm.bounds)  # type: ignore[union-attr]
            if not lo < hi:
                raise ConfigError(f"{label}: impossible bounds [{lo!r}, {hi!r}]; the low bound must be below the "
                                  f"high one")
            if prm.spacing == "log" and lo <= 0:
                raise ConfigError(f"{label}: log spacing needs positive bounds, got [{lo!r}, {hi!r}]")
            vals: tuple[Any, ...] = (float(lo), float(hi))
        else:
            if prm.form == "bounds":
                raise ConfigError(f"{label}: bounds apply only to a study with a [sampling] table; use values = "
                                  f"[...] or range = {{start, stop, num}} for a grid")
            if prm.form == "values":
                if not prm.values:
                    raise ConfigError(f"{label}: values is empty; give at least one value")
                vals = tuple(conv(v, "each value") for v in prm.values)
            else:
                if not numeric:
                    raise ConfigError(f"{label}: a range needs a numeric field; {prm.path} takes {parser} values - "
                                      f"list them in values = [...]")
                start, stop = conv(prm.start, "range start"), conv(prm.stop, "range stop")
                n = int(prm.num or 0)
                if n > 1 and start == stop:
                    raise ConfigError(f"{label}: impossible range: start = stop = {start!r} with num = {n} repeats "
                                      f"one value; use values = [{start!r}] or different ends")
                if prm.spacing == "log":
                    if not (start > 0 and stop > 0):
                        raise ConfigError(f"{label}: impossible log range from {start!r} to {stop!r}: log spacing "
                                          f"needs positive ends (use spacing = \"linear\")")
                    arr = np.geomspace(start, stop, n)
                else:
                    arr = np.linspace(start, stop, n)
                if n == 1:
                    arr = np.array([start], dtype=float)
                if parser == "int":
                    if not np.allclose(arr, np.round(arr)):
                        raise ConfigError(f"{label}: an integer field needs a range of whole numbers; "
                                          f"{start}..{stop} in {n} steps gives {arr[:3].tolist()}...")
                    vals = tuple(int(round(x)) for x in arr)
                else:
                    vals = tuple(float(x) for x in arr)
            if len(set(vals)) != len(vals):
                dup = sorted({v for v in vals if vals.count(v) > 1}, key=str)
                raise ConfigError(f"{label}: repeated values {dup}; each value may appear once")
            if numeric and parser != "int" and not all(math.isfinite(float(v)) for v in vals):
                raise ConfigError(f"{label}: values must be finite")
        name = prm.name or key
        axes.append(_Axis(name=name, path=prm.path, table=table, key=key, parser=parser, units=_unit_of(unit),
                          values=vals, spacing=(prm.spacing if prm.form != "values" else None), role=role))
        names.append(name)
    # dimension names: the last path part unless two parameters share it
    for i, a in enumerate(axes):
        if names.count(a.name) > 1 and spec.parameters[i].name is None:
            axes[i] = _replace_axis(a, name=a.path.replace(".", "_"))
    final = [a.name for a in axes]
    if len(set(final)) != len(final):
        raise ConfigError(f"parameters need distinct names; got {final} - set name = \"...\" in their tables")
    reserved = {"point", *_ALWAYS, *METRICS, *DERIVED_METRICS}
    for a in axes:
        if a.name in reserved:
            raise ConfigError(f"parameter {a.path!r}: the name {a.name!r} is reserved (a metric or dataset "
                              f"variable); set name = \"...\" in its table")
    metrics = _check_metrics(spec.metrics, sys_kind)
    if spec.sampling is not None:
        u = spec.sampling.unit_samples(len(axes))
        samples = np.empty_like(u)
        for j, a in enumerate(axes):
            lo, hi = float(a.values[0]), float(a.values[1])
            if a.spacing == "log":
                samples[:, j] = np.exp(np.log(lo) + u[:, j] * (np.log(hi) - np.log(lo)))
            else:
                samples[:, j] = lo + u[:, j] * (hi - lo)
        shape: tuple[int, ...] = (spec.sampling.n,)
    else:
        samples = None
        shape = tuple(len(a.values) for a in axes)
    fixed_duration = "duration" in spec.run or exc_kind != "road"
    key_axes = tuple(j for j, a in enumerate(axes) if a.role == "run" or (
        not fixed_duration and a.role == "excitation" and a.key in _ROAD_DURATION_KEYS))
    return _Resolved(axes=axes, shape=shape, samples=samples, system_kind=sys_kind, excitation_kind=exc_kind,
                     metrics=metrics, key_axes=key_axes)


def _replace_axis(a: _Axis, **kw: Any) -> _Axis:
    from dataclasses import replace

    return replace(a, **kw)


def _layout(spec: SweepSpec) -> list[np.ndarray]:
    r = spec._resolved
    n = spec.n_points
    cs = spec.effective_chunk_size
    idx = np.arange(n, dtype=np.int64)
    if not r.key_axes:
        groups = [idx]
    else:
        if r.samples is not None:
            keys = r.samples[:, list(r.key_axes)]
        else:
            keys = np.stack(np.unravel_index(idx, r.shape), axis=1)[:, list(r.key_axes)]
        _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
        inverse = np.asarray(inverse).reshape(-1)
        order = np.argsort(first, kind="stable")  # groups in order of first appearance
        groups = [idx[inverse == g] for g in order]
    out: list[np.ndarray] = []
    for g in groups:
        nch = math.ceil(len(g) / cs)
        out.extend(g[c::nch] for c in range(nch))
    return out
