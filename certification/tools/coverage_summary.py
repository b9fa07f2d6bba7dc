"""Structural coverage of the airborne code from gcovr's JSON (gcovr --json), per component and for the core.

Scope (certification/coverage/scope.txt): which source folders are airborne, and which files are the core.
Justifications (certification/coverage/justifications.csv, file,match,reason): an uncovered region of the
core is justified when a justification of its file has `match` in one of the region's source lines (the first
such row wins, so a specific row goes before a general one); matching by text rather than by line number keeps a justification attached to its code when lines move, and drops it
(the region shows up as unjustified again) when the code it names changes.
"""

import json
import pathlib

import check_requirements


def load_scope(root):
    """Returns (airborne prefixes, core files) from certification/coverage/scope.txt.

    Lines: `airborne PREFIX` or `core FILE`; # starts a comment."""
    airborne, core = [], []
    for line in (root / "certification" / "coverage" / "scope.txt").read_text(encoding="utf-8").splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        kind, _, path = line.partition(" ")
        (airborne if kind == "airborne" else core).append(path.strip())
    return airborne, core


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


def summarize(root, gcovr_json, report):
    """Reads gcovr's JSON; returns the coverage section of the trace (per component, airborne, core, regions)."""
    airborne, core_files = load_scope(root)
    justifications = load_justifications(root, report)
    data = json.loads(pathlib.Path(gcovr_json).read_text(encoding="utf-8"))
    per_component, per_file = {}, {}
    total, core = Tally(), Tally()
    core_regions = []
    for entry in data.get("files", []):
        path = entry["file"]
        if not any(path.startswith(p) for p in airborne):
            continue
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
        per_file[path] = t.as_dict()
        per_component.setdefault(component_of(path), Tally()).add(t)
        total.add(t)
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
    missing_core = [f for f in core_files if f.endswith(".cpp") and f not in per_file]
    for f in missing_core:
        report.error(gcovr_json, f"core file {f} (certification/coverage/scope.txt) has no coverage data")
    return {
        "per_component": {k: v.as_dict() for k, v in sorted(per_component.items())},
        "per_file": dict(sorted(per_file.items())),
        "airborne": total.as_dict(),
        "core": core.as_dict(),
        "core_files": core_files,
        "core_regions": core_regions,
        "unused_justifications": [f"{j['where']}: {j['file']}: '{j['match']}'" for j in justifications
                                  if not j["used"]],
    }
