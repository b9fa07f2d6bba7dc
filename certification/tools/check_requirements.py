#!/usr/bin/env python3
"""Checks the requirement IDs of RSMS by machine.

Why: certification evidence joins requirements to tests by their IDs; an ID written one way in the data and
another way in a test must not drift apart unnoticed (a lesson from NASA F Prime's history, STYLE.md).

What it checks, and fails (exit 1) on:
  * the requirements data (certification/requirements/*.csv): header, well-formed unique IDs, a component,
    a verification method, a shall-statement, LLR parents that are existing HLRs;
  * the test sources (tests/**/*.cpp): every TEST names at least one requirement with RSMS_VERIFIES (or
    RSMS_VERIFIES_INTERFACE_ONLY, for a test that checks only arguments, help text or a DDS profile), and
    every ID it names is well formed and known;
  * optionally the gtest XML results of a run (--results DIR): every test case that ran recorded its
    requirements, and they are known;
  * the requirement tables in each component's docs/*.md: every ID shown there exists, with the same
    component, and every requirement appears in a table of its component.
Requirements verified by test but not yet named by any test are listed; with --strict they fail too.

Usage: check_requirements.py [--root DIR] [--results DIR] [--strict] [--quiet]
"""

import argparse
import csv
import pathlib
import re
import sys
import xml.etree.ElementTree as ET

ID_PATTERN = re.compile(r"^(HLR|LLR)-[A-Z]{2,6}-[0-9]{3}$")
COLUMNS = ["id", "component", "parent", "verification", "text", "rationale"]
METHODS = {"test", "analysis", "review"}
TEST_MACRO = re.compile(r"^\s*(TEST|TEST_F|TEST_P|TYPED_TEST|TYPED_TEST_P)\s*\(\s*(\w+)\s*,\s*(\w+)\s*\)", re.M)
# RSMS_VERIFIES(...) and RSMS_VERIFIES_INTERFACE_ONLY(...): group 1 is "_INTERFACE_ONLY" or empty.
VERIFIES_CALL = re.compile(r"RSMS_VERIFIES(_INTERFACE_ONLY)?\s*\(([^)]*)\)")
# The gtest XML properties the two macros record their IDs in (tests/support/requirement_tag.cpp).
RESULT_PROPERTIES = ("requirements", "interface_only_requirements")
STRING_LITERAL = re.compile(r'"([^"\\]*)"')
DOC_ROW = re.compile(r"^\|\s*`?((?:HLR|LLR)-[A-Za-z0-9-]+)`?\s*\|", re.M)
# Where a component's documentation lives, when it is not the component folder itself.
DOCS_FOLDER = {"system": "docs", "project": "docs"}


class Report:
    def __init__(self):
        self.errors = []
        self.notes = []

    def error(self, where, message):
        self.errors.append(f"{where}: {message}")


def read_csv_rows(path, columns, report):
    """Yields each non-empty row of a CSV file whose header is `columns`, as a dict with "where" (file:line);
    reports a wrong header or a row with the wrong number of fields (also used by the trace tool's readers)."""
    with path.open(newline="", encoding="utf-8") as f:
        reader = csv.reader(f)
        header = next(reader, None)
        if header != columns:
            report.error(path, f"header must be {','.join(columns)}, found {header}")
            return
        for line_no, row in enumerate(reader, start=2):
            where = f"{path}:{line_no}"
            if not row or all(not cell.strip() for cell in row):
                continue
            if len(row) != len(columns):
                report.error(where, f"{len(row)} fields, expected {len(columns)} (quote fields with commas)")
                continue
            yield dict(zip(columns, (cell.strip() for cell in row)), where=where)


