"""Write and read simulation results atomically: NetCDF (xarray, h5netcdf engine) or CSV with a JSON sidecar.

Every writer here goes through one rule (DESIGN.md section 3, *Files*): the data are written to a temporary file
in the destination's own directory and moved into place with :func:`os.replace`, so a reader sees either the old
file or the complete new one, and an interrupted or failed write leaves no partial file behind.

Formats (chosen by the extension of the path):

* ``.nc``: NetCDF-4 via :meth:`xarray.Dataset.to_netcdf` with the ``h5netcdf`` engine (h5netcdf and h5py are
  declared dependencies: :func:`netcdf_engine`). One variable per signal
  over the ``time`` coordinate [s], each with ``units`` and ``long_name`` attributes. Global attributes: the status,
  message and method, every scalar summary metric and ledger term under its own name (units in the names), and
  JSON text for everything nested: ``summary_json``, ``ledger_json``, ``stats_json``, ``meta_json`` (provenance:
  model choices, excitation, tolerances, seeds, version), ``system_json`` and ``provenance_json``.
* ``.csv``: a column ``time [s]`` and one column per signal ``name [unit]``; the summary, ledger, statistics,
  metadata and provenance go to a sidecar ``<name>.summary.json`` next to it (``run.csv`` ->
  ``run.summary.json``).
"""

from __future__ import annotations

import dataclasses
import datetime as _dt
import json
import math
import os
import sys
import tempfile
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from magspring.errors import InputError
from magspring.result import SIGNALS, SimulationResult

__all__ = [
    "RESULT_FORMATS",
    "atomic_savefig",
    "atomic_write",
    "atomic_write_bytes",
    "atomic_write_text",
    "check_output_path",
    "netcdf_engine",
    "read_result",
    "result_json",
    "result_to_dataset",
    "sidecar_path",
    "to_jsonable",
    "write_dataset",
    "write_result",
]

RESULT_FORMATS: dict[str, str] = {
    ".nc": "NetCDF-4 (xarray, h5netcdf engine): signals over time with units; summary, ledger, provenance in attrs",
    ".csv": "CSV: time and signals with units in the headers, plus a <name>.summary.json sidecar",
}
"""Result file formats by extension."""

FIGURE_FORMATS: tuple[str, ...] = (".png", ".pdf", ".svg")
"""Figure file formats accepted by :func:`atomic_savefig`."""


# ------------------------------------------------------------------------------------------------------------------
# atomic writes
# ------------------------------------------------------------------------------------------------------------------
def check_output_path(path: str | os.PathLike, *, formats: tuple[str, ...] | None = None,
                      what: str = "output") -> Path:
    """Validate an output path before any work is done.

    Parameters
    ----------
    path : str or os.PathLike
        Destination file [-].
    formats : tuple of str, optional
        Accepted extensions (lower case, with the dot) [-]; default any.
    what : str, optional
        What the file is, for the error message [-].

    Returns
    -------
    pathlib.Path
        The path.

    Raises
    ------
    InputError
        If the path is a directory, its folder does not exist, or its extension is not one of ``formats``.
    """
    if not isinstance(path, (str, os.PathLike)) or not str(path):
        raise InputError(f"{what} path must be a non-empty file name, got {path!r}")
    p = Path(path)
    if formats is not None and p.suffix.lower() not in formats:
        raise InputError(
            f"unknown {what} format {p.suffix or '(no extension)'!r} in {str(p)!r}; valid extensions: "
            f"{', '.join(formats)}"
        )
    if p.is_dir():
        raise InputError(f"{what} path {str(p)!r} is a directory; refusing to overwrite it - give a file name")
    folder = p.parent
    if not folder.is_dir():
        raise InputError(f"folder {str(folder)!r} for the {what} file does not exist; create it first")
    return p


