import math
import os

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture
def paper_spring():
    from magspring.presets import get_preset

    return get_preset("paper-n52").spring


# --- a linear 1-DOF oscillator with its closed form, shared by test_engine.py and test_dop853.py
# (import as ``from conftest import linear_model, linear_response``)
M, K_LIN, C_LIN = 400.0, 50_000.0, 1_500.0


def linear_model(**kw):
    """A linear 1-DOF oscillator (polynomial spring with k2 = k3 = 0) on a wide travel."""
    import magspring as ms
    from magspring.physics.springs import PolynomialSpring

    return ms.PhysicalModel(spring=PolynomialSpring(k1=K_LIN), mass=M, c_mech=C_LIN, travel=10.0,
                            static_gap=5.0, **kw)


def linear_response(t, a, w, m=M, k=K_LIN, c=C_LIN):
    """Closed form of m x'' + c x' + k x = -m a cos(w t), x(0) = x'(0) = 0 (relative displacement)."""
    wn = math.sqrt(k / m)
    z = c / (2 * math.sqrt(k * m))
    wd = wn * math.sqrt(1 - z * z)
    X = -m * a / (k - m * w * w + 1j * c * w)  # steady state x_p = Re(X e^{iwt})
    xp0, vp0 = X.real, (1j * w * X).real
    A = -xp0
    B = (-vp0 + z * wn * A) / wd
    xp = (X * np.exp(1j * w * t)).real
    xh = np.exp(-z * wn * t) * (A * np.cos(wd * t) + B * np.sin(wd * t))
    return xp + xh


