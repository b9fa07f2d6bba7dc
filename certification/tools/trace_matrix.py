#!/usr/bin/env python3
"""The trace tool: requirements -> tests -> results of one run, with coverage and campaigns, as a test report.

Reads the requirements (certification/requirements/*.csv), the RSMS_VERIFIES tags of the test sources and the
gtest XML of a run (through check_requirements.py, which it also runs in full), the recorded analyses and
reviews (certification/reviews/records.csv), optionally gcovr's JSON of a coverage run and the campaign JSON
files, and writes into --out:
  trace-matrix.csv     HLR -> LLR -> test -> test verdict -> requirement verdict, one row per link
  report.md, report.html   the test report: every requirement with its tests and verdict, the gaps, the
                       configuration tested, structural coverage, the campaigns beside the paper
  trace-summary.json   the counts (requirements, requirements_without_test, tests_without_requirement,
                       failing_tests, ...) and coverage percentages, for machines

Verdict of a requirement verified by test: PASSED only when every test that names it ran and passed (each
instance of a parameterised test) and at least one of them is not an interface check (RSMS_VERIFIES_INTERFACE_ONLY:
arguments, help text, a DDS profile); FAILED when one failed; NOT RUN when one was skipped (GTEST_SKIP) or is
missing from the results; INTERFACE ONLY when all passed but every one is an interface check; NO TEST.

A gap is: a requirement verified by test that no test names, or only interface checks name; a test that names
no requirement (in the sources or in the results); a failing test; any error of check_requirements.py or of a
record (unknown requirement, missing document or section). With --complete (the certification package, on a
whole run) also: a requirement NOT RUN, an analysis or review requirement without a passing record, a test of
the sources that did not run, coverage data missing, the core below its targets, an uncovered region of the
core without a justification (an mcdc region: a decision with a condition not shown independent), the core's
MC/DC below its target or not measured, a campaign missing or failing.
A test run (ctest) cannot redo an analysis or a campaign, so it is not judged on them. With --strict the tool exits 1 on any gap (the test
suite and the certification target use it); without, it writes the report and lists the gaps (exit 0).

Usage: trace_matrix.py --results DIR --out DIR [--root DIR] [--build DIR] [--coverage-json F] [--coverage-html F]
                       [--mcdc-json F [--mcdc-unsupported-json F] | --mcdc-missing WHY]
                       [--campaign F ...] [--plot F ...] [--fault-campaign F] [--strict] [--complete]
"""

import argparse
import csv
import json
import pathlib
import shutil
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import build_configuration  # noqa: E402
import campaign_tables  # noqa: E402
import check_requirements  # noqa: E402
import coverage_summary  # noqa: E402
import report_writer  # noqa: E402
import review_records  # noqa: E402

# Test sources that are not test suites of their own: programs other tests run (their cases never appear in
# the run's results by themselves).
PROBE_SOURCES = {"tests/certification/tag_probe.cpp": "run by requirement_tag_test.cpp, which checks its XML"}
CORE_STATEMENT_TARGET, CORE_BRANCH_TARGET = 90.0, 80.0
CORE_MCDC_TARGET = 90.0  # conditions shown to act alone (MC/DC, clang 19), the rest justified


def base_name(case_name):
    """gtest names of parameterised cases (Prefix/Suite.Test/3) -> Suite.Test, as written in the source."""
    suite, _, test = case_name.partition(".")
    return f"{suite.split('/')[-1]}.{test.split('/')[0]}"


# The verdict of a test whose cases (the instances of a parameterised test) disagree: the worst one.
CASE_VERDICT_ORDER = ("passed", "skipped", "failed")


def merge_case(known, case):
    """One test of the sources from all its cases in the results: a parameterised test passed only when every
    instance passed, so its worst verdict counts (before, the last instance read decided)."""
    if known is None:
        return dict(case)
    merged = dict(known)
    merged["verdict"] = max(known["verdict"], case["verdict"], key=CASE_VERDICT_ORDER.index)
    merged["ids"] = list(dict.fromkeys(known["ids"] + case["ids"]))
    merged["message"] = "\n".join(m for m in (known["message"], case["message"]) if m)
    merged["time"] = known["time"] + case["time"]
    return merged


