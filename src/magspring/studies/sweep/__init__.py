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

Maps of a finished sweep are drawn by :func:`magspring.report.sweep_plots.plot_sweep` (``magspring sweep --plot``).

Modules
-------
:mod:`~magspring.studies.sweep.spec` (the study format, TOML in and out), :mod:`~magspring.studies.sweep.metrics`
(what a sweep can keep), :mod:`~magspring.studies.sweep.resolve` (axes, grid or samples, chunks),
:mod:`~magspring.studies.sweep.build` (points -> systems and excitations through :mod:`magspring.io.build`),
:mod:`~magspring.studies.sweep.execute` (one chunk; local threads; Dask), :mod:`~magspring.studies.sweep.store`
(the sweep folder), :mod:`~magspring.studies.sweep.assemble` (the dataset) and
:mod:`~magspring.studies.sweep.run` (the estimate and the orchestration).
"""

from __future__ import annotations

from magspring._moved import moved_names
from magspring.studies.sweep.assemble import sweep_summary
from magspring.studies.sweep.execute import CONNECT_TIMEOUT_S as CONNECT_TIMEOUT_S
from magspring.studies.sweep.execute import run_chunk, run_points_on_dask
from magspring.studies.sweep.metrics import DEFAULT_METRICS, DERIVED_METRICS, METRICS
from magspring.studies.sweep.metrics import QUARTER_CAR_METRICS as QUARTER_CAR_METRICS
from magspring.studies.sweep.metrics import STRING_METRICS as STRING_METRICS
from magspring.studies.sweep.metrics import SWEEP_STATUSES as SWEEP_STATUSES
from magspring.studies.sweep.run import CONFIRM_POINTS, CONFIRM_SECONDS, confirm_hint, estimate_sweep, run_sweep
from magspring.studies.sweep.spec import SAMPLING_METHODS, Parameter, Sampling, SweepSpec, load_study
from magspring.studies.sweep.spec import SPACINGS as SPACINGS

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
    "confirm_hint",
    "estimate_sweep",
    "load_study",
    "run_chunk",
    "run_points_on_dask",
    "run_sweep",
    "sweep_summary",
]

# plotting moved up to the report layer; the old path still resolves it (with a DeprecationWarning)
_MOVED = {"plot_sweep": "magspring.report.sweep_plots"}
__getattr__ = moved_names(__name__, _MOVED)
