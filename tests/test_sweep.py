"""Sweeps: the study format, deterministic chunks, results equal to single runs, per-point failures, the CLI."""

from __future__ import annotations

import json
import math
import textwrap
from dataclasses import replace

import numpy as np
import pytest
import xarray as xr

import magspring as ms
from magspring import roads
from magspring.cli import main
from magspring.errors import ConfigError
from magspring.io.config import build_config
from magspring.report.sweep_plots import plot_sweep
from magspring.studies.sweep import (
    METRICS,
    Parameter,
    Sampling,
    SweepSpec,
    run_sweep,
)

KEYS = ("mean_electrical_power_W", "mean_abs_relative_acceleration_m_s2", "a_w_m_s2", "mean_abs_eq11_power_W",
        "max_travel_m", "contact_time_s", "radicand_negative_time_s")

SINE_STUDY = """
[study]
name = "tiny"
metrics = ["mean_electrical_power_W", "mean_abs_relative_acceleration_m_s2", "a_w_m_s2", "mean_abs_eq11_power_W",
           "max_travel_m", "contact_time_s", "radicand_negative_time_s", "paper_comfort_band"]
chunk_size = 2

[system]
kind = "paper"
preset = "paper-n52"

[excitation]
kind = "sine"

[run]
duration = "3s"
settle = "1s"
rtol = 1e-7

[parameters."excitation.frequency"]
values = ["0.5Hz", "3Hz", "9Hz"]

[parameters."excitation.amplitude"]
range = { start = 0.3, stop = 90, num = 3, spacing = "log" }
"""


def _write(tmp_path, text: str, name: str = "study.toml"):
    p = tmp_path / name
    p.write_text(textwrap.dedent(text), encoding="utf-8")
    return p


def _same(a, b) -> bool:
    if a is None or (isinstance(a, float) and math.isnan(a)):
        return b is None or (isinstance(b, float) and math.isnan(b))
    return b is not None and a == pytest.approx(b, rel=1e-12, abs=1e-300)


def test_spec_roundtrip_hash_and_deterministic_chunks(tmp_path):
    spec = SweepSpec.from_toml(_write(tmp_path, SINE_STUDY))
    assert spec.shape == (3, 3) and spec.dims == ("frequency", "amplitude") and spec.n_points == 9
    again = SweepSpec.from_toml(_write(tmp_path, spec.to_toml(), "again.toml"))
    assert again.hash == spec.hash
    assert [c.tolist() for c in again.chunks] == [c.tolist() for c in spec.chunks]
    allpts = np.concatenate(spec.chunks)
    assert sorted(allpts.tolist()) == list(range(9))  # every point in exactly one chunk
    assert spec.point_values(4) == {"frequency": 3.0, "amplitude": pytest.approx(math.sqrt(0.3 * 90))}
    # the description is not part of the hash; anything else is
    assert replace(spec, description="other").hash == spec.hash
    assert replace(spec, chunk_size=3).hash != spec.hash


def test_sweep_equals_single_runs_and_records_failures(tmp_path):
    spec = SweepSpec.from_toml(_write(tmp_path, SINE_STUDY))
    ds = run_sweep(spec, progress=False, workers=2)
    assert ds["mean_electrical_power_W"].attrs["units"] == "W"
    assert ds["frequency"].attrs["units"] == "Hz" and ds.attrs["spec_hash"] == spec.hash
    assert "ok" in set(ds["status"].values.ravel()) and ds.attrs["n_failed"] > 0  # the Eq. 9 rule stops some runs
    paper = ms.PaperModel.from_preset("paper-n52")
    for f in ds["frequency"].values:
        for a in ds["amplitude"].values:
            single = ms.simulate(paper, ms.Sinusoid(frequency=float(f), amplitude=float(a)), 3.0, settle=1.0,
                                 rtol=1e-7, store=False)
            pt = ds.sel(frequency=f, amplitude=a)
            assert str(pt["status"].values) == single.status
            assert (str(pt["message"].values) == "") == (single.status == "ok")
            assert str(pt["paper_comfort_band"].values) == (single.summary.get("paper_comfort_band") or "")
            for k in KEYS:
                assert _same(float(pt[k].values), single.summary.get(k)), (f, a, k)


