"""Parameter sweeps at scale: a study file, deterministic chunks, local threads or Dask, a resumable store.

A sweep is a run configuration (the ``[system]``, ``[excitation]`` and ``[run]`` tables of
:mod:`magspring.io.config`, parsed by the same code) plus the parameters that vary and the metrics to keep. Its
points are enumerated in a fixed order and cut into chunks that depend only on the specification, so a run on
local threads, on a Dask cluster and a resumed run compute exactly the same chunks and give the same dataset.
Each chunk runs through :func:`magspring.solve.batch.run_batch` (one compiled, GIL-free call per chunk; no
trajectories are kept); every point records its own status, so one failed point never stops a sweep.

Study file (TOML)
-----------------
::

    [study]
    name = "fig5-grid"                      # default: the file name
    description = "..."                     # free text (not part of the spec hash)
    metrics = ["mean_electrical_power_W",   # summary keys to keep (default: DEFAULT_METRICS); see METRICS
               "mean_abs_relative_acceleration_m_s2"]
    chunk_size = 50                         # points per chunk (default: about n/64, 1..1024)

    [system]                                # exactly as in a run config (kind, preset, overrides, sub-tables)
    kind = "paper"
    [excitation]                            # exactly as in a run config (base values of the swept keys optional)
    kind = "sine"
    [run]                                   # duration, method (auto|dp54|rk4), rtol, output_rate, settle,
    duration = "20s"                        # max_step, max_steps (atol, step and store do not apply to sweeps)

    [parameters."excitation.frequency"]     # one table per swept field, by its dotted path; grid axes in order
    range = { start = "0.1Hz", stop = "10Hz", num = 50, spacing = "log" }
    [parameters."excitation.amplitude"]
    values = [0.1, 1.0, 10.0]               # explicit values (quantity strings allowed: "25mm")

Paths: ``system.<field>`` (``system.mass``, ``system.preset``...), ``system.<table>.<field>``
(``system.spring.radius``, ``system.coil.r_load``, ``system.damping.zeta_e``...), ``excitation.<field>``
(``excitation.frequency``, ``excitation.psd``, ``excitation.seed``...), ``road.<field>`` (the same as
``excitation.<field>`` for a road: ``road.speed``, ``road.iso``, ``road.seed``) and ``run.<option>``
(``run.duration``, ``run.rtol``, ``run.settle``...). Each parameter table takes ``values`` *or* ``range``, and
optionally ``name`` (the dataset dimension; default the last part of the path). The nested form
``[parameters.excitation.frequency]`` and arrays of tables ``[[parameters]]`` with ``path = "..."`` are accepted
too, and ``parameters.excitation.frequency = [1, 2, 3]`` is short for ``values``.

Non-grid designs: a ``[sampling]`` table (``method = "random" | "lhs"``, ``n``, ``seed``) with ``bounds = [lo,
hi]`` (and optional ``spacing = "log"``) in every parameter table; the dataset then has one ``point`` dimension
with the sampled values as coordinates. Latin-hypercube samples use numpy only (one stratified permutation per
parameter from ``numpy.random.default_rng(seed)``), so the design is reproducible from the seed.

Dataset
-------
Grids: one dimension per parameter (coordinates in SI with ``units``), one variable per metric (``units`` and
``long_name`` in its attrs), ``status`` (see :data:`magspring.result.STATUSES`, plus ``invalid-input`` for a
point whose parameters cannot be built and ``error`` for an unexpected failure) and ``message`` (empty when
ok). Attributes: magspring version, spec hash, the study as TOML, parameters, seeds, status counts.

Store
-----
``run_sweep(spec, out=DIR)`` writes ``DIR/manifest.json``, one piece per finished chunk under ``DIR/chunks/``
and ``DIR/result.nc`` (:mod:`magspring.io.sweepstore`); ``resume=True`` skips the finished chunks (and recomputes
a piece whose checksum does not match). A sweep killed at any moment resumes to the same dataset.

Before computing, :func:`estimate_sweep` times one point; a sweep of more than :data:`CONFIRM_POINTS` points or an
estimated :data:`CONFIRM_SECONDS` of computing runs only with ``confirm=True`` (``magspring sweep --yes``).

Executors
---------
Local threads over chunks by default (``workers`` threads, default all CPUs). ``scheduler="tcp://host:8786"``
(or a ``dask.distributed.Client`` or cluster object) submits the chunks with ``client.map`` to a Dask cluster -
LocalCluster, dask-jobqueue (SLURM, PBS...) or a cloud cluster; :func:`run_chunk` is the task, a top-level
function of plain data, so it pickles. Workers are warmed once (import, JIT cache load) before the chunks go out.
"""

from __future__ import annotations

import copy
import datetime as _dt
import hashlib
import json
import math
import os
import re
import sys
import threading
import time
import uuid
from collections import OrderedDict
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from magspring.errors import ConfigError, InputError, PhysicsError, SolverError

__all__ = [
    "CONFIRM_POINTS",
    "CONFIRM_SECONDS",
    "DEFAULT_METRICS",
    "DERIVED_METRICS",
    "METRICS",
    "SAMPLING_METHODS",
    "Parameter",
    "Sampling",
    "SweepSpec",
    "estimate_sweep",
    "load_study",
    "plot_sweep",
    "run_chunk",
    "run_points_on_dask",
    "run_sweep",
    "sweep_summary",
]

SAMPLING_METHODS: tuple[str, ...] = ("random", "lhs")
"""``[sampling] method`` values: independent uniform samples, or a Latin hypercube."""

SPACINGS: tuple[str, ...] = ("linear", "log")
"""Spacing of a ``range`` or of sampled ``bounds``."""

SWEEP_STATUSES: dict[str, str] = {
    "invalid-input": "the point's parameters could not be built into a system/excitation (message says why)",
    "error": "an unexpected error while running the point (message says which)",
}
"""Statuses a sweep adds to :data:`magspring.result.STATUSES`."""

