"""Which of the paper's studies ``magspring reproduce`` runs: the ``--only`` selection and the figure aliases.

The driver that runs them and writes the data, figures, report and manifest is
:mod:`magspring.report.reproduce` (the presentation layer); its names are still importable from here, with a
``DeprecationWarning``, until magspring 0.4.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from magspring._moved import moved_names
from magspring.errors import InputError

__all__ = ["ALIASES", "STUDY_KERNELS", "kernels_for", "parse_only"]

_MOVED = {
    "ReproduceOutcome": "magspring.report.reproduce",
    "StudyOutcome": "magspring.report.reproduce",
    "reproduce": "magspring.report.reproduce",
    "run_reproduce": "magspring.report.reproduce",
}
__getattr__ = moved_names(__name__, _MOVED)

ALIASES: dict[str, str] = {"fig11": "fig10", "fig12": "table3"}
"""Paper figures drawn by another study: Fig. 11 is the zoom of Fig. 10's study, Fig. 12 is Table 3's."""


_DOP_1 = "integrate_dop853_1dof_plain"
_DP54_1T = "integrate_dp54_1dof"
_RK4_1 = "integrate_rk4_1dof_plain"
_RK4_1T = "integrate_rk4_1dof"
_RK4_2 = "integrate_rk4_2dof_plain"
_RK4_2T = "integrate_rk4_2dof"

STUDY_KERNELS: dict[str, tuple[str, ...]] = {
    "fig3": (),
    "fig5": (_DOP_1, _DP54_1T),  # the paper model on sinusoids (DOP853), the physical model (DP5(4), tables)
    "fig6": (_DOP_1, _DP54_1T),
    "fig7": (_RK4_1, _RK4_1T),  # white noise: RK4 at the sample rate
    "fig8": (),
    "fig9": (),
    "fig10": (_RK4_1, _RK4_2T),  # the road: the paper model and the quarter car with the device
    "table3": (_RK4_1, _RK4_2T),
    "sensitivity": (_RK4_1, _RK4_2T),
    "device": (_RK4_2T,),
    "fig13": (_RK4_1, _RK4_2T),
    "forensics": (_RK4_1,),
    "spectral": (_RK4_2T,),
    "pays": (_RK4_2, _RK4_2T),
}
"""Study name -> the specialised integrator entries (:data:`magspring.solve.kernels.ENTRIES`) its run calls, in the
order they should be compiled for it [-]. ``magspring reproduce`` compiles the ones a fresh cache lacks in a second
process while the first studies run (:func:`magspring.solve.jit.background_compile`); the end-to-end reproduce test
(tests/test_reproduce.py) runs every study and compares with the kernels it asked for, so a stale entry here shows
as a failing test, not as a silently slower first run."""


def kernels_for(names: Iterable[str]) -> list[str]:
    """The entries the studies ``names`` call, each once, in the order the studies run [-].

    Parameters
    ----------
    names : iterable of str
        Study names, in run order [-]; names without an entry in :data:`STUDY_KERNELS` add nothing.

    Returns
    -------
    list of str
    """
    return list(dict.fromkeys(k for n in names for k in STUDY_KERNELS.get(n, ())))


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
