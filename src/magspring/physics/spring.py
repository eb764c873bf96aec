"""The three-magnet spring (paper Eqs. 7-8, corrected): a moving magnet between two fixed repelling magnets.

Coordinates (DESIGN.md section 3): ``y`` [m] is the gap between the top face of the bottom fixed magnet and the
bottom face of the moving magnet, positive up; the gap to the top fixed magnet is ``L - y`` with ``L`` the free
travel (the paper's spacing in Eq. 7). The bottom magnet pushes the moving magnet up (+y), the top magnet pushes it
down. Gravity acts in -y. The net magnetic force is ``F(y) = F_pair(y) - F_pair(L - y)`` [N] and the tangent
stiffness is ``k(y) = -dF/dy = -F_pair'(y) - F_pair'(L - y)`` [N/m].

The pair force decreases monotonically with the gap for the dipole and paper laws and, under the exact law, for
magnets of equal radii (``F_pair'(g)`` is a double integral of ``G'''(z) = -pi a^2 Int J1(ka)^2 k^2 e^(-kz) dk < 0``),
so ``k(y) > 0`` everywhere. When the fixed magnets have a different radius from the moving one, the exact pair force
can peak at a finite gap (e.g. a small magnet over a wide thin one): the stiffness is then negative near the ends,
the largest load is carried away from contact, and :meth:`MagneticSpring.equilibrium` returns the *stable* root.

Why the tangent and not the paper's secant ``F/y`` (Eqs. 3-6, 9): the linearised equation of motion about the
static equilibrium ``y0`` is ``m d2(dy)/dt2 + c d(dy)/dt + k(y0) dy = ...``, so the small-amplitude natural
frequency is ``sqrt(k(y0)/m)``. The secant ``F(y)/y`` measures the force per unit *gap*, not per unit
*deflection*; with two opposing magnets it changes sign where the net force does (at the mid-gap for a symmetric
spring) and its square root in Eq. (4) becomes imaginary (see :mod:`magspring.physics.paper`).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy import optimize

from magspring._validate import as_finite_array, check_choice, check_positive, warn_if_implausible
from magspring.constants import MU_0, NDFEB_DENSITY, G
from magspring.errors import InputError, PhysicsError, PhysicsWarning
from magspring.physics.magnets import FORCE_MODELS, ForceTable, magnet_force, magnet_force_gradient
from magspring.physics.materials import Grade, get_grade, temperature_factor

__all__ = ["MagneticSpring"]


@dataclass(frozen=True, kw_only=True)
class MagneticSpring:
    """Three-magnet spring: moving magnet between a bottom and a top fixed magnet (paper Eqs. 7-8).

    Parameters
    ----------
    radius : float
        Radius of the moving magnet [m].
    thickness : float
        Thickness of the moving magnet [m].
    travel : float
        Free travel L between the two fixed magnets' faces minus the moving magnet's thickness, i.e. the range
        of the gap ``y`` [m]: contact with the bottom magnet at ``y = 0`` and with the top one at ``y = L``.
    remanence : float, optional
        Remanence B_r of all three magnets at 20 C [T] (default 1.45 T, nominal N52). The force laws use the
        effective remanence at ``temperature``, ``B_r(T) = remanence [1 + alpha_br (T - 20 C)]``
        (:attr:`effective_remanence`), with ``alpha_br`` of the ``grade``.
    model : {"exact", "dipole", "paper"}, optional
        Pair force law (:func:`magspring.physics.magnets.magnet_force`) [-]. Default ``"exact"``.
    fixed_radius, fixed_thickness : float, optional
        Radius [m] and thickness [m] of the two fixed magnets (default: same as the moving magnet).
    fixed_remanence : float, optional
        Remanence of the fixed magnets at 20 C [T] (default ``remanence``), scaled with temperature like it.
    mu0 : float, optional
        Permeability of free space [H/m].
    grade : str, optional
        Sintered NdFeB grade of the three magnets [-] (:data:`magspring.physics.materials.GRADES`, default ``"N52"``):
        its temperature coefficient of B_r enters the force laws, its intrinsic coercivity H_cj(T) the
        demagnetisation check (:meth:`demagnetisation`). ``remanence`` stays the B_r used at 20 C (the grade's
        table value is the datasheet minimum, e.g. 1.42 T for N52).
    temperature : float, optional
        Magnet temperature [C] (default 20 C, where every force equals the temperature-free model's).

    Examples
    --------
    >>> s = MagneticSpring(radius=0.06, thickness=0.05, travel=0.2)
    >>> y0 = s.equilibrium(100.0)          # static gap carrying 100 kg [m]
    >>> bool(0.0 < y0 < 0.2)
    True
    """

    radius: float
    thickness: float
    travel: float
    remanence: float = 1.45
    model: str = "exact"
    fixed_radius: float | None = None
    fixed_thickness: float | None = None
    fixed_remanence: float | None = None
    mu0: float = MU_0
    grade: str = "N52"
    temperature: float = 20.0

    def __post_init__(self) -> None:
        check_positive("radius", self.radius, "[m]")
        check_positive("thickness", self.thickness, "[m]")
        check_positive("travel", self.travel, "[m]")
        check_positive("remanence", self.remanence, "[T]")
        check_choice("force model", self.model, FORCE_MODELS)
        for name in ("fixed_radius", "fixed_thickness", "fixed_remanence"):
            v = getattr(self, name)
            if v is not None:
                check_positive(name, v, "[T]" if name == "fixed_remanence" else "[m]")
        check_positive("mu0", self.mu0, "[H/m]")
        temperature_factor(self.material.alpha_br, self.temperature)  # unknown grade / bad temperature: InputError
        for name in ("radius", "thickness", "travel", "fixed_radius", "fixed_thickness"):
            warn_if_implausible(name, getattr(self, name), "length")  # 120 for 120 mm: warn, still accept
        # validate the combination once (e.g. the paper law refuses unequal magnets); equal magnets under the exact
        # law are always a valid combination once the fields above are (a design search builds thousands)
        if self.model != "exact" or any(getattr(self, n) is not None for n in ("fixed_radius", "fixed_thickness",
                                                                             "fixed_remanence")):
            magnet_force(1.0, **self._kw)

    @cached_property
    def _kw(self) -> dict:
        return dict(
            radius=float(self.radius),
            thickness=float(self.thickness),
            remanence=self.effective_remanence,
            model=self.model,
            fixed_radius=self.fixed_radius,
            fixed_thickness=self.fixed_thickness,
            fixed_remanence=None if self.fixed_remanence is None else self.effective_fixed_remanence,
            mu0=float(self.mu0),
        )

    # -- material -----------------------------------------------------------------------------------------
    @property
    def material(self) -> Grade:
        """The magnets' :class:`~magspring.physics.materials.Grade` (datasheet minima and coefficients)."""
        return get_grade(self.grade)

    @property
    def effective_remanence(self) -> float:
        """Moving magnet's remanence at :attr:`temperature`, ``remanence [1 + alpha_br (T - 20 C)]`` [T]."""
        return float(self.remanence) * temperature_factor(self.material.alpha_br, self.temperature)

    @property
    def effective_fixed_remanence(self) -> float:
        """Fixed magnets' remanence at :attr:`temperature` [T] (``fixed_remanence`` or ``remanence``, scaled)."""
        br = self.remanence if self.fixed_remanence is None else self.fixed_remanence
        return float(br) * temperature_factor(self.material.alpha_br, self.temperature)

    # -- pair forces --------------------------------------------------------------------------------------
    def _check_y(self, y, *, open_ends: bool) -> np.ndarray:
        arr = as_finite_array("y (gap to the bottom magnet)", y, "[m]")
        L = float(self.travel)
        if open_ends:
            bad = (arr <= 0.0) | (arr >= L)
        else:
            bad = (arr < 0.0) | (arr > L)
        if np.any(bad):
            v = float(arr[bad].ravel()[0])
            rng = f"(0, {L})" if open_ends else f"[0, {L}]"
            raise InputError(
                f"y must lie in {rng} [m] (0 and L = travel are contact with the bottom/top magnet), got {v!r}"
            )
        return arr

    def _open(self) -> bool:
        return self.model != "exact"

    def bottom_force(self, y) -> np.ndarray:
        """Repulsion of the bottom fixed magnet on the moving magnet (acts in +y) [N].

        Parameters
        ----------
        y : array_like
            Gap to the bottom magnet [m], in ``[0, L]`` (exact) or ``(0, L)`` (dipole laws).

        Returns
        -------
        numpy.ndarray
            Magnitude of the upward force [N], ``F_pair(y)``.
        """
        arr = self._check_y(y, open_ends=self._open())
        return magnet_force(arr, **self._kw)

    def top_force(self, y) -> np.ndarray:
        """Repulsion of the top fixed magnet on the moving magnet (acts in -y), magnitude [N].

        Parameters
        ----------
        y : array_like
            Gap to the bottom magnet [m] (the gap to the top magnet is ``L - y``), in ``[0, L]`` (exact) or
            ``(0, L)`` (dipole laws).

        Returns
        -------
        numpy.ndarray
            Magnitude of the downward force [N], ``F_pair(L - y)``.
        """
        arr = self._check_y(y, open_ends=self._open())
        return magnet_force(float(self.travel) - arr, **self._kw)

    def force(self, y) -> np.ndarray:
        """Net magnetic force on the moving magnet, positive up, ``F_pair(y) - F_pair(L - y)`` [N].

        Parameters
        ----------
        y : array_like
            Gap to the bottom magnet [m], in ``[0, L]`` (exact) or ``(0, L)`` (dipole laws).

        Returns
        -------
        numpy.ndarray
            Net force [N].
        """
        arr = self._check_y(y, open_ends=self._open())
        L = float(self.travel)
        both = magnet_force(np.concatenate([arr.ravel(), (L - arr).ravel()]), **self._kw).reshape(2, -1)
        return (both[0] - both[1]).reshape(arr.shape)

    def stiffness(self, y) -> np.ndarray:
        """Tangent stiffness ``-dF/dy`` [N/m] at gap ``y`` [m] (positive = restoring).

        Parameters
        ----------
        y : array_like
            Gap to the bottom magnet [m], strictly inside ``(0, L)``.

        Returns
        -------
        numpy.ndarray
            Stiffness [N/m], analytic derivative of the force law (no finite differences).
        """
        arr = self._check_y(y, open_ends=True)
        L = float(self.travel)
        both = magnet_force_gradient(np.concatenate([arr.ravel(), (L - arr).ravel()]), **self._kw).reshape(2, -1)
        return (-(both[0] + both[1])).reshape(arr.shape)

    def potential_energy(self, y) -> np.ndarray:
        """Magnetic potential energy ``U(y) = -Int_{L/2}^{y} F dy'`` [J] (zero at mid-travel).

        Parameters
        ----------
        y : array_like
            Gap to the bottom magnet [m], in ``[0, L]`` (exact) or ``(0, L)`` (dipole laws).

        Returns
        -------
        numpy.ndarray
            Potential energy [J]. Dipole and paper laws: closed form, ``U = U_p(y) + U_p(L - y) - 2 U_p(L/2)``
            with the pair potential ``U_p(g) = Int_g^inf F_pair``, e.g. ``c [1/g - 1/(g+h1) - 1/(g+h2) +
            1/(g+h1+h2)]`` for the dipole law. Exact law: 64-point Gauss-Legendre quadrature in ``t`` with
            ``y' = y + (L/2 - y) t^2``, which clusters the nodes at ``y`` and absorbs the ``g log g`` term of the
            force at contact (relative error ~1e-13, also at contact).
        """
        arr = self._check_y(y, open_ends=self._open())
        L = float(self.travel)
        mid = 0.5 * L
        flat = arr.ravel()
        if self.model != "exact":
            up = self._pair_potential
            return (up(flat) + up(L - flat) - 2.0 * up(np.array(mid))).reshape(arr.shape)
        x, w = np.polynomial.legendre.leggauss(64)
        t = 0.5 * (x + 1.0)
        wt = w * t  # GL weights on [0, 1] (w/2) times the Jacobian 2t of y' = y + (mid - y) t^2
        out = np.empty(flat.size)
        for start in range(0, flat.size, 512):
            yy = flat[start : start + 512, None]
            out[start : start + 512] = (mid - yy[:, 0]) * (self.force(yy + (mid - yy) * (t * t)) @ wt)
        return out.reshape(arr.shape)

    def _pair_potential(self, g: np.ndarray) -> np.ndarray:
        """``Int_g^inf F_pair dg'`` [J] for the dipole and paper laws (closed forms of ``magnet_force``)."""
        a = float(self.radius)
        b = float(self.fixed_radius) if self.fixed_radius is not None else a
        h1 = float(self.thickness)
        h2 = float(self.fixed_thickness) if self.fixed_thickness is not None else h1
        pref = self.effective_remanence * self.effective_fixed_remanence / float(self.mu0)  # mu0 M1 M2
        if self.model == "dipole":
            c = 0.25 * np.pi * pref * a * a * b * b
            return c * (1.0 / g - 1.0 / (g + h1) - 1.0 / (g + h2) + 1.0 / (g + h1 + h2))
        c = 0.25 * np.pi * pref * a**4
        return c * (1.0 / g + 1.0 / (g + 2.0 * h1) + 2.0 / (g + h1))

    # -- statics ------------------------------------------------------------------------------------------
    @property
    def monotone(self) -> bool:
        """True if the net force decreases monotonically over the travel (module docstring) [-].

        Always true for the dipole and paper laws and for equal radii; the exact law with fixed magnets of another
        radius can peak at a finite gap.
        """
        return self.model != "exact" or self.fixed_radius is None or float(self.fixed_radius) == float(self.radius)

    @cached_property
    def _grid(self) -> tuple[np.ndarray, np.ndarray]:
        # 257 Chebyshev-Lobatto points, dense near both contacts where a non-monotone pair force has its features
        # (spacing ~4e-5 L at the ends, ~0.006 L at mid-travel); used to bracket roots and maxima (built once)
        y = 0.5 * float(self.travel) * (1.0 - np.cos(np.linspace(0.0, np.pi, 257)))
        return y, self.force(y)

    @property
    def max_load(self) -> float:
        """Largest static load the spring can carry [N]: the largest upward net magnetic force over the travel.

        ``F(0) = F_pair(0) - F_pair(L)`` (at bottom contact) when the force is :attr:`monotone` under the exact
        law; the maximum of ``F(y)`` on ``[0, L]`` otherwise (bracketed on a 257-point Chebyshev grid and
        refined by a bounded scalar search); ``inf`` for the dipole laws, which diverge at contact. By the
        symmetry of the two fixed magnets, it is also the largest load for ``gravity_sign=+1``.
        """
        if self.model != "exact":
            return float("inf")
        if self.monotone:
            return float(self.force(0.0))
        return self._max_force()[1]

    def _max_force(self) -> tuple[float, float]:
        y, f = self._grid
        i = int(np.argmax(f))
        if i in (0, y.size - 1):
            return float(y[i]), float(f[i])
        lo, hi = float(y[i - 1]), float(y[i + 1])
        res = optimize.minimize_scalar(lambda t: -float(self.force(t)), bounds=(lo, hi), method="bounded",
                                       options={"xatol": 1e-12 * float(self.travel)})
        return (float(res.x), -float(res.fun)) if -res.fun >= f[i] else (float(y[i]), float(f[i]))

    def equilibrium(self, mass: float, *, gravity_sign: int = -1, g: float = G) -> float:
        """Static equilibrium gap [m] carrying ``mass`` [kg]: solves ``F(y) + gravity_sign * m g = 0``.

        Parameters
        ----------
        mass : float
            Supported mass (moving magnet plus the body on it) [kg].
        gravity_sign : {-1, +1}, optional
            Direction of gravity along y [-]: -1 (down, physical, default) or +1 (the sign with which gravity
            enters the paper's Eq. 10, which puts the equilibrium near the *top* magnet).
        g : float, optional
            Gravitational acceleration [m/s^2].

        Returns
        -------
        float
            Equilibrium gap y0 [m]. Always a stable equilibrium (tangent stiffness > 0). For a :attr:`monotone`
            spring it is the only root (Brent's method on ``[0, L]``); otherwise the downward crossings of the
            residual are bracketed on a 257-point Chebyshev grid, and if there are several stable roots the one nearest
            mid-travel (reached by loading the spring gradually from rest) is returned with a
            :class:`~magspring.errors.PhysicsWarning` listing all of them.

        Raises
        ------
        PhysicsError
            If the magnets cannot carry the load (the spring bottoms out), with the largest load it can carry.
        """
        m = check_positive("mass", mass, "[kg]")
        gval = check_positive("g", g, "[m/s^2]")
        if isinstance(gravity_sign, (bool, np.bool_)) or gravity_sign not in (-1, 1):
            raise InputError(f"gravity_sign must be -1 or +1, got {gravity_sign!r}")
        # the spring is immutable: solve once per (mass, sign, g) and replay any warning on later calls (every
        # simulate() asks for the static gap; each solve costs tens of exact force evaluations)
        memo = self.__dict__.setdefault("_equilibrium_memo", {})
        key = (m, int(gravity_sign), gval)
        if key not in memo:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                y0 = self._solve_equilibrium(m, int(gravity_sign), gval)
            memo[key] = (y0, [(w.message, w.category) for w in caught])
        y0, said = memo[key]
        for message, category in said:
            warnings.warn(message, category, stacklevel=2)
        return y0

    def _solve_equilibrium(self, m: float, gravity_sign: int, gval: float) -> float:
        """:meth:`equilibrium` without the memo (validated arguments)."""
        w = m * gval
        L = float(self.travel)
        cap = self.max_load
        if w >= cap:
            where = "at contact" if self.monotone else "(largest net magnetic force over the travel)"
            raise PhysicsError(
                f"no static equilibrium: the spring carries at most {cap:.6g} N ({cap / gval:.6g} kg) "
                f"{where}, but mass {m:g} kg weighs {w:.6g} N; use larger or stronger magnets or a longer "
                f"travel"
            )

        def resid(y: float) -> float:
            return float(self.force(y)) + gravity_sign * w

        xtol, rtol = 1e-15 * max(L, 1.0), 4 * np.finfo(float).eps
        if not self.monotone:
            return self._stable_root(resid, w, gravity_sign, xtol, rtol)
        eps = L * 1e-12
        lo, hi = (0.0 if self.model == "exact" else eps), (L if self.model == "exact" else L - eps)
        if resid(lo) * resid(hi) > 0:
            raise PhysicsError(
                f"no static equilibrium inside the travel (0, {L}) m for mass {m:g} kg "
                f"(net magnetic force {float(self.force(lo)):.6g} N at the bottom, {float(self.force(hi)):.6g} N "
                f"at the top); change the magnets or the travel"
            )
        return float(optimize.brentq(resid, lo, hi, xtol=xtol, rtol=rtol))

    def _stable_root(self, resid, w: float, sign: int, xtol: float, rtol: float) -> float:
        y, f = self._grid
        r = f + sign * w
        roots = []
        for i in np.flatnonzero((r[:-1] > 0.0) & (r[1:] <= 0.0)):
            roots.append(float(y[i + 1]) if r[i + 1] == 0.0 else
                         float(optimize.brentq(resid, float(y[i]), float(y[i + 1]), xtol=xtol, rtol=rtol)))
        if not roots:
            raise PhysicsError(
                f"no stable static equilibrium inside the travel [0, {float(self.travel)}] m for a load of "
                f"{w:.6g} N (net magnetic force between {float(f.min()):.6g} N and {float(f.max()):.6g} N); "
                f"change the magnets or the travel"
            )
        mid = 0.5 * float(self.travel)
        best = min(roots, key=lambda t: abs(t - mid))
        if len(roots) > 1:
            warnings.warn(
                f"{len(roots)} stable equilibria for a load of {w:.6g} N at y = "
                f"{', '.join(f'{t:.6g}' for t in roots)} m; returning y = {best:.6g} m (nearest mid-travel)",
                PhysicsWarning,
                stacklevel=3,
            )
        return best

    def natural_frequency(self, mass: float, *, g: float = G) -> float:
        """Small-amplitude natural frequency about the static equilibrium [Hz]: ``sqrt(k(y0)/m) / (2 pi)``.

        Parameters
        ----------
        mass : float
            Supported mass [kg].
        g : float, optional
            Gravitational acceleration [m/s^2].

        Returns
        -------
        float
            Natural frequency [Hz] from the tangent stiffness (not the paper's secant Eq. 4).
        """
        y0 = self.equilibrium(mass, g=g)
        return float(np.sqrt(float(self.stiffness(y0)) / mass) / (2.0 * np.pi))

    def contact_forces(self) -> tuple[float, float]:
        """Net magnetic force [N] at the two ends of travel, ``(F(0), F(L))`` (exact model only).

        Returns
        -------
        tuple of float
            Upward force at bottom contact [N] and at top contact [N] (negative).
        """
        if self.model != "exact":
            raise InputError(f"the {self.model!r} force law diverges at contact; use model='exact'")
        f = self.force(np.array([0.0, float(self.travel)]))
        return float(f[0]), float(f[1])

    # -- derived ------------------------------------------------------------------------------------------
    @cached_property
    def table(self) -> ForceTable:
        """The tabulated exact pair force on ``[0, L]`` used by the compiled solvers (built once)."""
        kw = {k: v for k, v in self._kw.items() if k != "model"}
        return ForceTable.build(float(self.travel), **kw)

    @property
    def magnet_volume(self) -> float:
        """Total NdFeB volume of the three magnets [m^3]."""
        b = self.fixed_radius or self.radius
        hf = self.fixed_thickness or self.thickness
        return float(np.pi * (self.radius**2 * self.thickness + 2.0 * b * b * hf))

    @property
    def magnet_mass(self) -> float:
        """Total NdFeB mass of the three magnets [kg] (density 7500 kg/m^3)."""
        return self.magnet_volume * NDFEB_DENSITY

    @property
    def moving_magnet_mass(self) -> float:
        """Mass of the moving magnet alone [kg]."""
        return float(np.pi * self.radius**2 * self.thickness * NDFEB_DENSITY)

    def with_model(self, model: str) -> MagneticSpring:
        """The same geometry with another force law.

        Parameters
        ----------
        model : {"exact", "dipole", "paper"}
            Pair force law [-].

        Returns
        -------
        MagneticSpring
            A new spring (the original is unchanged).
        """
        from dataclasses import replace

        return replace(self, model=model)

    # -- demagnetisation (physics/demag.py) ---------------------------------------------------------------
    def demagnetisation(self, y, *, temperature: float | None = None):
        """Worst reverse field and margin against H_cj(T) in the three magnets at gap(s) ``y``.

        The static gap depends on the load, which the spring does not know: pass it (``equilibrium(mass)``), or
        use :meth:`demagnetisation_at_stops`. See :func:`magspring.physics.demag.demagnetisation`.

        Parameters
        ----------
        y : float or array_like
            Gap(s) to the bottom magnet [m], in ``[0, L]``.
        temperature : float, optional
            Magnet temperature [C] (default: the spring's :attr:`temperature`).

        Returns
        -------
        magspring.physics.demag.DemagReport
        """
        from magspring.physics.demag import demagnetisation

        return demagnetisation(self, y, temperature=temperature)

    def demagnetisation_at_stops(self, *, temperature: float | None = None):
        """:meth:`demagnetisation` at the two ends of travel, ``y = 0`` and ``y = L`` (contact) [-].

        Parameters
        ----------
        temperature : float, optional
            Magnet temperature [C] (default: the spring's :attr:`temperature`).

        Returns
        -------
        magspring.physics.demag.DemagReport
        """
        return self.demagnetisation([0.0, float(self.travel)], temperature=temperature)

