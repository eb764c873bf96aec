"""Points -> systems and excitations: one builder per study and process, through the public builder of io.build.

A point's values are written into copies of the study's base tables and built with
:func:`magspring.io.build.build_system`, :func:`~magspring.io.build.build_excitation` and
:func:`~magspring.io.build.build_run_options`, exactly as a run config would be; systems, excitations and run
options are kept in small LRU caches keyed by the values of the axes they depend on.
"""

from __future__ import annotations

import copy
import threading
from collections import OrderedDict
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from magspring.errors import ConfigError, InputError, PhysicsError
from magspring.io.build import build_excitation, build_run_options, build_system
from magspring.io.schema import RUN_FIELDS, Context, parse_fields

if TYPE_CHECKING:
    from magspring.studies.sweep.resolve import _Axis
    from magspring.studies.sweep.spec import SweepSpec


class _LRU:
    def __init__(self, size: int) -> None:
        self.size = size
        self.d: OrderedDict = OrderedDict()
        self.lock = threading.Lock()

    def get(self, key: Any) -> Any:
        with self.lock:
            if key in self.d:
                self.d.move_to_end(key)
                return self.d[key]
        return None

    def put(self, key: Any, value: Any) -> None:
        with self.lock:
            self.d[key] = value
            self.d.move_to_end(key)
            while len(self.d) > self.size:
                self.d.popitem(last=False)


@dataclass(frozen=True)
class _Point:
    system: Any
    excitation: Any
    options: Any  # RunOptions
    gd0: float | None = None  # ISO 8608 level of a synthetic road [m^3]


class _Builder:
    def __init__(self, spec: SweepSpec) -> None:
        self.spec = spec
        self.r = spec._resolved
        self.ctx = Context({(".".join(a.table), a.key): f"parameter {a.path!r}" for a in self.r.axes},
                        Path(spec.base_dir) if spec.base_dir else None)
        self.sys_ix = [j for j, a in enumerate(self.r.axes) if a.role == "system"]
        self.exc_ix = [j for j, a in enumerate(self.r.axes) if a.role == "excitation"]
        self.run_ix = [j for j, a in enumerate(self.r.axes) if a.role == "run"]
        self.systems = _LRU(1024)
        self.excitations = _LRU(8 if self.r.excitation_kind == "road" else 4096)
        self.runs = _LRU(1024)

    @staticmethod
    def _table(base: Mapping[str, Any], axes: Sequence[_Axis], vals: Sequence[Any]) -> dict[str, Any]:
        t = copy.deepcopy(dict(base))
        for a, v in zip(axes, vals, strict=True):
            node = t
            for part in a.table[1:]:
                sub = node.get(part)
                node[part] = dict(sub) if isinstance(sub, Mapping) else {}
                node = node[part]
            node[a.key] = v
        return t

    def system(self, vals: Sequence[Any]) -> Any:
        key = tuple(vals[j] for j in self.sys_ix)
        hit = self.systems.get(key)
        if hit is None:
            t = self._table(self.spec.system, [self.r.axes[j] for j in self.sys_ix], key)
            hit = build_system(self.ctx, t)[0]
            self.systems.put(key, hit)
        return hit

    def run_fields(self, vals: Sequence[Any]) -> dict[str, Any]:
        key = tuple(vals[j] for j in self.run_ix)
        hit = self.runs.get(key)
        if hit is None:
            t = self._table(self.spec.run, [self.r.axes[j] for j in self.run_ix], key)
            hit = parse_fields(self.ctx, "run", t, RUN_FIELDS)
            self.runs.put(key, hit)
        return hit

    def excitation(self, vals: Sequence[Any], run: Mapping[str, Any]) -> tuple[Any, float, float | None]:
        key = (tuple(vals[j] for j in self.exc_ix), run.get("duration"), run.get("output_rate"))
        hit = self.excitations.get(key)
        if hit is None:
            t = self._table(self.spec.excitation, [self.r.axes[j] for j in self.exc_ix], key[0])
            body = {k: v for k, v in t.items()}
            exc, road, duration = build_excitation(self.ctx, self.r.excitation_kind, body, run.get("duration"),
                                                   dict(run))
            gd0 = getattr(road, "meta", {}).get("gd0_m3") if road is not None else None
            hit = (exc, float(duration), None if gd0 is None else float(gd0))
            self.excitations.put(key, hit)
        return hit

    def build(self, vals: Sequence[Any]) -> _Point:
        run = self.run_fields(vals)
        system = self.system(vals)
        exc, duration, gd0 = self.excitation(vals, run)
        opts = build_run_options(self.ctx, run, duration, self.r.excitation_kind, exc)
        return _Point(system, exc, opts, gd0)

    def validate(self) -> None:
        r = self.r
        first = r.values_of(0) if r.samples is None else tuple(a.values[0] for a in r.axes)
        try:
            self.build(first)
        except (InputError, PhysicsError) as exc:
            desc = ", ".join(f"{a.path} = {v!r}" for a, v in zip(r.axes, first, strict=True))
            raise ConfigError(f"the study's first point ({desc}) cannot be built: {exc}") from None
        cheap_exc = r.excitation_kind != "road"
        for j, a in enumerate(r.axes):
            for v in a.values:
                vals = list(first)
                vals[j] = v
                try:
                    if a.role == "system":
                        self.system(vals)
                    elif a.role == "run" or cheap_exc:
                        self.build(vals)
                    else:
                        _check_road_value(a, v)
                except (InputError, PhysicsError) as exc:
                    msg = str(exc)
                    if a.path not in msg:
                        msg = f"parameter {a.path!r} = {v!r}: {msg}"
                    raise ConfigError(msg) from None


def _check_road_value(a: _Axis, v: Any) -> None:
    if a.key in ("speed", "length", "dx", "gd0") and not float(v) > 0:
        raise ConfigError(f"parameter {a.path!r} must be > 0 [{a.units}], got {v!r}")
    if a.key == "seed" and int(v) < 0:
        raise ConfigError(f"parameter {a.path!r} must be >= 0, got {v!r}")
    if a.key == "iso":
        from magspring.excitation.roads import ISO8608_CLASSES

        if str(v).upper() not in ISO8608_CLASSES:
            raise ConfigError(f"parameter {a.path!r}: unknown ISO 8608 class {v!r}; valid: "
                              f"{', '.join(ISO8608_CLASSES)}")


_BUILDERS: OrderedDict[str, _Builder] = OrderedDict()
_BUILDERS_LOCK = threading.Lock()


def _builder(spec: SweepSpec) -> _Builder:
    key = f"{spec.hash}:{spec.base_dir}"
    with _BUILDERS_LOCK:
        b = _BUILDERS.get(key)
        if b is None:
            b = _Builder(spec)
            _BUILDERS[key] = b
            while len(_BUILDERS) > 4:
                _BUILDERS.popitem(last=False)
        else:
            _BUILDERS.move_to_end(key)
    return b
