"""diffrax peer of benchmarks/bench_peers.py: magspring's 1-DOF equations written in jax, Dopri5 and Dopri8; and
the compiled right-hand side callable from Python (rhs_call), which both scripts use.

Imported only when diffrax is installed (``pip install -e '.[bench]'``). ``pk`` is a ``bench_peers.Packed`` run.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from magspring.solve import kernels as K


@njit(cache=False)
def rhs_call(model, t, s, ds, p, tab, ex, exa, exv, exd):  # pragma: no cover - compiled
    """The compiled right-hand side callable from Python: the kernels themselves have no CPython wrapper (they are
    only called from compiled code; calling one from Python crashes the interpreter)."""
    K.rhs(model, t, s, ds, p, tab, ex, exa, exv, exd)


def _jax_rhs(pk, jnp):
    """The 1-DOF right-hand side of :mod:`magspring.solve.kernels.rhs` written in jax for this packed system (flags
    resolved in Python, as a jax user would write the one model), on the scaled state u = s / scales."""
    p, tab, ex = pk.psys.p, pk.psys.tab, pk.pexc.ex
    if pk.psys.model != K.MODEL_1DOF or p[K.P_KB] > 0 or int(ex[K.X_KIND]) != 1 or p[K.P_LAW] == K.LAW_POLY:
        raise NotImplementedError("the jax right-hand side covers the 1-DOF models, sinusoids, no bump stops")
    P = {name: float(p[getattr(K, name)]) for name in dir(K) if name.startswith("P_") and isinstance(
        getattr(K, name), int) and getattr(K, name) < p.size}
    law, dlaw, rule = int(P["P_LAW"]), int(P["P_DLAW"]), int(P["P_RULE"])
    m, L, y0, gy, fsign = P["P_MASS"], P["P_L"], P["P_Y0"], P["P_GY"], P["P_FSIGN"]
    amp, om, ph = float(ex[K.X_AMP]), float(ex[K.X_OMEGA]), float(ex[K.X_PHASE])
    sc = jnp.asarray(pk.scales)
    T = jnp.asarray(tab)
    ntab = int(P["P_NTAB"]) if P["P_NTAB"] > 0 else tab.shape[1]
    du = P["P_DU"]
    dev, ind = P["P_DEV"] > 0, P["P_IND"] > 0
    constant = dlaw == K.DAMP_CONSTANT

    def pair(g):
        if law == K.LAW_TABLE:
            u = jnp.sqrt(jnp.maximum(g, 0.0))
            x = u / du
            i = jnp.minimum(jnp.floor(x).astype(int), ntab - 2)
            t = x - i
            t2, t3 = t * t, t * t * t
            return ((2 * t3 - 3 * t2 + 1) * T[0, i] + (t3 - 2 * t2 + t) * du * T[1, i]
                    + (-2 * t3 + 3 * t2) * T[0, i + 1] + (t3 - t2) * du * T[1, i + 1])
        k, h1, h2 = P["P_K"], P["P_H1"], P["P_H2"]
        if law == K.LAW_PAPER:
            return k * (1 / (g * g) + 1 / ((g + 2 * h1) ** 2) + 2 / ((g + h1) ** 2))
        return k * (1 / (g * g) - 1 / (g + h1) ** 2 - 1 / (g + h2) ** 2 + 1 / (g + h1 + h2) ** 2)

    def dev_value(row, i, t):
        f0, f1, d0, d1 = T[row, i], T[row, i + 1], T[row + 1, i], T[row + 1, i + 1]
        return f0 + (f1 - f0) * t * t * (3.0 - 2.0 * t) + t * (t - 1.0) * (d0 * (t - 1.0) + d1 * t)

    def device(y, v):
        x = (y - P["P_DG0"]) * P["P_DIDY"]
        n = int(P["P_DN"])
        i = jnp.where(x > 0.0, jnp.where(x >= n - 1, n - 2, jnp.floor(x).astype(int)), 0)
        t = jnp.where(x > 0.0, jnp.where(x >= n - 1, 1.0, x - jnp.floor(x)), 0.0)
        kt = dev_value(K.TAB_KT, i, t) if P["P_KTT"] > 0 else P["P_KT"]
        ce = dev_value(K.TAB_CE, i, t) if P["P_CET"] > 0 else 0.0
        ff = 0.0
        if P["P_FRT"] > 0:
            f = dev_value(K.TAB_FR, i, t) * jnp.tanh(v * P["P_IVREG"])
            if P["P_STICK"] > 1.0:
                q2 = (v * P["P_IVSTR"]) ** 2
                f = f * jnp.where(q2 < 40.0, 1.0 + (P["P_STICK"] - 1.0) * jnp.exp(-q2), 1.0)
            ff = -f
        return kt, ce, ff

    def f(t, u, args):
        s = u * sc
        y, v = y0 + s[K.S1_X], s[K.S1_V]
        fb = pair(y)
        ft = pair(L - y) if P["P_NOTOP"] < 0.5 else 0.0
        fmag, rad = fb - ft, (ft - fb) / (m * y)
        forcing = fsign * amp * jnp.cos(om * t + ph)
        if dlaw == K.DAMP_EQ9:
            r = jnp.where(rad < 0.0, -rad if rule == K.RULE_ABS else 0.0, rad)
            c, share = 2.0 * P["P_ZETA"] * m * jnp.sqrt(r), P["P_EFRAC"]
        else:
            c = P["P_CM"] + P["P_CE"]
            share = P["P_CE"] / c if c > 0 else 0.0
        force = fmag + m * gy - (P["P_CM"] * v if constant else c * v)
        kt, ceddy, ffric = device(y, v) if dev else (P["P_KT"], 0.0, 0.0)
        ds = [None] * pk.n
        if ind:
            i = s[K.S1_I]
            force = force - kt * i
            ds[K.S1_I] = (kt * v - P["P_RTOT"] * i) / P["P_IND"]
            pe = i * i * P["P_RTOT"]
        elif constant:
            ce = kt * kt * P["P_GTOT"] if dev and P["P_KTT"] > 0 else P["P_CE"]
            force = force - ce * v
            pe = ce * v * v
        else:
            pe = share * c * v * v
        if dev:
            fe = ceddy * v
            force = force + ffric - fe
            ds[int(P["P_SED"])] = fe * v
            ds[int(P["P_SFR"])] = -ffric * v
        ds[K.S1_X] = v
        ds[K.S1_V] = force / m + forcing
        ds[K.S1_WIN] = m * forcing * v
        ds[K.S1_EM] = P["P_CM"] * v * v if constant else (1.0 - share) * c * v * v
        ds[K.S1_EE] = pe
        ds[K.S1_EB] = 0.0 * v
        return jnp.stack([jnp.asarray(x, dtype=jnp.float64) for x in ds]) / sc

    return f


class Diffrax:
    """diffrax solvers (Dopri5, Dopri8) on :func:`_jax_rhs`, jitted once per solver (rtol, atol traced)."""

    def __init__(self, pk, t_eval: np.ndarray, S_check: np.ndarray):
        import diffrax
        import jax

        jax.config.update("jax_enable_x64", True)
        import jax.numpy as jnp

        self.jnp, self.pk = jnp, pk
        f = _jax_rhs(pk, jnp)
        # the jax equations against the compiled ones at the reference's states, before anything is timed
        ps, pe = pk.psys, pk.pexc
        fj = jax.jit(f)
        worst = 0.0
        for j in range(0, S_check.shape[0], max(1, S_check.shape[0] // 50)):
            s = S_check[j]
            ds = np.zeros(pk.n)
            rhs_call(ps.model, float(t_eval[j]), s, ds, ps.p, ps.tab, pe.ex, pe.exa, pe.exv, pe.exd)
            dj = np.asarray(fj(float(t_eval[j]), jnp.asarray(s / pk.scales), None)) * pk.scales
            worst = max(worst, float(np.max(np.abs(dj - ds) / (np.abs(ds) + 1e-12 * pk.scales))))
        if worst > 1e-9:
            raise RuntimeError(f"the jax right-hand side differs from the compiled one by {worst:.1e} (relative)")
        self.rhs_check = worst
        term = diffrax.ODETerm(f)
        ts = jnp.asarray(t_eval)
        self.solvers = {}
        for name, solver in (("Dopri5", diffrax.Dopri5()), ("Dopri8", diffrax.Dopri8())):
            def solve(u0, rtol, atol, solver=solver):
                sol = diffrax.diffeqsolve(term, solver, t0=0.0, t1=pk.duration, dt0=None, y0=u0,
                                          saveat=diffrax.SaveAt(ts=ts),
                                          stepsize_controller=diffrax.PIDController(rtol=rtol, atol=atol),
                                          max_steps=2_000_000)
                return sol.ys, sol.stats["num_steps"]

            self.solvers[name] = jax.jit(solve)

    def run(self, name: str, rtol: float) -> np.ndarray:
        ys, _ = self.solvers[name](self.jnp.asarray(self.pk.u0), rtol, 1e-3 * rtol)
        return np.asarray(ys.block_until_ready()) * self.pk.scales