class Trace:
    """The joined data of one run and its gaps by kind."""

    def __init__(self, args):
        self.args = args
        self.root = args.root.resolve()
        self.check = check_requirements.Report()
        self.requirements = check_requirements.load_requirements(self.root / "certification" / "requirements",
                                                                 self.check)
        self.sources = {}  # test name -> {"where", "ids"}
        for key, tags in check_requirements.scan_test_sources(self.root / "tests", self.requirements,
                                                              self.check).items():
            path, _, name = key.rpartition(":")
            rel = str(pathlib.Path(path).resolve().relative_to(self.root))
            if name in self.sources:
                self.check.error(rel, f"test {name} is defined twice (also in {self.sources[name]['where']}): "
                                      "the XML files of the two collide")
            self.sources[name] = {"where": rel, "ids": tags["ids"], "interface_only": tags["interface_only"]}
        self.cases = {}
        if args.results:
            check_requirements.scan_results(args.results, self.requirements, self.check)
            for case in check_requirements.read_result_cases(args.results, check_requirements.Report()):
                self.cases[base_name(case["name"])] = merge_case(self.cases.get(base_name(case["name"])), case)
        check_requirements.check_docs(self.root, self.requirements, self.check)
        self.records = review_records.load_records(self.root, self.requirements, self.check)
        self.coverage = (coverage_summary.summarize(self.root, args.coverage_json, self.check,
                                                    args.core_coverage_json, args.core_coverage_repeat_json,
                                                    args.mcdc_json, args.mcdc_unsupported_json)
                         if args.coverage_json else None)
        self.accuracy = campaign_tables.load_accuracy(args.campaign, self.check)
        self.fault = campaign_tables.load_fault_campaign(args.fault_campaign, self.check)
        self.sweep = campaign_tables.load_seed_sweep(args.seed_sweep, self.check)
        self.evidence = campaign_tables.requirement_evidence(self.accuracy, self.fault, self.sweep)
        self.tests_of = {rid: [] for rid in self.requirements}
        for name, test in sorted(self.sources.items()):
            if test["where"] in PROBE_SOURCES:  # its tags are checked, but it verifies nothing by itself
                continue
            for rid in dict.fromkeys(test["ids"]):
                self.tests_of.setdefault(rid, []).append(name)
        self.verdicts = {rid: self.verdict(rid) for rid in self.requirements}
        self.gaps = self.find_gaps()

    def test_verdict(self, name):
        """passed, failed, skipped (GTEST_SKIP) or not run (absent from the results)."""
        case = self.cases.get(name)
        if case:
            return case["verdict"]
        return "not run"

    def interface_only(self, name, rid):
        """True when test `name` names `rid` only with RSMS_VERIFIES_INTERFACE_ONLY (it checks the arguments,
        help text or DDS profile of the requirement, not its function)."""
        return rid in self.sources.get(name, {}).get("interface_only", [])

    def only_interface_checks(self, rid):
        """True for a test requirement whose tests are all interface checks: its function is tested nowhere,
        whatever the results say, so it is a gap of every strict run (like a requirement without a test)."""
        tests = self.tests_of.get(rid, [])
        return (self.requirements[rid]["verification"] == "test" and bool(tests)
                and all(self.interface_only(t, rid) for t in tests))

    def verdict(self, rid):
        """PASSED, FAILED, NOT RUN, INTERFACE ONLY, NO TEST or NO RECORD, with what it rests on.

        A requirement is only as verified as the weakest of its tests: one test passing while another was
        skipped or did not run says nothing about what the other checks, so PASSED needs every tagged test to
        have run and passed, and one of them to test more than the interface."""
        req = self.requirements[rid]
        tests = self.tests_of.get(rid, [])
        verdicts = [self.test_verdict(t) for t in tests]
        campaign = self.evidence.get(rid, [])
        if "failed" in verdicts or any(not ok for _, ok in campaign):
            return "FAILED"
        if req["verification"] != "test":
            record = self.records.get(rid)
            if not record:
                return "NO RECORD"
            return "PASSED" if record["outcome"] == "pass" else "FAILED"
        if not verdicts:
            return "NO TEST"
        if any(v != "passed" for v in verdicts):
            return "NOT RUN"
        return "INTERFACE ONLY" if self.only_interface_checks(rid) else "PASSED"

    def find_gaps(self):
        gaps = {"check": list(self.check.errors)}
        gaps["requirements_without_test"] = [rid for rid, v in self.verdicts.items() if v == "NO TEST"]
        gaps["requirements_only_interface_checked"] = [rid for rid in self.requirements
                                                       if self.only_interface_checks(rid)]
        # A test run judges what it ran; records and campaigns belong to the package (--complete).
        gaps["requirements_without_record"] = [rid for rid, v in self.verdicts.items()
                                               if v == "NO RECORD" and self.args.complete]
        untagged = {name for name, t in self.sources.items() if not t["ids"]}
        untagged |= {name for name, c in self.cases.items() if not c["ids"] and c["verdict"] != "skipped"}
        gaps["tests_without_requirement"] = sorted(untagged)
        gaps["failing_tests"] = sorted(n for n, c in self.cases.items() if c["verdict"] == "failed")
        gaps["failing_requirements"] = [rid for rid, v in self.verdicts.items() if v == "FAILED" and (
            self.args.complete or "failed" in [self.test_verdict(n) for n in self.tests_of.get(rid, [])])]
        ran = {n for n, c in self.cases.items() if c["verdict"] != "skipped"}  # a skipped test verified nothing
        gaps["tests_not_run"] = sorted(n for n, t in self.sources.items()
                                       if n not in ran and t["where"] not in PROBE_SOURCES)
        gaps["requirements_not_verified"] = [rid for rid, v in self.verdicts.items()
                                             if v == "NOT RUN" and self.args.complete]
        gaps["coverage"], gaps["unjustified_regions"], gaps["campaigns"] = [], [], []
        if self.args.complete:
            gaps["coverage"] = self.coverage_gaps()
            if self.coverage:
                gaps["unjustified_regions"] = [f"{r['file']}:{r['lines']} ({region_kind(r)}): {r['code']}"
                                               for r in self.coverage["core_regions"] if not r["justification"]]
            modes = {(r["mode"], r["pattern"]) for r in self.accuracy if r["condition"] in ("none", "sun none")}
            gaps["campaigns"] = [f"accuracy campaign {m} pattern {p} missing" for m in ("centroids", "images")
                                 for p in "ABC" if (m, p) not in modes]
        else:
            gaps["tests_not_run"] = []  # a partial run (ctest -R) judges only what ran
        return gaps

    def coverage_gaps(self):
        if not self.coverage:
            return ["no coverage data (--coverage-json)",
                    "core MC/DC not measured: " + (self.args.mcdc_missing or "no MC/DC export (--mcdc-json)")]
        core = self.coverage["core"]
        out = [f"core coverage differs between two runs of the core tests: {d}"
               for d in self.coverage["core_repeat_differences"] or []]
        if (core["statement_coverage_pct"] or 0) < CORE_STATEMENT_TARGET:
            out.append(f"core statement coverage {core['statement_coverage_pct']} % < {CORE_STATEMENT_TARGET} %")
        if (core["branch_coverage_pct"] or 0) < CORE_BRANCH_TARGET:
            out.append(f"core branch coverage {core['branch_coverage_pct']} % < {CORE_BRANCH_TARGET} %")
        mcdc = self.coverage.get("core_mcdc")
        if mcdc is None:
            out.append("core MC/DC not measured: " + (self.args.mcdc_missing or "no MC/DC export (--mcdc-json)"))
        elif (mcdc["mcdc_coverage_pct"] or 0) < CORE_MCDC_TARGET:
            out.append(f"core MC/DC {mcdc['mcdc_coverage_pct']} % < {CORE_MCDC_TARGET} %")
        return out

    def gap_lines(self):
        return [f"{kind}: {item}" for kind, items in self.gaps.items() for item in items]

    def summary(self):
        cov = self.coverage or {}

        def pct(key):
            return {"core": cov.get("core", {}).get(key), "airborne": cov.get("airborne", {}).get(key)}

        by_verdict = {}
        for v in self.verdicts.values():
            by_verdict[v] = by_verdict.get(v, 0) + 1
        return {
            "requirements": len(self.requirements),
            "high_level": sum(1 for r in self.requirements if r.startswith("HLR")),
            "low_level": sum(1 for r in self.requirements if r.startswith("LLR")),
            "requirements_by_verdict": dict(sorted(by_verdict.items())),
            "requirements_without_test": len(self.gaps["requirements_without_test"]),
            "requirements_only_interface_checked": len(self.gaps["requirements_only_interface_checked"]),
            "requirements_without_record": len(self.gaps["requirements_without_record"]),
            "tests": len(self.sources),
            "test_cases_run": len(self.cases),
            "tests_without_requirement": len(self.gaps["tests_without_requirement"]),
            "failing_tests": len(self.gaps["failing_tests"]),
            "tests_not_run": len(self.gaps["tests_not_run"]),
            "requirements_not_verified": len(self.gaps["requirements_not_verified"]),
            "checker_errors": len(self.gaps["check"]),
            "statement_coverage_pct": pct("statement_coverage_pct"),
            "branch_coverage_pct": pct("branch_coverage_pct"),
            "mcdc_coverage_pct": {"core": (cov.get("core_mcdc") or {}).get("mcdc_coverage_pct")},
            "mcdc_conditions": {"core": {k: (cov.get("core_mcdc") or {}).get(k)
                                         for k in ("decisions", "conditions", "conditions_covered")}},
            "coverage_per_component": cov.get("per_component"),
            "unjustified_core_regions": len(self.gaps["unjustified_regions"]),
            "core_coverage_measured_by": cov.get("core_measured_by"),
            "core_coverage_deterministic": (None if cov.get("core_repeat_differences") is None
                                            else not cov["core_repeat_differences"]),
            "complete": bool(self.args.complete),
            "gaps": len(self.gap_lines()),
            "gap_list": self.gap_lines(),
        }


