"""Simulation results: a frozen record with status, named signals, summary metrics and the energy ledger."""

from __future__ import annotations

import html
import math
import sys
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from magspring.errors import InputError

__all__ = ["FLAGS", "SIGNALS", "STATUSES", "EnergyLedger", "SimulationResult"]

SIGNALS: dict[str, tuple[str, str]] = {
    "gap": ("m", "gap between the bottom fixed magnet and the moving magnet"),
    "velocity": ("m/s", "relative (suspension) velocity, d(gap)/dt"),
    "relative_acceleration": ("m/s^2", "relative acceleration d2(gap)/dt2 (the paper's response acceleration)"),
    "base_acceleration": ("m/s^2", "base (frame or road) acceleration"),
    "body_acceleration": ("m/s^2", "absolute acceleration of the supported (sprung) mass"),
    "excitation": ("m/s^2", "excitation value as it enters the equation (paper: a(t) of Eq. 10)"),
    "electrical_power": ("W", "electrical dissipation (c_e v^2, or i^2 (R_c + R_L) with inductance)"),
    "mechanical_power": ("W", "mechanical damping dissipation c_m v^2"),
    "eq11_power": ("W", "paper Eq. (11) as printed: -m a int(a) dt - m a dy/dt"),
    "eq13_power_gap": ("W", "paper Eq. (13) as printed with y = gap"),
    "eq13_power_deviation": ("W", "paper Eq. (13) as printed with y = deviation from equilibrium"),
    "input_power": ("W", "power delivered by the excitation (ledger input)"),
    "damping_coefficient": ("N s/m", "instantaneous damping coefficient"),
    "eq9_radicand": ("1/s^2", "radicand of the paper's Eq. (9), (F_mag + F_magTop)/(m y)"),
    "load_power": ("W", "power into the load resistor i^2 R_L"),
    "magnetic_force": ("N", "net spring force on the moving part (positive up)"),
    "base_velocity": ("m/s", "base velocity (the paper's int(a) dt)"),
    "tyre_force": ("N", "dynamic tyre force (tyre force minus static load)"),
    "tyre_contact": ("-", "1 while the tyre touches the road"),
    "unsprung_displacement": ("m", "wheel displacement from its static position"),
    "road_displacement": ("m", "base / road elevation under the tyre"),
    "coil_current": ("A", "coil current"),
    "load_voltage": ("V", "voltage across the load resistor"),
    "weighted_body_acceleration": ("m/s^2", "ISO 2631-1 Wk-weighted body acceleration (causal filter)"),
}
"""Stable signal names -> (unit, description); the order matches the kernels' observable vector."""

STATUSES: dict[str, str] = {
    "ok": "completed the requested duration",
    "contact": "the moving magnet reached a fixed magnet (gap 0 or L); the run stopped there",
    "radicand-negative": "the paper's Eq. (9) radicand turned negative and the rule is 'stop'",
    "step-too-small": "the adaptive step size underflowed",
    "non-finite": "the state became non-finite (diverged)",
    "max-steps": "the step limit was reached before the end",
}

FLAGS: dict[str, str] = {
    "near-contact": (
        "the run completed but came closer to a fixed magnet than the near-contact threshold (simulate's "
        "near_contact, default 1 mm); summary: near_contact, gap_margin_m, near_contact_side, peak_magnetic_force_N"
    ),
    "ledger-open": (
        "the energy ledger does not close: its residual is above LEDGER_OPEN_REL (1 %) of its largest term, so the "
        "integration is too coarse for the powers and energies the run reports (lower rtol, or the RK4 step); "
        "summary: ledger_residual_rel"
    ),
}
"""Warnings a run can carry beside its status (``SimulationResult.flags``) -> meaning."""

LEDGER_OPEN_REL = 1e-2
"""Relative ledger residual [-] above which a run is flagged ``"ledger-open"``. At the default tolerances a run
closes to 1e-7 or better, and RK4 on white noise at its sample rate to ~1e-3; the paper model at rtol 1e-2 leaves
0.5 and at rtol 0.1 17 times the input work unaccounted for."""

