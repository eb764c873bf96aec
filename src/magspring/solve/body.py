"""Time-domain simulation of the half car and the full car in the compiled engine: :func:`simulate_body`.

Each corner of a :class:`~magspring.dynamics.full_car.HalfCar` or :class:`~magspring.dynamics.full_car.FullCar` is
packed with the quarter car's own :func:`~magspring.solve.packing.pack_system` and driven by its own road
excitation (:func:`~magspring.solve.packing.pack_excitation`); the compiled kernel
(:mod:`magspring.solve.kernels.body`) evaluates the quarter car's compiled force functions at each body point and
integrates the rigid body's heave, pitch (and roll), the wheels, the coil currents and the energy rates with
fixed-step classic RK4.

Step rule (as :func:`magspring.solve.api._rk4_grid` for the quarter car): ``omega_max h <= 0.25`` with
``omega_max`` the fastest of every corner's ``fastest_frequency_Hz`` (wheel hop with the body held, corner body
mode, coil circuit), the body's heave/pitch/roll modes on the springs' tangent stiffness with the wheels held
(they are slower than wheel hop for any realistic inertia, but they are computed, not assumed), each coil's
circuit rate and each device friction's sticking rate ``lambda / 8`` (``lambda = s F_c / v_reg`` times the
corner's reduced inverse mass) on the body's effective mass at that corner ``1/m_eff = 1/M + s_x^2/I_y +
s_y^2/I_x``; the step divides the road's sample interval. End stops, and the stiffening near the magnets, are
resolved only by this global step: there is no local step subdivision as in the quarter car's RK4.
"""

from __future__ import annotations

import math
import time as _time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from magspring._validate import check_positive
from magspring.errors import InputError
from magspring.excitation.signals import Excitation, Sinusoid
from magspring.result import EnergyLedger
from magspring.solve import kernels as K
from magspring.solve.api import _forcing_frequency, _rk4_grid, _sample_interval, check_run_size
from magspring.solve.jit import announce_compile
from magspring.solve.kernels import body as KB
from magspring.solve.kernels.forces import coil_step_omega
from magspring.solve.packing import pack_excitation, pack_system

__all__ = ["BodyResult", "simulate_bodies", "simulate_body"]

_STATUS = {KB.ST_OK: "ok", KB.ST_CONTACT: "contact", KB.ST_NONFINITE: "nonfinite"}
_MIN_OUTPUT_RATE = 256.0  # as magspring.solve.api.MIN_OUTPUT_RATE [Hz]


