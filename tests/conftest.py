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
