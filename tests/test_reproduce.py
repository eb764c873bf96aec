"""``magspring reproduce`` (magspring.report.reproduce, magspring.studies.reproduce and the CLI): on fake studies
that return synthetic datasets (fast), and once end to end on the real quick studies of magspring.studies.paper."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import xarray as xr

from magspring.cli import main
from magspring.errors import InputError
from magspring.io.results import netcdf_engine
from magspring.report import reproduce as R
from magspring.studies import reproduce as S
from test_report import synthetic_datasets


class FakeSpec:
    """A StudySpec look-alike returning a fixed dataset (or raising)."""

    def __init__(self, name: str, ds: xr.Dataset | None, error: Exception | None = None) -> None:
        self.name, self.ds, self.error = name, ds, error
        self.title = ds.attrs["title"] if ds is not None else f"{name} title"
        self.paper_ref = ds.attrs["paper_ref"] if ds is not None else "Fig. 99"
        self.calls: list[tuple[bool, object]] = []

    def run(self, quick: bool = False, scheduler=None) -> xr.Dataset:
        self.calls.append((quick, scheduler))
        if self.error is not None:
            raise self.error
        return self.ds


@pytest.fixture(scope="module")
def synthetic():
    return synthetic_datasets()


def _fakes(synthetic, names=None, fail=()):
    names = names or list(synthetic)
    return {n: FakeSpec(n, synthetic[n], RuntimeError(f"{n} blew up\nsecond line") if n in fail else None)
            for n in names}


def _err(capsys) -> str:
    cap = capsys.readouterr()
    lines = cap.err.strip().splitlines()
    err = [ln for ln in lines if ln.startswith("magspring: error: ")]
    assert len(err) == 1, cap.err
    return err[0]


def test_reproduce_writes_data_figures_report_and_manifest(tmp_path, synthetic):
    names = ["fig5", "fig8", "table3"]
    fakes = _fakes(synthetic)
    res = R.reproduce(tmp_path / "rep", quick=True, only="table3,fig5,fig8", scheduler="tcp://127.0.0.1:1",
                      progress=False, studies=fakes)
    assert [s.name for s in res.studies] == names
    assert all(s.status == "ok" for s in res.studies)
    for n, f in fakes.items():
        assert f.calls == ([(True, "tcp://127.0.0.1:1")] if n in names else [])
    out = tmp_path / "rep"
    assert res.report_html == out / "report.html" and res.report_md.is_file() and res.manifest.is_file()
    for n in names:
        p = out / "data" / f"{n}.nc"
        with xr.open_dataset(p, engine=netcdf_engine()) as back:
            assert set(back.data_vars) == set(synthetic[n].data_vars)
            assert back.attrs["study"] == n
    pngs = sorted(p.name for p in (out / "figures").glob("*.png"))
    assert pngs == ["fig12.png", "fig5a.png", "fig5b.png", "fig8.png"]
    assert sorted(p.name for p in (out / "figures").glob("*.svg")) == [p.replace(".png", ".svg") for p in pngs]
    man = json.loads(res.manifest.read_text())
    assert man["quick"] is True and man["only"] == names and man["scheduler"] == "tcp://127.0.0.1:1"
    assert {s["name"]: s["status"] for s in man["studies"]} == dict.fromkeys(names, "ok")
    for s in man["studies"]:
        for f in s["files"]:
            assert (out / f).is_file(), f
    for f in res.files:
        assert f.is_file(), f
    page = res.report_html.read_text(encoding="utf-8")
    assert page.count("<img") == len(pngs)
    # studies not selected are listed as not run; no temporary files are left behind
    assert "not run (--only)" in page
    assert not list(out.rglob(".*.tmp*"))


def test_a_failing_study_is_reported_and_the_others_still_run(tmp_path, synthetic):
    fakes = _fakes(synthetic, ["fig3", "fig9", "fig13"], fail=("fig9",))
    res = R.reproduce(tmp_path, progress=False, studies=fakes)
    st = {s.name: s for s in res.studies}
    assert st["fig3"].status == "ok" and st["fig13"].status == "ok"
    assert st["fig9"].status == "failed" and st["fig9"].error == "RuntimeError: fig9 blew up second line"
    assert [s.name for s in res.failed] == ["fig9"]
    assert not (tmp_path / "data" / "fig9.nc").exists() and (tmp_path / "data" / "fig13.nc").is_file()
    md = res.report_md.read_text(encoding="utf-8")
    assert "Study fig9: not computed (failed: RuntimeError: fig9 blew up second line)." in md
    assert R.run_reproduce(tmp_path / "again", progress=False, studies=fakes) == tmp_path / "again" / "report.html"


def test_figures_drawn_alongside_the_next_study_and_a_figure_failure_is_partial(tmp_path, synthetic, monkeypatch):
    """The figures are drawn in their own thread while the next study runs; one that cannot be written marks its
    study partial (data kept), the others are complete, and the manifest records each study's drawing time."""
    import threading

    real = R.render_figures
    threads = set()

    def render(name, ds, *a, **kw):
        threads.add(threading.current_thread().name)
        if name == "fig8":
            raise OSError("disk full")
        return real(name, ds, *a, **kw)

    monkeypatch.setattr(R, "render_figures", render)
    fakes = _fakes(synthetic, ["fig5", "fig8", "table3"])
    res = R.reproduce(tmp_path, progress=False, studies=fakes)
    st = {s.name: s for s in res.studies}
    assert st["fig5"].status == "ok" and st["table3"].status == "ok"
    assert st["fig8"].status == "partial" and st["fig8"].error == "figures not written: OSError: disk full"
    assert (tmp_path / "data" / "fig8.nc").is_file() and not list((tmp_path / "figures").glob("fig8*"))
    assert threads and all(t.startswith("magspring-figures") for t in threads)
    man = json.loads(res.manifest.read_text())
    assert all(s["figures_s"] > 0 for s in man["studies"] if s["name"] != "fig8")


