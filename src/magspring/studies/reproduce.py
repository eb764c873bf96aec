"""Which of the paper's studies ``magspring reproduce`` runs: the ``--only`` selection and the figure aliases.

The driver that runs them and writes the data, figures, report and manifest is
:mod:`magspring.report.reproduce` (the presentation layer); its names are still importable from here, with a
``DeprecationWarning``, until magspring 0.4.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from magspring._moved import moved_names
from magspring.errors import InputError

__all__ = ["ALIASES", "parse_only"]

_MOVED = {
    "ReproduceOutcome": "magspring.report.reproduce",
    "StudyOutcome": "magspring.report.reproduce",
    "reproduce": "magspring.report.reproduce",
    "run_reproduce": "magspring.report.reproduce",
}
__getattr__ = moved_names(__name__, _MOVED)

ALIASES: dict[str, str] = {"fig11": "fig10", "fig12": "table3"}
"""Paper figures drawn by another study: Fig. 11 is the zoom of Fig. 10's study, Fig. 12 is Table 3's."""


def parse_only(only: str | Iterable[str] | None, valid: Sequence[str]) -> list[str]:
    """The studies selected by ``--only`` (comma-separated names), in the order of ``valid``.

    Parameters
    ----------
    only : str or iterable of str or None
        ``"fig5,table3"``, a list of names, or None for all [-]. ``fig11`` and ``fig12`` select the studies that
        draw them (:data:`ALIASES`) unless a study has that name.
    valid : sequence of str
        The study names [-].

    Returns
    -------
    list of str

    Raises
    ------
    InputError
        For an empty selection or an unknown name (the message lists the valid names).
    """
    if only is None:
        return list(valid)
    items = [s.strip() for s in only.split(",")] if isinstance(only, str) else [str(s).strip() for s in only]
    items = [s for s in items if s]
    if not items:
        raise InputError(f"--only is empty; give study names separated by commas, from: {', '.join(valid)}")
    chosen: set[str] = set()
    unknown = []
    for s in items:
        key = s.lower()
        name = key if key in valid else ALIASES.get(key) if ALIASES.get(key) in valid else None
        if name is None:
            unknown.append(s)
        else:
            chosen.add(name)
    if unknown:
        raise InputError(f"unknown study name(s) {', '.join(repr(u) for u in unknown)} for --only; valid names: "
                         f"{', '.join(valid)}")
    return [n for n in valid if n in chosen]
