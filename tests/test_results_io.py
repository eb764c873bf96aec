"""Result files (magspring.io.results): NetCDF and CSV round trips, atomic writes, refused paths."""

from __future__ import annotations

import json
import os

import numpy as np
import pandas as pd
import pytest
import xarray as xr

import magspring as ms
from magspring.errors import InputError
from magspring.io.results import (
    atomic_write_bytes,
    atomic_write_text,
    read_result,
    sidecar_path,
    to_jsonable,
    write_dataset,
    write_result,
)
from magspring.result import SIGNALS


@pytest.fixture(scope="module")
def result():
    sys_ = ms.PhysicalModel.from_preset("paper-n52")
    return ms.simulate(sys_, ms.Sinusoid(frequency=3.0, amplitude=2.0), 0.5)


def _listing(folder) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def test_netcdf_round_trip(result, tmp_path):
    path = write_result(result, tmp_path / "run.nc", provenance={"config_file": "x.toml"})
    assert path == tmp_path / "run.nc"
    assert _listing(tmp_path) == ["run.nc"]
    ds = read_result(path)
    assert isinstance(ds, xr.Dataset)
    np.testing.assert_array_equal(ds["time"].values, result.time)
    assert ds["time"].attrs["units"] == "s"
    for name, values in result.signals.items():
        np.testing.assert_array_equal(ds[name].values, values)
        assert ds[name].attrs["units"] == SIGNALS[name][0]
    assert ds.attrs["status"] == "ok" and ds.attrs["method"] == result.method
    assert ds.attrs["mean_electrical_power_W"] == result.summary["mean_electrical_power_W"]
    assert ds.attrs["ledger_residual_rel"] == result.ledger.residual_rel
    assert ds.attrs["input_work_J"] == result.ledger.input_work
    assert json.loads(ds.attrs["meta_json"]) == to_jsonable(result.meta, omit_none=True)  # no null: omitted
    assert json.loads(ds.attrs["summary_json"]) == to_jsonable(result.summary)
    prov = json.loads(ds.attrs["provenance_json"])
    assert prov["config_file"] == "x.toml" and prov["magspring_version"] == ms.__version__
    assert json.loads(ds.attrs["system_json"])["type"] == "PhysicalModel"
    # the file is closed after reading: it can be replaced at once
    write_result(result, path)
    assert _listing(tmp_path) == ["run.nc"]


