"""Helpers shared by the CLI commands: unit parsing, JSON output, tables."""

from __future__ import annotations

import json
import math
import sys
from typing import Any

import numpy as np
from rich.console import Console
from rich.table import Table

from magspring.errors import InputError
from magspring.units import parse_quantity

# a terminal gets its own width; pipes and files (logs, CI) get a width that fits the wide comparison tables
# markup is off: units such as "[m/s^2]" are text, not rich style tags
console = Console(highlight=False, soft_wrap=True, markup=False, width=None if sys.stdout.isatty() else 180)


def refuse_overwriting_input(target: str | None, option: str, inputs: dict[str, str | None]) -> None:
    """Refuse an output path that names one of the command's input files (it would be overwritten).

    Parameters
    ----------
    target : str, optional
        The output path given (None: nothing to check) [-].
    option : str
        Its option name, e.g. ``--out`` [-].
    inputs : dict
        Option name (or argument name) -> input path given (None entries are skipped) [-].
    """
    if target is None:
        return
    import os
    from pathlib import Path

    from magspring._text import quote

    t = Path(target).expanduser()
    for name, src in inputs.items():
        if src is None:
            continue
        s = Path(src).expanduser()
        same = t.resolve() == s.resolve()
        if not same and t.exists() and s.exists():
            try:
                same = os.path.samefile(t, s)  # hard links, other spellings
            except OSError:
                same = False
        if same:
            raise InputError(f"{option} {quote(str(target), 200)} is the input file given as {name}; writing there "
                             f"would overwrite the input: choose another output path")


def resolve_road_profile(arg: str, option: str = "--road") -> str:
    """The elevation-profile file meant by a ``--road`` argument: a path, or a bundled road's name.

    Parameters
    ----------
    arg : str
        A file path or a bundled road name (``magspring info`` lists them) [-].
    option : str, optional
        The option name, for the error message [-].

    Returns
    -------
    str
        The path of the profile file (CSV/TXT or .crg).
    """
    from magspring.io.roads import resolve_road, road_file_kind

    path = resolve_road(arg)
    if path.is_file() and road_file_kind(path) == "iri_table":
        raise InputError(f"{option} {arg!r} is an IRI table (roughness per segment), not an elevation profile; "
                         f"inspect it with 'magspring road {arg}', or give a profile (station, elevation), e.g. "
                         f"{option} sorel")
    return str(path)


def q(text: str | None, kind: str) -> float | None:
    """Parse an optional CLI quantity (``"25mm"``) to SI; kind ``"temperature"`` (``"80C"``, ``"353.15K"``) gives
    degrees Celsius, the API's temperature unit (:func:`magspring.units.parse_temperature`)."""
    return None if text is None else parse_quantity(text, kind)


def _clean(v: Any) -> Any:
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_clean(x) for x in v]
    if isinstance(v, (np.floating, float)):
        f = float(v)
        return f if math.isfinite(f) else None
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, np.bool_):
        return bool(v)
    if isinstance(v, np.ndarray):
        return _clean(v.tolist())
    return v


def omit_missing(d: dict[str, Any]) -> dict[str, Any]:
    """``d`` without the entries that do not apply (None or a non-finite float): JSON never holds null for them."""
    return {k: v for k, v in d.items() if v is not None and not (isinstance(v, float) and not math.isfinite(v))}


def print_json(obj: dict[str, Any]) -> None:
    """Print one JSON object (non-finite numbers become null)."""
    print(json.dumps(_clean(obj), indent=2, allow_nan=False))


def print_table(title: str, rows: list[tuple[str, str]]) -> None:
    """Print a two-column table of quantity / value."""
    t = Table(title=title, show_header=True, header_style="bold")
    t.add_column("quantity")
    t.add_column("value", justify="right")
    for k, v in rows:
        t.add_row(str(k), str(v))
    console.print(t)


def fmt(v: float | None, unit: str = "", digits: int = 5) -> str:
    """Format a number with a unit, or '-' for None/non-finite."""
    if v is None or not math.isfinite(float(v)):
        return "-"
    return f"{float(v):.{digits}g} {unit}".rstrip()
