"""Linear models and closed-form random response (magspring.spectral.linear, .body, .response).

Checked against truth that does not use the code under test:

* modes: the closed-form undamped 2-DOF quarter-car frequencies (the roots of ``m_s m_u w^4 - (k m_u + (k + k_t) m_s)
  w^2 + k k_t = 0``), the 1-DOF ``sqrt(k/m)`` and ``c / 2 sqrt(k m)``, and body_linear's modes of a half car;
* FRFs: the dynamic-stiffness solve ``(K - w^2 M + i w C(w)) q = f`` written out here, with the coil as the
  frequency-dependent damper ``K_t^2 / (R + i w L_c)``;
* road response: the Lyapunov equation ``A P + P A' + B q B' = 0`` of the quarter car in relative coordinates under
  white road velocity (w = 2), the road bound ``pi^2 k_t G_d(n0) n0^2 V`` (Zuo & Zhang 2013) to 1e-6, the white-noise
  bound ``m G_a / 4`` (Crandall & Mark 1963), scipy's adaptive ``quad`` for another waviness, and
  ``body_linear.contact_input_power`` (an independent cross-spectral integral) for a half car.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg

from magspring.dynamics.body_linear import contact_input_power
from magspring.dynamics.body_linear import modes as body_modes
from magspring.dynamics.full_car import HalfCar
from magspring.dynamics.paper_1dof import PaperModel
from magspring.dynamics.physical_1dof import PhysicalModel
from magspring.dynamics.quarter_car import QuarterCar
from magspring.errors import InputError
from magspring.excitation.iso8608 import iso8608_gd0
from magspring.metrics.bound import road_bound
from magspring.physics.springs import PolynomialSpring
from magspring.physics.transducer import Coil
from magspring.spectral import linearise, modal_table, road_response, white_noise_response

CAR = QuarterCar.from_preset("medium-car")  # exact magnets, coil with inductance, device tables
PLAIN = QuarterCar.from_preset("medium-car", device=None, coil=None, c_elec=1500.0)


def test_undamped_quarter_car_modes_are_the_closed_form_roots():
    qc = QuarterCar.from_preset("medium-car", device=None, coil=None, c_elec=0.0, c_mech=0.0)
    lm = linearise(qc)
    k, kt, ms, mu = qc.suspension_stiffness, qc.tyre_stiffness, qc.sprung_mass, qc.unsprung_mass
    b = k * mu + (k + kt) * ms
    disc = math.sqrt(b * b - 4 * ms * mu * k * kt)
    want = sorted(math.sqrt((b + s * disc) / (2 * ms * mu)) / (2 * math.pi) for s in (-1, 1))
    got = [m["frequency_Hz"] for m in lm.modes()]
    np.testing.assert_allclose(got, want, rtol=1e-10)
    assert all(abs(m["damping_ratio"]) < 1e-12 for m in lm.modes())
    assert [m["dominant"] for m in lm.modes()] == ["body_displacement", "wheel_displacement"]


def test_one_dof_mode_and_damping_ratio():
    m, k, c = 400.0, 4.0e4, 1200.0
    pm = PhysicalModel(spring=PolynomialSpring(k1=k), mass=m, c_mech=c, travel=0.2, static_gap=0.1)
    (mode,) = linearise(pm).modes()
    assert mode["frequency_Hz"] == pytest.approx(math.sqrt(k / m) / (2 * math.pi), rel=1e-12)
    assert mode["damping_ratio"] == pytest.approx(c / (2 * math.sqrt(k * m)), rel=1e-12)
    table = modal_table(linearise(pm))
    assert list(table.columns) == ["frequency_Hz", "damped_frequency_Hz", "damping_ratio", "dominant"]


def test_paper_model_linearises_at_its_own_equilibrium_with_eq9_frozen():
    pm = PaperModel.from_preset("paper-n52")
    lm = linearise(pm)
    y0, k = lm.meta["static_gap_m"], lm.meta["stiffness_N_per_m"]
    assert y0 == pytest.approx(pm.equilibrium_gap)
    assert k == pytest.approx(float(pm.effective_spring.stiffness(y0)), rel=1e-12)
    # Eq. (9) at the static point: the radicand is g / y0 (the top-minus-bottom force balances +m g)
    c = 2 * pm.damping.total * pm.mass * math.sqrt(pm.g / y0)
    assert lm.meta["damping_N_s_per_m"] == pytest.approx(c, rel=1e-9)
    (mode,) = lm.modes()
    assert mode["frequency_Hz"] == pytest.approx(math.sqrt(k / pm.mass) / (2 * math.pi), rel=1e-12)


def _impedance_frf(qc: QuarterCar, f: np.ndarray) -> dict[str, np.ndarray]:
    """Quarter-car FRFs per metre of road from the dynamic-stiffness matrix, written out independently."""
    k, kt, ct = qc.suspension_stiffness, qc.tyre_stiffness, qc.tyre_damping
    ms, mu = qc.sprung_mass, qc.unsprung_mass
    w = 2 * np.pi * f
    coil = qc.coil
    ce = coil.k_t**2 / (coil.r_coil + coil.r_load + 1j * w * coil.inductance) if coil is not None else qc.c_elec
    c = qc.c_mech + ce
    out = {"body_acceleration": [], "suspension_travel": [], "tyre_force": []}
    for i, wi in enumerate(w):
        Kd = np.array([[k - wi**2 * ms + 1j * wi * c[i] if np.ndim(c) else k - wi**2 * ms + 1j * wi * c,
                        -k - 1j * wi * (c[i] if np.ndim(c) else c)],
                       [-k - 1j * wi * (c[i] if np.ndim(c) else c),
                        k + kt - wi**2 * mu + 1j * wi * ((c[i] if np.ndim(c) else c) + ct)]])
        xs, xu = np.linalg.solve(Kd, np.array([0.0, kt + 1j * wi * ct]))
        out["body_acceleration"].append(-wi**2 * xs)
        out["suspension_travel"].append(xs - xu)
        out["tyre_force"].append((kt + 1j * wi * ct) * (1 - xu))
    return {k: np.array(v) for k, v in out.items()}


@pytest.mark.parametrize("car", [QuarterCar.from_preset("medium-car", device=None),
                                 QuarterCar.from_preset("medium-car", device=None, tyre_damping=150.0)],
                         ids=["coil-with-inductance", "tyre-damping"])
def test_frf_equals_the_dynamic_stiffness_solve(car):
    f = np.geomspace(0.05, 200.0, 301)
    lm = linearise(car)
    H = lm.frf(f)
    want = _impedance_frf(car, f)
    for name, h in want.items():
        np.testing.assert_allclose(H[:, lm.output_index(name), 0], h, rtol=1e-9, atol=1e-12 * np.max(np.abs(h)))
    # per unit road velocity it is H / (i w)
    Hv = lm.frf(f, input="velocity")
    np.testing.assert_allclose(Hv * (2j * np.pi * f)[:, None, None], H, rtol=1e-12)


def test_quarter_car_on_a_w2_road_dissipates_exactly_the_road_bound():
    for car in (CAR, PLAIN):
        for cls, v in (("B", 50 / 3.6), ("C", 100 / 3.6)):
            r = road_response(car, cls, speed=v)
            bound = road_bound(gd0=iso8608_gd0(cls), speed=v, tyre_stiffness=car.tyre_stiffness)
            assert r.bound == pytest.approx(bound, rel=1e-14)
            assert r.powers["dissipated_power"] == pytest.approx(bound, rel=1e-6)
            # the split: electrical + mechanical (c_m and eddy) + tyre (none here)
            p = r.powers
            assert p["electrical_power"] + p["mechanical_power"] + p["tyre_power"] == pytest.approx(
                p["dissipated_power"], rel=1e-12)


def test_variances_equal_the_lyapunov_solution_under_white_road_velocity():
    car = PLAIN
    k, kt, c = car.suspension_stiffness, car.tyre_stiffness, car.total_damping
    ms, mu = car.sprung_mass, car.unsprung_mass
    gd, v = iso8608_gd0("C"), 80 / 3.6
    q = 4 * math.pi**2 * gd * 0.1**2 * v / 2  # two-sided intensity of the white road velocity [m^2/s]
    # states: tyre deflection d = z - x_u, travel y = x_s - x_u, v_s, v_u; input: road velocity (white)
    A = np.array([[0, 0, 0, -1], [0, 0, 1, -1], [0, -k / ms, -c / ms, c / ms], [kt / mu, k / mu, c / mu, -c / mu]])
    B = np.array([[1.0], [0], [0], [0]])
    P = scipy.linalg.solve_continuous_lyapunov(A, -q * B @ B.T)
    r = road_response(car, "C", speed=v)
    assert r.variance["suspension_travel"] == pytest.approx(P[1, 1], rel=1e-6)
    assert r.variance["tyre_force"] == pytest.approx(kt**2 * P[0, 0], rel=1e-6)
    acc = A[2]
    assert r.variance["body_acceleration"] == pytest.approx(acc @ P @ acc, rel=1e-6)
    rel = np.array([0, 0, 1.0, -1.0])
    assert r.variance["relative_velocity"] == pytest.approx(rel @ P @ rel, rel=1e-6)


def test_a_finite_band_reports_its_deficit_and_the_bands_add_up():
    v = 60 / 3.6
    full = road_response(CAR, "C", speed=v)
    lo = road_response(CAR, "C", speed=v, band=(1e-4, 0.3))
    hi = road_response(CAR, "C", speed=v, band=(0.3, 1e3))
    assert lo.band_deficit == pytest.approx(1 - lo.powers["dissipated_power"] / full.powers["dissipated_power"])
    assert lo.powers["dissipated_power"] + hi.powers["dissipated_power"] == pytest.approx(
        full.powers["dissipated_power"], rel=1e-5)
    iso = road_response(CAR, "C", speed=v, band=(0.011, 2.83))
    assert 0 < iso.band_deficit < 1e-3
    assert any("carries" in n for n in iso.notes)


def test_another_waviness_against_adaptive_quadrature():
    car, v, w = PLAIN, 70 / 3.6, 2.5
    gd = iso8608_gd0("C")
    lm = linearise(car)
    i = lm.output_index("suspension_travel")

    def g(f):
        return abs(lm.frf(np.array([f]))[0, i, 0]) ** 2 * gd * (f / v / 0.1) ** (-w) / v

    want = sum(scipy.integrate.quad(g, a, b, limit=400, epsrel=1e-11)[0]
               for a, b in ((1e-6, 0.5), (0.5, 5.0), (5.0, 50.0), (50.0, 5e4)))
    r = road_response(car, gd0=gd, speed=v, waviness=w)
    assert r.variance["suspension_travel"] == pytest.approx(want, rel=1e-6)
    assert r.bound is None  # the closed-form bound is for w = 2


def test_tyre_damping_on_a_white_road_velocity_diverges_and_says_so():
    car = QuarterCar.from_preset("medium-car", device=None, tyre_damping=150.0)
    r = road_response(car, "C", speed=20.0)
    assert math.isinf(r.powers["tyre_power"]) and math.isinf(r.powers["dissipated_power"])
    assert any("diverges" in n for n in r.notes)
    b = road_response(car, "C", speed=20.0, band=(0.011, 2.83))
    assert math.isfinite(b.powers["tyre_power"]) and b.powers["tyre_power"] > 0


def test_white_base_acceleration_puts_m_g_over_4_into_a_one_dof_model():
    pm = PhysicalModel(spring=PolynomialSpring(k1=5e4), mass=400.0, coil=Coil(k_t=60.0, r_coil=2.0, r_load=2.0,
                                                                               inductance=0.02),
                       c_mech=300.0, travel=0.2, static_gap=0.1)
    r = white_noise_response(pm, psd=0.5)
    assert r.bound == pytest.approx(400.0 * 0.5 / 4)
    assert r.powers["dissipated_power"] == pytest.approx(r.bound, rel=1e-6)
    assert r.powers["load_power"] == pytest.approx(r.powers["electrical_power"] / 2, rel=1e-12)  # R_L = R_c


def test_half_car_total_input_equals_contact_input_power():
    front = QuarterCar.from_preset("medium-car", device=None, coil=None, c_elec=1500.0)
    rear = QuarterCar.from_preset("medium-car", device=None, coil=None, c_elec=1300.0, sprung_mass=320.0)
    car = HalfCar.with_dynamic_index(front, rear, 2.6, 0.8)
    v, band = 80 / 3.6, (0.011, 2.83)
    want = contact_input_power(car, v, gd0=iso8608_gd0("C"), band=band, points=400_000)
    r = road_response(car, "C", speed=v, band=band)
    assert r.powers["dissipated_power"] == pytest.approx(want["total"], rel=1e-5)
    got = sorted(m["frequency_Hz"] for m in linearise(car).modes())
    np.testing.assert_allclose(got, sorted(m["frequency_Hz"] for m in body_modes(car)), rtol=1e-9)
    assert "body_acceleration:front" in r.a_w and r.a_w["heave_acceleration"] > 0


def test_decoupled_half_car_front_corner_is_the_quarter_car():
    front = QuarterCar.from_preset("medium-car", device=None, coil=None, c_elec=1500.0)
    rear = QuarterCar.from_preset("medium-car", device=None, coil=None, c_elec=1300.0, sprung_mass=320.0)
    car = HalfCar.decoupled(front, rear, 2.6)
    f = np.geomspace(0.1, 50, 50)
    Hb = linearise(car).frf(f)
    lb = linearise(car)
    Hq = linearise(front).frf(f)
    lq = linearise(front)
    np.testing.assert_allclose(Hb[:, lb.output_index("suspension_travel:front"), 0],
                               Hq[:, lq.output_index("suspension_travel"), 0], rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(Hb[:, lb.output_index("suspension_travel:front"), 1], 0.0, atol=1e-12)


@pytest.mark.parametrize("call, match", [
    (lambda: linearise("medium-car"), "cannot linearise a str"),
    (lambda: linearise(CAR, stiffness=-1.0), "no stable static point"),
    (lambda: linearise(CAR, damping=-5.0), "damping must be"),
    (lambda: linearise(PLAIN, coupling=50.0), "coupling= needs a coil"),
    (lambda: linearise(CAR).frf([1.0, np.nan]), "finite frequencies"),
    (lambda: linearise(CAR).frf([0.0], input="velocity"), "f = 0 has no response"),
    (lambda: linearise(CAR).frf([1.0], input="jerk"), "input"),
    (lambda: linearise(CAR).output_index("body_accel"), "did you mean 'body_acceleration'"),
    (lambda: road_response(CAR, speed=20.0), "exactly one of road"),
    (lambda: road_response(CAR, "C", gd0=1e-5, speed=20.0), "exactly one of road"),
    (lambda: road_response(CAR, "C", speed=-1.0), "speed"),
    (lambda: road_response(CAR, "C", speed=20.0, band=(2.0, 1.0)), "band must be"),
    (lambda: white_noise_response(CAR, psd=0.0), "psd"),
])
def test_bad_input_is_refused_with_a_clear_message(call, match):
    with pytest.raises(InputError, match=match):
        call()


def test_full_car_on_partly_coherent_tracks_equals_contact_input_power():
    from magspring.dynamics.full_car import FullCar
    from magspring.excitation.two_track import isotropic_coherence

    corner = QuarterCar.from_preset("medium-car", device=None, coil=None, c_elec=1500.0)
    rear = QuarterCar.from_preset("medium-car", device=None, coil=None, c_elec=1300.0, sprung_mass=320.0)
    car = FullCar.decoupled((corner, corner, rear, rear), 2.6, 1.5)
    v, band = 60 / 3.6, (0.011, 2.83)

    def coh(n):
        return isotropic_coherence(n, 1.5, 2.0)

    want = contact_input_power(car, v, gd0=iso8608_gd0("C"), band=band, coherence=coh, points=400_000)
    iso = road_response(car, "C", speed=v, band=band)  # the car's own track width, isotropic
    assert iso.powers["dissipated_power"] == pytest.approx(want["total"], rel=1e-5)
    same = road_response(car, "C", speed=v, band=band, coherence="same")
    one = road_response(corner, "C", speed=v, band=band)
    # one track under both sides: each front corner is its own quarter car (the decoupled body)
    assert same.powers["load_power:front-left"] == pytest.approx(one.powers["load_power"], rel=1e-6)
    assert iso.a_w["body_acceleration:front-left"] < same.a_w["body_acceleration:front-left"]


def test_power_gain_integrates_to_the_mean_power():
    lm = linearise(CAR)
    v = 80 / 3.6
    gv = 4 * math.pi**2 * iso8608_gd0("C") * 0.1**2 * v  # white road velocity, one-sided PSD
    f = np.geomspace(1e-3, 1e4, 200_001)
    got = scipy.integrate.trapezoid(lm.power_gain(f, "load_power")[:, 0] * gv, f)
    assert got == pytest.approx(road_response(CAR, "C", speed=v).powers["load_power"], rel=1e-6)
    with pytest.raises(InputError, match="unknown power"):
        lm.power_gain(f, "harvest")
