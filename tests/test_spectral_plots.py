"""The frequency-domain figures (magspring.report.spectral_plots) under Agg: what they draw is the data they get."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr
from matplotlib.figure import Figure

from magspring.dynamics.physical_1dof import PhysicalModel
from magspring.dynamics.quarter_car import QuarterCar
from magspring.errors import InputError
from magspring.metrics.weighting import weighting
from magspring.report import spectral_plots as SP
from magspring.spectral import linearise, road_response
from test_figure_layout import layout_problems


@pytest.fixture(scope="module")
def car_model():
    return linearise(QuarterCar.from_preset("medium-car"))


def _line(fig: Figure, label: str):
    found = [ln for ax in fig.axes for ln in ax.get_lines() if ln.get_label() == label]
    assert found, f"no line labelled {label!r}"
    return found[0]


def test_bode_draws_the_wk_weighting_and_the_transfer_functions(car_model):
    f = np.geomspace(0.1, 100.0, 400)
    fig = SP.draw_bode(car_model, f)
    wk = _line(fig, "W_k weighting")
    np.testing.assert_allclose(wk.get_ydata(), weighting(f, "Wk"), rtol=1e-12)
    # the body-acceleration magnitude per unit road velocity: |H_disp| / (2 pi f)
    H = car_model.frf(f)[:, car_model.output_index("body_acceleration"), 0]
    body = fig.axes[0].get_lines()[0]
    np.testing.assert_allclose(body.get_ydata(), np.abs(H) / (2 * np.pi * f), rtol=1e-10)
    weighted = _line(fig, "|W_k H| (ISO 2631-1)")
    np.testing.assert_allclose(weighted.get_ydata(), np.abs(H) / (2 * np.pi * f) * weighting(f, "Wk"), rtol=1e-10)
    titles = [ax.get_title() for ax in fig.axes]
    for want in ("body acceleration (absolute)", "suspension travel", "dynamic tyre force", "coil current",
                 "load power gain"):
        assert want in titles
    assert "per unit road velocity" in fig._suptitle.get_text()
    assert layout_problems(fig) == []


def test_bode_of_a_one_dof_model_is_per_unit_base_acceleration():
    lin = linearise(PhysicalModel.from_preset("paper-n52"))
    assert SP.frf_input(lin) == "acceleration"
    assert [c for c, _ in SP.bode_channels(lin)] == ["body_acceleration", "gap", "coil_current", "load_power"]
    fig = SP.draw_bode(lin)
    assert "per unit base acceleration" in fig._suptitle.get_text()
    assert layout_problems(fig) == []


def test_load_power_gain_is_the_coils_load_power_per_unit_input():
    """The plotted gain is R_L |I|^2 per unit input with I = K_t V_rel / (R + i w L) (the coil's circuit equation
    L i' + R i = K_t v_rel) and V_rel the relative velocity's FRF: a sinusoid of amplitude A gives (A^2 / 2) x it."""
    model = PhysicalModel.from_preset("paper-n52")
    coil = model.coil
    lin = linearise(model)
    f = np.array([0.5, 1.9, 7.0])
    gain = SP._gains(lin, f, "acceleration")["load_power"]
    w = 2 * np.pi * f
    v_rel = lin.frf(f, input="acceleration")[:, lin.output_index("relative_velocity"), 0]
    dev = model.device  # a device table gives K_t at the static gap, else the coil's constant K_t
    kt = float(dev.evaluate("k_t", model.equilibrium_gap)) if dev is not None and dev.k_t is not None else coil.k_t
    current = kt * v_rel / (coil.r_coil + coil.r_load + 1j * w * coil.inductance)
    np.testing.assert_allclose(gain, coil.r_load * np.abs(current) ** 2, rtol=1e-9)


def test_frf_peaks_find_both_modes_of_the_quarter_car(car_model):
    peaks = [p for p in SP.frf_peaks(car_model) if p["output"] == "tyre_force"]
    modes = [m["frequency_Hz"] for m in car_model.modes() if m["damped_frequency_Hz"] > 0]
    assert len(peaks) == 2
    for p, fm in zip(peaks, modes, strict=True):
        assert p["frequency_Hz"] == pytest.approx(fm, rel=0.05)
        assert p["unit"] == "N/(m/s)" and not p["edge"]


def test_output_psd_figure_draws_the_weighted_psd_whose_area_is_a_w_squared(car_model):
    resp = road_response(car_model, "C", speed=80 / 3.6, band=(0.011, 2.83))
    fig = SP.draw_response_psd(resp, band=(float(resp.frequency[0]), float(resp.frequency[-1])))
    ln = _line(fig, "W_k-weighted (area a_w^2)")
    x, y = np.asarray(ln.get_xdata()), np.asarray(ln.get_ydata())
    # the drawn curve is W_k^2 times the body-acceleration PSD, and its area is a_w^2 (trapezoid on the fine grid)
    g = np.interp(x, resp.frequency, resp.psd["body_acceleration"])
    np.testing.assert_allclose(y, g * weighting(x, "Wk") ** 2, rtol=1e-9)
    assert np.trapezoid(y, x) == pytest.approx(resp.a_w["body_acceleration"] ** 2, rel=1e-3)
    assert "a_w" in fig._suptitle.get_text() and "load power" in fig._suptitle.get_text()
    assert layout_problems(fig) == []


def test_figures_are_written_atomically(car_model, tmp_path):
    p = SP.bode_figure(car_model, tmp_path / "b.png")
    assert p.read_bytes()[:4] == b"\x89PNG"
    resp = road_response(car_model, "C", speed=20.0)
    q = SP.psd_figure(resp, tmp_path / "p.pdf")
    assert q.read_bytes()[:4] == b"%PDF"
    with pytest.raises(InputError):
        SP.bode_figure(car_model, tmp_path / "b.txt")
    assert sorted(x.name for x in tmp_path.iterdir()) == ["b.png", "p.pdf"]


def _check_dataset(equivalent: bool = True) -> xr.Dataset:
    """A small dataset with the layout of spectral_check's (synthetic numbers)."""
    f = np.arange(1, 41) * 0.25
    g = 1.0 / (1.0 + (f - 1.6) ** 2)
    data = {"welch_body_acceleration": ("frequency", g * 1.05), "linear_body_acceleration": ("frequency", g),
            "welch_suspension_travel": ("frequency", 1e-4 * g), "linear_suspension_travel": ("frequency", 1e-4 * g),
            "welch_relative_se": ((), 0.3)}
    est = ["time domain", "linearised"] + (["equivalent"] if equivalent else [])
    if equivalent:
        data["equivalent_body_acceleration"] = ("frequency", g * 1.02)
        data["equivalent_suspension_travel"] = ("frequency", 1.02e-4 * g)
    n = len(est)
    for key in ("a_w", "rms_body_acceleration", "rms_travel", "rms_dynamic_tyre_force", "mean_load_power",
                "mean_total_dissipation"):
        data[key] = ("estimate", np.linspace(1.0, 1.1, n))
        data[f"{key}_se"] = ("estimate", [0.05] + [math.nan] * (n - 1))
    ds = xr.Dataset(data, coords={"frequency": f, "estimate": est})
    ds.attrs.update({"road_class": "C", "speed_m_per_s": 27.78, "psd_convention": "one-sided per Hz",
                     "equivalent_validity": "valid: test"})
    return ds


def test_report_figure_and_table_of_the_check():
    ds = _check_dataset()
    figs = SP.plot_spectral_check(ds)
    assert len(figs) == 1 and figs[0].get_label() == "spectral_check"
    labels = {ln.get_label() for ax in figs[0].axes for ln in ax.get_lines()}
    assert {"time domain (Welch)", "linearised (tangent)", "equivalent linearisation"} <= labels
    assert layout_problems(figs[0]) == []
    blocks = SP.spectral_check_blocks(ds)
    table = blocks[0]
    assert table.header == ("Quantity", "time domain", "linearised", "equivalent")
    assert len(table.rows) == 6 and table.rows[0][1] == "1.000 ± 0.050"
    assert any("one-sided per Hz" in getattr(b, "text", "") for b in blocks)
    # without the equivalent linearisation: two estimates, and a dataset without the PSDs says so
    assert SP.spectral_check_blocks(_check_dataset(False))[0].header == ("Quantity", "time domain", "linearised")
    empty = SP.plot_spectral_check(xr.Dataset())[0]
    assert any("not computed" in t.get_text() for t in empty.texts + [t for ax in empty.axes for t in ax.texts])


def test_report_explanation_reads_the_dataset():
    ds = _check_dataset()
    ds["a_w_se"].values[0] = 0.02
    ds.attrs["duration_s"] = 40.0
    text = SP.spectral_check_explanation(ds)
    # a_w: 1.0 in the time domain, 1.05 linearised: 0.05 apart, 2.5 standard errors of 0.02
    assert "Its a_w is 0.050 m/s^2 below the linearised car's, 2.5 of the run's standard errors" in text
    assert "gives 1.100 m/s^2" in text
    assert "not computed" in SP.spectral_check_explanation(xr.Dataset())
