"""What the paper's studies share: the three models of the corner, the efficiency chain and the dataset helpers.

The interpretation choices behind the models (magnets, damping, averages, power definitions) are listed in
:mod:`magspring.studies.paper`; every study records them in its dataset's ``choices`` attr through
:func:`_paper_choices`.
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from magspring.dynamics.paper_1dof import PaperModel
from magspring.dynamics.physical_1dof import PhysicalModel
from magspring.dynamics.quarter_car import QuarterCar

__all__ = ["paper_model", "physical_model", "quarter_car"]

PRESET = "paper-n52"
CHAIN = 0.5 * 0.9 * 0.25


def paper_model(**changes) -> PaperModel:
    """The paper's model as used by the studies (:mod:`magspring.studies.paper`), with field ``changes``.

    Parameters
    ----------
    **changes
        Field overrides of :class:`~magspring.PaperModel`, each in the field's own unit [-]; default
        ``radicand_rule="abs"``.
    """
    kw = {"radicand_rule": "abs", **changes}
    return PaperModel.from_preset(PRESET, **kw)


def physical_model(**changes) -> PhysicalModel:
    """The physical 1-DOF model of the same corner (exact magnets, tangent damping ratios).

    Parameters
    ----------
    **changes
        As :meth:`magspring.PhysicalModel.from_preset` [-].
    """
    return PhysicalModel.from_preset(PRESET, **changes)


def quarter_car(**changes) -> QuarterCar:
    """The physical 2-DOF quarter car (``medium-car`` preset: the same magnets, a tyre, a coil).

    Parameters
    ----------
    **changes
        Field overrides of :class:`~magspring.QuarterCar`, each in the field's own unit [-].
    """

    return QuarterCar.from_preset("medium-car", **changes)


def _version() -> str:
    from magspring import __version__

    return __version__


def _attrs(study: str, title: str, paper_ref: str, choices: dict[str, Any], **extra) -> dict[str, Any]:
    out = {"study": study, "title": title, "paper_ref": paper_ref,
           "choices": json.dumps(choices, default=str, sort_keys=True), "magspring_version": _version()}
    out.update(extra)
    return out


def _var(data, dims, units: str, long_name: str):
    return (dims, np.asarray(data), {"units": units, "long_name": long_name})


SE_ESTIMATOR = ("non-overlapping batch means (magspring.solve.uncertainty; Law & Kelton ch. 9): the averaging "
                "window cut into 20 contiguous batches, SE = sample std of the batch means / sqrt(20); an RMS by the "
                "delta method on its mean square; a fixed factor times a mean (the 0.1125 chain) scales its SE")


def _se(summary: dict, key: str, scale: float = 1.0) -> float:
    """The batch-means standard error ``summary[key + "_se"]`` times ``scale`` (NaN when the run has none)."""
    v = summary.get(f"{key}_se")
    return math.nan if v is None else abs(scale) * float(v)


def _se_var(data, dims, units: str, long_name: str, missing: str):
    """A ``<name>_se`` companion variable: the batch-means standard error of ``long_name``, NaN where
    ``missing`` says why."""
    return (dims, np.asarray(data, dtype=float),
            {"units": units, "long_name": f"{long_name}: batch-means standard error", "estimator": SE_ESTIMATOR,
             "missing": missing})


def _paper_choices(model: PaperModel, physical: str = "1dof") -> dict[str, Any]:
    """The interpretation choices every paper study shares: the magnets and mass (the paper does not size them),
    the damping, the average and the power definitions, and the physical model beside it (``"1dof"`` or
    ``"quarter-car"``)."""
    sp = model.spring
    out = {"paper_model": model.describe(), "preset": PRESET,
           "magnets": {"radius_m": float(sp.radius), "thickness_m": float(sp.thickness),
                       "travel_m": float(sp.travel), "remanence_T": float(sp.remanence), "grade": "N52",
                       "source": "chosen: the paper gives no magnet size or travel (magspring.presets)"},
           "mass_kg": float(model.mass),
           "average_acceleration": "mean |y''| of the relative acceleration",
           "paper_recoverable_power": "0.1125 x mean |Eq. 11| (Eq. 11 as printed; chain 0.5 x 0.9 x 0.25)"}
    if physical == "quarter-car":
        out["physical_model"] = quarter_car().describe()
        out["physical_recoverable_power"] = "load power i^2 R_L of the medium-car coil (2-DOF quarter car)"
    else:
        out["physical_model"] = physical_model().describe()
        out["physical_recoverable_power"] = "0.1125 x electrical dissipation c_e v^2 (1-DOF)"
    return out


def _paper_power(summary: dict) -> float:
    v = summary.get("mean_abs_eq11_power_W")
    return CHAIN * v if v is not None else math.nan


def _num(x) -> float:
    return math.nan if x is None else float(x)

