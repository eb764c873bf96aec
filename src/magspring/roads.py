"""Public road API: profiles, ISO 8608, IRI (ASTM E1926), IRI-conditioned profiles, readers and bundled roads.

``magspring.roads`` re-exports the road layer (implemented in :mod:`magspring.excitation.roads`,
:mod:`magspring.excitation.iri` and :mod:`magspring.io.roads`)::

    from magspring import roads
    p = roads.iso8608_profile("C", length=1000.0, dx=0.05, seed=1)   # Gd(n0) = 256e-6 m^3, w = 2
    roads.iri(p)                                                       # [m/km], ~ 8.7 (= C sqrt(Gd(n0)))
    roads.iri_segments(p, 100.0).rows()                                # [{start_m, end_m, iri_m_per_km}, ...]
    roads.read_profile(roads.resolve_road("sorel"))                    # a bundled road by name (bundled_roads())
    sig = p.at_speed(50, unit="km/h")                                  # SampledSignal for the engine

Conventions: SI units (m, s); IRI in m/km (= mm/m); ISO 8608 one-sided displacement PSD Gd(n) [m^3] per
cycle/m with n0 = 0.1 cycle/m; temporal PSDs elsewhere in magspring are one-sided per Hz.
"""

from __future__ import annotations

from magspring.excitation.iri import (
    GOLDEN_CAR,
    ROAD_TYPES,
    GoldenCar,
    IriTable,
    RoadType,
    gd_from_iri,
    golden_car_gain,
    iri,
    iri_from_gd,
    iri_gd_constant,
    iri_segments,
    profile_from_iri,
    road_types,
)
from magspring.excitation.roads import (
    ISO8608_BAND,
    ISO8608_CLASSES,
    N0,
    Iso8608Class,
    Iso8608Estimate,
    RoadProfile,
    SpeedProfile,
    estimate_iso8608,
    feature_density,
    feature_hit_frequency,
    iso8608_class,
    iso8608_gd,
    iso8608_gd0,
    iso8608_profile,
    profile_psd,
)
from magspring.io.roads import (
    BUNDLED_ROADS,
    IRI_UNITS,
    BundledRoad,
    bundled_roads,
    load_brisbane_like_table,
    load_sorel_profile,
    read_iri_table,
    read_opencrg,
    read_profile,
    resolve_road,
    road_file_kind,
    write_iri_table,
    write_profile,
)

__all__ = [
    "BUNDLED_ROADS",
    "GOLDEN_CAR",
    "IRI_UNITS",
    "ISO8608_BAND",
    "ISO8608_CLASSES",
    "N0",
    "ROAD_TYPES",
    "BundledRoad",
    "GoldenCar",
    "IriTable",
    "Iso8608Class",
    "Iso8608Estimate",
    "RoadProfile",
    "RoadType",
    "SpeedProfile",
    "bundled_roads",
    "estimate_iso8608",
    "feature_density",
    "feature_hit_frequency",
    "gd_from_iri",
    "golden_car_gain",
    "iri",
    "iri_from_gd",
    "iri_gd_constant",
    "iri_segments",
    "iso8608_class",
    "iso8608_gd",
    "iso8608_gd0",
    "iso8608_profile",
    "load_brisbane_like_table",
    "load_sorel_profile",
    "profile_from_iri",
    "profile_psd",
    "read_iri_table",
    "read_opencrg",
    "read_profile",
    "resolve_road",
    "road_file_kind",
    "road_types",
    "write_iri_table",
    "write_profile",
]
