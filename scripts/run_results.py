#!/usr/bin/env python3
"""Writes the results file of one scripts/run-tests.sh run (issue 20 item 3: figures come from a named run).

Why: the build records (LLR-BLD-*) quote what a CI run measured: how many tests passed under ASan+UBSan, how
long each phase took, how many inputs each fuzzer ran. Their logs were not kept, so nobody could check them. The
test command now writes this file at the end of every run; a run worth quoting is copied to
certification/results/<run id>.json and quoted there by reference (certification/tools/check_figures.py).

Inputs, all written by run-tests.sh during the run:
  --phase NAME RESULT SECONDS   one per phase that ran (RESULT passed or FAILED)
  --ctest NAME FILE             the CTest output of a phase's suite ("100% tests passed, 0 tests failed out of 443")
  --fuzz FILE                   fuzz/run's output (its table: target runs runs/s cov edges cov% corpus result)
Figures (check_figures.py's "figures"): <phase>.seconds, <phase>.passed (1 or 0), total.seconds;
<name>.tests, <name>.tests_failed, <name>.tests_passed, <name>.not_run (skipped: NOT RUN, never a pass);
fuzz.<target>.runs, fuzz.<target>.runs_per_s, fuzz.<target>.cov_percent, fuzz.<target>.finding (1 or 0),
fuzz.targets, fuzz.findings.
A phase whose output cannot be read is said on stderr and leaves its figures out: a figure is never made up.

Usage: run_results.py --out FILE [--id RUN_ID] [--total SECONDS] [--phase ...] [--ctest ...] [--fuzz FILE]
"""

import argparse
import datetime
import json
import pathlib
import re
import subprocess
import sys

CTEST_SUMMARY = re.compile(r"^(\d+)% tests passed, (\d+) tests? failed out of (\d+)", re.M)
CTEST_NOT_RUN = re.compile(r"^\s*\d+ - \S+ \((?:Skipped|Disabled|Not Run)\)", re.M)  # "The following tests did not run:"
FUZZ_ROW = re.compile(r"^(\w+)\s+(\d+)\s+(\d+)\s+\d+\s+\d+\s+([\d.]+)\s+\d+\s+(ok|FINDING)\s*$", re.M)


def git(root, *args):
    return subprocess.run(["git", *args], cwd=root, capture_output=True, text=True, check=False).stdout.strip()


def ctest_figures(name, text):
    """A suite's counts from its CTest output; {} when the summary line is missing (the run did not finish)."""
    m = None
    for m in CTEST_SUMMARY.finditer(text):
        pass
    if m is None:
        return {}
    failed, total = int(m[2]), int(m[3])
    not_run = len(CTEST_NOT_RUN.findall(text))
    return {f"{name}.tests": total, f"{name}.tests_failed": failed, f"{name}.tests_passed": total - failed - not_run,
            f"{name}.not_run": not_run}


def fuzz_figures(text):
    """Each fuzzer's row of fuzz/run's table; {} when there is none."""
    rows = FUZZ_ROW.findall(text)
    figures = {}
    for target, runs, rate, cov, result in rows:
        figures[f"fuzz.{target}.runs"] = int(runs)
        figures[f"fuzz.{target}.runs_per_s"] = int(rate)
        figures[f"fuzz.{target}.cov_percent"] = float(cov)
        figures[f"fuzz.{target}.finding"] = int(result == "FINDING")
    if rows:
        figures["fuzz.targets"] = len(rows)
        figures["fuzz.findings"] = sum(r[4] == "FINDING" for r in rows)
    return figures


def figures_of(path, parse, what, whose):
    """parse(text of path), or {} said on stderr when the file cannot be read or holds no `what`."""
    try:
        found = parse(pathlib.Path(path).read_text(encoding="utf-8", errors="replace"))
    except OSError as e:
        print(f"run_results: {path}: {e.strerror}: no figures for {whose}", file=sys.stderr)
        return {}
    if not found:
        print(f"run_results: {path}: no {what}: no figures for {whose}", file=sys.stderr)
    return found


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, required=True)
    parser.add_argument("--id", help="the run's id (default: run-tests-<date>-<short commit>)")
    parser.add_argument("--root", type=pathlib.Path, default=pathlib.Path(__file__).resolve().parent.parent)
    parser.add_argument("--command", default="scripts/run-tests.sh")
    parser.add_argument("--total", type=int)
    parser.add_argument("--phase", nargs=3, action="append", default=[], metavar=("NAME", "RESULT", "SECONDS"))
    parser.add_argument("--ctest", nargs=2, action="append", default=[], metavar=("NAME", "FILE"))
    parser.add_argument("--fuzz", type=pathlib.Path)
    args = parser.parse_args(argv)

    commit = git(args.root, "rev-parse", "HEAD")
    modified = bool(git(args.root, "status", "--porcelain", "--untracked-files=no"))
    now = datetime.datetime.now(datetime.timezone.utc)
    run_id = args.id or f"run-tests-{now:%Y-%m-%d}-{commit[:7] or 'nogit'}"
    figures = {}
    for name, result, seconds in args.phase:
        figures[f"{name}.seconds"] = {"value": int(seconds), "unit": "s"}
        figures[f"{name}.passed"] = int(result == "passed")
    if args.total is not None:
        figures["total.seconds"] = {"value": args.total, "unit": "s"}
    for name, path in args.ctest:
        figures.update(figures_of(path, lambda text, name=name: ctest_figures(name, text), "CTest summary line", name))
    if args.fuzz:
        figures.update(figures_of(args.fuzz, fuzz_figures, "fuzz/run table", "the fuzzers"))
    results = {"run": {"id": run_id, "what": "the README's test command (" + ", ".join(p[0] for p in args.phase) + ")",
                       "command": args.command, "commit": commit, "tree_modified": modified,
                       "date": now.isoformat(timespec="seconds")},
               "figures": figures}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(results, indent=2) + "\n", encoding="utf-8")
    print(f"run-tests: results of this run in {args.out} (run id {run_id}; to quote it, copy it to "
          f"certification/results/{run_id}.json)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