def load_requirements(folder, report):
    """Returns {id: row} from every CSV in folder; reports every malformed row with file and line."""
    requirements = {}
    files = sorted(folder.glob("*.csv"))
    if not files:
        report.error(folder, "no requirement files (*.csv)")
    for path in files:
        for req in read_csv_rows(path, COLUMNS, report):
            where = req["where"]
            rid = req["id"]
            if not ID_PATTERN.match(rid):
                report.error(where, f"malformed requirement ID '{rid}' (expected HLR-XXX-000 or LLR-XXX-000)")
                continue
            if rid in requirements:
                report.error(where, f"duplicate requirement ID {rid} (first at {requirements[rid]['where']})")
                continue
            if not req["component"]:
                report.error(where, f"{rid} has no component")
            if req["verification"] not in METHODS:
                report.error(where, f"{rid}: verification '{req['verification']}' is not one of {sorted(METHODS)}")
            if "shall" not in req["text"] and "should" not in req["text"]:
                report.error(where, f"{rid}: text is not a shall-statement")
            requirements[rid] = req
    for rid, req in requirements.items():
        parents = req["parent"].split()
        if rid.startswith("HLR") and parents:
            report.error(req["where"], f"{rid} is high level and must not have a parent")
        if rid.startswith("LLR"):
            if not parents:
                report.error(req["where"], f"{rid} has no parent HLR")
            for parent in parents:
                if parent not in requirements or not parent.startswith("HLR"):
                    report.error(req["where"], f"{rid}: parent {parent} is not a known HLR")
    return requirements


def tagged_ids(body):
    """The IDs a test body names, and those it names only with RSMS_VERIFIES_INTERFACE_ONLY: a test that checks
    nothing but the interface of a requirement (its arguments, help text, DDS profile) must not be the only
    evidence that the requirement's function works, so the trace tool needs to tell the two apart."""
    full, interface = [], []
    for call in VERIFIES_CALL.finditer(body):
        (interface if call.group(1) else full).extend(STRING_LITERAL.findall(call.group(2)))
    return list(dict.fromkeys(full + interface)), [rid for rid in dict.fromkeys(interface) if rid not in full]


def scan_test_sources(folder, requirements, report):
    """Returns {path:test name: {"ids": [every ID named], "interface_only": [IDs named only as interface
    checks]}} for every TEST in folder's C++ sources."""
    tests = {}
    for path in sorted(folder.rglob("*.cpp")):
        text = path.read_text(encoding="utf-8")
        macros = list(TEST_MACRO.finditer(text))
        for i, macro in enumerate(macros):
            name = f"{macro.group(2)}.{macro.group(3)}"
            body_end = macros[i + 1].start() if i + 1 < len(macros) else len(text)
            body = text[macro.end():body_end]
            line_no = text.count("\n", 0, macro.start()) + 1
            where = f"{path}:{line_no}"
            ids, interface_only = tagged_ids(body)
            if not ids:
                report.error(where, f"test {name} names no requirement (add RSMS_VERIFIES(\"...\"))")
            for rid in ids:
                check_id(rid, where, name, requirements, report)
            tests[f"{path}:{name}"] = {"ids": ids, "interface_only": interface_only}
    return tests


def check_id(rid, where, test_name, requirements, report):
    if not ID_PATTERN.match(rid):
        report.error(where, f"test {test_name} names malformed requirement ID '{rid}'")
    elif rid not in requirements:
        report.error(where, f"test {test_name} names unknown requirement {rid}")


def read_result_cases(folder, report):
    """Returns one dict per gtest test case in folder's XML files (the trace tool reads them too):
    name (Suite.Test), ids (the recorded requirements, of both macros), verdict (passed, failed, skipped: gtest's
    GTEST_SKIP or a test not run), message, file, time."""
    cases = []
    for path in sorted(folder.glob("*.xml")):
        try:
            root = ET.parse(path).getroot()
        except ET.ParseError as e:
            report.error(path, f"unreadable gtest XML: {e}")
            continue
        for case in root.iter("testcase"):
            values = [p.get("value", "") for p in case.iter("property") if p.get("name") in RESULT_PROPERTIES]
            values += [case.get(key) for key in RESULT_PROPERTIES if case.get(key)]  # gtest writing attributes
            failures = [f.get("message", "") or (f.text or "") for f in case if f.tag in ("failure", "error")]
            if failures:
                verdict = "failed"
            elif case.get("result", "completed") != "completed" or case.get("status") == "notrun":
                verdict = "skipped"
            else:
                verdict = "passed"
            cases.append({"name": f"{case.get('classname')}.{case.get('name')}",
                          "ids": list(dict.fromkeys(" ".join(values).split())), "verdict": verdict,
                          "message": "\n".join(failures).strip(), "file": str(path),
                          "time": float(case.get("time", "0") or 0)})
    return cases


