"""Physical bounds on the power a suspension can dissipate (and so harvest), and the propulsion power for scale.

Road bound (2-DOF quarter car, linear tyre in permanent contact, ISO 8608 road with waviness w = 2)
----------------------------------------------------------------------------------------------------
ISO 8608 gives the one-sided displacement PSD per cycle/m of spatial frequency ``n``:
``G_d(n) = G_d(n0) (n / n0)^-w`` [m^3], ``n0 = 0.1`` cycle/m. At speed ``V`` the temporal frequency is
``f = n V`` and the one-sided PSD of the road *velocity* under the tyre is

``G_v(f) = (2 pi f)^2 G_d(f / V) / V = 4 pi^2 G_d(n0) n0^2 V``  [(m/s)^2/Hz]   (w = 2: white).

The tyre force is ``F = k_t (z_r - x_u) (+ c_t (z_r' - x_u'))`` and the road delivers ``P = E[F z_r']``. For a white
velocity input the Stratonovich (physical) limit gives ``E[(z_r - x_u) z_r'] = G_v / 4`` (the same identity as
for a white force on a mass: half the two-sided intensity ``2 pi S_v``, ``S_v = G_v / (4 pi)`` per rad/s), so the
mean power entering the vehicle, and in steady state the mean total dissipation in the suspension and the tyre, is

``P = k_t G_v / 4 = pi^2 k_t G_d(n0) n0^2 V``  [W],

independent of the suspension's spring, damper, masses and (for the spring) its linearity. This is the result of
L. Zuo and P.-S. Zhang, "Energy harvesting, ride comfort, and road handling of regenerative vehicle suspensions",
J. Vib. Acoust. 135 (2013) 011002, written here in the ISO 8608 convention (one-sided, per cycle/m). Written with a
PSD per rad/m (``Omega = 2 pi n``) or a two-sided PSD, the same number carries a different power of pi - the
"factor of pi" that is easy to lose. magspring checks this form against simulation
(tests/test_quarter_car.py::test_linear_quarter_car_dissipation_matches_road_bound).

The bound of a realised road spectrum
------------------------------------
For a linear car the road's mean power is a weighted integral of the road-velocity spectrum,
``P = k_t int_0^inf G_v(f) w(f) df`` with ``w(f) = -Re H(f)``, ``H`` the transfer function from the road velocity
to the unsprung displacement (plus the tyre-damping term), and ``int_0^inf w df = 1/4``: the white-velocity result
above is this integral with ``G_v`` constant. A *realised* road (a finite record, an IRI-conditioned road whose level
varies by segment) has a velocity periodogram ``G^_v(f) = (2 pi n)^2 V G^_d(n)`` (``n = f / V``) that scatters about
its nominal level; where it is flat over the band in which ``w`` lives (the body and wheel-hop modes) the same
identity gives

``P_real = (k_t / 4) <G^_v>_[f1, f2] = pi^2 k_t V <n^2 G^_d(n)>_[f1/V, f2/V]``  [W],

the band average of the realised w = 2-normalised periodogram in place of ``G_d(n0) n0^2``. For the nominal
w = 2 spectrum ``n^2 G_d(n) = n0^2 G_d(n0)`` and it is the closed form. :func:`realised_road_bound` evaluates it
with a Welch periodogram of the profile (the band [0.5, 25] Hz: a stated choice covering the body and wheel-hop
modes, about 1 and 10-15 Hz on a car; outside it ``w`` is small).

White-noise base acceleration on a 1-DOF system
------------------------------------------------
A mass ``m`` driven by a white base acceleration of one-sided PSD ``G_a`` [(m/s^2)^2/Hz] (force ``-m u''``) receives
``P = m G_a / 4`` [W] on average, for any spring and damper (Crandall & Mark, *Random Vibration in Mechanical
Systems*, 1963; the mean power input of white noise is half its two-sided intensity divided by the mass).
"""

from __future__ import annotations

import math

import numpy as np

from magspring._validate import check_positive
from magspring.constants import G
from magspring.errors import InputError

__all__ = ["N0", "propulsion_power", "realised_road_bound", "road_bound", "white_noise_bound"]

N0: float = 0.1
"""ISO 8608 reference spatial frequency n0 [cycle/m]."""


def road_bound(*, gd0: float, speed: float, tyre_stiffness: float, n0: float = N0) -> float:
    """Mean total power dissipated by a quarter car on an ISO 8608 road with w = 2 (Zuo & Zhang 2013) [W].

    ``P = pi^2 k_t G_d(n0) n0^2 V`` (module docstring): an upper bound on what any suspension on that corner can
    harvest, since the harvested power is a part of the total dissipation.

    Parameters
    ----------
    gd0 : float
        ISO 8608 displacement PSD level G_d(n0) [m^3] (one-sided, per cycle/m; class C mean 256e-6 m^3).
    speed : float
        Vehicle speed V [m/s].
    tyre_stiffness : float
        Vertical tyre stiffness k_t [N/m].
    n0 : float, optional
        Reference spatial frequency [cycle/m] (ISO 8608: 0.1).

    Returns
    -------
    float
        Mean total dissipated power [W].

    Examples
    --------
    >>> round(road_bound(gd0=256e-6, speed=100 / 3.6, tyre_stiffness=200e3), 1)  # class C, 100 km/h
    140.4
    """
    gd = check_positive("gd0", gd0, "[m^3]")
    v = check_positive("speed", speed, "[m/s]")
    kt = check_positive("tyre_stiffness", tyre_stiffness, "[N/m]")
    nn = check_positive("n0", n0, "[cycle/m]")
    return math.pi**2 * kt * gd * nn * nn * v


