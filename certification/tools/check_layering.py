#!/usr/bin/env python3
"""The layering rule, checked by machine (ARCHITECTURE §3): airborne code never includes ground code, and every
include points down.

Airborne folders: components/, platform/, health/, idl/, flight/ (what flies, what the certification authority
reviews). Ground folders: tools/, simulation/, bench/, tests/, fuzz/ (the command line, the virtual rig,
benchmarks, tests). A rule that is only a comment drifts: this check fails on every `#include` of a ground header
in an airborne source, naming the file, the line and the header. The CMake side of the first rule (no airborne
target links a ground target) is checked when the project is configured (cmake/RsmsLayering.cmake).

Arrows point down only (ARCHITECTURE §3: tools -> simulation -> components/health -> platform -> idl, with the
flight computer's composition, flight/, above components and health): a source includes headers of its own layer
or a lower one (LAYER_OF). Components and health share a layer (health reads the acquisition's wire types through
components/acquisition). A platform header that includes a component is what this catches: the platform would
no longer be reusable below the components, and the layers would form a circle through the link lines.

Usage: check_layering.py [--root DIR]; exit 1 on any violation, each printed as file:line: message.
"""

import argparse
import pathlib
import re
import sys

AIRBORNE = ("components", "platform", "health", "idl", "flight")
GROUND = ("tools", "simulation", "bench", "tests", "fuzz")
SOURCE_SUFFIXES = {".c", ".cc", ".cpp", ".cxx", ".h", ".hh", ".hpp", ".hxx", ".ipp", ".inl", ".idl"}
# Both spellings: "tools/x.hpp" and <tools/x.hpp> (the repository root is on the include path either way).
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')


# The layer of each folder, lowest first; bench/, tests/ and fuzz/ sit on top and may include anything.
LAYER_OF = {"idl": 0, "platform": 1, "components": 2, "health": 2, "flight": 3, "simulation": 4, "tools": 5,
            "bench": 6, "tests": 6, "fuzz": 6}


def top_folder(header):
    """The first folder an include names (repository-relative, maybe with ./ or ../), or None."""
    parts = [p for p in pathlib.PurePosixPath(header).parts if p not in (".", "..")]
    return parts[0] if parts else None


def upward_include(folder, header):
    """True when a source of `folder` includes a header of a higher layer."""
    target = top_folder(header)
    return target in LAYER_OF and LAYER_OF[target] > LAYER_OF[folder]


def ground_include(header):
    """True when an include names a header of a ground folder (repository-relative, maybe with ./ or ../)."""
    parts = [p for p in pathlib.PurePosixPath(header).parts if p not in (".", "..")]
    return bool(parts) and parts[0] in GROUND


def violations(root):
    """[(path relative to root, line number, header, message)] of every ground include in airborne code and every
    include that points up."""
    out = []
    for folder in LAYER_OF:
        for path in sorted((root / folder).rglob("*")):
            if path.suffix not in SOURCE_SUFFIXES or not path.is_file():
                continue
            for number, line in enumerate(path.read_text(encoding="utf-8", errors="replace").splitlines(), 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                header = m.group(1)
                where = path.relative_to(root).as_posix()
                if folder in AIRBORNE and ground_include(header):
                    out.append((where, number, header,
                                f"airborne code includes ground header {header} (ARCHITECTURE §3: "
                                f"{', '.join(AIRBORNE)} never include {', '.join(GROUND)})"))
                elif upward_include(folder, header):
                    out.append((where, number, header,
                                f"{folder}/ includes {header} of a higher layer (ARCHITECTURE §3: arrows point "
                                f"down only: {' -> '.join(layers_top_down())})"))
    return out


def layers_top_down():
    """The layers as the message names them: 'tools -> simulation -> flight -> components/health -> ...'."""
    by_layer = {}
    for folder, layer in LAYER_OF.items():
        if layer < LAYER_OF["bench"]:
            by_layer.setdefault(layer, []).append(folder)
    return ["/".join(by_layer[layer]) for layer in sorted(by_layer, reverse=True)]


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--root", type=pathlib.Path, default=pathlib.Path(__file__).resolve().parents[2])
    args = parser.parse_args(argv)
    found = violations(args.root.resolve())
    for path, number, _, message in found:
        print(f"{path}:{number}: {message}")
    print(f"layering: {len(found)} violation(s) in {', '.join(LAYER_OF)}", file=sys.stderr)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
