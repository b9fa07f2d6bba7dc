#!/usr/bin/env python3
"""A tag claims no more than its test asserts (issue 20 item 2): which tests name a requirement whose bound they
never mention.

For every test (TEST, TEST_F, ... of tests/**/*.cpp, as check_requirements.py finds them) and every requirement its
RSMS_VERIFIES names (not RSMS_VERIFIES_INTERFACE_ONLY), each bound of the requirement's text, a number with a unit
(deg, ms, us, px, mm, %, Hz), is looked for among the numeric literals of the test's source file (helpers
included: 0.1, 0.10 and 1e-1 are the same number).

  - A CANDIDATE is a bound whose number the file never holds. It is listed for review, not failed: a test can check
    a bound through a named constant, a campaign or a tool's verdict, which text alone cannot tell.
  - A LOOSER BOUND fails (exit 1), by one rule: the requirement bounds an angle error ("at most B deg", "within B
    deg", "better than B deg", "more than B deg"), the test file never holds B, and the file asserts a larger
    literal tolerance L > B, as the last argument of EXPECT_NEAR/ASSERT_NEAR or of EXPECT_LE/EXPECT_LT/ASSERT_LE/
    ASSERT_LT. That is the tag of a test of < L deg claiming a B deg requirement.

Usage: check_tag_claims.py [--root DIR] [--quiet]   (prints the candidates unless --quiet, then the failures)
"""

import argparse
import pathlib
import re
import sys

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import check_requirements  # noqa: E402

UNITS = ("deg", "ms", "us", "px", "mm", "%", "Hz")
BOUND = re.compile(r"(?<![\w.-])(\d+(?:\.\d+)?(?:e-?\d+)?)\s*(deg|ms|us|px|mm|%|Hz)(?!\w)")
ANGLE_BOUND = re.compile(r"(?:at most|within|better than|more than)\s+(\d+(?:\.\d+)?)\s*deg\b")
NUMBER = re.compile(r"(?<![\w.])(\d+\.\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?|\d+(?:[eE][-+]?\d+)?)(?![\w.])")
TOLERANCE = re.compile(r"\b(?:EXPECT|ASSERT)_(?:NEAR|LE|LT)\s*\((?:[^;]*?),\s*(\d+(?:\.\d*)?(?:[eE][-+]?\d+)?)\s*\)")


def numbers_in(text):
    """Every numeric literal of a source as a float (strings and comments included: a bound written in a message
    or a comment beside the check is the test saying what it checks)."""
    out = set()
    for m in NUMBER.finditer(text):
        try:
            out.add(float(m.group(1)))
        except ValueError:
            pass
    return out


def check(root):
    """Returns (candidates, failures): lists of strings, each naming the test, the requirement and the bound."""
    report = check_requirements.Report()
    requirements = check_requirements.load_requirements(root / "certification" / "requirements", report)
    tests = check_requirements.scan_test_sources(root / "tests", requirements, report)
    files = {}
    candidates, failures = [], []
    for key, test in sorted(tests.items()):
        path, name = key.rsplit(":", 1)
        if path not in files:
            text = pathlib.Path(path).read_text(encoding="utf-8")
            files[path] = (numbers_in(text), [float(t) for t in TOLERANCE.findall(text)])
        numbers, tolerances = files[path]
        shown = pathlib.Path(path).relative_to(root) if pathlib.Path(path).is_relative_to(root) else path
        for rid in test["ids"]:
            if rid in test["interface_only"] or rid not in requirements:
                continue
            text = requirements[rid]["text"]
            for value, unit in dict.fromkeys(BOUND.findall(text)):
                if float(value) not in numbers:
                    candidates.append(f"{shown}: {name} names {rid} ({value} {unit}), which the file never mentions")
            for value in dict.fromkeys(ANGLE_BOUND.findall(text)):
                bound = float(value)
                looser = sorted({t for t in tolerances if t > bound})
                if bound not in numbers and looser:
                    failures.append(f"{shown}: {name} names {rid} (at most {value} deg) but asserts only "
                                    f"{', '.join(f'{t:g}' for t in looser)} and never {value}")
    return candidates, failures


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--root", type=pathlib.Path, default=HERE.parents[1])
    parser.add_argument("--quiet", action="store_true", help="print only the failures and the summary line")
    args = parser.parse_args(argv)
    candidates, failures = check(args.root.resolve())
    if not args.quiet:
        for c in candidates:
            print(f"candidate: {c}")
    for f in failures:
        print(f"looser bound: {f}")
    print(f"tag claims: {len(candidates)} candidate(s) to review, {len(failures)} looser bound(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