def test_road_speed_sweep_equals_single_runs_with_whole_road_durations(tmp_path):
    study = """
    [study]
    name = "road"
    metrics = ["mean_electrical_power_W", "rms_dynamic_tyre_force_N", "a_w_m_s2"]
    [system]
    kind = "quarter-car"
    [excitation]
    kind = "road"
    iso = "C"
    seed = 3
    length = "150m"
    [run]
    output_rate = "200Hz"
    [parameters."road.speed"]
    values = ["36km/h", "72km/h"]
    [parameters."road.iso"]
    values = ["B", "C"]
    """
    spec = SweepSpec.from_toml(_write(tmp_path, study))
    # the duration (whole road) depends on the speed: one group per speed, chunks never mix speeds
    for c in spec.chunks:
        assert len({spec.point_values(int(i))["speed"] for i in c}) == 1
    ds = run_sweep(spec, progress=False)
    for v, iso in ((10.0, "B"), (20.0, "C")):
        cfg = build_config({"system": {"kind": "quarter-car"},
                            "excitation": {"kind": "road", "iso": iso, "seed": 3, "length": 150.0, "speed": v},
                            "run": {"output_rate": 200.0}})
        single = cfg.run(store=False)
        pt = ds.sel(speed=v, iso=iso)
        assert str(pt["status"].values) == single.status == "ok"
        for k in ("mean_electrical_power_W", "rms_dynamic_tyre_force_N", "a_w_m_s2"):
            assert float(pt[k].values) == pytest.approx(single.summary[k], rel=1e-12), k
    assert ds["speed"].attrs["units"] == "m/s"
    assert json.loads(ds.attrs["seeds_json"]) == {"excitation.seed": 3}


def test_invalid_combination_is_recorded_per_point_not_raised():
    spec = SweepSpec(name="combo", system={"kind": "physical", "preset": "bench"},
                     excitation={"kind": "sine", "frequency": 2.0, "amplitude": 1.0},
                     parameters=[Parameter(path="run.duration", values=[1.0, 0.4]),
                                 Parameter(path="run.settle", values=[0.1, 0.5])],
                     metrics=["mean_electrical_power_W"])
    ds = run_sweep(spec, progress=False)
    st = ds["status"]
    assert str(st.sel(duration=0.4, settle=0.5).values) == "invalid-input"
    assert "settle" in str(ds["message"].sel(duration=0.4, settle=0.5).values)
    assert np.isnan(float(ds["mean_electrical_power_W"].sel(duration=0.4, settle=0.5)))
    assert (st.values == "ok").sum() == 3


def test_sampled_lhs_design_is_stratified_and_reproducible():
    samp = Sampling(method="lhs", n=16, seed=7)
    u = samp.unit_samples(2)
    for j in range(2):  # one sample in each of the n strata per dimension
        assert sorted(np.floor(u[:, j] * 16).astype(int).tolist()) == list(range(16))
    assert np.array_equal(u, Sampling(method="lhs", n=16, seed=7).unit_samples(2))
    spec = SweepSpec(name="lhs", system={"kind": "physical", "preset": "bench"},
                     excitation={"kind": "sine", "amplitude": 1.0}, run={"duration": 0.5},
                     parameters=[Parameter(path="excitation.frequency", bounds=[0.5, 5.0], spacing="log"),
                                 Parameter(path="system.mass", bounds=["0.8kg", "1.2kg"])],
                     sampling=Sampling(method="lhs", n=6, seed=3), metrics=["mean_electrical_power_W"])
    ds = run_sweep(spec, progress=False)
    assert ds["mean_electrical_power_W"].dims == ("point",) and ds.sizes["point"] == 6
    f = ds["frequency"].values
    assert np.all((f >= 0.5) & (f <= 5.0)) and ds["mass"].attrs["units"] == "kg"
    assert json.loads(ds.attrs["seeds_json"]) == {"sampling.seed": 3}


