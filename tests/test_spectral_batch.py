"""The batched grid (magspring.spectral.batch) against the point-by-point spectral path it accelerates.

* the equivalent linearisation's fixed point per point (:func:`equivalent_linearisation`, its own Newton/Brent mean
  gap and quadrature) and the tangent linearisation's Lyapunov variances;
* a_w from the car cascaded with the analog W_k (Lyapunov and Sylvester blocks) against Simpson quadrature of
  ``|W_k|^2 G_a`` (:func:`road_response`);
* the analog weighting's second-order sections against ISO 2631-1 Annex A (:func:`weighting_response`).
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from magspring.dynamics.quarter_car import QuarterCar
from magspring.errors import InputError, PhysicsWarning
from magspring.excitation.iso8608 import iso8608_gd0
from magspring.metrics.weighting import WEIGHTINGS, weighting_response, weighting_sections
from magspring.spectral import road_response
from magspring.spectral.batch import quarter_car_grid
from magspring.spectral.equivalent import equivalent_linearisation

CAR = QuarterCar.from_preset("medium-car")
KEYS = ("mean_load_power_W", "mean_electrical_power_W", "a_w_m_s2", "rms_travel_m", "rms_dynamic_tyre_force_N")


@pytest.mark.parametrize("name", sorted(WEIGHTINGS))
def test_weighting_sections_multiply_to_the_annex_a_weighting(name):
    f = np.geomspace(0.01, 2000.0, 400)
    s = 2j * np.pi * f
    h = np.ones_like(s)
    for b0, b1, b2, a0, a1, a2 in weighting_sections(name):
        h *= (b0 * s * s + b1 * s + b2) / (a0 * s * s + a1 * s + a2)
    np.testing.assert_allclose(h, weighting_response(f, name), rtol=1e-12)


def test_grid_equals_the_point_by_point_equivalent_linearisation():
    g = np.array([iso8608_gd0(c) for c in ("A", "B", "C", "C")])
    v = np.array([10.0, 60.0, 100.0, 30.0]) / 3.6
    df = quarter_car_grid(CAR, gd0=g, speed=v)
    assert df["valid"].all()
    for i in range(g.size):
        one = equivalent_linearisation(CAR, gd0=g[i], speed=v[i]).summary()
        for key in KEYS:
            assert df[key][i] == pytest.approx(one[key], rel=1e-8), key
        assert df["mean_gap_m"][i] == pytest.approx(one["mean_gap_m"], rel=1e-10)
        assert df["bound_W"][i] == pytest.approx(one["bound_W"], rel=1e-12)


@pytest.mark.parametrize("car", [CAR, QuarterCar.from_preset("medium-car", device=None, coil=None, c_elec=1500.0)],
                         ids=["coil-with-inductance", "viscous"])
def test_tangent_grid_equals_the_quadrature_response(car):
    v = np.array([20.0, 90.0]) / 3.6
    df = quarter_car_grid(car, gd0=iso8608_gd0("B"), speed=v, equivalent=False)
    for i, vi in enumerate(v):
        r = road_response(car, "B", speed=vi).summary()
        for key in KEYS:
            if key in r:
                assert df[key][i] == pytest.approx(r[key], rel=1e-8), key
        assert df["mean_total_dissipation_W"][i] == pytest.approx(df["bound_W"][i], rel=1e-9)


def test_rough_points_are_flagged_not_hidden():
    with pytest.warns(PhysicsWarning, match="outside the equivalent linearisation's validity"):
        df = quarter_car_grid(CAR, gd0=[iso8608_gd0("B"), iso8608_gd0("E")], speed=100 / 3.6)
    assert df["valid"].tolist() == [True, False]


@pytest.mark.parametrize("kw, match", [
    (dict(gd0=[], speed=10.0), "non-empty"),
    (dict(gd0=1e-5, speed=-1.0), "> 0"),
    (dict(gd0=np.nan, speed=10.0), "finite"),
])
def test_bad_grids_are_refused(kw, match):
    with pytest.raises(InputError, match=match), warnings.catch_warnings():
        warnings.simplefilter("ignore", PhysicsWarning)
        quarter_car_grid(CAR, **kw)


def test_only_a_quarter_car():
    with pytest.raises(InputError, match="takes a QuarterCar"):
        quarter_car_grid("car", gd0=1e-5, speed=10.0)


def test_grid_of_a_duffing_suspension_equals_the_point_by_point_path():
    from magspring.physics.springs import PolynomialSpring

    qc = QuarterCar.from_preset("medium-car", device=None)
    duff = qc.with_suspension(PolynomialSpring.duffing(qc.sprung_mass, qc.body_frequency, hardening=0.5,
                                                       reference=0.03))
    g, v = iso8608_gd0("D"), np.array([40.0, 110.0]) / 3.6
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PhysicsWarning)
        df = quarter_car_grid(duff, gd0=g, speed=v)
        for i, vi in enumerate(v):
            one = equivalent_linearisation(duff, gd0=g, speed=vi).summary()
            assert df["equivalent_stiffness_N_per_m"][i] == pytest.approx(one["equivalent_stiffness_N_per_m"],
                                                                          rel=1e-8)
            for key in KEYS:
                assert df[key][i] == pytest.approx(one[key], rel=1e-8), key
    assert df["equivalent_stiffness_N_per_m"].min() > duff.suspension_stiffness  # a hardening spring stiffens


def _stable_systems(n: int, count: int, seed: int):
    """Random stable state matrices and their white-noise covariances (A P + P A' + b b' = 0)."""
    from scipy.linalg import solve_continuous_lyapunov

    rng = np.random.default_rng(seed)
    A, P = [], []
    for _ in range(count):
        M = rng.normal(size=(n, n)) * rng.uniform(1.0, 60.0)
        a = M - (np.max(np.linalg.eigvals(M).real) + rng.uniform(0.5, 20.0)) * np.eye(n)  # shifted stable
        b = rng.normal(size=(n, 1))
        A.append(a)
        P.append(solve_continuous_lyapunov(a, -b @ b.T))
    return np.array(A), np.array(P), rng.normal(size=(count, n))


@pytest.mark.parametrize("name", sorted(WEIGHTINGS))
def test_modal_weighted_variance_equals_the_kronecker_form(name):
    """The weighting's-poles form of a_w^2 (adjoint P22, residues for P21) equals the joint covariance's Kronecker
    solve on random stable systems (the grid's a_w against the frequency-domain quadrature is tested above)."""
    from magspring.spectral._numba import weighted_variance_batch
    from magspring.spectral.batch import _weighted_variance_kron, _weighting_modes

    A, P, c = _stable_systems(5, 6, seed=3)
    modes = _weighting_modes(name)
    assert modes is not None, f"{name}: the modal form fell back to Kronecker (ill-conditioned eigenvectors)"
    lam, gam, d = modes
    got = weighted_variance_batch(lam, gam, A, P, c, d)
    ref = _weighted_variance_kron(name, A, P, c)
    np.testing.assert_allclose(got, ref, rtol=1e-9)
    assert np.all(got > 0)
    assert not np.allclose(got, np.einsum("bn,bnm,bm->b", c, P, c), rtol=1e-3)  # the weighting does act
