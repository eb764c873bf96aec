"""The documentation builds with warnings as errors, and every gallery example runs.

* ``test_gallery_example_runs``: each ``docs/examples/plot_*.py`` runs as a script (quick settings, Agg backend),
  with or without Sphinx installed, in a few seconds.
* ``test_docs_build_warnings_as_errors`` (slow): ``python -m sphinx -W --keep-going -b html docs <tmp>``, which
  executes the gallery again, generates the API reference from the docstrings and the CLI reference from the
  app. It needs the ``docs`` extra; without it the test is skipped, **except in CI** (the environment variable
  ``CI`` is set), where a missing documentation toolchain is a failure.
"""

from __future__ import annotations

import importlib.util
import os
import re
import runpy
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
EXAMPLES = sorted((DOCS / "examples").glob("plot_*.py"))
DOC_TOOLS = ("sphinx", "numpydoc", "sphinx_gallery", "myst_parser", "pydata_sphinx_theme")
# Each example takes a few seconds with a warm numba cache (0.1-1.1 s in-process, 2-6 s as a fresh script). The
# first example to use a kernel specialisation in a cold process also pays its JIT compilation (~30 s), so the
# limit only catches runaway settings (a --full grid left in by mistake), not a slow machine.
EXAMPLE_TIME_LIMIT_S = 180.0



def test_there_are_examples():
    assert len(EXAMPLES) >= 8


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_gallery_example_runs(path, monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    monkeypatch.setattr(sys, "argv", [str(path)])  # quick settings: no --full
    monkeypatch.chdir(path.parent)
    t0 = time.perf_counter()
    try:
        runpy.run_path(str(path), run_name="__main__")
        assert plt.get_fignums(), f"{path.name} made no figure"
    finally:
        plt.close("all")
    elapsed = time.perf_counter() - t0
    assert elapsed < EXAMPLE_TIME_LIMIT_S, f"{path.name} took {elapsed:.1f} s with its quick settings"


def _missing_tools() -> list[str]:
    return [m for m in DOC_TOOLS if importlib.util.find_spec(m) is None]


@pytest.mark.slow
def test_docs_build_warnings_as_errors(tmp_path):
    missing = _missing_tools()
    if missing:
        msg = f"documentation tools not installed: {', '.join(missing)} (pip install -e '.[docs]')"
        if os.environ.get("CI"):
            pytest.fail(f"{msg}; CI must build the docs")
        pytest.skip(msg)
    out = tmp_path / "html"
    env = {**os.environ, "MPLBACKEND": "Agg"}
    cmd = [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-b", "html", "-q",
           "-d", str(tmp_path / "doctrees"), str(DOCS), str(out)]
    proc = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=1800)
    assert proc.returncode == 0, f"sphinx-build failed ({proc.returncode}):\n{proc.stderr[-6000:]}"
    # every example was executed into a gallery page, and the generated pages exist
    for ex in EXAMPLES:
        page = out / "auto_examples" / f"{ex.stem}.html"
        assert page.is_file(), f"no gallery page for {ex.name}"
        assert "sphx-glr-single-img" in page.read_text() or "sphx-glr-multi-img" in page.read_text(), (
            f"{ex.name}: the gallery page shows no figure"
        )
    # the page's text without markup (the HTML splits "magspring compare" into several <span> elements)
    cli = " ".join(re.sub(r"<[^>]+>", " ", (out / "cli.html").read_text()).split())
    for name in ("simulate", "road", "spring", "compare", "reproduce", "sweep", "design"):
        assert f"magspring {name}" in cli, f"the CLI reference lacks magspring {name}"
    assert (out / "api" / "generated" / "magspring.physics.magnets.html").is_file()
    # equations render offline: MathJax is served from _static (sphinx-mathjax-offline), no page loads a script
    # from the network, and the pages with math point at the local copy
    assert (out / "_static" / "mathjax" / "tex-chtml.js").is_file(), "the local MathJax was not copied"
    remote: dict[str, str] = {}
    math_pages = 0
    for page in out.rglob("*.html"):
        text = page.read_text(encoding="utf-8")
        for src in re.findall(r"<script\b[^>]*\bsrc=[\"']([^\"']+)[\"']", text):
            if re.match(r"(?i)(https?:)?//", src):
                remote.setdefault(src, str(page.relative_to(out)))
            local = src.split("?")[0]  # Sphinx appends ?v=<hash>
            if local.endswith("mathjax/tex-chtml.js"):
                math_pages += 1
                assert (page.parent / local).resolve() == (out / "_static/mathjax/tex-chtml.js").resolve(), src
    assert not remote, f"pages load scripts from the network: {remote}"
    bounds = (out / "physics" / "bounds.html").read_text(encoding="utf-8")
    assert 'class="math' in bounds and "_static/mathjax/tex-chtml.js" in bounds
    assert math_pages >= 5
    # the front page: install box, the ten-line example's figure, citation, changelog
    def words(name: str) -> str:  # a page's text without markup (highlighted code is split into <span>s)
        return " ".join(re.sub(r"<[^>]+>", " ", (out / name).read_text(encoding="utf-8")).split())

    index = (out / "index.html").read_text(encoding="utf-8")
    assert re.search(r"<img[^>]+src=\"[^\"]*index-\d+\.png\"", index), "the front page shows no example figure"
    assert "pip install ." in words("index.html") and "citing.html" in index and "changelog.html" in index
    assert "Changelog" in words("changelog.html")
    assert "cff-version : 1.2.0" in words("citing.html") or "cff-version: 1.2.0" in words("citing.html")


