#!/usr/bin/env python3
"""The layering rule, checked by machine (ARCHITECTURE §3): airborne code never includes ground code.

Airborne folders: components/, platform/, health/, idl/ (what flies, what the certification authority reviews).
Ground folders: tools/, simulation/, bench/, tests/, fuzz/ (the command line, the virtual rig, benchmarks,
tests). A rule that is only a comment drifts: this check fails on the first `#include` of a ground header in an
airborne source, naming the file, the line and the header. The CMake side of the rule (no airborne target links a
ground target) is checked when the project is configured (cmake/RsmsLayering.cmake).

Usage: check_layering.py [--root DIR]; exit 1 on any violation, each printed as file:line: message.
"""

import argparse
import pathlib
import re
import sys

AIRBORNE = ("components", "platform", "health", "idl")
GROUND = ("tools", "simulation", "bench", "tests", "fuzz")
SOURCE_SUFFIXES = {".c", ".cc", ".cpp", ".cxx", ".h", ".hh", ".hpp", ".hxx", ".ipp", ".inl", ".idl"}
# Both spellings: "tools/x.hpp" and <tools/x.hpp> (the repository root is on the include path either way).
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')


def ground_include(header):
    """True when an include names a header of a ground folder (repository-relative, maybe with ./ or ../)."""
    parts = [p for p in pathlib.PurePosixPath(header).parts if p not in (".", "..")]
    return bool(parts) and parts[0] in GROUND


def violations(root):
    """[(path relative to root, line number, header)] of every ground include in airborne code."""
    out = []
    for folder in AIRBORNE:
        for path in sorted((root / folder).rglob("*")):
            if path.suffix not in SOURCE_SUFFIXES or not path.is_file():
                continue
            for number, line in enumerate(path.read_text(encoding="utf-8", errors="replace").splitlines(), 1):
                m = INCLUDE.match(line)
                if m and ground_include(m.group(1)):
                    out.append((path.relative_to(root).as_posix(), number, m.group(1)))
    return out


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--root", type=pathlib.Path, default=pathlib.Path(__file__).resolve().parents[2])
    args = parser.parse_args(argv)
    found = violations(args.root.resolve())
    for path, number, header in found:
        print(f"{path}:{number}: airborne code includes ground header {header} (ARCHITECTURE §3: "
              f"{', '.join(AIRBORNE)} never include {', '.join(GROUND)})")
    print(f"layering: {len(found)} violation(s) in {', '.join(AIRBORNE)}", file=sys.stderr)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