_REPR_KEYS: tuple[tuple[str, str, float, str], ...] = (
    # (summary key, label, scale, unit)
    ("mean_electrical_power_W", "mean electrical power", 1.0, "W"),
    ("mean_load_power_W", "mean load power", 1.0, "W"),
    ("mean_input_power_W", "mean input power", 1.0, "W"),
    ("a_w_m_s2", "ISO 2631 a_w", 1.0, "m/s^2"),
    ("rms_body_acceleration_m_s2", "RMS body acceleration", 1.0, "m/s^2"),
    ("max_travel_m", "max travel", 1e3, "mm"),
    ("gap_margin_m", "closest approach to a magnet", 1e3, "mm"),
    ("peak_magnetic_force_N", "peak magnet force", 1e-3, "kN"),
    ("rms_dynamic_tyre_force_N", "RMS dynamic tyre force", 1.0, "N"),
)

_QUARTER_CAR_PLOT: tuple[str, ...] = ("gap", "tyre_force", "body_acceleration", "electrical_power", "road_displacement")
_ONE_DOF_PLOT: tuple[str, ...] = ("excitation", "gap", "relative_acceleration", "body_acceleration", "electrical_power")


def _frozen(cls, /, **values: Any):
    """An instance of the frozen dataclass ``cls`` from the values of all its fields, without ``__init__``.

    A frozen dataclass's ``__init__`` sets each field through ``object.__setattr__`` (~0.2 us a field); the hot
    paths (one per run: :func:`magspring.simulate`, each point of a batch) fill the instance's ``__dict__`` at
    once instead. Only for classes without ``__slots__`` or ``__post_init__``, given every field
    (tests/test_overhead_identity.py checks both for the classes it is used on).
    """
    obj = object.__new__(cls)
    obj.__dict__.update(values)
    return obj


def _in_ipython_kernel() -> bool:
    """True inside a Jupyter (IPython) kernel, where the inline backend displays every open pyplot figure."""
    ipy = sys.modules.get("IPython")
    if ipy is None:
        return False
    try:
        shell = ipy.get_ipython()
    except Exception:  # pragma: no cover - a broken IPython install
        return False
    return shell is not None and getattr(shell, "kernel", None) is not None


@dataclass(frozen=True)
class EnergyLedger:
    """Energy balance over the averaging window [J]: input = dissipated + change of stored energy.

    Attributes
    ----------
    input_work : float
        Work done by the excitation [J].
    mechanical : float
        Mechanical damping dissipation [J].
    electrical : float
        Electrical dissipation (coil + load) [J].
    bump_stops : float
        Dissipation in the end stops [J].
    tyre : float
        Tyre damping dissipation [J] (2-DOF).
    stored_change : float
        Change of kinetic + magnetic + gravitational (+ inductive, tyre, stop) energy [J].
    duration : float
        Window length [s].
    eddy : float or None
        Eddy-current loss in the device's conductive parts [J] (None: a system without device tables).
    friction : float or None
        Guide friction loss [J] (None: a system without device tables).
    """

    input_work: float
    mechanical: float
    electrical: float
    bump_stops: float
    tyre: float
    stored_change: float
    duration: float
    eddy: float | None = None
    friction: float | None = None

    @property
    def dissipated(self) -> float:
        """Total dissipated energy [J]."""
        d = self.mechanical + self.electrical + self.bump_stops + self.tyre
        if self.eddy is not None:
            d += self.eddy
        if self.friction is not None:
            d += self.friction
        return d

    @property
    def residual(self) -> float:
        """``input - dissipated - stored_change`` [J]."""
        return self.input_work - self.dissipated - self.stored_change

    @property
    def residual_rel(self) -> float:
        """Residual relative to the largest term of the balance [-] (``nan`` when the stored energy is infinite,
        as at contact under the dipole force laws)."""
        if not math.isfinite(self.stored_change):
            return math.nan
        d = self.dissipated
        ref = max(abs(self.input_work), d, abs(self.stored_change), 1e-300)
        return abs(self.input_work - d - self.stored_change) / ref  # abs(self.residual) / ref

    def as_dict(self) -> dict[str, float]:
        """Ledger terms with units in the keys (the eddy and friction terms only for a system with device tables)."""
        out = {
            "input_work_J": self.input_work,
            "mechanical_dissipation_J": self.mechanical,
            "electrical_dissipation_J": self.electrical,
            "bump_stop_dissipation_J": self.bump_stops,
            "tyre_dissipation_J": self.tyre,
        }
        if self.eddy is not None:
            out["eddy_dissipation_J"] = self.eddy
        if self.friction is not None:
            out["friction_dissipation_J"] = self.friction
        out.update({
            "stored_energy_change_J": self.stored_change,
            "ledger_residual_J": self.residual,
            "ledger_residual_rel": self.residual_rel,
        })
        return out


