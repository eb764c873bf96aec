"""Check a ``magspring reproduce`` output folder: report.html exists and has a section for every study, each ok.

Run with the Python of the environment that produced it: ``python .ci/check_report.py magspring-report``. The
study list comes from the installed package (``magspring.studies.paper.STUDIES``), so a study added later is
checked without editing this script.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path


def main(folder: str) -> int:
    from magspring.studies.paper import STUDIES

    out = Path(folder)
    html = out / "report.html"
    if not html.is_file() or html.stat().st_size == 0:
        print(f"check_report: {html} is missing or empty", file=sys.stderr)
        return 1
    text = html.read_text(encoding="utf-8")
    missing = [n for n in STUDIES if f'id="study-{n}"' not in text]
    manifest = json.loads((out / "manifest.json").read_text(encoding="utf-8"))
    studies = manifest.get("studies", manifest)
    bad = []
    if isinstance(studies, list):
        bad = [f"{s.get('name')}: {s.get('status')}" for s in studies if s.get("status") != "ok"]
    if missing or bad:
        print(f"check_report: studies without a section in report.html: {missing}; not ok: {bad}", file=sys.stderr)
        return 1
    print(f"check_report: report.html names all {len(STUDIES)} studies ({', '.join(STUDIES)}), each ok")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "magspring-report"))