# ------------------------------------------------------------------------------------------------------------------
# every ISO 8608 class named in the prose carries its IRI, computed by the library
# ------------------------------------------------------------------------------------------------------------------
CLASS_PAGES = [DOCS / "index.md", DOCS / "paper.md", DOCS / "physics" / "bounds.md", DOCS / "howto" / "compare.md",
               DOCS / "conventions.md", *EXAMPLES]
_CLASS = re.compile(r"\bclass(?:es)? ([A-H])\b")
_CLASS_IRI = re.compile(r"\bclass ([A-H])\b[^.;]{0,60}?\(IRI (?:about |of about )?(\d+(?:\.\d+)?) m/km")


def _prose(path: Path) -> list[tuple[int, str]]:
    """The prose lines of a page (code blocks and example code left out), with their line numbers."""
    lines, out, fence = path.read_text(encoding="utf-8").splitlines(), [], False
    if path.suffix == ".py":  # an example: its docstring only
        doc = path.read_text(encoding="utf-8").split('"""')
        return [(i, ln) for i, ln in enumerate(doc[1].splitlines() if len(doc) > 2 else [])]
    for i, ln in enumerate(lines, 1):
        if ln.lstrip().startswith(("```", "~~~")):
            fence = not fence
            continue
        if not fence and not ln.startswith("   "):
            out.append((i, ln))
    return out


def test_every_iso_class_in_the_prose_has_its_iri_beside_it():
    missing = []
    for page in CLASS_PAGES:
        prose = _prose(page)
        for k, (i, ln) in enumerate(prose):
            if _CLASS.search(ln):
                near = " ".join(t for _, t in prose[max(0, k - 1):k + 2])  # a sentence may wrap
                if "IRI" not in near:
                    missing.append(f"{page.relative_to(ROOT)}:{i}: {ln.strip()}")
    assert not missing, "ISO 8608 classes named without their IRI:\n" + "\n".join(missing)


def test_the_quoted_class_iri_is_the_librarys():
    from magspring import roads

    quoted = []
    for page in CLASS_PAGES:
        text = " ".join(t for _, t in _prose(page))
        quoted += [(page.name, c, float(v)) for c, v in _CLASS_IRI.findall(" ".join(text.split()))]
    assert len(quoted) >= 5, quoted
    for name, c, v in quoted:
        want = roads.iri_from_gd(roads.iso8608_gd0(c))
        digits = len(str(v).split(".")[1]) if "." in str(v) else 0
        assert abs(v - want) <= 0.5 * 10 ** -digits + 1e-9, f"{name}: class {c} quoted as IRI {v}, library {want:.3f}"
    assert any(c == "C" and v == 8.7 for _, c, v in quoted)
