"""Turn system dataclasses and excitations into the flat arrays the compiled kernels take.

This is the only place that knows the kernels' parameter layout (``magspring.solve.kernels.P_*``). Each system is
packed once per run; packing computes the static equilibrium (the state is the deviation from it), the force
table and the per-component absolute-tolerance scales.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from magspring.errors import InputError
from magspring.excitation.signals import Combined, Excitation, SampledSignal, Sinusoid, WhiteNoise
from magspring.physics.spring import MagneticSpring
from magspring.solve import kernels as K
from magspring.solve._memo import MISSING, ObjectMemo
from magspring.solve.kernels.forces import coil_step_omega

__all__ = ["PackedExcitation", "PackedSystem", "initial_state", "pack_excitation", "pack_system"]


@dataclass(frozen=True)
class PackedSystem:
    """A system ready for the kernels (internal layout; built by :func:`pack_system`).

    Parameters
    ----------
    model : int
        Kernel model code [-]: ``kernels.MODEL_1DOF`` (paper and physical 1-DOF) or ``kernels.MODEL_2DOF``.
    p : numpy.ndarray
        Flat parameter vector in the kernels' ``P_*`` layout, SI units per entry [-].
    tab : numpy.ndarray
        Tabulated exact pair force, shape (3, n): force [N], dF/du [N/m^0.5] and cumulative integral [J] at the
        nodes of ``u = sqrt(gap)``; a dummy (3, 2) array for the dipole laws; with device tables 6 more rows
        (``kernels.TAB_*``: K_t [N/A], c_eddy [N s/m], friction [N] and their node slopes times the spacing) [-].
    s0 : numpy.ndarray
        Initial state (deviation from the static equilibrium, energy integrals at zero), in the SI unit of each
        component of ``state_names`` [-].
    scales : numpy.ndarray
        Characteristic size of each state component, in its SI unit (travel [m], speed [m/s], energy [J],
        current [A]), for the default absolute tolerances [-].
    state_names : tuple of str
        Name of each state component [-].
    y0 : float
        Static equilibrium gap [m].
    meta : dict, optional
        Model description for the result's metadata [-].
    """

    model: int
    p: np.ndarray
    tab: np.ndarray
    s0: np.ndarray
    scales: np.ndarray  # characteristic size of each state component (for atol)
    state_names: tuple[str, ...]
    y0: float
    meta: dict[str, Any] = field(default_factory=dict)

    @property
    def n(self) -> int:
        """Number of state components [-]."""
        return int(self.s0.size)


@dataclass(frozen=True)
class PackedExcitation:
    """An excitation ready for the kernels (internal layout; built by :func:`pack_excitation`).

    Parameters
    ----------
    ex : numpy.ndarray
        Excitation header in the kernels' ``X_*`` layout (kind, sine amplitude [m/s^2], angular frequency
        [rad/s], phase [rad], first sample time [s], sample interval [s], number of samples) [-].
    exa, exv, exd : numpy.ndarray
        Sampled base acceleration [m/s^2], velocity [m/s] and displacement [m] (length-2 dummies for a pure
        sinusoid).
    kind : str
        ``"sine"``, ``"sampled"`` or ``"combined"`` [-].
    sample_dt : float or None
        Sample interval of the sampled part [s] (None for a pure sinusoid).
    duration_limit : float or None
        End time of the sampled record [s]: a run may not go beyond it (None for a pure sinusoid).
    meta : dict, optional
        Excitation description for the result's metadata [-].
    """

    ex: np.ndarray
    exa: np.ndarray
    exv: np.ndarray
    exd: np.ndarray
    kind: str
    sample_dt: float | None
    duration_limit: float | None
    meta: dict[str, Any] = field(default_factory=dict)


_DUMMY_TAB = np.zeros((3, 2))


def table_with_integral(spring: MagneticSpring) -> tuple[np.ndarray, float]:
    """(3, n) table: force [N], dF/du [N/m^0.5], cumulative Int_0^g F dg' [J]; and the node spacing du."""
    t = spring.table
    f, d, du = t.f, t.dfdu, t.u_step
    n = f.size
    u = np.arange(n) * du
    f0, f1 = f[:-1], f[1:]
    d0, d1 = du * d[:-1], du * d[1:]
    i0 = f0 / 2 + d0 / 12 + f1 / 2 - d1 / 12
    i1 = 0.15 * f0 + d0 / 30 + 0.35 * f1 - d1 / 20
    panel = 2.0 * du * (u[:-1] * i0 + du * i1)
    cum = np.concatenate([[0.0], np.cumsum(panel)])
    return np.ascontiguousarray(np.vstack([f, d, cum])), du


