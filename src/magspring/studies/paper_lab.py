"""The paper's studies under laboratory inputs: restoring force (Fig. 3), sinusoids (Figs. 5-6), white noise (Fig. 7).

Each returns an :class:`xarray.Dataset` (units in the variables' attrs, choices in the dataset attrs); the choices
are those of :mod:`magspring.studies.paper`.
"""

from __future__ import annotations

import itertools
import math
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np
import xarray as xr

from magspring._validate import check_positive
from magspring.constants import G
from magspring.errors import InputError
from magspring.excitation.signals import Sinusoid, WhiteNoise
from magspring.metrics.bound import white_noise_bound
from magspring.physics.springs import fig3_curves
from magspring.solve.api import simulate
from magspring.solve.batch import run_batch
from magspring.studies.paper_common import (
    CHAIN,
    SE_ESTIMATOR,
    _attrs,
    _num,
    _paper_choices,
    _paper_power,
    _se,
    _se_var,
    _var,
    paper_model,
    physical_model,
)

__all__ = ["fig3_restoring_force", "fig5_sinusoid_maps", "fig6_time_response", "fig7_white_noise"]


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
        ``peak_electrical_power`` [W]; attr ``white_noise_bound_W`` (m G / 4). The means carry batch-means
        standard errors ``<name>_se`` [W] (the noise is Gaussian: the estimator's own case); the paper model's
        ``mean_recoverable_power_se`` is NaN (Eq. 11 takes the base velocity, a random walk: not stationary).
    """
    dur = check_positive("duration", duration, "[s]")
    z0, z1 = float(zoom[0]), float(zoom[1])
    if not 0 <= z0 < z1 <= dur:
        z0, z1 = 0.5 * dur, min(dur, 0.5 * dur + 0.5)
    noise = WhiteNoise.from_g2(9.8e-4, 2000.0, seed=seed)
    rec = noise.sample(dur)
    keep = ("excitation", "relative_acceleration", "eq11_power", "electrical_power")
    # the two runs on two threads (the compiled loops release the GIL): each result is what a run alone gives; no
    # a_w is read, so the runs skip the ISO 2631 weighting filter
    with ThreadPoolExecutor(max_workers=2) as pool:
        runs = dict(zip(("paper", "physical"),
                        pool.map(lambda m: simulate(m, rec, dur, signals=keep, summary="unweighted"),
                                 (paper_model(), physical_model())), strict=True))
    t = runs["paper"].time
    zsel = (t >= z0) & (t <= z1)
    nb = max(10, int(bins))
    edges = np.linspace(0, t.size, nb + 1).astype(int)

    def env(x, fn):
        if x.size == edges[-1] and np.all(edges[1:] > edges[:-1]):  # every bin holds samples: one ufunc pass
            return (np.minimum if fn is np.min else np.maximum).reduceat(x, edges[:-1])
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
    # batch-means standard errors (the summaries' window is the whole record, as the means above); the paper
    # model's 0.1125 |Eq. 11| has none: Eq. 11 takes the base velocity, the integral of the noise (a random walk),
    # so its record mean grows with the record length (sqrt(T)) instead of settling, and batch means do not apply
    missing = "NaN where the run has no standard error: it stopped early, or its value is NaN"
    data["mean_recoverable_power_se"] = _se_var(
        [math.nan, _se(runs["physical"].summary, "mean_electrical_power_W", CHAIN)], ("model",), "W",
        "average recoverable power",
        missing + "; the paper model has none: Eq. 11 uses the base velocity, a random walk under white noise, so "
                  "its mean |Eq. 11| is not stationary (it grows with the record length) and batch means do not "
                  "apply")
    data["mean_electrical_power_se"] = _se_var([_se(r.summary, "mean_electrical_power_W") for r in runs.values()],
                                               ("model",), "W", "mean electrical dissipation", missing)
    data["mean_dissipated_power_se"] = _se_var([_se(r.summary, "mean_dissipated_power_W") for r in runs.values()],
                                               ("model",), "W", "mean total dissipation", missing)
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
                     psd_g2_per_Hz=9.8e-4, psd_m2_s4_per_Hz=g0, band_Hz=2000.0, duration_s=dur, seed=seed,
                     standard_error=SE_ESTIMATOR, standard_error_conservative=0,
                     standard_error_input="Gaussian white noise (independent normal samples, band-limited by FFT): "
                                          "the estimator's own case, neither conservative nor optimistic; the peaks "
                                          "have no standard error"),
    )
