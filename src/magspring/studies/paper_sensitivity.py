"""How the paper-model road numbers depend on the road input the paper never states (band, spacing, at-speed recipe).

Table 3, Figs. 10-11 and Fig. 13 drive the paper's equations with magspring's road: the synthetic Brisbane-like IRI
table through :func:`magspring.roads.profile_from_iri` (ISO 8608 w = 2, band 0.011-2.83 cycle/m clipped to the
record, dx 0.125 m) and :meth:`magspring.excitation.profile.RoadProfile.at_speed` (cubic spline in distance,
shortest wavelength ``max(2 dx, 0.25 m)``, 8 points per wavelength, point contact). The paper states none of these.
:func:`band_sensitivity` reruns the paper model and the physical quarter car at 50 km/h with each choice changed
and records the ratio of every number to the base case (the road of Table 3).

The speed law of the paper model's acceleration
-----------------------------------------------
Road (ISO 8608): one-sided elevation PSD ``Gd(n) = Gd(n0) (n/n0)^-w`` [m^3] for ``n1 <= n <= n2`` [cycle/m],
``n0 = 0.1`` cycle/m. At a constant speed v [m/s] the tyre sees ``z(t) = z(x = v t)``, so the base acceleration is
``a(t) = v^2 z''(x)``. The spatial PSD of ``z''`` is ``(2 pi n)^4 Gd(n)``, hence

    sigma_a^2 = v^4 (2 pi)^4 Gd(n0) n0^w Int_{n1}^{n2} n^(4-w) dn        (w = 2: ... (n2^3 - n1^3) / 3)

and ``sigma_a ~ v^2`` for any waviness, because the band is fixed in *distance* (cycle/m): in time the
acceleration PSD is ``(2 pi)^4 Gd(n0) n0^2 v f^2`` (w = 2) on ``[v n1, v n2]``, and integrating ``v f^2`` over a
band that widens as v gives ``v . v^3``. (A ``v^0.5`` law would need a band fixed in Hz: ``Int v f^2 df`` over fixed
``[f1, f2]`` grows as v. No band of this road is fixed in Hz, so the band's clipping sets the level, ``~ n2^1.5``
for w = 2, not the exponent.)

Through a spring of natural frequency ``fn`` [Hz] and damping ratio ``zeta`` the relative acceleration
``y'' = x'' - z''`` is the road's times ``H(r) = r^2 / (1 - r^2 + 2 i zeta r)``, ``r = v n / fn``, so::

    sigma_y''(v) = v^2 (2 pi)^2 sqrt(Gd(n0) n0^w Int_{n1}^{n2} n^(4-w) |H(v n / fn)|^2 dn).

Far above resonance ``|H| -> 1``: the body stands still and ``y''`` *is* the road acceleration, ``~ v^2`` (the
soft-spring limit, :func:`relative_acceleration_rms` with ``natural_frequency=None``). Near resonance the body's
own motion adds (``|H|`` up to ``1/(2 zeta)``), most at low speed where ``fn / v`` lies inside the band, so the
exponent falls below 2. In the stiff limit (``fn >> v n2``) ``|H|^2 -> r^4`` and ``sigma ~ v^4``.
:func:`speed_exponent` fits ``ln sigma`` against ``ln v`` over the speeds (the estimator used for the simulated
laws), and the study compares it with the simulated paper model.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import xarray as xr

from magspring._validate import check_positive
from magspring.errors import InputError
from magspring.solve.batch import run_batches
from magspring.studies.paper_common import _attrs, _num, _paper_choices, _paper_power, _var, paper_model, quarter_car
from magspring.studies.paper_road import TABLE3_SPEEDS, _road, _road_choices

__all__ = ["band_sensitivity", "relative_acceleration_rms", "speed_exponent"]

N0 = 0.1
"""ISO 8608 reference spatial frequency n0 [cycle/m]."""

ISO_LOW = 0.011
"""Lower edge of the ISO 8608 band [cycle/m] (the band rows keep it and move the upper edge)."""

BASE_DX = 0.125
"""Sample spacing of Table 3's road [m]."""