def test_csv_round_trip_with_sidecar(result, tmp_path):
    path = write_result(result, tmp_path / "run.csv")
    assert _listing(tmp_path) == ["run.csv", "run.summary.json"]
    assert sidecar_path(path) == tmp_path / "run.summary.json"
    df = read_result(path)
    assert isinstance(df, pd.DataFrame)
    assert df.index.name == "time [s]"
    assert "gap [m]" in df.columns and "electrical_power [W]" in df.columns
    np.testing.assert_allclose(df.index.values, result.time, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(df["gap [m]"].values, result["gap"], rtol=1e-9)
    assert df.attrs["status"] == "ok"
    assert df.attrs["summary"]["mean_electrical_power_W"] == pytest.approx(result.summary["mean_electrical_power_W"],
                                                                           rel=1e-15)
    assert df.attrs["ledger"]["ledger_residual_rel"] == pytest.approx(result.ledger.residual_rel, rel=1e-15)
    assert df.attrs["signals"]["gap"]["unit"] == "m"


def test_summary_only_result_is_writable(tmp_path):
    res = ms.simulate(ms.PhysicalModel.from_preset("paper-n52"), ms.Sinusoid(frequency=3.0, amplitude=2.0), 0.2,
                      store=False)
    ds = read_result(write_result(res, tmp_path / "s.nc"))
    assert ds.sizes["time"] == 0
    assert ds.attrs["mean_electrical_power_W"] == res.summary["mean_electrical_power_W"]


@pytest.mark.parametrize("name", ["run.h5", "run.txt", "run"])
def test_unknown_extension_lists_the_valid_ones(result, tmp_path, name):
    with pytest.raises(InputError) as ei:
        write_result(result, tmp_path / name)
    assert ".nc" in str(ei.value) and ".csv" in str(ei.value)
    with pytest.raises(InputError, match=r"\.nc, \.csv"):
        read_result(tmp_path / name)
    assert _listing(tmp_path) == []


def test_refuses_directories_and_missing_folders(result, tmp_path):
    d = tmp_path / "out.nc"
    d.mkdir()
    with pytest.raises(InputError, match="is a directory"):
        write_result(result, d)
    with pytest.raises(InputError, match="does not exist"):
        write_result(result, tmp_path / "nope" / "run.nc")
    with pytest.raises(InputError, match="does not exist"):
        read_result(tmp_path / "missing.nc")
    assert d.is_dir() and list(d.iterdir()) == []


def test_interrupted_netcdf_write_leaves_no_partial_file(result, tmp_path, monkeypatch):
    target = tmp_path / "run.nc"
    target.write_bytes(b"old content")

    def broken(self, path, *args, **kwargs):
        with open(path, "wb") as fh:
            fh.write(b"\x89HDF partial")
        raise OSError("disk full")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", broken)
    with pytest.raises(OSError, match="disk full"):
        write_result(result, target)
    assert _listing(tmp_path) == ["run.nc"]
    assert target.read_bytes() == b"old content"
    with pytest.raises(OSError):
        write_result(result, tmp_path / "new.nc")
    assert _listing(tmp_path) == ["run.nc"]


def test_interrupted_csv_write_leaves_neither_file(result, tmp_path, monkeypatch):
    def broken(self, path, *args, **kwargs):
        with open(path, "w") as fh:
            fh.write("time [s],gap [m]\n0.0,")
        raise KeyboardInterrupt

    monkeypatch.setattr(pd.DataFrame, "to_csv", broken)
    with pytest.raises(KeyboardInterrupt):
        write_result(result, tmp_path / "run.csv")
    assert _listing(tmp_path) == []


def test_atomic_text_and_bytes(tmp_path):
    p = atomic_write_text(tmp_path / "a.txt", "hello\n")
    assert p.read_text() == "hello\n"
    atomic_write_bytes(p, b"bye")
    assert p.read_bytes() == b"bye"
    mask = os.umask(0)
    os.umask(mask)
    assert (p.stat().st_mode & 0o777) == (0o666 & ~mask)
    assert _listing(tmp_path) == ["a.txt"]
    with pytest.raises(InputError, match="must be bytes"):
        atomic_write_bytes(p, "text")  # type: ignore[arg-type]
    with pytest.raises(InputError, match="directory"):
        atomic_write_text(tmp_path, "x")


def test_write_dataset_sanitises_attributes(tmp_path):
    ds = xr.Dataset({"p": ("x", np.arange(3.0), {"units": "W", "nested": {"a": 1}, "none": None})},
                    coords={"x": np.arange(3)}, attrs={"flag": True, "params": {"k": [1, 2]}, "skip": None, "n": 3})
    back = read_result(write_dataset(ds, tmp_path / "d.nc"))
    assert back.attrs["flag"] == 1 and json.loads(back.attrs["params"]) == {"k": [1, 2]} and "skip" not in back.attrs
    assert back["p"].attrs["units"] == "W" and json.loads(back["p"].attrs["nested"]) == {"a": 1}
    assert ds.attrs["flag"] is True and ds.attrs["skip"] is None  # the caller's dataset is unchanged
    with pytest.raises(InputError, match=r"\.nc"):
        write_dataset(ds, tmp_path / "d.csv")


def _nulls(obj, path="") -> list[str]:
    if obj is None:
        return [path]
    if isinstance(obj, dict):
        return [p for k, v in obj.items() for p in _nulls(v, f"{path}.{k}")]
    if isinstance(obj, list):
        return [p for i, v in enumerate(obj) for p in _nulls(v, f"{path}[{i}]")]
    return []


def test_paper_sine_json_has_no_null(tmp_path, capsys):
    from magspring.cli import main
    from magspring.io.results import result_json

    res = ms.simulate(ms.PaperModel.from_preset("paper-n52"), ms.Sinusoid(frequency=10.0, amplitude=10.0), 1.0)
    assert res.status == "ok"
    assert [k for k, v in res.summary.items() if v is None] == []
    assert "contact_time_s" not in res.summary  # does not apply: omitted
    assert _nulls(json.loads(result_json(res))) == []
    path = write_result(res, tmp_path / "run.csv")
    assert _nulls(json.loads(sidecar_path(path).read_text())) == []
    ds = read_result(write_result(res, tmp_path / "run.nc"))
    assert _nulls(json.loads(ds.attrs["summary_json"])) == [] and _nulls(json.loads(ds.attrs["system_json"])) == []
    # the command line's --json
    argv = ["simulate", "--model", "paper", "--excitation", "sine", "--frequency", "10", "--amplitude", "10",
            "--duration", "1", "--json"]
    assert main(argv) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["status"] == "ok" and _nulls(rep) == []


def test_contact_quantities_appear_when_they_apply():
    sys_ = ms.PhysicalModel.from_preset("paper-n52")
    rec = ms.SampledSignal.from_arrays(np.arange(0, 3, 1e-3), acceleration=np.full(3000, 60.0))
    r = ms.simulate(sys_, rec, 2.9)
    assert r.status == "contact" and r.summary["contact_time_s"] > 0 and r.summary["contact_side"] in ("bottom", "top")
    assert r.summary["near_contact"] is True


def test_to_jsonable_omit_none():
    data = {"a": None, "b": float("nan"), "c": [1.0, None], "d": {"e": None, "f": 1}}
    assert to_jsonable(data) == {"a": None, "b": None, "c": [1.0, None], "d": {"e": None, "f": 1}}
    assert to_jsonable(data, omit_none=True) == {"c": [1.0, None], "d": {"f": 1}}
