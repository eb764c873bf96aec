"""The report opens in a real browser: Debian's Chromium, headless, on the file:// URL.

Skipped when no Chromium is installed locally; FAILS instead when the environment variable ``CI`` is set (CI's
.ci/run installs Debian's ``chromium`` and sets ``CI=1``), so a missing browser cannot pass CI silently.
"""

from __future__ import annotations

import base64
import io
import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from magspring.report import build as B
from test_report import synthetic_datasets

pytestmark = pytest.mark.browser

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]
STUDIES = ("fig3", "fig5", "fig8", "fig10", "table3")  # a report with 7 figures: every kind of panel

# appended to a copy of the report (the report itself has no script): after every image has loaded or failed,
# record on <html> how many images there are and how many did not decode
CHECKER = """<script>
window.addEventListener("load", function () {
  var imgs = document.images, broken = 0;
  for (var i = 0; i < imgs.length; i++) {
    if (!imgs[i].complete || imgs[i].naturalWidth === 0 || imgs[i].naturalHeight === 0) { broken++; }
  }
  var root = document.documentElement;
  root.setAttribute("data-images", String(imgs.length));
  root.setAttribute("data-broken", String(broken));
  root.setAttribute("data-loaded", "1");
});
</script>"""


def _chromium() -> str:
    for cand in ("/usr/bin/chromium", shutil.which("chromium"), shutil.which("chromium-browser")):
        if cand and Path(cand).is_file() and os.access(cand, os.X_OK):
            return cand
    if os.environ.get("CI"):
        pytest.fail("CI is set but no Chromium was found (/usr/bin/chromium or chromium on PATH): .ci/run must "
                    "install Debian's chromium (apt-get install -y --no-install-recommends chromium)")
    pytest.skip("no Chromium found (/usr/bin/chromium or chromium on PATH); install Debian's chromium to run "
                "the browser test")


def _run(browser: str, tmp: Path, *args: str) -> subprocess.CompletedProcess:
    cmd = [browser, *FLAGS, f"--user-data-dir={tmp / 'profile'}", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=90, check=False,
                          env={**os.environ, "HOME": str(tmp)})



def _checked_dom(browser: str, page: str, checker: str, where: Path, tmp: Path, *args: str) -> tuple[dict, str]:
    """Open a copy of ``page`` with ``checker`` (a script that sets ``data-*`` on <html>) appended, and return those
    attributes and the dumped DOM; the copy is removed afterwards."""
    check = where / "report_check.html"
    check.write_text(page.replace("</body>", checker + "\n</body>"), encoding="utf-8")
    try:
        res = _run(browser, tmp, "--virtual-time-budget=15000", *args, "--dump-dom", check.as_uri())
    finally:
        check.unlink()
    assert res.returncode == 0, res.stderr[-2000:]
    head = re.search(r"<html[^>]*>", res.stdout)
    assert head, res.stdout[:500]
    return dict(re.findall(r'(data-[a-z-]+)="([^"]*)"', head.group(0))), res.stdout

@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("browser-report")
    ds = {k: v for k, v in synthetic_datasets().items() if k in STUDIES}
    files = B.build_report(out, ds, include_missing=False)
    return files


def test_report_images_are_valid_png(report):
    from PIL import Image

    page = report.html.read_text(encoding="utf-8")
    blobs = re.findall(r'<img src="data:image/png;base64,([A-Za-z0-9+/=]+)"', page)
    assert len(blobs) == page.count("<img") == len(list((report.html.parent / "figures").glob("*.png"))) == 7
    for b in blobs:
        raw = base64.b64decode(b, validate=True)
        with Image.open(io.BytesIO(raw)) as im:
            assert im.format == "PNG"
            im.verify()
        with Image.open(io.BytesIO(raw)) as im:
            w, h = im.size
            px = np.asarray(im.convert("L"), dtype=float)
            assert w > 200 and h > 100 and px.std() > 5.0  # a drawn figure, not a blank image


def test_report_loads_in_chromium_and_no_image_is_broken(report, tmp_path):
    page = report.html.read_text(encoding="utf-8")
    attrs, dom = _checked_dom(_chromium(), page, CHECKER, report.html.parent, tmp_path)
    assert attrs.get("data-loaded") == "1", attrs
    assert attrs["data-images"] == str(page.count("<img")) == "7"
    assert attrs["data-broken"] == "0"
    # the browser parsed the tables: printed numbers are in the DOM as cells
    assert "<td>183.32 kW</td>" in dom and "<td>7.77 × 10^-6 m/s^2</td>" in dom


