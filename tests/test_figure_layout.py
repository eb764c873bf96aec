"""Every figure reads: no text overlaps other text, none runs off the figure, and no legend covers data.

The figures are drawn with Agg and then measured in display pixels:

* text: every visible, non-empty :class:`matplotlib.text.Text` of the figure (titles, axis labels, tick labels in
  the view, legend entries, colour-bar labels, notes) by its window extent (``Text.get_window_extent`` with the
  renderer after ``draw``); two texts whose extents overlap by more than ``TOL_PX`` in both directions overlap,
  and a text whose extent leaves the figure's box by more than ``TOL_PX`` is clipped;
* legends inside an axes: no drawn data vertex (lines, line and poly collections, markers) lies inside the
  legend's frame.

The report's figures are checked on the synthetic datasets of tests/test_report.py (fast) and, as a slow test, on
the real quick studies (the long variable names of the real data are what made Figs. 10-11 collide); the sweep
maps and the ``magspring road`` figures on small real runs. ``test_the_checks_can_fail`` shows each check catching
a figure built to fail it.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection, PathCollection, PolyCollection
from matplotlib.figure import Figure
from matplotlib.legend import Legend
from matplotlib.text import Text

TOL_PX = 1.0


# ------------------------------------------------------------------------------------------------------------------
# the checks
# ------------------------------------------------------------------------------------------------------------------
def _tick_texts(fig: Figure) -> tuple[set[int], list[Text]]:
    """All tick label ids, and the tick labels that are drawn (visible, non-empty, tick inside the view)."""
    every: set[int] = set()
    drawn: list[Text] = []
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            lo, hi = sorted(axis.get_view_interval())
            span = hi - lo
            for tick in [*axis.get_major_ticks(), *axis.get_minor_ticks()]:
                labels = (tick.label1, tick.label2)
                every.update(id(t) for t in labels)
                loc = tick.get_loc()
                inside = loc is not None and lo - 1e-9 * abs(span) <= loc <= hi + 1e-9 * abs(span)
                if not (inside and tick.get_visible()):
                    continue
                drawn += [t for t in labels if t.get_visible() and t.get_text().strip()]
    return every, drawn


def drawn_texts(fig: Figure) -> list[Text]:
    """The figure's texts that a reader sees, after a draw."""
    every_tick, ticks = _tick_texts(fig)
    hidden_legends = [lg for lg in fig.findobj(Legend) if not lg.get_visible()]
    hidden = {id(t) for lg in hidden_legends for t in lg.get_texts()}
    others = [t for t in fig.findobj(Text) if id(t) not in every_tick and id(t) not in hidden
              and t.get_visible() and t.get_text().strip() and (t.axes is None or t.axes.get_visible())]
    return [*ticks, *others]


def _render(fig: Figure):
    if fig.canvas is None or not isinstance(fig.canvas, FigureCanvasAgg):
        FigureCanvasAgg(fig)
    fig.canvas.draw()
    return fig.canvas.get_renderer()


def layout_problems(fig: Figure) -> list[str]:
    """Overlapping and clipped texts, and legends over data, of one figure (empty: it reads)."""
    renderer = _render(fig)
    problems = []
    texts = drawn_texts(fig)
    boxes = [t.get_window_extent(renderer) for t in texts]
    fb = fig.bbox
    for t, b in zip(texts, boxes, strict=True):
        if (b.x0 < fb.x0 - TOL_PX or b.y0 < fb.y0 - TOL_PX or b.x1 > fb.x1 + TOL_PX or b.y1 > fb.y1 + TOL_PX):
            problems.append(f"clipped by the figure edge: {t.get_text()!r} at {np.round(b.extents, 1).tolist()} "
                            f"(figure {np.round(fb.extents, 1).tolist()})")
    for (t1, b1), (t2, b2) in itertools.combinations(zip(texts, boxes, strict=True), 2):
        w = min(b1.x1, b2.x1) - max(b1.x0, b2.x0)
        h = min(b1.y1, b2.y1) - max(b1.y0, b2.y0)
        if w > TOL_PX and h > TOL_PX:
            problems.append(f"overlapping text: {t1.get_text()!r} and {t2.get_text()!r} ({w:.0f} x {h:.0f} px)")
    for ax in fig.axes:
        lg = ax.get_legend()
        if lg is None or not lg.get_visible():
            continue
        frame = lg.get_window_extent(renderer)
        if not ax.bbox.overlaps(frame):
            continue  # placed outside the axes
        pts = _data_points(ax)
        if pts.size:
            inside = ((pts[:, 0] > frame.x0) & (pts[:, 0] < frame.x1) & (pts[:, 1] > frame.y0)
                      & (pts[:, 1] < frame.y1))
            if inside.any():
                problems.append(f"legend of axes {ax.get_title() or ax.get_ylabel()!r} covers {int(inside.sum())} "
                                f"data point(s)")
    return problems