INTERPOLATIONS: dict[str, dict[str, Any]] = {
    "8 points per wavelength -> 4": {"points_per_wavelength": 4},
    "8 points per wavelength -> 16": {"points_per_wavelength": 16},
    "tyre envelope: 0.25 m moving average": {"envelope": "moving_average", "contact_length": 0.25},
    "low-pass in distance at 2 cycle/m (shortest wavelength 0.5 m)": {"shortest_wavelength": 0.5},
}
"""The at-speed recipes tried beside Table 3's (``RoadProfile.at_speed`` keyword arguments)."""


# --- the closed form ---------------------------------------------------------------------------------------------
def relative_acceleration_rms(speed: float, band: Sequence[float], *, gd0: float = 1.0, waviness: float = 2.0,
                              natural_frequency: float | None = None, damping_ratio: float = 0.0) -> float:
    """RMS relative acceleration of a linear base-excited oscillator on an ISO 8608 road (module docstring).

    ``sigma = v^2 (2 pi)^2 sqrt(Gd(n0) n0^w Int n^(4-w) |H(v n / fn)|^2 dn)`` over the band, ``H = 1`` without a
    spring (the road acceleration itself), else ``H(r) = r^2 / (1 - r^2 + 2 i zeta r)`` (ISO 8608; single-degree-
    of-freedom base excitation, e.g. Wong, *Theory of Ground Vehicles*, ch. 7).

    Parameters
    ----------
    speed : float
        Constant speed v [m/s].
    band : (float, float)
        Spatial band [cycle/m], ``0 < n1 < n2``.
    gd0 : float, optional
        Level Gd(n0) [m^3] (default 1: the speed law does not depend on it).
    waviness : float, optional
        ISO 8608 waviness w [-] (default 2).
    natural_frequency : float, optional
        Undamped natural frequency fn [Hz]; None: no spring (``y'' = -z''``, the soft-spring limit).
    damping_ratio : float, optional
        Damping ratio zeta [-] (with ``natural_frequency``).

    Returns
    -------
    float
        RMS of ``y''`` [m/s^2].
    """
    from scipy import integrate

    v = check_positive("speed", speed, "[m/s]")
    if len(band) != 2 or not 0 < float(band[0]) < float(band[1]):
        raise InputError(f"band must be (n1, n2) cycle/m with 0 < n1 < n2, got {band!r}; e.g. (0.011, 2.83)")
    n1, n2 = float(band[0]), float(band[1])
    w = float(waviness)
    fn = None if natural_frequency is None else check_positive("natural_frequency", natural_frequency, "[Hz]")
    z = float(damping_ratio)
    if z < 0:
        raise InputError(f"damping_ratio must be >= 0, got {z:g}")
    if fn is None:
        integral = (n2 ** (5 - w) - n1 ** (5 - w)) / (5 - w) if w != 5 else math.log(n2 / n1)
    else:
        def f(n: float) -> float:
            r2 = (v * n / fn) ** 2
            return n ** (4 - w) * r2 * r2 / ((1 - r2) ** 2 + 4 * z * z * r2)

        n_res = fn / v
        pts = [n_res] if n1 < n_res < n2 else None
        integral = integrate.quad(f, n1, n2, points=pts, limit=400, epsabs=0.0, epsrel=1e-10)[0]
    return v * v * (2 * math.pi) ** 2 * math.sqrt(gd0 * N0 ** w * integral)


def speed_exponent(speeds: Sequence[float], band: Sequence[float], *, waviness: float = 2.0,
                   natural_frequency: float | None = None, damping_ratio: float = 0.0) -> float:
    """The exponent p of ``sigma_y'' ~ v^p``: least-squares slope of ln :func:`relative_acceleration_rms` on ln v.

    Parameters
    ----------
    speeds : sequence of float
        Speeds [m/s] (at least two, > 0; m/s matters with a spring: ``r = v n / fn``).
    band, waviness, natural_frequency, damping_ratio
        As :func:`relative_acceleration_rms` ([cycle/m], [-], [Hz], [-]).

    Returns
    -------
    float
        p [-]: exactly 2 without a spring, 4 in the stiff limit.
    """
    v = np.asarray(speeds, dtype=float)
    if v.size < 2 or np.any(~np.isfinite(v)) or np.any(v <= 0):
        raise InputError(f"speeds must be >= 2 finite values > 0, got {speeds!r}")
    s = [relative_acceleration_rms(float(x), band, waviness=waviness, natural_frequency=natural_frequency,
                                   damping_ratio=damping_ratio) for x in v]
    return _slope(v, np.asarray(s))


