"""The sinusoid at the lean output samples (issue 21): rotated from sample to sample, within its stated bound.

A lean output sample of the adaptive integrators (``summary="power"``, only non-auxiliary signals stored) takes the
sinusoid's cos and sin at its time from the previous sample's by the angle-addition formulas
(:func:`magspring.solve.kernels.excitation.sine_at_sample`), and evaluates them afresh every ``SINE_ANCHOR``-th
sample and after any sample that did not rotate (the first, the one that opens the averaging window). A full sample
evaluates them every time. Against the true sinusoid at the sample times (long double), both are off by the rounding
of the phase omega t + phi (~|omega t| ulp: the fresh value's own argument, and the anchor's that a rotation carries)
plus, for the rotated value, at most 2 SINE_ANCHOR ulp of the amplitude. So the signals built from the pair (the
base acceleration, the Eq. 11 power, the quarter car's road and tyre force) must agree with the full run's sample by
sample to (2 SINE_ANCHOR + 4 |omega t + phi|) ulp of the signal's size, over runs long enough (10,000-40,000
samples) that a rotation which drifted between anchors, or was never re-anchored, would be seen; everything else the
samples store must be bit-for-bit the full run's.
"""

from __future__ import annotations

import numpy as np
import pytest

import magspring as ms
from magspring.solve.kernels.excitation import SINE_ANCHOR

EPS = np.finfo(float).eps
BOUND = 2 * SINE_ANCHOR * EPS  # relative to the signal's amplitude (sine_at_sample's docstring)

PAPER = ms.PaperModel.from_preset("paper-n52", radicand_rule="abs")
PHYSICAL = ms.PhysicalModel.from_preset("paper-n52")
CAR = ms.QuarterCar.from_preset("medium-car", device=None)
ROTATED = ("base_acceleration", "eq11_power")  # built from the sinusoid's pair
EXACT = ("gap", "velocity", "eq13_power_gap", "eq13_power_deviation")  # from the state alone


def _pair(system, exc, duration, method, signals, **kw):
    lean = ms.simulate(system, exc, duration, method=method, summary="power", signals=signals, **kw)
    full = ms.simulate(system, exc, duration, method=method, signals=signals, **kw)
    assert lean.status == full.status == "ok"
    np.testing.assert_array_equal(lean.time, full.time)
    return lean, full


def _phase(sine, t):
    return np.abs(sine.omega * np.asarray(t) + float(sine.phase))


def _close(lean, full, name, size, sine):
    """Sample by sample within (BOUND + 4 eps |omega t + phi|) x size (the signal's size [its unit])."""
    d = np.abs(np.asarray(lean.signals[name]) - np.asarray(full.signals[name]))
    tol = size * (BOUND + 4 * EPS * _phase(sine, lean.time))
    worst = int(np.argmax(d / tol))
    assert d[worst] <= tol[worst], (name, worst, d[worst], tol[worst])


def _truth_close(res, name, sine, amplitude):
    """The base acceleration against the true A cos(omega t + phi) at the stored times, in long double (its sign
    is the model's: the paper model's frame acceleration is minus its forcing's)."""
    t = np.asarray(res.time, dtype=np.longdouble)
    true = np.longdouble(amplitude) * np.cos(np.longdouble(sine.omega) * t + np.longdouble(float(sine.phase)))
    got = np.asarray(res.signals[name], dtype=np.longdouble)
    if np.dot(got, true) < 0:
        true = -true
    d = np.abs(got - true).astype(float)
    tol = amplitude * (BOUND + 2 * EPS * _phase(sine, res.time))
    worst = int(np.argmax(d / tol))
    assert d[worst] <= tol[worst], (name, worst, d[worst], tol[worst])


def _eq11_scale(system, full, a, w):
    """Bound on |Eq. 11 power| = m |a_base| |v_base + v| [W]: its rounding scales with it."""
    return float(system.mass) * a * (a / w + float(np.max(np.abs(full.signals["velocity"]))))


