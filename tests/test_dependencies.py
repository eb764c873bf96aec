"""Every import under ``src/`` is declared (or lazy and in an extra), and every declared dependency is used.

v0.1 imported ``click`` without declaring it; the test extras (dask) brought click along, so the suite passed while
``magspring reproduce`` crashed on every fresh machine. Two checks make that class of defect fail here:

* a static check: each top-level import maps to a requirement of ``pyproject.toml`` (an eager import to a core
  dependency; an import inside a function or an ``except ImportError`` guard may come from an extra), and each core
  dependency is imported somewhere;
* a dynamic check: in a fresh interpreter where every installed module outside the core dependencies' closure is
  hidden (dask, click, magpylib... are installed here for other tests), every module of the package imports and the
  CLI runs ``--help``, ``--version`` and ``info``.
"""

from __future__ import annotations

import ast
import functools
import json
import os
import re
import subprocess
import sys
import textwrap
from importlib import metadata
from pathlib import Path

import pytest

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib  # type: ignore[no-redef]

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "magspring"

# import name -> distribution name, where they differ and the distribution may not be installed to ask
_ALIASES = {"yaml": "pyyaml", "netCDF4": "netcdf4", "dateutil": "python-dateutil", "PIL": "pillow"}


def _norm(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def _req_name(req: str) -> str:
    return _norm(re.split(r"[\s<>=!~;\[(]", req.strip(), maxsplit=1)[0])


def _pyproject() -> dict:
    return tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))


def _declared() -> tuple[set[str], dict[str, set[str]]]:
    proj = _pyproject()["project"]
    core = {_req_name(r) for r in proj["dependencies"]}
    extras = {k: {_req_name(r) for r in v} for k, v in proj.get("optional-dependencies", {}).items()}
    return core, extras


@functools.lru_cache(maxsize=1)
def _packages_distributions() -> dict[str, list[str]]:
    return metadata.packages_distributions()  # scans every installed distribution: once per session


def _dist_of(module: str) -> str:
    dists = _packages_distributions().get(module)
    if dists:
        return _norm(dists[0])
    return _norm(_ALIASES.get(module, module))


class _Imports(ast.NodeVisitor):
    """Top-level module names imported by a file, each marked eager (module level) or lazy."""

    def __init__(self) -> None:
        self.found: list[tuple[str, bool, int]] = []
        self._lazy = 0

    def _guarded(self, node: ast.Try) -> bool:
        names = []
        for h in node.handlers:
            t = h.type
            for e in (t.elts if isinstance(t, ast.Tuple) else [t]):
                if isinstance(e, ast.Name):
                    names.append(e.id)
        return any(n in ("ImportError", "ModuleNotFoundError", "Exception") for n in names)

    def visit_FunctionDef(self, node):
        self._lazy += 1
        self.generic_visit(node)
        self._lazy -= 1

    visit_AsyncFunctionDef = visit_FunctionDef

    def visit_Try(self, node):
        guarded = self._guarded(node)
        self._lazy += guarded
        for n in node.body:
            self.visit(n)
        self._lazy -= guarded
        for n in node.handlers + node.orelse + node.finalbody:
            self.visit(n)

    def visit_If(self, node):
        # `if TYPE_CHECKING:` and version checks are not run-time imports of a missing package
        src = ast.unparse(node.test)
        cond = "TYPE_CHECKING" in src or "version_info" in src
        self._lazy += cond
        self.generic_visit(node)
        self._lazy -= cond

    def visit_Import(self, node):
        for a in node.names:
            self.found.append((a.name.split(".")[0], self._lazy == 0, node.lineno))

    def visit_ImportFrom(self, node):
        if node.level == 0 and node.module:
            self.found.append((node.module.split(".")[0], self._lazy == 0, node.lineno))


def _all_imports() -> list[tuple[str, bool, str]]:
    out = []
    stdlib = set(sys.stdlib_module_names) | {"__future__"}
    for f in sorted(SRC.rglob("*.py")):
        v = _Imports()
        v.visit(ast.parse(f.read_text(encoding="utf-8"), filename=str(f)))
        for mod, eager, line in v.found:
            if mod in stdlib or mod == "magspring":
                continue
            out.append((mod, eager, f"{f.relative_to(ROOT)}:{line}"))
    return out


def test_every_import_is_declared():
    core, extras = _declared()
    in_extras = set().union(*extras.values()) if extras else set()
    problems = []
    for mod, eager, where in _all_imports():
        dist = _dist_of(mod)
        if dist in core:
            continue
        if eager:
            where_declared = [k for k, v in extras.items() if dist in v]
            problems.append(f"{where}: module-level import of {mod!r} ({dist}), which is "
                            + (f"only in the extra(s) {where_declared}; import it lazily" if where_declared
                               else "not declared in pyproject.toml"))
        elif dist not in in_extras:
            problems.append(f"{where}: import of {mod!r} ({dist}), declared neither as a dependency nor in an extra")
    assert not problems, "\n".join(problems)