def scan_results(folder, requirements, report):
    """Checks the requirements recorded in gtest XML files; returns the number of test cases read."""
    cases = 0
    for case in read_result_cases(folder, report):
        if case["verdict"] == "skipped":
            continue
        cases += 1
        if not case["ids"]:
            report.error(case["file"], f"test {case['name']} recorded no requirements")
        for rid in case["ids"]:
            check_id(rid, case["file"], case["name"], requirements, report)
    return cases


def docs_folder(root, component):
    if component in DOCS_FOLDER:
        return root / DOCS_FOLDER[component]
    return root / component / "docs"


def check_docs(root, requirements, report):
    """Every ID in a docs table exists and belongs there; every requirement is shown by its component."""
    shown = {}
    folders = {}
    for req in requirements.values():
        folders.setdefault(docs_folder(root, req["component"]), set()).add(req["component"])
    for folder, components in sorted(folders.items()):
        pages = sorted(folder.glob("*.md")) if folder.is_dir() else []
        if not pages:
            report.error(folder, f"no documentation page for {sorted(components)} (its requirement table)")
        for page in pages:
            for match in DOC_ROW.finditer(page.read_text(encoding="utf-8")):
                rid = match.group(1)
                if rid not in requirements:
                    report.error(page, f"requirement table shows unknown ID {rid}")
                elif requirements[rid]["component"] not in components:
                    report.error(page, f"{rid} belongs to '{requirements[rid]['component']}', not here")
                else:
                    shown[rid] = page
    for rid, req in sorted(requirements.items()):
        if rid not in shown:
            report.error(req["where"], f"{rid} is not in any requirement table of {req['component']}'s docs")


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--root", type=pathlib.Path, default=pathlib.Path(__file__).resolve().parents[2],
                        help="project root (default: this checkout)")
    parser.add_argument("--results", type=pathlib.Path, help="folder of gtest XML files to check as well")
    parser.add_argument("--strict", action="store_true", help="fail on test requirements that no test names")
    parser.add_argument("--quiet", action="store_true", help="print only errors and the summary line")
    args = parser.parse_args(argv)

    report = Report()
    requirements = load_requirements(args.root / "certification" / "requirements", report)
    tests = scan_test_sources(args.root / "tests", requirements, report)
    cases = scan_results(args.results, requirements, report) if args.results else 0
    check_docs(args.root, requirements, report)

    named = {rid for test in tests.values() for rid in test["ids"]}
    untested = sorted(rid for rid, req in requirements.items() if req["verification"] == "test" and rid not in named)
    for rid in untested:
        line = f"{requirements[rid]['where']}: {rid} is verified by test but no test names it yet"
        (report.errors if args.strict else report.notes).append(line)

    if not args.quiet:
        for note in report.notes:
            print(f"pending: {note}")
    for error in report.errors:
        print(f"error: {error}", file=sys.stderr)
    hlr = sum(1 for rid in requirements if rid.startswith("HLR"))
    print(f"requirements: {len(requirements)} ({hlr} high level, {len(requirements) - hlr} low level); "
          f"tests tagged: {len(tests)}; result cases checked: {cases}; without a test yet: {len(untested)}; "
          f"errors: {len(report.errors)}")
    return 1 if report.errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