_TOP = ("study", "system", "excitation", "run", "parameters", "sampling")
_STUDY_KEYS = ("name", "description", "metrics", "chunk_size")
_RUN_KEYS = ("duration", "method", "rtol", "output_rate", "settle", "max_step", "max_steps")
_RUN_NOT_IN_SWEEPS = {"atol": "the batch engine uses the default absolute tolerances (1e-3 x rtol x scale)",
                      "step": "the batch engine chooses the RK4 step from the input and the fastest mode",
                      "store": "sweeps never keep trajectories"}
_LEAF_KEYS = ("values", "range", "bounds", "spacing", "name", "path")
_RANGE_KEYS = ("start", "stop", "num", "spacing")
_SAMPLING_KEYS = ("method", "n", "seed")
_ROAD_DURATION_KEYS = ("speed", "length", "dx", "file", "repeat")
_MAX_CHUNK = 1024
CONNECT_TIMEOUT_S = 10.0
"""How long to try reaching a Dask scheduler address [s]."""
_NAME_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


# ------------------------------------------------------------------------------------------------------------------
# metrics
# ------------------------------------------------------------------------------------------------------------------
def _metric_catalogue() -> dict[str, tuple[str, str]]:
    cat: dict[str, tuple[str, str]] = {}
    for key, desc in (("input", "power delivered by the excitation"),
                      ("electrical", "electrical dissipation c_e v^2 (or i^2 R with a coil)"),
                      ("mechanical", "mechanical damping dissipation"), ("dissipated", "total dissipation"),
                      ("load", "power into the load resistor"),
                      ("recoverable", "recoverable power after the efficiency chain")):
        cat[f"mean_{key}_power_W"] = ("W", f"mean {desc}")
    stats = {"mean": "mean", "mean_abs": "mean magnitude", "rms": "RMS", "peak": "peak magnitude"}
    for sig, desc in (("relative_acceleration", "relative acceleration y''"),
                      ("body_acceleration", "absolute body acceleration"),
                      ("base_acceleration", "base acceleration")):
        for st, sd in stats.items():
            cat[f"{st}_{sig}_m_s2"] = ("m/s^2", f"{sd} of the {desc}")
    cat["peak_electrical_power_W"] = ("W", "peak electrical power")
    for st in ("mean", "mean_abs", "rms", "peak"):
        cat[f"{st}_eq11_power_W"] = ("W", f"{stats[st]} of the paper's Eq. (11) power (not harvestable)")
    for which in ("gap", "deviation"):
        for st in ("mean", "rms", "peak"):
            cat[f"{st}_eq13_power_{which}_W"] = ("W", f"{stats[st]} of the paper's Eq. (13) power, y = {which}")
    for st in ("mean_abs", "rms", "peak"):
        cat[f"{st}_relative_velocity_m_s"] = ("m/s", f"{stats[st]} of the relative velocity")
    cat.update({
        "samples_averaged": ("1", "samples in the averaging window"),
        "min_gap_m": ("m", "smallest gap to the bottom magnet"),
        "max_gap_m": ("m", "largest gap to the bottom magnet"),
        "max_travel_m": ("m", "largest excursion from the static gap"),
        "gap_margin_m": ("m", "smallest distance to either fixed magnet"),
        "peak_magnetic_force_N": ("N", "largest net magnet (spring) force reached"),
        "near_contact": ("1", "1 where the run came within the near-contact threshold of a magnet, else 0"),
        "near_contact_threshold_m": ("m", "near-contact threshold used (simulate's near_contact)"),
        "near_contact_side": ("", "magnet approached within the threshold: bottom or top (near contact only)"),
        "a_w_m_s2": ("m/s^2", "ISO 2631-1 Wk-weighted RMS of the absolute body acceleration"),
        "vdv_m_s175": ("m/s^1.75", "ISO 2631-1 vibration dose value"),
        "crest_factor_weighted": ("1", "crest factor of the weighted body acceleration"),
        "mean_eq11_recoverable_W": ("W", "efficiency chain x mean Eq. (11) power"),
        "mean_eq13_gap_recoverable_W": ("W", "efficiency chain x mean Eq. (13) power, y = gap"),
        "mean_eq13_deviation_recoverable_W": ("W", "efficiency chain x mean Eq. (13) power, y = deviation"),
        "contact_time_s": ("s", "time of magnet contact (NaN: none)"),
        "contact_speed_m_per_s": ("m/s", "relative speed at contact"),
        "contact_side": ("", "magnet touched: bottom or top"),
        "radicand_negative_time_s": ("s", "time the paper's Eq. (9) radicand turned negative (rule 'stop')"),
        "eq9_radicand_negative_fraction": ("1", "share of samples with a negative Eq. (9) radicand"),
        "bump_stop_first_s": ("s", "first time on an end stop"),
        "bump_stop_samples": ("1", "averaged samples on an end stop"),
        "bump_stop_events": ("1", "separate end-stop engagements (counted on the output samples)"),
        "mean_total_dissipation_W": ("W", "mean total dissipation: suspension (mechanical, electrical, end stops) "
                                          "and tyre damping; what the road bound limits"),
        "equilibrium_gap_m": ("m", "static gap"),
        "paper_comfort_band": ("", "paper Table 1 band of mean |y''|"),
        "iso_comfort_band": ("", "ISO 2631-1 band of a_w"),
        "duration_s": ("s", "simulated time reached"),
        "ledger_residual_rel": ("1", "relative residual of the energy ledger"),
        "mean_tyre_dissipation_W": ("W", "mean tyre damping dissipation (quarter car)"),
        "rms_dynamic_tyre_force_N": ("N", "RMS dynamic tyre force (quarter car)"),
        "static_tyre_load_N": ("N", "static tyre load (quarter car)"),
        "tyre_load_ratio_rms": ("1", "RMS dynamic tyre force / static load (quarter car)"),
        "tyre_liftoff_samples": ("1", "samples with the tyre off the road (quarter car)"),
        "tyre_liftoff_first_s": ("s", "first tyre lift-off (quarter car)"),
        "tyre_liftoff_events": ("1", "separate tyre lift-offs (quarter car; counted on the output samples)"),
    })
    return cat


