"""The frequency-domain check study: the time-domain Welch PSD of the quarter car against the closed-form PSDs."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from magspring.errors import InputError
from magspring.studies.spectral_check import HANN_OVERLAP_FACTOR, band_agreement, spectral_check

SIGMAS = 3.0


@pytest.fixture(scope="module")
def ds():
    return spectral_check(quick=True)


def test_returns_the_documented_variables_and_attributes(ds):
    for name in ("welch_body_acceleration", "welch_suspension_travel", "linear_body_acceleration",
                 "linear_suspension_travel"):
        assert ds[name].dims == ("frequency",) and np.all(np.asarray(ds[name].values) >= 0)
    for name in ("a_w", "rms_body_acceleration", "rms_travel", "rms_dynamic_tyre_force", "mean_load_power",
                 "mean_total_dissipation"):
        assert ds[name].dims == ("estimate",) and ds[f"{name}_se"].dims == ("estimate",)
        assert "units" in ds[name].attrs
    for name in ("welch_relative_se", "welch_segments", "road_bound", "body_mode_Hz"):
        assert ds[name].dims == ()
    assert list(ds["estimate"].values)[:2] == ["time domain", "linearised"]
    assert ds.attrs["study"] == "spectral" and ds.attrs["duration_s"] == 40.0
    assert "one-sided PSD per Hz" in ds.attrs["psd_convention"] and "Hann" in ds.attrs["psd_convention"]
    welch = json.loads(ds.attrs["welch"])
    assert welch["window"] == "hann" and welch["overlap"] == 0.5 and welch["segment_s"] == 8.0
    assert isinstance(json.loads(ds.attrs["choices"]), dict)
    f = np.asarray(ds["frequency"].values)
    assert f[0] == pytest.approx(1 / 8.0, rel=1e-4) and f[-1] <= 50.0  # fs / nperseg, nperseg rounded
    assert np.allclose(np.diff(f), f[0], rtol=1e-9)


def test_welch_error_is_the_segment_count_formula(ds):
    """K segments of nperseg samples at 50 % overlap over the analysed window, and sqrt(xi / K) (Welch 1967)."""
    w = json.loads(ds.attrs["welch"])
    n = int(round((ds.attrs["duration_s"] - ds.attrs["settle_s"]) * w["sample_rate_Hz"]))
    step = w["nperseg"] - w["nperseg"] // 2
    k = (n - w["nperseg"]) // step + 1
    assert abs(int(ds["welch_segments"]) - k) <= 1 and int(ds["welch_segments"]) == w["segments"]
    assert float(ds["welch_relative_se"]) == pytest.approx(math.sqrt(HANN_OVERLAP_FACTOR / w["segments"]))
    assert HANN_OVERLAP_FACTOR == pytest.approx(1.056, abs=1e-3)


@pytest.mark.parametrize("output", ["body_acceleration", "suspension_travel"])
def test_welch_psd_agrees_with_the_linear_psd_at_the_body_mode(ds, output):
    """Near the body mode the car moves a few mm about its static gap: the tangent linearisation holds, and the
    Welch band sum must equal the closed form's within 3 of its own standard errors."""
    got = band_agreement(ds, output)
    lo, hi = got["band"]
    fb = float(ds["body_mode_Hz"])
    assert (lo, hi) == pytest.approx((0.6 * fb, 1.6 * fb))
    # the ratio recomputed from the arrays
    f = np.asarray(ds["frequency"].values)
    sel = (f >= lo) & (f <= hi)
    ratio = ds[f"welch_{output}"].values[sel].sum() / ds[f"linear_{output}"].values[sel].sum()
    assert got["ratio"] == pytest.approx(ratio, rel=1e-12) and got["bins"] == int(sel.sum())
    # the check can fail: a one- vs two-sided convention (a factor 2) or a wrong speed scaling lies far outside
    assert SIGMAS * got["standard_error"] < 0.5
    assert abs(got["ratio"] - 1.0) < SIGMAS * got["standard_error"], got


def test_welch_psd_agrees_with_the_linear_psd_at_wheel_hop(ds):
    wheel = 6.82  # the linearised medium car's wheel mode [Hz] (magspring frf --preset medium-car)
    got = band_agreement(ds, "body_acceleration", (0.6 * wheel, 1.6 * wheel))
    assert abs(got["ratio"] - 1.0) < SIGMAS * got["standard_error"], got


def test_time_domain_and_closed_form_means_agree_within_their_standard_errors(ds):
    for name in ("a_w", "rms_body_acceleration", "rms_dynamic_tyre_force", "mean_load_power",
                 "mean_total_dissipation"):
        td = float(ds[name].sel({"estimate": "time domain"}))
        se = float(ds[f"{name}_se"].sel({"estimate": "time domain"}))
        for est in ds["estimate"].values[1:]:
            cf = float(ds[name].sel({"estimate": str(est)}))
            assert abs(td - cf) < SIGMAS * se, (name, est, td, cf, se)
    # the linear car dissipates the road bound over the road's band (w = 2): the band carries ~all of it
    lin = float(ds["mean_total_dissipation"].sel({"estimate": "linearised"}))
    assert lin == pytest.approx(float(ds["road_bound"]), rel=1e-3)


def test_equivalent_linearisation_is_there_when_installed(ds):
    try:
        import magspring.spectral.equivalent  # noqa: F401
    except ImportError:
        assert "not available" in ds.attrs["equivalent_validity"]
        assert "equivalent" not in list(ds["estimate"].values)
        return
    assert "equivalent" in list(ds["estimate"].values) and "equivalent_body_acceleration" in ds
    assert ds.attrs["equivalent_validity"].startswith("valid")
    got = band_agreement(ds, "body_acceleration", method="equivalent")
    assert abs(got["ratio"] - 1.0) < SIGMAS * got["standard_error"], got


def test_bad_input():
    with pytest.raises(InputError, match="two Welch segments"):
        spectral_check(duration=10.0, segment=8.0, equivalent=False)
    with pytest.raises(InputError, match="speed"):
        spectral_check(speed=-1.0)


def test_band_agreement_refuses_what_the_dataset_lacks(ds):
    with pytest.raises(InputError, match="welch_tyre_force"):
        band_agreement(ds, "tyre_force")
    with pytest.raises(InputError, match="Welch bins"):
        band_agreement(ds, "body_acceleration", (1.0, 1.1))


def test_report_figure_of_the_real_quick_study_reads(ds):
    from magspring.report.spectral_plots import plot_spectral_check, spectral_check_blocks
    from test_figure_layout import layout_problems

    (fig,) = plot_spectral_check(ds)
    assert layout_problems(fig) == []
    rows = spectral_check_blocks(ds)[0].rows
    assert rows[0][0] == "a_w [m/s^2]" and "±" in rows[0][1]
