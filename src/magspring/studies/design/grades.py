"""The magnet grades a design search offers: the given ones, or by default every grade of the table that can matter.

With the demagnetisation constraint on (the default of :func:`magspring.studies.design.optimise_design`) and no grade
given, the search chooses among the grades of :data:`magspring.physics.materials.GRADES`, each at its datasheet
*minimum* B_r, less the grades that another grade matches and beats (:func:`search_grades`): a grade whose B_r(T) is the
same as another's at the operating and the maximum temperature, with the same recoil permeability, gives the same
spring, the same runs and the same reverse fields, so the one with the lower H_cj(T_max) can only have the smaller
demagnetisation margin and is never the better choice (in the table of today: N42 against N42SH, N35 against N35EH:
equal B_r, 0.6 and 0.4 of the H_cj). Leaving them out keeps the grade variable to the grades that trade B_r against
H_cj, so a small search spends no candidates on them; the search has no cost objective, so the grades left out are
cheaper in money only, which it does not see.
"""

from __future__ import annotations

from collections.abc import Sequence

from magspring.errors import InputError
from magspring.physics.materials import GRADES, Grade, get_grade
from magspring.studies.design.evaluate import _GradeChoice
from magspring.studies.design.feasibility import _resolve_remanence

__all__ = ["search_grades"]


def _same_spring(a: Grade, b: Grade, temperatures: Sequence[float]) -> bool:
    """True if grades ``a`` and ``b`` give the same magnets at every temperature of the search (B_r(T), mu_rec)."""
    return a.mu_rec == b.mu_rec and all(a.remanence(t) == b.remanence(t) for t in temperatures)


def search_grades(temperature: float = 20.0, max_temperature: float | None = None
                  ) -> tuple[tuple[str, ...], dict[str, str]]:
    """The grades a design search offers when none is given, and those it leaves out with the reason.

    A grade of :data:`magspring.physics.materials.GRADES` is left out when another grade has the same B_r at
    ``temperature`` and ``max_temperature`` (hence the same spring, runs and reverse field, the reverse field
    scaling with B_r) and the same recoil permeability, and a higher H_cj at ``max_temperature``
    (``H_cj(T) = H_cj(20 C) [1 + beta_hcj (T - 20 C)]``, the datasheets' linear law): its demagnetisation margin
    ``1 - H_rev / H_cj(T_max)`` is then lower for every geometry, so it is never the better choice.

    Parameters
    ----------
    temperature : float, optional
        Operating magnet temperature [C] (default 20 C).
    max_temperature : float, optional
        Highest magnet temperature of the demagnetisation check [C] (default ``temperature``).

    Returns
    -------
    (tuple of str, dict)
        The grades offered, by rising H_cj at 20 C [-], and ``{grade left out: reason}`` [-].

    Examples
    --------
    >>> offered, left_out = search_grades()
    >>> offered
    ('N52', 'N45SH', 'N42SH', 'N38UH', 'N35EH')
    >>> sorted(left_out)
    ['N35', 'N42']
    """
    t_max = temperature if max_temperature is None else max_temperature
    temps = (temperature, t_max)
    keep: list[Grade] = []
    left_out: dict[str, str] = {}
    for g in GRADES.values():
        better = [o for o in GRADES.values() if o is not g and _same_spring(o, g, temps)
                  and o.coercivity(t_max) > g.coercivity(t_max)]
        if better:
            b = max(better, key=lambda o: o.coercivity(t_max))
            left_out[g.name] = (f"same B_r as {b.name} ({g.remanence(temperature):.4g} T at {temperature:g} C), lower "
                                f"H_cj at {t_max:g} C ({g.coercivity(t_max) / 1e3:.0f} against "
                                f"{b.coercivity(t_max) / 1e3:.0f} kA/m): never the better choice")
        else:
            keep.append(g)
    return tuple(g.name for g in sorted(keep, key=lambda g: (g.hcj, -g.br))), left_out


def _grade_choices(grade, remanence, *, demag: bool = True, temperature: float = 20.0,
                   max_temperature: float | None = None) -> tuple[list[_GradeChoice], str, dict[str, str]]:
    """The grades of a search, how they were chosen, and the grades left out (with the reason).

    No grade and no remanence: with ``demag`` the default set of :func:`search_grades` at each grade's minimum B_r;
    without, the search before issue 17 (N52 at its nominal B_r = 1.45 T). A remanence: one grade (``grade`` or
    N52) at that B_r. One name: that grade's minimum B_r. Several: each at its minimum B_r, by rising H_cj."""
    if grade is None and remanence is None:
        if not demag:
            br, gname = _resolve_remanence(None, None)
            return ([_GradeChoice(get_grade(gname).name, br, "nominal")],
                    "nominal N52 (the search without the demagnetisation constraint, as before issue 17)", {})
        names, left_out = search_grades(temperature, max_temperature)
        return ([_GradeChoice(n, get_grade(n).br, "minimum") for n in names],
                "default: the grade table's, less those with another's B_r and less H_cj", left_out)
    if remanence is not None or isinstance(grade, str):
        if remanence is None:
            g = get_grade(grade)
            return [_GradeChoice(g.name, g.br, "minimum")], "given", {}
        br, gname = _resolve_remanence(grade, remanence)
        return [_GradeChoice(get_grade(gname or "N52").name, br, "given")], "given (remanence)", {}
    try:
        names = [str(v) for v in grade]
    except TypeError:
        raise InputError(f"grade must be a grade name or a sequence of names, got {grade!r}") from None
    if not names:
        raise InputError("grade must name at least one grade (e.g. 'N52' or ['N42SH', 'N38UH'])")
    gs = {get_grade(n).name: get_grade(n) for n in names}
    return ([_GradeChoice(g.name, g.br, "minimum") for g in sorted(gs.values(), key=lambda g: (g.hcj, -g.br))],
            "given", {})
