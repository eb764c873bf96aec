"""Typer application and the error-handling entry point."""

from __future__ import annotations

import sys
import warnings

import typer

from magspring.cli import _INTERRUPTED  # one wording for both Ctrl-C handlers
from magspring.errors import InputError, PhysicsError, SolverError

app = typer.Typer(
    name="magspring",
    help="Magnetic-spring suspensions with energy recovery: the paper's model as printed and the physical model.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)

def _typer_classes(name: str) -> tuple[type[BaseException], ...]:
    """The exception class ``name`` as typer raises it, without importing click.

    typer < 0.22 re-exports click's ``Exit``/``Abort`` and raises click's ``ClickException``; typer >= 0.22 has its
    own ``typer.Exit``/``typer.Abort`` and a vendored click (``typer._click``). Both are reached through typer's
    public names, so click (not a declared dependency) is never imported here.
    """
    if name in ("Exit", "Abort"):
        return (getattr(typer, name),)
    # ClickException: the base of typer.BadParameter in either generation
    out = tuple(c for c in typer.BadParameter.__mro__ if c.__name__ == name)
    if not out:  # pragma: no cover - a future typer without the click hierarchy
        raise RuntimeError(f"typer {getattr(typer, '__version__', '?')} has no {name}; please report this")
    return out


_ABORT = _typer_classes("Abort")
_EXIT = _typer_classes("Exit")
_CLICK = _typer_classes("ClickException")

def _version(value: bool) -> None:
    if value:
        from magspring import __version__

        print(f"magspring {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                 help="print the version and exit"),
) -> None:
    """Magnetic-spring suspensions with energy recovery: the paper's model as printed and the physical model."""


EXIT_INPUT = 2
EXIT_PHYSICS = 3
EXIT_SOLVER = 4


COMMAND_MODULES: dict[str, str] = {
    "road": "road", "spring": "spring", "force": "spring", "simulate": "simulate", "info": "info",
    "reproduce": "reproduce", "design": "design", "compare": "compare", "sweep": "sweep", "trip": "trip",
    "frf": "frf", "warmup": "warmup",
}
"""The module of :mod:`magspring.cli` that defines each command (importing it registers the command on ``app``),
in the order of ``magspring --help``."""


def _register(args: list[str] | None = None) -> None:
    """Import the command modules (each adds its commands to ``app``): only the one that defines the command named
    first in ``args`` (a run pays for its own command's imports, ~1 s instead of ~4 s), else all of them (the
    help listing, an unknown command's suggestions)."""
    import importlib

    first = next((a for a in args or [] if not a.startswith("-")), None)
    mods = [COMMAND_MODULES[first]] if first in COMMAND_MODULES else list(dict.fromkeys(COMMAND_MODULES.values()))
    for mod in mods:
        importlib.import_module(f"magspring.cli.{mod}")


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; returns (and exits with) 0 on success, non-zero with one error line otherwise."""
    args = sys.argv[1:] if argv is None else list(argv)
    if not args:
        args = ["--help"]
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _show_warning  # one line per warning, no source path or code line
            _register(args)  # inside the try: a Ctrl-C while the commands import is "interrupted", not a traceback
            cmd = typer.main.get_command(app)
            rv = cmd.main(args=args, prog_name="magspring", standalone_mode=False)
    except _ABORT:  # click turns a Ctrl-C inside a command into Abort
        _err(_INTERRUPTED)
        code = 130
    except _EXIT as exc:  # --help, --version; typer turns a Ctrl-C inside a command into Exit(130)
        code = exc.exit_code
        if code == 130:
            _err(_INTERRUPTED)
    except _CLICK as exc:
        _err(exc.format_message().replace("\n", " "))
        code = EXIT_INPUT
    except PhysicsError as exc:
        _err(str(exc))
        code = EXIT_PHYSICS
    except InputError as exc:
        _err(str(exc))
        code = EXIT_INPUT
    except SolverError as exc:
        _err(str(exc))
        code = EXIT_SOLVER
    except (ValueError, OSError) as exc:
        _err(f"{type(exc).__name__}: {exc}")
        code = EXIT_INPUT
    except KeyboardInterrupt:
        _err(_INTERRUPTED)
        code = 130
    else:
        code = rv if isinstance(rv, int) else 0
        if code == 130:  # typer >= 0.22 returns a Ctrl-C inside a command as exit code 130 (non-standalone mode)
            _err(_INTERRUPTED)
    if argv is None:
        sys.exit(code)
    return code


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """Print a warning as one line, ``magspring: warning: <category>: <message>``."""
    text = " ".join(str(message).split())
    sys.stderr.write(f"magspring: warning: {category.__name__}: {text}\n")
    sys.stderr.flush()


def _err(msg: str) -> None:
    sys.stderr.write(f"magspring: error: {' '.join(str(msg).split())}\n")
    sys.stderr.flush()
