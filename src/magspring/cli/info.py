"""``magspring info``: version, presets and their sources, force laws, integrators, and the numba cache."""

from __future__ import annotations

import os
import platform
import tempfile
from importlib import metadata
from pathlib import Path
from typing import Annotated, Any

import typer

from magspring.cli.app import app
from magspring.cli.common import console, print_json

__all__ = ["bundled_road_names", "info_cmd", "info_report", "numba_cache_status"]

_FORCE_LAW_NOTES = {
    "exact": "surface-charge model of coaxial cylinders, tabulated in the compiled solvers (physical default)",
    "dipole": "dipole approximation with -2/(y+h)^2 (Vokoun et al. 2009); diverges at contact",
    "paper": "the paper's Eq. (1) as printed, with +2/(y+h)^2",
}
_METHOD_NOTES = {
    "auto": "dop853 for sinusoids on smooth systems at rtol <= 1e-6, else dp54; rk4 for sampled inputs (noise, roads)",
    "dop853": "compiled adaptive DOP853 (Hairer), order 8 with a 7th-order dense output and PI step control",
    "dp54": "compiled adaptive Dormand-Prince 5(4), a step-for-step clone of scipy's RK45",
    "rk4": "compiled fixed-step RK4 on the input's sample grid (subdivided to resolve the fastest mode)",
    "reference": "scipy.integrate.solve_ivp(method='RK45') with a Python right-hand side (slow; the check)",
}
_DEPENDENCIES = ("numpy", "scipy", "numba", "xarray", "h5netcdf", "pandas", "matplotlib", "typer", "rich")


def numba_cache_status() -> dict[str, Any]:
    """Where numba caches the compiled kernels, whether that folder is writable, and how many are cached.

    Returns
    -------
    dict
        ``cache_dir`` [-], ``writable`` (bool), ``cached_index_files`` (count of the kernels' ``*.nbi`` index files),
        ``NUMBA_CACHE_DIR`` (the environment override, or None) and ``note``.
    """
    env = os.environ.get("NUMBA_CACHE_DIR") or None
    path: str | None = None
    try:
        from magspring.solve import kernels as K

        path = getattr(getattr(K.integrate_rk4, "stats", None), "cache_path", None)
        if path is None:
            path = str(Path(K.__file__).parent / "__pycache__")
    except Exception as exc:  # report, never fail
        return {"cache_dir": None, "writable": False, "cached_index_files": 0, "NUMBA_CACHE_DIR": env,
                "note": f"could not inspect the kernels: {exc!r}"}
    p = Path(path)
    writable = False
    probe_dir = p if p.exists() else next((q for q in p.parents if q.exists()), None)
    if probe_dir is not None and os.access(probe_dir, os.W_OK):
        try:
            fd, name = tempfile.mkstemp(prefix=".magspring-probe-", dir=probe_dir)
            os.close(fd)
            os.unlink(name)
            writable = True
        except OSError:
            writable = False
    n = len(list(p.glob("*.nbi"))) if p.is_dir() else 0
    note = ("compiled kernels are reused across processes" if writable else
            "not writable: every new process recompiles the kernels (~10-20 s); set NUMBA_CACHE_DIR to a "
            "writable folder")
    return {"cache_dir": str(p), "writable": writable, "cached_index_files": n, "NUMBA_CACHE_DIR": env,
            "note": note}


# --- bundled road data ------------------------------------------------------------------------------------------
# magspring.io.roads.bundled_roads() -> {name: (path, description)} is being added in another change; it is looked
# up with getattr so `magspring info` works whether or not it exists yet. Once it has landed, this can call it
# directly.
def bundled_road_names() -> list[str] | None:
    """Names of the road data bundled with magspring, or None if this version cannot list them.

    Returns
    -------
    list of str or None
        The keys of ``magspring.io.roads.bundled_roads()`` [-], in its order.
    """
    try:
        from magspring.io import roads as io_roads

        listing = getattr(io_roads, "bundled_roads", None)
        return None if listing is None else [str(name) for name in listing()]
    except Exception:  # report, never fail
        return None


def info_report() -> dict[str, Any]:
    """Everything ``magspring info`` prints, as one dict.

    Returns
    -------
    dict
        ``version``, ``python``, ``platform``, ``dependencies`` (versions), ``presets`` (name, kind, description,
        source), ``bundled_roads`` (names, or None if this version cannot list them), ``force_laws``,
        ``integrators``, ``excitation_kinds``, ``system_kinds``, ``result_formats`` and ``numba_cache``.
    """
    from magspring import __version__
    from magspring.io.config import EXCITATION_KINDS, SYSTEM_KINDS
    from magspring.io.results import RESULT_FORMATS
    from magspring.physics.magnets import FORCE_MODELS
    from magspring.presets import get_preset, preset_kind, preset_names, preset_source
    from magspring.solve.api import METHODS

    deps = {}
    for d in _DEPENDENCIES:
        try:
            deps[d] = metadata.version(d)
        except metadata.PackageNotFoundError:
            deps[d] = None
    presets = []
    for name in preset_names():
        obj = get_preset(name)
        presets.append({
            "name": name,
            "kind": preset_kind(name),
            "description": getattr(obj, "description", None) or type(obj).__name__,
            "source": preset_source(name),
        })
    return {
        "version": __version__,
        "python": platform.python_version(),
        "platform": platform.platform(),
        "dependencies": deps,
        "presets": presets,
        "bundled_roads": bundled_road_names(),
        "force_laws": [{"name": m, "description": _FORCE_LAW_NOTES.get(m, "")} for m in FORCE_MODELS],
        "integrators": [{"name": m, "description": _METHOD_NOTES.get(m, "")} for m in METHODS],
        "system_kinds": list(SYSTEM_KINDS),
        "excitation_kinds": list(EXCITATION_KINDS),
        "result_formats": dict(RESULT_FORMATS),
        "numba_cache": numba_cache_status(),
    }


@app.command("info")
def info_cmd(
    json_out: Annotated[bool, typer.Option("--json", help="print one JSON object")] = False,
) -> None:
    """Version, presets with their sources, force laws, integrators and whether numba's cache is writable."""
    rep = info_report()
    if json_out:
        print_json(rep)
        return
    from rich.table import Table
    from rich.text import Text

    # the console has markup off (units such as "[m]" are text): style with a Text, never with [b] tags
    console.print(Text(f"magspring {rep['version']}", style="bold"),
                  f"- Python {rep['python']} on {rep['platform']}")
    console.print("dependencies: " + ", ".join(f"{k} {v or 'missing'}" for k, v in rep["dependencies"].items()))
    t = Table(title="presets", show_header=True, header_style="bold")
    t.add_column("name")
    t.add_column("kind")
    t.add_column("source")
    for p in rep["presets"]:
        t.add_row(p["name"], p["kind"], p["source"])
    console.print(t)
    roads = rep["bundled_roads"]
    console.print("bundled roads: " + (", ".join(roads) if roads else "-" if roads is not None else
                                       "(this version cannot list them)"))
    for title, rows in (("force laws", rep["force_laws"]), ("integrators (--method)", rep["integrators"])):
        t = Table(title=title, show_header=True, header_style="bold")
        t.add_column("name")
        t.add_column("description")
        for r in rows:
            t.add_row(r["name"], r["description"])
        console.print(t)
    c = rep["numba_cache"]
    state = "writable" if c["writable"] else "NOT writable"
    console.print(f"numba cache: {c['cache_dir']} ({state}; {c['cached_index_files']} kernel index files) - "
                  f"{c['note']}")