def _data_points(ax) -> np.ndarray:
    """Display coordinates of the drawn data of an axes (inside its box), shape (n, 2)."""
    out = []
    for ln in ax.get_lines():
        xy = np.asarray(ln.get_xydata(), float)
        if not ln.get_visible() or not len(xy):
            continue
        d = ln.get_transform().transform(xy)  # data, or axes fraction along an axhline
        out.append(d)
        if len(d) > 1 and ln.get_linestyle() not in ("None", "", " "):  # the line between the vertices too
            fine = np.linspace(0.0, 1.0, 9)[1:-1]
            seg = d[:-1, None, :] + fine[None, :, None] * (d[1:, None, :] - d[:-1, None, :])
            out.append(seg.reshape(-1, 2))
    for c in ax.collections:
        if not c.get_visible():
            continue
        if isinstance(c, (LineCollection, PolyCollection)):
            for p in c.get_paths():
                v = c.get_transform().transform(p.vertices)
                if isinstance(c, LineCollection) and len(v) > 1:
                    fine = np.linspace(0.0, 1.0, 17)
                    v = np.concatenate([v[i] + fine[:, None] * (v[i + 1] - v[i]) for i in range(len(v) - 1)])
                out.append(v)
        elif isinstance(c, PathCollection):
            out.append(c.get_offset_transform().transform(c.get_offsets()))
    if not out:
        return np.empty((0, 2))
    pts = np.concatenate([np.asarray(o, float).reshape(-1, 2) for o in out])
    pts = pts[np.isfinite(pts).all(axis=1)]
    b = ax.bbox
    keep = (pts[:, 0] >= b.x0) & (pts[:, 0] <= b.x1) & (pts[:, 1] >= b.y0) & (pts[:, 1] <= b.y1)
    return pts[keep]


def _assert_reads(figs) -> None:
    report = {f.get_label() or f"figure {i}": layout_problems(f) for i, f in enumerate(figs)}
    bad = {k: v for k, v in report.items() if v}
    assert not bad, "figures that do not read:\n" + "\n".join(f"{k}: {p}" for k, v in bad.items() for p in v[:12])


# ------------------------------------------------------------------------------------------------------------------
# the checks can fail
# ------------------------------------------------------------------------------------------------------------------
def test_the_checks_can_fail():
    fig = Figure(figsize=(4, 3), dpi=100, layout="constrained")
    ax1, ax2 = fig.subplots(2, 1)
    ax1.set_ylabel("a label far longer than its short panel is tall, so it runs into the next one")
    ax2.set_ylabel("a second label far longer than its panel, which the first one runs into")
    assert any(p.startswith("overlapping text") for p in layout_problems(fig))

    fig = Figure(figsize=(4, 3), dpi=100)
    ax = fig.subplots()
    ax.text(0.9, 0.5, "this note runs off the right edge of the figure", transform=ax.transAxes)
    assert any(p.startswith("clipped") for p in layout_problems(fig))

    fig = Figure(figsize=(4, 3), dpi=100, layout="constrained")
    ax = fig.subplots()
    x = np.linspace(0, 1, 200)
    ax.plot(x, np.ones_like(x), label="flat line through the legend")
    ax.set_ylim(0, 2)
    ax.legend(loc="center left")
    assert any("covers" in p for p in layout_problems(fig))

    fig = Figure(figsize=(4, 3), dpi=100, layout="constrained")
    ax = fig.subplots()
    ax.hlines([1.0], [0.7], [1.0], lw=2, label="segment under the legend")
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1.05)
    ax.legend(loc="upper right")
    assert any("covers" in p for p in layout_problems(fig))

    fig = Figure(figsize=(4, 3), dpi=100, layout="constrained")  # and a clean figure passes
    ax = fig.subplots()
    ax.plot(x, x, label="y = x")
    ax.set(xlabel="x [-]", ylabel="y [-]", title="clean")
    ax.legend(loc="lower right")
    assert layout_problems(fig) == []


# ------------------------------------------------------------------------------------------------------------------
# the report's figures
# ------------------------------------------------------------------------------------------------------------------
def test_report_figures_on_synthetic_data_read():
    from magspring.report.figures import plot_study
    from test_report import synthetic_datasets

    figs = [f for name, ds in synthetic_datasets().items() for f in plot_study(name, ds)]
    assert len(figs) >= 13
    _assert_reads(figs)


@pytest.fixture(scope="module")
def quick_datasets():
    """The real studies, quick settings (about a minute on one core)."""
    from magspring.studies.paper import STUDIES

    return {name: study.run(quick=True) for name, study in STUDIES.items()}


@pytest.mark.slow
def test_report_figures_on_the_real_quick_studies_read(quick_datasets):
    from magspring.report.figures import plot_study

    figs = [f for name, ds in quick_datasets.items() for f in plot_study(name, ds)]
    labels = [f.get_label() for f in figs]
    assert {"fig3", "fig5a", "fig6", "fig10", "fig11", "fig12", "fig13"} <= set(labels)
    _assert_reads(figs)