def test_every_core_dependency_is_imported():
    core, _ = _declared()
    used = {_dist_of(mod) for mod, _eager, _w in _all_imports()}
    unused = sorted(core - used)
    assert not unused, f"declared in [project] dependencies but never imported under src/: {unused}"


def _core_closure() -> set[str]:
    """Distributions pulled in by the core dependencies (installed ones, recursively, markers evaluated)."""
    from packaging.requirements import Requirement

    core, _ = _declared()
    seen: set[str] = set()
    todo = list(core)
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        try:
            reqs = metadata.requires(name) or []
        except metadata.PackageNotFoundError:
            continue
        for r in reqs:
            req = Requirement(r)
            if req.marker is not None and not req.marker.evaluate({"extra": ""}):
                continue
            todo.append(_norm(req.name))
    return seen


def test_package_imports_and_cli_runs_with_only_the_core_dependencies(tmp_path):
    pytest.importorskip("packaging")
    allowed = _core_closure() | {"magspring"}
    installed: dict[str, str] = {}
    for mod, dists in metadata.packages_distributions().items():
        for d in dists:
            installed.setdefault(mod, _norm(d))
    hidden = sorted(m for m, d in installed.items() if d not in allowed and m not in sys.stdlib_module_names)
    assert "dask" in hidden or "dask" not in installed  # the check hides what the extras brought in
    script = textwrap.dedent(f"""
        import importlib, importlib.machinery, importlib.util, json, os, pkgutil, sys, io, contextlib
        HIDDEN = set({json.dumps(hidden)})

        # the path finder no longer sees the hidden packages: `import dask` raises ModuleNotFoundError and
        # importlib.util.find_spec("dask") is None, exactly as when the package is not installed
        class HidingPathFinder:
            @classmethod
            def find_spec(cls, name, path=None, target=None):
                if name.split(".")[0] in HIDDEN:
                    return None
                return importlib.machinery.PathFinder.find_spec(name, path, target)

            @classmethod
            def find_distributions(cls, *args, **kwargs):
                return importlib.machinery.PathFinder.find_distributions(*args, **kwargs)

            @classmethod
            def invalidate_caches(cls):
                importlib.machinery.PathFinder.invalidate_caches()

        sys.meta_path[:] = [HidingPathFinder if f is importlib.machinery.PathFinder else f for f in sys.meta_path]
        assert importlib.util.find_spec("dask") is None
        import magspring
        failed = []
        for m in pkgutil.walk_packages(magspring.__path__, "magspring."):
            if m.name.endswith("__main__"):  # runs the CLI on import
                continue
            try:
                importlib.import_module(m.name)
            except Exception as exc:
                failed.append(f"{{m.name}}: {{type(exc).__name__}}: {{exc}}")
        from magspring.cli import main
        codes = []
        for args in (["--help"], ["--version"], ["info"]):
            buf = io.StringIO()
            with contextlib.redirect_stdout(buf):
                codes.append(main(args))
        with open(os.environ["MAGSPRING_DEPCHECK_REPORT"], "w") as fh:
            json.dump({{"failed": failed, "codes": codes}}, fh)
    """)
    report = tmp_path / "report.json"
    env = {**os.environ, "MPLBACKEND": "Agg", "MAGSPRING_DEPCHECK_REPORT": str(report)}
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=tmp_path,
                          timeout=300, env=env)
    assert proc.returncode == 0, proc.stderr[-3000:]
    rep = json.loads(report.read_text())
    assert rep["failed"] == [], "\n".join(rep["failed"])
    assert rep["codes"] == [0, 0, 0], proc.stderr[-3000:]


def test_one_version_everywhere():
    """pyproject.toml, magspring.__version__, CITATION.cff and the newest CHANGELOG.md section name one version."""
    import magspring

    v = _pyproject()["project"]["version"]
    assert magspring.__version__ == v
    cff = (ROOT / "CITATION.cff").read_text(encoding="utf-8")
    assert re.search(rf"^version: {re.escape(v)}$", cff, re.M), "CITATION.cff names another version"
    changelog = (ROOT / "CHANGELOG.md").read_text(encoding="utf-8")
    sections = re.findall(r"^## \[([^\]]+)\]", changelog, re.M)
    assert sections and sections[0] in (v, "Unreleased") and v in sections, sections
