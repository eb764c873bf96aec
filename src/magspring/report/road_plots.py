"""Figures of ``magspring road --plot``: a profile's elevation with its per-segment IRI, and an IRI table.

Both take the report dict of :mod:`magspring.cli.road` (``road_report`` / ``iri_table_report``) and return a
pyplot-free :class:`matplotlib.figure.Figure`. The per-segment IRI is drawn as one horizontal bar per segment and
the whole-road value as a dashed line; the legend sits outside the axes, where it cannot cover a segment.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from magspring.report.drawing import _legend_outside, _t

__all__ = ["plot_iri_table", "plot_road_profile"]


def _segments(ax, segments, mean: float, label: str) -> None:
    for s in segments:
        ax.hlines(s["iri_m_per_km"], s["start_m"], s["end_m"], lw=2)
    ax.axhline(mean, ls="--", lw=0.8, color="k", label=label)
    vals = [float(s["iri_m_per_km"]) for s in segments if np.isfinite(s["iri_m_per_km"])]
    if vals:  # keep the highest bar off the frame
        lo, hi = min(min(vals), mean), max(max(vals), mean)
        pad = 0.08 * (hi - lo) if hi > lo else 0.1 * max(abs(hi), 1.0)
        ax.set_ylim(lo - pad, hi + pad)
    ax.set_ylabel("IRI [m/km]")
    ax.set_xlabel("distance [m]")
    ax.grid(True, alpha=0.3)
    _legend_outside(ax, fontsize=8)


def plot_road_profile(distance: np.ndarray, elevation: np.ndarray, report: Mapping[str, Any],
                      name: str = "profile") -> Figure:
    """Elevation along a profile and its IRI per segment (ASTM E1926 quarter car, the segments of ``report``).

    Parameters
    ----------
    distance : numpy.ndarray
        Stations [m].
    elevation : numpy.ndarray
        Elevations [m].
    report : mapping
        ``iri_m_per_km`` [m/km] and ``segments`` (``start_m``, ``end_m`` [m], ``iri_m_per_km`` [m/km]).
    name : str, optional
        Profile name for the title [-].

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = Figure(figsize=(9.0, 5.5), layout="constrained")
    FigureCanvasAgg(fig)
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    ax1.plot(np.asarray(distance, float), np.asarray(elevation, float), lw=0.7)
    ax1.set_ylabel("elevation [m]")
    ax1.set_title(_t(f"{name}: IRI {float(report['iri_m_per_km']):.3g} m/km"))
    ax1.grid(True, alpha=0.3)
    _segments(ax2, report["segments"], float(report["iri_m_per_km"]), "whole profile")
    return fig


def plot_iri_table(report: Mapping[str, Any]) -> Figure:
    """An IRI table's segments and its length-weighted mean IRI.

    Parameters
    ----------
    report : mapping
        ``name``, ``mean_iri_m_per_km`` [m/km] and ``segments`` (``start_m``, ``end_m`` [m], ``iri_m_per_km``
        [m/km]).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = Figure(figsize=(9.0, 3.5), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    mean = float(report["mean_iri_m_per_km"])
    _segments(ax, report["segments"], mean, "length-weighted mean")
    ax.set_title(_t(f"{report['name']}: mean IRI {mean:.3g} m/km"))
    return fig
