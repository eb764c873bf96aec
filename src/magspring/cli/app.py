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


def _register() -> None:
    # import for side effects: each module adds its commands to ``app``
    from magspring.cli import road  # noqa: F401, I001
    from magspring.cli import spring  # noqa: F401
    from magspring.cli import simulate  # noqa: F401
    from magspring.cli import info  # noqa: F401
    from magspring.cli import reproduce  # noqa: F401
    from magspring.cli import design  # noqa: F401
    from magspring.cli import compare  # noqa: F401
    from magspring.cli import sweep  # noqa: F401
    from magspring.cli import trip  # noqa: F401
    from magspring.cli import frf  # noqa: F401
    from magspring.cli import warmup  # noqa: F401


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; returns (and exits with) 0 on success, non-zero with one error line otherwise."""
    args = sys.argv[1:] if argv is None else list(argv)
    if not args:
        args = ["--help"]
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _show_warning  # one line per warning, no source path or code line
            _register()  # inside the try: a Ctrl-C while the commands import is "interrupted", not a traceback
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
