"""The house rules of ``src/magspring`` (issue 15): one-way layers, no import cycles, one job per module, no copies.

Each rule is checked from the source, not from a list kept by hand:

* **layers** (DESIGN.md section 2): every ``import`` under ``src/`` (at module level or inside a function) is parsed
  and its target's layer must be one the importer may use. physics and excitation import nothing above them; solve
  takes no private name of physics; studies import neither report, nor cli, nor matplotlib; nothing imports another
  package's private name (``_x``). The one sanctioned way up is :mod:`magspring._moved`, whose lazy, warning
  re-exports keep the old path of a name that moved up a layer;
* **no module-level import cycles** (imports at the top of a module, the ones that run at import time);
* **the API keeps its paths**: every name the API reference documented at v0.2.0
  (``tests/data/api_reference_names.txt``) imports from its documented module; one that moved up a layer does so
  with a ``DeprecationWarning`` naming where it went;
* **one job per module**: each opens with a docstring, none is over about 600 lines (the compiled kernels, one
  algorithm each, may reach 1,000), none over 1,000;
* **no copied blocks**: pylint's duplicate-code check reports nothing at 6 lines (docstrings, comments, imports and
  signatures ignored, pylint's defaults). pylint is a test tool (GPL-2), never imported by ``src/``; it is in the
  ``test`` extra, and in CI (``CI`` set) a missing pylint is a failure, not a skip.
"""

from __future__ import annotations

import ast
import importlib
import os
import subprocess
import sys
import warnings
from collections import defaultdict
from functools import cache
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src"
PKG = SRC / "magspring"
API_NAMES = Path(__file__).with_name("data") / "api_reference_names.txt"

BASE = frozenset({"constants", "errors", "units", "_validate", "_text", "_moved", "__version__"})
"""Top-level modules every layer may use: constants, errors, units, validation, text quoting, moved-name shims."""

_LOW = BASE | {"physics", "excitation", "metrics"}
ALLOWED: dict[str, frozenset[str]] = {
    "base": BASE,
    "physics": BASE,
    "excitation": BASE,
    "metrics": BASE,
    "presets": BASE | {"physics", "excitation"},
    "dynamics": _LOW | {"presets"},
    "result": _LOW,
    "solve": _LOW | {"presets", "dynamics", "result"},
    "spectral": _LOW | {"presets", "dynamics"},
    "io": _LOW | {"presets", "dynamics", "solve", "result"},
    "roads": BASE | {"excitation", "io"},
    "vehicle": _LOW | {"presets", "dynamics"},
    "studies": _LOW | {"presets", "dynamics", "solve", "result", "io", "roads", "vehicle", "spectral"},
    "report": _LOW | {"presets", "dynamics", "solve", "result", "io", "roads", "studies", "vehicle", "spectral"},
    "cli": _LOW | {"presets", "dynamics", "solve", "result", "io", "roads", "studies", "report", "vehicle",
                   "spectral"},
}
"""For each layer (top-level package or module of magspring), the layers it may import: DESIGN.md section 2's
one-way flow (params + presets, physics, excitation -> dynamics -> solve -> Result -> metrics -> studies -> report,
cli), with io beside the engine (it reads inputs and builds systems) and metrics below solve (the run summary uses the
ISO 2631 weighting). ``magspring`` itself (the lazy curated namespace) and ``__main__`` may import anything."""

FORBIDDEN_THIRD_PARTY = {"studies": ("matplotlib",), "vehicle": ("matplotlib",),
                         "physics": ("matplotlib",), "excitation": ("matplotlib",),
                         "dynamics": ("matplotlib",), "solve": ("matplotlib",), "metrics": ("matplotlib",)}
"""Drawing lives in report/ (and result.py's opt-in ``plot``); the floors below never import matplotlib."""

SOFT_LINES = 650
HARD_LINES = 1000
ONE_ALGORITHM = "magspring.solve."
"""Where a module may pass ``SOFT_LINES`` (up to ``HARD_LINES``): the compiled kernels (a solve module that imports
numba), each one algorithm."""