def _slope(x: np.ndarray, y: np.ndarray) -> float:
    ok = np.isfinite(y) & (y > 0)
    if ok.sum() < 2:
        return math.nan
    return float(np.polyfit(np.log(x[ok]), np.log(y[ok]), 1)[0])


# --- the study ---------------------------------------------------------------------------------------------------
def _cases(band_edges, dxs, interpolations) -> list[dict[str, Any]]:
    """Every road input tried: Table 3's, the band edge x spacing grid, and the at-speed recipes."""
    out = [{"case": "base: Table 3's road", "choice": "base", "band": None, "dx": BASE_DX, "at_speed": {}}]
    for n2 in dict.fromkeys(band_edges):  # each edge once, in the order given
        n2 = check_positive("band edge", n2, "[cycle/m]")
        if n2 <= ISO_LOW:
            raise InputError(f"band upper edge {n2:g} cycle/m must exceed the ISO lower edge {ISO_LOW} cycle/m")
        for dx in dxs:
            dx = check_positive("dx", dx, "[m]")
            if n2 >= 0.5 / dx * (1 - 1e-6):  # at or above Nyquist: the spacing cannot carry the band
                continue
            out.append({"case": f"band {ISO_LOW:g}-{n2:g} cycle/m, dx {dx:g} m", "choice": "band x spacing",
                        "band": (ISO_LOW, n2), "dx": dx, "at_speed": {"shortest_wavelength": 2 * dx}})
    for name, kw in interpolations.items():
        out.append({"case": f"at speed: {name}", "choice": "interpolation", "band": None, "dx": BASE_DX,
                    "at_speed": dict(kw)})
    return out


def _eq9_zeta(model, zeta: float) -> float:
    """The damping ratio Eq. (9) gives at the paper model's static gap, ``c_eq9 / (2 sqrt(k m))`` [-] (k tangent)."""
    from magspring.physics.paper import paper_eq9_damping

    sp = model.effective_spring
    y0 = model.equilibrium_gap
    c9 = float(paper_eq9_damping(y0, model.mass, zeta, travel=sp.travel, radius=sp.radius, thickness=sp.thickness,
                                 remanence=sp.remanence, model=model.force_law, mu0=model.mu0, negative="abs"))
    return c9 / (2.0 * math.sqrt(float(sp.stiffness(y0)) * model.mass))


def _law_jobs(rd, speeds) -> list[tuple[list, float, dict]]:
    """The batches of :func:`_law`: per speed, the paper model with Eq. 9 damping and with tangent damping."""
    jobs = []
    for v in speeds:
        exc = rd.profile.at_speed(v / 3.6, unit="m/s")
        dur = exc.duration
        # only means of |y''| and RMS: neither the weighting filter nor the standard errors' batch sums
        jobs.append(([(paper_model(), exc), (paper_model(damping_law="tangent"), exc)], dur,
                     {"settle": min(2.0, 0.1 * dur), "summary": "unweighted", "standard_errors": False}))
    return jobs


def _law(results, n: int) -> dict[str, np.ndarray]:
    """Mean |y''| and RMS y'' of the paper model (Eq. 9 damping, and tangent damping) and of the road vs speed,
    from the results of :func:`_law_jobs`'s batches."""
    out = {k: np.full(n, np.nan) for k in ("eq9", "tangent", "road", "eq9_rms", "tangent_rms", "road_rms")}
    for i, (r9, rt) in enumerate(results):
        out["eq9"][i] = _num(r9.summary.get("mean_abs_relative_acceleration_m_s2"))
        out["tangent"][i] = _num(rt.summary.get("mean_abs_relative_acceleration_m_s2"))
        out["road"][i] = _num(r9.summary.get("mean_abs_base_acceleration_m_s2"))
        out["eq9_rms"][i] = _num(r9.summary.get("rms_relative_acceleration_m_s2"))
        out["tangent_rms"][i] = _num(rt.summary.get("rms_relative_acceleration_m_s2"))
        out["road_rms"][i] = _num(r9.summary.get("rms_base_acceleration_m_s2"))
    return out