@dataclass(frozen=True)
class BodyResult:
    """Outcome of :func:`simulate_body` (SI units; corner arrays have one row per corner in ``corner_names``).

    Attributes
    ----------
    time : numpy.ndarray
        Output times [s].
    heave, pitch, roll : numpy.ndarray
        Body heave of the centre of mass from static, up [m]; pitch, nose up [rad]; roll, left up [rad] (0 for a
        half car).
    heave_acceleration, pitch_acceleration, roll_acceleration : numpy.ndarray
        Their second derivatives [m/s^2], [rad/s^2], [rad/s^2].
    corner_names : tuple of str
        Corner order [-].
    gap, unsprung_displacement, tyre_force : numpy.ndarray
        Shape (n_corners, n_out): suspension gap to the bottom magnet [m], wheel displacement from static [m],
        dynamic tyre force (tyre force minus static load) [N].
    electrical_power, load_power : numpy.ndarray
        Shape (n_corners, n_out): all electrical dissipation [W] and the power into the load resistor [W].
    input_power : numpy.ndarray
        Shape (n_corners, n_out): the road's power into each tyre contact, tyre force x road velocity [W].
    ledger : EnergyLedger
        The whole car's energy balance over the run [J]: every contact's road input, the corners' losses summed,
        the stored-energy change of the whole system (body, wheels, springs, stops, coils, tyres) and the residual.
    corner_ledgers : tuple of dict
        Per corner: road input and each loss over the run [J] (keys ``*_J``); the stored energy is not split.
    status : str
        ``"ok"``, ``"contact"`` (a gap left (0, L): ``event`` names the corner and time) or ``"nonfinite"`` [-].
    message : str
        One line on how the run ended [-].
    event : dict or None
        ``{"corner", "time_s", "side"}`` of a contact (side ``"bottom"`` or ``"top"``) [-].
    summary : dict
        Mean load and electrical power per corner and in total [W], RMS heave [m/s^2], pitch and roll
        [rad/s^2] accelerations, per-corner RMS dynamic tyre load [N] and its ratio to the static load [-].
    meta : dict
        Step [s], output decimation, steps, wall time [s], the step rule's frequencies [Hz] [-].
    """

    time: np.ndarray = field(repr=False)
    heave: np.ndarray = field(repr=False)
    pitch: np.ndarray = field(repr=False)
    roll: np.ndarray = field(repr=False)
    heave_acceleration: np.ndarray = field(repr=False)
    pitch_acceleration: np.ndarray = field(repr=False)
    roll_acceleration: np.ndarray = field(repr=False)
    corner_names: tuple[str, ...]
    gap: np.ndarray = field(repr=False)
    unsprung_displacement: np.ndarray = field(repr=False)
    tyre_force: np.ndarray = field(repr=False)
    electrical_power: np.ndarray = field(repr=False)
    load_power: np.ndarray = field(repr=False)
    input_power: np.ndarray = field(repr=False)
    ledger: EnergyLedger
    corner_ledgers: tuple[dict[str, float], ...]
    status: str
    message: str
    event: dict[str, Any] | None
    summary: dict[str, Any] = field(repr=False)
    meta: dict[str, Any] = field(repr=False)

    def corner(self, name: str) -> int:
        """Row index of a corner in the corner arrays (``gap``, ``tyre_force``...) [-].

        Parameters
        ----------
        name : str
            Corner name, one of ``corner_names`` [-].
        """
        if name not in self.corner_names:
            raise InputError(f"unknown corner {name!r}; this car's corners are {', '.join(self.corner_names)}")
        return self.corner_names.index(name)

    def seat_comfort(self, x: float = 0.0, y: float = 0.0, *, rotational: bool = True, skip: float = 0.0) -> dict:
        """ISO 2631-1 comfort at a seat at ``(x, y)`` from the centre of mass (:func:`magspring.metrics.seat.
        seat_comfort`: W_k on the seat point's vertical acceleration, W_e on roll and pitch, the total value).

        Parameters
        ----------
        x, y : float
            Seat position ahead of and to the left of the centre of mass [m].
        rotational : bool, optional
            Count roll and pitch in the total value [-].
        skip : float, optional
            Initial time left out [s].
        """
        from magspring.metrics.seat import seat_comfort

        return seat_comfort(self.heave_acceleration, self.pitch_acceleration, self.roll_acceleration,
                            1.0 / float(self.meta["output_interval_s"]), x=x, y=y, rotational=rotational, skip=skip)

    def corner_a_w(self, name: str, *, skip: float = 0.0) -> float:
        """ISO 2631-1 W_k-weighted RMS vertical acceleration of the body point above corner ``name`` [m/s^2] (the
        quarter car's ``a_w`` of its sprung mass).

        Parameters
        ----------
        name : str
            Corner name [-].
        skip : float, optional
            Initial time left out [s].
        """
        i = self.corner(name)
        sx, sy = self.meta["lever_x_m"][i], self.meta["lever_y_m"][i]
        return float(self.seat_comfort(sx, sy, rotational=False, skip=skip)["a_w_z_m_s2"])


@dataclass(frozen=True)
class _Packed:
    P: np.ndarray
    TAB: np.ndarray
    EX: np.ndarray
    EXA: np.ndarray
    EXV: np.ndarray
    EXD: np.ndarray
    body: np.ndarray
    sx: np.ndarray
    sy: np.ndarray
    s0: np.ndarray
    systems: tuple
    excitations: tuple


def _check_car(car):
    from magspring.dynamics.full_car import FullCar, HalfCar

    if not isinstance(car, (HalfCar, FullCar)):
        raise InputError(f"simulate_body needs a HalfCar or FullCar (magspring.dynamics.full_car), got "
                         f"{type(car).__name__}; for a single corner use magspring.simulate(quarter_car, ...)")
    return isinstance(car, FullCar)