def realised_road_bound(distance, elevation, *, speed: float, tyre_stiffness: float,
                        band: tuple[float, float] = (0.5, 25.0)) -> float:
    """Road bound of a realised profile's spectrum, ``pi^2 k_t V <n^2 G^_d(n)>`` over a temporal band [W].

    Module docstring (derivation): the band average of the profile's w = 2-normalised Welch periodogram replaces
    ``G_d(n0) n0^2`` of :func:`road_bound`; equal to it for a profile whose spectrum is exactly the ISO 8608 w = 2
    line.

    Parameters
    ----------
    distance : array_like
        Uniformly spaced stations [m].
    elevation : array_like
        Elevation at the stations [m].
    speed : float
        Vehicle speed V [m/s].
    tyre_stiffness : float
        Vertical tyre stiffness k_t [N/m].
    band : (float, float), optional
        Temporal frequency band [Hz] over which the periodogram is averaged.

    Returns
    -------
    float
        Mean total dissipated power the realised spectrum supports [W].
    """
    v = check_positive("speed", speed, "[m/s]")
    kt = check_positive("tyre_stiffness", tyre_stiffness, "[N/m]")
    x = np.asarray(distance, dtype=float)
    z = np.asarray(elevation, dtype=float)
    f1, f2 = (check_positive("band[0]", band[0], "[Hz]"), check_positive("band[1]", band[1], "[Hz]"))
    if not f1 < f2 or x.size < 16 or x.size != z.size:
        raise InputError(f"need an increasing band and >= 16 stations of equal length; got band {band!r}, "
                         f"{x.size} stations and {z.size} elevations")
    dx = float(x[1] - x[0])
    n1, n2 = f1 / v, f2 / v
    nper = int(min(z.size, max(256, math.ceil(4.0 / (n1 * dx)))))  # resolution n1 / 4 at the band's low end
    from scipy import signal  # lazily: importing scipy.signal costs ~0.5 s
    # one-sided, per cycle/m [m^3]; each segment's least-squares line removed in closed form (scipy's "linear"
    # detrend solves a least-squares problem per segment: 3/4 of the call's time, the same line up to round-off)
    n, gd = signal.welch(z, fs=1.0 / dx, nperseg=nper, detrend=_remove_line)
    sel = (n >= n1) & (n <= min(n2, 0.5 / dx))
    if not sel.any():
        raise InputError(f"the profile (dx {dx:g} m, {x.size} stations) resolves no spatial frequency in "
                         f"[{n1:.3g}, {n2:.3g}] cycle/m; use a longer or finer profile")
    return math.pi**2 * kt * v * float(np.mean(n[sel] ** 2 * gd[sel]))


def _remove_line(y: np.ndarray) -> np.ndarray:
    """``y`` [any unit] less its least-squares straight line along the last axis (scipy's ``detrend="linear"``)."""
    t = np.arange(y.shape[-1], dtype=float)
    t -= t.mean()
    return y - y.mean(axis=-1, keepdims=True) - t * ((y @ t) / (t @ t))[..., None]


def white_noise_bound(*, mass: float, psd: float) -> float:
    """Mean power a white base acceleration delivers to a 1-DOF oscillator, ``m G_a / 4`` [W].

    Parameters
    ----------
    mass : float
        Oscillating mass m [kg].
    psd : float
        One-sided PSD of the base acceleration G_a [(m/s^2)^2/Hz] (the paper: 9.8e-4 g^2/Hz = 0.0943).

    Returns
    -------
    float
        Mean input (= mean dissipated) power [W], independent of stiffness and damping.

    Examples
    --------
    >>> round(white_noise_bound(mass=400.0, psd=9.8e-4 * 9.80665**2), 2)  # the paper's Fig. 7 input
    9.42
    """
    return check_positive("mass", mass, "[kg]") * check_positive("psd", psd, "[(m/s^2)^2/Hz]") / 4.0


def propulsion_power(speed: float, *, mass: float = 1600.0, drag_area: float = 0.66, rolling: float = 0.010,
                     air_density: float = 1.2, g: float = G) -> float:
    """Steady level-road propulsion power of a car, ``(0.5 rho C_d A V^2 + C_rr m g) V`` [W], for scale.

    Parameters
    ----------
    speed : float
        Speed V [m/s].
    mass : float, optional
        Vehicle mass [kg] (the paper's medium car: 1600 kg).
    drag_area : float, optional
        C_d A [m^2] (0.30 x 2.2 m^2, a medium saloon).
    rolling : float, optional
        Rolling-resistance coefficient C_rr [-].
    air_density : float, optional
        rho [kg/m^3].
    g : float, optional
        Gravity [m/s^2].

    Returns
    -------
    float
        Power at the wheels [W] (about 13 kW at 100 km/h for the defaults).
    """
    v = check_positive("speed", speed, "[m/s]")
    return (0.5 * air_density * drag_area * v * v + rolling * mass * g) * v