@pytest.mark.parametrize(("patch", "match"), [
    ("[studdy]\nname = 'x'", r"unknown table \[studdy\].*did you mean 'study'"),
    ("[study]\nnmae = 'x'", r"unknown key 'nmae' in \[study\].*valid keys: name"),
    ("[study]\nmetrics = ['mean_power']", r"unknown metric 'mean_power'.*valid metrics: .*mean_electrical_power_W"),
    ("[study]\nmetrics = ['rms_dynamic_tyre_force_N']", r"quarter car only"),
    ("[parameters.\"excitation.frequncy\"]\nvalues = [1]", r"'excitation.frequncy'.*did you mean 'frequency'"),
    ("[parameters.\"system.spring.radiuss\"]\nvalues = [0.1]", r"unknown key 'radiuss' in \[system.spring\]"),
    ("[parameters.\"magnet.radius\"]\nvalues = [0.1]", r"'magnet.radius' is not a field path"),
    ("[parameters.\"road.speed\"]\nvalues = [1]", r"road.\* paths need \[excitation\] kind = \"road\""),
    ("[parameters.\"excitation.phase\"]\nrange = {start = -1, stop = 1, num = 3, spacing = 'log'}",
     r"'excitation.phase'.*impossible log range"),
    ("[parameters.\"excitation.phase\"]\nrange = {start = 1, stop = 1, num = 3}", r"impossible range"),
    ("[parameters.\"excitation.phase\"]\nrange = {start = 0, stop = 1}", r"range needs start, stop and num"),
    ("[parameters.\"excitation.phase\"]\nrange = {start = 0, stop = 1, num = 2, step = 1}",
     r"unknown key 'step' in the range of parameter 'excitation.phase'"),
    ("[parameters.\"excitation.phase\"]\nvalues = [0, 1, 0]", r"'excitation.phase': repeated values"),
    ("[parameters.\"excitation.phase\"]\nvalues = []", r"values is empty"),
    ("[parameters.\"excitation.phase\"]\nvlaues = [1]", r"unknown key 'vlaues' in parameter 'excitation.phase'"),
    ("[parameters.\"excitation.phase\"]\nbounds = [0, 1]", r"bounds apply only to a study with a \[sampling\]"),
    ("[sampling]\nmethod = 'sobol'\nn = 4\nseed = 1", r"unknown \[sampling\] method 'sobol'"),
    ("[sampling]\nmethod = 'lhs'\nn = 4", r"\[sampling\] needs seed"),
    ("[run]\nduration = 1.0\natol = 1e-9", r"\[run\] atol does not apply to sweeps"),
    ("[run]\nduration = 1.0\nmethod = 'reference'", r"reference.*not available in sweeps"),
    ("[parameters.\"excitation.amplitude\"]\nvalues = [1, -2]", r"parameter 'excitation.amplitude'.*-2"),
    ("[parameters.\"excitation.frequency\"]\nvalues = ['2Hz', '-1Hz']",
     r"parameter 'excitation.frequency' must be > 0"),
    ("[parameters.\"system.spring.radius\"]\nvalues = ['12cm', 'big']", r"parameter 'system.spring.radius'.*'big'"),
])
def test_bad_studies_name_the_key(tmp_path, patch, match):
    base = """
    [system]
    kind = "paper"
    [excitation]
    kind = "sine"
    frequency = 1.0
    amplitude = 1.0
    """
    if "[run]" not in patch:
        base += "[run]\nduration = 1.0\n"
    has_param = "[parameters" in patch
    extra = "" if has_param or "[sampling]" in patch else "[parameters.\"excitation.frequency\"]\nvalues = [1, 2]\n"
    if "[sampling]" in patch:
        extra = "[parameters.\"excitation.frequency\"]\nbounds = [1, 2]\n"
    text = textwrap.dedent(base) + patch + "\n" + extra
    with pytest.raises(ConfigError, match=match):
        SweepSpec.from_toml(_write(tmp_path, text))


