#!/usr/bin/env python3
"""Checks that every measured figure the evidence quotes comes from a results file (issue 20 item 3).

Why: the review records, the docs and the requirement rationales quote measurements (microseconds per image,
frames per second, the peak memory of a run). Typed by hand they drift from what was measured: records.csv
said 19.4 us per image where the benchmark gave 10.6 us, and a record named a commit (cee829c) that is not in
the history, so nobody could say what had been measured. Here a figure is generated, never typed: it is
copied from a results file of a named run, and it carries a reference to that file that a machine resolves.

Results files: certification/results/<run id>.json, one per named run, written by bench/summarize.py (or by
hand only around generated numbers, never the numbers). Each holds
  "run":     {"id": the file's name without .json, "what": what ran, "command": the command(s) (text or list),
              "commit": the full git revision it ran at, "tree_modified": bool, "date": ISO 8601};
  "figures": {key: {"value": number, "unit": text} or number}  (bench/summarize.py: "figures" of results.json);
and anything else the writer keeps (bench/summarize.py's results.json keeps its own keys beside these).

A reference is written right after the figure it sources, in any text file checked:
    10.6 us [bench-2026-12-22#rsms_blob_extraction_bench/BM_Ours_Extract.median_us]
i.e. NUMBER [UNIT TEXT] [RUN#KEY] (a line break may fall between them). The checker resolves RUN to certification/results/RUN.json and KEY to its
"figures"; the quoted number must equal the source at the precision quoted (10.6 matches 10.62; 288,000
matches 287,700: an integer's trailing zeros are not significant), and when the figure has a unit the text
between the number and the reference must start with it (so "10.6 ms [..._us]" fails).

What it checks, and fails (exit 1) on:
  * a results file that is malformed, whose "run.id" is not its file name, or whose commit is not a commit
    of the history (`git cat-file -e COMMIT^{commit}`). Without git or without the history the commits
    cannot be checked: said, and a failure only with --complete (the package), as a test run may be a copy of
    the sources without .git;
  * a reference, in any *.md of the tree, a requirements CSV or records.csv, that names no results file or no
    key, that follows no number, or whose number or unit differs from its source;
  * a number in a review record's summary (certification/reviews/records.csv) with no reference. Not a
    measurement, so exempt: a number that is part of a word (an ID such as LLR-CAM-007, a commit such as
    e9ac256 or any run of 7 to 40 hex digits, a name such as SCHED_FIFO or C++20), an ISO date (2026-12-19),
    and anything written in backticks (`<= 50 us`, `N = 7`, `--benchmark_repetitions=5`): the one mark for a
    bound, a setting, a count that is not measured, a command. A number glued to a unit (600s) is a number.
  * certification/results/unsourced.csv (id,reason): records whose figures have no results file yet (a run
    whose output was not kept). Their unreferenced numbers are listed as unsourced: a warning in a test run,
    a failure with --complete. An entry for a record without such a number, or for no record, fails: the
    list can only shrink.

Usage: check_figures.py [--root DIR] [--complete] [--quiet]
"""

import argparse
import csv
import json
import math
import pathlib
import re
import subprocess
import sys

RESULTS_DIR = pathlib.Path("certification/results")
RECORDS = pathlib.Path("certification/reviews/records.csv")
UNSOURCED = RESULTS_DIR / "unsourced.csv"
RUN_FIELDS = ("id", "what", "command", "commit", "date")
RUN_ID = re.compile(r"^[a-z0-9][a-z0-9_.-]*$")
COMMIT = re.compile(r"^[0-9a-f]{7,40}$")
# NUMBER, then up to 40 characters of unit text without a digit or a bracket, then [RUN#KEY].
REFERENCE = re.compile(r"\[(?P<run>[a-z0-9][a-z0-9_.-]*)#(?P<key>[^\]\s]+)\]")
# A sign counts only where it cannot be a range's dash (138,000-188,000: the reference sources 188,000).
NUMBER = r"(?:(?<![\w.,)])[-+])?(?<![\d.])\d+(?:,\d{3})*(?:\.\d+)?"
FIGURE_BEFORE = re.compile(r"(?P<num>" + NUMBER + r")(?P<between>[^\d\[\]`]{0,40}?)\s*$")
# Exempt from the summary rule: backtick spans, ISO dates, words with a letter or underscore in them (IDs,
# names, commits starting with a letter), runs of 7-40 hex digits (commits); a number glued to a unit is
# still a number.
BACKTICKS = re.compile(r"`[^`]*`")
DATE = re.compile(r"\b\d{4}-\d{2}-\d{2}(?:T[\d:]+Z?)?\b")
HEX_COMMIT = re.compile(r"(?<![\w-])[0-9a-f]{7,40}(?![\w-])")
GLUED_UNIT = re.compile(r"(?<![\w.-])\d+(?:\.\d+)?(?:ns|us|ms|s|min|h|kB|MB|GB|KiB|MiB|Hz|kHz|x|k|M)(?![\w])")
WORD = re.compile(r"[\w+-]*[A-Za-z_][\w+-]*")
BARE_NUMBER = re.compile(r"\d+(?:,\d{3})*(?:\.\d+)?")
SKIP_DIRS = {".git", "node_modules", "__pycache__"}