def _force_law_params(p: np.ndarray, spring: MagneticSpring, law: str) -> np.ndarray:
    a = float(spring.radius)
    b = float(spring.fixed_radius or spring.radius)
    h1 = float(spring.thickness)
    h2 = float(spring.fixed_thickness or spring.thickness)
    br1 = float(spring.remanence)
    br2 = float(spring.fixed_remanence or spring.remanence)
    mu0 = float(spring.mu0)
    p[K.P_H1] = h1
    p[K.P_H2] = h2
    if law == "exact":
        tab, du = table_with_integral(spring)
        p[K.P_LAW] = K.LAW_TABLE
        p[K.P_DU] = du
        p[K.P_NTAB] = tab.shape[1]  # the table's own node count, also when a batch pads it or device rows widen it
        return tab
    pref = (br1 / mu0) * (br2 / mu0) * mu0
    if law == "paper":
        p[K.P_LAW] = K.LAW_PAPER
        p[K.P_K] = 0.25 * math.pi * pref * a**4
    else:
        p[K.P_LAW] = K.LAW_DIPOLE
        p[K.P_K] = 0.25 * math.pi * pref * a * a * b * b
    return _DUMMY_TAB


def pack_system(system) -> PackedSystem:
    """Pack a :class:`PaperModel`, :class:`PhysicalModel` or :class:`QuarterCar` for the kernels.

    The packing of a system object is memoised (the systems are frozen dataclasses of frozen parts and read-only
    arrays): a second call with the same object returns a copy of the first packing without recomputing the
    equilibrium, the force table or the device slopes, and replays any warning the packing gave.

    Parameters
    ----------
    system : PaperModel, PhysicalModel or QuarterCar
        The system [-].

    Returns
    -------
    PackedSystem
        The caller's own copy (arrays and metadata may be changed without affecting later packings).
    """
    return _copy(shared_pack(system))


_MEMO_SIZE = 64  # systems remembered (each entry holds its force table, ~150 kB for the exact law with devices)
_PACKS = ObjectMemo(_MEMO_SIZE)  # system -> (its PackedSystem, the warnings its packing gave)
_MEMO = _PACKS.entries


def shared_pack(system, *, stacklevel: int = 3) -> PackedSystem:
    """:func:`pack_system` without the copy: the memo's own PackedSystem, shared by every run of ``system``.

    For the solve layer's internal use only (``simulate``, batches): callers must not modify its arrays or its
    ``meta`` (the kernels copy ``p`` and never write ``tab``; :func:`magspring.solve.assemble.build_result` copies
    the metadata into each result).

    Parameters
    ----------
    system : PaperModel, PhysicalModel or QuarterCar
        The system [-].
    stacklevel : int, optional
        ``stacklevel`` of the packing's warnings, replayed on every call (3: the caller's caller) [-].

    Returns
    -------
    PackedSystem
    """
    hit = _PACKS.lookup(system)
    if hit is not MISSING:
        packed, said = hit
        for message, category in said:
            warnings.warn(message, category, stacklevel=stacklevel)
        return packed
    if not getattr(getattr(type(system), "__dataclass_params__", None), "frozen", False):
        return _pack_uncached(system)  # a mutable object: its packing may change, pack it every time
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        packed = _pack_uncached(system)
    said = tuple((w.message, w.category) for w in caught)
    _PACKS.store(system, (packed, said))  # (not weak-referenceable, e.g. slots: no memo)
    for message, category in said:
        warnings.warn(message, category, stacklevel=stacklevel)
    return packed