def _modules() -> dict[str, Path]:
    out = {}
    for p in sorted(PKG.rglob("*.py")):
        parts = list(p.relative_to(SRC).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = p
    return out


MODULES = _modules()


def _layer(module: str) -> str:
    """The layer of a dotted module name: its top-level package or module under magspring."""
    parts = module.split(".")
    if len(parts) == 1:
        return "magspring"
    top = parts[1]
    return "base" if top in BASE else top


def _is_package(module: str) -> bool:
    return MODULES[module].name == "__init__.py"


class _Import:
    """One import statement: target module, imported names, line, and whether it runs at module import time."""

    def __init__(self, target: str, names: tuple[str, ...], line: int, top_level: bool, in_getattr: bool):
        self.target, self.names, self.line, self.top_level, self.in_getattr = target, names, line, top_level, in_getattr


def _type_checking(node: ast.If) -> bool:
    t = node.test
    return (isinstance(t, ast.Name) and t.id == "TYPE_CHECKING") or (
        isinstance(t, ast.Attribute) and t.attr == "TYPE_CHECKING")


@cache
def _imports(module: str) -> tuple[_Import, ...]:
    path = MODULES[module]
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    package = module if _is_package(module) else module.rpartition(".")[0]
    found: list[_Import] = []

    def visit(node: ast.AST, top_level: bool, in_getattr: bool) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
                visit(child, False, in_getattr or getattr(child, "name", "") == "__getattr__")
            elif isinstance(child, ast.ClassDef):
                visit(child, top_level, in_getattr)
            elif isinstance(child, ast.If) and _type_checking(child):
                visit(child, False, in_getattr)  # typing only: never runs
            elif isinstance(child, ast.Import):
                for a in child.names:
                    found.append(_Import(a.name, (), child.lineno, top_level, in_getattr))
            elif isinstance(child, ast.ImportFrom):
                if child.level:
                    base = package.split(".")[: len(package.split(".")) - child.level + 1]
                    target = ".".join(base + ([child.module] if child.module else []))
                else:
                    target = child.module or ""
                found.append(_Import(target, tuple(a.name for a in child.names), child.lineno, top_level, in_getattr))
            else:
                visit(child, top_level, in_getattr)

    visit(tree, True, False)
    return tuple(found)


def _targets(imp: _Import) -> list[str]:
    """The magspring modules an import names: ``from a.b import c`` is ``a.b.c`` when c is a module, else ``a.b``."""
    if not (imp.target == "magspring" or imp.target.startswith("magspring.")):
        return []
    subs = [f"{imp.target}.{n}" for n in imp.names if f"{imp.target}.{n}" in MODULES]
    rest = [n for n in imp.names if f"{imp.target}.{n}" not in MODULES]
    return subs + ([imp.target] if rest or not imp.names else [])


def test_the_parser_sees_the_package():
    # the checks below are vacuous if the walk finds nothing: pin what must be there
    assert {"magspring.physics.magnets", "magspring.solve.api", "magspring.studies.compare",
            "magspring.report", "magspring.cli.app"} <= set(MODULES)
    assert any(i.target == "magspring.errors" for i in _imports("magspring.physics.magnets"))


def test_each_layer_imports_only_the_layers_below_it():
    bad = []
    for module in MODULES:
        src = _layer(module)
        if src in ("magspring", "__main__"):
            continue
        allowed = ALLOWED[src]
        for imp in _imports(module):
            for target in _targets(imp):
                if target == "magspring":
                    names = set(imp.names) - {"__version__"}
                    if names:
                        bad.append(f"{module}:{imp.line} imports {sorted(names)} from the top-level package; import "
                                   f"from the defining module (the top level is the users' curated namespace)")
                    continue
                dst = _layer(target)
                if dst in (src, "base") or dst in allowed:
                    continue
                if imp.in_getattr:
                    continue  # checked by test_moved_names_resolve_and_warn
                bad.append(f"{module}:{imp.line} ({src}) imports {target} ({dst}); {src} may use {sorted(allowed)}")
    assert not bad, "imports against the layers of DESIGN.md section 2:\n" + "\n".join(bad)


def test_no_private_name_crosses_a_package():
    bad = []
    for module in MODULES:
        home = module.rpartition(".")[0] if not _is_package(module) else module
        for imp in _imports(module):
            if not imp.target.startswith("magspring.") or imp.target.split(".")[1] in BASE:
                continue
            t_home = imp.target if imp.target in MODULES and _is_package(imp.target) else imp.target.rpartition(".")[0]
            private = [n for n in imp.names if n.startswith("_") and not n.startswith("__")]
            if private and t_home != home and not home.startswith(t_home + "."):
                bad.append(f"{module}:{imp.line} imports private {private} from {imp.target}")
    assert not bad, "private names used outside their package (make them public or move the user):\n" + "\n".join(bad)


def test_lower_floors_never_import_matplotlib():
    bad = []
    for module in MODULES:
        for forbidden in FORBIDDEN_THIRD_PARTY.get(_layer(module), ()):
            bad += [f"{module}:{i.line} imports {i.target}" for i in _imports(module)
                    if i.target.split(".")[0] == forbidden]
    assert not bad, "drawing belongs to report/:\n" + "\n".join(bad)


def _module_graph() -> dict[str, set[str]]:
    graph: dict[str, set[str]] = defaultdict(set)
    for module in MODULES:
        ancestors = {".".join(module.split(".")[:k]) for k in range(1, module.count(".") + 1)}
        for imp in _imports(module):
            if not imp.top_level:
                continue
            for target in _targets(imp):
                chain = [".".join(target.split(".")[:k]) for k in range(2, target.count(".") + 2)]
                graph[module] |= {t for t in chain if t in MODULES and t not in ancestors and t != module}
    return graph


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def strong(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(max(sys.getrecursionlimit(), 10_000))
    for v in list(graph):
        if v not in index:
            strong(v)
    return out


def test_cycle_finder_finds_a_planted_cycle():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert _cycles({"a": {"b"}, "b": set()}) == []


def test_no_module_level_import_cycles():
    cycles = _cycles(_module_graph())
    assert not cycles, "modules that import each other at import time:\n" + "\n".join(" <-> ".join(c) for c in cycles)


def _moved_table(module: str) -> dict[str, str]:
    tree = ast.parse(MODULES[module].read_text(encoding="utf-8"))
    for node in tree.body:
        if isinstance(node, (ast.Assign, ast.AnnAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            if any(isinstance(t, ast.Name) and t.id == "_MOVED" for t in targets):
                return ast.literal_eval(node.value)
    return {}


def test_moved_names_resolve_and_warn():
    tables = {m: _moved_table(m) for m in MODULES}
    tables = {m: t for m, t in tables.items() if t}
    for module, table in tables.items():
        mod = importlib.import_module(module)
        assert getattr(mod, "__getattr__", None) is not None, f"{module} has _MOVED but no module __getattr__"
        public = set(getattr(mod, "__all__", ()))
        for name, new in table.items():
            assert name not in public, f"{module}.__all__ still lists {name}, which moved to {new}"
            assert name in getattr(importlib.import_module(new), "__all__", ()), f"{new}.__all__ lacks {name}"
            with pytest.warns(DeprecationWarning, match=rf"{module}\.{name} moved to {new}\.{name}"):
                got = getattr(mod, name)
            assert got is getattr(importlib.import_module(new), name)
    # the lazy imports that pass test_each_layer_imports_only_the_layers_below_it are exactly these shims
    for module in MODULES:
        for imp in _imports(module):
            ok = ALLOWED.get(_layer(module), frozenset()) | {_layer(module), "base"}
            if imp.in_getattr and any(_layer(t) not in ok for t in _targets(imp)):
                pytest.fail(f"{module}:{imp.line}: a module __getattr__ importing upward must go through "
                            f"magspring._moved with a _MOVED table, not import {imp.target} itself")


def _documented() -> list[tuple[str, str]]:
    rows = []
    for line in API_NAMES.read_text(encoding="utf-8").splitlines():
        if line.strip() and not line.startswith("#"):
            module, name = line.split()
            rows.append((module, name))
    return rows


def test_the_recorded_api_is_not_empty():
    rows = _documented()
    assert len(rows) > 300 and ("magspring", "simulate") in rows and ("magspring.studies.sweep", "run_sweep") in rows


@pytest.mark.parametrize("module", sorted({m for m, _ in _documented()}))
def test_every_documented_name_imports_from_its_documented_path(module):
    names = [n for m, n in _documented() if m == module]
    mod = importlib.import_module(module)
    table = _moved_table(module) if module in MODULES else {}
    missing = []
    for name in names:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            ok = hasattr(mod, name)
        moved_warned = any(issubclass(w.category, DeprecationWarning) and "moved to" in str(w.message) for w in caught)
        if not ok:
            missing.append(name)
        elif moved_warned != (name in table):
            missing.append(f"{name} (warns: {moved_warned}, in _MOVED: {name in table})")
    assert not missing, f"from {module} import ... breaks for: {missing}"


def test_every_module_opens_with_a_docstring_saying_its_job():
    bad = []
    for module, path in MODULES.items():
        doc = ast.get_docstring(ast.parse(path.read_text(encoding="utf-8")))
        if not doc or not doc.splitlines()[0].strip():
            bad.append(module)
    assert not bad, f"modules without an opening docstring: {bad}"


def test_no_module_is_a_house():
    too_long = []
    for module, path in MODULES.items():
        n = len(path.read_text(encoding="utf-8").splitlines())
        rel = path.relative_to(SRC).as_posix()
        compiled = module.startswith(ONE_ALGORITHM) and any(i.target.split(".")[0] == "numba" for i in _imports(module))
        limit = HARD_LINES if compiled else SOFT_LINES
        if n > limit:
            too_long.append(f"{rel}: {n} lines (limit {limit})")
    assert not too_long, "split these by job:\n" + "\n".join(too_long)


def test_no_copied_blocks_across_src():
    try:
        import pylint  # noqa: F401
    except ImportError:
        if os.environ.get("CI"):
            pytest.fail("pylint is missing in CI: install the test extra (pip install -e '.[test]')")
        pytest.skip("pylint not installed (it is in the test extra)")
    proc = subprocess.run([sys.executable, "-m", "pylint", "--disable=all", "--enable=duplicate-code",
                           "--min-similarity-lines=6", "--score=n", str(PKG)],
                          capture_output=True, text=True, timeout=600, cwd=ROOT)
    assert "R0801" not in proc.stdout, "copied blocks (move them into one function):\n" + proc.stdout[-6000:]
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
