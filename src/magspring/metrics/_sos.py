"""Second-order sections from zeros, poles and gain, the bilinear transform and a cascade's frequency response.

The three pieces of :mod:`scipy.signal` the weighting filters' design needs (``zpk2sos``, ``bilinear_zpk``,
``sosfreqz``), written out so that a run that designs its ISO 2631-1 filter does not import :mod:`scipy.signal`
(about 0.5 s, with :mod:`scipy.stats`, in every fresh process). Checked against scipy in
``tests/test_weighting_sos.py``.

References
----------
* A. V. Oppenheim, R. W. Schafer, *Discrete-Time Signal Processing*, 3rd ed., Pearson 2010: 7.2 (the bilinear
  transformation ``s = 2 fs (z - 1) / (z + 1)``), 6.3 (cascade form).
"""

from __future__ import annotations

import numpy as np


def _pairs(roots: np.ndarray) -> list[np.ndarray]:
    """Split ``roots`` [-] into conjugate pairs and pairs of reals (one real left alone if their count is odd)."""
    r = np.asarray(roots, dtype=complex)
    tol = 1e-12 * max(1.0, float(np.max(np.abs(r)))) if r.size else 0.0
    cplx = sorted((x for x in r if x.imag > tol), key=lambda x: (abs(x), x.real))
    real = sorted((x.real for x in r if abs(x.imag) <= tol), key=abs)
    if len(cplx) != sum(1 for x in r if x.imag < -tol):
        raise ValueError("complex roots must come in conjugate pairs")
    out = [np.array([x, np.conj(x)]) for x in cplx]
    out += [np.array(real[i:i + 2], dtype=complex) for i in range(0, len(real), 2)]
    return out


def zpk2sos(z, p, k: float) -> np.ndarray:
    """Second-order sections ``[b0, b1, b2, 1, a1, a2]`` (in ``z^-1``) of the digital filter with zeros ``z``,
    poles ``p`` and gain ``k`` (as :func:`scipy.signal.zpk2sos`, same response).

    Pole pairs are ordered from the farthest from the unit circle to the nearest (the sharpest resonance last, where
    it amplifies the least round-off); each takes the remaining zero pair nearest to it; the gain is in the first
    section.

    Parameters
    ----------
    z, p : array_like
        Zeros and poles in the z-plane [-] (complex ones in conjugate pairs; no more zeros than poles).
    k : float
        Gain [-].

    Returns
    -------
    numpy.ndarray, shape (n, 6)
        The sections [-].
    """
    z = np.asarray(z, dtype=complex).ravel()
    p = np.asarray(p, dtype=complex).ravel()
    if z.size > p.size:
        raise ValueError(f"more zeros ({z.size}) than poles ({p.size})")
    if z.size < p.size:  # zeros at the origin make the sections proper in z^-1
        z = np.concatenate([z, np.zeros(p.size - z.size)])
    pp = sorted(_pairs(p), key=lambda q: -float(np.min(np.abs(1.0 - np.abs(q)))))
    zz = _pairs(z)
    rows = []
    for q in pp:
        if zz:
            j = int(np.argmin([float(np.min(np.abs(c[:, None] - q[None, :]))) for c in zz]))
            c = zz.pop(j)
        else:  # pragma: no cover - the padding above leaves as many zeros as poles
            c = np.zeros(0, dtype=complex)
        b = np.real(np.poly(c)) if c.size else np.array([1.0])
        a = np.real(np.poly(q))
        b = np.concatenate([b, np.zeros(3 - b.size)])
        a = np.concatenate([a, np.zeros(3 - a.size)])
        rows.append(np.concatenate([b, a]))
    if not rows:
        return np.array([[float(k), 0.0, 0.0, 1.0, 0.0, 0.0]])
    sos = np.array(rows)
    sos[0, :3] *= float(k)
    return sos


def bilinear_zpk(z, p, k: float, fs: float) -> tuple[np.ndarray, np.ndarray, float]:
    """The bilinear transform ``s = 2 fs (z - 1) / (z + 1)`` of an analog zeros-poles-gain filter (as
    :func:`scipy.signal.bilinear_zpk`): ``z_d = (2 fs + s) / (2 fs - s)``, the zeros at infinity to z = -1.

    Parameters
    ----------
    z, p : array_like
        Analog zeros and poles [rad/s].
    k : float
        Analog gain [-].
    fs : float
        Sampling rate [Hz].

    Returns
    -------
    (ndarray, ndarray, float)
        Digital zeros, poles [-] and gain [-].
    """
    z = np.asarray(z, dtype=complex).ravel()
    p = np.asarray(p, dtype=complex).ravel()
    f2 = 2.0 * float(fs)
    zd = (f2 + z) / (f2 - z)
    pd = (f2 + p) / (f2 - p)
    zd = np.concatenate([zd, -np.ones(p.size - z.size)])
    kd = float(k) * float(np.real(np.prod(f2 - z) / np.prod(f2 - p)))
    return zd, pd, kd


def sos_response(sos: np.ndarray, f, fs: float) -> np.ndarray:
    """Complex response ``H(exp(j 2 pi f / fs))`` [-] of a cascade of sections ``[b0, b1, b2, a0, a1, a2]`` at
    frequencies ``f`` [Hz], sampling rate ``fs`` [Hz] (as :func:`scipy.signal.sosfreqz`).

    Parameters
    ----------
    sos : numpy.ndarray, shape (n, 6)
        The sections [-].
    f : array_like
        Frequencies [Hz].
    fs : float
        Sampling rate [Hz].

    Returns
    -------
    numpy.ndarray
        The response, the shape of ``f`` [-].
    """
    x = np.exp(-2j * np.pi * np.asarray(f, dtype=float) / float(fs))  # z^-1
    h = np.ones(x.shape, dtype=complex)
    for b0, b1, b2, a0, a1, a2 in np.asarray(sos, dtype=float):
        h *= (b0 + x * (b1 + x * b2)) / (a0 + x * (a1 + x * a2))
    return h
