"""Every command the README and the docs show runs (issue 14): a user who copies a line gets a result, not an error.

What is collected:

* every line starting with ``magspring`` (``$ `` prompts stripped, ``\\`` continuations joined) in the fenced
  ``bash``/``console``/``shell`` blocks of ``README.md`` and ``docs/**/*.md``;
* every inline code span of ``README.md`` that starts with ``magspring`` (its command table); ``[--option]``
  brackets are dropped, so the fullest form runs;
* the ``python`` blocks of ``README.md``, run as a script.

A block preceded by ``<!-- not-runnable: REASON -->`` is skipped (the reason is required); install commands
(``pip``, ``python3 -m venv``) run only in CI's newcomer stage (``.ci/run``). Placeholders (FILE, DIR, ADDR and the
file names the docs use: my_road.csv, run.toml...) come from :data:`PLACEHOLDERS` and the fixtures; a TOML block whose
first line is ``# NAME.toml`` is written to NAME.toml. Commands the text calls long get the options of
:data:`SHORTEN` (``--quick``, a short duration, a small optimiser). Each file's commands run in order in one temporary
folder, so a later line may use what an earlier one wrote (``sweep --plot fig5`` after ``sweep ... --out fig5``).
"""

from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOC_FILES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]

_FENCE = re.compile(
    r"^(?P<skip><!--\s*not-runnable:(?P<why>[^>]*)-->\s*\n)?```(?P<lang>[\w-]*)[^\n]*\n(?P<body>.*?)^```",
    re.M | re.S)
_SHELL = {"bash", "console", "shell", "sh"}

PLACEHOLDERS = {
    "FILE": "road_in_metres.csv",  # a profile file (station, elevation in metres; written by the fixture)
    "DIR": "out-dir",
    "CONFIG.toml": "run.toml",
}
"""Placeholder -> what the test puts there ("ADDR" becomes the address of a local Dask scheduler)."""

SHORTEN: list[tuple[str, list[str]]] = [
    # the full reproduction is the newcomer stage's job; here the same command with --quick
    (r"^magspring reproduce(?!.*--quick)", ["--quick"]),
    # a full design optimisation takes minutes: three generations of a small population on short runs (with each
    # design's own unsprung parts on the wheel a 2 x 1 or 3 x 2 search of a 400 kg corner finds no feasible design
    # for seed 1; 5 x 3 finds one for seeds 1 and 2, measured); a 4 s record's statistical error is too large for any
    # design to show the comfort limit at 95 % confidence, so the short search judges the record's estimates
    (r"^magspring design(?!.*--feasibility)", ["--maxiter", "3", "--popsize", "5", "--duration", "4s",
                                                "--confidence", "0.5"]),
]
"""Command pattern -> options appended (the docs say these commands are long)."""


@dataclass(frozen=True)
class Command:
    source: str   # file:line
    text: str     # as written, placeholders substituted


def _blocks(path: Path):
    text = path.read_text(encoding="utf-8")
    for m in _FENCE.finditer(text):
        line = text.count("\n", 0, m.start("body")) + 1
        why = (m.group("why") or "").strip() if m.group("skip") else None
        yield m.group("lang").lower(), m.group("body"), line, why


def _shell_commands(body: str, first_line: int, path: Path) -> list[tuple[int, str]]:
    out, buf, start = [], "", None
    for i, raw in enumerate(body.splitlines()):
        ln = raw.rstrip()
        if ln.startswith("$ "):
            ln = ln[2:]
        if buf:
            buf += " " + ln.strip()
        elif ln.startswith("magspring"):
            buf, start = ln, first_line + i
        else:
            continue
        if buf.endswith("\\"):
            buf = buf[:-1]
            continue
        out.append((start, _strip_comment(buf)))
        buf = ""
    return out


def _strip_comment(cmd: str) -> str:
    parts = shlex.split(cmd, comments=True)
    return shlex.join(parts)


def _inline_readme_commands() -> list[tuple[int, str]]:
    out = []
    for i, ln in enumerate((ROOT / "README.md").read_text(encoding="utf-8").splitlines(), start=1):
        if not ln.startswith("|"):
            continue
        for span in re.findall(r"`([^`]+)`", ln):
            if span.startswith("magspring "):
                out.append((i, re.sub(r"\[([^\]]*)\]", r"\1", span)))
    return out


def _table_sources() -> set[str]:
    return {f"README.md:{n}" for n, _c in _inline_readme_commands()}


def collect() -> dict[Path, list[Command]]:
    """The runnable shell commands of each documentation file, in order."""
    found: dict[Path, list[Command]] = {}
    for path in DOC_FILES:
        cmds: list[Command] = []
        rel = path.relative_to(ROOT)
        if path.name == "README.md":
            cmds += [Command(f"{rel}:{n}", c) for n, c in _inline_readme_commands()]
        for lang, body, line, why in _blocks(path):
            if why is not None or lang not in _SHELL:
                continue
            cmds += [Command(f"{rel}:{n}", c) for n, c in _shell_commands(body, line, path)]
        if cmds:
            found[path] = cmds
    return found


def test_skipped_blocks_give_a_reason():
    for path in DOC_FILES:
        for _lang, _body, line, why in _blocks(path):
            assert why is None or why, f"{path.relative_to(ROOT)}:{line}: not-runnable needs a reason"


def test_collection_finds_the_readme_commands():
    """The collector itself: it must see the README's table and blocks (or this whole test would pass vacuously)."""
    cmds = [c.text for c in collect()[ROOT / "README.md"]]
    assert "magspring simulate --system quarter-car --iso C --speed 100km/h" in cmds
    assert any(c.startswith("magspring sweep examples/fig5-grid.toml --out fig5") for c in cmds)
    assert sum(len(v) for v in collect().values()) >= 30