def _copy(ps: PackedSystem) -> PackedSystem:
    """An independent copy of a packed system (arrays and nested metadata)."""
    return PackedSystem(model=ps.model, p=ps.p.copy(), tab=ps.tab.copy(), s0=ps.s0.copy(), scales=ps.scales.copy(),
                        state_names=ps.state_names, y0=ps.y0, meta=fresh_meta(ps.meta))


def fresh_meta(meta: dict[str, Any]) -> dict[str, Any]:
    """A copy of a metadata dict whose nested dicts and lists are copies too (JSON-like values; others shared).

    Parameters
    ----------
    meta : dict
        Metadata (``PackedSystem.meta``) [-].

    Returns
    -------
    dict
    """
    return {k: _fresh(v) if type(v) in _NESTED else v for k, v in meta.items()}


_NESTED = frozenset({dict, list, tuple})


def _fresh(v: Any) -> Any:
    t = type(v)
    if t is dict:
        return {k: _fresh(x) if type(x) in _NESTED else x for k, x in v.items()}
    if t is list:
        return [_fresh(x) if type(x) in _NESTED else x for x in v]
    if t is tuple:
        return tuple([_fresh(x) if type(x) in _NESTED else x for x in v])
    return v


def _pack_uncached(system) -> PackedSystem:
    """The packing itself (no memo)."""
    from magspring.dynamics.paper_1dof import PaperModel
    from magspring.dynamics.physical_1dof import PhysicalModel

    if isinstance(system, PaperModel):
        return _pack_paper(system)
    if isinstance(system, PhysicalModel):
        return _pack_physical(system)
    from magspring.dynamics.quarter_car import QuarterCar

    if isinstance(system, QuarterCar):
        return _pack_quarter_car(system)
    raise InputError(
        f"cannot simulate a {type(system).__name__}; give a PaperModel, PhysicalModel or QuarterCar"
    )


def _pack_paper(m) -> PackedSystem:
    p = np.zeros(K.P_SIZE)
    spring = m.effective_spring
    tab = _force_law_params(p, spring, m.force_law)
    y0 = m.equilibrium_gap
    mass = float(m.mass)
    p[K.P_MASS] = mass
    p[K.P_GY] = m.gravity_sign * float(m.g)
    p[K.P_G] = float(m.g)
    p[K.P_L] = float(spring.travel)
    p[K.P_Y0] = y0
    p[K.P_FSIGN] = 1.0  # Eq. 10: a(t) added to y''
    p[K.P_NOTOP] = 1.0 if m.magnets == 2 else 0.0
    z = m.damping.total
    p[K.P_ZETA] = z
    p[K.P_EFRAC] = m.damping.zeta_e / z
    p[K.P_ZM] = m.damping.zeta_m
    p[K.P_ZE] = m.damping.zeta_e
    p[K.P_RULE] = {"stop": K.RULE_STOP, "abs": K.RULE_ABS, "zero": K.RULE_ZERO}[m.radicand_rule]
    if m.magnets == 3:
        k_tan = float(spring.stiffness(y0))
    else:
        from magspring.physics.magnets import magnet_force_gradient

        k_tan = -float(magnet_force_gradient(y0, **spring._kw))
    wn = math.sqrt(k_tan / mass)
    p[K.P_WN] = wn
    # Eq. 9 frozen at equilibrium, or constant tangent damping
    meta = m.describe()
    if m.damping_law == "eq9":
        p[K.P_DLAW] = K.DAMP_EQ9
    else:
        if m.damping_law == "eq9-equilibrium":
            c = m.eq9_damping(y0)
        else:
            c = 2.0 * z * mass * wn
        p[K.P_DLAW] = K.DAMP_CONSTANT
        share = m.damping.zeta_e / z
        p[K.P_CE] = share * c
        p[K.P_CM] = (1.0 - share) * c
        meta["constant_damping_N_s_per_m"] = c
    meta.update({"equilibrium_gap_m": y0, "tangent_natural_frequency_Hz": wn / (2 * math.pi)})
    meta["fastest_frequency_Hz"] = wn / (2 * math.pi)
    return _finish_1dof(p, tab, y0, spring.travel, wn, mass, meta, inductance=False)


