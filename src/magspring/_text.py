"""Helpers for messages: quoting user input (file lines, tokens, names) without printing megabytes, and sizes.

An error that quotes a 3-million-column line would otherwise print the whole line. :func:`quote` keeps the
``repr`` style of the messages (``'abc'``) but cuts long text to ``limit`` characters, ends it with an ellipsis and
names the total length, e.g. ``'1,2,3,4,...' (18000000 characters)``.
"""

from __future__ import annotations

from typing import Any

from magspring.errors import InputError

__all__ = ["DEFAULT_LIMIT", "fmt_bytes", "quote"]

DEFAULT_LIMIT: int = 80
"""Default number of characters of user input kept by :func:`quote` [-]."""


def quote(value: Any, limit: int = DEFAULT_LIMIT) -> str:
    """``repr``-style quotation of user input, truncated to ``limit`` characters with an ellipsis and the length.

    Parameters
    ----------
    value : object
        Text to quote [-]. A ``str`` is quoted as it is; ``bytes`` are shown as ``repr`` of the bytes; anything else
        is converted with ``str``.
    limit : int, optional
        Largest number of characters of ``value`` kept (default 80) [-], >= 1.

    Returns
    -------
    str
        ``repr(value)`` if ``value`` has at most ``limit`` characters; otherwise the ``repr`` of its first ``limit``
        characters with ``...`` before the closing quote and ``(N characters)`` (``bytes`` for bytes) after it.

    Examples
    --------
    >>> quote("abc")
    "'abc'"
    >>> quote("x" * 1000, limit=5)
    "'xxxxx...' (1000 characters)"
    """
    if isinstance(limit, bool) or not isinstance(limit, int) or limit < 1:
        raise InputError(f"limit must be an integer >= 1 (characters kept), got {limit!r}; e.g. limit=80")
    if isinstance(value, (bytes, bytearray)):
        raw = bytes(value)
        if len(raw) <= limit:
            return repr(raw)
        head = repr(raw[:limit])
        return f"{head[:-1]}...{head[-1]} ({len(raw)} bytes)"
    text = value if isinstance(value, str) else str(value)
    if len(text) <= limit:
        return repr(text)
    head = repr(text[:limit])
    return f"{head[:-1]}...{head[-1]} ({len(text)} characters)"


def fmt_bytes(n: float) -> str:
    """A size in bytes for a message, in the largest unit it reaches: ``fmt_bytes(4e9)`` is ``'4 GB'`` [-]."""
    for unit, scale in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{n:.3g} bytes"
