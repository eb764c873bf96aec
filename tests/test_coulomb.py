"""Coulomb-damped forced oscillator: Den Hartog's closed form against the event-driven stick-slip reference.

The reference (physics/coulomb.py) starts from rest and is integrated through the transient; its steady state is
measured from its own v = 0 events, so agreement with the closed form is not built in.
"""

import numpy as np
import pytest

from magspring.errors import InputError
from magspring.physics.coulomb import coulomb_oscillator, den_hartog, den_hartog_boundary

PERIODS = 60


def _run(m, k, F, F0, w, periods=PERIODS, **kw):
    return coulomb_oscillator(m, k, F, F0, w, t_end=periods * 2 * np.pi / w, **kw)


def _late_stops(tr, w, last=10):
    t_end = float(tr.t[-1])
    return tr.stops[tr.stops[:, 0] > t_end - last * 2 * np.pi / w]


@pytest.mark.parametrize(("beta", "r"), [(0.7, 0.3), (0.8, 0.5), (1.5, 0.3), (2.0, 0.4), (3.0, 0.1)])
def test_reference_reproduces_den_hartog_in_the_non_sticking_region(beta, r):
    m, k, F0 = 2.0, 800.0, 5.0
    w = beta * np.sqrt(k / m)
    dh = den_hartog(m, k, r * F0, F0, w)
    assert dh.continuous, dh.reason
    tr = _run(m, k, r * F0, F0, w)
    amp, phase = tr.steady_state(w)
    assert amp == pytest.approx(dh.amplitude, rel=1e-2)
    assert phase == pytest.approx(dh.phase, rel=1e-2)
    assert _late_stops(tr, w).size == 0  # steady state: no sticking
    # the agreement is in fact at the integrator's tolerance once the transient has gone
    assert amp == pytest.approx(dh.amplitude, rel=1e-6)


def test_den_hartog_quarter_car_base_excitation():
    """Relative coordinates of a 400 kg body on a 54 kN/m spring, base 10 mm at 3 Hz, 100 N friction."""
    m, k, A, f = 400.0, 54e3, 0.01, 3.0
    w = 2 * np.pi * f
    F0 = m * A * w * w
    dh = den_hartog(m, k, 100.0, F0, w)
    assert dh.continuous
    amp, phase = _run(m, k, 100.0, F0, w).steady_state(w)
    assert amp == pytest.approx(dh.amplitude, rel=1e-2)
    assert phase == pytest.approx(dh.phase, rel=1e-2)


def test_no_friction_limit_is_the_linear_response():
    dh = den_hartog(1.0, 1.0, 0.0, 1.0, 2.0)
    assert dh.amplitude == pytest.approx(1.0 / 3.0, rel=1e-14)
    assert dh.phase == pytest.approx(np.pi, rel=1e-14)
    dh = den_hartog(1.0, 1.0, 0.0, 1.0, 0.5)
    assert dh.amplitude == pytest.approx(4.0 / 3.0, rel=1e-14)
    assert dh.phase == pytest.approx(0.0, abs=1e-14)


@pytest.mark.parametrize("beta", [0.7, 1.5, 4.0])
def test_boundary_where_stops_begin(beta):
    """4 % below Den Hartog's boundary the steady motion has no stops; 4 % above it stops twice per period."""
    m, k, F0 = 1.0, 1.0, 1.0
    w = beta
    rb = float(den_hartog_boundary(beta))
    below, above = 0.96 * rb, 1.04 * rb
    assert den_hartog(m, k, below * F0, F0, w).continuous
    assert not den_hartog(m, k, above * F0, F0, w).continuous
    assert _late_stops(_run(m, k, below * F0, F0, w), w).size == 0
    stops = _late_stops(_run(m, k, above * F0, F0, w), w)
    assert len(stops) == 20  # two per period over the last 10 periods
    assert np.all(stops[:, 1] > stops[:, 0])


def test_boundary_high_frequency_limit():
    assert float(den_hartog_boundary(1e3)) == pytest.approx(1.0 / np.sqrt(1.0 + np.pi**2 / 4.0), rel=1e-5)


def test_stick_slip_region_shows_stops():
    """beta = 2, F/F0 = 0.7: no non-sticking solution; the reference sticks twice per period at the reversals."""
    m, k, F0, w = 1.0, 1.0, 1.0, 2.0
    dh = den_hartog(m, k, 0.7, F0, w)
    assert not dh.continuous
    tr = _run(m, k, 0.7, F0, w)
    stops = _late_stops(tr, w)
    T = 2 * np.pi / w
    assert len(stops) == 20
    # where: each stop begins at a reversal and lasts ~9 % of the period (values of the reference, printed on fail)
    frac = (stops[:, 1] - stops[:, 0]) / T
    assert np.all(frac > 0.05), frac
    assert np.all(frac < 0.15), frac
    rev_t = tr.reversals[:, 0]
    for t0 in stops[:, 0]:
        assert np.min(np.abs(rev_t - t0)) < 1e-9 * T
    # the stuck position is held exactly
    sel = (tr.t > stops[-1, 0]) & (tr.t < stops[-1, 1])
    assert np.ptp(tr.x[sel]) == 0.0 and np.all(tr.v[sel] == 0.0)


@pytest.mark.parametrize(("beta", "r", "ratio"), [(0.7, 0.3, 1.0), (2.0, 0.7, 1.0), (0.3, 0.3, 1.5),
                                                  (1.5, 0.67, 1.3)])
def test_energy_ledger_closes(beta, r, ratio):
    """Friction dissipation = input work - stored energy change, also through stick-slip and with stiction."""
    m, k, F0 = 3.0, 1200.0, 10.0
    w = beta * np.sqrt(k / m)
    tr = _run(m, k, r * F0, F0, w, periods=20, F_static=ratio * r * F0, x0=0.002, v0=-0.05)
    residual = tr.input_work - tr.energy_change - tr.friction_loss
    assert abs(residual) < 1e-8 * max(tr.input_work, tr.friction_loss)
    assert tr.friction_loss > 0.0


def test_stiction_holds_until_breakaway():
    """A mass at rest with F0 < F_static - k x never moves; with F0 above it breaks away when |f - kx| = F_s."""
    tr = coulomb_oscillator(1.0, 100.0, 2.0, 2.5, 3.0, t_end=5.0, F_static=3.0)
    assert tr.stops.shape == (1, 2) and tr.stops[0, 1] == pytest.approx(5.0)
    assert np.all(tr.x == 0.0)
    tr = coulomb_oscillator(1.0, 100.0, 2.0, 2.5, 3.0, t_end=5.0, F_static=2.2, x0=0.0)
    # at rest at x = 0 the net force is 2.5 cos(3t) > 2.2 at t = 0: slips at once
    assert tr.stops.shape[0] == 0 or tr.stops[0, 0] > 0.0


def test_bad_input():
    with pytest.raises(InputError, match="F_static"):
        coulomb_oscillator(1.0, 1.0, 1.0, 1.0, 1.0, t_end=1.0, F_static=0.5)
    with pytest.raises(InputError, match="resonance"):
        den_hartog(1.0, 4.0, 0.1, 1.0, 2.0)
    with pytest.raises(InputError, match="beta"):
        den_hartog_boundary(1.0)
