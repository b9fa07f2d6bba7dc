"""Structural coverage of the airborne code from gcovr's JSON (gcovr --json), per component and for the core.

Scope (certification/coverage/scope.txt): which source folders are airborne, and which files are the core.
The core is measured by its own deterministic tests (scope.txt's `core-tests`, run alone on cleared counters),
not by the whole suite: what the integration tests happen to reach depends on timing and load, and the package's
verdict must not (issue 22). The core tests run twice; any line or branch on which the two runs disagree is a gap.
Justifications (certification/coverage/justifications.csv, file,match,reason): an uncovered region of the
core is justified when a justification of its file has `match` in one of the region's source lines (the first
such row wins, so a specific row goes before a general one); matching by text rather than by line number keeps a justification attached to its code when lines move, and drops it
(the region shows up as unjustified again) when the code it names changes.
MC/DC of the core (mcdc_summary): from llvm-cov 19's JSON export of the core tests' run; a decision with a condition
not shown independent is a region of kind `mcdc`, justified only by a row whose reason starts with "MC/DC".
"""

import json
import pathlib

import check_requirements


def read_scope_lines(root):
    """(kind, value) of each line of certification/coverage/scope.txt; # starts a comment."""
    for line in (root / "certification" / "coverage" / "scope.txt").read_text(encoding="utf-8").splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            kind, _, value = line.partition(" ")
            yield kind, value.strip()


def load_scope(root):
    """Returns (airborne prefixes, core files) from certification/coverage/scope.txt.

    Lines: `airborne PREFIX`, `core FILE` or `core-tests EXECUTABLE`."""
    lines = list(read_scope_lines(root))
    return [v for k, v in lines if k == "airborne"], [v for k, v in lines if k == "core"]


def load_core_tests(root):
    """The test executables (target names) whose run alone measures the core's coverage (scope.txt)."""
    return [v for k, v in read_scope_lines(root) if k == "core-tests"]


def coverage_signature(gcovr_json, files):
    """{file: (covered statement lines, taken branches as (line, index))} of `files` in gcovr's JSON.

    Counts are left out on purpose: a covered line is covered whether it ran once or a thousand times, and the
    package's verdict rests on covered or not."""
    data = json.loads(pathlib.Path(gcovr_json).read_text(encoding="utf-8"))
    out = {}
    for entry in data.get("files", []):
        if entry["file"] not in files:
            continue
        lines, branches = set(), set()
        for line in entry.get("lines", []):
            if line.get("gcovr/noncode") or line.get("gcovr/excluded"):
                continue
            if line["count"] > 0:
                lines.add(line["line_number"])
            for i, b in enumerate(line.get("branches", [])):
                if not b.get("throw") and b["count"] > 0:
                    branches.add((line["line_number"], i))
        out[entry["file"]] = (lines, branches)
    return out


def signature_differences(first, second):
    """Where two coverage signatures disagree: ["file:line statement covered in run 1 only", ...]."""
    out = []
    for path in sorted(set(first) | set(second)):
        lines_a, branches_a = first.get(path, (set(), set()))
        lines_b, branches_b = second.get(path, (set(), set()))
        for n in sorted(lines_a ^ lines_b):
            out.append(f"{path}:{n} statement covered in run {1 if n in lines_a else 2} only")
        for n, i in sorted(branches_a ^ branches_b):
            out.append(f"{path}:{n} branch {i} taken in run {1 if (n, i) in branches_a else 2} only")
    return out


def component_of(path):
    """components/estimation/x.cpp -> components/estimation; health/x.cpp -> health."""
    parts = pathlib.PurePosixPath(path).parts
    return "/".join(parts[:2]) if parts[0] in ("components", "platform") and len(parts) > 2 else parts[0]


def load_justifications(root, report):
    path = root / "certification" / "coverage" / "justifications.csv"
    rows = []
    if not path.is_file():
        return rows
    for row in check_requirements.read_csv_rows(path, ["file", "match", "reason"], report):
        if not all(row[k] for k in ("file", "match", "reason")):
            report.error(row["where"], "file, match and reason must each be non-empty")
            continue
        rows.append(dict(row, used=False))
    return rows