def same_values(a, b) -> bool:
    """Exact equality of two results' values, NaN equal to NaN: floats, dicts, lists/tuples and arrays, compared
    element by element; anything else must have the same type and compare equal.
    (import as ``from conftest import same_values``)"""
    if isinstance(a, float) and isinstance(b, float):
        return a == b or (math.isnan(a) and math.isnan(b))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same_values(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(same_values(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return np.array_equal(np.asarray(a), np.asarray(b), equal_nan=True)
    return type(a) is type(b) and a == b


def assert_bit_identical(a, b, where: str = "") -> None:
    """Bit-identical: same type, same keys in the same order, same bytes (floats and arrays), recursively through
    dicts, lists and tuples; ``where`` names the place in the failure message.
    (import as ``from conftest import assert_bit_identical``)"""
    assert type(a) is type(b), (where, type(a), type(b))
    if isinstance(a, dict):
        assert list(a) == list(b), where
        for k in a:
            assert_bit_identical(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, (list, tuple)):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            assert_bit_identical(x, y, f"{where}[{i}]")
    elif isinstance(a, np.ndarray):
        assert a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes(), where
    elif isinstance(a, float):
        assert np.float64(a).tobytes() == np.float64(b).tobytes(), (where, a, b)
    else:
        assert a == b, (where, a, b)


def assert_same_result(r1, r2) -> None:
    """Two SimulationResults bit-identical (:func:`assert_bit_identical`) in everything but the wall time.
    (import as ``from conftest import assert_same_result``)"""
    for name in ("status", "message", "method", "flags", "time", "signals", "summary", "meta"):
        assert_bit_identical(getattr(r1, name), getattr(r2, name), name)
    assert_bit_identical(r1.ledger.as_dict(), r2.ledger.as_dict(), "ledger")
    assert_bit_identical({k: v for k, v in r1.stats.items() if k != "wall_time_s"},
                         {k: v for k, v in r2.stats.items() if k != "wall_time_s"}, "stats")


# A lean output sample of the adaptive integrators takes the sinusoid's cos and sin rotated from the previous
# sample's (magspring.solve.kernels.excitation.sine_at_sample), a full one evaluates them: the values built from
# them (the base acceleration, the Eq. 11 power, the quarter car's road and tyre force) agree to ~1e-14 of their
# size (tests/test_sine_rotation.py checks the bound sample by sample); everything else exactly.
ROTATED_SIGNALS = ("base_acceleration", "eq11_power", "tyre_force")
ROTATED_KEYS = {"base_acceleration": "peak_base_acceleration_m_s2", "eq11": "peak_eq11_power_W",
                "tyre_force": "rms_dynamic_tyre_force_N", "tyre_load_ratio": "tyre_load_ratio_rms"}
"""Summary keys holding one of these names -> the key whose value sizes them (their error scales with it)."""
ROTATED_TOL = 1e-13
"""Relative to the size of the rotated values: several times the rotation's bound at these runs' phases [-]."""


def assert_same_summary(lean: dict, full: dict) -> None:
    """Every key of ``lean`` in ``full`` with the same value (exactly, NaN equal to NaN), but the keys of the
    rotated values (:data:`ROTATED_KEYS`), which agree to :data:`ROTATED_TOL` of their size.
    (import as ``from conftest import assert_same_summary``)"""
    for k, v in lean.items():
        assert k in full, k
        w = full[k]
        size = next((key for name, key in ROTATED_KEYS.items() if name in k), None)
        if isinstance(v, float) and math.isnan(v):
            assert isinstance(w, float) and math.isnan(w), (k, v, w)
        elif size is not None and type(v) is float:
            assert type(w) is float and abs(v - w) <= ROTATED_TOL * abs(full[size]), (k, v, w)
        else:
            assert type(v) is type(w) and v == w, (k, v, w)


def assert_same_signal(name: str, lean, full) -> None:
    """Stored signal ``name`` of a lean run equal to the full run's: exactly, or for :data:`ROTATED_SIGNALS` to
    :data:`ROTATED_TOL` of the full signal's peak plus the tyre's static load it rides on (whose rounding the
    dynamic tyre force carries). (import as ``from conftest import assert_same_signal``)"""
    a, b = np.asarray(lean.signals[name]), np.asarray(full.signals[name])
    if name not in ROTATED_SIGNALS:
        assert np.array_equal(a, b), name
        return
    size = float(np.max(np.abs(b))) + float(full.summary.get("static_tyre_load_N", 0.0))
    assert a.shape == b.shape and float(np.max(np.abs(a - b))) <= ROTATED_TOL * size, name


def assert_same_accumulators(lean_acc, full_acc, n: int, rows=None) -> None:
    """The kernels' statistics (sum, sum of squares, sum of |.|, max, min: rows 0-4) of the observables ``rows``
    (default: the lean samples' ``POWER_ACC``) of ``n`` samples: exactly, or for the rotated observables (base
    acceleration, Eq. 11 power, tyre force) to :data:`ROTATED_TOL` of n x their peak (sums) or their peak.
    (import as ``from conftest import assert_same_accumulators``)"""
    from magspring.solve import kernels as K

    rotated = (K.O_ABASE, K.O_PEQ11, K.O_TYRE)
    for k in (K.POWER_ACC if rows is None else rows).tolist():
        a, b = lean_acc[:5, k], full_acc[:5, k]
        if k not in rotated:
            assert np.array_equal(a, b), k
            continue
        peak = max(abs(b[3]), abs(b[4]))
        scale = np.array([n * peak, n * peak * peak, n * peak, peak, peak])
        assert np.all(np.abs(a - b) <= ROTATED_TOL * scale), (k, a, b)


@pytest.fixture
def noting_packer(monkeypatch):
    """The paper model's packing warns "packing note" (a PhysicsWarning) each time it runs, as a packing that has
    something to say does; the tests then check where the warning points and that each run replays it."""
    import warnings

    import magspring as ms
    from magspring.solve import packing

    original = packing._pack_paper

    def warns(m):
        warnings.warn("packing note", ms.PhysicsWarning, stacklevel=2)
        return original(m)

    monkeypatch.setattr(packing, "_pack_paper", warns)


def packed(sysm, exc, dur):
    """The packed system (with the initial state its excitation sets) and the packed excitation of a ``dur`` [s]
    run, as :func:`magspring.simulate` packs them (import as ``from conftest import packed``)."""
    from dataclasses import replace

    from magspring.solve.packing import initial_state, pack_excitation, pack_system

    ps = pack_system(sysm)
    pe = pack_excitation(exc, dur)
    return replace(ps, s0=initial_state(ps, pe)), pe


def run_packed(method, ps, pe, omit, **kw):
    """One packed 1 s run of ``method`` ("rk4": h 1 ms, every 4th step sampled; else rtol 1e-8, 256 Hz output) with
    the observable groups ``omit`` left out [-]; ``kw`` goes to the compiled runner (settle, store, sel).
    (import as ``from conftest import run_packed``)"""
    from magspring.solve.compiled import run_adaptive, run_rk4

    if method == "rk4":
        return run_rk4(ps, pe, 1.0, h=1e-3, decim=4, omit=omit, **kw)
    return run_adaptive(method, ps, pe, 1.0, rtol=1e-8, atol=1e-11 * ps.scales, max_step=math.inf, dt_out=1 / 256,
                        max_steps=10**6, omit=omit, **kw)
