"""Accuracy of the frequency domain against the time domain (issue 20, "Accuracy (tests)").

* A linear quarter car (the medium car's tangent spring, no device tables, no friction, no end stops, a bilateral
  tyre), with and without the coil's inductance: the spectral mean load and total power, a_w, RMS travel and RMS
  dynamic tyre load equal the time-domain values within 3 batch-means standard errors on class B and C roads at 50
  and 100 km/h; the time-domain mean dissipation also equals the road bound times ``1 - band_deficit``.
* The medium-car magnetic spring (exact magnets, K_t(y), inductance, guide friction, end stops, tyre lift-off):
  the equivalent linearisation's a_w and mean load power within 5 % of the time domain on class B and C.
* Its validity warning fires on class E, where the time domain indeed lifts the tyre and reaches the end stops,
  and not on class B, where it does neither.
* Half car: the spectral per-contact input powers (cross-spectra of the state-space model's tyre forces with the
  road velocity) against :func:`magspring.dynamics.body_linear.contact_input_power`, an independent
  implementation of the same integral from the mass, damping and stiffness matrices.

Fairness of the comparison: the synthetic profile is band-limited (ISO 8608's 0.011-2.83 cycle/m, given
explicitly), it is driven without the default anti-alias low-pass (``shortest_wavelength = 2 dx``: nothing is
filtered) and without detrending, and the spectral response integrates over the same band. The time-domain
statistical error is the engine's batch-means standard error (20 contiguous batches of the averaging window,
:mod:`magspring.solve.uncertainty`); the RMS travel has none in the summary, so it is computed here by the same
method from the stored gap signal.
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import replace

import numpy as np
import pytest

import magspring as ms
from magspring.errors import PhysicsWarning
from magspring.physics.springs import PolynomialSpring
from magspring.spectral import road_response
from magspring.spectral.equivalent import EXCEEDANCE_LIMIT, equivalent_linearisation

BAND = (0.011, 2.83)  # ISO 8608 band [cycle/m], the synthesis band and the spectral band
DX = 0.05  # profile sample interval [m]: 7 samples per shortest wavelength of the band
SETTLE = 5.0  # start of the averaging window [s] (the body mode decays with 1/(zeta omega) ~ 0.8 s)
NB = 20  # batches of the batch-means standard error (as the engine's magspring.solve.kernels.NB)

# Linear car on a Gaussian road (white_noise synthesis: complex Gaussian coefficients, so the record is a sample of
# the stationary Gaussian process the spectral integrals describe, and the batch-means error is its real sampling
# error). 1500 s gives standard errors of about 1.1 % (powers), 0.55 % (a_w, tyre load) and 0.8 % (travel).
LINEAR_SECONDS = 1500.0
# Magnetic car on a random-phase road (deterministic amplitudes): 1200 s. The batch-means standard error is
# 0.85-1.2 % of the mean load power and 0.47-0.65 % of a_w (measured), well under the 5 % tolerance; it is
# conservative for this synthesis (over 30 seeds the spread of the linear car's 300 s averages was 0.3 % for the
# power and 0.15 % for a_w, a tenth of the batch-means error), so the 5 % measures the linearisation, not the
# sampling.
MAGNETIC_SECONDS = 1200.0
# Validity check: a short run is enough to see the tyre lift and the stops reached.
VALIDITY_SECONDS = 30.0

SEEDS = {("B", 50): 1, ("B", 100): 2, ("C", 50): 3, ("C", 100): 4}  # one independent road per case


def _linear_car(inductance: bool):
    """The medium car with its tangent spring as a linear spring on the same travel and static gap, the coil kept
    (with or without its inductance), no device tables, no end stops and a bilateral tyre: every element linear."""
    car = ms.QuarterCar.from_preset("medium-car")
    coil = car.coil if inductance else replace(car.coil, inductance=0.0)
    return replace(car, suspension_spring=PolynomialSpring(k1=car.suspension_stiffness, name="linear"),
                   travel=car.suspension_travel, static_gap=car.equilibrium_gap, device=None, bump_stop=None,
                   tyre_liftoff=False, coil=coil)


def _road(road_class: str, kmh: float, seconds: float, seed: int, method: str):
    """ISO 8608 road at constant speed covering ``seconds``: band-limited to BAND, no low-pass, no detrend."""
    v = kmh / 3.6
    prof = ms.roads.iso8608_profile(road_class, length=v * (seconds + 1.0) + 10.0, dx=DX, seed=seed, method=method,
                                    band=BAND)
    assert prof.meta["band_cycle_per_m"] == BAND
    return prof.at_speed(v, shortest_wavelength=2 * DX, points_per_wavelength=4, detrend="none")


def _rms_and_se(x: np.ndarray) -> tuple[float, float]:
    """RMS of ``x`` and its batch-means standard error (NB contiguous batches; delta method on the mean square,
    SE(rms) = SE(ms) / (2 rms); Law & Kelton, ch. 9)."""
    n = x.size // NB
    ms_b = np.mean(x[: n * NB].reshape(NB, n) ** 2, axis=1)
    rms = math.sqrt(float(np.mean(x**2)))
    return rms, float(np.std(ms_b, ddof=1) / math.sqrt(NB) / (2.0 * rms))


def _mean_and_se(x: np.ndarray) -> tuple[float, float]:
    """Mean of ``x`` and its batch-means standard error (NB contiguous batches)."""
    n = x.size // NB
    m_b = np.mean(x[: n * NB].reshape(NB, n), axis=1)
    return float(np.mean(x)), float(np.std(m_b, ddof=1) / math.sqrt(NB))


@functools.cache
def _linear_runs(road_class: str, kmh: float) -> dict:
    """Time domain and spectral response of the linear car with and without inductance, on one road:
    ``{inductance: ({metric: (time domain, SE, spectral)}, spectral summary)}``."""
    exc = _road(road_class, kmh, LINEAR_SECONDS, SEEDS[road_class, kmh], "white_noise")
    out = {}
    for inductance in (True, False):
        car = _linear_car(inductance)
        res = ms.simulate(car, exc, LINEAR_SECONDS, settle=SETTLE, signals=("gap",))
        assert res.status == "ok"
        s = res.summary
        t = np.asarray(res.time)
        travel = np.asarray(res.signals["gap"])[t >= SETTLE] - car.equilibrium_gap
        spec = road_response(car, road_class, speed=kmh / 3.6, band=BAND).summary()
        vals = {k: (s[k], s[f"{k}_se"], spec[k]) for k in ("mean_load_power_W", "mean_total_dissipation_W",
                                                           "a_w_m_s2", "rms_dynamic_tyre_force_N")}
        vals["rms_travel_m"] = (*_rms_and_se(travel), spec["rms_travel_m"])
        out[inductance] = (vals, spec)
    return out


CASES = [("B", 50), ("B", 100), ("C", 50), ("C", 100)]


@pytest.mark.parametrize("inductance", [True, False], ids=["inductance", "resistive"])
@pytest.mark.parametrize(("road_class", "kmh"), CASES)
def test_linear_quarter_car_matches_time_domain(road_class, kmh, inductance):
    values, _spec = _linear_runs(road_class, kmh)[inductance]
    for key, (td, se, sp) in values.items():
        assert 0.0 < se < 0.03 * td, (key, td, se)  # a meaningful error: a few per cent at most
        assert abs(sp - td) <= 3.0 * se, f"{key}: spectral {sp:.6g}, time domain {td:.6g} +- {se:.3g} " \
                                         f"({(sp - td) / se:+.2f} SE)"


@pytest.mark.parametrize(("road_class", "kmh"), CASES)
def test_linear_dissipation_is_the_band_limited_road_bound(road_class, kmh):
    values, spec = _linear_runs(road_class, kmh)[True]
    td, se, sp = values["mean_total_dissipation_W"]
    assert 0.0 < spec["band_deficit"] < 0.05  # the ISO band carries most, not all, of the bound
    band_bound = spec["bound_W"] * (1.0 - spec["band_deficit"])
    assert abs(td - sp) <= 3.0 * se
    assert abs(td - band_bound) <= 3.0 * se, (td, se, band_bound)


@functools.cache
def _magnetic_run(road_class: str, kmh: float):
    car = ms.QuarterCar.from_preset("medium-car")
    exc = _road(road_class, kmh, MAGNETIC_SECONDS, SEEDS[road_class, kmh] + 10, "random_phase")
    res = ms.simulate(car, exc, MAGNETIC_SECONDS, settle=SETTLE, signals=("gap",))
    assert res.status == "ok"
    t = np.asarray(res.time)
    gap = _mean_and_se(np.asarray(res.signals["gap"])[t >= SETTLE])
    eq = equivalent_linearisation(car, road_class, speed=kmh / 3.6, band=BAND)
    tangent = road_response(car, road_class, speed=kmh / 3.6, band=BAND)
    return res.summary, gap, eq, tangent.summary()


@pytest.mark.parametrize(("road_class", "kmh"), CASES)
def test_magnetic_spring_equivalent_linearisation_within_5_percent(road_class, kmh):
    td, _gap, eq, _tangent = _magnetic_run(road_class, kmh)
    assert eq.converged
    sp = eq.summary()
    for key in ("a_w_m_s2", "mean_load_power_W"):
        assert td[f"{key}_se"] < 0.02 * td[key], (key, td[key], td[f"{key}_se"])  # well under the 5 % tested
        assert abs(sp[key] / td[key] - 1.0) <= 0.05, f"{key}: equivalent {sp[key]:.6g}, time domain {td[key]:.6g}"


@pytest.mark.parametrize(("road_class", "kmh"), CASES)
def test_magnetic_spring_mean_gap_shift_matches_time_domain(road_class, kmh):
    """The magnetic force is not odd about the static gap: the mean gap moves as the motion grows (a tangent
    linearisation has no shift at all). The equivalent linearisation's shift equals the time domain's mean gap
    minus the static gap within 3 standard errors."""
    _td, (gap, gap_se), eq, _tangent = _magnetic_run(road_class, kmh)
    shift = eq.mean_gap - eq.static_gap
    assert shift > 5.0 * gap_se  # a shift the time domain resolves
    assert abs(shift - (gap - eq.static_gap)) <= 3.0 * gap_se, (shift, gap - eq.static_gap, gap_se)


def test_validity_warning_fires_on_class_e_where_the_time_domain_leaves_the_linear_range():
    car = ms.QuarterCar.from_preset("medium-car")
    kmh = 50.0
    with pytest.warns(PhysicsWarning, match="not valid"):
        eq = equivalent_linearisation(car, "E", speed=kmh / 3.6, band=BAND)
    assert not eq.valid
    assert max(eq.exceedance.values()) > EXCEEDANCE_LIMIT
    res = ms.simulate(car, _road("E", kmh, VALIDITY_SECONDS, 5, "random_phase"), VALIDITY_SECONDS, settle=SETTLE,
                      store=False)
    s = res.summary
    # the warning is right: on this road the tyre leaves the road for far more than the limit's share of the time,
    # and the suspension reaches its end stops
    assert s["tyre_liftoff_events"] > 0 and s["tyre_liftoff_samples"] / s["samples_averaged"] > EXCEEDANCE_LIMIT
    assert s["bump_stop_events"] > 0


def test_validity_warning_does_not_fire_on_class_b():
    car = ms.QuarterCar.from_preset("medium-car")
    kmh = 50.0
    with warnings.catch_warnings():
        warnings.simplefilter("error", PhysicsWarning)
        eq = equivalent_linearisation(car, "B", speed=kmh / 3.6, band=BAND)
    assert eq.valid and eq.warnings == ()
    assert max(eq.exceedance.values()) < EXCEEDANCE_LIMIT
    res = ms.simulate(car, _road("B", kmh, VALIDITY_SECONDS, 5, "random_phase"), VALIDITY_SECONDS, settle=SETTLE,
                      store=False)
    s = res.summary
    assert res.status == "ok" and s["tyre_liftoff_samples"] == 0 and s["bump_stop_events"] == 0
    assert not s["near_contact"]


def _contact_powers(model, gd0: float, speed: float, points: int = 40001) -> np.ndarray:
    """Mean road input power into each contact, ``P_i = E[F_t,i z_i']``, from the linear model's transfer
    functions: ``P_i = int Re sum_j H_Fi,j(f) S_ji(f) conj(i 2 pi f) df`` over BAND with the one-track
    cross-spectra ``S_ji = G_z(f) exp(-i 2 pi f (tau_j - tau_i))`` (Newland, ch. 7), Simpson's rule in ``ln f``."""
    f = np.geomspace(BAND[0] * speed, BAND[1] * speed, points)
    om = 2.0 * math.pi * f
    gz = gd0 * (f / speed / 0.1) ** -2.0 / speed
    tau = np.asarray(model.offsets) / speed
    H = model.frf(f)
    idx = [model.output_index(o) for o in model.outputs if o.startswith("tyre_force:")]  # in the inputs' order
    S = gz[:, None, None] * np.exp(-1j * om[:, None, None] * (tau[:, None] - tau[None, :])[None])  # S[f, j, i]
    integrand = np.real(np.einsum("fij,fji->fi", H[:, idx, :], S) * np.conj(1j * om)[:, None])
    h = math.log(f[-1] / f[0]) / (points - 1)
    w = np.ones(points)
    w[1:-1:2], w[2:-1:2] = 4.0, 2.0
    return (h / 3.0) * (w * f) @ integrand


@pytest.mark.parametrize("kmh", [50, 100])
@pytest.mark.parametrize("dynamic_index", [1.0, 1.3], ids=["decoupled", "coupled"])
def test_half_car_contact_powers_match_body_linear(dynamic_index, kmh):
    from magspring.dynamics.body_linear import contact_input_power
    from magspring.dynamics.full_car import HalfCar
    from magspring.excitation.iso8608 import iso8608_gd0
    from magspring.spectral.body import linearise_body

    front = ms.QuarterCar.from_preset("medium-car")
    rear = replace(front, c_mech=400.0, tyre_stiffness=230e3)  # an asymmetric car
    car = HalfCar.with_dynamic_index(front, rear, 2.7, dynamic_index)
    v, gd0 = kmh / 3.6, iso8608_gd0("C")
    ref = contact_input_power(car, v, gd0=gd0, band=BAND, points=200_000)
    model = linearise_body(car)
    assert [o.split(":")[1] for o in model.outputs if o.startswith("tyre_force:")] == list(car.corner_names)
    mine = _contact_powers(model, gd0, v)
    for i, c in enumerate(car.corner_names):
        assert mine[i] == pytest.approx(ref[c], rel=1e-6)
    resp = road_response(model, "C", speed=v, band=BAND)
    assert resp.powers["dissipated_power"] == pytest.approx(ref["total"], rel=1e-6)
    dissipated = [sum(resp.powers[f"{k}:{c}"] for k in ("electrical_power", "mechanical_power", "tyre_power"))
                  for c in car.corner_names]
    if dynamic_index == 1.0:  # independent corners: each contact's input is its own corner's dissipation
        for i, c in enumerate(car.corner_names):
            assert dissipated[i] == pytest.approx(ref[c], rel=1e-6)
    else:  # the body carries power between the axles: the corners' dissipation differs from their inputs
        assert abs(dissipated[0] / ref[car.corner_names[0]] - 1.0) > 1e-4