def _check_excitations(car, excitations) -> tuple[Excitation, ...]:
    names = car.corner_names
    if isinstance(excitations, Excitation) or not isinstance(excitations, Sequence):
        raise InputError(f"excitations must be a sequence of {len(names)} excitations, one per corner in the order "
                         f"{', '.join(names)}; got {type(excitations).__name__} (for the same road under every "
                         f"wheel pass [exc] * {len(names)})")
    exs = tuple(excitations)
    if len(exs) != len(names):
        raise InputError(f"got {len(exs)} excitations for {len(names)} corners; give one per corner in the order "
                         f"{', '.join(names)} (a rear wheel's road is its front wheel's track one wheelbase later: "
                         f"magspring.studies.trip.corner_tracks)")
    for n, e in zip(names, exs, strict=True):
        if not isinstance(e, Excitation):
            raise InputError(f"the excitation of corner {n!r} must be a magspring excitation (a road at speed: "
                             f"RoadProfile.at_speed(...), Sinusoid, SampledSignal), got {type(e).__name__}")
    return exs


def _pack(car, exs, duration: float, full: bool) -> _Packed:
    systems = tuple(pack_system(c) for c in car.corners)
    pexcs = tuple(pack_excitation(e, duration) for e in exs)
    for n, pe in zip(car.corner_names, pexcs, strict=True):
        if pe.duration_limit is not None and duration > pe.duration_limit * (1 + 1e-9) + 1e-12:
            raise InputError(f"the excitation of corner {n!r} covers {pe.duration_limit:.6g} s but a duration of "
                             f"{duration:.6g} s was requested; shorten the run or use a longer record")
    nc = len(systems)
    rows = max(s.tab.shape[0] for s in systems)
    width = max(s.tab.shape[1] for s in systems)
    TAB = np.zeros((nc, rows, width))
    for c, s in enumerate(systems):
        TAB[c, : s.tab.shape[0], : s.tab.shape[1]] = s.tab
    P = np.ascontiguousarray(np.stack([s.p for s in systems]))
    EX = np.ascontiguousarray(np.stack([e.ex for e in pexcs]))
    nmax = max(e.exa.size for e in pexcs)
    EXA, EXV, EXD = (np.zeros((nc, nmax)) for _ in range(3))
    for c, e in enumerate(pexcs):
        EXA[c, : e.exa.size] = e.exa
        EXV[c, : e.exv.size] = e.exv
        EXD[c, : e.exd.size] = e.exd
    body = np.array([car.body_mass, car.pitch_inertia, car.roll_inertia if full else 0.0])
    sx = np.asarray(car.lever_x, dtype=float)
    sy = np.asarray(car.lever_y, dtype=float)
    # start in static equilibrium riding on the road as it is at t = 0 (as magspring.solve.packing.initial_state):
    # wheels at the road's elevation and velocity, the body's (z, theta, phi) the least-squares fit of them
    d0 = np.zeros(nc)
    v0 = np.zeros(nc)
    for c, e in enumerate(pexcs):
        _a, v0[c], d0[c] = K.excite(0.0, e.ex, e.exa, e.exv, e.exd)
    A = np.column_stack([np.ones(nc), sx, sy]) if full else np.column_stack([np.ones(nc), sx])
    q = np.linalg.lstsq(A, d0, rcond=None)[0]
    qd = np.linalg.lstsq(A, v0, rcond=None)[0]
    s0 = np.zeros(KB.NBODY + KB.CS * nc)
    s0[: q.size] = q
    s0[3: 3 + qd.size] = qd
    for c in range(nc):
        b = KB.NBODY + KB.CS * c
        s0[b + KB.C_XU] = d0[c]
        s0[b + KB.C_VU] = v0[c]
    return _Packed(P, np.ascontiguousarray(TAB), EX, EXA, EXV, EXD, body, sx, sy, s0, systems, pexcs)


