"""Python front of the compiled DOP853 integrator: :func:`magspring.solve.compiled.run_dop853`, re-exported here
(the DP5(4) and DOP853 fronts are one function, :func:`~magspring.solve.compiled.run_adaptive`)."""

from __future__ import annotations

from magspring.solve.compiled import run_dop853

__all__ = ["run_dop853"]