class Report:
    """Errors (fail), unsourced figures (fail with --complete) and notes, each with its file and line."""

    def __init__(self, complete):
        self.complete = complete
        self.errors = []
        self.unsourced = []
        self.notes = []

    def error(self, where, message):
        self.errors.append(f"{where}: {message}")

    def unsourced_figure(self, where, message):
        (self.errors if self.complete else self.unsourced).append(f"{where}: {message}")

    def note(self, message):
        self.notes.append(message)


def figure_of(entry):
    """(value, unit) of a figures entry: a number, or {"value": number, "unit": text}."""
    if isinstance(entry, dict):
        value, unit = entry.get("value"), entry.get("unit") or ""
    else:
        value, unit = entry, ""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        return None, unit
    return float(value), str(unit)


def git_state(root):
    """'ok' when root is a git work tree with its history, else why the commits cannot be checked."""
    try:
        out = subprocess.run(["git", "-C", str(root), "rev-parse", "--is-inside-work-tree"], capture_output=True,
                             text=True, check=False)
    except OSError as e:
        return f"git is not available ({e})"
    if out.returncode != 0 or out.stdout.strip() != "true":
        return f"{root} is not a git work tree"
    shallow = subprocess.run(["git", "-C", str(root), "rev-parse", "--is-shallow-repository"], capture_output=True,
                             text=True, check=False)
    if shallow.stdout.strip() == "true":
        return f"{root} is a shallow clone: its history is incomplete"
    return "ok"


def commit_exists(root, commit):
    return subprocess.run(["git", "-C", str(root), "cat-file", "-e", f"{commit}^{{commit}}"], capture_output=True,
                          check=False).returncode == 0


def load_results(root, report):
    """{run id: figures} of certification/results/*.json; reports malformed files and unknown commits."""
    runs = {}
    folder = root / RESULTS_DIR
    files = sorted(folder.glob("*.json")) if folder.is_dir() else []
    state = git_state(root) if files else "ok"
    if state != "ok":
        message = f"the commits of the results files are not checked: {state}"
        if report.complete:
            report.error(RESULTS_DIR, message)
        else:
            report.note(message)
    for path in files:
        where = path.relative_to(root)
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
            report.error(where, f"not a JSON file: {e}")
            continue
        run = data.get("run") if isinstance(data, dict) else None
        if not isinstance(run, dict):
            report.error(where, "no \"run\" object (id, what, command, commit, date)")
            continue
        missing = [f for f in RUN_FIELDS if not run.get(f)]
        if missing:
            report.error(where, f"\"run\" lacks {', '.join(missing)}")
        rid = str(run.get("id", ""))
        if rid != path.stem or not RUN_ID.match(rid):
            report.error(where, f"run id '{rid}' must be the file's name '{path.stem}' (lower case, digits, - _ .)")
        commit = str(run.get("commit", ""))
        if commit and not COMMIT.match(commit):
            report.error(where, f"commit '{commit}' is not a git revision (7-40 lower-case hex digits)")
        elif commit and state == "ok" and not commit_exists(root, commit):
            report.error(where, f"commit {commit} is not in the history: what ran cannot be shown")
        figures = data.get("figures")
        if not isinstance(figures, dict) or not figures:
            report.error(where, "no \"figures\" object of key -> {value, unit}")
            figures = {}
        for key, entry in figures.items():
            if figure_of(entry)[0] is None:
                report.error(where, f"figure '{key}' has no finite number")
        runs[path.stem] = figures
    return runs


def decimals_and_tolerance(text):
    """How exactly a quoted number was written: the half-unit of its last significant digit."""
    digits = text.lstrip("+-").replace(",", "")
    if "." in digits:
        return 0.5 * 10 ** -len(digits.split(".")[1])
    stripped = digits.rstrip("0")
    zeros = len(digits) - len(stripped) if stripped else 0
    return 0.5 * 10 ** zeros


def check_reference(match, text, where, runs, report):
    """One [RUN#KEY]: it resolves, follows a number, and the number and unit agree with the source."""
    run, key = match.group("run"), match.group("key")
    label = f"[{run}#{key}]"
    if run not in runs:
        report.error(where, f"{label}: no results file {RESULTS_DIR / (run + '.json')}")
        return
    if key not in runs[run]:
        report.error(where, f"{label}: {run}.json has no figure '{key}'")
        return
    value, unit = figure_of(runs[run][key])
    line_start = text.rfind("\n", 0, max(text.rfind("\n", 0, match.start()), 0)) + 1  # this line and the one before
    before = FIGURE_BEFORE.search(text[line_start:match.start()])
    if not before:
        report.error(where, f"{label}: no number right before the reference (NUMBER [unit] [RUN#KEY])")
        return
    quoted = before.group("num")
    between = before.group("between").strip()
    if unit and not re.match(re.escape(unit) + r"(?![A-Za-z])", between):
        report.error(where, f"{quoted} {between} {label}: the source's unit is '{unit}'")
    q = float(quoted.replace(",", ""))
    if value is not None and abs(q - value) > decimals_and_tolerance(quoted) * (1 + 1e-9):
        report.error(where, f"{quoted} {between} {label}: the source says {value:g} {unit}".rstrip())