class Tally:
    def __init__(self):
        self.lines = self.lines_covered = self.branches = self.branches_covered = 0

    def add(self, other):
        self.lines += other.lines
        self.lines_covered += other.lines_covered
        self.branches += other.branches
        self.branches_covered += other.branches_covered

    @staticmethod
    def pct(n, d):
        return round(100.0 * n / d, 1) if d else None

    def as_dict(self):
        return {"statements": self.lines, "statements_covered": self.lines_covered,
                "statement_coverage_pct": self.pct(self.lines_covered, self.lines), "branches": self.branches,
                "branches_covered": self.branches_covered,
                "branch_coverage_pct": self.pct(self.branches_covered, self.branches)}


def regions(lines):
    """Maximal runs of consecutive uncovered statement lines: [(first, last)]."""
    out = []
    for n in sorted(lines):
        if out and n == out[-1][1] + 1:
            out[-1] = (out[-1][0], n)
        else:
            out.append((n, n))
    return out


def justify(justifications, path, text, mcdc=False):
    """The reason of the first justification of `path` whose match is in one of the `text` lines, or None.

    MC/DC regions (mcdc=True) take only justifications whose reason starts with MCDC_REASON_PREFIX, statement and
    branch regions only the others."""
    for j in justifications:
        if j["reason"].startswith(MCDC_REASON_PREFIX) != mcdc:
            continue
        if j["file"] == path and any(j["match"] in line for line in text):
            j["used"] = True
            return j["reason"]
    return None


def tally(entry):
    """(Tally, uncovered statement lines, {line: (branches taken, branches)} of partly taken lines) of one file
    entry of gcovr's JSON; exception-only branches are left out (certification/docs/README.md)."""
    t = Tally()
    uncovered, partial = set(), {}
    for line in entry.get("lines", []):
        if line.get("gcovr/noncode") or line.get("gcovr/excluded"):
            continue
        t.lines += 1
        if line["count"] > 0:
            t.lines_covered += 1
        else:
            uncovered.add(line["line_number"])
        branches = [b for b in line.get("branches", []) if not b.get("throw")]
        taken = sum(1 for b in branches if b["count"] > 0)
        t.branches += len(branches)
        t.branches_covered += taken
        if taken < len(branches) and line["count"] > 0:
            partial[line["line_number"]] = (taken, len(branches))
    return t, uncovered, partial


# MC/DC (certification/docs/README.md, "Structural coverage"): clang 19's llvm-cov export of the core tests' run.
# Kind of a branch region that is a condition of an MC/DC decision (llvm::coverage::CounterMappingRegion).
MCDC_BRANCH_REGION = 6
# A justification applies to an MC/DC region only when its reason starts with this, and to a statement or branch
# region only when it does not: a reason written for gcov's branch edges does not say why a condition cannot be
# shown to act alone, and each MC/DC gap gets a reason of its own.
MCDC_REASON_PREFIX = "MC/DC"


def core_path(root, filename, core_files):
    """llvm-cov's (absolute) file name -> the core file of scope.txt it is, or None."""
    name = pathlib.PurePosixPath(filename).as_posix()
    try:
        name = str(pathlib.Path(filename).resolve().relative_to(root.resolve()))
    except ValueError:
        pass
    for f in core_files:
        if name == f or name.endswith("/" + f):
            return f
    return None


def mcdc_decisions(root, mcdc_json, core_files):
    """The MC/DC decisions of the core files in llvm-cov's JSON export (llvm-cov export -format=text).

    Each file's mcdc_records are [line, col, end line, end col, expanded file id, kind, [covered per condition]];
    a condition is covered when llvm-cov found an independence pair for it (two executed test vectors that differ
    in that condition and the outcome, the others fixed or masked). A decision compiled more than once (a template
    or an inline function of a header, two test executables) is one decision of the source: a condition is covered
    when one of its copies shows it. Returns [{file, line, end_line, covered: [bool], conditions: [(line, col,
    end line, end col)] or None}] in source order."""
    data = json.loads(pathlib.Path(mcdc_json).read_text(encoding="utf-8"))
    found = {}
    for export in data.get("data", []):
        for entry in export.get("files", []):
            path = core_path(root, entry.get("filename", ""), core_files)
            if path is None:
                continue
            conditions = sorted(tuple(b[:4]) for b in entry.get("branches", [])
                                if len(b) >= 9 and b[8] == MCDC_BRANCH_REGION)
            for record in entry.get("mcdc_records", []):
                first, col, last, end_col, flags = record[0], record[1], record[2], record[3], record[-1]
                inside = sorted({c for c in conditions
                                 if (c[0], c[1]) >= (first, col) and (c[2], c[3]) <= (last, end_col)})
                d = found.setdefault((path, first, col, last, end_col),
                                     {"file": path, "line": first, "end_line": last, "covered": [False] * len(flags),
                                      "conditions": inside if len(inside) == len(flags) else None})
                d["covered"] = [a or bool(b) for a, b in zip(d["covered"], flags)]
    return [found[k] for k in sorted(found)]