def test_a_non_dataset_result_is_a_failure(tmp_path, synthetic):
    fakes = {"fig3": FakeSpec("fig3", synthetic["fig3"])}
    fakes["fig3"].ds = {"not": "a dataset"}
    res = R.reproduce(tmp_path, progress=False, studies=fakes)
    assert res.studies[0].status == "failed" and "not an xarray.Dataset" in res.studies[0].error


def test_parse_only():
    valid = ["fig3", "fig5", "fig10", "table3"]
    assert S.parse_only(None, valid) == valid
    assert S.parse_only("table3, fig5", valid) == ["fig5", "table3"]
    assert S.parse_only(["FIG5", "fig5"], valid) == ["fig5"]
    assert S.parse_only("fig11,fig12", valid) == ["fig10", "table3"]  # Fig. 11 and 12 are drawn by these
    with pytest.raises(InputError, match=r"unknown study name\(s\) 'fig99', 'x' for --only; valid names: "
                                         r"fig3, fig5, fig10, table3"):
        S.parse_only("fig5,fig99,x", valid)
    with pytest.raises(InputError, match="--only is empty"):
        S.parse_only(" , ", valid)


def test_cli_unknown_only_is_one_line_error_listing_valid_names(tmp_path, capsys):
    from magspring.studies.paper import STUDIES

    out = tmp_path / "never"
    rc = main(["reproduce", "--out", str(out), "--only", "fig5,fig99"])
    assert rc == 2
    line = _err(capsys)
    assert "'fig99'" in line and ", ".join(STUDIES) in line
    assert not out.exists()  # nothing ran, nothing was written


def test_cli_out_is_a_file(tmp_path, capsys, monkeypatch, synthetic):
    monkeypatch.setattr(R, "_load_studies", lambda: _fakes(synthetic, ["fig3"]))
    f = tmp_path / "file.txt"
    f.write_text("x")
    assert main(["reproduce", "--out", str(f)]) == 2
    assert "is a file" in _err(capsys)


