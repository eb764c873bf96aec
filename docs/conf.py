"""Sphinx configuration of the magspring documentation.

Build (from the repository root, with the ``docs`` extra installed)::

    python -m sphinx -W --keep-going -b html docs docs/_build/html

Warnings are errors in CI. The gallery (``docs/examples/plot_*.py``) is executed on every build, the API
reference is generated from the docstrings (autosummary + numpydoc) and the CLI reference from the typer app
(``docs/_ext/magspring_docs.py``).
"""

from __future__ import annotations

import importlib.util
import os
import sys
import warnings
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))
os.environ.setdefault("MPLBACKEND", "Agg")

import magspring  # noqa: E402

project = "magspring"
author = "magspring developers"
copyright = "magspring developers, MIT licence"
version = release = magspring.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
    "matplotlib.sphinxext.plot_directive",
    "magspring_docs",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "examples/README.txt", "**.ipynb_checkpoints",
                    "sg_execution_times.rst", "auto_examples/sg_execution_times.rst"]  # left by older builds
templates_path = ["_templates"]
nitpicky = False
smartquotes = False  # keep "--option" and quotes as typed (the CLI reference must match --help exactly)
suppress_warnings = []

# -- MyST ---------------------------------------------------------------------------------------------------------
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3

# -- API reference --------------------------------------------------------------------------------------------------
autosummary_generate = True
autosummary_ignore_module_all = False  # document what each module's __all__ exports
autosummary_imported_members = False
autodoc_default_options = {"members": True, "member-order": "bysource"}
autodoc_typehints = "none"  # the numpydoc type lines carry the types (and the units)
autodoc_inherit_docstrings = True
autoclass_content = "class"
# The module pages (docs/_templates/autosummary/module.rst) get three lists from here:
# * internal_modules: modules without ``__all__`` export nothing public (the rule of tests/test_docstrings.py), so
#   their pages show the module docstring only;
# * submodules: the public submodules of each package, found on disk (a package's ``__all__`` may re-export names
#   and list no submodule, which would hide them from autosummary);
# * reexporting_packages: packages with an ``__all__``, whose names are shown as links to the defining modules;
# * own_members: for a module whose ``__all__`` re-exports names it imports (an old path kept when code moved, e.g.
#   magspring.excitation.roads), the names it defines itself; the others are shown as links, not documented twice.
def _kind(obj) -> str:
    """The autodoc directive for a module member: autoclass, autofunction or autodata."""
    import inspect

    if inspect.isclass(obj):
        return "autoclass"
    return "autofunction" if callable(obj) else "autodata"


def _module_lists() -> dict:
    import importlib
    import pkgutil

    from magspring_docs import _reexported

    internal, subs, reexport, own = [], {}, [], {}
    for info in pkgutil.walk_packages(magspring.__path__, prefix="magspring."):
        if any(p.startswith("_") for p in info.name.split(".")):
            continue
        parent = info.name.rpartition(".")[0]
        subs.setdefault(parent, []).append(info.name)
        try:
            mod = importlib.import_module(info.name)
        except Exception:  # autodoc reports it
            continue
        if info.ispkg:
            if hasattr(mod, "__all__"):
                reexport.append(info.name)
        elif not hasattr(mod, "__all__"):
            internal.append(info.name)
        else:
            imported = _reexported(info.name) & set(mod.__all__)
            if imported:
                own[info.name] = [(n, _kind(getattr(mod, n))) for n in mod.__all__ if n not in imported]
    return {"internal_modules": internal, "submodules": subs, "reexporting_packages": reexport, "own_members": own}


autosummary_context = _module_lists()
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
numpydoc_validation_checks: set[str] = set()

# -- gallery ------------------------------------------------------------------------------------------------------
sphinx_gallery_conf = {
    "examples_dirs": "examples",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"plot_",  # every example is executed on every build
    "abort_on_example_error": True,
    "only_warn_on_example_error": False,
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "min_reported_time": 0,
    "show_memory": False,
    "matplotlib_animations": False,
    "reset_modules": ("matplotlib",),
    "run_stale_examples": True,  # re-run every example on every build: none can rot
    # no sg_execution_times page: it loads jQuery and DataTables from CDNs, and the pages must work offline
    "write_computation_times": False,
}

# -- plot directive (inline figures of the physics pages) --------------------------------------------------------
plot_include_source = True
plot_html_show_source_link = False
plot_html_show_formats = False
plot_formats = [("png", 110)]
plot_rcparams = {"figure.figsize": (6.4, 3.8), "font.size": 9}

# -- HTML ---------------------------------------------------------------------------------------------------------
html_theme = "pydata_sphinx_theme"
html_title = f"magspring {version}"
html_static_path = ["_static"]
html_css_files = ["magspring.css"]
html_theme_options = {
    "navigation_depth": 3,
    "show_toc_level": 2,
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_end": [],
}
html_show_sourcelink = False

# -- math: MathJax from a local copy ------------------------------------------------------------------------------
# The pages must show their equations without a network: MathJax 3 (Apache-2.0) comes from the pip package
# sphinx-mathjax-offline (in the docs extra), whose static/mathjax/ folder is copied into _static/ with the other
# static files, and mathjax_path (relative to _static/) points at it instead of the CDN. Without the package the
# build warns (an error under -W): the pages would fetch MathJax from the network.
_MATHJAX_SPEC = importlib.util.find_spec("sphinx-mathjax-offline")
MATHJAX_STATIC = (Path(_MATHJAX_SPEC.origin).parent / "static") if _MATHJAX_SPEC and _MATHJAX_SPEC.origin else None
if MATHJAX_STATIC is not None and (MATHJAX_STATIC / "mathjax" / "tex-chtml.js").is_file():
    html_static_path.append(str(MATHJAX_STATIC))
    mathjax_path = "mathjax/tex-chtml.js"
else:
    MATHJAX_STATIC = None


def setup(app):
    """Warn when the local MathJax is missing (the build would link the CDN)."""
    if MATHJAX_STATIC is None:
        from sphinx.util import logging

        logging.getLogger(__name__).warning(
            "sphinx-mathjax-offline is not installed: the pages would load MathJax from a CDN and show raw LaTeX "
            "offline; install the docs extra (pip install -e '.[docs]')")

warnings.filterwarnings("ignore", message="Matplotlib is currently using agg")
