"""Recorded analyses and reviews: the evidence for requirements whose verification method is not a test.

A requirement verified by analysis or review has no test to run; its evidence is a record in
certification/reviews/records.csv (id,record,outcome,summary): `record` names the document section that holds
the analysis or review (`path#Heading`, relative to the project root), `outcome` is pass or fail, and
`summary` says in one line what was found (with the number, for an analysis). The trace tool checks that the
file and the heading exist, so a record cannot point at nothing.
"""

import re

import check_requirements

COLUMNS = ["id", "record", "outcome", "summary"]
OUTCOMES = {"pass", "fail"}
HEADING = re.compile(r"^#{1,6}\s+(.*?)\s*#*\s*$", re.M)


def headings(path):
    """The headings of a Markdown file, as written after the #s."""
    return {m.group(1) for m in HEADING.finditer(path.read_text(encoding="utf-8"))}


def load_records(root, requirements, report):
    """Returns {id: record} from certification/reviews/records.csv; reports every broken record by file:line."""
    path = root / "certification" / "reviews" / "records.csv"
    records = {}
    if not path.is_file():
        return records
    for rec in check_requirements.read_csv_rows(path, COLUMNS, report):
        where, rid = rec["where"], rec["id"]
        if rid not in requirements:
            report.error(where, f"record for unknown requirement {rid}")
            continue
        if requirements[rid]["verification"] == "test":
            report.error(where, f"{rid} is verified by test; a record does not replace its test")
            continue
        if rid in records:
            report.error(where, f"second record for {rid} (first at {records[rid]['where']})")
            continue
        if rec["outcome"] not in OUTCOMES:
            report.error(where, f"{rid}: outcome '{rec['outcome']}' is not one of {sorted(OUTCOMES)}")
        doc, _, section = rec["record"].partition("#")
        target = root / doc
        if not doc or not target.is_file():
            report.error(where, f"{rid}: record document '{doc}' does not exist")
        elif section and section not in headings(target):
            report.error(where, f"{rid}: '{doc}' has no heading '{section}'")
        records[rid] = rec
    return records