def _umask_mode() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def atomic_write(path: str | os.PathLike, writer: Callable[[Path], Any]) -> Path:
    """Run ``writer(tmp_path)`` on a temporary file next to ``path``, then move it into place atomically.

    Parameters
    ----------
    path : str or os.PathLike
        Destination file [-]; an existing file is replaced, a directory is refused.
    writer : callable
        Called with the temporary path (same directory, same extension); it must write the complete file there [-].

    Returns
    -------
    pathlib.Path
        The destination.

    Notes
    -----
    If ``writer`` raises (or the process is interrupted with KeyboardInterrupt), the temporary file is removed
    and the destination is left as it was.
    """
    p = check_output_path(path)
    fd, tmp_name = tempfile.mkstemp(prefix=f".{p.name}.", suffix=f".tmp{p.suffix}", dir=p.parent)
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        writer(tmp)
        try:
            with open(tmp, "rb+") as fh:
                os.fsync(fh.fileno())
        except OSError:  # pragma: no cover - fsync unsupported (some network file systems)
            pass
        os.chmod(tmp, _umask_mode())
        os.replace(tmp, p)
    except BaseException:
        try:
            tmp.unlink()
        except FileNotFoundError:
            pass
        raise
    return p


def atomic_write_bytes(path: str | os.PathLike, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (temporary file in the same directory + :func:`os.replace`).

    Parameters
    ----------
    path : str or os.PathLike
        Destination file [-].
    data : bytes
        Content [-].

    Returns
    -------
    pathlib.Path
        The destination.
    """
    if not isinstance(data, (bytes, bytearray, memoryview)):
        raise InputError(f"data must be bytes, got {type(data).__name__}; use atomic_write_text for str")

    def _w(tmp: Path) -> None:
        with open(tmp, "wb") as fh:
            fh.write(data)

    return atomic_write(path, _w)


def atomic_write_text(path: str | os.PathLike, text: str, encoding: str = "utf-8") -> Path:
    """Write ``text`` to ``path`` atomically (temporary file in the same directory + :func:`os.replace`).

    Parameters
    ----------
    path : str or os.PathLike
        Destination file [-].
    text : str
        Content [-].
    encoding : str, optional
        Text encoding [-] (default UTF-8).

    Returns
    -------
    pathlib.Path
        The destination.
    """
    if not isinstance(text, str):
        raise InputError(f"text must be a str, got {type(text).__name__}; use atomic_write_bytes for bytes")
    return atomic_write_bytes(path, text.encode(encoding))


def atomic_savefig(fig: Any, path: str | os.PathLike, *, dpi: int = 120) -> Path:
    """Save a matplotlib figure atomically as PNG, PDF or SVG (format from the extension).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure [-].
    path : str or os.PathLike
        Destination ``.png``, ``.pdf`` or ``.svg`` [-].
    dpi : int, optional
        Resolution of raster output [dots per inch].

    Returns
    -------
    pathlib.Path
        The destination.
    """
    p = check_output_path(path, formats=FIGURE_FORMATS, what="figure")
    return atomic_write(p, lambda tmp: fig.savefig(tmp, format=p.suffix.lower()[1:], dpi=dpi))


def netcdf_engine() -> str:
    """The xarray NetCDF engine: ``"h5netcdf"`` (h5netcdf and h5py are core dependencies).

    Returns
    -------
    str
        Engine name [-].

    Raises
    ------
    InputError
        If h5netcdf or h5py cannot be imported (a broken installation).
    """
    try:
        import h5netcdf  # noqa: F401
        import h5py  # noqa: F401
    except ImportError as exc:
        raise InputError(
            f"writing or reading NetCDF needs h5netcdf and h5py, dependencies of magspring that cannot be imported "
            f"here ({exc}); reinstall them (pip install h5netcdf h5py) or write CSV instead (a .csv path)"
        ) from None
    return "h5netcdf"


# ------------------------------------------------------------------------------------------------------------------
# JSON and attribute helpers
# ------------------------------------------------------------------------------------------------------------------
def to_jsonable(obj: Any, *, omit_none: bool = False) -> Any:
    """``obj`` as plain JSON data: numpy scalars and arrays to numbers and lists, dataclasses to dicts,
    non-finite floats to None, anything else unknown to its ``repr``.

    Parameters
    ----------
    obj : object
        Value to convert [-].
    omit_none : bool, optional
        Leave out mapping (and dataclass) entries whose value is None or non-finite - a quantity that does not
        apply - instead of writing them as JSON null; list items keep their place [-].

    Returns
    -------
    object
        JSON-serialisable value.
    """
    if obj is None or isinstance(obj, (str, bool)):
        return obj
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        f = float(obj)
        return f if math.isfinite(f) else None
    if isinstance(obj, Mapping):
        items = ((str(k), to_jsonable(v, omit_none=omit_none)) for k, v in obj.items())
        return {k: v for k, v in items if not (omit_none and v is None)}
    if isinstance(obj, (list, tuple, set, frozenset)):
        return [to_jsonable(v, omit_none=omit_none) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist(), omit_none=omit_none)
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        out: dict[str, Any] = {"type": type(obj).__name__}
        for f in dataclasses.fields(obj):
            v = to_jsonable(getattr(obj, f.name), omit_none=omit_none)
            if not (omit_none and v is None):
                out[f.name] = v
        return out
    if isinstance(obj, os.PathLike):
        return os.fspath(obj)
    return repr(obj)


def _json(obj: Any) -> str:
    return json.dumps(to_jsonable(obj), allow_nan=False, sort_keys=False)


def _attr_value(v: Any) -> Any:
    """A NetCDF-storable attribute value, or None to skip (nested values become JSON text)."""
    if v is None:
        return None
    if isinstance(v, (bool, np.bool_)):
        return int(v)
    if isinstance(v, (str, int, float, np.integer, np.floating)):
        return v
    if isinstance(v, np.ndarray) and v.dtype.kind in "iuf" and v.ndim == 1:
        return v
    return _json(v)


def _sanitize_attrs(attrs: Mapping[str, Any]) -> dict[str, Any]:
    out = {}
    for k, v in attrs.items():
        a = _attr_value(v)
        if a is not None:
            out[str(k)] = a
    return out


def sidecar_path(path: str | os.PathLike) -> Path:
    """The JSON sidecar of a CSV result: ``run.csv`` -> ``run.summary.json`` [-].

    Parameters
    ----------
    path : str or os.PathLike
        Path of the CSV result [-].
    """

    p = Path(path)
    return p.with_name(f"{p.stem}.summary.json")


def _provenance(extra: Mapping[str, Any] | None) -> dict[str, Any]:
    from magspring import __version__

    prov = {
        "magspring_version": __version__,
        "created_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "python": sys.version.split()[0],
        "writer": "magspring.io.results.write_result",
    }
    try:
        prov["netcdf_engine"] = netcdf_engine()
    except InputError:
        prov["netcdf_engine"] = None
    if extra:
        prov.update(dict(extra))
    return prov


def _system_info(system: Any) -> Any:
    desc = getattr(system, "describe", None)
    info: dict[str, Any] = {"type": type(system).__name__}
    if callable(desc):
        try:
            info["describe"] = desc()
        except Exception as exc:
            info["describe_error"] = repr(exc)
    info["parameters"] = to_jsonable(system)
    return info


def _record(result: SimulationResult, provenance: Mapping[str, Any] | None) -> dict[str, Any]:
    """Everything except the trajectories, as JSON-ready data (entries that do not apply are omitted, not null)."""
    rec = {
        "status": result.status,
        "message": result.message,
        "method": result.method,
        "flags": list(result.flags),
        "summary": result.summary,
        "ledger": result.ledger.as_dict(),
        "stats": result.stats,
        "meta": result.meta,
        "system": _system_info(result.system),
        "signals": {k: {"unit": SIGNALS[k][0], "description": SIGNALS[k][1]} for k in result.signals},
        "provenance": _provenance(provenance),
    }
    return to_jsonable(rec, omit_none=True)


def result_json(result: SimulationResult, *, provenance: Mapping[str, Any] | None = None,
                indent: int | None = 2) -> str:
    """A result's status, message, flags, summary, ledger, statistics, metadata and system as JSON text.

    The same record as the CSV sidecar (:func:`write_result`): SI units in the keys, no trajectories, and no null
    values - a quantity that does not apply to the run (no contact time for a run without contact, a ledger
    residual that is not finite) is omitted.

    Parameters
    ----------
    result : SimulationResult
        The run [-].
    provenance : mapping, optional
        Extra provenance merged into ``provenance`` [-].
    indent : int, optional
        JSON indentation [characters] (None: one line).

    Returns
    -------
    str
        JSON text [-].
    """
    if not isinstance(result, SimulationResult):
        raise InputError(f"result must be a magspring SimulationResult, got {type(result).__name__}")
    return json.dumps(_record(result, provenance), indent=indent, allow_nan=False)


# ------------------------------------------------------------------------------------------------------------------
# results
# ------------------------------------------------------------------------------------------------------------------
def result_to_dataset(result: SimulationResult, *, provenance: Mapping[str, Any] | None = None):
    """A SimulationResult as an :class:`xarray.Dataset` ready for NetCDF (all attributes storable).

    Parameters
    ----------
    result : SimulationResult
        The run [-].
    provenance : mapping, optional
        Extra provenance (config file, command line...) merged into ``provenance_json`` [-].

    Returns
    -------
    xarray.Dataset
        Signals over ``time`` [s] with ``units``/``long_name``; global attributes as described in the module
        docstring.
    """
    import xarray as xr

    if not isinstance(result, SimulationResult):
        raise InputError(f"result must be a magspring SimulationResult, got {type(result).__name__}")
    time = np.asarray(result.time, dtype=float)
    data_vars = {}
    for k, v in result.signals.items():
        unit, desc = SIGNALS.get(k, ("", k))
        data_vars[k] = ("time", np.asarray(v, dtype=float), {"units": unit, "long_name": desc})
    ds = xr.Dataset(data_vars, coords={"time": ("time", time, {"units": "s", "long_name": "simulated time"})})
    rec = _record(result, provenance)
    attrs: dict[str, Any] = {"title": "magspring simulation result", "status": result.status,
                             "message": result.message, "method": result.method}
    if result.flags:
        attrs["flags"] = ", ".join(result.flags)
    for k, v in {**result.summary, **result.ledger.as_dict()}.items():
        if k in attrs:
            continue
        if isinstance(v, (bool, np.bool_, int, float, str, np.integer, np.floating)):
            attrs[k] = _attr_value(v)
    attrs.update({
        "summary_json": _json(rec["summary"]),
        "ledger_json": _json(rec["ledger"]),
        "stats_json": _json(rec["stats"]),
        "meta_json": _json(rec["meta"]),
        "system_json": _json(rec["system"]),
        "provenance_json": _json(rec["provenance"]),
        "magspring_version": rec["provenance"]["magspring_version"],
        "created_utc": rec["provenance"]["created_utc"],
    })
    ds.attrs.update(attrs)
    return ds


def write_dataset(ds: Any, path: str | os.PathLike) -> Path:
    """Write an :class:`xarray.Dataset` to NetCDF-4 atomically (h5netcdf engine).

    Attributes that NetCDF cannot store (None, dicts, lists, booleans) are converted: None is dropped, booleans
    become 0/1, nested values become JSON text. The dataset itself is not modified.

    Parameters
    ----------
    ds : xarray.Dataset
        The data [-].
    path : str or os.PathLike
        Destination ``.nc`` file [-].

    Returns
    -------
    pathlib.Path
        The destination.
    """
    import xarray as xr

    if not isinstance(ds, xr.Dataset):
        raise InputError(f"write_dataset needs an xarray.Dataset, got {type(ds).__name__}")
    p = check_output_path(path, formats=(".nc",), what="dataset")
    out = ds.copy(deep=False)
    out.attrs = _sanitize_attrs(ds.attrs)
    for name in list(out.variables):
        out[name].attrs = _sanitize_attrs(ds[name].attrs)
    engine = netcdf_engine()
    return atomic_write(p, lambda tmp: out.to_netcdf(tmp, engine=engine))


def write_result(result: SimulationResult, path: str | os.PathLike, *,
                 provenance: Mapping[str, Any] | None = None) -> Path:
    """Write a SimulationResult atomically to NetCDF (``.nc``) or CSV (``.csv`` + ``.summary.json`` sidecar).

    Parameters
    ----------
    result : SimulationResult
        The run [-]; a run with ``store=False`` writes its summary with an empty time axis.
    path : str or os.PathLike
        Destination; the extension chooses the format (:data:`RESULT_FORMATS`) [-].
    provenance : mapping, optional
        Extra provenance (config file, command line...) [-].

    Returns
    -------
    pathlib.Path
        The destination (for CSV the sidecar is :func:`sidecar_path` of it).

    Raises
    ------
    InputError
        Unknown extension, a directory as the path, or a missing folder.
    """
    if not isinstance(result, SimulationResult):
        raise InputError(f"result must be a magspring SimulationResult, got {type(result).__name__}")
    p = check_output_path(path, formats=tuple(RESULT_FORMATS), what="result")
    if p.suffix.lower() == ".nc":
        return write_dataset(result_to_dataset(result, provenance=provenance), p)
    return _write_csv(result, p, provenance)


def _write_csv(result: SimulationResult, p: Path, provenance: Mapping[str, Any] | None) -> Path:
    import pandas as pd

    side = sidecar_path(p)
    if side.is_dir():
        raise InputError(f"sidecar path {str(side)!r} is a directory; refusing to overwrite it")
    cols = {f"{k} [{SIGNALS.get(k, ('-',))[0]}]": np.asarray(v, dtype=float) for k, v in result.signals.items()}
    df = pd.DataFrame(cols, index=pd.Index(np.asarray(result.time, dtype=float), name="time [s]"))
    text = result_json(result, provenance=provenance) + "\n"

    # the CSV is complete in its temporary file before the sidecar moves into place; the CSV follows it, so a
    # failure while writing either leaves neither a partial CSV nor a partial sidecar
    def _csv(tmp: Path) -> None:
        def _side(tmp_side: Path) -> None:
            tmp_side.write_text(text, encoding="utf-8")

        df.to_csv(tmp, float_format="%.10g")
        atomic_write(side, _side)

    return atomic_write(p, _csv)


def read_result(path: str | os.PathLike):
    """Read a result written by :func:`write_result`.

    Parameters
    ----------
    path : str or os.PathLike
        A ``.nc`` or ``.csv`` result file [-].

    Returns
    -------
    xarray.Dataset or pandas.DataFrame
        NetCDF: the dataset, loaded into memory (the file is closed); decode the JSON attributes with
        ``json.loads(ds.attrs["meta_json"])``. CSV: a DataFrame indexed by ``time [s]`` with ``name [unit]``
        columns; the sidecar's content (if present) is in ``df.attrs`` (``status``, ``summary``, ``ledger``,
        ``meta``, ...).
    """
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in RESULT_FORMATS:
        raise InputError(
            f"unknown result format {p.suffix or '(no extension)'!r} in {str(p)!r}; valid extensions: "
            f"{', '.join(RESULT_FORMATS)}"
        )
    if not p.is_file():
        raise InputError(f"result file {str(p)!r} does not exist (or is not a file)")
    if suffix == ".nc":
        import xarray as xr

        with xr.open_dataset(p, engine=netcdf_engine(), decode_timedelta=False) as ds:
            return ds.load()
    import pandas as pd

    df = pd.read_csv(p, index_col=0)
    side = sidecar_path(p)
    if side.is_file():
        df.attrs.update(json.loads(side.read_text(encoding="utf-8")))
    return df
