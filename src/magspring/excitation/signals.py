"""Excitation signals: sinusoids, band-limited white noise, and any uniformly sampled base motion.

Every excitation here is a **base (frame) motion** ``u(t)``: the paper's ``a cos(wt) + W(t)`` on the right-hand
side of Eq. (10) is a base acceleration, and the 1-DOF state is the motion of the mass relative to the frame. For
the 2-DOF quarter car the base motion is the road elevation under the tyre.

PSD convention: **one-sided**, per Hz. A signal with one-sided PSD ``G(f)`` [(m/s^2)^2/Hz] has mean square
``Int_0^inf G(f) df``; band-limited white noise of level ``G0`` over ``[0, B]`` has RMS ``sqrt(G0 B)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy import fft as sp_fft

from magspring._text import fmt_bytes
from magspring._validate import (
    as_finite_array,
    check_nonnegative,
    check_positive,
    check_real,
    check_seed,
    rng_from_seed,
)
from magspring.constants import G
from magspring.errors import InputError

__all__ = [
    "MAX_RECORD_SAMPLES",
    "RECORD_BYTES_PER_SAMPLE",
    "Combined",
    "Excitation",
    "SampledSignal",
    "Sinusoid",
    "WhiteNoise",
    "check_record_size",
    "combine",
]

MAX_RECORD_SAMPLES: int = 100_000_000
"""Largest record [samples] the builders here synthesise (1e8 float64 samples: 0.8 GB per array, about
:data:`RECORD_BYTES_PER_SAMPLE` bytes per sample at the peak of the synthesis and of the packing for the solvers).
A larger request is refused with an :class:`~magspring.errors.InputError` before anything is allocated; raise
this module attribute deliberately on a machine with the memory for it."""

RECORD_BYTES_PER_SAMPLE: int = 48
"""Peak memory per synthesised sample [bytes]: white samples, their spectrum, the result, and the velocity and
displacement the solvers derive from it (float64)."""


def check_record_size(n: float, what: str, fix: str) -> int:
    """Refuse a sampled record too large to build in memory (more than :data:`MAX_RECORD_SAMPLES` samples).

    Parameters
    ----------
    n : float
        Requested number of samples [-] (may be astronomically large: it is checked before any allocation).
    what : str
        What the record is and how ``n`` was computed, for the message (``"a white-noise record of 10 s at
        5000 Hz"``) [-].
    fix : str
        How to ask for less, for the message [-].

    Returns
    -------
    int
        ``n`` as an int [-].

    Raises
    ------
    InputError
        If ``n`` exceeds :data:`MAX_RECORD_SAMPLES`.
    """
    if not n <= MAX_RECORD_SAMPLES:
        raise InputError(
            f"{what} needs {n:.3g} samples ({fmt_bytes(8.0 * n)} per float64 array, about "
            f"{fmt_bytes(RECORD_BYTES_PER_SAMPLE * n)} while it is built), above the limit of "
            f"{MAX_RECORD_SAMPLES:.3g} samples (magspring.excitation.signals.MAX_RECORD_SAMPLES); {fix}"
        )
    return int(n)


class Excitation:
    """Base class of base-motion excitations (marker; see the concrete classes)."""

    #: the excitation's kind, used by the solvers to choose an integrator
    kind: str = "abstract"


@dataclass(frozen=True, kw_only=True)
class Sinusoid(Excitation):
    """Harmonic base acceleration ``a(t) = amplitude * cos(2 pi f t + phase)`` (the paper's ``a cos(wt)``).

    Parameters
    ----------
    frequency : float
        Frequency f [Hz], > 0.
    amplitude : float, optional
        Acceleration amplitude a [m/s^2], >= 0 (give this or ``displacement``).
    displacement : float, optional
        Displacement amplitude A [m]; then ``a = A (2 pi f)^2`` and the base displacement is
        ``u(t) = -A cos(2 pi f t + phase)`` (the paper's ``a(t) = -A w^2 cos(wt + phi)`` relation, section 3.2).
    phase : float, optional
        Phase [rad].
    """

    frequency: float
    amplitude: float | None = None
    displacement: float | None = None
    phase: float = 0.0
    kind: str = field(default="sine", init=False, repr=False)

    def __post_init__(self) -> None:
        check_positive("frequency", self.frequency, "[Hz]")
        check_real("phase", self.phase, "[rad]")
        if (self.amplitude is None) == (self.displacement is None):
            raise InputError("give exactly one of amplitude [m/s^2] or displacement [m] for a Sinusoid")
        if self.amplitude is not None:
            check_nonnegative("amplitude", self.amplitude, "[m/s^2]")
        else:
            check_nonnegative("displacement", self.displacement, "[m]")

    @property
    def omega(self) -> float:
        """Angular frequency [rad/s]."""
        return 2.0 * math.pi * float(self.frequency)

    @property
    def accel_amplitude(self) -> float:
        """Acceleration amplitude [m/s^2]."""
        if self.amplitude is not None:
            return float(self.amplitude)
        return float(self.displacement) * self.omega**2

    def acceleration(self, t) -> np.ndarray:
        """Base acceleration ``a cos(w t + phase)`` [m/s^2] at times ``t`` [s].

        Parameters
        ----------
        t : array_like
            Times [s].
        """
        t = np.asarray(t, dtype=float)
        return self.accel_amplitude * np.cos(self.omega * t + self.phase)

    def velocity(self, t) -> np.ndarray:
        """Base velocity ``(a / w) sin(w t + phase)`` [m/s] (the zero-mean integral of the acceleration).

        Parameters
        ----------
        t : array_like
            Times [s].
        """
        t = np.asarray(t, dtype=float)
        return self.accel_amplitude / self.omega * np.sin(self.omega * t + self.phase)

    def displacement_at(self, t) -> np.ndarray:
        """Base displacement ``-(a / w^2) cos(w t + phase)`` [m].

        Parameters
        ----------
        t : array_like
            Times [s].
        """
        t = np.asarray(t, dtype=float)
        return -self.accel_amplitude / self.omega**2 * np.cos(self.omega * t + self.phase)


@dataclass(frozen=True, kw_only=True)
class SampledSignal(Excitation):
    """Uniformly sampled base motion (roads at speed, noise, measured records).

    At least one of ``acceleration`` or ``displacement`` must be given. Between samples the solvers interpolate
    linearly; the fixed-step RK4 integrator steps on this grid (or an integer subdivision of it).

    Parameters
    ----------
    dt : float
        Sample interval [s], > 0.
    acceleration : array_like, optional
        Base acceleration samples [m/s^2].
    velocity : array_like, optional
        Base velocity samples [m/s].
    displacement : array_like, optional
        Base displacement samples [m] (the road elevation under the tyre for road inputs).
    t0 : float, optional
        Time of the first sample [s].
    name : str, optional
        Label [-].
    meta : dict, optional
        Provenance and interpretation choices (road name, speed, seed...), copied into results [-].
    """

    dt: float
    acceleration: np.ndarray | None = None
    velocity: np.ndarray | None = None
    displacement: np.ndarray | None = None
    t0: float = 0.0
    name: str = "sampled"
    meta: dict[str, Any] = field(default_factory=dict)
    kind: str = field(default="sampled", init=False, repr=False)

    def __post_init__(self) -> None:
        check_positive("dt", self.dt, "[s]")
        check_real("t0", self.t0, "[s]")
        n = None
        for name, unit in (("acceleration", "[m/s^2]"), ("velocity", "[m/s]"), ("displacement", "[m]")):
            v = getattr(self, name)
            if v is None:
                continue
            arr = as_finite_array(name, v, unit)
            if arr.ndim != 1:
                raise InputError(f"{name} must be a 1-D array of samples, got shape {arr.shape}")
            if arr.size < 2:
                raise InputError(f"{name} needs at least 2 samples, got {arr.size}")
            if n is not None and arr.size != n:
                raise InputError(
                    f"sampled arrays have mismatched lengths ({n} and {arr.size} for {name}); give arrays of "
                    f"the same length on the same time grid"
                )
            n = arr.size
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        if self.acceleration is None and self.displacement is None:
            raise InputError("a SampledSignal needs acceleration [m/s^2] or displacement [m] samples")

    @classmethod
    def from_arrays(cls, t, *, acceleration=None, velocity=None, displacement=None, name="sampled",
                    meta=None, rtol: float = 1e-6) -> SampledSignal:
        """Build from a time array (must be uniform to ``rtol``) and sample arrays of the same length.

        Parameters
        ----------
        t : array_like
            Sample times [s], strictly increasing and uniform.
        acceleration, velocity, displacement : array_like, optional
            Samples [m/s^2], [m/s], [m].
        name : str, optional
            Label [-].
        meta : dict, optional
            Provenance [-].
        rtol : float, optional
            Allowed relative spread of the sample interval [-].

        Returns
        -------
        SampledSignal
        """
        t = as_finite_array("t", t, "[s]")
        if t.ndim != 1 or t.size < 2:
            raise InputError(f"t must be a 1-D array with at least 2 samples, got shape {t.shape}")
        d = np.diff(t)
        if np.any(d <= 0):
            raise InputError("t must be strictly increasing (found a repeated or decreasing time)")
        dt = float(np.mean(d))
        if np.max(np.abs(d - dt)) > rtol * dt:
            raise InputError(
                f"t is not uniformly sampled (intervals {d.min():g}..{d.max():g} s); resample it onto a uniform "
                f"grid first (e.g. numpy.interp)"
            )
        for name_, arr in (("acceleration", acceleration), ("velocity", velocity), ("displacement", displacement)):
            if arr is not None and np.asarray(arr).shape != t.shape:
                raise InputError(
                    f"{name_} has shape {np.asarray(arr).shape} but t has shape {t.shape}; they must match"
                )
        return cls(dt=dt, t0=float(t[0]), acceleration=acceleration, velocity=velocity,
                   displacement=displacement, name=name, meta=dict(meta or {}))

    @property
    def n(self) -> int:
        """Number of samples [-]."""
        for v in (self.acceleration, self.displacement, self.velocity):
            if v is not None:
                return int(v.size)
        raise AssertionError("unreachable")  # pragma: no cover

    @property
    def duration(self) -> float:
        """Time span covered by the samples [s]."""
        return (self.n - 1) * float(self.dt)

    @property
    def time(self) -> np.ndarray:
        """Sample times [s]."""
        return float(self.t0) + float(self.dt) * np.arange(self.n)

    @property
    def nyquist(self) -> float:
        """Nyquist frequency of the sampling [Hz]."""
        return 0.5 / float(self.dt)


@dataclass(frozen=True, kw_only=True)
class WhiteNoise(Excitation):
    """Band-limited Gaussian white-noise base acceleration with a one-sided PSD level (paper section 3.2).

    Parameters
    ----------
    psd : float
        One-sided PSD level G0 [(m/s^2)^2/Hz], > 0. Use :meth:`from_g2` for a level in g^2/Hz (the paper:
        9.8e-4 g^2/Hz).
    band : float
        Upper band edge B [Hz], > 0 (the paper: 2000 Hz). The band is [0, B].
    seed : int or numpy.random.Generator, optional
        Seed or generator for the random samples [-]; default 1, the same default as every random process of
        magspring, so a run is reproducible whether or not a seed is given.
    sample_rate : float, optional
        Sample rate [Hz] of the synthesised record; default ``2.5 B``. Must exceed ``2 B`` (Nyquist).

    Notes
    -----
    Synthesis: white Gaussian samples at ``sample_rate`` are transformed to the frequency domain, every bin above
    ``B`` is zeroed, and the spectrum is scaled so that the one-sided PSD in the band equals ``G0`` exactly in
    expectation (RMS ``sqrt(G0 B)``).
    """

    psd: float
    band: float
    seed: int | np.random.Generator = 1
    sample_rate: float | None = None
    kind: str = field(default="noise", init=False, repr=False)

    def __post_init__(self) -> None:
        check_positive("psd", self.psd, "[(m/s^2)^2/Hz]")
        check_positive("band", self.band, "[Hz]")
        if self.sample_rate is not None:
            fs = check_positive("sample_rate", self.sample_rate, "[Hz]")
            if fs <= 2.0 * float(self.band):
                raise InputError(
                    f"band {self.band:g} Hz is above the Nyquist rate of the sample rate {fs:g} Hz "
                    f"(Nyquist {fs / 2:g} Hz); raise sample_rate above {2 * self.band:g} Hz or lower the band"
                )
        check_seed(self.seed)

    @classmethod
    def from_g2(cls, level_g2_per_hz: float, band: float, seed=1, sample_rate: float | None = None) -> WhiteNoise:
        """Build from a level in g^2/Hz (g = 9.80665 m/s^2).

        Parameters
        ----------
        level_g2_per_hz : float
            One-sided PSD level [g^2/Hz], > 0 (the paper: 9.8e-4 g^2/Hz); multiplied by g^2 to get ``psd``.
        band : float
            Upper band edge B [Hz].
        seed : int or numpy.random.Generator, optional
            Seed or generator [-] (default 1).
        sample_rate : float, optional
            Sample rate [Hz] (default ``2.5 B``).

        Returns
        -------
        WhiteNoise

        Examples
        --------
        >>> round(WhiteNoise.from_g2(9.8e-4, band=2000.0, seed=1).psd, 4)  # [(m/s^2)^2/Hz]
        0.0942
        """
        lv = check_positive("psd", level_g2_per_hz, "[g^2/Hz]")
        return cls(psd=lv * G * G, band=band, seed=seed, sample_rate=sample_rate)

    @property
    def fs(self) -> float:
        """Sample rate [Hz]."""
        return float(self.sample_rate) if self.sample_rate is not None else 2.5 * float(self.band)

    @property
    def rms(self) -> float:
        """Expected RMS acceleration ``sqrt(G0 B)`` [m/s^2]."""
        return math.sqrt(float(self.psd) * float(self.band))

    def samples_for(self, duration: float) -> int:
        """Number of samples ``ceil(duration fs) + 1`` of a record of ``duration`` [s], checked before allocating.

        Parameters
        ----------
        duration : float
            Length of the record [s], > 0.

        Returns
        -------
        int
            Samples [-].

        Raises
        ------
        InputError
            If the record would exceed :data:`MAX_RECORD_SAMPLES` (the message gives the samples, the bytes and
            the fix: a shorter duration, or a lower band / sample rate).
        """
        dur = check_positive("duration", duration, "[s]")
        fs = self.fs
        n = math.ceil(dur * fs) + 1 if math.isfinite(dur * fs) else math.inf
        return check_record_size(
            n, f"a white-noise record of {dur:g} s at {fs:g} Hz (band {float(self.band):g} Hz)",
            f"shorten the duration (at most {(MAX_RECORD_SAMPLES - 1) / fs:.4g} s at this rate), or lower the band "
            f"and sample_rate",
        )

    def sample(self, duration: float) -> SampledSignal:
        """Synthesise ``duration`` [s] of the noise as a :class:`SampledSignal` (acceleration samples).

        Parameters
        ----------
        duration : float
            Length of the record [s], > 0; ``ceil(duration fs) + 1`` samples are drawn from ``seed``.

        Returns
        -------
        SampledSignal

        Raises
        ------
        InputError
            If the record would exceed :data:`MAX_RECORD_SAMPLES` samples (see :meth:`samples_for`); nothing is
            allocated then.
        """
        dur = check_positive("duration", duration, "[s]")
        n = self.samples_for(dur)
        fs = self.fs
        rng = rng_from_seed(self.seed)
        # synthesise on an FFT-friendly length and keep the first n samples (the process is stationary)
        nfft = sp_fft.next_fast_len(n, real=True)
        x = rng.standard_normal(nfft)
        spec = sp_fft.rfft(x)
        f = sp_fft.rfftfreq(nfft, 1.0 / fs)
        spec[f > float(self.band)] = 0.0
        spec[0] = 0.0
        # white unit-variance samples have one-sided PSD 2/fs; scale to G0
        scale = math.sqrt(float(self.psd) * fs / 2.0)
        a = sp_fft.irfft(spec, nfft)[:n] * scale
        return SampledSignal(
            dt=1.0 / fs,
            acceleration=a,
            name=f"white noise {self.psd:.4g} (m/s^2)^2/Hz, 0-{self.band:g} Hz",
            meta={
                "psd_m2_s4_per_Hz": float(self.psd),
                "band_Hz": float(self.band),
                "sample_rate_Hz": fs,
                "seed": self.seed if not isinstance(self.seed, np.random.Generator) else "Generator",
                "psd_convention": "one-sided, per Hz",
            },
        )


@dataclass(frozen=True, kw_only=True)
class Combined(Excitation):
    """Sum of a sinusoid and a sampled base acceleration (the paper's ``a cos(wt) + W(t)``).

    Build it with :func:`combine`.

    Parameters
    ----------
    sine : Sinusoid
        Harmonic part [-].
    sampled : SampledSignal
        Sampled base acceleration [-].
    """


    sine: Sinusoid
    sampled: SampledSignal
    kind: str = field(default="combined", init=False, repr=False)


def combine(sine: Sinusoid, sampled: SampledSignal | WhiteNoise, duration: float | None = None) -> Combined:
    """The paper's ``a cos(w t) + W(t)``: a sinusoid plus sampled (or noise) base acceleration.

    Parameters
    ----------
    sine : Sinusoid
        Harmonic part [-].
    sampled : SampledSignal or WhiteNoise
        Random or measured part (acceleration samples required) [-].
    duration : float, optional
        Duration [s] to synthesise when ``sampled`` is a :class:`WhiteNoise`.

    Returns
    -------
    Combined
    """
    if isinstance(sampled, WhiteNoise):
        if duration is None:
            raise InputError("combine(sine, WhiteNoise) needs a duration [s] to synthesise the noise")
        sampled = sampled.sample(duration)
    if sampled.acceleration is None:
        raise InputError("the sampled part of a combined excitation needs acceleration samples [m/s^2]")
    return Combined(sine=sine, sampled=sampled)