def matrix_rows(t):
    """trace-matrix.csv: one row per HLR -> LLR -> test link (an LLR under each of its parents)."""
    rows = []
    for hlr in sorted(r for r in t.requirements if r.startswith("HLR")):
        for test in t.tests_of[hlr] or ["-"]:
            rows.append([hlr, "-", t.requirements[hlr]["verification"], test,
                         t.test_verdict(test) if test != "-" else "-", t.verdicts[hlr]])
        children = sorted(r for r, q in t.requirements.items() if hlr in q["parent"].split())
        for llr in children:
            for test in t.tests_of[llr] or ["-"]:
                rows.append([hlr, llr, t.requirements[llr]["verification"], test,
                             t.test_verdict(test) if test != "-" else "-", t.verdicts[llr]])
    return rows


def tests_cell(t, rid):
    """The tests of a requirement with their verdicts; an interface check says so, since it cannot pass the
    requirement alone."""
    names = t.tests_of.get(rid, [])
    return "\n".join(f"{n} ({t.test_verdict(n)}{', interface only' if t.interface_only(n, rid) else ''})"
                     for n in names) or "-"


def evidence_cell(t, rid):
    req = t.requirements[rid]
    parts = []
    if req["verification"] != "test":
        rec = t.records.get(rid)
        parts.append(f"{req['verification']}: {rec['record']} ({rec['outcome']}): {rec['summary']}" if rec
                     else f"{req['verification']}: no record")
    parts += [f"campaign: {what} ({'pass' if ok else 'FAIL'})" for what, ok in t.evidence.get(rid, [])]
    return "\n".join(parts) or "-"