def _pack_physical(m) -> PackedSystem:
    p = np.zeros(K.P_SIZE)
    spring = m.spring
    if isinstance(spring, MagneticSpring):
        tab = _force_law_params(p, spring, spring.model)
    else:
        tab = _DUMMY_TAB
        p[K.P_LAW] = K.LAW_POLY
        p[K.P_K1], p[K.P_K2], p[K.P_K3] = spring.k1, spring.k2, spring.k3
    y0 = m.equilibrium_gap
    mass = float(m.mass)
    p[K.P_MASS] = mass
    p[K.P_GY] = -float(m.g)
    p[K.P_G] = float(m.g)
    p[K.P_L] = m.suspension_travel
    p[K.P_Y0] = y0
    p[K.P_FSIGN] = -1.0
    p[K.P_DLAW] = K.DAMP_CONSTANT
    p[K.P_CM] = float(m.c_mech)
    k_tan = m.stiffness
    wn = math.sqrt(k_tan / mass)
    p[K.P_WN] = wn
    cc = 2.0 * math.sqrt(k_tan * mass)
    _pack_transducer(p, m.coil, m.c_elec)
    p[K.P_ZM] = m.c_mech / cc
    p[K.P_ZE] = m.electrical_damping / cc
    _pack_bump(p, m.bump_stop)
    meta = m.describe()
    meta.update({"equilibrium_gap_m": y0, "natural_frequency_Hz": wn / (2 * math.pi),
                 "damping_ratio": m.total_damping / cc})
    # the global RK4 step resolves the modes about the static point; the end stops (engaged only near the ends of
    # the travel) and the stiffening near the magnets are resolved by the kernel's local step control
    meta["fastest_frequency_Hz"] = math.sqrt(k_tan / mass) / (2 * math.pi)
    packed = _finish_1dof(p, tab, y0, m.suspension_travel, wn, mass, meta,
                          inductance=m.coil is not None and m.coil.inductance > 0)
    return _with_coil_rate(_with_device(packed, m.device, mass * float(m.g) * m.suspension_travel), 1.0 / mass)


def _pack_transducer(p: np.ndarray, coil, c_elec) -> None:
    if coil is not None:
        p[K.P_KT] = coil.k_t
        p[K.P_RTOT] = coil.r_coil + coil.r_load
        p[K.P_RLOAD] = coil.r_load
        if coil.inductance > 0:
            p[K.P_IND] = coil.inductance
        else:
            p[K.P_CE] = coil.damping
    else:
        p[K.P_CE] = float(c_elec or 0.0)


def _pack_bump(p: np.ndarray, stop) -> None:
    if stop is not None:
        p[K.P_KB] = stop.stiffness
        p[K.P_CB] = stop.damping
        p[K.P_CLR] = stop.clearance


def _finish_1dof(p, tab, y0, travel, wn, mass, meta, *, inductance: bool) -> PackedSystem:
    names = ["gap_deviation", "velocity", "input_work", "mechanical_energy", "electrical_energy", "bump_energy"]
    L = float(travel)
    e_ref = mass * float(p[K.P_G]) * L
    scales = [L, max(wn, 1.0) * L, e_ref, e_ref, e_ref, e_ref]
    if inductance:
        names.append("coil_current")
        scales.append(max(1.0, p[K.P_KT] * wn * L / max(p[K.P_RTOT], 1e-12)))
    s0 = np.zeros(len(names))
    return PackedSystem(
        model=K.MODEL_1DOF,
        p=p,
        tab=tab,
        s0=s0,
        scales=np.asarray(scales, dtype=float),
        state_names=tuple(names),
        y0=float(y0),
        meta=meta,
    )