@dataclass(frozen=True)
class SimulationResult:
    """Outcome of :func:`magspring.simulate`.

    Attributes
    ----------
    status : str
        One of :data:`STATUSES` (``"ok"``, ``"contact"``, ...) [-].
    message : str
        Human-readable outcome [-].
    time : numpy.ndarray
        Output times [s] (empty when trajectories were not stored).
    signals : dict of numpy.ndarray
        Stored signals by name (see :data:`SIGNALS` for units) [-].
    summary : dict
        Summary metrics with units in the keys (``mean_electrical_power_W``...) [-].
    ledger : EnergyLedger
        Energy balance over the averaging window [-].
    system : object
        The system that was simulated [-].
    method : str
        Integrator used (``"dp54"``, ``"dop853"``, ``"rk4"``, ``"reference"``) [-].
    stats : dict
        Integrator statistics (steps, rejected steps, function evaluations) [-].
    meta : dict
        Provenance and interpretation choices (model, excitation, tolerances, seeds, version) [-].
    flags : tuple of str
        Warnings beside the status (:data:`FLAGS`, e.g. ``"near-contact"``); empty when there are none [-].

    Notes
    -----
    ``repr(result)`` is a short text summary (model, excitation, duration, status, a few key metrics) and
    Jupyter shows an HTML table (``_repr_html_``); the arrays are in ``signals`` and ``time``.
    """

    status: str
    message: str
    time: np.ndarray
    signals: dict[str, np.ndarray]
    summary: dict[str, Any]
    ledger: EnergyLedger
    system: Any
    method: str
    stats: dict[str, Any]
    meta: dict[str, Any] = field(default_factory=dict)
    flags: tuple[str, ...] = ()

    @property
    def ok(self) -> bool:
        """True when the run completed its duration."""
        return self.status == "ok"

    # -- display ------------------------------------------------------------------------------------------------
    def _model_text(self) -> str:
        model = self.meta.get("model")
        name = type(self.system).__name__
        return f"{model} ({name})" if model else name

    def _excitation_text(self) -> str:
        m = self.meta
        if m.get("excitation") == "sine" and "frequency_Hz" in m:
            return f"sine {m['frequency_Hz']:g} Hz, {m.get('amplitude_m_s2', math.nan):.4g} m/s^2"
        text = str(m.get("excitation", "-"))
        if "sine_frequency_Hz" in m:
            text += f" + sine {m['sine_frequency_Hz']:g} Hz, {m.get('sine_amplitude_m_s2', math.nan):.4g} m/s^2"
        return text

    def _duration_text(self) -> str:
        got = self.summary.get("duration_s")
        req = self.meta.get("requested_duration_s")
        if got is None:
            return "-"
        if req is None or abs(float(req) - float(got)) <= 1e-9 * max(abs(float(req)), 1.0):
            return f"{float(got):.6g} s"
        return f"{float(got):.6g} s of {float(req):.6g} s"

    def _key_values(self) -> list[tuple[str, str]]:
        rows = []
        for key, label, scale, unit in _REPR_KEYS:
            v = self.summary.get(key)
            if isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool) \
                    and math.isfinite(float(v)):
                rows.append((label, f"{float(v) * scale:.4g} {unit}"))
        return rows

    def _stored_text(self) -> str:
        if self.time.size == 0:
            return "none (store=False)"
        return f"{len(self.signals)} signals x {self.time.size} samples"

    def __repr__(self) -> str:
        lines = [
            f"SimulationResult: {self._model_text()}",
            f"  excitation: {self._excitation_text()}; method {self.method}",
            f"  duration {self._duration_text()}; status {self.status}"
            + (f" [{', '.join(self.flags)}]" if self.flags else ""),
            f"  message: {self.message}",
        ]
        kv = self._key_values()
        for i in range(0, len(kv), 3):
            lines.append("  " + "; ".join(f"{k} {v}" for k, v in kv[i:i + 3]))
        lines.append(f"  stored: {self._stored_text()}")
        return "\n".join(lines)

    def _repr_html_(self) -> str:
        e = html.escape
        rows = [("model", self._model_text()), ("excitation", self._excitation_text()), ("method", self.method),
                ("duration", self._duration_text()), ("status", self.status)]
        if self.flags:
            rows.append(("flags", ", ".join(self.flags)))
        rows.append(("message", self.message))
        rows += self._key_values()
        rows.append(("stored", self._stored_text()))
        body = "".join(f"<tr><th style=\"text-align:left\">{e(str(k))}</th><td style=\"text-align:left\">"
                       f"{e(str(v))}</td></tr>" for k, v in rows)
        return f"<table><caption>{e('magspring SimulationResult')}</caption>{body}</table>"

    def __getitem__(self, name: str) -> np.ndarray:
        if name == "time":
            return self.time
        if name not in self.signals:
            raise InputError(f"unknown signal {name!r}; stored signals: time, {', '.join(self.signals)}")
        return self.signals[name]

    def to_dataframe(self):
        """Signals as a pandas DataFrame indexed by time [s] (column names carry the units)."""
        import pandas as pd

        cols = {f"{k} [{SIGNALS[k][0]}]": v for k, v in self.signals.items()}
        return pd.DataFrame(cols, index=pd.Index(self.time, name="time [s]"))

    def to_xarray(self):
        """Signals as an xarray.Dataset over time, with units and the summary/provenance in attrs."""
        import xarray as xr

        ds = xr.Dataset(
            {k: ("time", v, {"units": SIGNALS[k][0], "long_name": SIGNALS[k][1]}) for k, v in self.signals.items()},
            coords={"time": ("time", self.time, {"units": "s"})},
        )
        attrs: dict[str, Any] = {"status": self.status, "message": self.message, "method": self.method}
        for k, v in {**self.summary, **self.ledger.as_dict()}.items():
            if isinstance(v, (bool, np.bool_)):
                attrs[k] = int(v)
            elif isinstance(v, (int, float, str, np.integer, np.floating)) and v is not None:
                attrs[k] = v
        attrs["meta"] = repr(self.meta)
        ds.attrs.update(attrs)
        return ds

    def plot(self, signals: tuple[str, ...] | None = None, *, ax=None, window: tuple[float, float] | None = None):
        """Plot stored signals against time (one panel per signal); returns the matplotlib Figure.

        Parameters
        ----------
        signals : tuple of str, optional
            Signal names. Default: for the quarter car the suspension gap, the dynamic tyre force, the body
            acceleration, the electrical power and the road elevation; for the 1-DOF models the excitation, gap,
            relative and body acceleration and electrical power [-].
        ax : sequence of matplotlib Axes, optional
            Axes to draw in (one per signal) [-].
        window : (float, float), optional
            Time window [s] to show.

        Returns
        -------
        matplotlib.figure.Figure
            The figure, ready for ``fig.savefig(...)``.

        Notes
        -----
        In scripts the figure is a pyplot figure (``plt.show()`` shows it). Inside a Jupyter (IPython) kernel a
        new figure is closed from pyplot's manager before it is returned, so the inline backend does not show it
        a second time: ``res.plot()`` as the last line of a cell displays it once (a figure assigned with
        ``fig = res.plot()`` is displayed by ending the cell with ``fig``). Figures drawn into ``ax`` are left to
        their owner.
        """
        import matplotlib.pyplot as plt

        if self.time.size == 0:
            raise InputError("this result stores no trajectory (store=False); re-run with store=True to plot")
        default = _QUARTER_CAR_PLOT if "tyre_force" in self.signals else _ONE_DOF_PLOT
        names = signals or tuple(s for s in default if s in self.signals)
        for s in names:
            self[s]  # validates names
        if ax is None:
            fig, axes = plt.subplots(len(names), 1, sharex=True, figsize=(8, 1.8 * len(names) + 0.8),
                                     squeeze=False)
            axes = axes[:, 0]
        else:
            axes = np.atleast_1d(ax)
            fig = axes[0].figure
        t = self.time
        sel = slice(None)
        if window is not None:
            sel = (t >= window[0]) & (t <= window[1])
        for a, s in zip(axes, names, strict=False):
            a.plot(t[sel], self.signals[s][sel], lw=0.8)
            a.set_ylabel(f"{s.replace('_', ' ')}\n[{SIGNALS[s][0]}]", fontsize=8)
            a.grid(alpha=0.3)
        axes[-1].set_xlabel("time [s]")
        title = f"{self.meta.get('model', '')} - status: {self.status}"
        if self.flags:
            title += f" ({', '.join(self.flags)})"
        axes[0].set_title(title, fontsize=9)
        fig.tight_layout()
        if ax is None and _in_ipython_kernel():
            plt.close(fig)  # displayed once, by the returned Figure's rich repr, not again by the inline backend
        return fig
