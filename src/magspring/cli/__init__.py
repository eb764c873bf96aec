"""The ``magspring`` command line (typer). Each sub-command lives in its own module; :func:`main` is the entry
point, which turns every magspring error and usage error into one readable line and a non-zero exit code.

This module imports nothing heavy: :func:`main` imports typer and the commands inside its own Ctrl-C handling, so an
interrupt while the command starts is one line ("interrupted"), not a traceback from inside an import.
"""

from __future__ import annotations

import sys

__all__ = ["app", "main"]

_INTERRUPTED = ("interrupted (Ctrl-C); every file already written is complete, and an interrupted sweep continues "
                "with the same command and --resume")


def main(argv: list[str] | None = None) -> int:
    """Run the CLI (:func:`magspring.cli.app.main`); returns (and, without ``argv``, exits with) its exit code.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after ``magspring`` [-] (default: ``sys.argv[1:]``, and the process exits with the code).

    Returns
    -------
    int
        0 on success; 2 bad input or usage, 3 a physics error, 4 a solver error, 130 interrupted.
    """
    try:
        from magspring.cli.app import main as _main
    except KeyboardInterrupt:
        sys.stderr.write(f"magspring: error: {_INTERRUPTED}\n")
        if argv is None:
            sys.exit(130)
        return 130
    return _main(argv)


def __getattr__(name: str):
    if name == "app":  # the typer application, loaded on first use
        from magspring.cli.app import app

        return app
    raise AttributeError(f"module 'magspring.cli' has no attribute {name!r}")