def _step_frequencies(pk: _Packed) -> dict[str, float]:
    """The step rule's frequencies [Hz] (module docstring)."""
    M, Iy, Ix = (float(x) for x in pk.body)
    P = pk.P
    nc = P.shape[0]
    f_corner = max(float(s.meta.get("fastest_frequency_Hz", 0.0)) for s in pk.systems)
    k = P[:, K.P_WN] ** 2 * P[:, K.P_MASS]  # tangent spring stiffness at the static gap [N/m]
    cols = [np.ones(nc), pk.sx] + ([pk.sy] if Ix > 0 else [])
    G = np.column_stack(cols)
    Kb = G.T @ (k[:, None] * G)
    minv = np.array([1.0 / M, 1.0 / Iy] + ([1.0 / Ix] if Ix > 0 else []))
    Ks = np.sqrt(minv)[:, None] * Kb * np.sqrt(minv)[None, :]
    f_body = float(math.sqrt(max(np.linalg.eigvalsh(Ks).max(), 0.0)) / (2 * math.pi))
    w_extra = 0.0
    for c, s in enumerate(pk.systems):
        p = s.p
        inv_eff = 1.0 / M + pk.sx[c] ** 2 / Iy + (pk.sy[c] ** 2 / Ix if Ix > 0 else 0.0)
        inv = inv_eff + 1.0 / p[K.P_MU]
        if p[K.P_IND] > 0:
            kt = abs(float(p[K.P_KT]))
            if p[K.P_DEV] > 0 and p[K.P_KTT] > 0:
                kt = float(np.max(np.abs(s.tab[K.TAB_KT, : int(p[K.P_DN])])))
            w_extra = max(w_extra, float(coil_step_omega(kt, float(p[K.P_RTOT]), float(p[K.P_IND]), inv)))
        if p[K.P_DEV] > 0 and p[K.P_FRT] > 0:
            fc = float(np.max(np.abs(s.tab[K.TAB_FR, : int(p[K.P_DN])])))
            w_extra = max(w_extra, 0.125 * float(p[K.P_STICK]) * fc / float(p[K.P_VREG]) * inv)
    return {"corner_fastest_Hz": f_corner, "body_modes_max_Hz": f_body,
            "coil_friction_Hz": w_extra / (2 * math.pi),
            "fastest_Hz": max(f_corner, f_body, w_extra / (2 * math.pi))}