def report_blocks(t, config, plots, coverage_html):
    s = t.summary()
    gaps = t.gap_lines()
    blocks = [("h", 1, "RSMS test report and trace"),
              ("p", "Generated by certification/tools/trace_matrix.py"
                    + (" for the certification package (--complete)." if t.args.complete else
                       " on a test run (requirements and results only).")),
              ("h", 2, "Summary"),
              ("table", ["item", "value"], [
                  ["verdict", "PASSED: no gap" if not gaps else f"NOT COMPLETE: {len(gaps)} gap(s)"],
                  ["requirements", f"{s['requirements']} ({s['high_level']} high level, {s['low_level']} low level)"],
                  ["requirements by verdict", ", ".join(f"{k} {v}" for k, v in s["requirements_by_verdict"].items())],
                  ["requirements without a test", s["requirements_without_test"]],
                  ["requirements tested only through their interface", s["requirements_only_interface_checked"]],
                  ["analysis/review requirements without a record", s["requirements_without_record"]],
                  ["tests in the sources / test cases in the results", f"{s['tests']} / {s['test_cases_run']}"],
                  ["tests without a requirement", s["tests_without_requirement"]],
                  ["failing tests", s["failing_tests"]],
                  ["tests of the sources not run", s["tests_not_run"] if t.args.complete else "not judged (partial run)"],
                  ["statement coverage core / airborne (%)",
                   f"{s['statement_coverage_pct']['core']} / {s['statement_coverage_pct']['airborne']}"],
                  ["branch coverage core / airborne (%)",
                   f"{s['branch_coverage_pct']['core']} / {s['branch_coverage_pct']['airborne']}"],
                  ["MC/DC core (%, conditions shown independent)",
                   s["mcdc_coverage_pct"]["core"] if s["mcdc_coverage_pct"]["core"] is not None else "not measured"],
              ]),
              ("h", 2, "Gaps"), ("list", gaps),
              ("h", 2, "Configuration tested"),
              ("table", ["item", "value"], [list(i) for i in config["items"]]),
              ("p", "Debian packages (every package of scripts/setup.sh, version from dpkg-query):"),
              ("table", ["package", "version"], [list(p) for p in config["packages"]])]

    blocks += [("h", 2, "Trace matrix: high-level requirements -> low-level requirements -> tests"),
               ("p", "Each HLR, then the LLRs that refine it (an LLR with two parents appears under both). Verdict "
                     "of a requirement: PASSED when every test naming it ran and passed and at least one of them "
                     "is not an interface check (arguments, help text, a DDS profile; or, for analysis and review, "
                     "its record passed); FAILED when a test or a campaign check failed; NOT RUN when one of its "
                     "tests was skipped or did not run; INTERFACE ONLY when its tests are all interface checks; "
                     "NO TEST / NO RECORD / INTERFACE ONLY are gaps, and NOT RUN is one of the package. The same "
                     "links are in trace-matrix.csv.")]
    rows = []
    for hlr in sorted(r for r in t.requirements if r.startswith("HLR")):
        rows.append([hlr, "", t.requirements[hlr]["text"], t.requirements[hlr]["verification"], tests_cell(t, hlr),
                     evidence_cell(t, hlr), t.verdicts[hlr]])
        for llr in sorted(r for r, q in t.requirements.items() if hlr in q["parent"].split()):
            q = t.requirements[llr]
            rows.append(["", llr, q["text"], q["verification"], tests_cell(t, llr), evidence_cell(t, llr),
                         t.verdicts[llr]])
    blocks.append(("table", ["HLR", "LLR", "requirement", "method", "tests (verdict)", "other evidence", "verdict"],
                   rows))

    blocks += [("h", 2, "Requirements without a test"), ("list", t.gaps["requirements_without_test"]),
               ("h", 2, "Requirements verified by analysis or review"),
               ("p", "Their records are in certification/reviews/records.csv; each names the document section "
                     "that holds the analysis or review."),
               ("table", ["requirement", "method", "record", "outcome", "summary"],
                [[rid, q["verification"], t.records.get(rid, {}).get("record", "NO RECORD"),
                  t.records.get(rid, {}).get("outcome", "-"), t.records.get(rid, {}).get("summary", "-")]
                 for rid, q in sorted(t.requirements.items()) if q["verification"] != "test"]),
               ("h", 2, "Tests without a requirement"), ("list", t.gaps["tests_without_requirement"]),
               ("h", 2, "Failing tests")]
    failing = t.gaps["failing_tests"]
    blocks.append(("table", ["test", "requirements", "message"],
                   [[n, " ".join(t.cases[n]["ids"]), t.cases[n]["message"][:600]] for n in failing])
                  if failing else ("list", []))
    if t.args.complete:
        blocks += [("h", 2, "Tests of the sources that did not run"), ("list", t.gaps["tests_not_run"])]
    blocks += coverage_blocks(t, coverage_html) + campaign_blocks(t, plots)
    steps = t.args.out / "package-steps.json"
    if steps.is_file():  # written by make_package.py before it runs this tool
        blocks += [("h", 2, "How this package was made"),
                   ("table", ["step", "seconds", "exit code"],
                    [[e["step"], e["seconds"], e["exit_code"]] for e in json.loads(steps.read_text())])]
    return blocks