def condition_text(source, where):
    """The source text of a condition from its region (1-based columns, end exclusive), on one line."""
    first, col, last, end_col = where
    lines = source[first - 1:last]
    if not lines:
        return ""
    if len(lines) == 1:
        return lines[0][col - 1:end_col - 1].strip()
    return " ".join([lines[0][col - 1:].strip()] + [x.strip() for x in lines[1:-1]] + [lines[-1][:end_col - 1].strip()])


def mcdc_summary(root, mcdc_json, core_files, justifications, unsupported_json=None):
    """The core's MC/DC: counts and a region of kind `mcdc` per decision with a condition not shown independent.

    unsupported_json: decisions clang did not instrument (its warning 'unsupported MC/DC boolean expression',
    collected from the build by make_package.py: [{file, line, reason}]); each is a region too, since nothing of
    it was measured."""
    decisions = mcdc_decisions(root, mcdc_json, core_files)
    sources = {}

    def source_of(path):
        if path not in sources:
            sources[path] = (root / path).read_text(encoding="utf-8").splitlines() if (root / path).is_file() else []
        return sources[path]

    out_regions, files = [], {}
    for d in decisions:
        source = source_of(d["file"])
        n, covered = len(d["covered"]), sum(d["covered"])
        f = files.setdefault(d["file"], {"decisions": 0, "conditions": 0, "conditions_covered": 0})
        f["decisions"] += 1
        f["conditions"] += n
        f["conditions_covered"] += covered
        if covered == n:
            continue
        missing = []
        for i, ok in enumerate(d["covered"]):
            if not ok:
                text = condition_text(source, d["conditions"][i]) if d["conditions"] else ""
                missing.append(f"C{i + 1} `{text}`" if text else f"C{i + 1}")
        text = source[d["line"] - 1:d["end_line"]]
        out_regions.append({
            "file": d["file"], "lines": f"{d['line']}-{d['end_line']}" if d["end_line"] > d["line"] else str(d["line"]),
            "kind": "mcdc", "condition": f"{', '.join(missing)} of {n} conditions not shown independent",
            "code": " ".join(x.strip() for x in text) if text else "",
            "justification": justify(justifications, d["file"], text, mcdc=True)})
    unsupported = []
    if unsupported_json and pathlib.Path(unsupported_json).is_file():
        for u in json.loads(pathlib.Path(unsupported_json).read_text(encoding="utf-8")):
            path = core_path(root, u["file"], core_files)
            if path is None:
                continue
            text = source_of(path)[u["line"] - 1:u["line"]]
            unsupported.append({"file": path, "line": u["line"], "reason": u.get("reason", "")})
            out_regions.append({"file": path, "lines": str(u["line"]), "kind": "mcdc",
                                "condition": f"decision not instrumented by clang ({u.get('reason', '')})",
                                "code": text[0].strip() if text else "",
                                "justification": justify(justifications, path, text, mcdc=True)})
    conditions = sum(f["conditions"] for f in files.values())
    covered = sum(f["conditions_covered"] for f in files.values())
    return {"decisions": len(decisions), "conditions": conditions, "conditions_covered": covered,
            "mcdc_coverage_pct": Tally.pct(covered, conditions), "per_file": dict(sorted(files.items())),
            "regions": out_regions, "unsupported_decisions": unsupported}


