"""Specialised entry points: one compiled kernel per (integrator, model, device tables or not), compiled lazily.

The generic entries of :mod:`.drivers` (``integrate_dp54``, ``integrate_rk4``) serve every model: the model and the
presence of device tables are runtime values, so their first call compiles the 1-DOF and the 2-DOF right-hand
sides, observables, step controls and device terms together. The entries here are the same functions specialised
at compile time. A point integrator (:func:`~.integrators._dp54_point`, :func:`~.integrators._rk4_point`) is
re-bound, name by name (:data:`MODEL_BINDINGS`), to the model's own right-hand side (``rhs_hot`` ->
:func:`~.rhs.rhs_1dof` / :func:`~.rhs.rhs_2dof`, inlined; ``rhs`` -> :func:`~.rhs.rhs_1dof_call` /
``rhs_2dof_call``, called), observables (``observe`` -> :func:`~.observe.observe_1dof` / ``observe_2dof``) and
step control (``local_omega`` -> :func:`~.integrators.local_omega_1dof` / ``_2dof``); without device tables also
``device_terms`` and ``friction_slope`` -> stubs returning NaN (every call of those is behind a ``p[P_DEV]`` or
``p[P_FRT]`` test that is false without tables, so they are never called, and a misrouted system would end
``nonfinite``, not silently wrong). Every kernel that reaches a re-bound name is copied in turn (``_record`` ->
``_record_1dof``, ``_rhs_1dof_aux`` -> ``_rhs_1dof_aux_1dof_plain``, ...): the other model's code and the unused
device code are never typed nor compiled. The bodies are the generic ones, token for token, so a specialised entry
gives bit-for-bit the generic entry's results (tested, tests/test_kernel_entries.py).

How a copy is made (:func:`specialise`): a new Python function from the generic one's code object, with a copy of
its module's globals in which the re-bound names are replaced, under its own name (e.g. ``_dp54_point_1dof``). It
is a plain module-level function (no closure) defined in the generic function's source file, so numba caches it
there under its own name (``integrators._dp54_point_1dof-<line>.py311.nbi``) and the package's digest
(:func:`magspring.solve.kernels._drop_stale_cache`) covers it with every other kernel file.

Adding an integrator: a point integrator with ``_dp54_point``'s argument convention (``model`` first, then ``p, tab,
ex, exa, exv, exd, s0, t_end, rtol, atol, max_step, dt_out, settle, store, out_t, out_obs, acc, info, s_final,
s_settle, bat, filt, sel, max_steps, ws``) that reaches the model through the names of :data:`MODEL_BINDINGS`
(``rhs``, ``rhs_hot``, ``observe``, ``local_omega``, or kernels that use them such as ``_record``) becomes one more
set of entries with ``register_point("dop853", _dop853_point)``: the batch loop is the DP5(4) driver's
(:func:`~.drivers.integrate_dp54`) with its point integrator re-bound.
"""

from __future__ import annotations

import math
import types
from collections.abc import Callable

from numba import njit
from numba.core.dispatcher import Dispatcher

from magspring.solve.kernels import dop853, drivers, integrators, observe, rhs
from magspring.solve.kernels.layout import MODEL_1DOF, MODEL_2DOF

__all__ = ["ENTRIES", "MODEL_BINDINGS", "MODEL_NAMES", "entry", "register_point", "specialise"]

MODEL_NAMES = {MODEL_1DOF: "1dof", MODEL_2DOF: "2dof"}
"""Suffix of each model's specialised kernels [-]."""


