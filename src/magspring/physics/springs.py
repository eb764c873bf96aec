"""Conventional springs for comparison with the magnetic spring (paper Fig. 3, section 2.1).

A polynomial restoring force in the deflection ``x`` [m] (positive = compression):
``F(x) = k1 x + k2 x^2 + k3 x^3`` [N]. The linear coil spring has ``k2 = k3 = 0``; a second-order spring
(air/hydraulic) has ``k2 != 0``; the third-order Duffing spring has ``k3 != 0``.

The air spring's second-order coefficient follows from the polytropic gas law: a chamber of volume ``V0`` [m^3],
effective area ``A`` [m^2] and absolute pressure ``p0`` [Pa] carrying the load gives
``F(x) = p0 A [(V0 / (V0 - A x))^n - 1] + F_static``, whose Taylor series is ``k1 = n p0 A^2 / V0``,
``k2 = n (n + 1) p0 A^3 / (2 V0^2)`` (n = 1.4 adiabatic). For a given static load and natural frequency, the
chamber volume is fixed by ``k1``: see :func:`air_spring_coefficients`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from magspring._validate import as_finite_array, check_finite, check_positive
from magspring.constants import G
from magspring.errors import InputError
from magspring.physics.spring import MagneticSpring

__all__ = ["PolynomialSpring", "air_spring_coefficients", "fig3_curves"]


@dataclass(frozen=True, kw_only=True)
class PolynomialSpring:
    """Polynomial spring ``F(x) = k1 x + k2 x^2 + k3 x^3`` about its static position.

    Parameters
    ----------
    k1 : float
        Linear stiffness [N/m], > 0.
    k2 : float, optional
        Second-order coefficient [N/m^2] (air/hydraulic springs).
    k3 : float, optional
        Third-order (Duffing) coefficient [N/m^3].
    name : str, optional
        Label for tables and plots [-] (default ``"polynomial"``; the constructors set ``"linear"``,
        ``"air (2nd order)"``, ``"Duffing (3rd order)"``).
    """

    k1: float
    k2: float = 0.0
    k3: float = 0.0
    name: str = "polynomial"

    def __post_init__(self) -> None:
        check_positive("k1", self.k1, "[N/m]")
        check_finite("k2", self.k2, "[N/m^2]")
        check_finite("k3", self.k3, "[N/m^3]")
        if not isinstance(self.name, str):
            raise InputError(f"name must be a string, got {self.name!r}")

    def force(self, x) -> np.ndarray:
        """Restoring force ``k1 x + k2 x^2 + k3 x^3`` [N].

        Parameters
        ----------
        x : array_like
            Compression from the static position [m].

        Returns
        -------
        numpy.ndarray
            Restoring force [N].
        """
        x = as_finite_array("x", x, "[m]")
        return self.k1 * x + self.k2 * x * x + self.k3 * x**3

    def stiffness(self, x) -> np.ndarray:
        """Tangent stiffness ``dF/dx = k1 + 2 k2 x + 3 k3 x^2`` [N/m].

        Parameters
        ----------
        x : array_like
            Compression from the static position [m].

        Returns
        -------
        numpy.ndarray
            Tangent stiffness [N/m].
        """
        x = as_finite_array("x", x, "[m]")
        return self.k1 + 2.0 * self.k2 * x + 3.0 * self.k3 * x * x

    @classmethod
    def linear(cls, mass: float, frequency: float) -> PolynomialSpring:
        """Linear coil spring ``k1 = m (2 pi f)^2``.

        Parameters
        ----------
        mass : float
            Supported mass [kg].
        frequency : float
            Natural frequency [Hz].

        Returns
        -------
        PolynomialSpring
        """
        m = check_positive("mass", mass, "[kg]")
        f = check_positive("frequency", frequency, "[Hz]")
        return cls(k1=m * (2 * np.pi * f) ** 2, name="linear")

    @classmethod
    def air(cls, mass: float, frequency: float, *, pressure: float = 6e5, n: float = 1.4,
            g: float = G) -> PolynomialSpring:
        """Second-order air spring tuned to ``frequency`` [Hz] carrying ``mass`` [kg] at gauge ``pressure`` [Pa].

        Parameters
        ----------
        mass : float
            Static load [kg].
        frequency : float
            Small-amplitude natural frequency [Hz].
        pressure : float, optional
            Gauge pressure at the static load [Pa] (default 6 bar, a typical car air spring).
        n : float, optional
            Polytropic exponent [-] (1.4 adiabatic).
        g : float, optional
            Gravity [m/s^2].

        Returns
        -------
        PolynomialSpring
        """
        k1, k2 = air_spring_coefficients(mass, frequency, pressure=pressure, n=n, g=g)
        return cls(k1=k1, k2=k2, name="air (2nd order)")

    @classmethod
    def duffing(cls, mass: float, frequency: float, *, hardening: float, reference: float) -> PolynomialSpring:
        """Duffing spring ``k1 x + k3 x^3`` with ``k3 x_ref^2 = hardening * k1``.

        Parameters
        ----------
        mass : float
            Mass [kg].
        frequency : float
            Small-amplitude natural frequency [Hz].
        hardening : float
            Ratio of the cubic to the linear force at ``x = reference`` [-].
        reference : float
            Reference deflection [m] (e.g. the magnetic spring's distance to contact).

        Returns
        -------
        PolynomialSpring
        """
        k1 = cls.linear(mass, frequency).k1
        r = check_positive("reference", reference, "[m]")
        h = check_finite("hardening", hardening, "[-]")
        return cls(k1=k1, k3=h * k1 / r**2, name="Duffing (3rd order)")


def air_spring_coefficients(mass: float, frequency: float, *, pressure: float = 6e5, n: float = 1.4,
                            p_atm: float = 101325.0, g: float = G) -> tuple[float, float]:
    """Linear and quadratic coefficients of a polytropic air spring [N/m], [N/m^2].

    Parameters
    ----------
    mass : float
        Static load [kg].
    frequency : float
        Natural frequency [Hz].
    pressure : float, optional
        Gauge pressure [Pa].
    n : float, optional
        Polytropic exponent [-].
    p_atm : float, optional
        Atmospheric pressure [Pa].
    g : float, optional
        Gravity [m/s^2].

    Returns
    -------
    tuple of float
        ``(k1, k2)``: ``A = m g / p_gauge``, ``k1 = m (2 pi f)^2 = n p_abs A^2 / V0`` fixes ``V0``, and
        ``k2 = n (n + 1) p_abs A^3 / (2 V0^2)`` (Taylor series of the polytropic law, module docstring).
    """
    m = check_positive("mass", mass, "[kg]")
    f = check_positive("frequency", frequency, "[Hz]")
    pg = check_positive("pressure", pressure, "[Pa]")
    nn = check_positive("n", n, "[-]")
    pabs = pg + check_positive("p_atm", p_atm, "[Pa]")
    area = m * check_positive("g", g, "[m/s^2]") / pg
    k1 = m * (2 * np.pi * f) ** 2
    v0 = nn * pabs * area**2 / k1
    k2 = nn * (nn + 1.0) * pabs * area**3 / (2.0 * v0**2)
    return float(k1), float(k2)


def fig3_curves(spring, mass: float, *, points: int = 201, g: float = G,
                x: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """Restoring force of linear, 2nd-order, Duffing and magnetic springs vs normalised displacement (Fig. 3).

    The displacement ``x`` is the compression from the magnetic spring's static equilibrium ``y0`` towards the
    bottom magnet, normalised by ``y0`` (``x_n = 1`` is contact). Forces are normalised by ``k y0`` with ``k`` the
    magnetic spring's tangent stiffness at ``y0``, so every curve has unit slope at the origin: linear
    ``x_n``; second-order ``x_n + x_n^2``; Duffing ``x_n + x_n^3`` (unit nonlinear coefficients, a stated choice
    because the paper gives none); magnetic ``(F(y0 - x) - F(y0)) / (k y0)``.

    Parameters
    ----------
    spring : MagneticSpring
        The magnetic spring [-].
    mass : float
        Supported mass [kg].
    points : int, optional
        Number of points [-].
    g : float, optional
        Gravity [m/s^2].
    x : numpy.ndarray, optional
        Normalised displacements to evaluate at, in [0, 1] [-] (instead of ``points`` evenly spaced ones, which
        stop at 0.999 for the dipole laws); where a dipole law diverges (x = 1, contact) the magnetic curve is
        NaN.

    Returns
    -------
    dict of numpy.ndarray
        ``x`` (normalised displacement [-]) and normalised forces ``linear``, ``second_order``, ``duffing``,
        ``magnetic`` [-].
    """
    if not isinstance(spring, MagneticSpring):
        raise InputError(f"spring must be a MagneticSpring, got {type(spring).__name__}")
    if not isinstance(points, (int, np.integer)) or isinstance(points, bool) or points < 3:
        raise InputError(f"points must be an integer >= 3, got {points!r}")
    y0 = spring.equilibrium(mass, g=g)
    k = float(spring.stiffness(y0))
    if x is None:
        xmax = 0.999 if spring.model != "exact" else 1.0
        xn = np.linspace(0.0, xmax, int(points))
    else:
        xn = np.asarray(x, dtype=float)
        if xn.ndim != 1 or not np.all((xn >= 0.0) & (xn <= 1.0)):
            raise InputError("x must be a 1-D array of normalised displacements in [0, 1]")
    f0 = float(spring.force(y0))
    diverges = (xn >= 1.0) & (spring.model != "exact")
    mag = np.full(xn.shape, np.nan)
    mag[~diverges] = (spring.force(y0 * (1.0 - xn[~diverges])) - f0) / (k * y0)
    return {
        "x": xn,
        "linear": xn.copy(),
        "second_order": xn + xn**2,
        "duffing": xn + xn**3,
        "magnetic": mag,
    }