METRICS: dict[str, tuple[str, str]] = _metric_catalogue()
"""Summary keys a sweep can keep -> (units, description). Quarter-car-only keys are listed in
:data:`QUARTER_CAR_METRICS`; the string-valued ones in :data:`STRING_METRICS`."""

STRING_METRICS: tuple[str, ...] = ("contact_side", "paper_comfort_band", "iso_comfort_band", "near_contact_side")
"""Metrics stored as strings (empty where the summary has None)."""

QUARTER_CAR_METRICS: tuple[str, ...] = ("mean_tyre_dissipation_W", "rms_dynamic_tyre_force_N", "static_tyre_load_N",
                                        "tyre_load_ratio_rms", "tyre_liftoff_samples", "tyre_liftoff_first_s",
                                        "tyre_liftoff_events")
"""Metrics only the quarter car has."""

DERIVED_METRICS: dict[str, tuple[str, str]] = {
    "road_bound_W": ("W", "road bound pi^2 k_t Gd(n0) n0^2 V: mean total dissipation of a linear quarter car on an "
                          "ISO 8608 road with w = 2 (Zuo & Zhang 2013); NaN for a measured profile"),
}
"""Metrics a sweep computes beside the engine's summary (quarter car on a synthetic ISO 8608 road)."""

DEFAULT_METRICS: tuple[str, ...] = (
    "mean_electrical_power_W", "mean_load_power_W", "mean_recoverable_power_W", "mean_dissipated_power_W",
    "peak_electrical_power_W", "mean_abs_relative_acceleration_m_s2", "rms_body_acceleration_m_s2", "a_w_m_s2",
    "max_travel_m", "contact_time_s",
)
"""Metrics kept when ``[study] metrics`` is not given (plus ``rms_dynamic_tyre_force_N`` and
``tyre_load_ratio_rms`` for the quarter car)."""