@njit(cache=True, nogil=True, _nrt=False, forceinline=False, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _no_device_terms(y, v, p, tab):
    """Stand-in for :func:`~.forces.device_terms` in the entries without device tables (never called there)."""
    return math.nan, math.nan, math.nan


@njit(cache=True, nogil=True, _nrt=False, forceinline=False, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _no_friction_slope(y, v, p, tab):
    """Stand-in for :func:`~.forces.friction_slope` in the entries without device tables (never called there)."""
    return math.nan


def _copy(kernel, name: str, repl: dict):
    f = kernel.py_func
    g = dict(f.__globals__)
    g.update(repl)
    code = f.__code__.replace(co_name=name)
    if hasattr(code, "co_qualname"):  # Python >= 3.11
        code = code.replace(co_qualname=name)
    fn = types.FunctionType(code, g, name, f.__defaults__, f.__closure__)
    fn.__qualname__ = name
    fn.__doc__ = f.__doc__
    opts = {k: v for k, v in kernel.targetoptions.items() if k != "nopython" and v is not None}
    return njit(cache=type(kernel._cache).__name__ != "NullCache", **opts)(fn)


def specialise(kernel, suffix: str, bind: dict[str, Callable], _memo: dict | None = None):
    """A copy of the numba kernel ``kernel`` whose globals ``bind`` are replaced, and so, recursively, every kernel
    it calls that reaches one of them; kernels that reach none are shared, not copied.

    Parameters
    ----------
    kernel : numba.core.dispatcher.Dispatcher
        The generic kernel (an ``@njit`` function) [-].
    suffix : str
        Appended to the name of every copy (``_record`` -> ``_record_<suffix>``) [-]; numba caches each copy under
        its name beside the generic one.
    bind : dict
        Global name -> replacement (a kernel with the same signature, itself specialised in turn) [-].
    _memo : dict, optional
        id(generic kernel) -> its copy, shared by the calls that use the same ``suffix`` and ``bind`` so that each
        kernel is copied once [-].

    Returns
    -------
    numba.core.dispatcher.Dispatcher
        ``kernel`` itself when nothing it reaches is re-bound, else the copy; compiled lazily with the generic
        kernel's options (``cache``, ``nogil``, ``_nrt``, ``forceinline``).
    """
    memo = {} if _memo is None else _memo
    if id(kernel) in memo:
        return memo[id(kernel)]
    memo[id(kernel)] = kernel  # no kernel calls itself; guards the recursion all the same
    f = kernel.py_func
    repl = {}
    for n in f.__code__.co_names:
        v = bind.get(n, f.__globals__.get(n))
        if isinstance(v, Dispatcher):
            sv = specialise(v, suffix, bind, memo)
            if sv is not f.__globals__.get(n):
                repl[n] = sv
    out = _copy(kernel, f"{f.__name__}_{suffix}", repl) if repl else kernel
    memo[id(kernel)] = out
    return out


def _bindings(model: int, device: bool) -> dict[str, Callable]:
    sfx = MODEL_NAMES[model]
    b = {
        "rhs": getattr(rhs, f"rhs_{sfx}_call"),
        "rhs_hot": getattr(rhs, f"rhs_{sfx}"),
        "observe": getattr(observe, f"observe_{sfx}"),
        "observe_state": getattr(observe, f"observe_state_{sfx}"),
        "observe_power": getattr(observe, f"observe_power_{sfx}"),
        "local_omega": getattr(integrators, f"local_omega_{sfx}"),
    }
    if not device:
        b.update({"device_terms": _no_device_terms, "friction_slope": _no_friction_slope})
    return b


MODEL_BINDINGS: dict[tuple[int, bool], dict[str, Callable]] = {
    (m, d): _bindings(m, d) for m in MODEL_NAMES for d in (False, True)}
"""Per (model, device tables): the global names re-bound in the specialised kernels, and their replacements [-]."""

ENTRIES: dict[tuple[str, int, bool], Callable] = {}
"""(integrator, model code, device tables) -> its specialised compiled entry (batch loop over points) [-]."""


def _suffix(model: int, device: bool) -> str:
    return MODEL_NAMES[model] + ("" if device else "_plain")


_MEMOS: dict[str, dict] = {}  # suffix -> {id(generic kernel): its copy}: one copy per kernel, shared by the entries


def register_point(method: str, point, driver=None) -> None:
    """Make the specialised entries of the point integrator ``point`` (one per model, with and without device
    tables) and list them in :data:`ENTRIES`.

    Parameters
    ----------
    method : str
        Integrator name, e.g. ``"dp54"`` [-]; the entries are named ``integrate_<method>_<model>[_plain]``.
    point : numba.core.dispatcher.Dispatcher
        The generic point integrator (``_dp54_point``'s argument convention unless ``driver`` is given) [-].
    driver : numba.core.dispatcher.Dispatcher, optional
        Generic batch loop whose global ``_dp54_point`` (or ``_rk4_point``) is re-bound to ``point`` [-] (default:
        the DP5(4) driver, :func:`~.drivers.integrate_dp54`).
    """
    driver = drivers.integrate_dp54 if driver is None else driver
    loop_name = next(n for n in ("_dp54_point", "_rk4_point") if n in driver.py_func.__code__.co_names)
    for (model, device), bind in MODEL_BINDINGS.items():
        sfx = _suffix(model, device)
        pt = specialise(point, sfx, bind, _MEMOS.setdefault(sfx, {}))
        ENTRIES[(method, model, device)] = _copy(driver, f"integrate_{method}_{sfx}", {loop_name: pt})


register_point("dp54", integrators._dp54_point, drivers.integrate_dp54)
register_point("rk4", integrators._rk4_point, drivers.integrate_rk4)
register_point("dop853", dop853._dop853_point)  # the DP5(4) driver's loop, its workspace from workspace_dop853


def entry(method: str, model: int, device: bool = True):
    """The specialised compiled entry of integrator ``method`` for packed model code ``model``.

    Parameters
    ----------
    method : str
        ``"dp54"`` or ``"rk4"`` (or a registered integrator) [-].
    model : int
        Packed model code, :data:`~.layout.MODEL_1DOF` or :data:`~.layout.MODEL_2DOF` [-].
    device : bool, optional
        Whether the packed system has device tables (``p[P_DEV] > 0``) [-]; the entry with them serves every
        system, the one without (the default of plain systems) compiles less.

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
        return ENTRIES[(method, int(model), bool(device))]
    except KeyError:
        known = ", ".join(sorted({f"({m!r}, {k})" for m, k, _d in ENTRIES}))
        raise ValueError(f"no specialised kernel for integrator {method!r} and model code {model!r}; known "
                         f"(integrator, model code): {known}") from None
