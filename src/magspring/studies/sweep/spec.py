"""The study format: swept parameters, sampling designs and the sweep specification, with TOML in and out.

A :class:`SweepSpec` is the base tables of a run config (``[system]``, ``[excitation]``, ``[run]``) plus its
:class:`Parameter` list, an optional :class:`Sampling` design, the metrics and the chunk size (the format is
described in :mod:`magspring.studies.sweep`). It validates at construction (keys, paths, values, ranges,
metrics: :mod:`magspring.studies.sweep.resolve`) and, with :meth:`SweepSpec.validate`, builds the first point and
every axis value. :meth:`SweepSpec.to_toml` writes the study with ``tomli_w``; reading it back gives the same spec.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import os
import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np
import tomli_w

from magspring.errors import ConfigError, InputError
from magspring.io.schema import SUBTABLES, suggest
from magspring.studies.sweep.build import _builder
from magspring.studies.sweep.resolve import _layout, _resolve, _Resolved

__all__ = ["SAMPLING_METHODS", "SPACINGS", "Parameter", "Sampling", "SweepSpec", "load_study"]

SAMPLING_METHODS: tuple[str, ...] = ("random", "lhs")
"""``[sampling] method`` values: independent uniform samples, or a Latin hypercube."""

SPACINGS: tuple[str, ...] = ("linear", "log")
"""Spacing of a ``range`` or of sampled ``bounds``."""

_TOP = ("study", "system", "excitation", "run", "parameters", "sampling")
_STUDY_KEYS = ("name", "description", "metrics", "chunk_size", "method")
_METHODS = ("time", "spectral")
_LEAF_KEYS = ("values", "range", "bounds", "spacing", "name", "path")
_RANGE_KEYS = ("start", "stop", "num", "spacing")
_SAMPLING_KEYS = ("method", "n", "seed")
_MAX_CHUNK = 1024
_NAME_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")



# ------------------------------------------------------------------------------------------------------------------
# the specification
# ------------------------------------------------------------------------------------------------------------------
@dataclass(frozen=True, kw_only=True)
class Parameter:
    """One swept field of a study.

    Parameters
    ----------
    path : str
        Dotted field path: ``system.mass``, ``system.spring.radius``, ``excitation.frequency``, ``road.speed``,
        ``run.duration`` ... (module docstring) [-].
    values : sequence, optional
        Explicit values (numbers in SI, or quantity strings such as ``"25mm"``; strings for text fields) [SI].
    start, stop : float or str, optional
        Ends of a ``range`` (inclusive), in the field's SI unit [SI] or as quantity strings (``"0.1Hz"``).
    num : int, optional
        Number of values of a ``range`` [-].
    spacing : {"linear", "log"}, optional
        Spacing of a ``range`` or of sampled ``bounds`` [-].
    bounds : (float, float), optional
        Lower and upper bound of a sampled parameter (studies with a ``[sampling]`` table) [SI].
    name : str, optional
        Dataset dimension / coordinate name (default: the last part of the path) [-].
    """

    path: str
    values: tuple[Any, ...] | None = None
    start: Any = None
    stop: Any = None
    num: int | None = None
    spacing: str = "linear"
    bounds: tuple[Any, Any] | None = None
    name: str | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.path, str) or not self.path.strip():
            raise ConfigError(f"a parameter needs a path (e.g. 'excitation.frequency'), got {self.path!r}")
        if self.values is not None and not isinstance(self.values, tuple):
            if isinstance(self.values, (str, bytes)) or not isinstance(self.values, Iterable):
                raise ConfigError(f"parameter {self.path!r}: values must be a list, got {self.values!r}")
            object.__setattr__(self, "values", tuple(self.values))
        if self.bounds is not None and not isinstance(self.bounds, tuple):
            if isinstance(self.bounds, (str, bytes)) or not isinstance(self.bounds, Iterable):
                raise ConfigError(f"parameter {self.path!r}: bounds must be [low, high], got {self.bounds!r}")
            object.__setattr__(self, "bounds", tuple(self.bounds))
        forms = [f for f, on in (("values", self.values is not None), ("range", self.num is not None or
                 self.start is not None or self.stop is not None), ("bounds", self.bounds is not None)) if on]
        if len(forms) != 1:
            raise ConfigError(f"parameter {self.path!r} needs exactly one of values = [...], range = {{start, stop, "
                              f"num, spacing}} or bounds = [low, high] (with [sampling]); got "
                              f"{', '.join(forms) if forms else 'none'}")
        if self.spacing not in SPACINGS:
            raise ConfigError(f"parameter {self.path!r}: unknown spacing {self.spacing!r}; valid: "
                              f"{', '.join(SPACINGS)}")
        if forms[0] == "range":
            missing = [k for k in ("start", "stop", "num") if getattr(self, k) is None]
            if missing:
                raise ConfigError(f"parameter {self.path!r}: range needs start, stop and num; missing "
                                  f"{', '.join(missing)}")
            if isinstance(self.num, bool) or not isinstance(self.num, int) or self.num < 1:
                raise ConfigError(f"parameter {self.path!r}: range num must be an integer >= 1, got {self.num!r}")
        if self.name is not None and (not isinstance(self.name, str) or not _NAME_RE.match(self.name)):
            raise ConfigError(f"parameter {self.path!r}: name must be an identifier (letters, digits, _), got "
                              f"{self.name!r}")

    @property
    def form(self) -> str:
        """``"values"``, ``"range"`` or ``"bounds"`` [-]."""
        if self.values is not None:
            return "values"
        return "bounds" if self.bounds is not None else "range"

    def to_dict(self) -> dict[str, Any]:
        """The parameter's table as in a study file (without the path) [-]."""
        out: dict[str, Any] = {}
        if self.form == "values":
            out["values"] = list(self.values or ())
        elif self.form == "range":
            out["range"] = {"start": self.start, "stop": self.stop, "num": self.num, "spacing": self.spacing}
        else:
            out["bounds"] = list(self.bounds or ())
            if self.spacing != "linear":
                out["spacing"] = self.spacing
        if self.name is not None:
            out["name"] = self.name
        return out