def _pack_quarter_car(qc) -> PackedSystem:
    p = np.zeros(K.P_SIZE)
    g = float(qc.g)
    susp = qc.suspension_spring
    if isinstance(susp, MagneticSpring):
        tab = _force_law_params(p, susp, susp.model)
        y0 = susp.equilibrium(qc.sprung_mass, g=g)
        travel = float(susp.travel)
        k_tan = float(susp.stiffness(y0))
    else:  # PolynomialSpring baseline on the same travel
        tab = _DUMMY_TAB
        p[K.P_LAW] = K.LAW_POLY
        p[K.P_K1] = susp.k1
        p[K.P_K2] = susp.k2
        p[K.P_K3] = susp.k3
        y0 = float(qc.static_gap)
        travel = float(qc.travel)
        k_tan = float(susp.k1)
    ms, mu = float(qc.sprung_mass), float(qc.unsprung_mass)
    p[K.P_MASS] = ms
    p[K.P_MU] = mu
    p[K.P_GY] = -g
    p[K.P_G] = g
    p[K.P_L] = travel
    p[K.P_Y0] = y0
    p[K.P_FSIGN] = -1.0
    p[K.P_DLAW] = K.DAMP_CONSTANT
    p[K.P_CM] = float(qc.c_mech)
    _pack_transducer(p, qc.coil, qc.c_elec)
    p[K.P_KTYRE] = float(qc.tyre_stiffness)
    p[K.P_CTYRE] = float(qc.tyre_damping)
    p[K.P_XU0] = (ms + mu) * g / float(qc.tyre_stiffness)
    p[K.P_LIFTOFF] = 1.0 if qc.tyre_liftoff else 0.0
    _pack_bump(p, qc.bump_stop)
    wn = math.sqrt(k_tan / ms)
    p[K.P_WN] = wn
    cc = 2.0 * math.sqrt(k_tan * ms)
    p[K.P_ZM] = qc.c_mech / cc
    p[K.P_ZE] = qc.electrical_damping / cc
    names = ["sprung_deviation", "sprung_velocity", "unsprung_deviation", "unsprung_velocity", "input_work",
             "mechanical_energy", "electrical_energy", "bump_energy", "tyre_energy"]
    e_ref = (ms + mu) * g * travel
    wt = math.sqrt(float(qc.tyre_stiffness) / mu)
    scales = [travel, wn * travel, travel * 0.1, wt * travel * 0.1, e_ref, e_ref, e_ref, e_ref, e_ref]
    inductance = qc.coil is not None and qc.coil.inductance > 0
    if inductance:
        names.append("coil_current")
        scales.append(max(1.0, p[K.P_KT] * wn * travel / max(p[K.P_RTOT], 1e-12)))
    meta = qc.describe()
    meta.update({"equilibrium_gap_m": y0, "natural_frequency_Hz": wn / (2 * math.pi),
                 "damping_ratio": qc.total_damping / cc})
    # modes about the static point (wheel hop, body); the end stops are left to the kernel's local step control
    meta["fastest_frequency_Hz"] = max(
        math.sqrt((k_tan + float(qc.tyre_stiffness)) / mu), math.sqrt(k_tan / ms)
    ) / (2 * math.pi)
    packed = PackedSystem(
        model=K.MODEL_2DOF,
        p=p,
        tab=tab,
        s0=np.zeros(len(names)),
        scales=np.asarray(scales, dtype=float),
        state_names=tuple(names),
        y0=float(y0),
        meta=meta,
    )
    return _with_coil_rate(_with_device(packed, qc.device, e_ref), 1.0 / ms + 1.0 / mu)


def _with_coil_rate(packed: PackedSystem, inv_mass: float) -> PackedSystem:
    """Raise ``fastest_frequency_Hz`` to the coil circuit's step-control frequency
    (:func:`~magspring.solve.kernels.forces.coil_step_omega`, at the largest |K_t| of a K_t(y) table), so that the
    global RK4 step resolves the current's decay R/L from the start instead of leaving it to the local step
    control. ``inv_mass`` [1/kg] is 1/m (1-DOF) or 1/m_s + 1/m_u (quarter car). Without inductance: unchanged."""
    p = packed.p
    if p[K.P_IND] <= 0.0:
        return packed
    kt = abs(float(p[K.P_KT]))
    if p[K.P_DEV] > 0.0 and p[K.P_KTT] > 0.0:
        kt = float(np.max(np.abs(packed.tab[K.TAB_KT, : int(p[K.P_DN])])))
    w = float(coil_step_omega(kt, float(p[K.P_RTOT]), float(p[K.P_IND]), float(inv_mass)))
    meta = dict(packed.meta)
    meta["coil_step_frequency_Hz"] = w / (2 * math.pi)
    meta["fastest_frequency_Hz"] = max(float(meta.get("fastest_frequency_Hz", 0.0)), w / (2 * math.pi))
    return replace(packed, meta=meta)


