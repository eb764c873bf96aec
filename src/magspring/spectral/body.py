"""The half and the full car as a :class:`~magspring.spectral.linear.LinearModel`: one input per tyre contact.

The matrices are :func:`magspring.dynamics.body_linear.linear_matrices` (M, C, K about the static point; each
corner's tangent spring, ``c_m + c_e`` and its tyre). With ``q = [body dofs, wheels]`` the state is
``x = [q, q']``, ``A = [[0, I], [-M^-1 K, -M^-1 C]]``, and contact ``i`` pushes its wheel with
``k_t,i z_i + c_t,i z_i'`` (Wong, *Theory of Ground Vehicles*, 4th ed., sec. 7.3). The coil's inductance, the
device tables' eddy damping and friction, end stops and lift-off are left out (as in ``body_linear``).
"""

from __future__ import annotations

import numpy as np

from magspring.errors import InputError
from magspring.spectral.linear import LinearModel

__all__ = ["linearise_body"]


def linearise_body(car, *, damping: float | None = None) -> LinearModel:
    """The linear half or full car with one displacement input per contact (module docstring).

    Parameters
    ----------
    car : HalfCar or FullCar
        [-].
    damping : float, optional
        Extra viscous damping added at every corner [N s/m].

    Returns
    -------
    LinearModel
        Outputs ``heave_acceleration`` [m/s^2], ``pitch_acceleration`` [rad/s^2], (``roll_acceleration``) and per
        corner ``body_acceleration:<c>`` (the body point above it) [m/s^2], ``suspension_travel:<c>`` [m],
        ``relative_velocity:<c>`` [m/s], ``tyre_force:<c>`` [N] and (with tyre damping) ``tyre_deflection_rate:<c>``
        [m/s]; powers
        per corner (``load_power:<c>``, ``electrical_power:<c>``, ``mechanical_power:<c>``, ``tyre_power:<c>``)
        and their totals over the car [W]. Inputs are in ``car.corner_names`` order with ``offsets`` the road
        offsets behind the front axle [m] and ``sides`` the track (0 left, 1 right) [-].
    """
    from magspring.dynamics.body_linear import body_dofs, linear_matrices
    from magspring.dynamics.full_car import FullCar

    extra = 0.0 if damping is None else float(damping)
    if not (np.isfinite(extra) and extra >= 0.0):
        raise InputError(f"damping must be a finite extra damping >= 0 [N s/m], got {damping!r}")
    M, Cm, Km = linear_matrices(car)
    corners = car.corners
    names = tuple(car.corner_names)
    nc, nd = len(corners), M.shape[0]
    nb = nd - nc
    T = np.zeros((nc, nb))
    T[:, 0] = 1.0
    T[:, 1] = car.lever_x
    if isinstance(car, FullCar):
        T[:, 2] = car.lever_y
    if extra > 0.0:
        cs = np.full(nc, extra)
        Cm = Cm.copy()
        Cm[:nb, :nb] += T.T @ np.diag(cs) @ T
        Cm[:nb, nb:] -= T.T * cs
        Cm[nb:, :nb] -= cs[:, None] * T
        Cm[nb:, nb:] += np.diag(cs)
    Minv = np.linalg.inv(M)
    n = 2 * nd
    A = np.zeros((n, n))
    A[:nd, nd:] = np.eye(nd)
    A[nd:, :nd] = -Minv @ Km
    A[nd:, nd:] = -Minv @ Cm
    kt = np.array([float(c.tyre_stiffness) for c in corners])
    ct = np.array([float(c.tyre_damping) for c in corners])
    B = np.zeros((3, n, nc))
    F0 = np.zeros((nd, nc))
    F1 = np.zeros((nd, nc))
    F0[nb:, :] = np.diag(kt)
    F1[nb:, :] = np.diag(ct)
    B[0, nd:, :] = Minv @ F0
    B[1, nd:, :] = Minv @ F1
    dofs = body_dofs(car)
    states = tuple(f"{d}" for d in dofs) + tuple(f"rate:{d}" for d in dofs)
    rows: list[tuple[str, np.ndarray, np.ndarray, np.ndarray, str]] = []  # name, C row, D0 row, D1 row, unit
    zero = np.zeros(nc)
    body_names = ("heave_acceleration", "pitch_acceleration", "roll_acceleration")[:nb]
    body_units = ("m/s^2", "rad/s^2", "rad/s^2")
    for j, nm in enumerate(body_names):
        rows.append((nm, A[nd + j], B[0, nd + j], B[1, nd + j], body_units[j]))
    powers: dict[str, tuple[tuple[str, float], ...]] = {}
    totals: dict[str, list[tuple[str, float]]] = {k: [] for k in ("load_power", "electrical_power",
                                                                  "mechanical_power", "tyre_power")}
    for i, (c, cn) in enumerate(zip(corners, names, strict=True)):
        body_pos = np.zeros(n)
        body_pos[:nb] = T[i]
        wheel = np.zeros(n)
        wheel[nb + i] = 1.0
        body_rate = np.zeros(n)
        body_rate[nd:nd + nb] = T[i]
        wheel_rate = np.zeros(n)
        wheel_rate[nd + nb + i] = 1.0
        acc = T[i] @ A[nd:nd + nb]
        acc_d0 = T[i] @ B[0, nd:nd + nb]
        acc_d1 = T[i] @ B[1, nd:nd + nb]
        e_i = np.eye(nc)[i]
        rows += [
            (f"body_acceleration:{cn}", acc, acc_d0, acc_d1, "m/s^2"),
            (f"suspension_travel:{cn}", body_pos - wheel, zero, zero, "m"),
            (f"relative_velocity:{cn}", body_rate - wheel_rate, zero, zero, "m/s"),
            (f"tyre_force:{cn}", -kt[i] * wheel - ct[i] * wheel_rate, kt[i] * e_i, ct[i] * e_i, "N"),
        ]
        if ct[i] > 0.0:
            rows.append((f"tyre_deflection_rate:{cn}", -wheel_rate, zero, e_i, "m/s"))
        ce = float(c.electrical_damping)
        share = float(c.coil.load_fraction) if c.coil is not None else 1.0
        cm = float(c.c_mech) + extra
        per = {
            "load_power": ((f"relative_velocity:{cn}", ce * share),),
            "electrical_power": ((f"relative_velocity:{cn}", ce),),
            "mechanical_power": ((f"relative_velocity:{cn}", cm),),
            "tyre_power": ((f"tyre_deflection_rate:{cn}", ct[i]),) if ct[i] > 0.0 else (),
        }
        for k, terms in per.items():
            powers[f"{k}:{cn}"] = terms
            totals[k] += list(terms)
    for k, terms in totals.items():
        powers[k] = tuple(terms)
    powers["dissipated_power"] = tuple(totals["electrical_power"] + totals["mechanical_power"] + totals["tyre_power"])
    outputs = tuple(r[0] for r in rows)
    C = np.array([r[1] for r in rows])
    D = np.zeros((3, len(rows), nc))
    D[0] = np.array([r[2] for r in rows])
    D[1] = np.array([r[3] for r in rows])
    sides = tuple(0 if y >= 0.0 else 1 for y in car.lever_y) if isinstance(car, FullCar) else (0,) * nc
    return LinearModel(
        A=A, B=B, C=C, D=D, states=states, inputs=names, outputs=outputs, units={r[0]: r[4] for r in rows},
        powers=powers, offsets=tuple(float(x) for x in car.road_offsets), sides=sides,
        name=f"{type(car).__name__} linearised",
        leaves_out=("the coil's inductance, eddy damping and guide friction of device tables",
                    "end stops, magnet contact and tyre lift-off",
                    "the springs' curvature (tangent stiffness at each static gap)"),
        meta={"corners": names, "dof_masses": {d: float(M[i, i]) for i, d in enumerate(dofs)},
              "input": "road displacement under each tyre [m]",
              "lever_y": tuple(float(y) for y in car.lever_y) if isinstance(car, FullCar) else None},
    )
