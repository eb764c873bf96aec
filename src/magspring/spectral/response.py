"""Random response in closed form: output PSDs, RMS values, ISO 2631 a_w and mean powers of a linear model.

PSD convention (as everywhere in magspring): **one-sided**, per Hz in time, per cycle/m in space (ISO 8608's
``G_d(n)`` [m^3]); a variance is the integral of its one-sided PSD over ``f > 0``. At constant speed ``V`` a road
``G_d(n)`` is ``G_z(f) = G_d(f / V) / V`` [m^2/Hz] under each contact. For inputs ``z_i`` with cross-spectra
``S_ij = E[z_i conj(z_j)]`` an output with transfer functions ``H_ki`` has ``G_k = Re sum_ij H_ki S_ij conj(H_kj)``
(Newland, *An Introduction to Random Vibrations, Spectral and Wavelet Analysis*, 3rd ed., ch. 7). A contact
``offset`` metres behind the first meets the same track ``tau = offset / V`` later: ``S_ij = G_z e^{-i 2 pi f
(tau_i - tau_j)}`` on one track and that times the tracks' coherence ``gamma(n)`` between the two tracks.

Mean powers are sums of weighted variances (:class:`~magspring.spectral.linear.LinearModel`); ``a_w`` is the RMS
of the acceleration weighted in the frequency domain, ``sqrt(int |W_k(f)|^2 G_a(f) df)`` (ISO 2631-1:1997, 6.4.2
and Annex A: the weighting's band limits included).

Quadrature: Simpson's rule in ``ln f`` on a geometric grid fine enough for the least-damped mode (``d ln f <=
min(0.005, zeta_min / 10)``). Over an unbounded band the grid spans three decades beyond the slowest and the
fastest mode and each output's tail beyond it is integrated in closed form from its power law there; a tail that
does not converge (a rigid base on a w = 2 road puts infinite mean power into a 1-DOF model; a tyre damper on a
white road velocity dissipates without bound) gives ``inf`` and a note. For w = 2 and a quarter car without tyre
damping the mean dissipated power equals the road bound ``pi^2 k_t G_d(n0) n0^2 V`` (Zuo & Zhang, 2013) over an
unbounded band; a finite band loses the share :attr:`SpectralResponse.band_deficit` of it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from magspring._validate import check_positive
from magspring.errors import InputError
from magspring.spectral.linear import LinearModel, linearise

__all__ = ["SpectralResponse", "frequency_grid", "lyapunov_variances", "profile_response", "road_response",
           "white_noise_response"]

_DECADES = 3.0
_WEIGHTED = ("body_acceleration", "heave_acceleration")


@dataclass(frozen=True, kw_only=True, eq=False)
class SpectralResponse:
    """Stationary random response of a :class:`~magspring.spectral.linear.LinearModel` (module docstring).

    Parameters
    ----------
    model : LinearModel
        The model [-].
    frequency : ndarray
        Quadrature grid [Hz].
    psd : dict of str to ndarray
        One-sided PSD of every output on ``frequency`` [output unit^2/Hz].
    variance : dict of str to float
        Variance of every output [output unit^2] (``inf`` where it diverges).
    powers : dict of str to float
        Mean of every named power [W].
    a_w : dict of str to float
        ISO 2631-1 W_k-weighted RMS of each body acceleration output [m/s^2].
    excitation : dict
        What drove it (kind, level, waviness, speed, band) [SI].
    bound : float or None
        The road bound (or the white-noise bound ``m G_a / 4``) [W], None where none applies.
    band_deficit : float or None
        Share of the unbounded band's mean dissipated power that the finite band misses [-] (None: unbounded).
    notes : tuple of str
        Divergent tails and other caveats [-].
    """

    model: LinearModel
    frequency: np.ndarray
    psd: dict[str, np.ndarray]
    variance: dict[str, float]
    powers: dict[str, float]
    a_w: dict[str, float]
    excitation: dict[str, Any]
    bound: float | None = None
    band_deficit: float | None = None
    notes: tuple[str, ...] = ()
    weighted_psd: dict[str, np.ndarray] = field(default_factory=dict)

    def rms(self, output: str) -> float:
        """RMS of ``output`` [its unit].

        Parameters
        ----------
        output : str
            Output name [-].
        """
        self.model.output_index(output)
        return math.sqrt(self.variance[output])

    def summary(self) -> dict[str, Any]:
        """The response in the time-domain summary's names (``mean_load_power_W``, ``a_w_m_s2``,
        ``rms_travel_m``, ``rms_dynamic_tyre_force_N``...) [SI]; keys a model has no output for are absent."""
        out: dict[str, Any] = {}
        p = self.powers
        for key, name in (("mean_load_power_W", "load_power"), ("mean_electrical_power_W", "electrical_power"),
                          ("mean_mechanical_power_W", "mechanical_power"), ("mean_tyre_power_W", "tyre_power"),
                          ("mean_total_dissipation_W", "dissipated_power")):
            if name in p:
                out[key] = p[name]
        if "body_acceleration" in self.a_w:
            out["a_w_m_s2"] = self.a_w["body_acceleration"]
        for key, name in (("rms_body_acceleration_m_s2", "body_acceleration"), ("rms_travel_m", "suspension_travel"),
                          ("rms_travel_m", "gap"), ("rms_dynamic_tyre_force_N", "tyre_force"),
                          ("rms_coil_current_A", "coil_current"), ("rms_relative_velocity_m_s", "relative_velocity")):
            if name in self.variance:
                out[key] = math.sqrt(self.variance[name])
        if self.bound is not None:
            out["bound_W"] = self.bound
        if self.band_deficit is not None:
            out["band_deficit"] = self.band_deficit
        return out

    def to_dataframe(self):
        """The output PSDs on the frequency grid [unit^2/Hz], one column per output, indexed by ``f`` [Hz].

        Returns
        -------
        pandas.DataFrame
        """
        import pandas as pd

        df = pd.DataFrame({k: v for k, v in self.psd.items()}, index=pd.Index(self.frequency, name="frequency_Hz"))
        df.attrs.update({"psd_convention": "one-sided, per Hz", "units": {k: f"({u})^2/Hz" for k, u in
                                                                         self.model.units.items()},
                         "excitation": dict(self.excitation)})
        return df


def lyapunov_variances(model: LinearModel, *, velocity_psd: float | None = None,
                       acceleration_psd: float | None = None) -> dict[str, float] | None:
    """Output variances under a white input velocity (a w = 2 road) or a white input acceleration, from the
    Lyapunov equation, exactly (no quadrature) [output unit^2].

    With the input's velocity ``w`` white of one-sided PSD ``G_v`` (two-sided intensity ``q = G_v / 2``), the
    states about their static response to the input, ``x~ = x + A^-1 B0 u``, obey ``x~' = A x~ + (B1 + A^-1 B0) w``,
    so ``A P + P A' + q b b' = 0`` and ``var(y) = C P C'`` when ``C A^-1 B0 = D0`` (no static gain from the
    input's displacement) and nothing feeds the white input straight through (``D1 = 0``). A white acceleration
    drives ``B2`` alike. (Lin, *Probabilistic Theory of Structural Dynamics*, 1967, ch. 5; Newland ch. 7.)

    Parameters
    ----------
    model : LinearModel
        One input [-].
    velocity_psd : float, optional
        One-sided PSD of the white input velocity [(m/s)^2/Hz] (a w = 2 ISO road: ``4 pi^2 G_d(n0) n0^2 V``).
    acceleration_psd : float, optional
        One-sided PSD of the white input acceleration [(m/s^2)^2/Hz].

    Returns
    -------
    dict of str to float or None
        The variance of every output; ``inf`` for an output the white input reaches directly or through a
        static gain; None when the model's form does not allow the closed form (several inputs, a velocity input
        with an acceleration term, an unstable ``A``).
    """
    import scipy.linalg

    if (velocity_psd is None) == (acceleration_psd is None) or len(model.inputs) != 1 or not model.stable():
        return None
    A, B, C, D = model.A, model.B, model.C, model.D
    if velocity_psd is not None:
        if np.any(B[2] != 0.0) or np.any(D[2] != 0.0):
            return None
        G = np.linalg.solve(A, B[0])
        b = B[1] + G
        q = 0.5 * float(velocity_psd)
        gain = C @ G - D[0]  # static gain from the displacement: y = C x~ - (C A^-1 B0 - D0) u + D1 w
        direct = D[1]
    else:
        if np.any(B[0] != 0.0) or np.any(B[1] != 0.0) or np.any(D[0] != 0.0) or np.any(D[1] != 0.0):
            return None
        b = B[2]
        q = 0.5 * float(acceleration_psd)
        gain = np.zeros((C.shape[0], 1))
        direct = D[2]
    P = scipy.linalg.solve_continuous_lyapunov(A, -q * (b @ b.T))
    var = np.einsum("pn,nm,pm->p", C, P, C)
    scale = np.abs(C) @ np.sqrt(np.abs(np.diag(P))) + 1e-300
    infinite = (np.abs(gain[:, 0]) > 1e-9 * scale) | (direct[:, 0] != 0.0)
    return {o: (math.inf if infinite[k] else float(max(var[k], 0.0))) for k, o in enumerate(model.outputs)}


def _model(system) -> LinearModel:
    return system if isinstance(system, LinearModel) else linearise(system)


def frequency_grid(model: LinearModel, band: tuple[float, float] | None = None, *,
                   resolution: float | None = None) -> np.ndarray:
    """Geometric quadrature grid for ``model`` (module docstring) [Hz].

    Parameters
    ----------
    model : LinearModel
        [-].
    band : (float, float), optional
        ``(low, high)`` [Hz]; default three decades beyond the model's slowest and fastest modes.
    resolution : float, optional
        Step in ``ln f`` [-] (default ``min(0.005, zeta_min / 10)``).

    Returns
    -------
    ndarray
        An odd number of frequencies (for Simpson's rule) [Hz].
    """
    lam = np.linalg.eigvals(model.A)
    mag = np.abs(lam[np.abs(lam) > 0])
    if mag.size == 0:
        raise InputError("the model has no non-zero eigenvalue to place a frequency grid; give band=")
    cplx = lam[np.abs(lam.imag) > 1e-12 * np.abs(lam)]
    zmin = float(np.min(-cplx.real / np.abs(cplx))) if cplx.size else 1.0
    d = min(0.005, max(zmin, 1e-4) / 10.0) if resolution is None else check_positive("resolution", resolution, "[-]")
    if band is None:
        lo = float(mag.min()) / (2 * math.pi) * 10 ** -_DECADES
        hi = float(mag.max()) / (2 * math.pi) * 10**_DECADES
    else:
        lo, hi = (float(x) for x in band)
        if not (0.0 < lo < hi and math.isfinite(hi)):
            raise InputError(f"band must be (low, high) with 0 < low < high [Hz], got {band!r}")
    n = max(int(math.ceil(math.log(hi / lo) / d)), 8)
    n += n % 2  # an even number of intervals
    return np.geomspace(lo, hi, n + 1)


def _simpson_log(f: np.ndarray, g: np.ndarray) -> np.ndarray:
    """Simpson's rule of ``int g df = int g f d(ln f)`` on a geometric grid with an even number of intervals."""
    h = math.log(f[-1] / f[0]) / (f.size - 1)
    y = g * f[:, None] if g.ndim == 2 else g * f
    w = np.ones(f.size)
    w[1:-1:2] = 4.0
    w[2:-1:2] = 2.0
    return (h / 3.0) * np.tensordot(w, y, axes=(0, 0))


def _tails(f: np.ndarray, g: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Closed-form integrals of each column's power-law tail below ``f[0]`` and above ``f[-1]`` (inf if the
    tail diverges)."""
    def side(i0: int, i1: int, upper: bool) -> np.ndarray:
        g0, g1 = g[i0], g[i1]
        with np.errstate(divide="ignore", invalid="ignore"):
            p = np.log(g1 / g0) / math.log(f[i1] / f[i0])
            edge = g[-1] * f[-1] if upper else g[0] * f[0]
            val = np.where(upper, -edge / (p + 1.0), edge / (p + 1.0))
        conv = (p < -1.0) if upper else (p > -1.0)
        out = np.where(conv, val, np.inf)
        return np.where((g0 <= 0.0) & (g1 <= 0.0), 0.0, out)

    return side(1, 0, False), side(-2, -1, True)


def _respond(model: LinearModel, f: np.ndarray, S: np.ndarray, *, tails: bool,
             weighting: str = "Wk") -> tuple[dict, dict, dict, dict, list[str]]:
    """Output PSDs and variances for input cross-spectra ``S[f, i, j]`` [m^2/Hz] on grid ``f``."""
    from magspring.metrics.weighting import weighting as wmag

    H = model.frf(f)
    if S.shape[1] == 1:
        G = (np.abs(H[:, :, 0]) ** 2) * S[:, 0, 0].real[:, None]
    else:
        G = np.einsum("fki,fij,fkj->fk", H, S, np.conj(H)).real
    G = np.maximum(G, 0.0)
    var = _simpson_log(f, G)
    notes: list[str] = []
    if tails:
        lo, hi = _tails(f, G)
        var = var + lo + hi
        bad = [model.outputs[k] for k in range(G.shape[1]) if not math.isfinite(var[k])]
        if bad:
            notes.append(f"over an unbounded band the variance of {', '.join(bad)} diverges (the integrand's tail "
                         f"does not fall fast enough); give a finite band")
    psd = {o: G[:, k] for k, o in enumerate(model.outputs)}
    variance = {o: float(var[k]) for k, o in enumerate(model.outputs)}
    w2 = wmag(f, weighting) ** 2
    aw, wpsd = {}, {}
    for o in model.outputs:
        if o in _WEIGHTED or o.startswith("body_acceleration:"):
            gw = psd[o] * w2
            wpsd[o] = gw
            aw[o] = math.sqrt(float(_simpson_log(f, gw)))  # W_k's band limits make both tails vanish
    return psd, variance, aw, wpsd, notes


def _powers(model: LinearModel, variance: dict[str, float]) -> dict[str, float]:
    out = {}
    for name, terms in model.powers.items():
        tot = 0.0
        for o, w in terms:
            if w != 0.0:
                tot += w * variance[o]
        out[name] = float(tot)
    return out


def _road_level(road: str | None, gd0: float | None) -> tuple[float, str]:
    from magspring.excitation.iso8608 import iso8608_gd0

    if (road is None) == (gd0 is None):
        raise InputError("give exactly one of road (ISO 8608 class 'A'..'H') or gd0 (Gd(n0) [m^3])")
    if road is not None:
        return iso8608_gd0(road), f"ISO 8608 class {str(road).strip().upper()}"
    g = check_positive("gd0", gd0, "[m^3]")
    return g, f"Gd(n0) = {g:.4g} m^3"


def _cross(model: LinearModel, f: np.ndarray, Gz: np.ndarray, speed: float, coherence) -> np.ndarray:
    m = len(model.inputs)
    if m == 1:
        return Gz[:, None, None].astype(complex)
    tau = np.asarray(model.offsets) / speed
    sides = np.asarray(model.sides)
    om = 2 * math.pi * f
    gam = np.ones_like(f) if coherence is None else np.asarray(coherence(f / speed), dtype=float)
    if gam.shape != f.shape or not np.all(np.isfinite(gam)) or np.any(gam < 0.0) or np.any(gam > 1.0 + 1e-12):
        raise InputError("coherence(n) must return one value in [0, 1] per spatial frequency [-]")
    coh = np.where(sides[:, None] == sides[None, :], 1.0, gam[:, None, None])
    return np.exp(-1j * om[:, None, None] * (tau[:, None] - tau[None, :])[None]) * coh * Gz[:, None, None]


def _bound(model: LinearModel, gd: float, speed: float, n0: float, waviness: float) -> float | None:
    kt = model.meta.get("tyre_stiffness_N_per_m")
    if kt is None or len(model.inputs) != 1 or abs(waviness - 2.0) > 1e-12:
        return None
    from magspring.metrics.bound import road_bound

    return road_bound(gd0=gd, speed=speed, tyre_stiffness=kt, n0=n0)


def road_response(system, road: str | None = None, *, speed: float, gd0: float | None = None,
                  waviness: float = 2.0, band: tuple[float, float] | None = None, coherence="isotropic",
                  n0: float = 0.1, weighting: str = "Wk", resolution: float | None = None) -> SpectralResponse:
    """Response of a linear model (or a system, linearised) to an ISO 8608 road at constant speed (module
    docstring).

    Parameters
    ----------
    system : LinearModel or PhysicalModel, PaperModel, QuarterCar, HalfCar, FullCar
        The model; a system is linearised at its static point (:func:`~magspring.spectral.linear.linearise`) [-].
    road : str, optional
        ISO 8608 class 'A'..'H' (its geometric-mean level) [-]; or give ``gd0``.
    speed : float
        Constant speed V [m/s], > 0.
    gd0 : float, optional
        Level ``G_d(n0)`` [m^3] (one-sided, per cycle/m).
    waviness : float, optional
        ISO 8608 waviness w [-] (``G_d(n) = G_d(n0) (n / n0)^-w``; any w > 0).
    band : (float, float), optional
        Spatial-frequency band of the road [cycle/m]; default unbounded (the band deficit of a finite band is
        reported against it).
    coherence : {"isotropic", "same"} or callable, optional
        Coherence ``gamma(n)`` between a full car's left and right tracks [-]: the isotropic surface at the car's
        track width (:func:`magspring.roads.isotropic_coherence`), one track under both sides, or a callable of
        ``n`` [cycle/m].
    n0 : float, optional
        Reference spatial frequency [cycle/m].
    weighting : str, optional
        ISO 2631-1 weighting of the body accelerations [-] (default ``"Wk"``).
    resolution : float, optional
        Step in ``ln f`` of the quadrature grid [-] (:func:`frequency_grid`).

    Returns
    -------
    SpectralResponse
        With ``bound`` the road bound of a quarter car on a w = 2 road [W].
    """
    model = _model(system)
    v = check_positive("speed", speed, "[m/s]")
    gd, label = _road_level(road, gd0)
    w = check_positive("waviness", waviness, "[-]")
    n0 = check_positive("n0", n0, "[cycle/m]")
    coh = _coherence(model, coherence, w)
    notes: list[str] = []

    def solve(fband):
        f = frequency_grid(model, fband, resolution=resolution)
        Gz = gd * (f / v / n0) ** (-w) / v
        return (f, *_respond(model, f, _cross(model, f, Gz, v, coh), tails=fband is None, weighting=weighting))

    f, psd, var, aw, wpsd, nt = solve(None if band is None else (band[0] * v, band[1] * v))
    notes += nt
    deficit = None
    if band is not None:
        lo, hi = (float(x) for x in band)
        if not (0.0 < lo < hi and math.isfinite(hi)):
            raise InputError(f"band must be (low, high) with 0 < low < high [cycle/m], got {band!r}")
        full = _powers(model, solve(None)[2])
        here = _powers(model, var)
        tot = full.get("dissipated_power", math.nan)
        if math.isfinite(tot) and tot > 0:
            deficit = 1.0 - here["dissipated_power"] / tot
            notes.append(f"the band {lo:g}-{hi:g} cycle/m ({lo * v:.3g}-{hi * v:.3g} Hz) carries "
                         f"{100 * (1 - deficit):.4g} % of the unbounded band's mean dissipated power")
    if len(model.inputs) > 1 and coh is not None:
        notes.append("left and right tracks partly coherent (isotropic surface)" if coherence == "isotropic"
                     else "left and right tracks with the given coherence")
    bound = _bound(model, gd, v, n0, w)
    return SpectralResponse(
        model=model, frequency=f, psd=psd, variance=var, powers=_powers(model, var), a_w=aw, weighted_psd=wpsd,
        excitation={"kind": "ISO 8608 road", "level": label, "gd0_m3": gd, "waviness": w, "speed_m_per_s": v,
                    "band_cycle_per_m": None if band is None else tuple(float(x) for x in band), "n0": n0,
                    "psd_convention": "one-sided; G_z(f) = G_d(f/V)/V [m^2/Hz]"},
        bound=bound, band_deficit=deficit, notes=tuple(notes))


def _coherence(model: LinearModel, coherence, waviness: float):
    if len(set(model.sides)) < 2:
        return None
    if callable(coherence):
        return coherence
    if coherence == "same":
        return None
    if coherence != "isotropic":
        raise InputError(f"coherence must be 'isotropic', 'same' or a callable gamma(n), got {coherence!r}")
    from magspring.excitation.two_track import isotropic_coherence

    width = _track_width(model)
    return lambda n: isotropic_coherence(n, width, waviness)


def _track_width(model: LinearModel) -> float:
    """Track width of a full car's model from its corners' lateral levers [m] (the front axle's)."""
    lev = model.meta.get("lever_y")
    if lev is None:
        raise InputError("this model has two tracks but no lateral levers; pass coherence= a callable gamma(n)")
    sides = np.asarray(model.sides)
    ly = np.asarray(lev, dtype=float)
    return float(np.max(ly[sides == 0]) - np.min(ly[sides == 1]))


def white_noise_response(system, *, psd: float, band: tuple[float, float] | None = None,
                         weighting: str = "Wk") -> SpectralResponse:
    """Response to a white base (or road) acceleration of one-sided PSD ``G_a`` (the paper's 0-2 kHz noise)
    (module docstring).

    Parameters
    ----------
    system : LinearModel or a system
        [-].
    psd : float
        One-sided PSD ``G_a`` of the base acceleration [(m/s^2)^2/Hz].
    band : (float, float), optional
        Band of the noise [Hz] (default unbounded; the paper's is 0-2000 Hz: give ``(f_low, 2000)`` with a small
        ``f_low`` > 0).
    weighting : str, optional
        ISO 2631-1 weighting [-].

    Returns
    -------
    SpectralResponse
        With ``bound`` = ``m G_a / 4`` for a 1-DOF model over an unbounded band (Crandall & Mark 1963) [W].
    """
    model = _model(system)
    ga = check_positive("psd", psd, "[(m/s^2)^2/Hz]")
    if band is not None:
        lo, hi = (float(x) for x in band)
        if not (0.0 < lo < hi and math.isfinite(hi)):
            raise InputError(f"band must be (low, high) with 0 < low < high [Hz], got {band!r}")
    f = frequency_grid(model, band)
    Gu = ga / (2 * math.pi * f) ** 4
    S = Gu[:, None, None] * np.ones((1, len(model.inputs), len(model.inputs)))
    psd_, var, aw, wpsd, notes = _respond(model, f, S.astype(complex), tails=band is None, weighting=weighting)
    m = model.meta.get("mass_kg")
    bound = m * ga / 4.0 if (m is not None and band is None) else None
    return SpectralResponse(model=model, frequency=f, psd=psd_, variance=var, powers=_powers(model, var), a_w=aw,
                            weighted_psd=wpsd, excitation={"kind": "white base acceleration", "psd_m2_s4_per_Hz": ga,
                                                           "band_Hz": band, "psd_convention": "one-sided"},
                            bound=bound, notes=tuple(notes))


def profile_response(system, profile, *, speed: float, segment_length: float | None = None,
                     weighting: str = "Wk") -> SpectralResponse:
    """Response to a measured (or any) road profile through its Welch PSD estimate, at constant speed.

    Parameters
    ----------
    system : LinearModel or a system
        [-]. A body car gets the one track under every contact (coherence 1).
    profile : RoadProfile
        Uniformly sampled profile [-].
    speed : float
        Constant speed V [m/s], > 0.
    segment_length : float, optional
        Welch segment length [m] (:func:`magspring.roads.profile_psd`; default a quarter of the profile).
    weighting : str, optional
        ISO 2631-1 weighting [-].

    Returns
    -------
    SpectralResponse
        On the estimate's frequencies ``n V`` (no tails: the record's own band), with ``bound`` the realised
        road bound for a quarter car (:func:`magspring.metrics.bound.realised_road_bound`) [W].
    """
    from magspring.excitation.iso8608 import profile_psd
    from magspring.excitation.roads import RoadProfile

    model = _model(system)
    if not isinstance(profile, RoadProfile):
        raise InputError(f"profile must be a RoadProfile, got {type(profile).__name__}")
    v = check_positive("speed", speed, "[m/s]")
    n, gd = profile_psd(profile, segment_length=segment_length)
    keep = n > 0
    n, gd = n[keep], gd[keep]
    f = n * v
    S = _cross(model, f, gd / v, v, None)
    H = model.frf(f)
    G = np.maximum(np.einsum("fki,fij,fkj->fk", H, S, np.conj(H)).real, 0.0)
    from scipy.integrate import trapezoid

    from magspring.metrics.weighting import weighting as wmag

    def integ(y):
        return trapezoid(y, f, axis=0)

    var_arr = integ(G)
    psd = {o: G[:, k] for k, o in enumerate(model.outputs)}
    var = {o: float(var_arr[k]) for k, o in enumerate(model.outputs)}
    w2 = wmag(f, weighting) ** 2
    aw = {o: math.sqrt(float(integ(psd[o] * w2))) for o in model.outputs
          if o in _WEIGHTED or o.startswith("body_acceleration:")}
    bound = None
    kt = model.meta.get("tyre_stiffness_N_per_m")
    if kt is not None and len(model.inputs) == 1:
        from magspring.metrics.bound import realised_road_bound

        bound = realised_road_bound(profile.distance, profile.elevation, speed=v, tyre_stiffness=kt)
    return SpectralResponse(model=model, frequency=f, psd=psd, variance=var, powers=_powers(model, var), a_w=aw,
                            excitation={"kind": "road profile (Welch estimate)", "profile": profile.name,
                                        "speed_m_per_s": v, "band_Hz": (float(f[0]), float(f[-1])),
                                        "psd_convention": "one-sided; G_z(f) = G_d(f/V)/V [m^2/Hz]"},
                            bound=bound, notes=("the record's own band: no tails beyond its lowest and highest "
                                                "resolved frequency",))