def test_cli_lists_files_and_fails_in_one_line_when_a_study_fails(tmp_path, capsys, monkeypatch, synthetic):
    monkeypatch.setattr(R, "_load_studies", lambda: _fakes(synthetic, ["fig3", "fig8"]))
    out = tmp_path / "ok"
    assert main(["reproduce", "--out", str(out), "--quick"]) == 0
    cap = capsys.readouterr()
    listed = [ln.strip() for ln in cap.out.splitlines() if ln.startswith("  ")]
    assert str(out / "report.html") in listed and str(out / "data" / "fig3.nc") in listed
    assert all(Path(p).is_file() for p in listed)
    assert "fig3: running" in cap.err  # progress per study (plain lines when stderr is not a terminal)
    monkeypatch.setattr(R, "_load_studies", lambda: _fakes(synthetic, ["fig3", "fig8"], fail=("fig8",)))
    rc = main(["reproduce", "--out", str(tmp_path / "bad")])
    assert rc == 4
    line = _err(capsys)
    assert "1 of 2 studies failed: fig8 (RuntimeError: fig8 blew up second line)" in line
    assert (tmp_path / "bad" / "report.html").is_file()


@pytest.mark.slow
def test_cli_reproduce_quick_end_to_end_on_the_real_studies(tmp_path, capsys):
    from magspring.report import paper_values as PV
    from magspring.studies.paper import STUDIES

    out = tmp_path / "report"
    rc = main(["reproduce", "--quick", "--out", str(out)])
    cap = capsys.readouterr()
    assert rc == 0, cap.err
    listed = [Path(ln.strip()) for ln in cap.out.splitlines() if ln.startswith("  ")]
    assert out / "report.html" in listed and out / "report.md" in listed and out / "manifest.json" in listed
    assert all(p.is_file() for p in listed)
    man = json.loads((out / "manifest.json").read_text())
    assert [s["name"] for s in man["studies"]] == list(STUDIES)
    assert {s["status"] for s in man["studies"]} == {"ok"}, man["studies"]
    # the integrators each study called are the ones reproduce compiles ahead for it (as sets: fig7 runs its two
    # simulations on two threads, so which of its kernels is asked for first varies)
    from magspring.studies.reproduce import STUDY_KERNELS

    called = {s["name"]: set(s["kernels"]) for s in man["studies"]}
    assert called == {n: set(STUDY_KERNELS[n]) for n in STUDIES}
    assert all(len(s["kernels"]) == len(called[s["name"]]) for s in man["studies"])  # each listed once
    for n in STUDIES:
        assert out / "data" / f"{n}.nc" in listed
    pngs = sorted((out / "figures").glob("*.png"))
    page = (out / "report.html").read_text(encoding="utf-8")
    assert page.count("<img") == len(pngs) >= 13
    md = (out / "report.md").read_text(encoding="utf-8")
    for a, p in PV.TABLE3_PRINTED.values():
        assert f"| {a} m/s^2 |" in md and f"| {p} kW |" in md
    # the quick Table 3 sweep computes some speeds: their rows carry numbers, not "not computed"
    speeds = [int(s) for s in xr.open_dataset(out / "data" / "table3.nc", engine=netcdf_engine())["speed"].values]
    for s in speeds:
        row = next(ln for ln in md.splitlines() if f"| {PV.TABLE3_PRINTED[s][1]} kW |" in ln)
        assert row.split(" | ")[3] != "not computed", row
    # the real report (every study's figures) in a real browser: it loads and no image is broken
    import re

    from test_report_browser import CHECKER, _chromium, _run

    browser = _chromium()
    check = out / "report_check.html"
    check.write_text(page.replace("</body>", CHECKER + "\n</body>"), encoding="utf-8")
    res = _run(browser, tmp_path, "--virtual-time-budget=15000", "--dump-dom", check.as_uri())
    assert res.returncode == 0, res.stderr[-2000:]
    head = re.search(r"<html[^>]*>", res.stdout)
    assert head, res.stdout[:500]
    attrs = dict(re.findall(r'(data-[a-z]+)="([^"]*)"', head.group(0)))
    assert attrs.get("data-loaded") == "1" and attrs["data-images"] == str(len(pngs))
    assert attrs["data-broken"] == "0"
