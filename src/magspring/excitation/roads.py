"""Road profiles under their first import path: re-exports of the profile, at-speed, ISO 8608 and feature modules.

``magspring.excitation.roads`` was one module; its jobs now live one per module, and every name keeps this path:

* :mod:`magspring.excitation.profile`: :class:`RoadProfile` (elevation against distance, checks, transformations);
* :mod:`magspring.excitation.at_speed`: :meth:`RoadProfile.at_speed` and :class:`SpeedProfile` (roads at speed);
* :mod:`magspring.excitation.iso8608`: the ISO 8608 classes, PSD, synthesis (:func:`iso8608_profile`) and
  classification of a profile (:func:`estimate_iso8608`); its docstring states the PSD conventions;
* :mod:`magspring.excitation.features`: roughness features per metre and their hit frequency (paper Fig. 9).
"""

from __future__ import annotations

from magspring.excitation.at_speed import SpeedProfile
from magspring.excitation.features import feature_density, feature_hit_frequency
from magspring.excitation.iso8608 import (
    ISO8608_BAND,
    ISO8608_CLASSES,
    N0,
    Iso8608Class,
    Iso8608Estimate,
    estimate_iso8608,
    iso8608_class,
    iso8608_gd,
    iso8608_gd0,
    iso8608_profile,
    profile_psd,
)
from magspring.excitation.profile import RoadProfile

__all__ = [
    "ISO8608_BAND",
    "ISO8608_CLASSES",
    "N0",
    "Iso8608Class",
    "Iso8608Estimate",
    "RoadProfile",
    "SpeedProfile",
    "estimate_iso8608",
    "feature_density",
    "feature_hit_frequency",
    "iso8608_class",
    "iso8608_gd",
    "iso8608_gd0",
    "iso8608_profile",
    "profile_psd",
]
