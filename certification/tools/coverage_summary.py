"""Structural coverage of the airborne code from gcovr's JSON (gcovr --json), per component and for the core.

Scope (certification/coverage/scope.txt): which source folders are airborne, and which files are the core.
The core is measured by its own deterministic tests (scope.txt's `core-tests`, run alone on cleared counters),
not by the whole suite: what the integration tests happen to reach depends on timing and load, and the package's
verdict must not (issue 22). The core tests run twice; any line or branch on which the two runs disagree is a gap.
Justifications (certification/coverage/justifications.csv, file,match,reason): an uncovered region of the
core is justified when a justification of its file has `match` in one of the region's source lines (the first
such row wins, so a specific row goes before a general one); matching by text rather than by line number keeps a justification attached to its code when lines move, and drops it
(the region shows up as unjustified again) when the code it names changes.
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


def justify(justifications, path, text):
    """The reason of the first justification of `path` whose match is in one of the `text` lines, or None."""
    for j in justifications:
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


def summarize(root, gcovr_json, report, core_json=None, core_repeat_json=None):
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