@dataclass(frozen=True, kw_only=True)
class Sampling:
    """A non-grid design: ``n`` points drawn from the parameters' bounds.

    Parameters
    ----------
    method : {"random", "lhs"}
        Independent uniform samples or a Latin hypercube [-].
    n : int
        Number of points [-].
    seed : int
        Seed of ``numpy.random.default_rng`` [-] (recorded in the dataset).
    """

    method: str
    n: int
    seed: int

    def __post_init__(self) -> None:
        if self.method not in SAMPLING_METHODS:
            raise ConfigError(f"unknown [sampling] method {self.method!r}; valid: {', '.join(SAMPLING_METHODS)}")
        if isinstance(self.n, bool) or not isinstance(self.n, int) or self.n < 1:
            raise ConfigError(f"[sampling] n must be an integer >= 1, got {self.n!r}")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ConfigError(f"[sampling] seed must be an integer >= 0, got {self.seed!r}; a sampled design "
                              f"needs a seed to be reproducible")

    def unit_samples(self, d: int) -> np.ndarray:
        """``(n, d)`` samples in the unit cube, deterministic in the seed.

        Parameters
        ----------
        d : int
            Number of parameters [-].

        Returns
        -------
        numpy.ndarray
            Shape ``(n, d)``, values in [0, 1) [-].
        """
        rng = np.random.default_rng(self.seed)
        if self.method == "random":
            return rng.random((self.n, d))
        u = np.empty((self.n, d))
        for j in range(d):
            u[:, j] = (rng.permutation(self.n) + rng.random(self.n)) / self.n
        return u



