"""ASAM OpenCRG road surfaces: one wheel track of a ``.crg`` file as a profile, via the optional ``pyopencrg``."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from magspring._text import quote
from magspring.errors import InputError
from magspring.excitation.profile import RoadProfile
from magspring.io.roads_text import _ql

__all__ = ["read_opencrg"]


def read_opencrg(path: str | os.PathLike, *, v: float = 0.0, name: str | None = None) -> RoadProfile:
    """One wheel track (long section at lateral offset ``v``) of an ASAM OpenCRG file, via ``pyopencrg``.

    Needs the optional Apache-2.0 package ``pyopencrg`` (``pip install pyopencrg`` or ``magspring[opencrg]``).

    Parameters
    ----------
    path : str or os.PathLike
        The ``.crg`` file [-].
    v : float, optional
        Lateral position of the track [m] from the reference line (0: centre; negative: right of it), a real
        number such as ``v=0.0`` or ``v=-0.8`` (not a name such as 'left').
    name : str, optional
        Label [-].

    Returns
    -------
    RoadProfile
        Stations u [m] along the reference line, absolute elevation [m] (reference line + grid). NaN cells on the
        track are refused (crop the file or choose another v).
    """
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, float, np.integer, np.floating)):
        raise InputError(
            f"v must be the lateral offset of the wheel track from the reference line, a number in metres "
            f"(e.g. v=0.0 for the centre or v=-0.8), got {quote(v)} ({type(v).__name__})"
        )
    vv = float(v)
    if not math.isfinite(vv):
        raise InputError(f"v must be a finite lateral offset in metres (e.g. v=0.0 or v=-0.8), got {quote(v)}")
    try:
        import pyopencrg
    except ImportError:
        raise InputError(
            "reading OpenCRG files needs the optional package pyopencrg: pip install pyopencrg"
        ) from None
    p = Path(path)
    if not p.is_file():
        raise InputError(f"file not found: {_ql(str(p))}")
    try:
        road = pyopencrg.read(str(p))
    except Exception as exc:  # pyopencrg raises its own types
        raise InputError(f"cannot read OpenCRG file {_ql(str(p))}: {quote(str(exc), 300)}") from None
    if not (road.v_min <= vv <= road.v_max):
        raise InputError(f"v = {vv:g} m is outside the road's lateral range [{road.v_min:g}, {road.v_max:g}] m")
    u, z = road.long_section(v=vv, absolute=True)
    u, z = np.asarray(u, dtype=float), np.asarray(z, dtype=float)
    nan = np.flatnonzero(~np.isfinite(z))
    if nan.size:
        raise InputError(
            f"OpenCRG track v = {vv:g} m of {_ql(str(p))} has {nan.size} undefined (NaN) points (first at u = "
            f"{u[nan[0]]:g} m); choose another v or fill the holes with pyopencrg (road.fill_nan)"
        )
    return RoadProfile(distance=u, elevation=z, name=name or f"{p.stem} v={vv:g} m", source=f"OpenCRG {p}",
                       meta={"file": str(p), "format": "OpenCRG", "v_m": vv})