_ALWAYS = {"status": ("", "run status (ok, contact, radicand-negative, ..., invalid-input, error)"),
           "message": ("", "what happened at a point that is not ok (empty when ok)")}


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
        from magspring.io.config import _suggest

        if not isinstance(data, Mapping):
            raise ConfigError(f"a study must be a table of tables, got {type(data).__name__}")
        for k in data:
            if k not in _TOP:
                raise ConfigError(f"unknown table [{k}] in the study{_suggest(k, _TOP)}; valid tables: "
                                  f"{', '.join(f'[{t}]' for t in _TOP)}")
        study = data.get("study", {})
        if not isinstance(study, Mapping):
            raise ConfigError(f"[study] must be a table, got {study!r}")
        for k in study:
            if k not in _STUDY_KEYS:
                raise ConfigError(f"unknown key {k!r} in [study]{_suggest(k, _STUDY_KEYS)}; valid keys: "
                                  f"{', '.join(_STUDY_KEYS)}")
        params = _parameters_from_data(data.get("parameters"))
        samp = data.get("sampling")
        sampling = None
        if samp is not None:
            if not isinstance(samp, Mapping):
                raise ConfigError(f"[sampling] must be a table, got {samp!r}")
            for k in samp:
                if k not in _SAMPLING_KEYS:
                    raise ConfigError(f"unknown key {k!r} in [sampling]{_suggest(k, _SAMPLING_KEYS)}; valid keys: "
                                      f"{', '.join(_SAMPLING_KEYS)}")
            missing = [k for k in _SAMPLING_KEYS if k not in samp]
            if missing:
                raise ConfigError(f"[sampling] needs {', '.join(missing)} (e.g. method = \"lhs\", n = 200, seed = 1)")
            sampling = Sampling(method=samp["method"], n=samp["n"], seed=samp["seed"])
        spec = cls(name=study.get("name", default_name), system=data.get("system", {}),
                   excitation=data.get("excitation", {}), run=data.get("run", {}), parameters=params,
                   sampling=sampling, metrics=study.get("metrics"), chunk_size=study.get("chunk_size"),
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
        return _dump_toml(self.to_dict())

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
        from magspring.io.config import _SUBTABLES

        def full(prefix: str) -> bool:  # a complete field path: its table holds the parameter's keys
            parts = prefix.split(".")
            if parts[0] in ("excitation", "run", "road"):
                return len(parts) >= 2
            if parts[0] == "system":
                return len(parts) >= 3 or (len(parts) == 2 and parts[1] not in _SUBTABLES)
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
                from magspring.io.config import _suggest

                valid = [x for x in _LEAF_KEYS if x != "path"]
                raise ConfigError(f"unknown key {k!r} in parameter {path!r}{_suggest(k, valid)}; valid keys: "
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


def _field_spec(path: str, sys_kind: str, exc_kind: str) -> tuple[tuple[str, ...], str, tuple[str, str], str]:
    """(table path, key, (parser, unit), role) of a parameter path, or a ConfigError naming the valid paths."""
    from magspring.io.config import (
        _EXCITATION_FIELDS,
        _RUN,
        _SUBTABLES,
        _SYSTEM_FIELDS,
        _SYSTEM_TABLES,
        _suggest,
    )

    parts = path.split(".")
    root = parts[0]
    if root == "road":
        if exc_kind != "road":
            raise ConfigError(f"parameter {path!r}: road.* paths need [excitation] kind = \"road\" (this study's "
                              f"excitation is {exc_kind!r}); use excitation.* paths")
        parts = ["excitation", *parts[1:]]
        root = "excitation"
    if root == "system":
        fields = _SYSTEM_FIELDS[sys_kind]
        tables = _SYSTEM_TABLES[sys_kind]
        if len(parts) == 2:
            key = parts[1]
            if key == "preset":
                return ("system",), key, ("str", ""), "system"
            if key in fields:
                return ("system",), key, fields[key], "system"
            valid = ["preset", *fields, *(f"{t}.<field>" for t in tables)]
            raise ConfigError(f"parameter {path!r}: unknown system field {key!r} for kind {sys_kind!r}"
                              f"{_suggest(key, list(fields))}; valid: system.{', system.'.join(valid)}")
        if len(parts) == 3:
            tab, key = parts[1], parts[2]
            if tab not in tables:
                raise ConfigError(f"parameter {path!r}: unknown table [system.{tab}] for kind {sys_kind!r}"
                                  f"{_suggest(tab, tables)}; valid tables: {', '.join(tables)}")
            spec = _SUBTABLES[tab]
            if key not in spec:
                raise ConfigError(f"parameter {path!r}: unknown key {key!r} in [system.{tab}]"
                                  f"{_suggest(key, list(spec))}; valid keys: {', '.join(spec)}")
            return ("system", tab), key, spec[key], "system"
    elif root == "excitation" and len(parts) == 2:
        key = parts[1]
        spec = _EXCITATION_FIELDS[exc_kind]
        if key not in spec:
            raise ConfigError(f"parameter {path!r}: unknown field {key!r} for excitation kind {exc_kind!r}"
                              f"{_suggest(key, list(spec))}; valid: excitation.{', excitation.'.join(spec)}")
        return ("excitation",), key, spec[key], "excitation"
    elif root == "run" and len(parts) == 2:
        key = parts[1]
        if key not in _RUN_KEYS:
            why = f" ({_RUN_NOT_IN_SWEEPS[key]})" if key in _RUN_NOT_IN_SWEEPS else _suggest(key, _RUN_KEYS)
            raise ConfigError(f"parameter {path!r}: run option {key!r} cannot be swept{why}; valid: "
                              f"run.{', run.'.join(_RUN_KEYS)}")
        return ("run",), key, _RUN[key], "run"
    raise ConfigError(f"parameter path {path!r} is not a field path; write system.<field>, system.<table>.<field>, "
                      f"excitation.<field>, road.<field> or run.<option> (e.g. excitation.frequency, "
                      f"system.spring.radius, road.speed)")


def _unit_of(unit: str) -> str:
    u = unit.strip()
    return u[1:-1] if u.startswith("[") and u.endswith("]") else u


def _resolve(spec: SweepSpec) -> _Resolved:
    from magspring.io.config import (
        EXCITATION_KINDS,
        SYSTEM_KINDS,
        _Ctx,
        _parse,
        _suggest,
    )

    sys_kind = spec.system.get("kind", "physical")
    if sys_kind not in SYSTEM_KINDS:
        raise ConfigError(f"unknown [system] kind {sys_kind!r}{_suggest(str(sys_kind), SYSTEM_KINDS)}; valid kinds: "
                          f"{', '.join(SYSTEM_KINDS)}")
    exc_kind = spec.excitation.get("kind")
    if exc_kind is None:
        raise ConfigError("the study has no [excitation] kind; add [excitation] kind = \"sine\", \"noise\" or "
                          "\"road\" (and its fixed fields)")
    if exc_kind not in EXCITATION_KINDS:
        raise ConfigError(f"unknown [excitation] kind {exc_kind!r}{_suggest(str(exc_kind), EXCITATION_KINDS)}; valid "
                          f"kinds: {', '.join(EXCITATION_KINDS)}")
    for k in spec.run:
        if k in _RUN_NOT_IN_SWEEPS:
            raise ConfigError(f"[run] {k} does not apply to sweeps ({_RUN_NOT_IN_SWEEPS[k]}); remove it")
        if k not in _RUN_KEYS:
            raise ConfigError(f"unknown key {k!r} in [run]{_suggest(k, _RUN_KEYS)}; valid keys for a sweep: "
                              f"{', '.join(_RUN_KEYS)}")
    if spec.run.get("method") == "reference":
        raise ConfigError("[run] method = \"reference\" (scipy) is not available in sweeps; use auto, dp54 or rk4")
    ctx = _Ctx(None, Path(spec.base_dir) if spec.base_dir else None)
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
            return _parse(ctx, ".".join(table), key, v, (parser, unit))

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


def _check_metrics(metrics: tuple[str, ...] | None, sys_kind: str) -> tuple[str, ...]:
    from magspring.io.config import _suggest

    two = sys_kind == "quarter-car"
    if metrics is None:
        base = DEFAULT_METRICS + (("rms_dynamic_tyre_force_N", "tyre_load_ratio_rms") if two else ())
        return tuple(base)
    if not metrics:
        raise ConfigError("[study] metrics is empty; list the summary keys to keep (or remove it for the defaults)")
    valid = [m for m in METRICS if two or m not in QUARTER_CAR_METRICS] + (list(DERIVED_METRICS) if two else [])
    out: list[str] = []
    for m in metrics:
        if not isinstance(m, str):
            raise ConfigError(f"[study] metrics must be names (strings), got {m!r}")
        if m in ("status", "message"):
            continue  # always kept
        if m not in METRICS and m not in DERIVED_METRICS:
            raise ConfigError(f"unknown metric {m!r} in [study] metrics{_suggest(m, valid)}; valid metrics: "
                              f"{', '.join(valid)}")
        if (m in QUARTER_CAR_METRICS or m in DERIVED_METRICS) and not two:
            raise ConfigError(f"metric {m!r} in [study] metrics applies to the quarter car only (this study's "
                              f"system is {sys_kind!r})")
        if m in out:
            raise ConfigError(f"metric {m!r} is listed twice in [study] metrics")
        out.append(m)
    return tuple(out)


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


# ------------------------------------------------------------------------------------------------------------------
# building points (one builder per spec and process; caches systems and excitations)
# ------------------------------------------------------------------------------------------------------------------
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
        from magspring.io.config import _Ctx

        self.spec = spec
        self.r = spec._resolved
        self.ctx = _Ctx({(".".join(a.table), a.key): f"parameter {a.path!r}" for a in self.r.axes},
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
        from magspring.io.config import _system

        key = tuple(vals[j] for j in self.sys_ix)
        hit = self.systems.get(key)
        if hit is None:
            t = self._table(self.spec.system, [self.r.axes[j] for j in self.sys_ix], key)
            hit = _system(self.ctx, t)[0]
            self.systems.put(key, hit)
        return hit

    def run_fields(self, vals: Sequence[Any]) -> dict[str, Any]:
        from magspring.io.config import _RUN, _fields

        key = tuple(vals[j] for j in self.run_ix)
        hit = self.runs.get(key)
        if hit is None:
            t = self._table(self.spec.run, [self.r.axes[j] for j in self.run_ix], key)
            hit = _fields(self.ctx, "run", t, _RUN)
            self.runs.put(key, hit)
        return hit

    def excitation(self, vals: Sequence[Any], run: Mapping[str, Any]) -> tuple[Any, float, float | None]:
        from magspring.io.config import _excitation

        key = (tuple(vals[j] for j in self.exc_ix), run.get("duration"), run.get("output_rate"))
        hit = self.excitations.get(key)
        if hit is None:
            t = self._table(self.spec.excitation, [self.r.axes[j] for j in self.exc_ix], key[0])
            body = {k: v for k, v in t.items()}
            exc, road, duration = _excitation(self.ctx, self.r.excitation_kind, body, run.get("duration"), dict(run))
            gd0 = getattr(road, "meta", {}).get("gd0_m3") if road is not None else None
            hit = (exc, float(duration), None if gd0 is None else float(gd0))
            self.excitations.put(key, hit)
        return hit

    def build(self, vals: Sequence[Any]) -> _Point:
        from magspring.io.config import _run_options

        run = self.run_fields(vals)
        system = self.system(vals)
        exc, duration, gd0 = self.excitation(vals, run)
        opts = _run_options(self.ctx, run, duration, self.r.excitation_kind, exc)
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
        results = _run_group(key, [m[1] for m in members])
        for (k, _pt), res in zip(members, results, strict=True):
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
# the sweep
# ------------------------------------------------------------------------------------------------------------------
class _Tracker:
    """Counts points and failures, drives an optional rich progress bar."""

    def __init__(self, total: int, done: int, failed: int, show: bool, label: str) -> None:
        self.total, self.done, self.failed = total, done, failed
        self.start_done = done
        self.t0 = time.perf_counter()
        self.bar = None
        if show:
            from rich.console import Console
            from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

            self.bar = Progress(TextColumn("[bold]{task.description}"), BarColumn(),
                                TextColumn("{task.completed}/{task.total} points"),
                                TextColumn("failed {task.fields[failed]}"),
                                TextColumn("{task.fields[rate]} pts/s"), TimeElapsedColumn(),
                                TextColumn("ETA"), TimeRemainingColumn(), transient=False,
                                console=Console(stderr=True))
            self.bar.start()
            self.task = self.bar.add_task(label, total=total, completed=done, failed=failed, rate="-")

    def add(self, n: int, failed: int) -> None:
        self.done += n
        self.failed += failed
        if self.bar is not None:
            dt = time.perf_counter() - self.t0
            rate = (self.done - self.start_done) / dt if dt > 0 else 0.0
            self.bar.update(self.task, completed=self.done, failed=self.failed, rate=f"{rate:.4g}")

    def note(self, msg: str) -> None:
        """One line of information above the bar (or on stderr without one)."""
        if self.bar is not None:
            self.bar.console.print(f"magspring: {msg}", markup=False, highlight=False)
        else:
            sys.stderr.write(f"magspring: {msg}\n")

    def stop(self) -> None:
        if self.bar is not None:
            self.bar.stop()


CONFIRM_POINTS = 1_000_000
"""Sweeps of more points than this (still to compute) run only when confirmed (``confirm=True`` / ``--yes``)."""

CONFIRM_SECONDS = 600.0
"""Sweeps estimated to compute for longer than this run only when confirmed (``confirm=True`` / ``--yes``) [s]."""


def _fmt_duration(s: float) -> str:
    if s < 1.0:
        return f"{s * 1e3:.3g} ms"
    if s < 120.0:
        return f"{s:.3g} s"
    if s < 7200.0:
        return f"{s / 60:.3g} min"
    if s < 2 * 86400.0:
        return f"{s / 3600:.3g} h"
    return f"{s / 86400:.3g} days"


def _points_stored(spec: SweepSpec, out: str | os.PathLike) -> int:
    """Points of the chunk pieces already in a sweep folder (cheap: the manifest's layout and a listing)."""
    from magspring.io.sweepstore import CHUNKS_DIR, read_manifest

    try:
        man = read_manifest(out)
        if man.get("spec_hash") != spec.hash:
            return 0
        sizes = [int(n) for n in man.get("chunk_points", [])]
        names = os.listdir(Path(out).expanduser() / CHUNKS_DIR)
    except (InputError, OSError, TypeError, ValueError):
        return 0
    done = 0
    for name in names:
        m = re.match(r"^chunk-(\d{6,})\.nc$", name)
        if m and int(m.group(1)) < len(sizes):
            done += sizes[int(m.group(1))]
    return min(done, spec.n_points)


def _calibrate(spec: SweepSpec) -> tuple[float | None, int | None]:
    """Run time of one point of the study [s] and its index (after a brief warm-up run); (None, None) if none ran."""
    from magspring.solve.batch import run_batch

    b = _builder(spec)
    n = spec.n_points
    for i in dict.fromkeys((n // 2, 0, n - 1)):
        try:
            pt = b.build(b.r.values_of(int(i)))
        except Exception:  # an invalid point: try another
            continue
        o = pt.options
        try:  # loads the compiled kernels, so that the timing is the point's own
            run_batch([(pt.system, pt.excitation)], min(0.05, o.duration), workers=1, method=o.method)
        except Exception:
            pass
        key = (o.duration, o.method, o.rtol, o.output_rate, o.settle, o.max_step, o.max_steps)
        t0 = time.perf_counter()
        res = _run_group(key, [pt])
        dt = time.perf_counter() - t0
        if res and not isinstance(res[0], BaseException):
            return dt, int(i)
    return None, None


def estimate_sweep(spec: SweepSpec | str | os.PathLike, out: str | os.PathLike | None = None, *,
                   resume: bool = False, workers: int | None = None, scheduler: Any = None,
                   calibrate: bool = True) -> dict[str, Any]:
    """Estimate the work of a sweep before running it: points to compute x the run time of one calibration point.

    Parameters
    ----------
    spec : SweepSpec or path
        The study (or its TOML file) [-].
    out : str or os.PathLike, optional
        Its output folder; with ``resume`` the points of the chunk pieces stored there are not counted [-].
    resume : bool, optional
        The sweep continues the one stored in ``out`` [-].
    workers : int, optional
        Local threads (default: all CPUs) [-].
    scheduler : optional
        A Dask scheduler: the estimate is then the serial compute time (the cluster's size is not known) [-].
    calibrate : bool, optional
        Time one point (the middle one, after a short warm-up run); without it only the point count is known [-].

    Returns
    -------
    dict
        ``n_points``, ``n_todo`` (points still to compute), ``seconds_per_point`` [s] (None if not calibrated),
        ``calibration_point``, ``parallel`` (threads used; None with Dask), ``estimated_cpu_s`` and
        ``estimated_wall_s`` [s] (None if not calibrated), ``needs_confirm`` (more than :data:`CONFIRM_POINTS`
        points or more than :data:`CONFIRM_SECONDS` of estimated wall time) and ``summary`` (one line of text).
    """
    if not isinstance(spec, SweepSpec):
        spec = SweepSpec.from_toml(spec)
    n = spec.n_points
    n_todo = n - (_points_stored(spec, out) if (resume and out is not None) else 0)
    if scheduler is not None:
        parallel = None
    else:
        nw = int(workers or os.cpu_count() or 1)
        parallel = max(1, min(nw, math.ceil(n_todo / spec.effective_chunk_size)))
    if calibrate and n_todo > 0:
        from magspring.solve.jit import announce_compile

        announce_compile()  # the calibration run is the first kernel call of a fresh install: say why it waits
    t_pt, i_pt = _calibrate(spec) if (calibrate and n_todo > 0) else (None, None)
    cpu = None if t_pt is None else n_todo * t_pt
    wall = None if cpu is None else cpu / (parallel or 1)
    needs = n_todo > CONFIRM_POINTS or (wall is not None and wall > CONFIRM_SECONDS)
    what = f"{n_todo:,} of {n:,} points to compute" if n_todo != n else f"{n:,} points to compute"
    if wall is None:
        summary = f"{what} (no calibration run)"
    else:
        where = f"on {parallel} thread{'s' if parallel != 1 else ''}" if parallel else "serially (Dask: divide by " \
                                                                                      "its worker threads)"
        summary = (f"{what}, estimated {_fmt_duration(wall)} {where} ({_fmt_duration(t_pt)} per point, from a "
                   f"calibration run of point {i_pt})")
    return {"n_points": n, "n_todo": int(n_todo), "seconds_per_point": t_pt, "calibration_point": i_pt,
            "parallel": parallel, "estimated_cpu_s": cpu, "estimated_wall_s": wall, "needs_confirm": bool(needs),
            "summary": summary}


def _confirm_hint(est: Mapping[str, Any]) -> str:
    why = (f"more than {CONFIRM_POINTS:,} points" if est["n_todo"] > CONFIRM_POINTS
           else f"more than {_fmt_duration(CONFIRM_SECONDS)} of computing")
    return f"this sweep has {est['summary']}; that is {why}"


def run_sweep(spec: SweepSpec | str | os.PathLike, out: str | os.PathLike | None = None, *, scheduler: Any = None,
              workers: int | None = None, resume: bool = False, overwrite: bool = False, progress: bool = True,
              on_chunk: Callable[[int, int, int], None] | None = None, confirm: bool = False):
    """Run a sweep and return its dataset; with ``out``, store it (resumable) under that folder.

    Before computing, the work is estimated (:func:`estimate_sweep`: the points still to compute x the run time of
    one calibration point); a sweep of more than :data:`CONFIRM_POINTS` points or more than
    :data:`CONFIRM_SECONDS` of estimated computing is refused unless ``confirm=True``.

    Parameters
    ----------
    spec : SweepSpec or path
        The study (or its TOML file) [-].
    out : str or os.PathLike, optional
        Output folder: ``manifest.json``, ``chunks/`` and ``result.nc`` (:mod:`magspring.io.sweepstore`) [-].
        Without it the sweep runs in memory.
    scheduler : str, dask Client or cluster, optional
        Dask scheduler address (``"tcp://host:8786"``), client or cluster; default: local threads [-].
    workers : int, optional
        Local threads (default: all CPUs); ignored with a scheduler [-].
    resume : bool, optional
        Continue the sweep stored in ``out`` (same spec): finished chunks are read, not recomputed [-].
    overwrite : bool, optional
        Clear an existing sweep folder first [-].
    progress : bool, optional
        Show a progress bar (points done, failures, rate, ETA) [-].
    on_chunk : callable, optional
        Called as ``on_chunk(points_done, points_total, failures)`` after each chunk [-].
    confirm : bool, optional
        Run a large sweep without the estimate and its refusal (``magspring sweep --yes``) [-].

    Returns
    -------
    xarray.Dataset
        One dimension per parameter (grids) or ``point`` (sampled), one variable per metric, ``status`` and
        ``message``; units and provenance in attrs.

    Raises
    ------
    InputError
        For bad arguments, a folder that cannot be used (:meth:`magspring.io.sweepstore.SweepStore.open`), or a
        large sweep without ``confirm=True``.

    Warns
    -----
    magspring.io.sweepstore.SweepStoreWarning
        When a stored chunk piece is damaged (it is recomputed, never used).
    """
    import magspring

    if not isinstance(spec, SweepSpec):
        spec = SweepSpec.from_toml(spec)
    else:
        spec.validate()
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise InputError(f"workers must be an integer >= 1, got {workers!r}")
    if (resume or overwrite) and out is None:
        raise InputError("resume and overwrite need an output folder (out=DIR / --out DIR)")
    if resume and overwrite:
        raise InputError("give either --resume (continue the stored sweep) or --overwrite (start over), not both")
    if not confirm:
        est = estimate_sweep(spec, out, resume=resume, workers=workers, scheduler=scheduler)
        if est["needs_confirm"]:
            raise InputError(f"{_confirm_hint(est)}: pass confirm=True (magspring sweep --yes) to run it, or make "
                             f"the study smaller (fewer values, a shorter run.duration)")
    nw = int(workers or os.cpu_count() or 1)
    chunks = spec.chunks
    session = uuid.uuid4().hex[:12]
    units = _units(spec)
    records: dict[int, dict[str, Any]] = {}
    store = None
    t0 = time.perf_counter()
    executor = {"executor": "dask", "scheduler": str(scheduler)} if scheduler is not None else {
        "executor": "threads", "workers": nw}
    if out is not None:
        from magspring.io.sweepstore import SweepStore

        meta = {"study": spec.name, "spec": spec.to_dict(), "spec_toml": spec.to_toml(),
                "chunk_size": spec.effective_chunk_size, "session_info": executor}
        store, records = SweepStore.open(out, spec_hash=spec.hash, version=magspring.__version__, chunks=chunks,
                                         units=units, meta=meta, session=session, resume=resume,
                                         overwrite=overwrite)
    todo = [c for c in range(len(chunks)) if c not in records]
    failed0 = sum(int(np.sum(r["strings"]["status"] != "ok")) for r in records.values())
    done0 = sum(len(r["points"]) for r in records.values())
    tracker = _Tracker(spec.n_points, done0, failed0, bool(progress), spec.name)
    lock = threading.Lock()
    from magspring.solve.jit import compile_announcer

    announcer = compile_announcer(tracker.note)
    announcer.__enter__()  # a first compile while the bar runs is said inside it (closed with the tracker)

    def sink(rec: dict[str, Any]) -> None:
        with lock:
            if store is not None:
                store.write_chunk(rec)
            records[int(rec["chunk_id"])] = rec
            nf = int(np.sum(rec["strings"]["status"] != "ok"))
            tracker.add(len(rec["points"]), nf)
            if on_chunk is not None:
                on_chunk(tracker.done, tracker.total, tracker.failed)

    status: str | None = "failed"
    try:
        if todo:
            if scheduler is not None:
                executor.update(_dask_executor(spec, todo, scheduler, sink))
            else:
                _local_executor(spec, todo, nw, sink)
        ds = _assemble(spec, records, units)
        ds.attrs["wall_time_s"] = float(time.perf_counter() - t0)
        ds.attrs["chunks_computed"] = len(todo)
        ds.attrs["chunks_reused"] = len(chunks) - len(todo)
        if store is not None:
            store.finish(ds, records)
            ds.attrs["result_file"] = str(Path(store.path) / "result.nc")
        status = None
        return ds
    except KeyboardInterrupt:
        status = "interrupted"
        raise
    finally:
        announcer.__exit__(None, None, None)
        tracker.stop()
        if store is not None:
            store.close(status)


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
        data_vars[m] = (dims, F[m].reshape(shape), {"units": u, "long_name": ln})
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


# ------------------------------------------------------------------------------------------------------------------
# maps
# ------------------------------------------------------------------------------------------------------------------
def plot_sweep(source: Any, out_dir: str | os.PathLike | None = None, *, metrics: Sequence[str] | None = None,
               dpi: int = 110) -> list[Path]:
    """Draw maps of a 2-D sweep (line plots of a 1-D one, scatter maps of a 2-parameter sampled design).

    Points that are not ok are drawn grey. Axes use log scales where the parameter was log-spaced; colour
    scales are logarithmic for positive metrics that span more than three decades.

    Parameters
    ----------
    source : xarray.Dataset or path
        A sweep dataset, a ``result.nc`` or a sweep folder [-].
    out_dir : str or os.PathLike, optional
        Folder for the PNG files (default: ``plots/`` in the sweep folder) [-].
    metrics : sequence of str, optional
        Metrics to draw (default: every numeric one) [-].
    dpi : int, optional
        Resolution [dots per inch].

    Returns
    -------
    list of pathlib.Path
        The files written (one per metric, plus ``status.png``).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    from magspring.io.results import atomic_savefig, read_result

    base: Path | None = None
    if isinstance(source, (str, os.PathLike)):
        p = Path(source)
        if p.is_dir():
            base = p
            p = p / "result.nc"
            if not p.is_file():
                raise InputError(f"{str(base)!r} has no result.nc yet (the sweep is not finished); finish it with "
                                 f"magspring sweep STUDY.toml --out {base} --resume")
        else:
            base = p.parent
        ds = read_result(p)
    else:
        ds = source
    if out_dir is None:
        if base is None:
            raise InputError("give out_dir=... to plot a dataset that did not come from a sweep folder")
        out_dir = base / "plots"
    od = Path(out_dir)
    od.mkdir(parents=True, exist_ok=True)
    dims = list(ds["status"].dims)
    ok = np.asarray(ds["status"].values).astype(str) == "ok"
    names = [m for m in (metrics or list(ds.data_vars)) if m in ds.data_vars and ds[m].dtype.kind == "f"]
    if metrics:
        bad = [m for m in metrics if m not in names]
        if bad:
            raise InputError(f"cannot plot {bad}: not numeric metrics of this sweep; numeric metrics: "
                             f"{', '.join(m for m in ds.data_vars if ds[m].dtype.kind == 'f')}")
    sampled = dims == ["point"]
    pnames = [c for c in ds.coords if c != "point" and ds[c].dims == ("point",)] if sampled else dims
    if (not sampled and len(dims) > 2) or (sampled and len(pnames) != 2) or (not sampled and not dims):
        raise InputError(f"maps need a 1-D or 2-D grid or a 2-parameter sampled design; this sweep has dimensions "
                         f"{dims} - select a slice in Python (ds.sel(...)) and plot it")

    def label(c: str) -> str:
        u = ds[c].attrs.get("units", "")
        return f"{c} [{u}]" if u else c

    def logscale(c: str) -> bool:
        return ds[c].attrs.get("spacing") == "log"

    written: list[Path] = []
    title = ds.attrs.get("study", "sweep")
    for m in [*names, "status"]:
        fig, ax = plt.subplots(figsize=(6.4, 4.8))
        try:
            if m == "status":
                codes, inv = np.unique(np.asarray(ds["status"].values).astype(str), return_inverse=True)
                z = inv.reshape(ds["status"].shape).astype(float)
                cmap = plt.get_cmap("tab10", max(len(codes), 1))
                norm = None
            else:
                z = np.asarray(ds[m].values, dtype=float).copy()
                z[~ok] = np.nan
                cmap = plt.get_cmap("viridis").with_extremes(bad="0.8")
                fin = z[np.isfinite(z)]
                norm = (LogNorm(vmin=fin.min(), vmax=fin.max()) if fin.size and fin.min() > 0 and
                        fin.max() / fin.min() > 1e3 else None)
            if sampled:
                x, y = (np.asarray(ds[c].values, dtype=float) for c in pnames)
                sc = ax.scatter(x, y, c=z, cmap=cmap, norm=norm, s=18, edgecolors="none", plotnonfinite=True)
                ax.set_xlabel(label(pnames[0]))
                ax.set_ylabel(label(pnames[1]))
                if logscale(pnames[0]):
                    ax.set_xscale("log")
                if logscale(pnames[1]):
                    ax.set_yscale("log")
                cb = fig.colorbar(sc, ax=ax)
            elif len(dims) == 1:
                x = np.asarray(ds[dims[0]].values)
                if m == "status":
                    ax.plot(x, z, "o")
                    ax.set_yticks(range(len(codes)), codes)
                else:
                    ax.plot(x, z, "o-", ms=3)
                    if norm is not None:
                        ax.set_yscale("log")
                    ax.set_ylabel(f"{m} [{ds[m].attrs.get('units', '')}]")
                ax.set_xlabel(label(dims[0]))
                if logscale(dims[0]) and x.dtype.kind in "fi":
                    ax.set_xscale("log")
                cb = None
            else:
                xcoord, ycoord = dims  # x: first parameter, y: second
                x = np.asarray(ds[xcoord].values)
                y = np.asarray(ds[ycoord].values)
                z = z.T
                if x.dtype.kind in "OU" or y.dtype.kind in "OU":
                    mesh = ax.imshow(z, cmap=cmap, norm=norm, aspect="auto", origin="lower")
                    ax.set_xticks(range(len(x)), [str(v) for v in x])
                    ax.set_yticks(range(len(y)), [str(v) for v in y])
                else:
                    mesh = ax.pcolormesh(x, y, np.ma.masked_invalid(z), cmap=cmap, norm=norm, shading="nearest")
                    if logscale(xcoord):
                        ax.set_xscale("log")
                    if logscale(ycoord):
                        ax.set_yscale("log")
                ax.set_xlabel(label(xcoord))
                ax.set_ylabel(label(ycoord))
                cb = fig.colorbar(mesh, ax=ax)
            if cb is not None:
                if m == "status":
                    cb.set_ticks(range(len(codes)))
                    cb.set_ticklabels(list(codes))
                else:
                    cb.set_label(f"{m} [{ds[m].attrs.get('units', '')}]")
            ax.set_title(f"{title}: {m}" + ("" if m == "status" or ok.all() else " (grey: not ok)"), fontsize=9)
            fig.tight_layout()
            written.append(atomic_savefig(fig, od / f"{m}.png", dpi=dpi))
        finally:
            plt.close(fig)
    return written


# ------------------------------------------------------------------------------------------------------------------
# TOML writer (the study format only: tables of scalars, lists and inline tables)
# ------------------------------------------------------------------------------------------------------------------
_BARE = re.compile(r"^[A-Za-z0-9_-]+$")


def _key(k: str) -> str:
    return k if _BARE.match(k) else json.dumps(k)


def _val(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        f = float(v)
        if math.isnan(f):
            return "nan"
        if math.isinf(f):
            return "inf" if f > 0 else "-inf"
        r = repr(f)
        return r if any(c in r for c in ".en") else f"{r}.0"
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, Mapping):
        return "{ " + ", ".join(f"{_key(str(k))} = {_val(x)}" for k, x in v.items()) + " }"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_val(x) for x in v) + "]"
    raise InputError(f"cannot write {v!r} ({type(v).__name__}) to TOML")


def _dump_toml(data: Mapping[str, Any]) -> str:
    lines: list[str] = []

    def table(name: str, t: Mapping[str, Any]) -> None:
        scalars = {k: v for k, v in t.items() if not isinstance(v, Mapping)}
        subs = {k: v for k, v in t.items() if isinstance(v, Mapping)}
        if scalars or not subs:
            lines.append(f"[{name}]")
            lines.extend(f"{_key(str(k))} = {_val(v)}" for k, v in scalars.items())
            lines.append("")
        for k, v in subs.items():
            table(f"{name}.{_key(str(k))}", v)

    for tname in ("study", "system", "excitation", "run", "sampling"):
        if tname in data:
            table(tname, data[tname])
    for path, body in data.get("parameters", {}).items():
        lines.append(f"[parameters.{json.dumps(path)}]")
        lines.extend(f"{_key(str(k))} = {_val(v)}" for k, v in body.items())
        lines.append("")
    return "\n".join(lines)
