"""Standard errors of the time averages a run reports from random input: the method of batch means.

A mean power or an RMS acceleration from a finite record of a random excitation is itself random: another seed
(another stretch of road) gives another value. Its standard error is estimated from the run alone by the method of
non-overlapping batch means (Law & Kelton, *Simulation Modeling and Analysis*, ch. 9; Schmeiser 1982, Oper. Res.
30:556, on 10 to 30 batches; Flegal & Jones 2010, Ann. Stat. 38:1034, on its consistency): the averaging window
[settle, t_end] is cut into ``NB`` (= :data:`magspring.solve.kernels.NB`, 20) contiguous batches of equal length,
the compiled kernels keep each batch's sums (:func:`magspring.solve.kernels.batch_sample`), and

    SE(mean) = s_B / sqrt(NB),    s_B^2 = sum_b (m_b - mean(m))^2 / (NB - 1),

with m_b the batch means. The batches must be long compared with the response's correlation time (then their
means are nearly independent and nearly normal); with 20 batches a 95 % interval is mean +- 2.09 SE (Student t,
19 degrees of freedom), +- 1.96 SE being the large-sample value. The mean powers are energy integrals differenced
between batch starts (the batch means telescope to the reported mean exactly); an RMS gets its error from the mean
square by the delta method, SE(rms) = SE(ms) / (2 rms).

The error is the sampling error of a stationary random input: a run on a deterministic input (a sinusoid) has none
and its summary carries no ``_se`` keys. Roads synthesised with fixed amplitudes and random phases (ISO 8608
deterministic-amplitude synthesis) vary far less between seeds than a Gaussian process of the same spectrum; for
them this error is conservative (an upper estimate of the seed-to-seed spread).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from magspring.solve import kernels as K
from magspring.solve.compiled import RawRun

__all__ = ["BatchMeans", "batch_means", "rms_standard_error", "standard_error", "stochastic_input"]


@dataclass(frozen=True)
class BatchMeans:
    """Per-batch means of one run's averaging window (NB batches, in time order).

    Parameters
    ----------
    rates : numpy.ndarray
        Shape (NB, n_state): mean rate of change of each state component over each batch (for the energy
        integrals: the batch's mean power) [W].
    mean : numpy.ndarray
        Shape (NB, NOBS): batch mean of each observable in :data:`magspring.solve.kernels.BATCH_IDX` (NaN for
        the others), each in its unit of :data:`magspring.result.SIGNALS` [-].
    mean_square : numpy.ndarray
        Shape (NB, NOBS): batch mean square (the signal's unit squared) [-].
    mean_abs : numpy.ndarray
        Shape (NB, NOBS): batch mean absolute value (the signal's unit) [-].
    """

    rates: np.ndarray
    mean: np.ndarray
    mean_square: np.ndarray
    mean_abs: np.ndarray


def batch_means(raw: RawRun, t_end: float) -> BatchMeans | None:
    """The batch means of a raw run, or None when a batch is empty (a run that stopped early, or a window shorter
    than NB output intervals).

    Parameters
    ----------
    raw : RawRun
        Raw kernel output with ``batches`` recorded [-].
    t_end : float
        Final time of the run [s] (the end of the last batch; its state is ``raw.s_final``).

    Returns
    -------
    BatchMeans or None
    """
    bat = raw.batches
    if bat is None:
        return None
    nb = bat.shape[0] - 1
    cnt = bat[:nb, K.B_N]
    t0 = bat[:nb, K.B_T]
    if nb < 2 or np.any(cnt < 1) or np.any(t0 < 0):
        return None
    n = min(raw.s_final.size, K.B_SMAX)
    starts = np.vstack([bat[:nb, K.B_S:K.B_S + n], raw.s_final[None, :n]])
    times = np.concatenate([t0, [float(t_end)]])
    dt = np.diff(times)
    if np.any(dt <= 0):
        return None
    rates = np.diff(starts, axis=0) / dt[:, None]
    shape = (nb, K.NOBS)
    mean, ms, mabs = np.full(shape, np.nan), np.full(shape, np.nan), np.full(shape, np.nan)
    for jj, k in enumerate(K.BATCH_IDX):
        c = K.B_SUM + 3 * jj
        mean[:, k] = bat[:nb, c] / cnt
        ms[:, k] = bat[:nb, c + 1] / cnt
        mabs[:, k] = bat[:nb, c + 2] / cnt
    return BatchMeans(rates, mean, ms, mabs)


def standard_error(batch_values: np.ndarray) -> float:
    """Batch-means standard error of the grand mean: sample standard deviation of the batch means / sqrt(NB).

    Parameters
    ----------
    batch_values : numpy.ndarray
        The NB batch means of one quantity (its unit) [-].

    Returns
    -------
    float
        Standard error in the quantity's unit (NaN if fewer than two finite batches).

    Examples
    --------
    >>> round(standard_error(np.array([1.0, 2.0, 3.0, 4.0])), 4)
    0.6455
    """
    x = np.asarray(batch_values, dtype=float)
    if x.size < 2 or not np.all(np.isfinite(x)):
        return math.nan
    return float(np.std(x, ddof=1) / math.sqrt(x.size))


def rms_standard_error(batch_mean_squares: np.ndarray, rms: float) -> float:
    """Standard error of an RMS value by the delta method on its mean square: SE(ms) / (2 rms).

    Parameters
    ----------
    batch_mean_squares : numpy.ndarray
        The NB batch mean squares (unit squared) [-].
    rms : float
        The run's RMS value (unit of the quantity) [-].

    Returns
    -------
    float
        Standard error of the RMS (its unit); NaN for a zero RMS.
    """
    if not rms > 0:
        return math.nan
    return standard_error(batch_mean_squares) / (2.0 * float(rms))


def stochastic_input(kind: str, meta: dict) -> bool:
    """Whether a packed excitation is random (its time averages get a standard error).

    Parameters
    ----------
    kind : str
        :attr:`magspring.solve.packing.PackedExcitation.kind`: "sine" (deterministic), "sampled" or
        "combined" (a record: road, noise, measurement) [-].
    meta : dict
        Its metadata; a sampled signal whose ``meta`` says ``deterministic=True`` (a sampled tone) is not random
        [-].

    Returns
    -------
    bool
    """
    if kind == "sine":
        return False
    return not bool(meta.get("signal_deterministic", False))