@dataclass(frozen=True, kw_only=True)
class SweepSpec:
    """A sweep: base tables (as a run config), swept parameters, an optional sampling design, metrics.

    Parameters
    ----------
    name : str
        Study name [-].
    system : mapping
        The ``[system]`` table (:mod:`magspring.io.config` schema) [-].
    excitation : mapping
        The ``[excitation]`` table [-].
    run : mapping, optional
        The ``[run]`` table: duration, method, rtol, output_rate, settle, max_step, max_steps [-].
    parameters : sequence of Parameter
        Swept fields, grid axes in this order [-].
    sampling : Sampling, optional
        A random or Latin-hypercube design instead of a grid [-].
    metrics : sequence of str, optional
        Summary keys to keep (:data:`METRICS`; default :data:`DEFAULT_METRICS`) [-].
    chunk_size : int, optional
        Points per chunk [-] (default: about n/64, between 1 and 1024).
    method : {"time", "spectral"}, optional
        ``[study] method`` [-]: time-domain runs (default) or, for a quarter car on an ISO 8608 road, the spectral
        fast path (each point by its Gaussian equivalent linearisation on the road's level and speed,
        :func:`magspring.spectral.equivalent.equivalent_linearisation`; the metrics that exist spectrally, NaN
        elsewhere, no runs; see :mod:`magspring.studies.sweep.execute`). Not the ``[run] method`` (the integrator).
    description : str, optional
        Free text [-] (not part of the spec hash).
    base_dir : str, optional
        Folder that relative file names (road profiles) are resolved against [-] (not part of the hash).
    source : str, optional
        The study file, if any [-].

    Examples
    --------
    >>> spec = SweepSpec(name="demo", system={"kind": "paper"},
    ...                  excitation={"kind": "sine", "amplitude": 1.0}, run={"duration": 2.0},
    ...                  parameters=[Parameter(path="excitation.frequency", values=[1.0, 2.0])])
    >>> spec.shape
    (2,)
    """

    name: str
    system: Mapping[str, Any] = field(default_factory=dict)
    excitation: Mapping[str, Any] = field(default_factory=dict)
    run: Mapping[str, Any] = field(default_factory=dict)
    parameters: tuple[Parameter, ...] = ()
    sampling: Sampling | None = None
    metrics: tuple[str, ...] | None = None
    chunk_size: int | None = None
    method: str = "time"
    description: str = ""
    base_dir: str | None = None
    source: str | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise ConfigError(f"[study] name must be a non-empty string, got {self.name!r}")
        for tname in ("system", "excitation", "run"):
            t = getattr(self, tname)
            if not isinstance(t, Mapping):
                raise ConfigError(f"[{tname}] must be a table, got {t!r}")
            object.__setattr__(self, tname, copy.deepcopy(dict(t)))
        params = self.parameters
        if isinstance(params, Parameter) or not isinstance(params, Iterable):
            raise ConfigError(f"parameters must be a list of Parameter, got {params!r}")
        params = tuple(params)
        for p in params:
            if not isinstance(p, Parameter):
                raise ConfigError(f"parameters must be Parameter objects, got {p!r}")
        if not params:
            raise ConfigError("a study needs at least one swept parameter: add a [parameters.\"<path>\"] table, e.g. "
                              "[parameters.\"excitation.frequency\"] values = [1, 2, 5]")
        object.__setattr__(self, "parameters", params)
        if self.metrics is not None:
            if isinstance(self.metrics, str) or not isinstance(self.metrics, Iterable):
                raise ConfigError(f"[study] metrics must be a list of names, got {self.metrics!r}")
            object.__setattr__(self, "metrics", tuple(self.metrics))
        if self.chunk_size is not None and (isinstance(self.chunk_size, bool) or not isinstance(self.chunk_size, int)
                                            or self.chunk_size < 1):
            raise ConfigError(f"[study] chunk_size must be an integer >= 1, got {self.chunk_size!r}")
        if not isinstance(self.description, str):
            raise ConfigError(f"[study] description must be a string, got {self.description!r}")
        if not isinstance(self.method, str) or self.method not in _METHODS:
            raise ConfigError(f"[study] method must be one of {', '.join(repr(m) for m in _METHODS)} ('time': "
                              f"time-domain runs, 'spectral': the equivalent linearisation of a quarter car on an ISO "
                              f"8608 road, no runs), got {self.method!r}")
        if self.sampling is not None and not isinstance(self.sampling, Sampling):
            raise ConfigError(f"sampling must be a Sampling, got {self.sampling!r}")
        _ = self._resolved  # static validation: keys, paths, values, ranges, metrics

    # -- construction -----------------------------------------------------------------------------------------
    @classmethod
    def from_toml(cls, path: str | os.PathLike, *, validate: bool = True) -> SweepSpec:
        """Read a study file.

        Parameters
        ----------
        path : str or os.PathLike
            The ``.toml`` study (schema: module docstring) [-].
        validate : bool, optional
            Also build the first point and every value of every axis (errors name the parameter) [-].

        Returns
        -------
        SweepSpec
        """
        from magspring.io.config import read_config_dict

        p = Path(path)
        data = read_config_dict(p)
        return cls.from_dict(data, base_dir=str(p.parent.resolve()), source=str(p), default_name=p.stem,
                             validate=validate)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], *, base_dir: str | None = None, source: str | None = None,
                  default_name: str = "sweep", validate: bool = True) -> SweepSpec:
        """Build a spec from study tables (as read from TOML).

        Parameters
        ----------
        data : mapping
            Tables ``study``, ``system``, ``excitation``, ``run``, ``parameters``, ``sampling`` [-].
        base_dir : str, optional
            Folder relative file names are resolved against [-].
        source : str, optional
            Where the tables came from [-].
        default_name : str, optional
            Study name when ``[study] name`` is absent [-].
        validate : bool, optional
            Build the first point and every axis value (see :meth:`validate`) [-].

        Returns
        -------
        SweepSpec
        """
        if not isinstance(data, Mapping):
            raise ConfigError(f"a study must be a table of tables, got {type(data).__name__}")
        for k in data:
            if k not in _TOP:
                raise ConfigError(f"unknown table [{k}] in the study{suggest(k, _TOP)}; valid tables: "
                                  f"{', '.join(f'[{t}]' for t in _TOP)}")
        study = data.get("study", {})
        if not isinstance(study, Mapping):
            raise ConfigError(f"[study] must be a table, got {study!r}")
        for k in study:
            if k not in _STUDY_KEYS:
                raise ConfigError(f"unknown key {k!r} in [study]{suggest(k, _STUDY_KEYS)}; valid keys: "
                                  f"{', '.join(_STUDY_KEYS)}")
        params = _parameters_from_data(data.get("parameters"))
        samp = data.get("sampling")
        sampling = None
        if samp is not None:
            if not isinstance(samp, Mapping):
                raise ConfigError(f"[sampling] must be a table, got {samp!r}")
            for k in samp:
                if k not in _SAMPLING_KEYS:
                    raise ConfigError(f"unknown key {k!r} in [sampling]{suggest(k, _SAMPLING_KEYS)}; valid keys: "
                                      f"{', '.join(_SAMPLING_KEYS)}")
            missing = [k for k in _SAMPLING_KEYS if k not in samp]
            if missing:
                raise ConfigError(f"[sampling] needs {', '.join(missing)} (e.g. method = \"lhs\", n = 200, seed = 1)")
            sampling = Sampling(method=samp["method"], n=samp["n"], seed=samp["seed"])
        spec = cls(name=study.get("name", default_name), system=data.get("system", {}),
                   excitation=data.get("excitation", {}), run=data.get("run", {}), parameters=params,
                   sampling=sampling, metrics=study.get("metrics"), chunk_size=study.get("chunk_size"),
                   method=study.get("method", "time"),
                   description=study.get("description", ""), base_dir=base_dir, source=source)
        if validate:
            spec.validate()
        return spec

    def to_dict(self) -> dict[str, Any]:
        """The study as tables (what :meth:`to_toml` writes) [-]."""
        study: dict[str, Any] = {"name": self.name}
        if self.description:
            study["description"] = self.description
        if self.metrics is not None:
            study["metrics"] = list(self.metrics)
        if self.chunk_size is not None:
            study["chunk_size"] = self.chunk_size
        if self.method != "time":  # written only when not the default: the hash of a time-domain study is unchanged
            study["method"] = self.method
        out: dict[str, Any] = {"study": study, "system": copy.deepcopy(dict(self.system)),
                               "excitation": copy.deepcopy(dict(self.excitation))}
        if self.run:
            out["run"] = copy.deepcopy(dict(self.run))
        if self.sampling is not None:
            out["sampling"] = {"method": self.sampling.method, "n": self.sampling.n, "seed": self.sampling.seed}
        out["parameters"] = {p.path: p.to_dict() for p in self.parameters}
        return out

    def to_toml(self) -> str:
        """The study as TOML text; ``SweepSpec.from_toml`` of it gives the same spec (same :attr:`hash`) [-]."""
        return tomli_w.dumps(_plain(self.to_dict()))

    @cached_property
    def hash(self) -> str:
        """SHA-256 of the canonical spec (everything but the description, base folder and source) [-]."""
        d = self.to_dict()
        d["study"].pop("description", None)
        text = json.dumps(d, sort_keys=True, separators=(",", ":"), allow_nan=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()

    # -- resolved view ----------------------------------------------------------------------------------------
    @cached_property
    def _resolved(self) -> _Resolved:
        return _resolve(self)

    @property
    def system_kind(self) -> str:
        """``paper``, ``physical`` or ``quarter-car`` [-]."""
        return self._resolved.system_kind

    @property
    def excitation_kind(self) -> str:
        """``sine``, ``noise`` or ``road`` [-]."""
        return self._resolved.excitation_kind

    @property
    def dims(self) -> tuple[str, ...]:
        """Dataset dimensions: the parameter names (grid) or ``("point",)`` (sampled) [-]."""
        r = self._resolved
        return ("point",) if self.sampling is not None else tuple(a.name for a in r.axes)

    @property
    def shape(self) -> tuple[int, ...]:
        """Grid shape (or ``(n,)`` for a sampled design) [-]."""
        return self._resolved.shape

    @property
    def n_points(self) -> int:
        """Number of points [-]."""
        return int(np.prod(self.shape))

    @property
    def metric_names(self) -> tuple[str, ...]:
        """The metrics kept [-]."""
        return self._resolved.metrics

    def point_values(self, i: int) -> dict[str, Any]:
        """Parameter values of point ``i`` by parameter name [SI].

        Parameters
        ----------
        i : int
            Point index in ``[0, n_points)`` [-].

        Returns
        -------
        dict
        """
        r = self._resolved
        if not 0 <= int(i) < self.n_points:
            raise InputError(f"point index {i} is outside 0..{self.n_points - 1}")
        return {a.name: v for a, v in zip(r.axes, r.values_of(int(i)), strict=True)}

    @cached_property
    def chunks(self) -> tuple[np.ndarray, ...]:
        """Point indices of every chunk, by chunk id: deterministic in the spec [-].

        Points that share their run options (and, for a road driven whole, the road and speed that set the
        duration) form a group; each group is cut into ``ceil(len / chunk_size)`` chunks that take its points in
        turn (chunk c holds points c, c + k, c + 2k, ...), so neighbouring, similar-cost points spread over the
        chunks.
        """
        return tuple(_layout(self))

    @property
    def effective_chunk_size(self) -> int:
        """Points per chunk used [-]."""
        if self.chunk_size is not None:
            return self.chunk_size
        return int(min(_MAX_CHUNK, max(1, math.ceil(self.n_points / 64))))

    def validate(self) -> SweepSpec:
        """Build the first point and check every value of every axis; errors name the parameter and value.

        Systems and cheap excitations are built for every axis value (they are cached for the run); road values
        are parsed and range-checked (each road is built when its point runs). Combinations that still fail are
        recorded per point as ``invalid-input``.

        Returns
        -------
        SweepSpec
            ``self``.
        """
        _builder(self).validate()
        return self



def _parameters_from_data(raw: Any) -> tuple[Parameter, ...]:
    """``[parameters."path"]`` / nested tables / ``[[parameters]]`` -> Parameters, in file order."""
    if raw is None:
        return ()
    items: list[tuple[str, Any]] = []
    if isinstance(raw, list):
        for k, t in enumerate(raw):
            if not isinstance(t, Mapping) or "path" not in t:
                raise ConfigError(f"[[parameters]] entry {k + 1} needs path = \"...\" (e.g. path = "
                                  f"\"excitation.frequency\"), got {t!r}")
            items.append((str(t["path"]), {kk: v for kk, v in t.items() if kk != "path"}))
    elif isinstance(raw, Mapping):
        def full(prefix: str) -> bool:  # a complete field path: its table holds the parameter's keys
            parts = prefix.split(".")
            if parts[0] in ("excitation", "run", "road"):
                return len(parts) >= 2
            if parts[0] == "system":
                return len(parts) >= 3 or (len(parts) == 2 and parts[1] not in SUBTABLES)
            return False

        def walk(prefix: str, node: Any) -> None:
            if not isinstance(node, Mapping) or full(prefix) or any(k in node for k in _LEAF_KEYS):
                items.append((prefix, node))
                return
            for k, v in node.items():
                walk(f"{prefix}.{k}" if prefix else str(k), v)

        for k, v in raw.items():
            walk(str(k), v)
    else:
        raise ConfigError(f"[parameters] must be tables (one per swept field), got {raw!r}")
    out = []
    for path, body in items:
        if isinstance(body, list):
            body = {"values": body}
        if not isinstance(body, Mapping):
            raise ConfigError(f"parameter {path!r} must be a table with values = [...] or range = {{...}}, or a "
                              f"list of values, got {body!r}")
        for k in body:
            if k not in _LEAF_KEYS or k == "path":
                valid = [x for x in _LEAF_KEYS if x != "path"]
                raise ConfigError(f"unknown key {k!r} in parameter {path!r}{suggest(k, valid)}; valid keys: "
                                  f"{', '.join(valid)}")
        kw: dict[str, Any] = {"path": path, "name": body.get("name")}
        if "values" in body:
            if not isinstance(body["values"], list):
                raise ConfigError(f"parameter {path!r}: values must be a list, got {body['values']!r}")
            kw["values"] = tuple(body["values"])
        if "range" in body:
            rg = body["range"]
            if not isinstance(rg, Mapping):
                raise ConfigError(f"parameter {path!r}: range must be a table {{start, stop, num, spacing}}, got "
                                  f"{rg!r}")
            for k in rg:
                if k not in _RANGE_KEYS:
                    raise ConfigError(f"unknown key {k!r} in the range of parameter {path!r}; valid keys: "
                                      f"{', '.join(_RANGE_KEYS)}")
            kw.update(start=rg.get("start"), stop=rg.get("stop"), num=rg.get("num"),
                      spacing=rg.get("spacing", "linear"))
            if "spacing" in body:
                raise ConfigError(f"parameter {path!r}: put spacing inside range = {{...}}")
        if "bounds" in body:
            if not isinstance(body["bounds"], list):
                raise ConfigError(f"parameter {path!r}: bounds must be [low, high], got {body['bounds']!r}")
            kw["bounds"] = tuple(body["bounds"])
            kw["spacing"] = body.get("spacing", "linear")
        elif "spacing" in body and "range" not in body:
            raise ConfigError(f"parameter {path!r}: spacing applies to a range (inside range = {{...}}) or to "
                              f"sampled bounds")
        out.append(Parameter(**kw))
    return tuple(out)


def load_study(path: str | os.PathLike) -> SweepSpec:
    """Read and validate a study file (:meth:`SweepSpec.from_toml`).

    Parameters
    ----------
    path : str or os.PathLike
        The ``.toml`` study [-].

    Returns
    -------
    SweepSpec
    """
    return SweepSpec.from_toml(path)


# ------------------------------------------------------------------------------------------------------------------
# TOML out (tomli_w writes the text; the study's values are made plain TOML types first)
# ------------------------------------------------------------------------------------------------------------------
def _plain(v: Any) -> Any:
    """A study value as TOML types (numpy scalars as Python numbers, tuples as lists); anything else raises."""
    if isinstance(v, bool):
        return v
    if isinstance(v, (int, np.integer)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return float(v)
    if isinstance(v, str):
        return v
    if isinstance(v, Mapping):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    raise InputError(f"cannot write {v!r} ({type(v).__name__}) to TOML")