def test_no_parameters_and_python_object_errors():
    with pytest.raises(ConfigError, match="at least one swept parameter"):
        SweepSpec(name="x", system={}, excitation={"kind": "sine"})
    with pytest.raises(ConfigError, match="exactly one of values"):
        Parameter(path="excitation.frequency", values=[1], bounds=[1, 2])
    with pytest.raises(ConfigError, match="name must be an identifier"):
        Parameter(path="excitation.frequency", values=[1], name="f [Hz]")


def test_metric_catalogue_matches_the_engine_summaries():
    keys: set[str] = set()
    for sysm in (ms.PaperModel.from_preset("paper-n52"), ms.PhysicalModel.from_preset("paper-n52")):
        keys |= set(ms.simulate(sysm, ms.Sinusoid(frequency=2.0, amplitude=1.0), 0.5, store=False).summary)
    car = ms.get_preset("medium-car")
    sig = roads.iso8608_profile("C", length=60.0, dx=0.05, seed=1).at_speed(20.0)
    keys |= set(ms.simulate(car, sig, 1.0, store=False).summary)
    not_per_point = {"status", "recoverable_power_definition", "paper_comfort_bands", "iso_comfort_bands"}
    assert keys - not_per_point - set(METRICS) == set(), "new summary keys: add them to sweep.METRICS"
    # keys that appear only when they apply (a contact, a negative radicand, an end stop, near contact...)
    when_they_apply = {"contact_time_s", "contact_speed_m_per_s", "contact_side", "radicand_negative_time_s",
                       "bump_stop_first_s", "tyre_liftoff_first_s", "crest_factor_weighted", "near_contact_side"}
    assert set(METRICS) - keys - when_they_apply == set(), "METRICS lists keys the engine no longer produces"


def test_cli_sweep_json_plot_and_errors(tmp_path, capsys):
    study = _write(tmp_path, SINE_STUDY.replace('values = ["0.5Hz", "3Hz", "9Hz"]', 'values = ["0.5Hz", "3Hz"]'))
    out = tmp_path / "run"
    assert main(["sweep", str(study), "--out", str(out), "--workers", "1", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["n_points"] == 6 and rep["chunks_computed"] == 3 and rep["dims"] == {"frequency": 2, "amplitude": 3}
    assert (out / "result.nc").is_file()
    ds = xr.open_dataset(out / "result.nc", engine="h5netcdf").load()
    assert ds["mean_electrical_power_W"].attrs["units"] == "W"
    assert main(["sweep", "--plot", str(out), "--json"]) == 0
    plots = json.loads(capsys.readouterr().out)["plots"]
    assert any(p.endswith("mean_electrical_power_W.png") for p in plots) and (out / "plots" / "status.png").is_file()
    # errors are one line through the entry point
    assert main(["sweep", str(study)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "give --out DIR" in err[0]
    bad = _write(tmp_path, SINE_STUDY.replace("chunk_size = 2", "chunk_size = 0"), "bad.toml")
    assert main(["sweep", str(bad), "--out", str(tmp_path / "x")]) == 2
    assert "chunk_size must be an integer >= 1" in capsys.readouterr().err
    assert main(["sweep"]) == 2
    assert "--plot DIR" in capsys.readouterr().err


def test_plot_refuses_high_dimensional_sweeps(tmp_path):
    ds = xr.Dataset({"status": (("a", "b", "c"), np.full((2, 2, 2), "ok")),
                     "m": (("a", "b", "c"), np.ones((2, 2, 2)))}, coords={"a": [1, 2], "b": [1, 2], "c": [1, 2]})
    with pytest.raises(ms.InputError, match="1-D or 2-D"):
        plot_sweep(ds, tmp_path)
