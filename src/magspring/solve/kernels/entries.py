"""Specialised entry points: one compiled kernel per (integrator, model), each compiled only when a run needs it.

The generic entries of :mod:`.drivers` (``integrate_dp54``, ``integrate_rk4``) serve every model: the model is a
runtime value, so their first call compiles the 1-DOF and the 2-DOF right-hand sides, observables and step
controls together. The entries here are the same functions specialised at compile time: a point integrator
(:func:`~.integrators._dp54_point`, :func:`~.integrators._rk4_point`) is re-bound, name by name, to the model's own
right-hand side, observables and step control (``rhs``/``rhs_hot`` -> :func:`~.rhs.rhs_1dof` or
:func:`~.rhs.rhs_2dof`, ``observe`` -> :func:`~.observe.observe_1dof` / :func:`~.observe.observe_2dof`,
``local_omega`` -> :func:`~.integrators.local_omega_1dof` / ``_2dof``, and ``_record`` -> a ``_record`` bound to
that ``observe``), so the other model's code is never typed nor compiled. The bodies are the generic ones, token for
token: the arithmetic is the same, and a specialised entry gives bit-for-bit the generic entry's results (tested,
tests/test_kernel_entries.py).

How the binding works (:func:`specialise`): a new Python function is made from the generic one's code object with
a copy of its module's globals in which the bound names are replaced, under its own name (e.g.
``_dp54_point_1dof``). It is a plain module-level function (no closure) defined in the generic function's source
file, so numba caches it there under its own name (``integrators._dp54_point_1dof-<line>.py311.nbi``) and the
package's digest (:func:`magspring.solve.kernels._drop_stale_cache`) covers it with every other kernel file.

Adding an integrator: a point integrator with ``_dp54_point``'s argument convention (``model`` first, then ``p, tab,
ex, exa, exv, exd, s0, t_end, rtol, atol, max_step, dt_out, settle, store, out_t, out_obs, acc, info, s_final,
s_settle, bat, filt, sel, max_steps, ws``) that reaches the model only through the names of :data:`MODEL_BINDINGS`
(``rhs``, ``rhs_hot``, ``_record``, ``local_omega``, ``observe``; other names such as ``_event_value`` stay
generic) becomes one more pair of entries with ``register_point("dop853", _dop853_point)``: the batch loop is the
DP5(4) driver's (:func:`~.drivers.integrate_dp54`) with its point integrator re-bound.
"""

from __future__ import annotations

import types
from collections.abc import Callable

from magspring.solve.kernels import drivers, integrators, observe, output, rhs
from magspring.solve.kernels.layout import MODEL_1DOF, MODEL_2DOF

__all__ = ["ENTRIES", "MODEL_BINDINGS", "MODEL_NAMES", "entry", "register_point", "specialise"]

MODEL_NAMES = {MODEL_1DOF: "1dof", MODEL_2DOF: "2dof"}
"""Suffix of each model's specialised kernels [-]."""


def specialise(kernel, name: str, bind: dict[str, Callable]):
    """A copy of the numba kernel ``kernel`` under the name ``name`` whose globals ``bind`` are replaced.

    Parameters
    ----------
    kernel : numba.core.registry.CPUDispatcher
        The generic kernel (an ``@njit`` function) [-].
    name : str
        Name (and qualified name) of the copy [-]; numba caches it under this name beside the generic one.
    bind : dict
        Global name -> replacement (another kernel with the same signature) [-]; names the kernel does not use
        are ignored.

    Returns
    -------
    numba.core.registry.CPUDispatcher
        Compiled lazily, with the generic kernel's options (``cache``, ``nogil``, ``_nrt``, ``forceinline``).
    """
    from numba import njit

    f = kernel.py_func
    g = dict(f.__globals__)
    g.update({k: v for k, v in bind.items() if k in f.__code__.co_names})
    code = f.__code__.replace(co_name=name)
    if hasattr(code, "co_qualname"):  # Python >= 3.11
        code = code.replace(co_qualname=name)
    fn = types.FunctionType(code, g, name, f.__defaults__, f.__closure__)
    fn.__qualname__ = name
    fn.__doc__ = f.__doc__
    opts = {k: v for k, v in kernel.targetoptions.items() if k != "nopython" and v is not None}
    return njit(cache=type(kernel._cache).__name__ != "NullCache", **opts)(fn)


def _model_bindings(model: int) -> dict[str, Callable]:
    sfx = MODEL_NAMES[model]
    rhs_m = getattr(rhs, f"rhs_{sfx}")
    observe_m = getattr(observe, f"observe_{sfx}")
    return {
        "rhs": rhs_m,
        "rhs_hot": rhs_m,
        "observe": observe_m,
        "local_omega": getattr(integrators, f"local_omega_{sfx}"),
        "_record": specialise(output._record, f"_record_{sfx}", {"observe": observe_m}),
    }


MODEL_BINDINGS: dict[int, dict[str, Callable]] = {m: _model_bindings(m) for m in MODEL_NAMES}
"""Per model: the global names a point integrator reaches the model through, and their specialised kernels [-]."""

ENTRIES: dict[tuple[str, int], Callable] = {}
"""(integrator, model) -> its specialised compiled entry (batch loop over points) [-]."""

_DRIVERS = {"dp54": drivers.integrate_dp54, "rk4": drivers.integrate_rk4}


def register_point(method: str, point, driver=None) -> None:
    """Make one specialised entry per model for the point integrator ``point`` and list them in :data:`ENTRIES`.

    Parameters
    ----------
    method : str
        Integrator name, e.g. ``"dp54"`` [-]; the entries are named ``integrate_<method>_<model>``.
    point : numba.core.registry.CPUDispatcher
        The generic point integrator (``_dp54_point``'s argument convention unless ``driver`` is given) [-].
    driver : numba.core.registry.CPUDispatcher, optional
        Generic batch loop whose global ``_dp54_point`` (or ``_rk4_point``) is re-bound to the specialised point
        [-] (default: the DP5(4) driver, :func:`~.drivers.integrate_dp54`).
    """
    driver = drivers.integrate_dp54 if driver is None else driver
    loop_name = next(n for n in ("_dp54_point", "_rk4_point") if n in driver.py_func.__code__.co_names)
    for model, sfx in MODEL_NAMES.items():
        pt = specialise(point, f"{point.py_func.__name__}_{sfx}", MODEL_BINDINGS[model])
        ENTRIES[(method, model)] = specialise(driver, f"integrate_{method}_{sfx}", {loop_name: pt})


register_point("dp54", integrators._dp54_point, drivers.integrate_dp54)
register_point("rk4", integrators._rk4_point, drivers.integrate_rk4)


def entry(method: str, model: int):
    """The specialised compiled entry of integrator ``method`` for packed model code ``model``.

    Parameters
    ----------
    method : str
        ``"dp54"`` or ``"rk4"`` (or a registered integrator) [-].
    model : int
        Packed model code, :data:`~.layout.MODEL_1DOF` or :data:`~.layout.MODEL_2DOF` [-].

    Returns
    -------
    numba.core.registry.CPUDispatcher
        Same arguments as the generic entry of :mod:`.drivers`.

    Raises
    ------
    ValueError
        For an unknown (method, model) pair, naming the known ones.
    """
    try:
        return ENTRIES[(method, int(model))]
    except KeyError:
        known = ", ".join(f"({m!r}, {k})" for m, k in ENTRIES)
        raise ValueError(f"no specialised kernel for integrator {method!r} and model code {model!r}; known: "
                         f"{known}") from None