def band_sensitivity(*, speeds: Sequence[float] = (50.0,), band_edges: Sequence[float] = (1.0, 2.0, 2.83, 4.0, 5.66),
                     dxs: Sequence[float] = (0.125, 0.0625), interpolations: Mapping[str, Mapping] | None = None,
                     law_speeds: Sequence[float] = TABLE3_SPEEDS, length: float | None = None, seed: int = 1,
                     workers: int | None = None) -> xr.Dataset:
    """Sensitivity of the paper-model and quarter-car road numbers to the unstated road input; the speed law.

    Cases (``case`` axis, coordinate ``choice``): the base case (Table 3's road: ISO band 0.011-2.83 cycle/m,
    dx 0.125 m, ``at_speed`` defaults); every band upper edge at every spacing that resolves it (an edge at or
    above the Nyquist frequency ``1/(2 dx)`` is skipped; these rows take ``shortest_wavelength = 2 dx``, i.e. no
    low-pass in distance, so the band alone limits the road, as in the base case); and each at-speed recipe of
    ``interpolations`` on the base road. Each case drives the paper model (:func:`paper_model`) and the quarter
    car (:func:`quarter_car`) once over the road at each speed.

    Parameters
    ----------
    speeds : sequence of float, optional
        Speeds [km/h] (default 50, the speed of Figs. 10-11).
    band_edges : sequence of float, optional
        Upper band edges n2 [cycle/m] (lower edge 0.011 cycle/m, ISO 8608).
    dxs : sequence of float, optional
        Profile spacings [m].
    interpolations : mapping of str to dict, optional
        Name -> ``RoadProfile.at_speed`` keyword arguments [-] (default :data:`INTERPOLATIONS`).
    law_speeds : sequence of float, optional
        Speeds of the speed-law fit [km/h] (default Table 3's; on the base road).
    length : float, optional
        Road length [m] (default the whole 10 km table).
    seed : int, optional
        Seed of the road synthesis [-].
    workers : int, optional
        Threads [-].

    Returns
    -------
    xarray.Dataset
        Over ``case`` x ``model`` (paper, physical) x ``speed``: ``power`` [W] (paper: 0.1125 mean ``|Eq. 11|``;
        physical: mean load power, Table 3's columns), ``recoverable_power`` [W] (physical: load x MPPT x system
        efficiency), ``accel`` (mean ``|y''|``), ``a_w`` (ISO 2631-1), ``road_accel`` (mean ``|z''|``) [m/s^2] and
        ``power_ratio``, ``accel_ratio``, ``a_w_ratio`` [-] to the base case. Case coordinates: ``choice``, the
        realised ``band_low``/``band_high`` [cycle/m], ``dx`` [m], ``shortest_wavelength`` [m],
        ``points_per_wavelength`` [-], ``at_speed`` (JSON). Over ``law_speed`` [km/h]: ``law_paper_accel``,
        ``law_tangent_accel``, ``law_road_accel`` (mean ``|.|``), ``law_paper_rms``, ``law_tangent_rms``,
        ``law_road_rms`` and the linear theory's ``law_theory_rms`` [m/s^2]. Attrs: ``base_case``,
        ``base_band_cycles_per_m``, the fitted and derived exponents and ``speed_law_explanation``.
    """
    interp = INTERPOLATIONS if interpolations is None else dict(interpolations)
    sp = np.atleast_1d(np.asarray(speeds, dtype=float))
    cases = _cases(band_edges, dxs, interp)
    if len(cases) < 2:
        raise InputError("no case beside the base one: give band_edges below 1/(2 dx) or interpolations")
    shape = (len(cases), 2, sp.size)
    keys = ("power", "recoverable_power", "accel", "a_w", "road_accel")
    out = {k: np.full(shape, np.nan) for k in keys}
    coord = {k: [] for k in ("band_low", "band_high", "dx", "shortest_wavelength", "points_per_wavelength")}
    jobs = []  # every case at every speed, then the speed law: all their batches on one pool of threads
    for i, c in enumerate(cases):
        rd = _road(length, seed, band=c["band"], dx=c["dx"], cache=i == 0)  # the base road is Table 3's
        n1, n2 = rd.profile.meta["band_cycle_per_m"]
        for v in sp:
            exc = rd.profile.at_speed(v / 3.6, unit="m/s", **c["at_speed"])
            dur = exc.duration
            # no standard error is read here: the runs skip the batch sums
            jobs.append(([(paper_model(), exc), (quarter_car(), exc)], dur,
                         {"settle": min(2.0, 0.1 * dur), "standard_errors": False}))
        coord["band_low"].append(float(n1))
        coord["band_high"].append(float(n2))
        coord["dx"].append(float(rd.profile.dx))
        coord["shortest_wavelength"].append(float(exc.meta["shortest_wavelength_m"]))
        coord["points_per_wavelength"].append(int(exc.meta["points_per_wavelength"]))
    base_rd = _road(length, seed)
    law_v = np.asarray(law_speeds, dtype=float)
    jobs += _law_jobs(base_rd, law_v)
    results = run_batches(jobs, workers=workers)
    for i in range(len(cases)):
        for j in range(sp.size):
            for m, r in enumerate(results[i * sp.size + j]):
                s = r.summary
                out["power"][i, m, j] = _paper_power(s) if m == 0 else _num(s.get("mean_load_power_W"))
                out["recoverable_power"][i, m, j] = (_paper_power(s) if m == 0
                                                     else _num(s.get("mean_recoverable_power_W")))
                out["accel"][i, m, j] = _num(s.get("mean_abs_relative_acceleration_m_s2"))
                out["a_w"][i, m, j] = _num(s.get("a_w_m_s2"))
                out["road_accel"][i, m, j] = _num(s.get("mean_abs_base_acceleration_m_s2"))
    law = _law(results[len(cases) * sp.size:], law_v.size)
    model = paper_model()
    fn = model.effective_spring.natural_frequency(model.mass, g=model.g)
    zeta = float(model.describe()["zeta"])
    zeta9 = _eq9_zeta(model, zeta)
    band0 = tuple(float(x) for x in base_rd.profile.meta["band_cycle_per_m"])
    fit = {k: _slope(law_v, law[k]) for k in law}
    derived_soft = speed_exponent(law_v / 3.6, band0)
    derived_linear = speed_exponent(law_v / 3.6, band0, natural_frequency=fn, damping_ratio=zeta)
    derived_eq9 = speed_exponent(law_v / 3.6, band0, natural_frequency=fn, damping_ratio=zeta9)
    theory = [relative_acceleration_rms(v / 3.6, band0, gd0=base_rd.gd_mean, natural_frequency=fn,
                                        damping_ratio=zeta) for v in law_v]
    band_txt = "-".join(f"{x:g}" for x in band0)
    dims = ("case", "model", "speed")
    data = {k: _var(out[k], dims, u, ln) for k, u, ln in (
        ("power", "W", "paper: 0.1125 x mean |Eq. 11|; physical: mean load power (Table 3's power columns)"),
        ("recoverable_power", "W", "paper: 0.1125 x mean |Eq. 11|; physical: load power x MPPT x system"),
        ("accel", "m/s^2", "mean |y''| of the relative acceleration"),
        ("a_w", "m/s^2", "ISO 2631-1 a_w of the body acceleration"),
        ("road_accel", "m/s^2", "mean |z''| of the road (base) acceleration"))}
    with np.errstate(invalid="ignore", divide="ignore"):
        for k in ("power", "accel", "a_w"):
            data[f"{k}_ratio"] = _var(out[k] / out[k][:1], dims, "-", f"{k} / the base case's")
    for k, ln in (("eq9", "paper model (Eq. 9 damping, as Table 3): mean |y''|"),
                  ("tangent", "paper model, tangent damping 2 zeta sqrt(k m) at the static gap: mean |y''|"),
                  ("road", "road (base) acceleration: mean |z''|")):
        name = "paper" if k == "eq9" else k
        data[f"law_{name}_accel"] = _var(law[k], ("law_speed",), "m/s^2", ln)
        data[f"law_{name}_rms"] = _var(law[f"{k}_rms"], ("law_speed",), "m/s^2", ln.replace("mean |", "RMS |"))
    data["law_theory_rms"] = _var(theory, ("law_speed",), "m/s^2",
                                  "linear response on the nominal road (mean Gd, base band, tangent fn and zeta)")
    with np.errstate(invalid="ignore", divide="ignore"):
        theory_err = float(np.nanmax(np.abs(np.asarray(theory) / law["tangent_rms"] - 1.0)))
    explanation = (
        f"Through the paper-n52 magnets (tangent natural frequency {fn:.3g} Hz, zeta {zeta:g}) the body hardly "
        f"moves at the road's frequencies (v n up to {band0[1]:g} cycle/m x v), so the paper model's relative "
        f"acceleration y'' = x'' - z'' is nearly the road's own acceleration z'' = v^2 z''(x). Its RMS on an "
        f"ISO 8608 road whose band [{band_txt}] cycle/m is fixed in distance grows as v^{derived_soft:.3g} "
        f"exactly (derived: sigma^2 = v^4 (2 pi)^4 Gd(n0) n0^2 (n2^3 - n1^3)/3 for w = 2; the band's upper edge "
        f"sets the level, as n2^1.5, not the exponent); the simulated road acceleration follows "
        f"v^{fit['road']:.3g} (mean |z''|). The body's resonant motion adds most at low speed, where fn/v lies "
        f"in the band: the linear response H = r^2/(1 - r^2 + 2 i zeta r) predicts an RMS y'' growing as "
        f"v^{derived_linear:.3g} over these speeds (within {100 * theory_err:.2g} % of the simulated RMS at "
        f"every speed with tangent damping, which follows v^{fit['tangent_rms']:.3g}); with Eq. (9)'s damping "
        f"along the trajectory (Table 3's model; at the static gap it is 2 zeta_eff sqrt(k m) with zeta_eff = "
        f"{zeta9:.3g}, lighter, so more resonant motion; the linear response with zeta_eff gives "
        f"v^{derived_eq9:.3g}) the mean |y''| of Table 3 follows v^{fit['eq9']:.3g} (RMS "
        f"v^{fit['eq9_rms']:.3g}).")
    ch = {**_paper_choices(model, "quarter-car"), **_road_choices(base_rd),
          "cases": "base; band upper edge x spacing (no distance low-pass: shortest wavelength 2 dx); at-speed "
                   "recipes on the base road",
          "ratio": "each number / the base case's (Table 3's road) at the same speed and model"}
    return xr.Dataset(
        data,
        coords={"case": [c["case"] for c in cases], "model": ["paper", "physical"],
                "speed": ("speed", sp, {"units": "km/h"}),
                "choice": ("case", [c["choice"] for c in cases]),
                "band_low": ("case", coord["band_low"], {"units": "cycle/m"}),
                "band_high": ("case", coord["band_high"], {"units": "cycle/m"}),
                "dx": ("case", coord["dx"], {"units": "m"}),
                "shortest_wavelength": ("case", coord["shortest_wavelength"], {"units": "m"}),
                "points_per_wavelength": ("case", coord["points_per_wavelength"], {"units": "-"}),
                "at_speed": ("case", [json.dumps(c["at_speed"], sort_keys=True) for c in cases]),
                "law_speed": ("law_speed", law_v, {"units": "km/h"})},
        attrs=_attrs("sensitivity", "Road-input sensitivity of the road studies", "Table 3, Figs. 10-13, section 3.3",
                     ch, base_case=cases[0]["case"], base_band_cycles_per_m=band_txt, base_dx_m=BASE_DX,
                     paper_model_natural_frequency_Hz=fn, paper_model_zeta=zeta,
                     physical_wheel_hop_frequency_Hz=float(quarter_car().wheel_hop_frequency),
                     fitted_paper_accel_exponent=fit["eq9"], fitted_paper_rms_exponent=fit["eq9_rms"],
                     fitted_tangent_accel_exponent=fit["tangent"], fitted_tangent_rms_exponent=fit["tangent_rms"],
                     fitted_road_accel_exponent=fit["road"], derived_road_accel_exponent=derived_soft,
                     linear_theory_max_rel_error_tangent=theory_err,
                     derived_linear_response_exponent=derived_linear, paper_model_eq9_zeta_at_static_gap=zeta9,
                     derived_linear_response_exponent_eq9=derived_eq9, speed_law_explanation=explanation,
                     columns_are="the paper's equations with magspring's road input"),
    )