def _with_device(packed: PackedSystem, device, e_ref: float) -> PackedSystem:
    """Add device tables (:class:`~magspring.physics.device.DeviceTables`) to a packed system: their rows in
    ``tab`` (layout ``TAB_*``: values and node slopes times the spacing), their header in ``p`` and the eddy and
    friction loss states [J] at the end of the state. Without tables the system is returned as it is."""
    if device is None:
        return packed
    p = packed.p.copy()
    tab0 = packed.tab
    n = int(device.gap.size)
    dy = device.step
    width = max(tab0.shape[1], n)
    tab = np.zeros((K.TAB_ROWS_DEVICE, width))
    tab[: tab0.shape[0], : tab0.shape[1]] = tab0
    for row, flag, values in ((K.TAB_KT, K.P_KTT, device.k_t), (K.TAB_CE, K.P_CET, device.c_eddy),
                              (K.TAB_FR, K.P_FRT, device.friction)):
        if values is not None:
            tab[row, :n] = values
            tab[row + 1, :n] = device.slopes(values) * dy
            p[flag] = 1.0
    p[K.P_DEV] = 1.0
    p[K.P_DG0] = float(device.gap[0])
    p[K.P_DDY] = dy
    p[K.P_DIDY] = 1.0 / dy
    p[K.P_DN] = n
    p[K.P_STICK] = device.stiction_ratio
    p[K.P_VREG] = device.v_reg
    p[K.P_VSTR] = device.v_stribeck
    p[K.P_IVREG] = 1.0 / device.v_reg
    p[K.P_IVSTR] = 1.0 / device.v_stribeck
    if p[K.P_RTOT] > 0:
        p[K.P_GTOT] = 1.0 / p[K.P_RTOT]
    ns = packed.n
    p[K.P_SED] = ns
    p[K.P_SFR] = ns + 1
    meta = {**packed.meta, "device": device.describe()}
    if device.friction is not None:
        # the friction's viscous rate while it sticks, s F_c / (v_reg m): the RK4 step control resolves it locally
        meta["friction_rate_at_rest_per_s"] = float(device.stiction_ratio * np.max(device.friction) / device.v_reg
                                                    / p[K.P_MASS])
    return PackedSystem(model=packed.model, p=p, tab=np.ascontiguousarray(tab),
                        s0=np.concatenate([packed.s0, [0.0, 0.0]]),
                        scales=np.concatenate([packed.scales, [e_ref, e_ref]]),
                        state_names=(*packed.state_names, "eddy_energy", "friction_energy"), y0=packed.y0, meta=meta)


def initial_state(sys: PackedSystem, exc: PackedExcitation) -> np.ndarray:
    """Initial state: static equilibrium, riding on the road for the quarter car.

    The 1-DOF models start at rest at their static gap (the base motion enters as an acceleration). The quarter
    car starts in static equilibrium on the road as it is at t = 0: body and wheel displaced by the road
    elevation z_r(0) and moving with its vertical velocity z_r'(0), so that a road which does not start at zero
    (a measured profile with grade) does not hit the car with a step.

    Parameters
    ----------
    sys : PackedSystem
        The packed system [-].
    exc : PackedExcitation
        The packed excitation [-].

    Returns
    -------
    numpy.ndarray
        Initial state in the SI unit of each component of ``sys.state_names``.
    """
    s0 = sys.s0.copy()
    if sys.model == K.MODEL_2DOF:
        _a, v, d = K.excite(0.0, exc.ex, exc.exa, exc.exv, exc.exd)
        s0[K.S2_XS] = s0[K.S2_XU] = d
        s0[K.S2_VS] = s0[K.S2_VU] = v
    return s0


