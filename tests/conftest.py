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