def region_kind(r):
    """What a core region is: statements, branches n/m taken, or mcdc with its conditions."""
    return f"{r['kind']}: {r['condition']}" if r.get("condition") else r["kind"]


def mcdc_blocks(t):
    """The core's MC/DC beside its statements and branches (clang 19, certification/docs/README.md)."""
    mcdc = t.coverage.get("core_mcdc")
    if mcdc is None:
        return [("p", "MC/DC of the core: NOT MEASURED (" + (t.args.mcdc_missing or "no MC/DC export given")
                 + "); a gap of the package.")]
    met = (mcdc["mcdc_coverage_pct"] or 0) >= CORE_MCDC_TARGET
    blocks = [("p", "MC/DC of the core (clang 19 -fcoverage-mcdc, llvm-cov 19; the core tests alone): a condition "
                    "counts as covered when two executed evaluations of its decision differ in that condition and "
                    "the outcome with the other conditions fixed or masked (an independence pair). Decisions of "
                    "two or more conditions; a single condition is a branch, above."),
              ("table", ["core", "decisions", "conditions", "shown independent", "%", "target"],
               [["core", mcdc["decisions"], mcdc["conditions"], mcdc["conditions_covered"], mcdc["mcdc_coverage_pct"],
                 f"{'met' if met else 'NOT met'}: >= {CORE_MCDC_TARGET} %, the rest justified"]] +
               [[f, d["decisions"], d["conditions"], d["conditions_covered"],
                 coverage_summary.Tally.pct(d["conditions_covered"], d["conditions"]), ""]
                for f, d in mcdc["per_file"].items()])]
    if mcdc["unsupported_decisions"]:
        blocks += [("p", "Decisions clang did not instrument for MC/DC (listed as regions below):"),
                   ("list", [f"{u['file']}:{u['line']}: {u['reason']}" for u in mcdc["unsupported_decisions"]])]
    return blocks


