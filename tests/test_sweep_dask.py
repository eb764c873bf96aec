"""A sweep on a Dask LocalCluster (started here, bound to 127.0.0.1) equals the local-threads run exactly."""

from __future__ import annotations

import logging
import textwrap

import pytest
import xarray as xr

import magspring as ms
from magspring.solve.batch import run_batch
from magspring.studies.sweep import SweepSpec, run_points_on_dask, run_sweep

distributed = pytest.importorskip("dask.distributed")

STUDY = """
[study]
name = "dask-equality"
metrics = ["mean_electrical_power_W", "mean_abs_relative_acceleration_m_s2", "a_w_m_s2", "radicand_negative_time_s",
           "paper_comfort_band"]
chunk_size = 3

[system]
kind = "paper"

[excitation]
kind = "sine"

[run]
duration = "4s"
settle = "1s"
rtol = 1e-7

[parameters."excitation.frequency"]
range = { start = 0.3, stop = 9, num = 4, spacing = "log" }

[parameters."excitation.amplitude"]
values = [0.5, 5.0, 50.0]
"""

_VOLATILE = ("created_utc", "wall_time_s", "chunks_computed", "chunks_reused", "result_file")


@pytest.fixture(scope="module")
def cluster():
    from dask.distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, protocol="tcp", host="127.0.0.1",
                      dashboard_address=None, silence_logs=logging.ERROR) as c:
        assert c.scheduler_address.startswith("tcp://127.0.0.1:")
        yield c


def _attrs(ds: xr.Dataset) -> dict:
    return {k: v for k, v in ds.attrs.items() if k not in _VOLATILE}


def test_dask_run_equals_local_run_exactly(tmp_path, cluster):
    p = tmp_path / "study.toml"
    p.write_text(textwrap.dedent(STUDY), encoding="utf-8")
    spec = SweepSpec.from_toml(p)
    local = run_sweep(spec, progress=False, workers=2)
    dask_ds = run_sweep(spec, tmp_path / "on-dask", scheduler=cluster.scheduler_address, progress=False)
    xr.testing.assert_identical(local.drop_attrs(), dask_ds.drop_attrs())
    assert _attrs(local) == _attrs(dask_ds)
    assert set(local["status"].values.ravel()) >= {"ok"}
    stored = xr.open_dataset(tmp_path / "on-dask" / "result.nc", engine="h5netcdf").load()
    xr.testing.assert_equal(stored, local)

    # a sweep begun on threads finishes on Dask (and vice versa) with the same result
    part = tmp_path / "mixed"
    run_sweep(spec, part, progress=False, workers=1)
    for name in ("chunk-000000.nc", "chunk-000002.nc"):
        (part / "chunks" / name).unlink()
    mixed = run_sweep(spec, part, resume=True, scheduler=cluster.scheduler_address, progress=False)
    assert mixed.attrs["chunks_computed"] == 2
    xr.testing.assert_identical(mixed.drop_attrs(), local.drop_attrs())


def test_run_points_on_dask_equals_run_batch(cluster):
    paper = ms.PaperModel.from_preset("paper-n52")
    pts = [(paper, ms.Sinusoid(frequency=f, amplitude=2.0)) for f in (0.5, 2.0, 6.0)]
    ref = run_batch(pts, 2.0, settle=0.5, rtol=1e-7, workers=1)
    got = run_points_on_dask(pts, 2.0, settle=0.5, rtol=1e-7, scheduler=cluster, chunk_size=2)
    assert [r.status for r in got] == [r.status for r in ref]
    for a, b in zip(got, ref, strict=True):
        assert a.summary["mean_electrical_power_W"] == b.summary["mean_electrical_power_W"]


def test_unreachable_scheduler_is_a_clear_error(tmp_path, monkeypatch):
    from magspring.studies.sweep import execute as sweep

    monkeypatch.setattr(sweep, "CONNECT_TIMEOUT_S", 1.0)
    p = tmp_path / "study.toml"
    p.write_text(textwrap.dedent(STUDY), encoding="utf-8")
    with pytest.raises(ms.InputError, match=r"cannot connect to the Dask scheduler at 'tcp://127\.0\.0\.1:9'"):
        run_sweep(SweepSpec.from_toml(p), scheduler="127.0.0.1:9", progress=False)