def simulate_body(car, excitations, duration: float, *, step: float | None = None,
                  output_rate: float | None = None) -> BodyResult:
    """Simulate a half car or full car, each wheel on its own road, with fixed-step RK4 in the compiled engine.

    Equations: :mod:`magspring.solve.kernels.body` (rigid body heave/pitch/roll on quarter-car corners, small
    angles; Wong, *Theory of Ground Vehicles*, ch. 7; Gillespie, *Fundamentals of Vehicle Dynamics*, ch. 5).

    Parameters
    ----------
    car : HalfCar or FullCar
        The car (:mod:`magspring.dynamics.full_car`) [-].
    excitations : sequence of Excitation
        One road excitation per corner, in ``car.corner_names`` order (a rear wheel's road is its front wheel's
        track one wheelbase later, :func:`magspring.studies.trip.corner_tracks`) [-].
    duration : float
        Simulated time [s], > 0.
    step : float, optional
        RK4 step [s]; default the module docstring's rule (``omega_max h <= 0.25``, dividing the road's sample
        interval). A given step must divide the smallest sample interval.
    output_rate : float, optional
        Rate of the stored samples [Hz]; default the road's sample rate, at least 256 Hz. Rounded to a whole
        number of steps.

    Returns
    -------
    BodyResult

    Raises
    ------
    InputError
        Not a HalfCar/FullCar, not one excitation per corner, a non-positive duration, step or output rate, an
        excitation record shorter than the duration, or a run too large (:func:`magspring.solve.api.check_run_size`).
    """
    full = _check_car(car)
    exs = _check_excitations(car, excitations)
    dur = check_positive("duration", duration, "[s]")
    dts = [d for d in (_sample_interval(e) for e in exs) if d is not None]
    sample_dt = min(dts) if dts else None
    f_exc = max((float(e.frequency) for e in exs if isinstance(e, Sinusoid)), default=0.0)
    f_exc = max(f_exc, max(_forcing_frequency(e) for e in exs))
    pk = _pack(car, exs, dur, full)
    freqs = _step_frequencies(pk)
    if output_rate is None:
        output_rate = max(_MIN_OUTPUT_RATE, 1.0 / sample_dt) if sample_dt else max(_MIN_OUTPUT_RATE, 50.0 * f_exc)
    rate = check_positive("output_rate", output_rate, "[Hz]")
    h, decim = _rk4_grid(step, sample_dt, f_exc, freqs["fastest_Hz"], 1.0 / rate)
    nc = len(car.corner_names)
    nsteps = max(1, math.ceil(dur / h - 1e-9))
    check_run_size(dur, h * decim, "rk4", h=h, n_signals=6 + KB.NCOBS * nc)
    n_out = nsteps // decim + 2
    out_t = np.zeros(n_out)
    out_b = np.zeros((n_out, 3))
    out_a = np.zeros((n_out, 3))
    out_c = np.zeros((n_out, nc, KB.NCOBS))
    s_final = np.zeros_like(pk.s0)
    info = np.zeros(KB.INFO_SIZE)
    args = (pk.P, pk.TAB, pk.EX, pk.EXA, pk.EXV, pk.EXD, pk.body, pk.sx, pk.sy)
    announce_compile([KB.integrate_body])
    t0 = _time.perf_counter()
    KB.integrate_body(*args, pk.s0, float(h), int(nsteps), float(dur), int(decim), out_t, out_b, out_a, out_c,
                      s_final, info, *KB.body_workspace(pk.s0.size, pk.P.shape[0]))
    wall = _time.perf_counter() - t0
    status = _STATUS.get(int(info[0]), "nonfinite")
    t_end = float(info[1])
    n = int(info[4])
    ledger, corner_ledgers = _ledgers(pk, s_final, t_end, car.corner_names)
    event = None
    names = car.corner_names
    if status == "contact":
        event = {"corner": names[int(info[2])], "time_s": float(info[3]),
                 "side": "bottom" if info[5] < 0 else "top"}
        message = (f"stopped at {info[3]:.6g} s: corner {event['corner']!r} reached its {event['side']} magnet "
                   f"(the gap left (0, L)); lower the road class or speed, or give that corner more travel")
    elif status == "nonfinite":
        message = f"stopped at {info[3]:.6g} s: the state became non-finite; give a smaller step"
    else:
        message = f"completed {t_end:.6g} s in {int(info[6])} RK4 steps of {h:.4g} s"
    c = out_c[:n]
    res_kw = dict(time=out_t[:n].copy(), heave=out_b[:n, 0].copy(), pitch=out_b[:n, 1].copy(),
                  roll=out_b[:n, 2].copy(), heave_acceleration=out_a[:n, 0].copy(),
                  pitch_acceleration=out_a[:n, 1].copy(), roll_acceleration=out_a[:n, 2].copy(),
                  corner_names=tuple(names), gap=c[:, :, 0].T.copy(), unsprung_displacement=c[:, :, 1].T.copy(),
                  tyre_force=c[:, :, 2].T.copy(), electrical_power=c[:, :, 3].T.copy(),
                  load_power=c[:, :, 4].T.copy(), input_power=c[:, :, 5].T.copy())
    summary = _summary(pk, res_kw, s_final, t_end, names, ledger)
    meta = {"step_s": h, "output_decimation": decim, "output_interval_s": h * decim, "steps": int(info[6]),
            "wall_s": wall, "step_rule": "omega_max h <= 0.25 (no local subdivision: end stops resolved by h)",
            **{f"step_rule_{k}": v for k, v in freqs.items()},
            "sample_intervals_s": [pe.sample_dt for pe in pk.excitations],
            "dynamic_index": car.dynamic_index, "body_mass_kg": car.body_mass, "a_m": car.a, "b_m": car.b,
            "lever_x_m": [float(v) for v in car.lever_x], "lever_y_m": [float(v) for v in car.lever_y]}
    return BodyResult(**res_kw, ledger=ledger, corner_ledgers=corner_ledgers, status=status, message=message,
                      event=event, summary=summary, meta=meta)


_TERMS = (("input_work_J", KB.C_WIN), ("mechanical_dissipation_J", KB.C_EM), ("electrical_dissipation_J", KB.C_EE),
          ("bump_stop_dissipation_J", KB.C_EB), ("tyre_dissipation_J", KB.C_ET), ("eddy_dissipation_J", KB.C_ED),
          ("friction_dissipation_J", KB.C_EF))