def coverage_blocks(t, coverage_html):
    blocks = [("h", 2, "Structural coverage (airborne code)")]
    cov = t.coverage
    if not cov:
        return blocks + [("p", "Not measured in this run (the certification target measures it: "
                               "cmake --build build --target certification).")]
    blocks.append(("p", "gcovr over the instrumented build's whole test suite (statements = lines with code; "
                        "branches without exception-only and unreachable branches). Scope and core: "
                        "certification/coverage/scope.txt; method: certification/docs/README.md."))

    def row(name, d, target=""):
        return [name, f"{d['statements_covered']}/{d['statements']}", d["statement_coverage_pct"],
                f"{d['branches_covered']}/{d['branches']}", d["branch_coverage_pct"], target]

    rows = [row(k, v) for k, v in cov["per_component"].items()]
    rows.append(row("all airborne code", cov["airborne"]))
    core = cov["core"]
    met = ((core["statement_coverage_pct"] or 0) >= CORE_STATEMENT_TARGET and
           (core["branch_coverage_pct"] or 0) >= CORE_BRANCH_TARGET)
    rows.append(row("core (components/estimation pure functions)", core,
                    f"{'met' if met else 'NOT met'}: >= {CORE_STATEMENT_TARGET} % statements, "
                    f">= {CORE_BRANCH_TARGET} % branches"))
    blocks.append(("table", ["component", "statements", "%", "branches", "%", "target"], rows))
    blocks += mcdc_blocks(t)
    if coverage_html:
        blocks.append(("p", f"Line by line: {coverage_html} (gcovr's HTML, every airborne file)."))
    blocks += [("h", 3, "Uncovered regions of the core and their justification"),
               ("p", "Every run of uncovered statements and every line with a branch never taken, in the core "
                     "files, and every decision with a condition not shown independent (mcdc); the justifications "
                     "are certification/coverage/justifications.csv."),
               ("table", ["file", "lines", "what", "code", "justification"],
                [[r["file"], r["lines"], region_kind(r), r["code"], r["justification"] or "NOT JUSTIFIED"]
                 for r in cov["core_regions"]])]
    if cov["unused_justifications"]:
        blocks += [("p", "Justifications that match no uncovered region any more (to remove):"),
                   ("list", cov["unused_justifications"])]
    blocks += [("h", 3, "Per file"),
               ("table", ["file", "statements", "%", "branches", "%", "core"],
                [[f, f"{d['statements_covered']}/{d['statements']}", d["statement_coverage_pct"],
                  f"{d['branches_covered']}/{d['branches']}", d["branch_coverage_pct"],
                  "core" if f in cov["core_files"] else ""] for f, d in cov["per_file"].items()])]
    return blocks


