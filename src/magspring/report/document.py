"""The outline of the report: the order of its sections, as a list of blocks for both writers.

:func:`report_blocks` gives the header, the findings (5-8 measured sentences, each linking to its section), the
summary of every published number, the run's facts, one section per study, and Tables 1 and 2.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from magspring.report import paper_values as PV
from magspring.report.blocks import _H, _P, FigureImage, StudyInfo, _anchor, _Fig, _Findings, _Table
from magspring.report.device import device_blocks
from magspring.report.explain import explanation, findings
from magspring.report.numbers import _DASH, EQUAL_TOLERANCE, NOT_COMPUTED, _fmt_value, _ratio, _verdict, fmt_num
from magspring.report.ours import ours_for
from magspring.report.pays import pays_blocks
from magspring.report.tables import (
    _SECTION_HEADER,
    _SUMMARY_HEADER,
    _choices_blocks,
    _dataset_blocks,
    _forensics_blocks,
    _row,
    _table3_blocks,
)

__all__ = ["report_blocks"]

_FINDINGS_TITLE = "Findings"


def _findings_block(datasets: Mapping[str, Any], studies: Mapping[str, StudyInfo]) -> _Findings:
    items = []
    for f in findings(datasets):
        st = studies.get(f.study)
        label = st.paper_ref if st is not None and st.paper_ref else f.study
        items.append((f.text, _anchor(f.study), label))
    if not items:
        items.append((f"No finding: {NOT_COMPUTED} (none of the studies the findings read ran).", "summary",
                      "summary"))
    return _Findings(_FINDINGS_TITLE, tuple(items))


def report_blocks(datasets: Mapping[str, Any], images: Mapping[str, Sequence[FigureImage]],
                  studies: Mapping[str, StudyInfo], run_info: Mapping[str, Any]) -> list[Any]:
    """The report as a list of blocks (headings, paragraphs, tables, figures) for both renderers.

    Parameters
    ----------
    datasets : mapping of str to xarray.Dataset
        The datasets by study name [-].
    images : mapping of str to sequence of FigureImage
        The figures by study name [-].
    studies : mapping of str to StudyInfo
        Every study of the report (run or not), in report order [-].
    run_info : mapping
        Header facts (version, options...) [-].

    Returns
    -------
    list
    """
    from magspring import __version__

    b: list[Any] = [_H(1, "magspring reproduction report")]
    info = {"magspring version": __version__, **{str(k): str(v) for k, v in run_info.items()}}
    b.append(_P("Paper: \"An Analytical and Numerical Study of Magnetic Spring Suspension with Energy Recovery "
                "Capabilities\". The paper model is the paper's equations as printed (Eqs. (1)-(13) with their "
                "sign and damping errors); the physical model is the corrected one: the exact magnet force, "
                "gravity and base motion with their physical signs, a coil whose power is split between coil and "
                "load resistance, and a 2-DOF quarter car with a tyre on road inputs (docs/paper.md, "
                "docs/conventions.md). Every published number is shown exactly as printed."))
    b.append(_findings_block(datasets, studies))
    srows = []
    for name, st in studies.items():
        srows.append((name, st.title, st.paper_ref, st.status + (f": {st.error}" if st.error else ""),
                      "" if st.elapsed_s is None else f"{st.elapsed_s:.1f} s"))

    # summary ------------------------------------------------------------------------------------------------
    b.append(_H(2, "Summary: every published number beside this run's", "summary"))
    b.append(_P("Ratio = this run / published, a number (for a bound, the ratio to the bound; for a range, the "
                "ratio to its nearer end when this run lies outside it). Verdict: \"holds\" or \"fails\" for a "
                "bound (<, >); \"within\" when this run lies within a printed range, or within "
                f"{EQUAL_TOLERANCE:.0%} of a printed value, \"fails\" otherwise; \"not comparable\" for prose "
                "or a value that is text. Published values keep the paper's unit; this run's values are in the "
                "unit one would say (W below 1 kW, mW below 1 W). \"not computed\": the study did "
                "not run or its dataset lacks the variable; \"not recorded\": the dataset does not record that "
                "input. Unless a note says otherwise, the physical model's acceleration is the ISO 2631-1 "
                "weighted RMS a_w of the absolute body acceleration and its power the load power of the quarter "
                "car (Table 3, Figs. 10-13) or the electrical power times the efficiency chain (Figs. 5-7); the "
                "paper model's values follow the paper's own definitions as recorded in each study's choices."))
    groups = (("Results and claims", ("result", "claim")), ("Inputs the paper states", ("input",)),
              ("Tables 1 and 2", ("table",)), ("Numbers the paper cites", ("cited",)))
    for title, kinds in groups:
        b.append(_H(3, title))
        pvs = PV.values_for(kinds=kinds)
        if kinds == ("cited",):  # nothing of this run to put beside them
            rows = tuple((pv.ref, pv.quantity, pv.display, pv.note or _DASH) for pv in pvs)
            b.append(_Table(("Where", "Quantity", "Published (as printed)", "Notes"), rows))
            continue
        if kinds == ("table",):
            rows = []
            for pv in pvs:
                o = ours_for(pv, datasets)
                rows.append((pv.ref, pv.quantity, pv.display, _fmt_value(o.paper, pv), _ratio(o.paper, pv),
                             _verdict(o.paper, pv), _fmt_value(o.physical, pv), _ratio(o.physical, pv),
                             _verdict(o.physical, pv)))
            b.append(_Table(("Where", "Quantity", "Published (as printed)", "magspring: paper reading", "Ratio",
                             "Verdict", "magspring: ISO 2631-1", "Ratio", "Verdict"), tuple(rows),
                            caption="Classification tables: magspring's bands beside the printed limits"))
            continue
        rows = tuple(_row(pv, ours_for(pv, datasets)) for pv in pvs)
        b.append(_Table(_SUMMARY_HEADER, rows))

    # the run ------------------------------------------------------------------------------------------------
    b.append(_H(2, "This run", "run"))
    b.append(_Table(("Run", ""), tuple(info.items())))
    b.append(_Table(("Study", "Title", "Paper", "Status", "Time"), tuple(srows), caption="Studies"))

    # per study ------------------------------------------------------------------------------------------------
    for name, st in studies.items():
        ds = datasets.get(name)
        title = st.title
        b.append(_H(2, f"{title} ({st.paper_ref})", _anchor(name)))
        if ds is None:
            why = f"failed: {st.error}" if st.status == "failed" else st.status
            b.append(_P(f"Study {name}: {NOT_COMPUTED} ({why}).", "nc"))
        pvs = PV.values_for(name)
        if pvs:
            rows = tuple(_row(pv, ours_for(pv, datasets), section=True) for pv in pvs if pv.kind != "cited")
            b.append(_Table(_SECTION_HEADER, rows, caption="Published values and this run"))
        if ds is not None and name == "table3":
            b.extend(_table3_blocks(ds, datasets))
        if ds is not None and name == "forensics":
            b.extend(_forensics_blocks(ds))
        if ds is not None and name == "device":
            b.extend(device_blocks(ds))
        if ds is not None and name == "pays":
            b.extend(pays_blocks(ds))
        if ds is not None and name == "spectral":
            from magspring.report.spectral_plots import spectral_check_blocks

            b.extend(spectral_check_blocks(ds))
        if ds is not None and name == "sensitivity":
            from magspring.report.sensitivity import sensitivity_blocks

            b.extend(sensitivity_blocks(ds))
        for img in images.get(name, ()):
            b.append(_Fig(img))
        b.append(_H(3, "Why the numbers differ"))
        b.append(_P(explanation(name, datasets)))
        if ds is not None:
            b.extend(_choices_blocks(ds))
            b.extend(_dataset_blocks(ds))

    # tables 1 and 2 -------------------------------------------------------------------------------------------
    from magspring.metrics.comfort import ISO_COMFORT_BANDS, PAPER_COMFORT_BANDS

    b.append(_H(2, "Tables 1 and 2 as printed", "tables"))
    rows = tuple((printed, label, f"{pb.label}: {fmt_num(pb.lower, 3)}–{fmt_num(pb.upper, 3)}",
                  f"{ib.label}: {fmt_num(ib.lower, 3)}–{fmt_num(ib.upper, 3)}")
                 for (printed, label, _, _), pb, ib in zip(PV.TABLE1_ROWS, PAPER_COMFORT_BANDS, ISO_COMFORT_BANDS,
                                                                       strict=True))
    b.append(_Table(("Acceleration (m/s^2), as printed", "Comfort level", "magspring: paper reading (mean |ÿ|)",
                     "magspring: ISO 2631-1 C.2.3 (a_w)"), rows,
                    caption="Table 1 (section 3.1). The paper prints strict inequalities; magspring closes the "
                            "limits as ISO 2631-1 does."))
    b.append(_Table(("IRI (m/km)", "Example road type", "Comment"), PV.TABLE2_ROWS,
                    caption="Table 2 (section 3.3) [32,34]"))
    return b