def _rotated(lean, full, name):
    """Whether the lean run took the rotated pair (not bit-for-bit the fresh one) somewhere."""
    return not np.array_equal(lean.signals[name], full.signals[name])


@pytest.mark.parametrize("method", ["dp54", "dop853"])
@pytest.mark.parametrize("system", [PAPER, PHYSICAL], ids=["paper", "physical"])
def test_lean_samples_track_the_fresh_sinusoid(system, method):
    exc = ms.Sinusoid(frequency=10.0, amplitude=10.0)
    lean, full = _pair(system, exc, 20.0, method, ROTATED + EXACT, rtol=1e-6, output_rate=2000.0)
    assert lean.time.size == 40_001
    _close(lean, full, "base_acceleration", 10.0, exc)
    _close(lean, full, "eq11_power", 2 * _eq11_scale(system, full, 10.0, exc.omega), exc)
    _truth_close(lean, "base_acceleration", exc, 10.0)
    _truth_close(full, "base_acceleration", exc, 10.0)  # (the bound holds for the fresh values too)
    assert _rotated(lean, full, "base_acceleration")
    for name in EXACT:
        np.testing.assert_array_equal(lean.signals[name], full.signals[name], err_msg=name)
    # the averaged metrics follow: the base acceleration's RMS to the bound at the run's end
    a, b = lean.summary["rms_base_acceleration_m_s2"], full.summary["rms_base_acceleration_m_s2"]
    assert abs(a - b) <= 10.0 * (BOUND + 4 * EPS * _phase(exc, 20.0))


def test_the_window_opening_sample_restarts_the_rotation():
    # settle: the sample that opens the averaging window is a full one (exact pair); the next lean one re-anchors
    exc = ms.Sinusoid(frequency=7.0, amplitude=5.0, phase=0.3)
    lean, full = _pair(PAPER, exc, 10.0, "dop853", ROTATED + EXACT, rtol=1e-6, output_rate=1000.0, settle=2.345)
    _close(lean, full, "base_acceleration", 5.0, exc)
    _close(lean, full, "eq11_power", 2 * _eq11_scale(PAPER, full, 5.0, exc.omega), exc)
    _truth_close(lean, "base_acceleration", exc, 5.0)


def test_quarter_car_road_from_the_rotated_pair():
    # a displacement sinusoid: the road's displacement and velocity (and so the tyre force) use the rotated pair
    exc = ms.Sinusoid(frequency=3.0, displacement=0.01)
    lean, full = _pair(CAR, exc, 20.0, "dp54", ("tyre_force", "base_acceleration", "gap", "velocity"), rtol=1e-6,
                       output_rate=1000.0)
    _close(lean, full, "base_acceleration", 0.01 * exc.omega ** 2, exc)
    # the tyre force k_t (road - wheel) + c_t (road velocity - wheel velocity): its error is the road's, a few ulp of
    # the static tyre load it rides on
    static = float(lean.summary["static_tyre_load_N"])
    _close(lean, full, "tyre_force", 4 * static, exc)
    assert _rotated(lean, full, "tyre_force")
    np.testing.assert_array_equal(lean.signals["gap"], full.signals["gap"])


def test_combined_input_rotates_only_the_sinusoid():
    # a sinusoid plus a deterministic sampled record (X_KIND 3): the record's part is interpolated as before
    dt = 1e-3
    t = np.arange(0.0, 10.0 + dt / 2, dt)
    tone = ms.SampledSignal(dt=dt, acceleration=np.sin(2 * np.pi * 1.3 * t), meta={"deterministic": True})
    sine = ms.Sinusoid(frequency=5.0, amplitude=2.0)
    exc = ms.excitation.signals.combine(sine, tone, 10.0)
    lean, full = _pair(PAPER, exc, 10.0, "dp54", ROTATED + EXACT, rtol=1e-6, output_rate=1000.0)
    _close(lean, full, "base_acceleration", 3.0, sine)
    assert _rotated(lean, full, "base_acceleration")
    for name in EXACT:
        np.testing.assert_array_equal(lean.signals[name], full.signals[name], err_msg=name)