def sweep_blocks(t):
    """The seed sweep: per pattern and noise, the distribution over seeds of each seed's max |error| per angle."""
    fmt = campaign_tables.fmt
    blocks = [("h", 2, "Accuracy over noise seeds (Table 3, centroid model)")]
    if not t.sweep:
        return blocks + [("p", "Not run in this report (the certification target runs it).")]
    blocks.append(("p", f"Each row: {campaign_tables.SWEEP_SEEDS} noise seeds of the 40 Table 3 poses; per angle the "
                        "min / median / max over the seeds of that seed's max |error| (deg). A seed misses a bound "
                        "when an angle's max |error| exceeds it or a case is INVALID. HLR-ACC-001 (0.5 deg) must "
                        "hold on every seed; HLR-ACC-002 (0.1 deg, a 'should') is judged on the accuracy campaigns "
                        "above (seed 1), and this table shows how often another draw of the noise misses it."))
    rows = []
    for r in t.sweep:
        rows.append([r["pattern"], r["noise_px"], len(r["seeds"])] +
                    [" / ".join(fmt(v) for v in a) for a in r["per_angle"]] +
                    [r["invalid_seeds"], f"{r['missed_mandatory']} of {len(r['seeds'])}",
                     f"{r['missed_desired']} of {len(r['seeds'])}"])
    blocks.append(("table", ["pattern", "noise (px)", "seeds", "lag max |error| min / median / max",
                             "flap", "pitch", "seeds with INVALID", "missed 0.5 deg", "missed 0.1 deg"], rows))
    return blocks