def _write_inputs(folder: Path) -> None:
    from magspring import roads
    from magspring.io.roads import write_profile

    for name in ("examples",):
        shutil.copytree(ROOT / name, folder / name)
    p = roads.iso8608_profile("C", length=600.0, dx=0.05, seed=3)
    # a measured-style file in millimetres (the docs read it with --unit mm / elevation_unit="mm")
    mm = folder / "my_road.csv"
    mm.write_text("station_m,elevation_mm\n" + "\n".join(f"{x:.3f},{1e3 * z:.4f}" for x, z in
                                                           zip(p.distance, p.elevation, strict=True)) + "\n")
    write_profile(p, folder / "road_in_metres.csv")
    try:  # the OpenCRG how-to reads belgian_block.crg at v = +-0.75 m: a 2 m wide surface from the same profile
        from pyopencrg.generate import from_longitudinal_profile

        crg = from_longitudinal_profile(p.distance, p.elevation, width=2.0, v_inc=0.25)
        crg.save(str(folder / "belgian_block.crg"))
    except ImportError:
        pass
    # TOML blocks that name their file in their first line
    for path in DOC_FILES:
        for lang, body, _line, _why in _blocks(path):
            first = body.splitlines()[0].strip() if body.strip() else ""
            m = re.match(r"#\s*([\w.-]+\.toml)\b", first)
            if lang == "toml" and m and not (folder / m.group(1)).exists():
                (folder / m.group(1)).write_text(body, encoding="utf-8")


def _argv(cmd: Command, addr: str | None) -> list[str]:
    text = cmd.text
    for k, v in PLACEHOLDERS.items():
        text = re.sub(rf"(?<![\w.-]){re.escape(k)}(?![\w.-])", v, text)
    if "ADDR" in text or "tcp://127.0.0.1:8786" in text:
        if addr is None:
            pytest.skip("needs dask")
        text = text.replace("ADDR", addr).replace("tcp://127.0.0.1:8786", addr)
    argv = shlex.split(text)
    for pat, extra in SHORTEN:
        if re.search(pat, text):
            argv += extra
    return argv


@pytest.fixture(scope="module")
def dask_address():
    distributed = pytest.importorskip("dask.distributed")
    cluster = distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False, protocol="tcp",
                                       host="127.0.0.1",
                                       dashboard_address=None)
    try:
        yield cluster.scheduler_address
    finally:
        cluster.close()


@pytest.mark.slow
@pytest.mark.parametrize("path", sorted(collect()), ids=lambda p: str(p.relative_to(ROOT)))
def test_documented_commands_run(path, tmp_path, monkeypatch, dask_address, capsys):
    from magspring.cli import main

    # the README's command table and its blocks are separate walks through the docs: each gets its own folder
    failures = []
    groups: dict[str, list[Command]] = {}
    for cmd in collect()[path]:
        groups.setdefault("table" if cmd.source in _table_sources() else "blocks", []).append(cmd)
    for name, cmds in groups.items():
        folder = tmp_path / name
        folder.mkdir()
        monkeypatch.chdir(folder)
        _write_inputs(folder)
        for cmd in cmds:
            argv = _argv(cmd, dask_address)
            assert argv[0] == "magspring"
            code = main(argv[1:])
            cap = capsys.readouterr()
            if code != 0:
                failures.append(f"{cmd.source}: {shlex.join(argv)} -> exit {code}: {cap.err.strip()[-400:]}")
    assert not failures, "\n".join(failures)


@pytest.mark.slow
def test_readme_python_block_runs(tmp_path):
    """The README's Python example, as a script in a fresh interpreter (the user's first Python session)."""
    blocks = [(b, line) for lang, b, line, why in _blocks(ROOT / "README.md") if lang == "python" and why is None]
    assert blocks, "the README shows no runnable Python example"
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    for body, line in blocks:
        script = tmp_path / f"readme_{line}.py"
        script.write_text("import matplotlib\nmatplotlib.use('Agg')\n" + body, encoding="utf-8")
        proc = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True,
                              timeout=900, env={**os.environ, "MPLBACKEND": "Agg"})
        assert proc.returncode == 0, f"README.md:{line}: {proc.stderr[-2000:]}"


def test_ci_runs_the_readme_first_block_verbatim_with_no_extras():
    """The newcomer stage and the README's first block stay tied: if either changes alone, this fails."""
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    first = next(m for m in _FENCE.finditer(readme))
    marker_pos = readme.find("ci:main-command")
    assert 0 <= marker_pos < first.start("body"), "the README's first code block must carry the ci:main-command marker"
    cmd = first.group("body").strip().splitlines()[0]
    assert "magspring reproduce" in cmd, cmd
    installs = re.findall(r"pip install (\S+)", cmd)
    assert installs == ["."], f"the first block must install the project with no extras (pip install .): {cmd}"
    assert "readme_block 'ci:main-command'" in ci and 'bash -c "$main_cmd"' in ci
    assert "python -m build" in ci.replace('"$WORK/tools/bin/python"', "python")
    assert ".ci/check_report.py" in ci
    # the awk rule of .ci/run reads the same line as this test
    proc = subprocess.run(["bash", "-c", "awk -v marker='ci:main-command' '$0 ~ marker {f=1; next} f && /^```/"
                           "{if (inblock) exit; inblock=1; next} f && inblock {print; exit}' README.md"],
                          cwd=ROOT, capture_output=True, text=True, check=True)
    assert proc.stdout.strip() == cmd
