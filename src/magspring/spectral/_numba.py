"""Compiled parts of :mod:`magspring.spectral.batch` (numba, cached; imported on first use): batched Sylvester and
Lyapunov solves, and the equivalent linearisation's fixed point over many road points.

``A1 X + X A2' + R = 0`` for a stack of small matrices, each by its Kronecker form
``(A1 (x) I + I (x) A2) vec(X) = -vec(R)`` (row-major ``vec``; Laub, *Matrix Analysis for Scientists and
Engineers*, 2005, ch. 13) and LAPACK's LU. A numba loop over the stack avoids NumPy's per-matrix call overhead,
which dominates for 5 x 5 and 8 x 5 systems.
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["lyapunov_batch", "sylvester_batch", "weighted_variance_batch"]


@numba.njit(cache=True, nogil=True)
def sylvester_batch(A1: np.ndarray, A2: np.ndarray, R: np.ndarray) -> np.ndarray:  # pragma: no cover - compiled
    """Solve ``A1[b] X + X A2[b]' + R[b] = 0`` for every ``b`` [-].

    Parameters
    ----------
    A1 : ndarray, shape (N, m, m)
        Left matrices [1/s].
    A2 : ndarray, shape (N, n, n)
        Right matrices [1/s].
    R : ndarray, shape (N, m, n)
        Constant terms [SI].

    Returns
    -------
    ndarray, shape (N, m, n)
        ``X`` [SI].
    """
    N, m, n = R.shape
    out = np.empty((N, m, n))
    K = np.empty((m * n, m * n))
    rhs = np.empty(m * n)
    for b in range(N):
        K[:] = 0.0
        for i in range(m):
            for l in range(n):
                r = i * n + l
                rhs[r] = -R[b, i, l]
                for j in range(m):
                    K[r, j * n + l] += A1[b, i, j]
                for j in range(n):
                    K[r, i * n + j] += A2[b, l, j]
        x = np.linalg.solve(K, rhs)
        for i in range(m):
            for l in range(n):
                out[b, i, l] = x[i * n + l]
    return out


@numba.njit(cache=True, nogil=True)
def lyapunov_batch(A: np.ndarray, Q: np.ndarray) -> np.ndarray:  # pragma: no cover - compiled
    """Solve ``A[b] P + P A[b]' + Q[b] = 0`` for symmetric ``Q`` and ``P`` by the ``n (n + 1) / 2`` equations of the
    upper triangle (the Kronecker form restricted to symmetric ``P``) [-].

    Parameters
    ----------
    A : ndarray, shape (N, n, n)
        State matrices [1/s].
    Q : ndarray, shape (N, n, n)
        Symmetric constant terms [SI].

    Returns
    -------
    ndarray, shape (N, n, n)
        ``P`` [SI], symmetric.
    """
    N, n, _ = A.shape
    ns = n * (n + 1) // 2
    idx = np.empty((n, n), np.int64)
    r = 0
    for i in range(n):
        for j in range(i, n):
            idx[i, j] = r
            idx[j, i] = r
            r += 1
    out = np.empty((N, n, n))
    K = np.empty((ns, ns))
    rhs = np.empty(ns)
    for b in range(N):
        K[:] = 0.0
        for i in range(n):
            for l in range(i, n):
                row = idx[i, l]
                rhs[row] = -Q[b, i, l]
                for j in range(n):
                    K[row, idx[j, l]] += A[b, i, j]  # (A P)[i, l]
                    K[row, idx[i, j]] += A[b, l, j]  # (P A')[i, l]
        x = np.linalg.solve(K, rhs)
        for i in range(n):
            for j in range(n):
                out[b, i, j] = x[idx[i, j]]
    return out


# -- the equivalent linearisation's fixed point, one point after another -----------------------------------------
# Car parameters ``cp``: 0 m_s, 1 m_u, 2 k_t (tyre), 3 c_t, 4 c_m, 5 R, 6 L_c, 7 c_elec, 8 coil (0/1),
# 9 inductance state (0/1). Spring ``sp``: 0 magnetic (0/1), 1 travel L, 2 static load W, 3 static gap y0,
# 4 u_step, 5 stop (0/1), 6 clearance, 7 stop stiffness, 8 k1, 9 k2, 10 k3. Device ``dp``: 0 has tables (0/1),
# 1 k_t row (-1: none), 2 c_eddy row, 3 friction row, 4 v_reg, 5 v_stribeck, 6 stiction ratio.
GL_X, GL_W = np.polynomial.legendre.leggauss(6)

@numba.njit(cache=True, nogil=True)
def weighted_variance_batch(lam: np.ndarray, gam: np.ndarray, A: np.ndarray, P: np.ndarray, c: np.ndarray,
                            d: float) -> np.ndarray:  # pragma: no cover - compiled
    """Variance of a weighted output ``W(s) y``, ``y = c x``, of a stack of linear systems, by the weighting's poles
    [-].

    With the weighting ``A_w = V diag(lam) V^-1`` diagonal in its eigenvectors, the cross covariance ``P21`` of
    ``A_w P21 + P21 A' + B_w c P = 0`` has rows ``(V^-1 P21)_i = -beta_i c P (lam_i I + A')^-1`` and the weighted
    variance is ``d^2 c P c' + u P21 c'`` with ``u = 2 (B_w' W_o + d C_w)`` (``W_o`` the weighting's observability
    Gramian: ``C_w P22 C_w' = trace(W_o (T + T'))``, the adjoint of the ``P22`` Lyapunov equation). So ``s = d^2 c P
    c' - sum_i gam_i (c P) w_i`` with ``(lam_i I + A') w_i = c'`` and ``gam_i = (u V)_i beta_i`` (module
    :mod:`magspring.spectral.batch` builds ``lam``, ``gam``).

    Parameters
    ----------
    lam : ndarray, shape (m,), complex
        Poles of the weighting [1/s].
    gam : ndarray, shape (m,), complex
        Residue weights ``(u V)_i (V^-1 B_w)_i`` [1/s^2 or the weighting's unit squared].
    A : ndarray, shape (N, n, n)
        State matrices [1/s].
    P : ndarray, shape (N, n, n)
        State covariances [SI].
    c : ndarray, shape (N, n)
        Output rows ``y = c x`` [SI].
    d : float
        Direct term of the weighting [-].

    Returns
    -------
    ndarray, shape (N,)
        Weighted variances [unit of y squared].
    """
    N, n, _n = A.shape
    out = np.empty(N)
    M = np.empty((n, n), dtype=np.complex128)
    w = np.empty(n, dtype=np.complex128)
    cp = np.empty(n)
    for b in range(N):
        cpc = 0.0
        for j in range(n):
            acc = 0.0
            for k in range(n):
                acc += c[b, k] * P[b, k, j]
            cp[j] = acc
            cpc += acc * c[b, j]
        s = d * d * cpc
        for i in range(lam.size):
            if lam[i].imag < 0.0:
                continue  # its conjugate's term, counted twice below
            for r in range(n):
                for k in range(n):
                    M[r, k] = A[b, k, r]  # A'
                M[r, r] += lam[i]
                w[r] = c[b, r]
            # Gaussian elimination with partial pivoting on the small complex system (lam_i I + A') w = c'
            for k in range(n):
                piv = k
                big = abs(M[k, k])
                for r in range(k + 1, n):
                    if abs(M[r, k]) > big:
                        big = abs(M[r, k])
                        piv = r
                if piv != k:
                    for j in range(n):
                        t = M[k, j]
                        M[k, j] = M[piv, j]
                        M[piv, j] = t
                    t = w[k]
                    w[k] = w[piv]
                    w[piv] = t
                for r in range(k + 1, n):
                    f = M[r, k] / M[k, k]
                    for j in range(k, n):
                        M[r, j] -= f * M[k, j]
                    w[r] -= f * w[k]
            for k in range(n - 1, -1, -1):
                acc = w[k]
                for j in range(k + 1, n):
                    acc -= M[k, j] * w[j]
                w[k] = acc / M[k, k]
            term = 0.0j
            for j in range(n):
                term += cp[j] * w[j]
            term *= gam[i]
            s -= term.real if lam[i].imag == 0.0 else 2.0 * term.real
        out[b] = s
    return out



@numba.njit(cache=True, nogil=True)
def _nodes(mu, sigma, kinks, y, w):  # pragma: no cover - compiled
    """Gauss-Legendre nodes and weights of E[f] for N(mu, sigma^2) on one-sigma panels over +-8 sigma, split at the
    kinks (as magspring.spectral.equivalent._gauss); returns the node count."""
    edges = np.empty(17 + kinks.size)
    ne = 0
    for j in range(17):
        edges[ne] = mu + sigma * (j - 8.0)
        ne += 1
    lo, hi = edges[0], edges[16]
    for k in kinks:
        if lo < k < hi:
            edges[ne] = k
            ne += 1
    e = np.sort(edges[:ne])
    m = 0
    tot = 0.0
    for p in range(ne - 1):
        a, b = e[p], e[p + 1]
        if b <= a:
            continue
        for q in range(GL_X.size):
            yy = 0.5 * (a + b) + 0.5 * (b - a) * GL_X[q]
            z = (yy - mu) / sigma
            y[m] = yy
            w[m] = 0.5 * (b - a) * GL_W[q] * np.exp(-0.5 * z * z)
            tot += w[m]
            m += 1
    for i in range(m):
        w[i] /= tot
    return m


@numba.njit(cache=True, nogil=True)
def _table_force(g, u_step, f, dfdu):  # pragma: no cover - compiled
    """The pair force's cubic Hermite table in u = sqrt(g) (magspring.physics.magnets.ForceTable)."""
    x = np.sqrt(g) / u_step
    i = min(int(np.floor(x)), f.size - 2)
    t = x - i
    t2 = t * t
    t3 = t2 * t
    return ((2 * t3 - 3 * t2 + 1) * f[i] + (t3 - 2 * t2 + t) * u_step * dfdu[i] + (-2 * t3 + 3 * t2) * f[i + 1]
            + (t3 - t2) * u_step * dfdu[i + 1])


@numba.njit(cache=True, nogil=True)
def _spring(y, sp, f, dfdu):  # pragma: no cover - compiled
    """Upward spring force at gap y, end stops included (magspring.spectral.equivalent._Laws.force)."""
    L = sp[1]
    if sp[0] > 0.5:
        eps = 1e-9 * L
        yc = min(max(y, eps), L - eps)
        out = _table_force(yc, sp[4], f, dfdu) - _table_force(L - yc, sp[4], f, dfdu)
    else:
        x = sp[3] - y
        out = sp[2] + sp[8] * x + sp[9] * x * x + sp[10] * x * x * x
    if sp[5] > 0.5:
        clr, kb = sp[6], sp[7]
        if y < clr:
            out += kb * (clr - y)
        elif y > L - clr:
            out -= kb * (y - (L - clr))
    return out


@numba.njit(cache=True, nogil=True)
def _locate(x, brk):  # pragma: no cover - compiled
    """Interval of x on uniformly spaced breakpoints (a DeviceTables gap grid), clamped to them, and the offset in it
    (the index corrected by one where rounding puts x outside)."""
    xc = min(max(x, brk[0]), brk[-1])
    i = min(max(int((xc - brk[0]) / (brk[1] - brk[0])), 0), brk.size - 2)
    if xc < brk[i]:
        i -= 1
    elif xc >= brk[i + 1] and i < brk.size - 2:
        i += 1
    return i, xc - brk[i]


@numba.njit(cache=True, nogil=True)
def _cubic(coef, i, row, d):  # pragma: no cover - compiled
    """Piece ``i`` of a piecewise cubic (scipy PPoly coefficients ``coef[4, intervals, rows]``) at offset d."""
    return ((coef[0, i, row] * d + coef[1, i, row]) * d + coef[2, i, row]) * d + coef[3, i, row]


@numba.njit(cache=True, nogil=True)
def _matrices(k, cv_mech, kc, cp, A, b):  # pragma: no cover - compiled
    """The quarter car's A and b = B1 + A^-1 B0 (magspring.spectral.batch._Car.matrices)."""
    ms, mu, kt, ct = cp[0], cp[1], cp[2], cp[3]
    coil, ind = cp[8] > 0.5, cp[9] > 0.5
    cv = cv_mech + cp[7] + (kc * kc / cp[5] if (coil and not ind) else 0.0)
    A[:] = 0.0
    A[0, 2] = 1.0
    A[1, 3] = 1.0
    A[2, 0], A[2, 1], A[2, 2], A[2, 3] = -k / ms, k / ms, -cv / ms, cv / ms
    A[3, 0], A[3, 1], A[3, 2], A[3, 3] = k / mu, (-k - kt) / mu, cv / mu, (-cv - ct) / mu
    if ind:
        A[2, 4], A[3, 4] = -kc / ms, kc / mu
        A[4, 2], A[4, 3], A[4, 4] = kc / cp[6], -kc / cp[6], -cp[5] / cp[6]
    B0 = np.zeros(A.shape[0])
    B0[3] = kt / mu
    x = np.linalg.solve(A, B0)
    for i in range(A.shape[0]):
        b[i] = x[i]
    b[3] += ct / mu


@numba.njit(cache=True, nogil=True)
def _lyap_one(A, b, q):  # pragma: no cover - compiled
    Q = np.empty((1, A.shape[0], A.shape[0]))
    for i in range(A.shape[0]):
        for j in range(A.shape[0]):
            Q[0, i, j] = q * b[i] * b[j]
    AA = np.empty((1, A.shape[0], A.shape[0]))
    AA[0] = A
    return lyapunov_batch(AA, Q)[0]


@numba.njit(cache=True, nogil=True)
def equivalent_fixed_points(q, cp, sp, f, dfdu, kinks, dp, brk, coef, k0, c0, kc0, tol, max_iter):  # pragma: no cover
    """The equivalent linearisation's fixed point at each road intensity ``q[i]`` (the loop of
    :func:`magspring.spectral.equivalent.equivalent_linearisation`, one point at a time in rising ``q``, each started
    from the last converged point, with a Newton step of the mean gap per iteration) [SI].

    Returns ``(mu, sigma, k, c, kc, iterations, status, A, P)``: status 0 converged, 1 not converged, 2 no stable
    equivalent (non-positive stiffness), 3 no mean gap inside the travel.
    """
    N = q.size
    n = 5 if cp[9] > 0.5 else 4
    mu_o, sig_o, k_o, c_o, kc_o = np.empty(N), np.empty(N), np.empty(N), np.empty(N), np.empty(N)
    k_w, c_w, kc_w, mu_w = k0, c0, kc0, sp[3]
    it_o, st_o = np.zeros(N, np.int64), np.zeros(N, np.int64)
    A_o, P_o = np.empty((N, n, n)), np.empty((N, n, n))
    cap = 8 * (17 + kinks.size + 3)
    y, w = np.empty(cap), np.empty(cap)
    yv, wv = np.empty(cap), np.empty(cap)
    vk = np.array([-dp[4], 0.0, dp[4]])
    A, b = np.empty((n, n)), np.empty(n)
    L, load = sp[1], sp[2]
    order = np.argsort(q)
    warm = False
    for p in order:
        # each point starts from the converged state of the next smaller intensity (the grid's points lie close in
        # q): the same fixed point, in fewer iterations
        if warm:
            k, c, kc, mu = k_w, c_w, kc_w, mu_w
        else:
            k, c, kc, mu = k0, c0, kc0, sp[3]
        _matrices(k, c, kc, cp, A, b)
        P = _lyap_one(A, b, q[p])
        sig = np.sqrt(P[0, 0] - 2 * P[0, 1] + P[1, 1])
        sv = np.sqrt(P[2, 2] - 2 * P[2, 3] + P[3, 3])
        alpha, last, status, it = 1.0, 0.0, 1, 0
        for it in range(1, max_iter + 1):  # noqa: B007 - the count is returned
            m = _nodes(mu, sig, kinks, y, w)
            r, slope = -load, 0.0
            for j in range(m):
                fj = _spring(y[j], sp, f, dfdu)
                r += w[j] * fj
                slope += w[j] * fj * (y[j] - mu)
            slope /= sig * sig
            if not (np.isfinite(slope) and slope < 0.0):
                status = 2
                break
            k = -slope
            dmu = -r / slope
            mu_new = mu + dmu
            if sp[0] > 0.5 and not (0.0 < mu_new < L):
                lo, hi = 1e-6 * L, (1 - 1e-6) * L  # bisection of E[F] = W inside the travel
                ok = True
                for _ in range(200):
                    mid = 0.5 * (lo + hi)
                    mm = _nodes(mid, sig, kinks, y, w)
                    s = -load
                    for j in range(mm):
                        s += w[j] * _spring(y[j], sp, f, dfdu)
                    if s > 0.0:
                        lo = mid
                    else:
                        hi = mid
                    if hi - lo <= 1e-14 * L:
                        break
                mu_new = 0.5 * (lo + hi)
                if not (1e-6 * L < mu_new < (1 - 1e-6) * L):
                    ok = False
                if not ok:
                    status = 3
                    break
                m = _nodes(mu, sig, kinks, y, w)
            c = cp[4]
            if dp[0] > 0.5:
                e_kt2, e_ce, e_fc = 0.0, 0.0, 0.0
                for j in range(m):
                    i, d = _locate(y[j], brk)
                    if dp[1] >= 0:
                        v = _cubic(coef, i, int(dp[1]), d)
                        e_kt2 += w[j] * v * v
                    if dp[2] >= 0:
                        e_ce += w[j] * _cubic(coef, i, int(dp[2]), d)
                    if dp[3] >= 0:
                        e_fc += w[j] * _cubic(coef, i, int(dp[3]), d)
                if dp[1] >= 0 and cp[8] > 0.5:
                    kc = np.sqrt(e_kt2)
                c += e_ce
                if dp[3] >= 0 and sv > 0.0:
                    mv = _nodes(0.0, sv, vk, yv, wv)
                    ev = 0.0
                    for j in range(mv):
                        vv = yv[j]
                        strib = 1.0 if dp[6] == 1.0 else 1.0 + (dp[6] - 1.0) * np.exp(-((vv / dp[5]) ** 2))
                        ev += wv[j] * strib * np.tanh(vv / dp[4]) * vv
                    c += e_fc * ev / (sv * sv)
            _matrices(k, c, kc, cp, A, b)
            P = _lyap_one(A, b, q[p])
            s_new = np.sqrt(P[0, 0] - 2 * P[0, 1] + P[1, 1])
            sv_new = np.sqrt(P[2, 2] - 2 * P[2, 3] + P[3, 3])
            change = max(abs(s_new - sig) / sig, abs(sv_new - sv) / sv, abs(dmu) / L)
            mu = mu_new
            if change < tol:
                sig, sv = s_new, sv_new
                status = 0
                break
            step = s_new - sig
            if step * last < 0.0:
                alpha = 0.5
            last = step
            sig = np.sqrt(sig * sig + alpha * (s_new * s_new - sig * sig))
            sv = np.sqrt(sv * sv + alpha * (sv_new * sv_new - sv * sv))
        mu_o[p], sig_o[p], k_o[p], c_o[p], kc_o[p] = mu, sig, k, c, kc
        if status == 0:
            warm = True
            k_w, c_w, kc_w, mu_w = k, c, kc, mu
        it_o[p], st_o[p] = it, status
        A_o[p] = A
        P_o[p] = P
    return mu_o, sig_o, k_o, c_o, kc_o, it_o, st_o, A_o, P_o
