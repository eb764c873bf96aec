"""The paper's studies: every figure and table of section 3, for the paper's model and for the physical one.

Each study is a function returning an :class:`xarray.Dataset` with units in the variables' attrs and the
provenance and interpretation choices in the dataset attrs (``choices``, JSON). :data:`STUDIES` registers them
for ``magspring reproduce``.

Interpretation choices (the paper is silent on these; every one is recorded in ``choices``):

* **Magnets**: the ``paper-n52`` preset's geometry (R = h = 0.12 m, L = 0.5 m, chosen to levitate 400 kg at a
  car-like frequency under the exact model) and damping ratios zeta_m = zeta_e = 0.15.
* **Paper model**: Eq. (10) as printed (Eq. 1 force law with ``+2/(y+h)^2``, gravity +g, Eq. 9 damping along
  the trajectory, mu0 = 1.26e-6) with ``radicand_rule="abs"``: the magnitude of Eq. (9)'s radicand where it turns
  negative (the default rule "stop" ends most runs; the fraction of samples where the radicand was negative is
  reported as ``radicand_negative_fraction``).
* **"Average response acceleration"**: the mean magnitude of the relative acceleration ``y''`` (Table 1 is read
  against it, as the paper does). The physical model adds the ISO 2631-1 a_w of the absolute body acceleration.
* **"Recoverable power" of the paper model**: the efficiency chain (0.5 x 0.9 x 0.25 = 0.1125) times the mean
  magnitude of Eq. (11) as printed (its signed mean is minus the input power for Eq. 10's sign of the
  forcing, see DESIGN.md section 4). The physical model's recoverable power is the chain times its electrical
  dissipation (1-DOF) or the load power times MPPT and system efficiency (quarter car with a coil).
* **Road**: the bundled *synthetic* Brisbane-like IRI table (NOT the paper's data) turned into a profile by
  :func:`magspring.roads.profile_from_iri` (ISO 8608, w = 2, scaled per segment to its IRI); the paper model is
  driven by the base acceleration of that profile at speed, the physical quarter car rides it on its tyre.
* **Bounds**: the road bound ``pi^2 k_t Gd(n0) n0^2 V`` with the length-weighted mean Gd of the segments, and
  the propulsion power of a 1600 kg car for scale.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import xarray as xr

from magspring.studies.device import device_study
from magspring.studies.paper_common import (  # noqa: F401 - PRESET and CHAIN kept at their old path
    CHAIN,
    PRESET,
    _version,
    paper_model,
    physical_model,
    quarter_car,
)
from magspring.studies.paper_lab import fig3_restoring_force, fig5_sinusoid_maps, fig6_time_response, fig7_white_noise
from magspring.studies.paper_road import (  # noqa: F401 - TABLE3_SPEEDS kept at its old path
    TABLE3_SPEEDS,
    fig8_road_iri,
    fig9_hit_frequency,
    fig10_road_response,
    fig13_mass_sweep,
    table3_speed_sweep,
)
from magspring.studies.paper_sensitivity import band_sensitivity
from magspring.studies.pays import PAYS_QUICK, pays_study
from magspring.studies.spectral_check import SPECTRAL_CHECK_QUICK, spectral_check

__all__ = [
    "STUDIES",
    "StudySpec",
    "band_sensitivity",
    "fig3_restoring_force",
    "fig5_sinusoid_maps",
    "fig6_time_response",
    "fig7_white_noise",
    "fig8_road_iri",
    "fig9_hit_frequency",
    "fig10_road_response",
    "fig13_mass_sweep",
    "forensics_study",
    "paper_model",
    "physical_model",
    "quarter_car",
    "table3_speed_sweep",
]


def forensics_study(*, quick: bool = False, **search) -> xr.Dataset:
    """Table 3 forensics (:mod:`magspring.studies.forensics`), with the best matches in attrs.

    Parameters
    ----------
    quick : bool, optional
        Three speeds and 60 s runs instead of the full table [-].
    **search
        Keywords of :func:`~magspring.studies.forensics.table3_forensics` (the searched grid:
        ``natural_frequencies`` [Hz], ``damping_rules``, ``feature_spacings`` [m]; ``speeds`` [km/h], ``duration``
        [s]), over the quick / full defaults [-].

    Returns
    -------
    xarray.Dataset
        The forensics dataset; attrs ``best_overall``, ``best_power``, ``best_accel`` (JSON; ``ranking`` holds the
        best 20).
    """
    from magspring.studies.forensics import best_match, table3_forensics

    base = {"speeds": (20, 60, 120), "duration": 60.0} if quick else {}
    ds = table3_forensics(**{**base, **search})
    for q in ("both", "power", "accel"):
        bm = best_match(ds, quantity=q)
        ds.attrs[f"best_{'overall' if q == 'both' else q}"] = json.dumps(
            {k: (v[:20] if k == "ranking" else v) for k, v in vars(bm).items() if not hasattr(v, "shape")},
            default=str)
    ds.attrs.update({"study": "forensics", "title": "Table 3 forensics", "paper_ref": "Table 3, section 3.3",
                     "magspring_version": _version()})
    ds.attrs.setdefault("choices", json.dumps({"see": "magspring.studies.forensics"}))
    return ds


# ---------------------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class StudySpec:
    """A study of the paper for ``magspring reproduce``: its full and quick settings.

    Parameters
    ----------
    name : str
        Short name (``"fig5"``, ``"table3"``...), the key in :data:`STUDIES` [-].
    title : str
        Human-readable title [-].
    paper_ref : str
        Where it is in the paper (``"Fig. 5, section 3.2"``) [-].
    func : callable
        The study function; returns an :class:`xarray.Dataset` [-].
    full : dict
        Keyword arguments of the full study (as published) [-].
    quick : dict
        Keyword arguments of the quick version (seconds; tests and previews) [-].
    accepts_scheduler : bool, optional
        Whether ``func`` takes a Dask ``scheduler`` address [-].
    """

    name: str
    title: str
    paper_ref: str
    func: Callable[..., xr.Dataset]
    full: dict
    quick: dict
    accepts_scheduler: bool = False

    def run(self, quick: bool = False, scheduler: str | None = None) -> xr.Dataset:
        """Run the study (quick settings for tests) and return its dataset.

        Parameters
        ----------
        quick : bool, optional
            Use the quick settings [-].
        scheduler : str, optional
            Dask scheduler address, passed on only to studies that accept one [-].

        Returns
        -------
        xarray.Dataset
        """
        kw = dict(self.quick if quick else self.full)
        if scheduler is not None and self.accepts_scheduler:
            kw["scheduler"] = scheduler
        return self.func(**kw)


STUDIES: dict[str, StudySpec] = {
    s.name: s
    for s in (
        StudySpec("fig3", "Restoring force of spring types", "Fig. 3, section 2.1", fig3_restoring_force, {}, {}),
        StudySpec("fig5", "Average response over sinusoidal excitation", "Fig. 5, section 3.2", fig5_sinusoid_maps,
                  {}, {"n_frequency": 6, "n_amplitude": 6, "duration": 4.0}, accepts_scheduler=True),
        StudySpec("fig6", "Time response at 10 m/s^2, 10 Hz", "Fig. 6, section 3.2", fig6_time_response, {},
                  {"duration": 1.0}),
        StudySpec("fig7", "Band-limited white noise", "Fig. 7, section 3.2", fig7_white_noise, {},
                  {"duration": 10.0, "zoom": (5.0, 5.5), "bins": 200}),
        StudySpec("fig8", "Road roughness (IRI) along the road", "Fig. 8, section 3.3", fig8_road_iri, {},
                  {"length": 1000.0}),
        StudySpec("fig9", "Feature-hit frequency vs speed", "Fig. 9, section 3.3", fig9_hit_frequency, {},
                  {"length": 1000.0, "speeds": np.arange(5.0, 131.0, 25.0)}),
        StudySpec("fig10", "Road response at 50 km/h", "Figs. 10-11, section 3.3", fig10_road_response, {},
                  {"length": 1000.0}),
        StudySpec("table3", "Speed sweep on the road", "Table 3 and Fig. 12, section 3.3", table3_speed_sweep, {},
                  {"length": 500.0, "speeds": (30.0, 80.0, 130.0)}),
        StudySpec("sensitivity", "Road-input sensitivity of the road studies", "Table 3, Figs. 10-13, section 3.3",
                  band_sensitivity, {"length": 3000.0},  # 3 km: the full run stays within its 90 s budget
                  {"length": 500.0, "band_edges": (1.0, 2.83, 5.66), "law_speeds": (10.0, 50.0, 130.0)}),
        StudySpec("device", "The device as built", "issue 17, physical model", device_study, {},
                  {"ride_temperatures": (-30.0, 20.0, 80.0), "kt_points": 5, "duration": 3.0}),
        StudySpec("fig13", "Mass on one corner", "Fig. 13, section 3.3", fig13_mass_sweep, {},
                  {"length": 500.0, "masses": (200.0, 400.0, 1600.0)}),
        StudySpec("forensics", "Table 3 forensics", "Table 3, section 3.3", forensics_study,
                  # the grid of the full reproduction (its 90 s budget); table3_forensics takes any wider one
                  {"speeds": (20, 50, 80, 110, 130), "natural_frequencies": (None, 1.0, 5.0, 20.0),
                   "damping_rules": ("eq9", 0.3, 0.7), "feature_spacings": (1.0, None, 10.0)},
                  {"quick": True, "natural_frequencies": (None, 1.0, 10.0), "damping_rules": ("eq9", 0.3),
                   "feature_spacings": (None, 1.0)}),
        StudySpec("spectral", "Frequency domain: linearised PSD beside the time-domain Welch PSD",
                  "issue 20, frequency domain", spectral_check, {}, SPECTRAL_CHECK_QUICK),
        StudySpec("pays", "Does the concept pay for itself?", "issue 18, net energy", pays_study, {}, PAYS_QUICK),
    )
}
"""The studies of ``magspring reproduce`` in report order."""