def campaign_blocks(t, plots):
    fmt = campaign_tables.fmt
    blocks = [("h", 2, "Accuracy campaign (paper Table 3 poses) beside the paper's Table 4")]
    if not t.accuracy:
        blocks.append(("p", "Not run in this report (the certification target runs it)."))
    else:
        blocks.append(("p", campaign_tables.PAPER_NOTE + " Ours: the virtual rig, cases not INVALID; "
                            "signed error = estimate - imposed pose, deg; 'wrong' = not INVALID yet off by > 0.5 deg."))
        rows = []
        for r in t.accuracy:
            paper = campaign_tables.PAPER_TABLE4.get(r["pattern"])
            for label, key in (("max", "max"), ("min", "min"), ("mean", "mean")):
                ours = " / ".join(fmt(v) for v in r[key])
                theirs = " / ".join(f"{v:.2f}" for v in paper[key]) if paper else "-"
                rows.append([f"{r['mode']} {r['pattern']}", r["condition"], label, ours, theirs,
                             f"V{r['valid']} R{r['recovered']} I{r['invalid']} wrong {r['wrong']}"
                             if label == "max" else "",
                             (f"{r['raw_blobs_wrong'] if r['raw_blobs_wrong'] is not None else '-'} "
                              f"(paper {paper['wrong_blobs']})" if paper else "-") if label == "max" else ""])
        blocks.append(("table", ["campaign", "condition", "error", "ours lag / flap / pitch (deg)",
                                 "paper lag / flap / pitch (deg)", "outcome (40 cases)", "poses with wrong blobs"],
                       rows))
        blocks.append(("table", ["requirement", "campaign check", "result"],
                       [[rid, what, "pass" if ok else "FAIL"] for rid, items in sorted(t.evidence.items())
                        for what, ok in items]))
    for plot, caption in plots:
        blocks.append(("img", plot, caption))
    blocks += sweep_blocks(t)
    blocks.append(("h", 2, "Fault campaign"))
    f = t.fault
    if f is None:
        blocks.append(("p", "Not yet run: the fault campaign (rsms campaign, issue 7) does not exist in this build; "
                            "the report shows its JSON when it is given (--fault-campaign)."))
    else:
        blocks.append(("p", f"{f['source']}: {f['samples']} samples, {f['wrong']} wrong, counters add up: "
                            f"{f['counters_add_up']}. The paper's harsh-environment losses (§6.1): sun upper 0, "
                            "middle 1 in 1000, lower 1 per revolution."))
        keys = ["name", "verdict", "optional", "injected", "detected", "time_to_detect_ms", "outcome",
                "samples_affected"]
        blocks.append(("table", keys, [[x.get(k, "-") for k in keys] for x in f["faults"]]))
    return blocks


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--root", type=pathlib.Path, default=pathlib.Path(__file__).resolve().parents[2])
    parser.add_argument("--results", type=pathlib.Path, help="folder of the run's gtest XML files")
    parser.add_argument("--out", type=pathlib.Path, required=True, help="output folder (build/certification)")
    parser.add_argument("--build", type=pathlib.Path, help="the build folder tested (its CMakeCache.txt)")
    parser.add_argument("--coverage-json", type=pathlib.Path, help="gcovr --json output of the coverage run")
    parser.add_argument("--coverage-html", help="gcovr's HTML report, relative to --out, to link to")
    parser.add_argument("--core-coverage-json", type=pathlib.Path,
                        help="gcovr --json of the core tests run alone (scope.txt's core-tests): the core's figures")
    parser.add_argument("--core-coverage-repeat-json", type=pathlib.Path,
                        help="the same core tests' second run: any disagreement with the first is a gap")
    parser.add_argument("--mcdc-json", type=pathlib.Path,
                        help="llvm-cov 19 export (JSON) of the core tests' MC/DC run: the core's MC/DC")
    parser.add_argument("--mcdc-unsupported-json", type=pathlib.Path,
                        help="decisions clang did not instrument for MC/DC ([{file, line, reason}], make_package.py)")
    parser.add_argument("--mcdc-missing", help="why MC/DC was not measured (shown in the report and the gap)")
    parser.add_argument("--campaign", type=pathlib.Path, action="append", default=[], help="accuracy JSON")
    parser.add_argument("--plot", type=pathlib.Path, action="append", default=[], help="per-case error plot (svg)")
    parser.add_argument("--seed-sweep", type=pathlib.Path, action="append", default=[],
                        help="accuracy JSON of one seed of the seed sweep (one per pattern, noise and seed)")
    parser.add_argument("--fault-campaign", type=pathlib.Path, help="the fault campaign's JSON report (issue 7)")
    parser.add_argument("--strict", action="store_true", help="exit 1 on any gap")
    parser.add_argument("--complete", action="store_true",
                        help="the whole package: every test ran, coverage and campaigns given and on target")
    args = parser.parse_args(argv)

    t = Trace(args)
    args.out.mkdir(parents=True, exist_ok=True)
    plots = []
    for plot in args.plot:
        if plot.is_file():
            try:  # a plot inside --out is linked where it is, another is copied in
                name = str(plot.resolve().relative_to(args.out.resolve()))
            except ValueError:
                name = plot.name
                shutil.copy(plot, args.out / name)
            plots.append((name, f"Error per case: {plot.stem} (as the paper's Figure 14)"))
        else:
            t.check.error(plot, "plot file does not exist")
            t.gaps["check"].append(f"{plot}: plot file does not exist")
    config = build_configuration.collect(t.root, args.build)
    with (args.out / "trace-matrix.csv").open("w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["hlr", "llr", "verification", "test", "test_verdict", "requirement_verdict"])
        w.writerows(matrix_rows(t))
    blocks = report_blocks(t, config, plots, args.coverage_html)
    (args.out / "report.md").write_text(report_writer.to_markdown(blocks), encoding="utf-8")
    (args.out / "report.html").write_text(report_writer.to_html(blocks, "RSMS test report"), encoding="utf-8")
    summary = t.summary()
    summary["configuration"] = dict(config["items"])
    (args.out / "trace-summary.json").write_text(json.dumps(summary, indent=1) + "\n", encoding="utf-8")

    gaps = t.gap_lines()
    for line in gaps:
        print(f"gap: {line}", file=sys.stderr)
    print(f"trace: {summary['requirements']} requirements, {summary['tests']} tests, {summary['test_cases_run']} "
          f"results; without a test {summary['requirements_without_test']}, without a record "
          f"{summary['requirements_without_record']}, tests without a requirement "
          f"{summary['tests_without_requirement']}, failing {summary['failing_tests']}; gaps: {len(gaps)}; "
          f"report: {args.out / 'report.html'}")
    return 1 if gaps and args.strict else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
