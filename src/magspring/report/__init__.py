"""The reproduction report: the paper's published numbers beside this run's paper-model and physical values.

* :mod:`magspring.report.paper_values`: every number the paper prints, exactly as printed, with its reference.
* :mod:`magspring.report.figures`: one plot function per study (``plot_<name>(ds) -> list[Figure]``); the drawing
  helpers they share are in ``magspring.report.drawing``.
* :mod:`magspring.report.build`: ``report.html`` (self-contained) and ``report.md`` from the studies' datasets,
  assembled from :mod:`~magspring.report.ours` (this run's value of each published number),
  :mod:`~magspring.report.numbers` (how a number is written), :mod:`~magspring.report.explain` (why the numbers
  differ), :mod:`~magspring.report.tables`, :mod:`~magspring.report.blocks` and :mod:`~magspring.report.document`
  (the document and its outline), and the writers :mod:`~magspring.report.html` and
  :mod:`~magspring.report.markdown`.
* :mod:`magspring.report.reproduce`: the driver of ``magspring reproduce``, which runs the studies
  (:mod:`magspring.studies.reproduce` chooses them) and calls :func:`build_report`.
* :mod:`magspring.report.sweep_plots`: the maps of a finished sweep (``plot_sweep(dataset or sweep folder)``).
* :mod:`magspring.report.design_plots`: the design trade-off plot and the design folder (``plot_tradeoff``,
  ``write_design``).

The face floor: it imports the studies and the engine, and nothing below imports it.
"""

from __future__ import annotations

from magspring.report.build import FigureImage, ReportFiles, StudyInfo, build_report, render_figures
from magspring.report.paper_values import PAPER_VALUES, PaperValue

__all__ = ["PAPER_VALUES", "FigureImage", "PaperValue", "ReportFiles", "StudyInfo", "build_report",
           "render_figures"]
