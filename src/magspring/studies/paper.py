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

import itertools
import json
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr

from magspring._validate import check_positive
from magspring.constants import G
from magspring.dynamics.paper_1dof import PaperModel
from magspring.dynamics.physical_1dof import PhysicalModel
from magspring.dynamics.quarter_car import QuarterCar
from magspring.errors import InputError
from magspring.excitation.signals import Sinusoid, WhiteNoise
from magspring.metrics.bound import propulsion_power, road_bound, white_noise_bound
from magspring.physics.springs import fig3_curves
from magspring.solve.api import simulate
from magspring.solve.batch import run_batch

__all__ = [
    "STUDIES",
    "StudySpec",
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

PRESET = "paper-n52"
CHAIN = 0.5 * 0.9 * 0.25
TABLE3_SPEEDS = (10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120, 130)


def paper_model(**changes) -> PaperModel:
    """The paper's model as used by the studies (module docstring), with field ``changes``.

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


# ---------------------------------------------------------------------------------------------------------------
def fig3_restoring_force(*, points: int = 201) -> xr.Dataset:
    """Fig. 3: normalised restoring force of linear, 2nd-order, Duffing and magnetic springs.

    Parameters
    ----------
    points : int, optional
        Number of displacement points [-].

    Returns
    -------
    xarray.Dataset
        ``force`` [-] over ``spring`` x ``x`` (compression towards the bottom magnet over the static gap [-]).
    """
    pr = physical_model()
    c = fig3_curves(pr.spring, pr.mass, points=points)
    # the same magnets with the paper's Eq. (1) as printed, normalised at its own static gap and tangent stiffness,
    # on the same x grid (NaN at contact, where the law diverges)
    c["magnetic_eq1"] = fig3_curves(pr.spring.with_model("paper"), pr.mass, x=c["x"])["magnetic"]
    springs = ["linear", "second_order", "duffing", "magnetic", "magnetic_eq1"]
    force = np.vstack([c[s] for s in springs])
    return xr.Dataset(
        {"force": _var(force, ("spring", "x"), "-", "restoring force / (k y0)")},
        coords={"spring": springs, "x": ("x", c["x"], {"units": "-", "long_name": "compression / static gap"})},
        attrs=_attrs("fig3", "Restoring force of spring types", "Fig. 3, section 2.1",
                     {"normalisation": "x = compression / static gap y0; force / (k y0), k the magnetic spring's "
                                       "tangent stiffness at y0 (unit slope at 0 for every curve)",
                      "second_order": "x + x^2 (unit coefficient: the paper gives none)",
                      "duffing": "x + x^3 (unit coefficient)", "magnetic": "exact charge model, paper-n52",
                      "magnetic_eq1": "the same magnets with Eq. (1) as printed (+2/(y+h)^2), normalised at its "
                                      "own static gap; NaN at contact, where it diverges"}),
    )


def fig5_sinusoid_maps(*, n_frequency: int = 40, n_amplitude: int = 40, duration: float = 20.0,
                       settle: float | None = None, rtol: float = 1e-6, workers: int | None = None,
                       scheduler: str | None = None) -> xr.Dataset:
    """Fig. 5: average response acceleration and recoverable power over sinusoidal excitation, both models.

    Parameters
    ----------
    n_frequency, n_amplitude : int, optional
        Grid size [-] (log-spaced 0.1-10 Hz and 0.1-100 m/s^2; default 40 x 40).
    duration : float, optional
        Simulated time per point [s].
    settle : float, optional
        Start of the averaging window [s] (default: a quarter of the duration).
    rtol : float, optional
        Relative tolerance [-] (1e-6: the map's metrics agree with 1e-9 runs to better than 1e-4, see the sweep
        accuracy benchmark).
    workers : int, optional
        Threads [-].
    scheduler : str, optional
        Dask scheduler address (runs the grid through :mod:`magspring.studies.sweep` when given) [-].

    Returns
    -------
    xarray.Dataset
        Over ``model`` x ``frequency`` [Hz] x ``amplitude`` [m/s^2]: ``mean_abs_relative_acceleration``,
        ``a_w`` [m/s^2], ``recoverable_power``, ``electrical_power`` [W], ``status``.
    """
    for name, v in (("n_frequency", n_frequency), ("n_amplitude", n_amplitude)):
        if not isinstance(v, int) or v < 2:
            raise InputError(f"{name} must be an integer >= 2, got {v!r}")
    dur = check_positive("duration", duration, "[s]")
    st = 0.25 * dur if settle is None else float(settle)
    fs = np.geomspace(0.1, 10.0, n_frequency)
    amps = np.geomspace(0.1, 100.0, n_amplitude)
    systems = {"paper": paper_model(), "physical": physical_model()}
    pts = [(sysm, Sinusoid(frequency=float(f), amplitude=float(a)))
           for sysm in systems.values() for f in fs for a in amps]
    res = _run_points(pts, dur, settle=st, rtol=rtol, workers=workers, scheduler=scheduler)
    shape = (len(systems), n_frequency, n_amplitude)
    acc = np.array([_num(r.summary.get("mean_abs_relative_acceleration_m_s2")) for r in res]).reshape(shape)
    aw = np.array([_num(r.summary.get("a_w_m_s2")) for r in res]).reshape(shape)
    pe = np.array([_num(r.summary.get("mean_electrical_power_W")) for r in res]).reshape(shape)
    rec = np.array([_paper_power(r.summary) if i < len(res) // 2 else CHAIN * _num(
        r.summary.get("mean_electrical_power_W")) for i, r in enumerate(res)]).reshape(shape)
    status = np.array([r.status for r in res], dtype=object).reshape(shape).astype(str)
    neg = np.array([_num(r.summary.get("eq9_radicand_negative_fraction")) for r in res]).reshape(shape)
    led = np.array([_num(r.summary.get("ledger_residual_rel")) for r in res]).reshape(shape)
    ds = xr.Dataset(
        {
            "mean_abs_relative_acceleration": _var(acc, ("model", "frequency", "amplitude"), "m/s^2",
                                                   "average response acceleration mean |y''|"),
            "a_w": _var(aw, ("model", "frequency", "amplitude"), "m/s^2",
                        "ISO 2631-1 Wk-weighted RMS of the absolute body acceleration"),
            "recoverable_power": _var(rec, ("model", "frequency", "amplitude"), "W",
                                      "recoverable power (x 0.1125 chain)"),
            "electrical_power": _var(pe, ("model", "frequency", "amplitude"), "W",
                                     "mean electrical dissipation"),
            "radicand_negative_fraction": _var(neg, ("model", "frequency", "amplitude"), "-",
                                               "share of samples where Eq. 9's radicand was negative"),
            "ledger_residual": _var(led, ("model", "frequency", "amplitude"), "-",
                                    "relative residual of the energy ledger of each run"),
            "status": (("model", "frequency", "amplitude"), status),
        },
        coords={"model": list(systems), "frequency": ("frequency", fs, {"units": "Hz"}),
                "amplitude": ("amplitude", amps, {"units": "m/s^2", "long_name": "excitation amplitude a"})},
        attrs=_attrs("fig5", "Average response over sinusoidal excitation", "Fig. 5, section 3.2",
                     {**_paper_choices(systems["paper"]), "duration_s": dur, "settle_s": st, "rtol": rtol,
                      "grid": f"{n_frequency} x {n_amplitude} log-spaced"},
                     comfort_threshold_m_s2=0.315),
    )
    return ds


def _run_points(pts, duration, *, settle, rtol=1e-8, workers=None, scheduler=None):
    if scheduler is not None:
        try:
            from magspring.studies.sweep import run_points_on_dask
        except ImportError as exc:  # pragma: no cover - the sweep module ships with magspring
            raise InputError(f"--scheduler needs magspring.studies.sweep with Dask support: {exc}") from None
        return run_points_on_dask(pts, duration, settle=settle, rtol=rtol, scheduler=scheduler)
    return run_batch(pts, duration, settle=settle, rtol=rtol, workers=workers)


def fig6_time_response(*, frequency: float = 10.0, amplitude: float = 10.0, duration: float = 2.0) -> xr.Dataset:
    """Fig. 6: time response to a 10 m/s^2, 10 Hz sinusoid, both models.

    Parameters
    ----------
    frequency : float, optional
        Excitation frequency [Hz].
    amplitude : float, optional
        Excitation amplitude [m/s^2].
    duration : float, optional
        Simulated time [s].

    Returns
    -------
    xarray.Dataset
        Over ``model`` x ``time`` [s]: ``excitation``, ``relative_acceleration`` [m/s^2], ``gap`` [m],
        ``recoverable_power``, ``electrical_power`` [W].
    """
    exc = Sinusoid(frequency=frequency, amplitude=amplitude)
    rate = max(500.0, 50.0 * frequency)
    runs = {"paper": simulate(paper_model(), exc, duration, output_rate=rate),
            "physical": simulate(physical_model(), exc, duration, output_rate=rate)}
    t = runs["paper"].time
    n = min(r.time.size for r in runs.values())

    def stack(name, f=lambda x: x):
        return np.vstack([f(r[name][:n]) for r in runs.values()])

    rec = np.vstack([CHAIN * np.abs(runs["paper"]["eq11_power"][:n]),
                     CHAIN * runs["physical"]["electrical_power"][:n]])
    summ = {f"{k}_{m}": _num(r.summary.get(k)) for m, r in runs.items()
            for k in ("mean_abs_relative_acceleration_m_s2", "mean_electrical_power_W", "mean_abs_eq11_power_W")}
    return xr.Dataset(
        {"excitation": _var(stack("excitation"), ("model", "time"), "m/s^2", "excitation a(t)"),
         "gap": _var(stack("gap"), ("model", "time"), "m", "gap to the bottom magnet"),
         "relative_acceleration": _var(stack("relative_acceleration"), ("model", "time"), "m/s^2", "y''"),
         "recoverable_power": _var(rec, ("model", "time"), "W", "instantaneous recoverable power"),
         "electrical_power": _var(stack("electrical_power"), ("model", "time"), "W", "electrical dissipation")},
        coords={"model": list(runs), "time": ("time", t[:n], {"units": "s"})},
        attrs=_attrs("fig6", "Time response at 10 m/s^2, 10 Hz", "Fig. 6, section 3.2",
                     {**_paper_choices(paper_model()), "recoverable_power_paper": "0.1125 |Eq. 11(t)|"},
                     frequency_Hz=frequency, amplitude_m_s2=amplitude,
                     **{k: v for k, v in summ.items() if math.isfinite(v)}),
    )


def fig7_white_noise(*, duration: float = 500.0, seed: int = 1, zoom: tuple[float, float] = (250.0, 250.5),
                     bins: int = 2000) -> xr.Dataset:
    """Fig. 7 and section 3.2: band-limited (0-2 kHz) white noise, 9.8e-4 g^2/Hz, 500 s; average and peak power.

    Parameters
    ----------
    duration : float, optional
        Record length [s] (the paper: 500 s).
    seed : int, optional
        Noise seed [-].
    zoom : (float, float), optional
        Zoom window [s] (the paper's Fig. 7b shows 0.5 s).
    bins : int, optional
        Number of bins of the min/max envelope of the full record [-].

    Returns
    -------
    xarray.Dataset
        Zoom traces over ``model`` x ``time``; envelopes over ``model`` x ``time_bin``; per-model
        ``mean_recoverable_power``, ``peak_recoverable_power``, ``mean_electrical_power``,
        ``peak_electrical_power`` [W]; attr ``white_noise_bound_W`` (m G / 4).
    """
    dur = check_positive("duration", duration, "[s]")
    z0, z1 = float(zoom[0]), float(zoom[1])
    if not 0 <= z0 < z1 <= dur:
        z0, z1 = 0.5 * dur, min(dur, 0.5 * dur + 0.5)
    noise = WhiteNoise.from_g2(9.8e-4, 2000.0, seed=seed)
    rec = noise.sample(dur)
    keep = ("excitation", "relative_acceleration", "eq11_power", "electrical_power")
    runs = {"paper": simulate(paper_model(), rec, dur, signals=keep),
            "physical": simulate(physical_model(), rec, dur, signals=keep)}
    t = runs["paper"].time
    zsel = (t >= z0) & (t <= z1)
    nb = max(10, int(bins))
    edges = np.linspace(0, t.size, nb + 1).astype(int)

    def env(x, fn):
        return np.array([fn(x[a:b]) for a, b in itertools.pairwise(edges)])

    data: dict[str, Any] = {}
    models = list(runs)
    recp = {"paper": CHAIN * np.abs(runs["paper"]["eq11_power"]),
            "physical": CHAIN * runs["physical"]["electrical_power"]}
    for name, sig in (("excitation", {m: r["excitation"] for m, r in runs.items()}), ("recoverable_power", recp)):
        data[name] = _var(np.vstack([sig[m][zsel] for m in models]), ("model", "time"),
                          "m/s^2" if name == "excitation" else "W", name.replace("_", " "))
        data[f"{name}_min"] = _var(np.vstack([env(sig[m], np.min) for m in models]), ("model", "time_bin"),
                                   "m/s^2" if name == "excitation" else "W", f"{name} envelope (min)")
        data[f"{name}_max"] = _var(np.vstack([env(sig[m], np.max) for m in models]), ("model", "time_bin"),
                                   "m/s^2" if name == "excitation" else "W", f"{name} envelope (max)")
    data["relative_acceleration"] = _var(np.vstack([r["relative_acceleration"][zsel] for r in runs.values()]),
                                         ("model", "time"), "m/s^2", "y''")
    data["mean_recoverable_power"] = _var([float(np.mean(recp[m])) for m in models], ("model",), "W",
                                          "average recoverable power")
    data["peak_recoverable_power"] = _var([float(np.max(recp[m])) for m in models], ("model",), "W",
                                          "peak recoverable power")
    data["mean_electrical_power"] = _var([_num(r.summary.get("mean_electrical_power_W")) for r in runs.values()],
                                         ("model",), "W", "mean electrical dissipation")
    data["peak_electrical_power"] = _var([_num(r.summary.get("peak_electrical_power_W")) for r in runs.values()],
                                         ("model",), "W", "peak electrical dissipation")
    data["mean_dissipated_power"] = _var([_num(r.summary.get("mean_dissipated_power_W")) for r in runs.values()],
                                         ("model",), "W", "mean total dissipation")
    g0 = 9.8e-4 * G * G
    tb = 0.5 * (t[edges[:-1]] + t[np.minimum(edges[1:], t.size - 1)])
    return xr.Dataset(
        data,
        coords={"model": models, "time": ("time", t[zsel], {"units": "s"}),
                "time_bin": ("time_bin", tb, {"units": "s"})},
        attrs=_attrs("fig7", "Band-limited white noise, 9.8e-4 g^2/Hz, 0-2 kHz", "Fig. 7, section 3.2",
                     {**_paper_choices(paper_model()), "seed": seed, "duration_s": dur,
                      "noise": "one-sided PSD 9.8e-4 g^2/Hz = 0.0943 (m/s^2)^2/Hz over 0-2 kHz, sampled at 5 kHz",
                      "base_velocity_for_eq11": "cumulative trapezoidal integral of the noise (a random walk)"},
                     white_noise_bound_W=white_noise_bound(mass=400.0, psd=g0), zoom_s=[z0, z1],
                     psd_g2_per_Hz=9.8e-4, psd_m2_s4_per_Hz=g0, band_Hz=2000.0, duration_s=dur, seed=seed),
    )


# --- the road ---------------------------------------------------------------------------------------------------
@dataclass
class _Road:
    table: Any
    profile: Any
    gd_mean: float


_ROAD_CACHE: dict[tuple, _Road] = {}


def _road(length: float | None = None, seed: int = 1) -> _Road:
    """The synthetic Brisbane-like table, its IRI-conditioned profile (first ``length`` metres) and mean Gd."""
    key = (length, seed)
    if key in _ROAD_CACHE:
        return _ROAD_CACHE[key]
    from magspring import roads

    table = roads.load_brisbane_like_table()
    if length is not None and length < float(table.end[-1]):
        keep = table.end <= table.start[0] + length + 1e-9
        table = type(table)(start=table.start[keep], end=table.end[keep], iri=table.iri[keep], name=table.name,
                            source=table.source, meta=dict(table.meta))
    prof = roads.profile_from_iri(table, seed=seed, dx=0.125)
    w = table.end - table.start
    gd = np.array([roads.gd_from_iri(float(i)) for i in table.iri])
    out = _Road(table, prof, float(np.sum(gd * w) / np.sum(w)))
    _ROAD_CACHE[key] = out
    return out


def _road_choices(road: _Road) -> dict[str, Any]:
    return {"road": "SYNTHETIC Brisbane-like IRI table (bundled; NOT the paper's Queensland data): 100 m segments, "
                    "mean 2.79 m/km, spikes 19.95 and 13.45 m/km",
            "profile": "magspring.roads.profile_from_iri (ISO 8608 w = 2, scaled per segment, seed 1, dx 0.125 m)",
            "road_length_m": float(road.table.end[-1] - road.table.start[0]),
            "paper_model_input": "base acceleration of the profile at speed",
            "physical_input": "profile elevation under the tyre of the medium-car quarter car",
            "bound_gd0_m3": road.gd_mean,
            "bound": "pi^2 k_t Gd(n0) n0^2 V, Gd the length-weighted mean of the segments' levels"}


def fig8_road_iri(*, length: float | None = None) -> xr.Dataset:
    """Fig. 8: the road's IRI along its length (the synthetic stand-in), with the IRI of the profile built from it.

    Parameters
    ----------
    length : float, optional
        Road length to use [m] (default: the whole 10 km table).

    Returns
    -------
    xarray.Dataset
        Over ``segment``: ``start``, ``end`` [m], ``iri`` (table) and ``iri_profile`` (recomputed from the
        synthesised profile) [m/km].
    """
    from magspring import roads

    rd = _road(length)
    seg = roads.iri_segments(rd.profile, float(rd.table.end[0] - rd.table.start[0]))
    n = min(seg.n, rd.table.n)
    return xr.Dataset(
        {"start": _var(rd.table.start[:n], ("segment",), "m", "segment start"),
         "end": _var(rd.table.end[:n], ("segment",), "m", "segment end"),
         "iri": _var(rd.table.iri[:n], ("segment",), "m/km", "IRI of the table"),
         "iri_profile": _var(seg.iri[:n], ("segment",), "m/km", "IRI of the synthesised profile")},
        coords={"segment": np.arange(n)},
        attrs=_attrs("fig8", "Road roughness (IRI) along the road", "Fig. 8, section 3.3", _road_choices(rd),
                     mean_iri_m_per_km=float(np.sum(rd.table.iri * (rd.table.end - rd.table.start))
                                             / np.sum(rd.table.end - rd.table.start)),
                     synthetic=1),
    )


def fig9_hit_frequency(*, speeds=None, length: float | None = 2000.0) -> xr.Dataset:
    """Fig. 9: mean frequency of hitting a roughness feature vs speed, 1-130 km/h.

    Parameters
    ----------
    speeds : array_like, optional
        Speeds [km/h] (default 1-130 in 1 km/h steps).
    length : float, optional
        Road length used to count features [m].

    Returns
    -------
    xarray.Dataset
        ``hit_frequency`` [Hz] over ``definition`` (peaks: crests of the band-passed profile; upcrossings: mean-
        level up-crossings) x ``speed`` [km/h].
    """
    from magspring import roads

    sp = np.arange(1.0, 131.0) if speeds is None else np.asarray(speeds, dtype=float)
    rd = _road(length)
    defs = ["peaks", "upcrossings"]
    hf = np.vstack([roads.feature_hit_frequency(rd.profile, sp, unit="km/h", definition=d) for d in defs])
    return xr.Dataset(
        {"hit_frequency": _var(hf, ("definition", "speed"), "Hz", "mean feature-hit frequency")},
        coords={"definition": defs, "speed": ("speed", sp, {"units": "km/h"})},
        attrs=_attrs("fig9", "Feature-hit frequency vs speed", "Fig. 9, section 3.3",
                     {**_road_choices(rd), "feature": "peaks: local maxima of the detrended profile band-passed "
                      "to 0.011-2.83 cycle/m; upcrossings: upward crossings of its mean level"}),
    )


def _road_runs(speed_kmh: float, *, length: float | None, store: bool, masses=None):
    rd = _road(length)
    v = speed_kmh / 3.6
    exc = rd.profile.at_speed(v, unit="m/s")
    dur = exc.duration
    settle = min(2.0, 0.1 * dur)
    keep = ("excitation", "relative_acceleration", "body_acceleration", "eq11_power", "load_power",
            "electrical_power")
    kw = {"store": store, "settle": settle, "signals": keep if store else None}
    return rd, exc, dur, {"paper": simulate(paper_model(), exc, dur, **kw),
                          "physical": simulate(quarter_car(), exc, dur, **kw)}


def fig10_road_response(*, speed: float = 50.0, length: float | None = None, zoom: float = 2.0) -> xr.Dataset:
    """Figs. 10-11: time response on the road at 50 km/h (full record and a zoom on the roughest segment).

    Parameters
    ----------
    speed : float, optional
        Speed [km/h].
    length : float, optional
        Road length [m] (default: the whole table).
    zoom : float, optional
        Zoom window length [s], centred on the roughest segment.

    Returns
    -------
    xarray.Dataset
        Over ``model`` x ``time``: ``excitation`` (base acceleration) [m/s^2], ``relative_acceleration``,
        ``body_acceleration`` [m/s^2], ``power`` [W] (paper: 0.1125 ``|Eq. 11|``; physical: load power); summary attrs.
    """
    rd, _exc, _dur, runs = _road_runs(speed, length=length, store=True)
    n = min(r.time.size for r in runs.values())
    t = runs["paper"].time[:n]
    i_max = int(np.argmax(rd.table.iri))
    x_mid = 0.5 * (rd.table.start[i_max] + rd.table.end[i_max]) - rd.table.start[0]
    t_mid = x_mid / (speed / 3.6)
    z = [max(0.0, t_mid - zoom / 2), min(float(t[-1]), t_mid + zoom / 2)]
    pw = np.vstack([CHAIN * np.abs(runs["paper"]["eq11_power"][:n]), runs["physical"]["load_power"][:n]])
    ps, qs = runs["paper"].summary, runs["physical"].summary
    attrs = {"speed_kmh": speed, "zoom_s": [float(x) for x in z],
             "paper_status": runs["paper"].status, "physical_status": runs["physical"].status,
             "paper_mean_abs_relative_acceleration_m_s2": _num(ps.get("mean_abs_relative_acceleration_m_s2")),
             "paper_peak_relative_acceleration_m_s2": _num(ps.get("peak_relative_acceleration_m_s2")),
             "paper_mean_recoverable_power_W": _paper_power(ps),
             "physical_a_w_m_s2": _num(qs.get("a_w_m_s2")),
             "physical_mean_abs_relative_acceleration_m_s2": _num(qs.get("mean_abs_relative_acceleration_m_s2")),
             "physical_peak_body_acceleration_m_s2": _num(qs.get("peak_body_acceleration_m_s2")),
             "physical_mean_load_power_W": _num(qs.get("mean_load_power_W")),
             "physical_mean_dissipated_power_W": _num(qs.get("mean_dissipated_power_W")),
             "road_bound_W": road_bound(gd0=rd.gd_mean, speed=speed / 3.6, tyre_stiffness=quarter_car().tyre_stiffness),
             "propulsion_power_W": propulsion_power(speed / 3.6)}
    return xr.Dataset(
        {"excitation": _var(np.vstack([r["excitation"][:n] for r in runs.values()]), ("model", "time"), "m/s^2",
                            "excitation: base acceleration (paper model) / road acceleration (quarter car)"),
         "relative_acceleration": _var(np.vstack([r["relative_acceleration"][:n] for r in runs.values()]),
                                       ("model", "time"), "m/s^2", "relative acceleration y''"),
         "body_acceleration": _var(np.vstack([r["body_acceleration"][:n] for r in runs.values()]),
                                   ("model", "time"), "m/s^2", "absolute body acceleration"),
         "power": _var(pw, ("model", "time"), "W", "recoverable (paper) / load (physical) power")},
        coords={"model": ["paper", "physical"], "time": ("time", t, {"units": "s"})},
        attrs=_attrs("fig10", f"Road response at {speed:g} km/h", "Figs. 10-11, section 3.3",
                     {**_paper_choices(paper_model(), "quarter-car"), **_road_choices(rd),
                      "physical_power": "load power i^2 R_L of the medium-car coil"}, **attrs),
    )


def table3_speed_sweep(*, speeds=TABLE3_SPEEDS, length: float | None = None, workers: int | None = None) -> xr.Dataset:
    """Table 3 and Fig. 12: average response acceleration and recoverable power at 10-130 km/h, both models.

    Parameters
    ----------
    speeds : sequence of float, optional
        Speeds [km/h].
    length : float, optional
        Road length [m] (default: the whole 10 km table, driven once at every speed, as the paper did).
    workers : int, optional
        Threads [-].

    Returns
    -------
    xarray.Dataset
        Over ``speed`` [km/h]: the printed values ``paper_accel`` [m/s^2], ``paper_power`` [W]; the paper model
        ``paper_model_accel`` (mean ``|y''|``) [m/s^2], ``paper_model_power`` (0.1125 mean ``|Eq. 11|``) [W];
        the physical quarter car ``physical_a_w``, ``physical_accel`` (mean ``|y''|``) [m/s^2],
        ``physical_power`` (load) and

        ``physical_dissipated`` [W]; ``road_bound`` and ``propulsion_power`` [W].
    """
    from magspring.studies.forensics import PAPER_TABLE3

    sp = np.asarray(speeds, dtype=float)
    rd = _road(length)
    qc = quarter_car()
    pts, durs = [], []
    for v_kmh in sp:
        exc = rd.profile.at_speed(v_kmh / 3.6, unit="m/s")
        pts.append(((paper_model(), exc), (qc, exc)))
        durs.append(exc.duration)
    # the road is driven once at every speed: durations differ, so each speed is its own batch of two
    out = {k: np.full(sp.size, np.nan) for k in ("pa", "pp", "qa", "qacc", "qp", "qd", "pl", "ql")}
    status = {"paper": [], "physical": []}
    for i, (pair, dur) in enumerate(zip(pts, durs, strict=True)):
        r_p, r_q = run_batch(list(pair), dur, settle=min(2.0, 0.1 * dur), workers=workers)
        out["pa"][i] = _num(r_p.summary.get("mean_abs_relative_acceleration_m_s2"))
        out["pp"][i] = _paper_power(r_p.summary)
        out["qa"][i] = _num(r_q.summary.get("a_w_m_s2"))
        out["qacc"][i] = _num(r_q.summary.get("mean_abs_relative_acceleration_m_s2"))
        out["qp"][i] = _num(r_q.summary.get("mean_load_power_W"))
        out["qd"][i] = _num(r_q.summary.get("mean_dissipated_power_W"))
        out["pl"][i] = _num(r_p.summary.get("ledger_residual_rel"))
        out["ql"][i] = _num(r_q.summary.get("ledger_residual_rel"))
        status["paper"].append(r_p.status)
        status["physical"].append(r_q.status)
    paper_a = np.array([PAPER_TABLE3[int(v)][0] if int(v) in PAPER_TABLE3 else np.nan for v in sp])
    paper_p = np.array([PAPER_TABLE3[int(v)][1] * 1e3 if int(v) in PAPER_TABLE3 else np.nan for v in sp])
    bound = np.array([road_bound(gd0=rd.gd_mean, speed=v / 3.6, tyre_stiffness=qc.tyre_stiffness) for v in sp])
    prop = np.array([propulsion_power(v / 3.6) for v in sp])
    dims = ("speed",)
    return xr.Dataset(
        {"paper_accel": _var(paper_a, dims, "m/s^2", "Table 3 as printed: average response acceleration"),
         "paper_power": _var(paper_p, dims, "W", "Table 3 as printed: average recoverable power (kW x 1e3)"),
         "paper_model_accel": _var(out["pa"], dims, "m/s^2", "paper model: mean |y''|"),
         "paper_model_power": _var(out["pp"], dims, "W", "paper model: 0.1125 x mean |Eq. 11|"),
         "physical_a_w": _var(out["qa"], dims, "m/s^2", "quarter car: ISO 2631-1 a_w of the body"),
         "physical_accel": _var(out["qacc"], dims, "m/s^2", "quarter car: mean |y''| of the suspension"),
         "physical_power": _var(out["qp"], dims, "W", "quarter car: mean load power"),
         "physical_dissipated": _var(out["qd"], dims, "W", "quarter car: mean total dissipation"),
         "paper_model_ledger_residual": _var(out["pl"], dims, "-", "paper model: relative energy-ledger residual"),
         "physical_ledger_residual": _var(out["ql"], dims, "-", "quarter car: relative energy-ledger residual"),
         "road_bound": _var(bound, dims, "W", "road bound pi^2 k_t Gd n0^2 V"),
         "propulsion_power": _var(prop, dims, "W", "propulsion power of a 1600 kg car"),
         "paper_model_status": (dims, np.array(status["paper"], dtype=str)),
         "physical_status": (dims, np.array(status["physical"], dtype=str))},
        coords={"speed": ("speed", sp, {"units": "km/h"})},
        attrs=_attrs("table3", "Speed sweep on the road (Table 3, Fig. 12)", "Table 3 and Fig. 12, section 3.3",
                     {**_paper_choices(paper_model(), "quarter-car"), **_road_choices(rd),
                      "physical_power": "load power i^2 R_L of the medium-car coil"}),
    )


def fig13_mass_sweep(*, masses=(100.0, 200.0, 400.0, 800.0, 1200.0, 1600.0, 2000.0), speeds=(50.0, 100.0),
                     length: float | None = 2000.0, workers: int | None = None) -> xr.Dataset:
    """Fig. 13: average response and recoverable power vs the mass on one corner, at 50 and 100 km/h.

    Parameters
    ----------
    masses : sequence of float, optional
        Corner masses [kg] (the same magnets carry all of them; a mass they cannot carry gives NaN).
    speeds : sequence of float, optional
        Speeds [km/h].
    length : float, optional
        Road length [m] (default the first 2 km of the table).
    workers : int, optional
        Threads [-].

    Returns
    -------
    xarray.Dataset
        Over ``speed`` x ``mass``: ``paper_model_accel``, ``paper_model_power``, ``physical_a_w``,
        ``physical_power``, ``road_bound``.
    """
    rd = _road(length)
    ms_ = np.asarray(masses, dtype=float)
    sp = np.asarray(speeds, dtype=float)
    shape = (sp.size, ms_.size)
    pa, pp, qa, qp, bd = (np.full(shape, np.nan) for _ in range(5))
    for i, v in enumerate(sp):
        exc = rd.profile.at_speed(v / 3.6, unit="m/s")
        dur = exc.duration
        pts, where = [], []
        for j, m in enumerate(ms_):
            try:
                pm = paper_model(mass=float(m))
                pm.equilibrium_gap  # noqa: B018 - raises PhysicsError when the magnets cannot carry m
                pts.append((pm, exc))
                where.append(("p", j))
            except (InputError, ValueError):
                pass
            try:
                q = quarter_car(sprung_mass=float(m))
                q.equilibrium_gap  # noqa: B018 - raises PhysicsError when the magnets cannot carry m
                pts.append((q, exc))
                where.append(("q", j))
            except (InputError, ValueError):
                pass
            bd[i, j] = road_bound(gd0=rd.gd_mean, speed=v / 3.6, tyre_stiffness=quarter_car().tyre_stiffness)
        res = run_batch(pts, dur, settle=min(2.0, 0.1 * dur), workers=workers)
        for (kind, j), r in zip(where, res, strict=True):
            if kind == "p":
                pa[i, j] = _num(r.summary.get("mean_abs_relative_acceleration_m_s2"))
                pp[i, j] = _paper_power(r.summary)
            else:
                qa[i, j] = _num(r.summary.get("a_w_m_s2"))
                qp[i, j] = _num(r.summary.get("mean_load_power_W"))
    dims = ("speed", "mass")
    return xr.Dataset(
        {"paper_model_accel": _var(pa, dims, "m/s^2", "paper model: mean |y''|"),
         "paper_model_power": _var(pp, dims, "W", "paper model: 0.1125 mean |Eq. 11|"),
         "physical_a_w": _var(qa, dims, "m/s^2", "quarter car: a_w"),
         "physical_power": _var(qp, dims, "W", "quarter car: load power"),
         "road_bound": _var(bd, dims, "W", "road bound")},
        coords={"speed": ("speed", sp, {"units": "km/h"}), "mass": ("mass", ms_, {"units": "kg"})},
        attrs=_attrs("fig13", "Mass on one corner", "Fig. 13, section 3.3",
                     {**_paper_choices(paper_model(), "quarter-car"), **_road_choices(rd),
                      "mass_sweep": "same magnets (paper-n52) for every mass; sprung mass of the quarter car"}),
    )


def forensics_study(*, quick: bool = False) -> xr.Dataset:
    """Table 3 forensics (:mod:`magspring.studies.forensics`), with the best matches in attrs.

    Parameters
    ----------
    quick : bool, optional
        Three speeds and 60 s runs instead of the full table [-].

    Returns
    -------
    xarray.Dataset
        The forensics dataset; attrs ``best_overall``, ``best_power``, ``best_accel`` (JSON).
    """
    from magspring.studies.forensics import best_match, table3_forensics

    ds = table3_forensics(speeds=(20, 60, 120), duration=60.0) if quick else table3_forensics()
    for q in ("both", "power", "accel"):
        bm = best_match(ds, quantity=q)
        ds.attrs[f"best_{'overall' if q == 'both' else q}"] = json.dumps(
            {k: v for k, v in vars(bm).items() if not hasattr(v, "shape")}, default=str)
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
        StudySpec("fig13", "Mass on one corner", "Fig. 13, section 3.3", fig13_mass_sweep, {},
                  {"length": 500.0, "masses": (200.0, 400.0, 1600.0)}),
        StudySpec("forensics", "Table 3 forensics", "Table 3, section 3.3", forensics_study, {}, {"quick": True}),
    )
}
"""The studies of ``magspring reproduce`` in report order."""