def _ledgers(pk: _Packed, s_final: np.ndarray, t_end: float, names) -> tuple[EnergyLedger, tuple[dict, ...]]:
    args = (pk.P, pk.TAB, pk.EX, pk.EXA, pk.EXV, pk.EXD, pk.body, pk.sx, pk.sy)
    qs = np.zeros((pk.P.shape[0], KB.QS))
    e0 = float(KB.stored_energy_body(0.0, pk.s0, *args, qs))
    e1 = float(KB.stored_energy_body(t_end, s_final, *args, qs))
    corners = []
    tot = {key: 0.0 for key, _ in _TERMS}
    for c, n in enumerate(names):
        b = KB.NBODY + KB.CS * c
        d = {"corner": n}
        for key, off in _TERMS:
            d[key] = float(s_final[b + off] - pk.s0[b + off])
            tot[key] += d[key]
        corners.append(d)
    dev = any(s.p[K.P_DEV] > 0 for s in pk.systems)
    led = EnergyLedger(tot["input_work_J"], tot["mechanical_dissipation_J"], tot["electrical_dissipation_J"],
                       tot["bump_stop_dissipation_J"], tot["tyre_dissipation_J"], e1 - e0, t_end,
                       eddy=tot["eddy_dissipation_J"] if dev else None,
                       friction=tot["friction_dissipation_J"] if dev else None)
    return led, tuple(corners)


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(x)))) if x.size else math.nan


def _summary(pk: _Packed, r: dict, s_final, t_end: float, names, ledger: EnergyLedger) -> dict[str, Any]:
    out: dict[str, Any] = {}
    tp = t_end if t_end > 0 else math.nan
    load_tot = 0.0
    elec_tot = 0.0
    for c, n in enumerate(names):
        p = pk.P[c]
        b = KB.NBODY + KB.CS * c
        ee = float(s_final[b + KB.C_EE] - pk.s0[b + KB.C_EE]) / tp
        frac = float(p[K.P_RLOAD] / p[K.P_RTOT]) if p[K.P_RTOT] > 0 else 1.0
        out[f"mean_electrical_power_W[{n}]"] = ee
        out[f"mean_load_power_W[{n}]"] = ee * frac
        out[f"mean_input_power_W[{n}]"] = float(s_final[b + KB.C_WIN] - pk.s0[b + KB.C_WIN]) / tp
        rms_ft = _rms(r["tyre_force"][c])
        out[f"rms_dynamic_tyre_load_N[{n}]"] = rms_ft
        static = float((p[K.P_MASS] + p[K.P_MU]) * p[K.P_G])
        out[f"tyre_load_ratio_rms[{n}]"] = rms_ft / static
        out[f"max_travel_m[{n}]"] = float(np.max(np.abs(r["gap"][c] - p[K.P_Y0]))) if r["gap"].size else math.nan
        load_tot += ee * frac
        elec_tot += ee
    out["mean_load_power_W"] = load_tot
    out["mean_electrical_power_W"] = elec_tot
    out["mean_input_power_W"] = ledger.input_work / tp
    out["mean_dissipated_power_W"] = ledger.dissipated / tp
    out["rms_heave_acceleration_m_s2"] = _rms(r["heave_acceleration"])
    out["rms_pitch_acceleration_rad_s2"] = _rms(r["pitch_acceleration"])
    out["rms_roll_acceleration_rad_s2"] = _rms(r["roll_acceleration"])
    out["ledger_residual_rel"] = ledger.residual_rel
    out["duration_s"] = t_end
    return out


def simulate_bodies(cases, duration: float, *, workers: int | None = None, **kwargs) -> list[BodyResult]:
    """Run several half or full cars at once, each on its own roads (threads over the compiled kernel, which
    releases the GIL): the batch of :func:`simulate_body` runs, results in input order.

    Parameters
    ----------
    cases : sequence of (car, excitations)
        Each a :func:`simulate_body` car and its per-corner excitations [-].
    duration : float
        Simulated time of every run [s].
    workers : int, optional
        Threads (default the number of CPUs) [-].
    **kwargs
        ``step`` [s] and ``output_rate`` [Hz] of :func:`simulate_body` [-].

    Returns
    -------
    list of BodyResult
    """
    import os
    from concurrent.futures import ThreadPoolExecutor

    items = list(cases)
    if not items:
        raise InputError("cases is empty; give (car, excitations) pairs")
    for k, item in enumerate(items):
        if not (isinstance(item, (tuple, list)) and len(item) == 2):
            raise InputError(f"case {k} must be a (car, excitations) pair, got {type(item).__name__}")
    n = max(1, min(len(items), int(workers or os.cpu_count() or 1)))
    if n == 1:
        return [simulate_body(c, e, duration, **kwargs) for c, e in items]
    with ThreadPoolExecutor(max_workers=n) as pool:
        return list(pool.map(lambda ce: simulate_body(ce[0], ce[1], duration, **kwargs), items))
