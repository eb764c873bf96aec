"""Linear state-space models of every magspring system about its static equilibrium, their modes and FRFs.

A :class:`LinearModel` is ``x' = A x + B(s) u``, ``y = C x + D(s) u`` with the input ``u`` the displacement of each
road contact (the quarter and the body cars) or of the base (the 1-DOF models) [m], and ``B(s) = B0 + s B1 +
s^2 B2`` (``D`` likewise): the tyre damping takes the road's velocity, the 1-DOF models the base's acceleration.
The transfer function from input ``j`` to output ``k`` is ``H(s) = C (s I - A)^-1 B(s) + D(s)`` at ``s = i 2 pi f``;
from the input's velocity it is ``H / s``, from its acceleration ``H / s^2``.

Mean powers are quadratic: each named power is ``sum_k w_k var(y_k)`` over outputs (``c_m`` on the relative
velocity, ``R_L`` on the coil current...), so a power's spectral density is ``sum_k w_k G_yk(f)``.

:func:`linearise` builds the model of a :class:`~magspring.dynamics.physical_1dof.PhysicalModel`,
:class:`~magspring.dynamics.paper_1dof.PaperModel` (Eq. 10 as printed, at its own equilibrium),
:class:`~magspring.dynamics.quarter_car.QuarterCar` and a half or full car
(:mod:`magspring.dynamics.full_car`). The spring is its tangent stiffness ``-dF/dy`` at the static gap (DESIGN.md
section 4), the coil keeps its inductance as a state, device tables give ``K_t(y0)`` and ``c_eddy(y0)``; guide
friction, end stops, contact and tyre lift-off have no linearisation and are left out (listed in
``LinearModel.leaves_out``). :mod:`magspring.spectral.equivalent` replaces the tangent by the equivalent stiffness
and damping under the response's own statistics.

Modes: the eigenvalues ``s`` of ``A``, natural frequency ``|s| / 2 pi`` and damping ratio ``-Re s / |s|`` (real
roots, such as the coil's ``-R/L_c``, are first-order modes with ratio 1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from magspring.errors import InputError

__all__ = ["LinearModel", "linearise", "modal_table"]


@dataclass(frozen=True, kw_only=True, eq=False)
class LinearModel:
    """A linear time-invariant model ``x' = A x + B(s) u``, ``y = C x + D(s) u`` (module docstring).

    Parameters
    ----------
    A : ndarray, shape (n, n)
        State matrix [SI, 1/s and 1/s^2].
    B : ndarray, shape (3, n, m)
        Input matrices of the input's displacement, velocity and acceleration (``B0, B1, B2``) [SI].
    C : ndarray, shape (p, n)
        Output matrix [SI].
    D : ndarray, shape (3, p, m)
        Feed-through of the input's displacement, velocity and acceleration [SI].
    states, inputs, outputs : tuple of str
        Names [-]. Inputs are the contacts' (or the base's) displacements.
    units : dict of str to str
        Unit of each output [-].
    powers : dict of str to tuple of (str, float)
        Each mean power [W] as ``sum w var(output)``: the output's name and its weight (``[N s/m]`` on a velocity,
        ``[ohm]`` on a current) [-].
    offsets : tuple of float, optional
        Each input's delay along the road as a distance behind the first contact [m] (a body car's rear
        wheels); 0 for one contact [m].
    sides : tuple of int, optional
        Each input's track (0 left or the only one, 1 right) [-].
    name : str, optional
        What was linearised [-].
    leaves_out : tuple of str, optional
        What the linear model does not contain [-].
    meta : dict, optional
        The linearisation point (static gap, tangent stiffness, damping) [SI].
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    units: dict[str, str]
    powers: dict[str, tuple[tuple[str, float], ...]]
    offsets: tuple[float, ...] = (0.0,)
    sides: tuple[int, ...] = (0,)
    name: str = ""
    leaves_out: tuple[str, ...] = ()
    meta: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        n, m, p = len(self.states), len(self.inputs), len(self.outputs)
        shapes = {"A": (n, n), "B": (3, n, m), "C": (p, n), "D": (3, p, m)}
        for key, shape in shapes.items():
            arr = np.asarray(getattr(self, key), dtype=float)
            if arr.shape != shape:
                raise InputError(f"LinearModel.{key} must have shape {shape} for {n} states, {m} inputs and "
                                 f"{p} outputs, got {arr.shape}")
            if not np.all(np.isfinite(arr)):
                raise InputError(f"LinearModel.{key} has non-finite entries; check the linearisation point")
            arr.setflags(write=False)
            object.__setattr__(self, key, arr)
        for pname, terms in self.powers.items():
            for out, _w in terms:
                if out not in self.outputs:
                    raise InputError(f"power {pname!r} uses output {out!r}, not one of {self.outputs}")
        if len(self.offsets) != m or len(self.sides) != m:
            raise InputError(f"offsets and sides need one entry per input ({m}), got {len(self.offsets)} and "
                             f"{len(self.sides)}")

    # -- transfer functions ----------------------------------------------------------------------------------
    def output_index(self, name: str) -> int:
        """Index of output ``name`` [-].

        Parameters
        ----------
        name : str
            Output name (one of :attr:`outputs`) [-].
        """
        if name not in self.outputs:
            import difflib

            close = difflib.get_close_matches(str(name), self.outputs, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise InputError(f"unknown output {name!r} of {self.name or 'this model'}{hint}; valid: "
                             f"{', '.join(self.outputs)}")
        return self.outputs.index(name)

    def frf(self, f: Any, *, input: str = "displacement") -> np.ndarray:
        """Frequency response of every output to every input, ``H(i 2 pi f)`` (module docstring).

        Parameters
        ----------
        f : array_like
            Frequencies [Hz], > 0 where ``input`` is a velocity or an acceleration.
        input : {"displacement", "velocity", "acceleration"}, optional
            The input's quantity [-]: per metre of road (base) displacement, per m/s of its velocity or per m/s^2
            of its acceleration.

        Returns
        -------
        ndarray, complex, shape (len(f), p, m)
            Output per unit input [output unit per m, m/s or m/s^2].
        """
        from magspring._validate import check_choice

        check_choice("input", input, ("displacement", "velocity", "acceleration"))
        ff = np.atleast_1d(np.asarray(f, dtype=float))
        if ff.ndim != 1 or not np.all(np.isfinite(ff)) or np.any(ff < 0.0):
            raise InputError("f must be a 1-D array of finite frequencies >= 0 [Hz]")
        if input != "displacement" and np.any(ff == 0.0):
            raise InputError(f"f = 0 has no response per unit {input}; give frequencies > 0 [Hz]")
        s = 2j * np.pi * ff
        n = self.A.shape[0]
        Bs = self.B[0][None] + s[:, None, None] * self.B[1][None] + (s * s)[:, None, None] * self.B[2][None]
        Ds = self.D[0][None] + s[:, None, None] * self.D[1][None] + (s * s)[:, None, None] * self.D[2][None]
        X = np.linalg.solve(s[:, None, None] * np.eye(n)[None] - self.A[None], Bs)
        H = np.einsum("pn,fnm->fpm", self.C, X) + Ds
        if input == "velocity":
            H = H / s[:, None, None]
        elif input == "acceleration":
            H = H / (s * s)[:, None, None]
        return H

    def power_gain(self, f: Any, power: str, *, input: str = "velocity") -> np.ndarray:
        """Spectral density of a mean power per unit one-sided PSD of one input, ``sum_k w_k |H_k(f)|^2``
        (the powers' quadratic form, :attr:`powers`): the load power's "transfer function".

        Parameters
        ----------
        f : array_like
            Frequencies [Hz].
        power : str
            A name of :attr:`powers` (``"load_power"``, ``"dissipated_power"``...) [-].
        input : {"displacement", "velocity", "acceleration"}, optional
            The input's quantity whose PSD it multiplies [-].

        Returns
        -------
        ndarray, shape (len(f), m)
            Per input: W per unit PSD, e.g. [W / ((m/s)^2/Hz)] per Hz for a velocity input.
        """
        if power not in self.powers:
            raise InputError(f"unknown power {power!r}; valid: {', '.join(self.powers)}")
        H = self.frf(f, input=input)
        out = np.zeros((H.shape[0], H.shape[2]))
        for name, w in self.powers[power]:
            out += w * np.abs(H[:, self.outputs.index(name), :]) ** 2
        return out

    def modes(self) -> list[dict[str, Any]]:
        """Modes: the eigenvalues of :attr:`A` by rising natural frequency (module docstring).

        Returns
        -------
        list of dict
            ``frequency_Hz`` (``|s| / 2 pi``), ``damped_frequency_Hz`` (``|Im s| / 2 pi``), ``damping_ratio``
            [-] (1 for a real root), ``eigenvalue`` [1/s] and ``dominant`` (the state with the largest share of
            the eigenvector) [-], one per complex pair or real root.
        """
        lam, vec = np.linalg.eig(self.A)
        out = []
        done = np.zeros(lam.size, bool)
        for j in np.argsort(np.abs(lam)):
            if done[j]:
                continue
            done[j] = True
            if abs(lam[j].imag) > 1e-12 * max(abs(lam[j]), 1.0):
                partner = [k for k in range(lam.size) if not done[k] and abs(lam[k] - np.conj(lam[j])) <=
                           1e-8 * abs(lam[j])]
                if partner:
                    done[partner[0]] = True
            s = lam[j]
            mag = abs(s)
            dominant = self._dominant(vec[:, j], real=abs(s.imag) <= 1e-12 * max(mag, 1.0))
            out.append({
                "frequency_Hz": float(mag / (2 * math.pi)),
                "damped_frequency_Hz": float(abs(s.imag) / (2 * math.pi)),
                "damping_ratio": float(-s.real / mag) if mag > 0 else math.nan,
                "eigenvalue": complex(s),
                "dominant": dominant,
            })
        return out

    def _dominant(self, v: np.ndarray, *, real: bool) -> str:
        """The coordinate with the largest share of a mode's kinetic energy ``m |v_i|^2`` (``meta['dof_masses']``,
        state name to mass or inertia); a real root of a model with a coil is the coil's first-order mode."""
        if real and "coil_current" in self.states:
            return "coil_current"
        masses = self.meta.get("dof_masses")
        if not masses:
            return self.states[int(np.argmax(np.abs(v)))]
        names = list(masses)
        share = np.array([masses[k] * abs(v[self.states.index(k)]) ** 2 for k in names])
        return names[int(np.argmax(share))]

    def stable(self) -> bool:
        """True when every eigenvalue of :attr:`A` has a negative real part [-]."""
        return bool(np.all(np.linalg.eigvals(self.A).real < 0.0))


def modal_table(model: LinearModel):
    """The modes of ``model`` as a table (:meth:`LinearModel.modes`) [-].

    Parameters
    ----------
    model : LinearModel
        [-].

    Returns
    -------
    pandas.DataFrame
        One row per mode: natural and damped frequency [Hz], damping ratio [-], dominant state [-].
    """
    import pandas as pd

    rows = [{k: v for k, v in m.items() if k != "eigenvalue"} for m in model.modes()]
    return pd.DataFrame(rows, columns=["frequency_Hz", "damped_frequency_Hz", "damping_ratio", "dominant"])


# -- builders ---------------------------------------------------------------------------------------------------
def _transducer(model, y0: float) -> dict[str, float]:
    """Linear transducer of a 1-DOF model or a quarter car at the gap ``y0`` [SI]: coupling, resistances,
    inductance, mechanical and eddy damping."""
    coil = getattr(model, "coil", None)
    dev = getattr(model, "device", None)
    out = {"c_mech": float(model.c_mech), "c_eddy": 0.0, "k_t": 0.0, "r": 0.0, "r_load": 0.0, "l": 0.0,
           "c_elec": 0.0, "load_fraction": 0.0}
    if dev is not None and dev.c_eddy is not None:
        out["c_eddy"] = float(dev.evaluate("c_eddy", y0))
    if coil is not None:
        kt = float(dev.evaluate("k_t", y0)) if dev is not None and dev.k_t is not None else float(coil.k_t)
        out.update(k_t=kt, r=float(coil.r_coil + coil.r_load), r_load=float(coil.r_load),
                   l=float(coil.inductance), load_fraction=float(coil.load_fraction))
    else:
        out["c_elec"] = float(model.c_elec or 0.0)
        out["load_fraction"] = 1.0
    return out


def _leaves_out(model, *, tyre: bool) -> tuple[str, ...]:
    items = ["end stops and magnet contact (no linearisation)"]
    dev = getattr(model, "device", None)
    if dev is not None and dev.friction is not None:
        items.append("guide friction (a Coulomb force has no tangent at rest; "
                     "magspring.spectral.equivalent gives its equivalent damping)")
    if tyre and getattr(model, "tyre_liftoff", False):
        items.append("tyre lift-off (the linear tyre pulls)")
    items.append("the spring's curvature: the tangent stiffness at the static gap holds for small motion "
                 "(magspring.spectral.equivalent for rough roads)")
    return tuple(items)


def _spring_point(model) -> tuple[float, float]:
    """Static gap [m] and tangent stiffness [N/m] of a 1-DOF model or a quarter car."""
    from magspring.dynamics.paper_1dof import PaperModel

    if isinstance(model, PaperModel):
        y0 = float(model.equilibrium_gap)
        spring = model.effective_spring
        if model.magnets == 3:
            return y0, float(spring.stiffness(y0))
        from magspring.physics.magnets import magnet_force_gradient

        return y0, -float(magnet_force_gradient(y0, **spring._kw))
    y0 = float(model.equilibrium_gap)
    if hasattr(model, "suspension_stiffness"):
        return y0, float(model.suspension_stiffness)
    return y0, float(model.stiffness)


def _paper_damping(model, y0: float, k: float) -> tuple[float, float]:
    """The paper model's damping coefficient at its equilibrium [N s/m] and the electrical share of it [-]
    (Eq. 9 frozen at the static gap, as the trajectory's law linearises; or the tangent law)."""
    z = model.damping.total
    share = model.damping.zeta_e / z if z > 0 else 0.0
    if model.damping_law == "tangent":
        return 2.0 * z * math.sqrt(k * float(model.mass)), share
    return model.eq9_damping(y0), share


def linearise(system, *, stiffness: float | None = None, damping: float | None = None,
              gap: float | None = None, coupling: float | None = None, eddy: float | None = None) -> LinearModel:
    """The linear model of ``system`` about its static equilibrium (module docstring).

    Parameters
    ----------
    system : PhysicalModel, PaperModel, QuarterCar, HalfCar or FullCar
        [-].
    stiffness : float, optional
        Spring stiffness to use in place of the tangent at the static gap [N/m] (1-DOF and quarter car; the
        equivalent linearisation passes its own).
    damping : float, optional
        Extra viscous damping between the masses [N s/m] (an equivalent damping of friction), added to
        ``c_m`` [N s/m].
    gap : float, optional
        Gap at which ``K_t(y)`` and ``c_eddy(y)`` of device tables are read [m] (default the static gap).
    coupling : float, optional
        Coil coupling ``K_t`` to use in place of the table's (or the coil's) value [N/A] (with a coil only).
    eddy : float, optional
        Eddy damping to use in place of ``c_eddy(gap)`` [N s/m].

    Returns
    -------
    LinearModel
        Inputs: the road contacts' displacements (cars) or the base displacement (1-DOF) [m]. Outputs of a
        quarter car: ``body_acceleration`` (absolute) [m/s^2], ``wheel_acceleration`` [m/s^2],
        ``suspension_travel`` (gap minus static gap) [m], ``relative_velocity`` [m/s], ``tyre_force``
        (dynamic) [N], with tyre damping ``tyre_deflection_rate`` [m/s] and with a coil ``coil_current`` [A]; powers
        ``load_power``, ``electrical_power``, ``mechanical_power`` (``c_m`` and eddy), ``tyre_power`` and
        ``dissipated_power`` (their sum) [W]. A 1-DOF model has ``body_acceleration`` (absolute ``y'' + u''``),
        ``relative_acceleration``, ``gap`` (deviation) [m], ``relative_velocity`` and the powers. A body car:
        see :func:`magspring.spectral.body.linearise_body`.

    Raises
    ------
    InputError
        If the system is not one of these, or its tangent stiffness is not positive (no stable static point).
    """
    from magspring.dynamics.full_car import FullCar, HalfCar
    from magspring.dynamics.paper_1dof import PaperModel
    from magspring.dynamics.physical_1dof import PhysicalModel
    from magspring.dynamics.quarter_car import QuarterCar

    if isinstance(system, (HalfCar, FullCar)):
        if stiffness is not None or gap is not None or coupling is not None or eddy is not None:
            raise InputError("stiffness= and gap= apply to a 1-DOF model or a quarter car; linearise each corner "
                             "of a body car through its QuarterCar")
        from magspring.spectral.body import linearise_body

        return linearise_body(system, damping=damping)
    if not isinstance(system, (PhysicalModel, PaperModel, QuarterCar)):
        raise InputError(f"cannot linearise a {type(system).__name__}: give a PhysicalModel, PaperModel, QuarterCar, "
                         f"HalfCar or FullCar")
    y0, k = _spring_point(system)
    if stiffness is not None:
        k = float(stiffness)
    if not (math.isfinite(k) and k > 0.0):
        raise InputError(f"the spring's stiffness at the static gap is {k:.6g} N/m: there is no stable static point "
                         f"to linearise about; change the spring or the load")
    extra = 0.0 if damping is None else float(damping)
    if not (math.isfinite(extra) and extra >= 0.0):
        raise InputError(f"damping must be a finite extra damping >= 0 [N s/m], got {damping!r}")
    yd = y0 if gap is None else float(gap)
    over = {}
    for key, val, unit in (("k_t", coupling, "[N/A]"), ("c_eddy", eddy, "[N s/m]")):
        if val is not None:
            v = float(val)
            if not (math.isfinite(v) and v >= 0.0):
                raise InputError(f"{'coupling' if key == 'k_t' else 'eddy'} must be finite and >= 0 {unit}, "
                                 f"got {val!r}")
            over[key] = v
    if "k_t" in over and getattr(system, "coil", None) is None:
        raise InputError("coupling= needs a coil: this system has none (its electrical damping is c_elec)")
    if isinstance(system, QuarterCar):
        return _quarter_car(system, y0, k, extra, yd, over)
    return _one_dof(system, y0, k, extra, yd, over)


def _one_dof(model, y0: float, k: float, extra: float, yd: float, over: dict) -> LinearModel:
    """1-DOF relative motion ``m y'' = -k y - c y' - K_t i - m u''`` (physical_1dof; the paper's Eq. 10 with its
    forcing ``a = -u''``)."""
    from magspring.dynamics.paper_1dof import PaperModel

    m = float(model.mass)
    if isinstance(model, PaperModel):
        c, share = _paper_damping(model, y0, k)
        tr = {"c_mech": (1.0 - share) * c + extra, "c_eddy": 0.0, "k_t": 0.0, "r": 0.0, "r_load": 0.0, "l": 0.0,
              "c_elec": share * c, "load_fraction": 1.0}
        leaves = ("Eq. (9)'s damping along the trajectory (frozen at the static gap)",
                  "the spring's curvature (tangent stiffness at the paper model's own equilibrium)")
        name = "PaperModel (Eq. 10) linearised"
    else:
        tr = _transducer(model, yd)
        tr.update(over)
        tr["c_mech"] += extra
        leaves = _leaves_out(model, tyre=False)
        name = "PhysicalModel linearised"
    coil = tr["l"] > 0.0
    cv = tr["c_mech"] + tr["c_eddy"] + tr["c_elec"] + (0.0 if coil or tr["r"] == 0 else tr["k_t"] ** 2 / tr["r"])
    states = ("gap", "relative_velocity") + (("coil_current",) if coil else ())
    n = len(states)
    A = np.zeros((n, n))
    A[0, 1] = 1.0
    A[1, 0] = -k / m
    A[1, 1] = -cv / m
    B = np.zeros((3, n, 1))
    B[2, 1, 0] = -1.0
    if coil:
        A[1, 2] = -tr["k_t"] / m
        A[2, 1] = tr["k_t"] / tr["l"]
        A[2, 2] = -tr["r"] / tr["l"]
    outputs = ["body_acceleration", "relative_acceleration", "gap", "relative_velocity"]
    C = [A[1] * 1.0, A[1] * 1.0, np.eye(n)[0], np.eye(n)[1]]
    D = np.zeros((3, 4, 1))
    D[2, 1, 0] = -1.0  # relative y'' has the base's -u''; absolute y'' + u'' has none
    units = {"body_acceleration": "m/s^2", "relative_acceleration": "m/s^2", "gap": "m", "relative_velocity": "m/s"}
    powers = _power_terms(tr)
    if tr["k_t"] > 0.0:
        outputs.append("coil_current")
        units["coil_current"] = "A"
        C.append(np.eye(n)[2] if coil else np.eye(n)[1] * tr["k_t"] / tr["r"])
        D = np.concatenate([D, np.zeros((3, 1, 1))], axis=1)
    meta = {"static_gap_m": y0, "stiffness_N_per_m": k, "damping_N_s_per_m": cv, "mass_kg": m,
            "dof_masses": {"gap": m},
            "input": "base displacement u [m] (the paper model's forcing a(t) is -u'')"}
    return LinearModel(A=A, B=B, C=np.array(C), D=D, states=states, inputs=("base",), outputs=tuple(outputs),
                       units=units, powers=powers, name=name, leaves_out=leaves, meta=meta)


def _power_terms(tr: dict[str, float]) -> dict[str, tuple[tuple[str, float], ...]]:
    """Quadratic power terms of a transducer [W per unit variance]: with a coil ``R i^2`` on the current output,
    without one ``c_e v^2`` on the relative velocity; ``c_m`` and the eddy damping on the relative velocity."""
    cm = tr["c_mech"] + tr["c_eddy"]
    if tr["k_t"] > 0.0:
        elec = (("coil_current", tr["r"]),)
        load = (("coil_current", tr["r_load"]),)
    else:
        elec = (("relative_velocity", tr["c_elec"]),)
        load = (("relative_velocity", tr["c_elec"] * tr["load_fraction"]),)
    mech = (("relative_velocity", cm),)
    return {"load_power": load, "electrical_power": elec, "mechanical_power": mech, "dissipated_power": elec + mech}


def _quarter_car(qc, y0: float, k: float, extra: float, yd: float, over: dict) -> LinearModel:
    """Quarter car (quarter_car module equations) about its static point, states ``x_s, x_u, v_s, v_u (, i)``."""
    tr = _transducer(qc, yd)
    tr.update(over)
    tr["c_mech"] += extra
    coil = tr["l"] > 0.0
    ms, mu = float(qc.sprung_mass), float(qc.unsprung_mass)
    kt, ct = float(qc.tyre_stiffness), float(qc.tyre_damping)
    cv = tr["c_mech"] + tr["c_eddy"] + tr["c_elec"] + (0.0 if coil or tr["r"] == 0 else tr["k_t"] ** 2 / tr["r"])
    states = ("body_displacement", "wheel_displacement", "body_velocity", "wheel_velocity") + \
        (("coil_current",) if coil else ())
    n = len(states)
    A = np.zeros((n, n))
    A[0, 2] = A[1, 3] = 1.0
    # m_s x_s'' = -k (x_s - x_u) - c (v_s - v_u) - K_t i
    A[2, :4] = np.array([-k, k, -cv, cv]) / ms
    A[3, :4] = np.array([k, -k - kt, cv, -cv - ct]) / mu
    B = np.zeros((3, n, 1))
    B[0, 3, 0] = kt / mu
    B[1, 3, 0] = ct / mu
    if coil:
        A[2, 4] = -tr["k_t"] / ms
        A[3, 4] = tr["k_t"] / mu
        A[4, 2], A[4, 3] = tr["k_t"] / tr["l"], -tr["k_t"] / tr["l"]
        A[4, 4] = -tr["r"] / tr["l"]
    e = np.eye(n)
    rows = {
        "body_acceleration": (A[2], (0.0, 0.0)),
        "wheel_acceleration": (A[3], (kt / mu, ct / mu)),
        "suspension_travel": (e[0] - e[1], (0.0, 0.0)),
        "relative_velocity": (e[2] - e[3], (0.0, 0.0)),
        "tyre_force": (-kt * e[1] - ct * e[3], (kt, ct)),
    }
    if ct > 0.0:  # the road's own velocity, white on a w = 2 road: an output only where a tyre damper works on it
        rows["tyre_deflection_rate"] = (-e[3], (0.0, 1.0))
    units = {"body_acceleration": "m/s^2", "wheel_acceleration": "m/s^2", "suspension_travel": "m",
             "relative_velocity": "m/s", "tyre_force": "N", "tyre_deflection_rate": "m/s"}
    powers = _power_terms(tr)
    if tr["k_t"] > 0.0:
        rows["coil_current"] = (e[4] if coil else (e[2] - e[3]) * tr["k_t"] / tr["r"], (0.0, 0.0))
        units["coil_current"] = "A"
    powers["tyre_power"] = (("tyre_deflection_rate", ct),) if ct > 0.0 else ()
    powers["dissipated_power"] = powers["dissipated_power"] + powers["tyre_power"]
    outputs = tuple(rows)
    C = np.array([rows[o][0] for o in outputs])
    D = np.zeros((3, len(outputs), 1))
    for i, o in enumerate(outputs):
        D[0, i, 0], D[1, i, 0] = rows[o][1]
    meta = {"static_gap_m": y0, "stiffness_N_per_m": k, "damping_N_s_per_m": cv, "sprung_mass_kg": ms,
            "unsprung_mass_kg": mu, "dof_masses": {"body_displacement": ms, "wheel_displacement": mu},
            "tyre_stiffness_N_per_m": kt, "tyre_damping_N_s_per_m": ct,
            "coupling_N_per_A": tr["k_t"], "input": "road displacement under the tyre z_r [m]"}
    return LinearModel(A=A, B=B, C=C, D=D, states=states, inputs=("road",), outputs=outputs,
                       units={o: units[o] for o in outputs},
                       powers=powers, name="QuarterCar linearised", leaves_out=_leaves_out(qc, tyre=True), meta=meta)
