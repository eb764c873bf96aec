"""Position-dependent device terms of the suspension: coil coupling K_t(y), eddy damping c_eddy(y), guide friction.

:class:`DeviceTables` holds each term on one uniform grid of the gap ``y`` [m] over the travel ``[0, L]``
(DESIGN.md section 3); the dynamics (:class:`~magspring.PhysicalModel`, :class:`~magspring.QuarterCar`) take it as
``device=`` and the compiled kernels read it, with ``v`` the relative (suspension) velocity [m/s]:

* electrical force ``-K_t(y) i`` with EMF ``K_t(y) v`` (``L_c di/dt = K_t(y) v - (R_c + R_L) i``), or
  ``-K_t(y)^2 / (R_c + R_L) v`` without inductance (the quasi-static transducer of Faraday's and Lorentz's laws,
  e.g. Stephen, J. Sound Vib. 293 (2006) 409-425, Eqs. 1-3);
* eddy-current force ``-c_eddy(y) v``, dissipated in the conductive parts;
* guide friction, Coulomb with Stribeck stiction smoothed by a regularisation velocity (C-infinity in ``v``, so the
  integrators keep their order; Armstrong-Helouvry, Dupont & Canudas de Wit, Automatica 30 (1994) 1083-1138,
  Eq. 2 for the Stribeck curve)::

      F_f(y, v) = -F_c(y) [1 + (s - 1) exp(-(v / v_s)^2)] tanh(v / v_reg)

  with ``F_c = mu_k N(y)`` [N] the Coulomb force, ``s = mu_s / mu_k`` the stiction ratio, ``v_s`` the Stribeck
  velocity and ``v_reg <= 1 mm/s``. For ``|v| >> v_reg`` the force is Coulomb's; near ``v = 0`` it is a steep
  viscous law (slope ``s F_c / v_reg``) standing in for sticking: the mass creeps at speeds ``~ v_reg`` instead of
  stopping exactly. The smoothing's error is set by ``v_reg`` against the motion's peak relative velocity:
  inside the stick-slip region of a shaker case (``w/w_n = 2``, ``F/F0 = 0.7``, peak velocity ~22 mm/s) the
  amplitude and friction loss are +13.6 % off the event-driven reference at ``v_reg = 1 mm/s`` and +1.8 % at
  0.1 mm/s (tests/test_device_kernels.py); a suspension's ~0.1-1 m/s is resolved at the default.

Between the nodes each term is the piecewise-cubic Hermite interpolant with the shape-preserving slopes of
Fritsch & Carlson, SIAM J. Numer. Anal. 17 (1980) 238-246 (``scipy.interpolate.PchipInterpolator``): C1 in ``y``,
like the force table, and never overshooting the data, so a non-negative friction or eddy table stays
non-negative between the nodes (it never feeds energy in) and K_t keeps its sign.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

from magspring._validate import check_positive
from magspring.errors import InputError

__all__ = ["DeviceTables"]

_UNIFORM_RTOL = 1e-6  # node spacing uniform to this fraction of the spacing [-]
_COVER_RTOL = 1e-9  # the grid reaches 0 and L to this fraction of L [-]


def _table(name: str, values: Any, n: int, unit: str) -> np.ndarray | None:
    if values is None:
        return None
    try:
        a = np.array(values, dtype=float)
    except (TypeError, ValueError):
        a = None
    if a is None or a.ndim != 1:
        raise InputError(f"{name} must be a 1-D array of {n} values {unit} on the gap grid, got {values!r}")
    if a.size != n:
        raise InputError(f"{name} has {a.size} values but the gap grid has {n}; give one value per node {unit}")
    if not np.all(np.isfinite(a)):
        bad = int(np.flatnonzero(~np.isfinite(a))[0])
        raise InputError(f"{name}[{bad}] = {a[bad]} is not finite; give finite values {unit}")
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False, kw_only=True)
class DeviceTables:
    """Position-dependent coil coupling, eddy damping and guide friction on a uniform gap grid.

    Parameters
    ----------
    gap : array_like
        Uniform grid of the gap y [m], from 0 to (at least) the travel L of the system's spring; >= 2 nodes.
    k_t : array_like, optional
        Coil coupling K_t(y) = d(lambda)/dy [N/A] at the nodes, any sign (a counter-wound coil's coupling changes
        sign where a magnet face crosses into the other section; the EMF and the force change sign with it, the
        dissipation ``i^2 R`` does not) (None: the system coil's constant K_t). Needs the system to have a
        :class:`~magspring.Coil` (its resistances and inductance).
    c_eddy : array_like, optional
        Eddy-current damping c_eddy(y) [N s/m] at the nodes, >= 0 (None: none).
    friction : array_like, optional
        Coulomb friction force amplitude F_c(y) = mu_k N(y) [N] at the nodes, >= 0 (None: no friction).
    stiction_ratio : float, optional
        mu_s / mu_k [-], >= 1 (default 1: no stiction peak).
    v_reg : float, optional
        Regularisation velocity of the friction's tanh [m/s], in (0, 1e-3] (default 1e-3).
    v_stribeck : float, optional
        Stribeck velocity v_s [m/s] over which the stiction excess decays, > v_reg (default 0.01).
    winding : Winding, optional
        The coil K_t was computed from [-] (:class:`~magspring.physics.winding.Winding`), kept for the run's
        summary (coil current density and temperature rise); not used by the kernels. :meth:`from_parts` fills
        it, as it fills ``tube`` and ``guide``.
    tube : ConductiveTube, optional
        The conductive parts c_eddy was computed from [-] (:class:`~magspring.physics.eddy.ConductiveTube`).
    guide : Guide, optional
        The guide the friction was computed from [-] (:class:`~magspring.physics.guide.Guide`).
    spring : MagneticSpring, optional
        The spring the parts' tables were computed around [-] (:meth:`from_parts` sets it). A system whose
        magnets differ gets the tables recomputed from the same parts (:meth:`for_spring`): the coil, tube and
        guide stay where they were declared, the magnets changed.

    Raises
    ------
    InputError
        A non-uniform or non-increasing grid, arrays of another length or not finite, K_t <= 0, c_eddy or
        friction < 0, v_reg outside (0, 1e-3], stiction_ratio < 1, or v_stribeck <= v_reg.
    """

    gap: Any
    k_t: Any = None
    c_eddy: Any = None
    friction: Any = None
    stiction_ratio: float = 1.0
    v_reg: float = 1e-3
    v_stribeck: float = 0.01
    winding: Any = None
    tube: Any = None
    guide: Any = None
    spring: Any = None

    def __post_init__(self) -> None:
        g = _table("gap", self.gap, np.size(self.gap), "[m]")
        if g is None or g.size < 2:
            raise InputError(f"gap must be a grid of at least 2 nodes [m], got {self.gap!r}")
        d = np.diff(g)
        dy = float((g[-1] - g[0]) / (g.size - 1))
        if not dy > 0 or np.any(d <= 0):
            raise InputError("gap must increase from node to node [m] (a uniform grid from 0 to the travel L)")
        worst = float(np.max(np.abs(d - dy)))
        if worst > _UNIFORM_RTOL * dy:
            raise InputError(
                f"gap must be a uniform grid: its spacing varies by {worst:.3g} m about {dy:.6g} m; resample the "
                f"tables onto numpy.linspace(0, L, n)"
            )
        object.__setattr__(self, "gap", g)
        object.__setattr__(self, "k_t", _table("k_t", self.k_t, g.size, "[N/A]"))
        object.__setattr__(self, "c_eddy", _table("c_eddy", self.c_eddy, g.size, "[N s/m]"))
        object.__setattr__(self, "friction", _table("friction", self.friction, g.size, "[N]"))
        if self.k_t is not None and not np.any(self.k_t != 0.0):
            raise InputError("k_t is zero at every node: the coil couples to nothing; give K_t(y) [N/A] or k_t=None")
        for name in ("c_eddy", "friction"):
            a = getattr(self, name)
            if a is not None and np.any(a < 0):
                bad = int(np.flatnonzero(a < 0)[0])
                raise InputError(f"{name} must be >= 0 at every node ({name}[{bad}] = {a[bad]}); a negative "
                                 f"value would feed energy into the motion")
        sr = self._real("stiction_ratio", self.stiction_ratio, "[-]")
        if not sr >= 1.0:
            raise InputError(f"stiction_ratio = mu_s / mu_k must be >= 1, got {sr} (1: no stiction peak)")
        vr = check_positive("v_reg", self._real("v_reg", self.v_reg, "[m/s]"), "[m/s]")
        if vr > 1e-3:
            raise InputError(f"v_reg must be <= 1e-3 m/s (issue 17: at most 1 mm/s), got {vr} m/s")
        vs = check_positive("v_stribeck", self._real("v_stribeck", self.v_stribeck, "[m/s]"), "[m/s]")
        if not vs > vr:
            raise InputError(f"v_stribeck ({vs} m/s) must exceed v_reg ({vr} m/s): a regularisation wider than the "
                             f"Stribeck velocity smears the stiction peak out")
        object.__setattr__(self, "stiction_ratio", sr)
        object.__setattr__(self, "v_reg", vr)
        object.__setattr__(self, "v_stribeck", vs)

    @staticmethod
    def _real(name: str, value: Any, unit: str) -> float:
        try:
            x = float(value)
        except (TypeError, ValueError):
            raise InputError(f"{name} must be a number {unit}, got {value!r}") from None
        if not math.isfinite(x):
            raise InputError(f"{name} must be finite {unit}, got {value!r}")
        return x

    # identity of the tables by value (the arrays are read-only), so systems holding equal tables compare and
    # hash equal (the batch packs a system once per distinct value)
    def _key(self) -> tuple:
        arrays = tuple(None if a is None else a.tobytes() for a in (self.gap, self.k_t, self.c_eddy, self.friction))
        return (*arrays, self.stiction_ratio, self.v_reg, self.v_stribeck, self.winding, self.tube, self.guide,
                self.spring)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, DeviceTables) and self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())

    @property
    def step(self) -> float:
        """Node spacing dy [m]."""
        return float((self.gap[-1] - self.gap[0]) / (self.gap.size - 1))

    def check_travel(self, travel: float) -> None:
        """Check that the grid covers the system's travel ``[0, L]``.

        Parameters
        ----------
        travel : float
            Travel L of the system's spring [m].

        Raises
        ------
        InputError
            If the grid starts above 0 or ends below L.
        """
        L = float(travel)
        g0, g1 = float(self.gap[0]), float(self.gap[-1])
        if g0 > _COVER_RTOL * L or g1 < L * (1.0 - _COVER_RTOL):
            raise InputError(f"the device tables' gap grid [{g0:.6g}, {g1:.6g}] m must cover the travel [0, {L:.6g}] "
                             f"m of the system's spring; tabulate on numpy.linspace(0, {L:.6g}, n)")

    def check_coil(self, coil: Any) -> None:
        """Check that a K_t table has a coil to work with (its resistances and inductance).

        Parameters
        ----------
        coil : Coil or None
            The system's coil [-].

        Raises
        ------
        InputError
            If ``k_t`` is tabulated but the system has no :class:`~magspring.Coil`.
        """
        if self.k_t is not None and coil is None:
            raise InputError("device.k_t needs a coil: give coil=Coil(k_t=..., r_coil=..., r_load=...) (its "
                             "resistances and inductance; the table replaces its constant k_t) instead of c_elec")

    def slopes(self, values: np.ndarray) -> np.ndarray:
        """Node derivatives of the shape-preserving cubic Hermite interpolant (Fritsch & Carlson 1980).

        Parameters
        ----------
        values : numpy.ndarray
            A table at the nodes (its unit) [-].

        Returns
        -------
        numpy.ndarray
            d(values)/dy at the nodes [unit/m].
        """
        from scipy.interpolate import PchipInterpolator

        return np.asarray(PchipInterpolator(self.gap, values).derivative()(self.gap), dtype=float)

    def evaluate(self, name: str, y: Any) -> np.ndarray:
        """A table's interpolant at gaps y (the values the kernels use), clamped to the grid.

        Parameters
        ----------
        name : {"k_t", "c_eddy", "friction"}
            Which table [-].
        y : array_like
            Gaps [m].

        Returns
        -------
        numpy.ndarray
            The interpolated values (the table's unit).
        """
        from scipy.interpolate import PchipInterpolator

        a = getattr(self, name) if name in ("k_t", "c_eddy", "friction") else None
        if a is None:
            raise InputError(f"no {name!r} table in these device tables (k_t, c_eddy, friction: the ones given)")
        yy = np.clip(np.asarray(y, dtype=float), self.gap[0], self.gap[-1])
        return np.asarray(PchipInterpolator(self.gap, a)(yy), dtype=float)

    def friction_force(self, y: Any, v: Any) -> np.ndarray:
        """Smoothed friction force ``F_f(y, v)`` on the moving part [N] (module docstring), opposing v.

        Parameters
        ----------
        y : array_like
            Gap [m].
        v : array_like
            Relative velocity [m/s].

        Returns
        -------
        numpy.ndarray
            Friction force [N] (0 without a friction table).
        """
        v = np.asarray(v, dtype=float)
        if self.friction is None:
            return np.zeros(np.broadcast(np.asarray(y, dtype=float), v).shape)
        fc = self.evaluate("friction", y)
        strib = 1.0 + (self.stiction_ratio - 1.0) * np.exp(-((v / self.v_stribeck) ** 2))
        return -fc * strib * np.tanh(v / self.v_reg)

    @classmethod
    def from_parts(cls, spring: Any, *, winding: Any = None, tube: Any = None, guide: Any = None,
                   nodes: int = 129) -> DeviceTables:
        """Tabulate a declared coil, conductive tube and guide over the spring's travel (issue 17).

        ``k_t`` is :meth:`Winding.coupling <magspring.physics.winding.Winding.coupling>` (the moving magnet's
        field through every turn, at the spring's temperature), ``c_eddy`` is
        :meth:`ConductiveTube.damping <magspring.physics.eddy.ConductiveTube.damping>` and ``friction`` is
        :meth:`Guide.friction_force <magspring.physics.guide.Guide.friction_force>` (mu_k times the side load
        from the lateral and tilt stiffness), with the guide's stiction ratio and regularisation velocity. The
        lateral stiffness is infinite at contact for equal radii, so the friction's end nodes take its value at
        0.1 % of the travel from each face; the side load (its tilt stiffness costs ~20 ms per gap) is computed on
        at most 33 nodes and interpolated shape-preserving onto the grid.

        Parameters
        ----------
        spring : MagneticSpring
            The spring the parts sit around [-].
        winding : Winding, optional
            The coil [-] (None: the system coil's constant K_t).
        tube : ConductiveTube, optional
            Conductive parts in the moving magnet's field [-] (None: no eddy damping).
        guide : Guide, optional
            The moving magnet's guide [-] (None: no friction).
        nodes : int, optional
            Grid nodes over ``[0, L]`` [-] (default 129: the interpolants agree with the parts to ~1e-4).

        Returns
        -------
        DeviceTables
        """
        from magspring.physics.spring import MagneticSpring

        if not isinstance(spring, MagneticSpring):
            raise InputError(f"device tables are computed around a MagneticSpring, got {type(spring).__name__}")
        if winding is None and tube is None and guide is None:
            raise InputError("give at least one of winding=, tube=, guide= (the parts to tabulate)")
        n = int(nodes)
        if n < 9:
            raise InputError(f"nodes must be >= 9 over the travel, got {nodes!r}")
        y = np.linspace(0.0, float(spring.travel), n)
        kw = _parts_tables(spring, winding, tube, guide, n)
        return cls(gap=y, winding=winding, tube=tube, guide=guide, spring=spring, **kw)

    def for_spring(self, spring: Any) -> DeviceTables:
        """These tables for a system whose spring is ``spring``: the same tables when they were computed for it
        (or for no spring in particular), else recomputed from the same parts around the new magnets.

        Parameters
        ----------
        spring : MagneticSpring or PolynomialSpring
            The system's spring [-].

        Returns
        -------
        DeviceTables

        Raises
        ------
        InputError
            If the tables were computed around another magnetic spring but hold no parts to recompute them from.
        """
        from magspring.physics.spring import MagneticSpring

        if self.spring is None or not isinstance(spring, MagneticSpring) or spring == self.spring:
            return self
        if self.winding is None and self.tube is None and self.guide is None:
            raise InputError("the device tables were computed for another spring and hold no parts to recompute "
                             "them from; build them with DeviceTables.from_parts(spring, winding=..., guide=...) "
                             "or pass device=None")
        return _rebuilt(self, spring)

    def describe(self) -> dict:
        """Summary of the tables for result metadata (ranges, not the arrays)."""

        def rng(a):
            return None if a is None else [float(np.min(a)), float(np.max(a))]

        return {"nodes": int(self.gap.size), "gap_step_m": self.step, "k_t_range_N_per_A": rng(self.k_t),
                "c_eddy_range_N_s_per_m": rng(self.c_eddy), "friction_range_N": rng(self.friction),
                "stiction_ratio": self.stiction_ratio, "v_reg_m_s": self.v_reg, "v_stribeck_m_s": self.v_stribeck,
                "computed_from": [name for name in ("winding", "tube", "guide") if getattr(self, name) is not None],
                "magnets": (None if self.spring is None else
                            f"{self.spring.grade} at {float(self.spring.temperature):g} C")}


_FRICTION_NODES = 33  # the guide's side load is smooth in y: tabulated on 33 nodes, interpolated (PCHIP) [-]


def _parts_tables(spring: Any, winding: Any, tube: Any, guide: Any, n: int) -> dict[str, Any]:
    """K_t, c_eddy and friction tables of declared parts on ``linspace(0, L, n)`` (:meth:`DeviceTables.from_parts`)."""
    from scipy.interpolate import PchipInterpolator

    y = np.linspace(0.0, float(spring.travel), n)
    kw: dict[str, Any] = {}
    if winding is not None:
        kw["k_t"] = np.asarray(winding.coupling(spring, y), dtype=float)
    if tube is not None:
        kw["c_eddy"] = np.asarray(tube.damping(spring, y), dtype=float)
    if guide is not None:
        # at contact the lateral stiffness of equal-radius magnets is infinite: the end nodes take the value 0.1 %
        # of the travel from the face (the end stops keep the magnet further away); the tilt stiffness costs
        # ~20 ms per gap, so the side load is computed on a coarser grid and interpolated (shape-preserving)
        m = min(n, _FRICTION_NODES)
        yc = np.clip(np.linspace(0.0, y[-1], m), 1e-3 * y[-1], (1.0 - 1e-3) * y[-1])
        f = np.asarray(guide.friction_force(spring, yc), dtype=float)
        kw["friction"] = f if m == n else np.maximum(PchipInterpolator(np.linspace(0.0, y[-1], m), f)(y), 0.0)
        kw["v_reg"] = float(guide.v_reg)
        kw["stiction_ratio"] = float(guide.mu_static / guide.mu_kinetic) if guide.mu_kinetic > 0 else 1.0
    return kw


@lru_cache(maxsize=64)
def _rebuilt(tables: DeviceTables, spring: Any) -> DeviceTables:
    """``tables``' parts around another spring (cached: a sweep over magnets rebuilds each spring once)."""
    return DeviceTables.from_parts(spring, winding=tables.winding, tube=tables.tube, guide=tables.guide,
                                   nodes=int(tables.gap.size))