def pack_excitation(excitation: Excitation, duration: float) -> PackedExcitation:
    """Pack an excitation for a run of ``duration`` [s]; synthesises noise records.

    For sampled accelerations without velocity samples the base velocity is the cumulative trapezoidal
    integral of the acceleration from zero (recorded in ``meta``); for displacement-only records velocity and
    acceleration are second-order finite differences.

    Parameters
    ----------
    excitation : Excitation
        Sinusoid, WhiteNoise, SampledSignal or Combined [-].
    duration : float
        Run length [s] (the length of a synthesised noise record).

    Returns
    -------
    PackedExcitation
    """

    ex = np.zeros(K.X_SIZE)
    empty = np.zeros(2)
    if isinstance(excitation, WhiteNoise):
        excitation = excitation.sample(duration)
    if isinstance(excitation, Sinusoid):
        ex[K.X_KIND] = 1
        ex[K.X_AMP] = excitation.accel_amplitude
        ex[K.X_OMEGA] = excitation.omega
        ex[K.X_PHASE] = float(excitation.phase)
        return PackedExcitation(ex, empty, empty, empty, "sine", None, None,
                                {"excitation": "sine", "frequency_Hz": float(excitation.frequency),
                                 "amplitude_m_s2": excitation.accel_amplitude, "phase_rad": float(excitation.phase)})
    sine = None
    if isinstance(excitation, Combined):
        sine = excitation.sine
        sampled = excitation.sampled
    elif isinstance(excitation, SampledSignal):
        sampled = excitation
    else:
        raise InputError(
            f"unsupported excitation {type(excitation).__name__}; use Sinusoid, WhiteNoise, SampledSignal, "
            f"a road at speed (RoadProfile.at_speed) or combine(sine, noise)"
        )
    a, v, d, notes = complete_samples(sampled)
    ex[K.X_KIND] = 2 if sine is None else 3
    ex[K.X_T0] = float(sampled.t0)
    ex[K.X_DT] = float(sampled.dt)
    ex[K.X_N] = a.size
    meta = {"excitation": sampled.name, "sample_interval_s": float(sampled.dt), "samples": int(a.size),
            **{f"signal_{k}": val for k, val in sampled.meta.items()}, **notes}
    if sine is not None:
        ex[K.X_AMP] = sine.accel_amplitude
        ex[K.X_OMEGA] = sine.omega
        ex[K.X_PHASE] = float(sine.phase)
        meta.update({"sine_frequency_Hz": float(sine.frequency), "sine_amplitude_m_s2": sine.accel_amplitude})
    return PackedExcitation(ex, a, v, d, "sampled" if sine is None else "combined", float(sampled.dt),
                            float(sampled.t0) + sampled.duration, meta)


def complete_samples(sig: SampledSignal) -> tuple[np.ndarray, np.ndarray, np.ndarray, dict]:
    """Acceleration, velocity and displacement arrays of a sampled signal, deriving the missing ones."""
    dt = float(sig.dt)
    notes: dict[str, str] = {}
    a, v, d = sig.acceleration, sig.velocity, sig.displacement
    if a is None:
        # displacement only: differentiate (second-order central differences)
        if v is None:
            v = np.gradient(d, dt, edge_order=2)
            notes["velocity_from"] = "central differences of the displacement"
        a = np.gradient(v, dt, edge_order=2)
        notes["acceleration_from"] = "central differences of the velocity"
    if v is None:
        v = np.concatenate([[0.0], np.cumsum(0.5 * (a[1:] + a[:-1]) * dt)])
        notes["base_velocity_from"] = "cumulative trapezoidal integral of the acceleration, starting at 0"
    if d is None:
        d = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * dt)])
        notes["base_displacement_from"] = "cumulative trapezoidal integral of the velocity, starting at 0"
    return (np.ascontiguousarray(a, dtype=float), np.ascontiguousarray(v, dtype=float),
            np.ascontiguousarray(d, dtype=float), notes)
