"""Gaussian equivalent linearisation (magspring.spectral.equivalent) against exact results.

* A Duffing oscillator ``x'' + 2 zeta w x' + w^2 (x + eps x^3) = -u''`` under white base acceleration has the exact
  stationary density ``p(x) ~ exp(-(x^2/2 + eps x^4/4) / sigma0^2)`` (Fokker-Planck; Caughey 1963; Roberts & Spanos
  1990, sec. 5.4), ``sigma0^2`` the linear variance. Statistical linearisation underestimates its variance by about
  0.05 % / 1.5 % / 7 % / 12 % at ``eps sigma0^2`` = 0.01 / 0.1 / 1 / 10, tending to about 15 %; its own fixed point
  has the closed form ``sigma^2 = (sqrt(1 + 12 e) - 1) / (6 eps)``, ``e = eps sigma0^2``.
* A linear spring is its own equivalent linearisation.
* The mean-gap condition ``E[F_s(mu + sigma xi)] = m_s g`` is checked by adaptive quadrature of the Gaussian
  integral, independently of the Gauss-Hermite rule inside.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import replace

import numpy as np
import pytest
import scipy.integrate

from magspring.dynamics.paper_1dof import PaperModel
from magspring.dynamics.physical_1dof import PhysicalModel
from magspring.dynamics.quarter_car import QuarterCar
from magspring.errors import InputError, PhysicsWarning
from magspring.physics.springs import PolynomialSpring
from magspring.spectral import road_response, white_noise_response
from magspring.spectral.equivalent import EXCEEDANCE_LIMIT, equivalent_linearisation, equivalent_white_noise

M, K = 1.0, (2 * math.pi) ** 2
C = 2 * 0.05 * math.sqrt(K * M)
GA = 1.0


def _duffing(eps: float) -> PhysicalModel:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a 1 m travel on a unit mass: a mathematical oscillator, not a car
        return PhysicalModel(spring=PolynomialSpring(k1=K, k3=K * eps), mass=M, c_mech=C, travel=1.0,
                             static_gap=0.5)


def _exact_variance(eps: float, s0: float) -> float:
    scale = min(math.sqrt(s0), (s0 / eps) ** 0.25) if eps > 0 else math.sqrt(s0)  # the density's width

    def moment(p: int) -> float:
        lim = 30 * scale
        return scipy.integrate.quad(lambda x: x**p * math.exp(-(x * x / 2 + eps * x**4 / 4) / s0), -lim, lim,
                                    limit=400, epsabs=0, epsrel=1e-12)[0]

    return moment(2) / moment(0)


@pytest.mark.parametrize("e, under", [(0.01, 0.05), (0.1, 1.5), (1.0, 7.0), (10.0, 12.0)])
def test_duffing_variance_against_the_exact_fokker_planck_density(e, under):
    s0 = white_noise_response(_duffing(0.0), psd=GA).variance["gap"]
    assert s0 == pytest.approx(GA / 4 * M**2 / (C * K), rel=1e-6)  # sigma0^2 = G m^2 / (4 c k)
    eps = e / s0
    r = equivalent_white_noise(_duffing(eps), psd=GA)
    assert r.converged
    sl = r.gap_std**2
    assert sl == pytest.approx((math.sqrt(1 + 12 * e) - 1) / (6 * eps), rel=1e-6)  # the method's own closed form
    pct = 100 * (1 - sl / _exact_variance(eps, s0))
    assert pct == pytest.approx(under, abs=max(0.01, 0.05 * under))  # the rounded figures
    assert r.stiffness == pytest.approx(K * (1 + 3 * eps * sl), rel=1e-6)


def test_duffing_underestimate_tends_to_about_15_percent():
    s0 = white_noise_response(_duffing(0.0), psd=GA).variance["gap"]
    e = 1000.0
    r = equivalent_white_noise(_duffing(e / s0), psd=GA)
    pct = 100 * (1 - r.gap_std**2 / _exact_variance(e / s0, s0))
    assert 14.0 < pct < 15.5


def test_a_linear_spring_is_its_own_equivalent():
    qc = QuarterCar.from_preset("medium-car", device=None, coil=None, c_elec=1500.0)
    lin = replace(qc.with_suspension(PolynomialSpring.linear(qc.sprung_mass, qc.body_frequency)), bump_stop=None)
    r = equivalent_linearisation(lin, "C", speed=25.0)
    t = road_response(lin, "C", speed=25.0)
    assert r.stiffness == pytest.approx(r.tangent_stiffness, rel=1e-12)
    assert r.mean_gap == pytest.approx(r.static_gap, abs=1e-12)
    assert r.summary()["mean_load_power_W"] == pytest.approx(t.summary()["mean_load_power_W"], rel=1e-10)


def test_the_magnetic_springs_mean_gap_balances_the_load_under_the_gaussian():
    car = QuarterCar.from_preset("medium-car")
    r = equivalent_linearisation(car, "D", speed=30.0)
    spring, stop = car.suspension_spring, car.bump_stop
    L, clr, kb = spring.travel, stop.clearance, stop.stiffness

    def mean_force(mu: float, s: float) -> float:
        def g(x: float) -> float:
            y = min(max(x, 1e-9 * L), L - 1e-9 * L)
            f = float(spring.force(y)) + kb * max(clr - x, 0.0) - kb * max(x - (L - clr), 0.0)  # the end stops
            return f * math.exp(-0.5 * ((x - mu) / s) ** 2) / (s * math.sqrt(2 * math.pi))

        return scipy.integrate.quad(g, mu - 9 * s, mu + 9 * s, points=[0.0, clr, L - clr, L], limit=400,
                                    epsrel=1e-10)[0]

    assert mean_force(r.mean_gap, r.gap_std) == pytest.approx(car.sprung_mass * car.g, rel=1e-6)
    # the force is not odd about the static gap: the mean gap moves up as the motion grows (stiffening below)
    assert r.mean_gap > r.static_gap
    small = equivalent_linearisation(car, "A", speed=30.0)
    assert 0 < small.mean_gap - small.static_gap < r.mean_gap - r.static_gap
    assert small.stiffness == pytest.approx(small.tangent_stiffness, rel=1e-2)


def test_validity_warning_fires_on_a_rough_road_and_not_on_a_smooth_one():
    car = QuarterCar.from_preset("medium-car")
    with warnings.catch_warnings():
        warnings.simplefilter("error", PhysicsWarning)
        ok = equivalent_linearisation(car, "B", speed=100 / 3.6)
    assert ok.valid and ok.summary()["exceedance_probability"] <= EXCEEDANCE_LIMIT
    with pytest.warns(PhysicsWarning, match="not valid here"):
        bad = equivalent_linearisation(car, "E", speed=100 / 3.6)
    assert not bad.valid and bad.exceedance["contact"] > EXCEEDANCE_LIMIT
    assert any("run the time domain" in w for w in bad.warnings)


def test_friction_gets_its_gaussian_equivalent_damping():
    car = QuarterCar.from_preset("medium-car")
    r = equivalent_linearisation(car, "C", speed=20.0)
    sv = math.sqrt(r.response.variance["relative_velocity"])
    dev = car.device
    y = r.mean_gap + r.gap_std * np.linspace(-6, 6, 4001)
    pdf = np.exp(-0.5 * np.linspace(-6, 6, 4001) ** 2) / math.sqrt(2 * math.pi)
    fc = scipy.integrate.trapezoid(dev.evaluate("friction", y) * pdf, np.linspace(-6, 6, 4001))
    # a sharp Coulomb law (v_reg << sigma_v, no Stribeck peak): E[F_c] sqrt(2/pi) / sigma_v
    assert dev.stiction_ratio == 1.0 and dev.v_reg < 0.05 * sv
    assert r.damping == pytest.approx(fc * math.sqrt(2 / math.pi) / sv, rel=2e-2)


@pytest.mark.parametrize("call, match", [
    (lambda: equivalent_linearisation(PaperModel.from_preset("paper-n52"), "C", speed=20.0), "physical models"),
    (lambda: equivalent_linearisation("car", "C", speed=20.0), "PhysicalModel or a QuarterCar"),
])
def test_bad_input_is_refused(call, match):
    with pytest.raises(InputError, match=match):
        call()
