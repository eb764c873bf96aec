"""International Roughness Index (IRI): the paper's Table 2 of road types, and the IRI names under one import path.

The IRI's jobs live one per module, and every name keeps this path:

* :mod:`magspring.excitation.golden_car`: the ASTM E1926 golden car (:class:`GoldenCar`, :data:`GOLDEN_CAR`,
  :func:`golden_car_gain`), the IRI of a profile (:func:`iri`) and per segment (:func:`iri_segments`,
  :class:`IriTable`); its docstring states the implementation and the per-segment conventions;
* :mod:`magspring.excitation.iri_iso8608`: IRI <-> ISO 8608 level (:func:`iri_gd_constant`, :func:`iri_from_gd`,
  :func:`gd_from_iri`) and IRI-conditioned profiles (:func:`profile_from_iri`);
* here: the paper's Table 2 (:data:`ROAD_TYPES`, :func:`road_types`).
"""

from __future__ import annotations

from dataclasses import dataclass

from magspring.excitation.golden_car import (
    GOLDEN_CAR,
    GoldenCar,
    IriTable,
    golden_car_gain,
    iri,
    iri_segments,
)
from magspring.excitation.golden_car import _discrete as _discrete
from magspring.excitation.golden_car import _rectified_slope as _rectified_slope
from magspring.excitation.iri_iso8608 import gd_from_iri, iri_from_gd, iri_gd_constant, profile_from_iri

__all__ = [
    "GOLDEN_CAR",
    "ROAD_TYPES",
    "GoldenCar",
    "IriTable",
    "RoadType",
    "gd_from_iri",
    "golden_car_gain",
    "iri",
    "iri_from_gd",
    "iri_gd_constant",
    "iri_segments",
    "profile_from_iri",
    "road_types",
]


# --------------------------------------------------------------------------------------------------------------
# the paper's Table 2
# --------------------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class RoadType:
    """One row of the paper's Table 2 (typical IRI ranges by road type).

    Parameters
    ----------
    name : str
        Example road type [-].
    iri_min : float
        Lower end of the typical range [m/km] (0 for "<2.0").
    iri_max : float
        Upper end [m/km].
    comment : str
        The table's comment column ('' where empty) [-].
    """

    name: str
    iri_min: float
    iri_max: float
    comment: str


ROAD_TYPES: tuple[RoadType, ...] = (
    RoadType("Airport runway and highway", 0.0, 2.0, ""),
    RoadType("New pavements", 1.5, 3.5, "Surface imperfections"),
    RoadType("Old pavements", 2.5, 6.0, "Minor depressions"),
    RoadType("Maintained unpaved roads", 3.5, 10.0, "Frequent depressions"),
    RoadType("Damaged pavements", 4.0, 11.0, ""),
    RoadType("Rough unpaved roads", 8.0, 20.0, "Deep depressions"),
)
"""The paper's Table 2 (section 3.3, citing its refs. [32, 34]): typical IRI ranges [m/km]; ranges overlap."""


def road_types(iri_value: float) -> tuple[RoadType, ...]:
    """Road types of the paper's Table 2 whose typical IRI range contains ``iri_value`` (both ends inclusive).

    Parameters
    ----------
    iri_value : float
        IRI [m/km], >= 0.

    Returns
    -------
    tuple of RoadType
        Possibly several (the ranges overlap); empty above 20 m/km (outside the table).
    """
    from magspring._validate import check_nonnegative

    r = check_nonnegative("iri", iri_value, "[m/km]")
    return tuple(t for t in ROAD_TYPES if t.iri_min <= r <= t.iri_max)