# ------------------------------------------------------------------------------------------------------------------
# the sweep maps and the road figures
# ------------------------------------------------------------------------------------------------------------------
ROAD_SWEEP = """
[study]
name = "speed-class"
metrics = ["mean_electrical_power_W", "a_w_m_s2"]
[system]
kind = "quarter-car"
[excitation]
kind = "road"
iso = "C"
seed = 3
length = "120m"
[run]
output_rate = "200Hz"
[parameters."road.speed"]
values = ["30km/h", "60km/h", "90km/h"]
[parameters."road.iso"]
values = ["B", "C"]
"""


@pytest.fixture(scope="module")
def road_sweep(tmp_path_factory):
    from magspring.studies.sweep import SweepSpec, run_sweep

    path = tmp_path_factory.mktemp("sweep") / "study.toml"
    path.write_text(ROAD_SWEEP, encoding="utf-8")
    return run_sweep(SweepSpec.from_toml(path), progress=False)


def _capture_sweep_figures(monkeypatch) -> list[tuple[Figure, list[str], list[str]]]:
    """Check each sweep figure as plot_sweep saves it (it closes them right after)."""
    import magspring.io.results as results

    seen: list[tuple[Figure, list[str], list[str]]] = []
    save = results.atomic_savefig

    def checked(fig, path, **kw):
        seen.append((fig, layout_problems(fig), [t.get_text() for t in drawn_texts(fig)]))
        return save(fig, path, **kw)

    monkeypatch.setattr(results, "atomic_savefig", checked)
    return seen


def test_sweep_maps_show_speed_in_the_unit_the_study_gave_and_read(road_sweep, tmp_path, monkeypatch):
    from magspring.report.sweep_plots import given_units, plot_sweep

    assert road_sweep["speed"].attrs["units"] == "m/s"  # stored in SI
    assert given_units(road_sweep) == {"speed": ("km/h", pytest.approx(1 / 3.6))}
    seen = _capture_sweep_figures(monkeypatch)
    files = plot_sweep(road_sweep, tmp_path)
    assert {f.name for f in files} == {"mean_electrical_power_W.png", "a_w_m_s2.png", "status.png"}
    assert len(seen) == 3
    for fig, problems, texts in seen:
        assert problems == [], problems
        ax = fig.axes[0]
        assert ax.get_xlabel() == "speed [km/h]"
        assert {"30", "60", "90"} <= set(texts), texts  # the grid's speeds as the study gave them
        assert not any("8.33" in t or "16.6" in t for t in texts), texts  # not in m/s


def test_a_sweep_given_in_si_keeps_its_si_axis(road_sweep):
    from magspring.report.sweep_plots import given_units

    ds = road_sweep.copy()
    ds.attrs["spec_toml"] = ROAD_SWEEP.replace('"30km/h", "60km/h", "90km/h"', "8.3333, 16.667, 25.0")
    assert given_units(ds) == {}


def test_an_all_nan_metric_gets_a_note_not_an_empty_map(tmp_path):
    import xarray as xr

    from magspring.report.sweep_plots import plot_sweep

    f = np.array([1.0, 2.0, 5.0])
    a = np.array([0.5, 1.0])
    ds = xr.Dataset({"status": (("frequency", "amplitude"), np.full((3, 2), "ok")),
                     "p": (("frequency", "amplitude"), np.arange(6.0).reshape(3, 2) + 1, {"units": "W"}),
                     "gone": (("frequency", "amplitude"), np.full((3, 2), np.nan), {"units": "W"})},
                    coords={"frequency": ("frequency", f, {"units": "Hz"}),
                            "amplitude": ("amplitude", a, {"units": "m/s^2"})}, attrs={"study": "nan"})
    notes: list[str] = []
    with pytest.warns(UserWarning, match="gone: no map drawn"):
        files = plot_sweep(ds, tmp_path, skipped=notes)
    assert {p.name for p in files} == {"p.png", "status.png"}
    assert not (tmp_path / "gone.png").exists()
    assert len(notes) == 1 and notes[0].startswith("gone: no map drawn - no finite value at the 6 ok point(s)")


def test_road_figures_read_and_their_legends_cover_no_segment():
    from magspring.cli.road import iri_table_report, road_report
    from magspring.io.roads import read_iri_table, read_profile, resolve_road
    from magspring.report.road_plots import plot_iri_table, plot_road_profile

    prof = read_profile(resolve_road("sorel"))
    rep = road_report(prof, segment_length=100.0)
    fig = plot_road_profile(prof.distance, prof.elevation, rep, prof.name)
    table = iri_table_report(read_iri_table(resolve_road("brisbane-like")))
    _assert_reads([fig, plot_iri_table(table)])
