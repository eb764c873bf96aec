"""Road data: which reader a file needs, bundled roads by name, and the readers under their first import path.

Every reader translates its format into one vocabulary (:class:`~magspring.excitation.profile.RoadProfile` with
stations and elevations in metres, :class:`~magspring.excitation.iri.IriTable` with limits in metres and IRI in
m/km) and refuses malformed input with an :class:`~magspring.errors.InputError` that names the file, the line
and the fix. Nothing is dropped silently: a row that cannot be read stops the read. Files are parsed as text
(never evaluated); writers are atomic (temporary file in the same folder, then ``os.replace``).

Bundled data (``magspring/data/roads``, loaded with :mod:`importlib.resources`):

* ``sorel-profile-1``: a 544 m longitudinal profile at 0.25 m spacing from github.com/michalsorel/iri (MIT,
  Sorel & Sroubek; likely measured, origin not stated) — :func:`load_sorel_profile`.
* ``brisbane-like``: a **synthetic** per-100 m IRI series with the statistics the paper reports for its road
  near Brisbane (mean 2.79 m/km, isolated spikes 19.95 and 13.45 m/km). It is *not* the paper's data, which are
  not available here — :func:`load_brisbane_like_table`.

:func:`bundled_roads` lists them by short name ('sorel', 'brisbane-like') with their files and descriptions;
:func:`resolve_road` turns a road argument (an existing path, or a bundled name) into a file, and
:func:`road_file_kind` says whether a file is a profile, an IRI table or OpenCRG.

One reader (and writer) per format, each in its own module behind this one interface (every reader takes a path
and keyword options and returns a profile or an IRI table; :func:`road_file_kind` says which reader a file needs),
re-exported here under their first path:

* :mod:`magspring.io.roads_profile`: profile CSV/TXT (:func:`read_profile`, :func:`write_profile`);
* :mod:`magspring.io.roads_iri`: per-segment IRI tables (:func:`read_iri_table`, :func:`write_iri_table`,
  :data:`IRI_UNITS`);
* :mod:`magspring.io.roads_opencrg`: ASAM OpenCRG through the optional ``pyopencrg`` (:func:`read_opencrg`);
* :mod:`magspring.io.roads_text`: the text decoding and table parsing the CSV/TXT readers share.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from importlib import resources
from pathlib import Path
from typing import NamedTuple

import numpy as np

from magspring.errors import InputError
from magspring.excitation.iri import IriTable
from magspring.excitation.profile import RoadProfile
from magspring.io.roads_iri import IRI_UNITS, _auto_column, read_iri_table, write_iri_table
from magspring.io.roads_opencrg import read_opencrg
from magspring.io.roads_profile import read_profile, write_profile
from magspring.io.roads_text import _is_number, _ql, _read_text, _sniff_delim, _split

__all__ = [
    "BUNDLED_ROADS",
    "IRI_UNITS",
    "BundledRoad",
    "bundled_roads",
    "load_brisbane_like_table",
    "load_sorel_profile",
    "read_iri_table",
    "read_opencrg",
    "read_profile",
    "resolve_road",
    "road_file_kind",
    "write_iri_table",
    "write_profile",
]

BUNDLED_ROADS: dict[str, str] = {
    "sorel-profile-1": "roads/sorel-iri-profile/profile_1.txt",
    "brisbane-like": "roads/brisbane-like/brisbane_like_iri.csv",
}
"""Bundled road data sets (name -> path inside ``magspring/data``)."""


# --------------------------------------------------------------------------------------------------------------
# bundled data
# --------------------------------------------------------------------------------------------------------------


def _data_path(rel: str):
    return resources.files("magspring").joinpath("data", *rel.split("/"))


class BundledRoad(NamedTuple):
    """A bundled road data file: where it is and what it is.

    Parameters
    ----------
    path : pathlib.Path
        The data file inside ``magspring/data/roads/<folder>`` [-].
    description : str
        One line: what the data are, their kind (profile or IRI table) and provenance [-].
    """

    path: Path
    description: str


# short name -> (folder, data file, description); folders not listed here are found too (see bundled_roads)
_BUNDLED = {
    "sorel": ("sorel-iri-profile", "profile_1.txt",
              "longitudinal profile, 544 m at 0.25 m (github.com/michalsorel/iri, MIT; likely measured)"),
    "brisbane-like": ("brisbane-like", "brisbane_like_iri.csv",
                      "SYNTHETIC per-100 m IRI table, 10 km, mean 2.79 m/km (not the paper's data)"),
}
_NOT_DATA = ("license", "licence", "provenance", "readme", "notice", "copying")


def _roads_folder() -> Path:
    return Path(str(resources.files("magspring").joinpath("data", "roads")))


def bundled_roads() -> dict[str, BundledRoad]:
    """The road data bundled with magspring, by short name: ``{'sorel': BundledRoad(path, description), ...}``.

    Every folder of ``magspring/data/roads`` is listed: the known ones under their short names ('sorel',
    'brisbane-like'), any other under its folder name. :func:`resolve_road` accepts the short name, the folder name
    (e.g. 'sorel-iri-profile') and the names of :data:`BUNDLED_ROADS` (e.g. 'sorel-profile-1').

    Returns
    -------
    dict of str to BundledRoad
        Name -> (path of the data file, one-line description).
    """
    root = _roads_folder()
    out: dict[str, BundledRoad] = {}
    known = {folder: (short, fname, desc) for short, (folder, fname, desc) in _BUNDLED.items()}
    for folder in sorted(d for d in root.iterdir() if d.is_dir() and not d.name.startswith((".", "_"))):
        if folder.name in known:
            short, fname, desc = known[folder.name]
            if (folder / fname).is_file():
                out[short] = BundledRoad(folder / fname, desc)
                continue
        files = sorted(f for f in folder.iterdir() if f.is_file() and not f.name.startswith(".")
                       and not f.stem.lower().startswith(_NOT_DATA) and f.suffix.lower() in (".csv", ".txt", ".crg"))
        if files:
            prov = folder / "PROVENANCE.md"
            desc = "bundled road data"
            if prov.is_file():
                first = prov.read_text(encoding="utf-8").splitlines()[:1]
                desc = first[0].lstrip("# ").strip() if first else desc
            out[folder.name] = BundledRoad(files[0], desc)
    return out


def _bundled_names(roads: Mapping[str, BundledRoad]) -> dict[str, str]:
    """Every accepted name (lower case) -> short name."""
    names = {k.lower(): k for k in roads}
    for short, (folder, _f, _d) in _BUNDLED.items():
        if short in roads:
            names.setdefault(folder.lower(), short)
    for legacy, rel in BUNDLED_ROADS.items():
        folder = rel.split("/")[1]
        short = next((k for k, (fo, _f, _d) in _BUNDLED.items() if fo == folder), None)
        if short in roads:
            names.setdefault(legacy.lower(), short)
    return names


def resolve_road(name_or_path: str | os.PathLike) -> Path:
    """The file meant by a road argument: an existing path unchanged, else a bundled road's data file.

    Parameters
    ----------
    name_or_path : str or os.PathLike
        A path to a profile / IRI table / OpenCRG file, or a bundled road name (see :func:`bundled_roads`:
        'sorel', 'brisbane-like', or a folder name such as 'sorel-iri-profile'; case-insensitive) [-]. An existing
        file or folder of that name wins over a bundled name.

    Returns
    -------
    pathlib.Path
        ``Path(name_or_path)`` if it exists, else the bundled data file.

    Raises
    ------
    InputError
        If it is neither an existing path nor a bundled name; the message lists the bundled names.
    """
    if not isinstance(name_or_path, (str, os.PathLike)) or isinstance(name_or_path, bytes):
        raise InputError(
            f"a road must be a file path or a bundled road name (str), got {type(name_or_path).__name__}"
        )
    p = Path(name_or_path)
    if str(name_or_path).strip() == "":
        raise InputError("the road name/path is empty; give a file path or a bundled road name such as 'sorel'")
    if p.exists():
        return p
    roads = bundled_roads()
    key = str(name_or_path).strip().lower()
    short = _bundled_names(roads).get(key)
    if short is not None:
        return roads[short].path
    listing = "; ".join(f"{k} ({v.description})" for k, v in roads.items())
    raise InputError(
        f"file not found: {_ql(str(p))}, and it is not the name of a bundled road; check the path, or use a bundled "
        f"road: {listing}"
    )


def road_file_kind(path: str | os.PathLike) -> str:
    """What a road file holds, from its name and header: 'opencrg', 'iri_table' or 'profile'.

    ``.crg`` files are OpenCRG; a CSV/TXT file whose header names an IRI column (as :func:`read_iri_table` finds
    it, or left/right IRI columns) is an IRI table; anything else is read as a profile (and its reader refuses it
    if it is not one).

    Parameters
    ----------
    path : str or os.PathLike
        The file [-].

    Returns
    -------
    str
        'opencrg', 'iri_table' or 'profile'.
    """
    if str(path).lower().endswith(".crg"):
        return "opencrg"
    text, _label, _enc = _read_text(path)
    body = []
    for ln in text.splitlines():
        t = ln.strip()
        if t and not t.startswith(("#", "%")):
            body.append(t)
            if len(body) >= 20:
                break
    if not body:
        return "profile"
    first = _split(body[0], _sniff_delim(body))
    if all(_is_number(c) for c in first if c != ""):
        return "profile"
    header = [c.strip() for c in first]
    if _auto_column(header, "iri") is not None:
        return "iri_table"
    low = [h.lower() for h in header]
    if any("iri" in h and "left" in h for h in low) and any("iri" in h and "right" in h for h in low):
        return "iri_table"
    return "profile"


def load_sorel_profile(*, raw: bool = False) -> RoadProfile:
    """The bundled 544 m profile ``profile_1.txt`` of github.com/michalsorel/iri (MIT, (c) 2023 M. Sorel, F. Sroubek).

    Published with Sroubek, Sorel & Zak, "Precise International Roughness Index Calculation", Int. J. Pavement
    Res. Technol. (2021), doi:10.1007/s42947-021-00097-z. 0.25 m spacing, stations 478-1022 m, absolute
    elevations about 583 m; where and how it was measured is not stated (likely surveyed).

    Parameters
    ----------
    raw : bool, optional
        False (default): stations shifted to start at 0 m and the mean elevation removed (both offsets in
        ``meta``) [-]. True: the file's stations and absolute elevations.

    Returns
    -------
    RoadProfile
    """
    ref = _data_path(BUNDLED_ROADS["sorel-profile-1"])
    with resources.as_file(ref) as p:
        prof = read_profile(p, elevation_unit="m", name="sorel-profile-1")
    src = ("michalsorel/iri profile_1.txt (MIT, Copyright (c) 2023 Michal Sorel, Filip Sroubek); bundled in "
           "magspring/data/roads/sorel-iri-profile with its licence and provenance")
    meta = dict(prof.meta)
    meta["file"] = "magspring/data/" + BUNDLED_ROADS["sorel-profile-1"]
    if raw:
        return RoadProfile(distance=prof.distance, elevation=prof.elevation, name=prof.name, source=src, meta=meta)
    off = float(np.mean(prof.elevation))
    meta.update(station_offset_m=prof.start, elevation_offset_m=off)
    return RoadProfile(distance=prof.distance - prof.start, elevation=prof.elevation - off, name=prof.name,
                       source=src, meta=meta)


def load_brisbane_like_table() -> IriTable:
    """The bundled **synthetic** "Brisbane-like" IRI series (100 x 100 m; NOT the paper's data).

    Made by :func:`_brisbane_like_iri` (seed 20240308) to match only the statistics the paper states for its
    Queensland road (section 3.3, Fig. 8): length-weighted mean 2.79 m/km and two isolated spikes of 19.95 and
    13.45 m/km. Assumed (not from the paper): 100 m segments, a 10 km road, a log-normal background with
    coefficient of variation 0.3, spikes in segments 31 and 72.

    Returns
    -------
    IriTable
    """
    ref = _data_path(BUNDLED_ROADS["brisbane-like"])
    with resources.as_file(ref) as p:
        t = read_iri_table(p, name="brisbane-like (SYNTHETIC)")
    meta = dict(t.meta)
    meta["synthetic"] = True
    meta["file"] = "magspring/data/" + BUNDLED_ROADS["brisbane-like"]
    return IriTable(start=t.start, end=t.end, iri=t.iri, name=t.name, meta=meta,
                    source="SYNTHETIC: magspring.io.roads._brisbane_like_iri(seed=20240308); statistics from the "
                           "paper's section 3.3 text, not its data")


def _brisbane_like_iri(seed: int = 20240308, *, n: int = 100, segment: float = 100.0, mean: float = 2.79,
                       spikes: Sequence[tuple[int, float]] = ((31, 19.95), (72, 13.45)),
                       cv: float = 0.3) -> IriTable:
    """Recipe of the bundled synthetic table: log-normal background, rounded to 0.01 m/km, exact mean.

    Parameters
    ----------
    seed : int
        Random seed.
    n : int
        Number of segments [-].
    segment : float
        Segment length [m].
    mean : float
        Target length-weighted mean IRI including the spikes [m/km].
    spikes : sequence of (int, float)
        (segment index, IRI [m/km]) of the isolated spikes.
    cv : float
        Coefficient of variation of the background [-].

    Returns
    -------
    IriTable
    """
    if isinstance(n, bool) or not isinstance(n, int) or n <= len(spikes):
        raise InputError(f"n must be an integer > the number of spikes ({len(spikes)}), got {n!r}")
    rng = np.random.default_rng(seed)
    sig = math.sqrt(math.log(1 + cv * cv))
    bg = rng.lognormal(-0.5 * sig * sig, sig, n)
    idx = [i for i, _ in spikes]
    mask = np.ones(n, bool)
    mask[idx] = False
    target_bg = (mean * n - sum(v for _, v in spikes)) / (n - len(spikes))
    vals = np.zeros(n)
    vals[mask] = np.round(bg[mask] / bg[mask].mean() * target_bg, 2)
    for i, v in spikes:
        vals[i] = v
    # fix the rounding residual in 0.01 steps on the background values closest to the background median
    resid = round((mean * n - vals.sum()) * 100)
    order = np.argsort(np.abs(vals - np.median(vals[mask])))
    order = [i for i in order if mask[i]]
    step = 0.01 if resid > 0 else -0.01
    for k in range(abs(resid)):
        vals[order[k % len(order)]] += step
    vals = np.round(vals, 2)
    start = segment * np.arange(n)
    return IriTable(start=start, end=start + segment, iri=vals, name="brisbane-like (SYNTHETIC)",
                    source=f"synthetic, seed {seed}", meta={"synthetic": True})