def line_of(text, pos):
    return text.count("\n", 0, pos) + 1


def check_file_references(root, path, runs, report, text=None, where=None):
    text = path.read_text(encoding="utf-8") if text is None else text
    for m in REFERENCE.finditer(text):
        check_reference(m, text, where or f"{path.relative_to(root)}:{line_of(text, m.start())}", runs, report)


def unreferenced_numbers(summary):
    """The numbers of a summary that are neither sourced by a reference nor exempt (see the module's doc)."""
    text = summary
    for m in REFERENCE.finditer(summary):
        # The number sourced by this reference, and the reference itself, are done with.
        line_start = text.rfind("\n", 0, max(text.rfind("\n", 0, m.start()), 0)) + 1
        before = FIGURE_BEFORE.search(text[line_start:m.start()])
        start = line_start + before.start("num") if before else m.start()
        text = text[:start] + " " * (m.end() - start) + text[m.end():]
    found = [m.group(0) for m in GLUED_UNIT.finditer(text)]
    text = GLUED_UNIT.sub(" ", text)
    for pattern in (BACKTICKS, DATE, HEX_COMMIT, WORD):
        text = pattern.sub(" ", text)
    return found + BARE_NUMBER.findall(text)


def read_csv(root, path, columns, report):
    """Rows of a CSV with the given header, each with its 'where' (file:line)."""
    rows = []
    shown = path.relative_to(root)
    with path.open(encoding="utf-8", newline="") as f:
        reader = csv.DictReader(f)
        if reader.fieldnames != columns:
            report.error(shown, f"header must be {','.join(columns)}")
            return rows
        for row in reader:
            row["where"] = f"{shown}:{reader.line_num}"
            rows.append(row)
    return rows


def check_records(root, runs, report):
    """The summaries of certification/reviews/records.csv: each number sourced or exempt."""
    path, listed_path = root / RECORDS, root / UNSOURCED
    if not path.is_file():
        return
    listed = {}
    if listed_path.is_file():
        for row in read_csv(root, listed_path, ["id", "reason"], report):
            if not row["reason"].strip():
                report.error(row["where"], f"{row['id']}: an unsourced record needs its reason")
            listed[row["id"]] = row
    seen = set()
    for row in read_csv(root, path, ["id", "record", "outcome", "summary"], report):
        rid, summary = row["id"], row["summary"] or ""
        check_file_references(root, path, runs, report, text=summary, where=f"{row['where']} ({rid})")
        numbers = unreferenced_numbers(summary)
        if rid in listed:
            seen.add(rid)
            if not numbers:
                report.error(listed[rid]["where"], f"{rid} is listed as unsourced but every figure of its "
                                                   "summary has a reference: remove the entry")
            else:
                report.unsourced_figure(f"{row['where']} ({rid})", f"unsourced figures {', '.join(numbers)} "
                                                                   f"({UNSOURCED}: {listed[rid]['reason']})")
        elif numbers:
            report.error(f"{row['where']} ({rid})",
                         f"figures without a reference: {', '.join(numbers)} (NUMBER [unit] [RUN#KEY]; "
                         "`...` for a number that is not a measurement)")
    for rid, row in listed.items():
        if rid not in seen:
            report.error(row["where"], f"{rid} is listed as unsourced but has no record in {RECORDS}")


def text_files(root):
    """The files whose references are checked: every *.md of the tree and the requirements data."""
    for path in sorted(root.rglob("*.md")):
        rel = path.relative_to(root).parts
        if any(p in SKIP_DIRS or p.startswith("build") for p in rel[:-1]):
            continue
        yield path
    yield from sorted((root / "certification" / "requirements").glob("*.csv"))


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", type=pathlib.Path, default=pathlib.Path(__file__).resolve().parents[2])
    ap.add_argument("--complete", action="store_true",
                    help="the package: unsourced figures and unchecked commits fail too")
    ap.add_argument("--quiet", action="store_true", help="print the errors only")
    args = ap.parse_args(argv)
    root = args.root.resolve()
    report = Report(args.complete)
    runs = load_results(root, report)
    for path in text_files(root):
        try:
            check_file_references(root, path, runs, report)
        except (OSError, UnicodeDecodeError) as e:
            report.error(path.relative_to(root), f"unreadable: {e}")
    check_records(root, runs, report)
    for n in [] if args.quiet else report.notes:
        print(f"check_figures: note: {n}")
    for u in [] if args.quiet else report.unsourced:
        print(f"check_figures: unsourced: {u}")
    for e in report.errors:
        print(f"check_figures: error: {e}", file=sys.stderr)
    if not args.quiet or report.errors:
        figures = sum(len(f) for f in runs.values())
        print(f"check_figures: {len(runs)} results file(s), {figures} figure(s); {len(report.errors)} error(s), "
              f"{len(report.unsourced)} unsourced figure list(s){' (--complete)' if args.complete else ''}")
    return 1 if report.errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