def test_report_screenshot_is_not_blank(report, tmp_path):
    from PIL import Image

    browser = _chromium()
    shot = tmp_path / "shot.png"
    res = _run(browser, tmp_path, "--window-size=1280,2400", "--hide-scrollbars", f"--screenshot={shot}",
               report.html.as_uri())
    assert res.returncode == 0 and shot.is_file(), res.stderr[-2000:]
    with Image.open(shot) as im:
        assert im.size == (1280, 2400)
        px = np.asarray(im.convert("L"), dtype=float)
    assert px.std() > 10.0  # text and tables, not an empty page
    assert (px < 128).mean() > 0.005  # some dark pixels (text)


# after load: the id of the element that follows the page's <header>, and how many findings link to a section that
# exists in the page
FINDINGS_CHECKER = """<script>
window.addEventListener("load", function () {
  var root = document.documentElement, head = document.body.firstElementChild;
  var next = head && head.tagName === "HEADER" ? head.nextElementSibling : null;
  var items = next ? next.querySelectorAll("li") : [], linked = 0;
  for (var i = 0; i < items.length; i++) {
    var a = items[i].querySelector("a[href^='#']");
    if (a && document.getElementById(a.getAttribute("href").slice(1))) { linked++; }
  }
  root.setAttribute("data-first", head ? head.tagName.toLowerCase() : "");
  root.setAttribute("data-after-header", next ? next.id : "");
  root.setAttribute("data-findings", String(items.length));
  root.setAttribute("data-linked", String(linked));
  root.setAttribute("data-done", "1");
});
</script>"""


def test_findings_are_the_first_block_after_the_header_in_chromium(report, tmp_path):
    page = report.html.read_text(encoding="utf-8")
    attrs, _dom = _checked_dom(_chromium(), page, FINDINGS_CHECKER, report.html.parent, tmp_path)
    assert attrs.get("data-done") == "1", attrs
    assert attrs["data-first"] == "header" and attrs["data-after-header"] == "findings", attrs
    n = int(attrs["data-findings"])
    # this report has five of the studies: the findings of those that ran, each linking to its section
    assert n >= 4 and attrs["data-linked"] == str(n), attrs


# after load, with every <details> opened (a closed one's content is not laid out, and Chromium still reports boxes
# for it): every figure image, figure caption, table, heading and paragraph as laid out by the browser; pairs whose
# boxes intersect (more than one pixel each way) and boxes that run past the page's right edge
LAYOUT_CHECKER = """<script>
window.addEventListener("load", function () {
  var det = document.querySelectorAll("details");
  for (var k = 0; k < det.length; k++) { det[k].open = true; }
  var els = document.querySelectorAll("img, figcaption, table, h1, h2, h3, p"), boxes = [], overlaps = 0,
      wide = 0, width = document.documentElement.clientWidth;
  for (var i = 0; i < els.length; i++) {
    var r = els[i].getBoundingClientRect();
    if (r.width > 0 && r.height > 0) { boxes.push([els[i], r]); }
  }
  for (var i = 0; i < boxes.length; i++) {
    var a = boxes[i][1];
    if (boxes[i][0].tagName !== "TABLE" && a.right > width + 1) { wide++; }
    for (var j = i + 1; j < boxes.length; j++) {
      var b = boxes[j][1];
      if (boxes[i][0].contains(boxes[j][0]) || boxes[j][0].contains(boxes[i][0])) { continue; }
      if (Math.min(a.right, b.right) - Math.max(a.left, b.left) > 1 &&
          Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top) > 1) { overlaps++; }
    }
  }
  var root = document.documentElement;
  root.setAttribute("data-boxes", String(boxes.length));
  root.setAttribute("data-overlaps", String(overlaps));
  root.setAttribute("data-wide", String(wide));
  root.setAttribute("data-done", "1");
});
</script>"""


def _layout(browser: str, html: str, where: Path, tmp: Path) -> dict[str, str]:
    attrs, _dom = _checked_dom(browser, html, LAYOUT_CHECKER, where, tmp, "--window-size=1280,900")
    assert attrs.get("data-done") == "1", attrs
    return attrs


def test_no_figure_caption_or_table_overlaps_another_in_chromium(report, tmp_path):
    """The page's layout: figures (their text is checked inside each PNG by tests/test_figure_layout.py), captions,
    tables, headings and paragraphs do not overlap, and no figure runs past the window at 1280 px."""
    browser = _chromium()
    page = report.html.read_text(encoding="utf-8")
    attrs = _layout(browser, page, report.html.parent, tmp_path)
    assert int(attrs["data-boxes"]) > 50, attrs
    assert attrs["data-overlaps"] == "0" and attrs["data-wide"] == "0", attrs
    # the check can fail: a figure pulled up over the paragraph before it is found
    bad = page.replace("</head>", "<style>img{margin-top:-120px;position:relative}</style></head>", 1)
    assert int(_layout(browser, bad, report.html.parent, tmp_path)["data-overlaps"]) > 0