def summarize(root, gcovr_json, report, core_json=None, core_repeat_json=None, mcdc_json=None,
              mcdc_unsupported_json=None):
    """Reads gcovr's JSON; returns the coverage section of the trace (per component, airborne, core, regions).

    gcovr_json is the whole suite's run (the airborne figures). core_json, when given, is the core tests' run
    alone: the core's figures and regions come from it; core_repeat_json is the same tests' second run, and
    every line or branch on which the two disagree is listed in `core_repeat_differences`."""
    airborne, core_files = load_scope(root)
    justifications = load_justifications(root, report)
    data = json.loads(pathlib.Path(gcovr_json).read_text(encoding="utf-8"))
    core_entries = {}
    if core_json:
        core_data = json.loads(pathlib.Path(core_json).read_text(encoding="utf-8"))
        core_entries = {e["file"]: e for e in core_data.get("files", []) if e["file"] in core_files}
    differences = None
    if core_json and core_repeat_json:
        differences = signature_differences(coverage_signature(core_json, core_files),
                                            coverage_signature(core_repeat_json, core_files))
    per_component, per_file = {}, {}
    total, core = Tally(), Tally()
    core_regions = []
    for entry in data.get("files", []):
        path = entry["file"]
        if not any(path.startswith(p) for p in airborne):
            continue
        t, uncovered, partial = tally(entry)
        per_file[path] = t.as_dict()
        per_component.setdefault(component_of(path), Tally()).add(t)
        total.add(t)
        if path in core_files and core_json:
            t, uncovered, partial = tally(core_entries.get(path, {}))
        if path in core_files:
            core.add(t)
            source = (root / path).read_text(encoding="utf-8").splitlines() if (root / path).is_file() else []
            for first, last in regions(uncovered):
                text = source[first - 1:last]
                core_regions.append({"file": path, "lines": f"{first}-{last}" if last > first else str(first),
                                     "kind": "statements", "code": text[0].strip() if text else "",
                                     "justification": justify(justifications, path, text)})
            for n, (taken, count) in sorted(partial.items()):
                text = source[n - 1:n]
                core_regions.append({"file": path, "lines": str(n), "kind": f"branches {taken}/{count} taken",
                                     "code": text[0].strip() if text else "",
                                     "justification": justify(justifications, path, text)})
    mcdc = None
    if mcdc_json:
        mcdc = mcdc_summary(root, mcdc_json, core_files, justifications, mcdc_unsupported_json)
        core_regions += mcdc["regions"]
    missing_core = [f for f in core_files if f.endswith(".cpp") and
                    (f not in per_file or (core_json and f not in core_entries))]
    for f in missing_core:
        report.error(gcovr_json, f"core file {f} (certification/coverage/scope.txt) has no coverage data")
    return {
        "per_component": {k: v.as_dict() for k, v in sorted(per_component.items())},
        "per_file": dict(sorted(per_file.items())),
        "airborne": total.as_dict(),
        "core": core.as_dict(),
        "core_files": core_files,
        "core_measured_by": "core tests alone" if core_json else "whole suite",
        "core_repeat_differences": differences,
        "core_regions": core_regions,
        "core_mcdc": mcdc,
        "unused_justifications": [f"{j['where']}: {j['file']}: '{j['match']}'" for j in justifications
                                  if not j["used"]],
    }


def main(argv):
    """coverage_summary.py --compare A.json B.json [--all]: where two gcovr JSON runs disagree (the core's files,
    or every airborne file with --all); exit 1 when they do. How issue 22's varying regions were found."""
    import argparse
    import sys

    parser = argparse.ArgumentParser(description=main.__doc__)
    parser.add_argument("--root", type=pathlib.Path, default=pathlib.Path(__file__).resolve().parents[2])
    parser.add_argument("--compare", type=pathlib.Path, nargs=2, required=True, metavar=("A", "B"))
    parser.add_argument("--all", action="store_true", help="every airborne file, not only the core's")
    args = parser.parse_args(argv)
    airborne, core_files = load_scope(args.root)
    files = set(core_files)
    if args.all:
        names = {e["file"] for f in args.compare for e in json.loads(f.read_text(encoding="utf-8"))["files"]}
        files = {n for n in names if any(n.startswith(p) for p in airborne)}
    differences = signature_differences(*(coverage_signature(f, files) for f in args.compare))
    for d in differences:
        print(d)
    print(f"{len(differences)} difference(s) over {len(files)} file(s)", file=sys.stderr)
    return 1 if differences else 0


if __name__ == "__main__":
    import sys

    sys.exit(main(sys.argv[1:]))
