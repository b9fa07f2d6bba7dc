#!/usr/bin/env python3
"""Regenerates the whole certification package from a configured build (the CMake target `certification`).

Steps, each timed (the times go into build/certification/package-steps.json and the report's log):
  1. configure and build an instrumented build (-DRSMS_COVERAGE=ON) in --coverage-build (build/coverage);
  2. the core's coverage: clear the counters, run the core tests alone (scope.txt's core-tests), gcovr; twice,
     so that the trace tool can show both runs agree (the core's coverage must not depend on the run: issue 22);
     then MC/DC of the core with clang 19 (-DRSMS_MCDC=ON) in --mcdc-build (build/mcdc): the core tests alone,
     llvm-profdata-19 and llvm-cov-19 export into build/certification/coverage/mcdc.json (when clang-19 or
     llvm-cov-19 is missing the trace tool reports MC/DC as not measured: a gap);
  3. clear the counters again and run its whole test suite (ctest, with the suite's own requirement checks);
  4. gcovr over the airborne code: JSON for the trace tool, HTML for reading (build/certification/coverage/);
  5. the accuracy campaigns with the configured build's rsms: centroids A, B, C (and C with one spurious or
     missing disk per frame), images A,B,C with the per-case error plots; the fault campaign when
     `rsms campaign` exists (issue 7), else it is shown as not yet run;
  6. the trace tool, --strict --complete, into build/certification/.
Exit status: the trace tool's (1 on any gap), or the failing step's.

Usage: make_package.py --source DIR --build DIR --rsms FILE [--coverage-build DIR] [--mcdc-build DIR] [--out DIR]
                       [--jobs N]
                       [--reuse-test-run]
       make_package.py --source DIR --mcdc-only --mcdc-build DIR [--jobs N] [--reuse-test-run]
  --mcdc-only: step 2's MC/DC alone (measure_mcdc, then the verdict the trace tool gives it: mcdc_verdict), for
  working on the core's MC/DC without the rest of the package; with --reuse-test-run it judges the export already
  in --mcdc-build without building or running anything (after a change of justifications.csv).
"""

import argparse
import json
import os
import pathlib
import re
import shutil
import subprocess
import sys
import time

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import campaign_tables  # noqa: E402
import coverage_summary  # noqa: E402

CORE_RUNS = 2  # the core tests run this many times on cleared counters; the trace tool compares the runs


def step(log, name, args, cwd=None, check=True, env=None):
    """Runs one step, printing its command; returns its exit code. Its output goes to the terminal."""
    print(f"certification: {name}: {' '.join(str(a) for a in args)}", flush=True)
    start = time.monotonic()
    code = subprocess.run([str(a) for a in args], cwd=cwd, env=env).returncode
    log.append({"step": name, "seconds": round(time.monotonic() - start, 1), "exit_code": code})
    if check and code != 0:
        raise SystemExit(f"certification: step '{name}' failed with exit code {code}")
    return code


def clear_counters(cov):
    for gcda in cov.rglob("*.gcda"):
        gcda.unlink()


def find_test_executable(cov, name):
    """The built test executable `name` in the coverage build (tests/.../name), or None."""
    found = [f for f in cov.joinpath("tests").rglob(name) if f.is_file() and os.access(f, os.X_OK)]
    return found[0] if found else None


def gcovr_command(src, cov, jobs, json_out, *extra):
    """gcovr over the airborne code of the coverage build. Exception-only branches (the compiler's landing pads)
    and branches gcov marks unreachable are not decisions of the source; see certification/docs/README.md."""
    return ["gcovr", "--root", src, "--object-directory", cov, "--filter", f"{src}/components/",
            "--filter", f"{src}/platform/", "--filter", f"{src}/health/", "--exclude-throw-branches",
            "--exclude-unreachable-branches", "--gcov-ignore-parse-errors", "-j", jobs, "--json", json_out,
            *extra, cov]


def measure_core(log, src, cov, jobs):
    """Runs the core tests alone on cleared counters, CORE_RUNS times; returns the gcovr JSON of each run.

    Each executable runs whole and in one process, in the order scope.txt names them: nothing of the run
    depends on CTest's scheduling or the load of the machine."""
    names = coverage_summary.load_core_tests(src)
    executables = [find_test_executable(cov, n) for n in names]
    missing = [n for n, e in zip(names, executables) if e is None]
    if missing or not names:
        raise SystemExit(f"certification: core test executable(s) not built in {cov}: {missing or 'none named'} "
                         "(certification/coverage/scope.txt, core-tests)")
    runs = []
    for run in range(1, CORE_RUNS + 1):
        clear_counters(cov)
        for exe in executables:
            # A failing core test is reported by the whole suite's run (step 3) like any other; the coverage of
            # this run is still measured and compared.
            step(log, f"core tests run {run}: {exe.name}", [exe, "--gtest_brief=1"], cwd=exe.parent, check=False)
        out = cov / f"core-coverage-{run}.json"
        step(log, f"gcovr core run {run}", gcovr_command(src, cov, jobs, out))
        runs.append(out)
    return runs


MCDC_TOOLS = ("clang-19", "clang++-19", "llvm-profdata-19", "llvm-cov-19")
UNSUPPORTED_MCDC = re.compile(r"^(?P<file>[^\s:]+):(?P<line>\d+):\d+: warning: unsupported MC/DC boolean expression; "
                              r"(?P<reason>.*?)\.? Expression will not be covered")


MCDC_OUTPUTS = ("mcdc.json", "mcdc-unsupported.json", "mcdc-report.txt", "mcdc-lines.txt")


def measure_mcdc(log, src, mcdc, jobs, env):
    """MC/DC of the core with clang 19 in its own build (mcdc, build/mcdc): the core tests alone, whole, one process
    each (LLVM_PROFILE_FILE per executable), llvm-profdata-19 merge, llvm-cov-19 export (JSON with mcdc_records:
    per decision, whether each condition was shown independent) and text reports, into the build folder
    (MCDC_OUTPUTS). Also the decisions clang did not instrument (its warning, collected from the core objects'
    compilation).

    Returns None when measured, else why not: a missing tool or a failed build is a gap of the package (the
    trace tool says MC/DC was not measured), never a silent pass."""
    missing = [t for t in MCDC_TOOLS if shutil.which(t) is None]
    if missing:
        why = f"{', '.join(missing)} not found (scripts/setup.sh installs clang-19 and llvm-19)"
        print(f"certification: MC/DC not measured: {why}", flush=True)
        log.append({"step": "MC/DC (not measured: " + why + ")", "seconds": 0, "exit_code": 1})
        return why
    names = coverage_summary.load_core_tests(src)
    _, core_files = coverage_summary.load_scope(src)
    step(log, "configure MC/DC build", ["cmake", "-S", src, "-B", mcdc, "-G", "Ninja",
                                        "-DCMAKE_BUILD_TYPE=RelWithDebInfo",
                                        "-DCMAKE_C_COMPILER=clang-19", "-DCMAKE_CXX_COMPILER=clang++-19",
                                        "-DRSMS_MCDC=ON"], env=env)
    # The core's objects are compiled again (from ccache, which replays the compiler's warnings) so that every
    # decision clang leaves uninstrumented is seen in this run's output.
    commands = json.loads((mcdc / "compile_commands.json").read_text(encoding="utf-8"))
    for c in commands:
        if any(pathlib.Path(c["file"]).resolve() == (src / f).resolve() for f in core_files):
            words = c["command"].split()
            if "-o" in words:
                pathlib.Path(c["directory"], words[words.index("-o") + 1]).unlink(missing_ok=True)
    print(f"certification: build MC/DC build: {' '.join(names)}", flush=True)
    start = time.monotonic()
    built = subprocess.run(["cmake", "--build", str(mcdc), "-j", str(jobs), "--target", *names, "--", "-k", "0"],
                           env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(built.stdout, end="", flush=True)
    log.append({"step": "build MC/DC build", "seconds": round(time.monotonic() - start, 1),
                "exit_code": built.returncode})
    unsupported = {}
    for line in built.stdout.splitlines():
        m = UNSUPPORTED_MCDC.match(line.strip())
        if m:
            path = pathlib.Path(mcdc, m["file"]).resolve() if not pathlib.Path(m["file"]).is_absolute() else \
                pathlib.Path(m["file"])
            unsupported[(str(path), int(m["line"]))] = m["reason"]
    for name in MCDC_OUTPUTS:
        (mcdc / name).unlink(missing_ok=True)
    unsupported_json = mcdc / "mcdc-unsupported.json"
    unsupported_json.write_text(json.dumps([{"file": f, "line": n, "reason": r}
                                            for (f, n), r in sorted(unsupported.items())], indent=1) + "\n",
                                encoding="utf-8")
    executables = [find_test_executable(mcdc, n) for n in names]
    if built.returncode != 0 or None in executables:
        return f"the MC/DC build failed (exit {built.returncode}) or did not build {names}"
    profiles = mcdc / "profiles"
    shutil.rmtree(profiles, ignore_errors=True)
    profiles.mkdir()
    for exe in executables:
        # As for gcov (measure_core): a failing core test is reported by the whole suite's run.
        step(log, f"MC/DC core tests: {exe.name}", [exe, "--gtest_brief=1"], cwd=exe.parent, check=False,
             env=dict(os.environ, LLVM_PROFILE_FILE=str(profiles / f"{exe.name}.profraw")))
    merged = profiles / "core.profdata"
    step(log, "llvm-profdata merge", ["llvm-profdata-19", "merge", "-sparse", "-o", merged,
                                      *sorted(profiles.glob("*.profraw"))])
    objects = [executables[0]] + [a for e in executables[1:] for a in ("-object", e)]
    sources = [src / f for f in core_files]
    export = mcdc / "mcdc.json"
    with export.open("w", encoding="utf-8") as f:
        print(f"certification: llvm-cov export: {export}", flush=True)
        code = subprocess.run(["llvm-cov-19", "export", "-format=text", "-skip-functions", "-instr-profile", merged,
                               *objects, *sources], stdout=f).returncode
    log.append({"step": "llvm-cov export (MC/DC)", "seconds": 0, "exit_code": code})
    if code != 0:
        export.unlink()
        return f"llvm-cov-19 export failed (exit {code})"
    with (mcdc / "mcdc-report.txt").open("w", encoding="utf-8") as f:
        subprocess.run(["llvm-cov-19", "report", "--show-mcdc-summary", "-instr-profile", merged, *objects, *sources],
                       stdout=f)
    with (mcdc / "mcdc-lines.txt").open("w", encoding="utf-8") as f:
        subprocess.run(["llvm-cov-19", "show", "--show-mcdc", "-instr-profile", merged, *objects, *sources], stdout=f)
    return None


def mcdc_verdict(src, mcdc):
    """The verdict the package gives the MC/DC export in the build folder mcdc (mcdc.json, mcdc-unsupported.json):
    (exit code, lines to print). 0 only when the core's MC/DC is at least the trace tool's target and every
    decision with a condition not shown independent (or not instrumented) has an `MC/DC` justification; the
    same judgement as trace_matrix.py's, so that a pass here is a pass of the package's MC/DC."""
    import trace_matrix  # noqa: E402 (here: the package itself does not need it in this process)

    export = mcdc / "mcdc.json"
    if not export.is_file():
        return 1, [f"certification: MC/DC: no export {export} (run without --reuse-test-run first)"]
    _, core_files = coverage_summary.load_scope(src)
    report = coverage_summary.check_requirements.Report()
    justifications = coverage_summary.load_justifications(src, report)
    m = coverage_summary.mcdc_summary(src, export, core_files, justifications, mcdc / "mcdc-unsupported.json")
    target = trace_matrix.CORE_MCDC_TARGET
    unjustified = [r for r in m["regions"] if not r["justification"]]
    lines = [f"certification: core MC/DC {m['mcdc_coverage_pct']} % ({m['conditions_covered']}/{m['conditions']} "
             f"conditions of {m['decisions']} decisions shown independent; target {target} %), "
             f"{len(m['regions'])} region(s), {len(unjustified)} unjustified"]
    for f, d in m["per_file"].items():
        lines.append(f"  {f}: {d['conditions_covered']}/{d['conditions']} conditions, {d['decisions']} decisions")
    for r in m["regions"]:
        mark = "justified" if r["justification"] else "UNJUSTIFIED"
        lines.append(f"  {mark}: {r['file']}:{r['lines']}: {r['condition']}: {r['code']}")
    ok = (m["mcdc_coverage_pct"] or 0) >= target and not unjustified and not report.errors
    lines += [f"certification: {e}" for e in report.errors]
    lines.append("certification: MC/DC " + ("met" if ok else "NOT met"))
    return (0 if ok else 1), lines


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--source", type=pathlib.Path, required=True)
    parser.add_argument("--build", type=pathlib.Path, help="the configured build (its rsms)")
    parser.add_argument("--rsms", type=pathlib.Path)
    parser.add_argument("--coverage-build", type=pathlib.Path)
    parser.add_argument("--mcdc-build", type=pathlib.Path, help="the clang 19 MC/DC build (default build/mcdc)")
    parser.add_argument("--out", type=pathlib.Path)
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    parser.add_argument("--reuse-test-run", action="store_true",
                        help="skip steps 1-2: keep the coverage build's counters and XML of its last run (to redo "
                             "the report after a change of records or justifications)")
    parser.add_argument("--mcdc-only", action="store_true",
                        help="only the MC/DC of the core, into --mcdc-build, and its verdict (exit 1 when not met)")
    args = parser.parse_args(argv)
    if args.mcdc_only:
        if not args.mcdc_build:
            parser.error("--mcdc-only needs --mcdc-build")
        src, mcdc = args.source.resolve(), args.mcdc_build.resolve()
        if not args.reuse_test_run:
            log = []
            env = dict(os.environ, CCACHE_BASEDIR=str(src), CCACHE_NOHASHDIR="true")
            why = measure_mcdc(log, src, mcdc, args.jobs, env)
            if why:
                print(f"certification: MC/DC not measured: {why}")
                return 1
        code, lines = mcdc_verdict(src, mcdc)
        print("\n".join(lines))
        return code
    if not args.build or not args.rsms:
        parser.error("--build and --rsms are required (except with --mcdc-only)")
    src, build, rsms = args.source.resolve(), args.build.resolve(), args.rsms.resolve()
    cov = (args.coverage_build or build / "coverage").resolve()
    mcdc = (args.mcdc_build or build / "mcdc").resolve()
    out = (args.out or build / "certification").resolve()
    out.mkdir(parents=True, exist_ok=True)
    for old in out.iterdir():  # empty it, but keep the folder (it may be a caller's working directory)
        shutil.rmtree(old) if old.is_dir() else old.unlink()
    (out / "coverage").mkdir()
    (out / "campaigns").mkdir()
    os.chdir(build)
    log = []
    started = time.monotonic()
    python = sys.executable

    # 1-3. The instrumented build, the core tests alone, and its whole test suite. ccache shares objects across
    #      folders and clones.
    env = dict(os.environ, CCACHE_BASEDIR=str(src), CCACHE_NOHASHDIR="true")
    tests_code = build_code = 0
    if not args.reuse_test_run:
        step(log, "configure coverage build", ["cmake", "-S", src, "-B", cov, "-G", "Ninja",
                                                "-DCMAKE_BUILD_TYPE=RelWithDebInfo", "-DRSMS_COVERAGE=ON"], env=env)
        # -k 0: a target that fails to build is reported (its tests then fail or do not run: gaps of the
        # package) instead of hiding the evidence of everything else.
        build_code = step(log, "build coverage build", ["cmake", "--build", cov, "-j", args.jobs, "--", "-k", "0"],
                          env=env, check=False)
        measure_core(log, src, cov, args.jobs)
        mcdc_missing = measure_mcdc(log, src, mcdc, args.jobs, env)
    else:  # the last MC/DC run's export, when there is one
        mcdc_missing = None if (mcdc / "mcdc.json").is_file() else "no MC/DC run to reuse in " + str(mcdc)
    mcdc_export = mcdc_unsupported = None
    if not mcdc_missing:
        for name in MCDC_OUTPUTS:
            if (mcdc / name).is_file():
                shutil.copy(mcdc / name, out / "coverage" / name)
        mcdc_export, mcdc_unsupported = out / "coverage" / "mcdc.json", out / "coverage" / "mcdc-unsupported.json"
        clear_counters(cov)
        tests_code = step(log, "test suite (coverage build)",
                          ["ctest", "--test-dir", cov, "-j", args.jobs, "--output-on-failure", "--output-junit",
                           cov / "ctest-junit.xml"], check=False)
    if (cov / "ctest-junit.xml").is_file():
        shutil.copy(cov / "ctest-junit.xml", out / "ctest-junit.xml")

    # 4. Coverage of the airborne code by the whole suite (the core's figures come from step 2).
    step(log, "gcovr", gcovr_command(src, cov, args.jobs, out / "coverage" / "coverage.json",
                                     "--json-summary-pretty", "--json-summary", out / "coverage" / "summary.json",
                                     "--html-details", out / "coverage" / "index.html",
                                     "--html-title", "RSMS airborne code: structural coverage", "--print-summary"))
    core_runs = [cov / f"core-coverage-{run}.json" for run in range(1, CORE_RUNS + 1)]
    for run, f in enumerate(core_runs, 1):
        if f.is_file():
            shutil.copy(f, out / "coverage" / f.name)

    # 5. The campaigns, with the delivered (optimised) build's rsms.
    camp = out / "campaigns"
    campaigns, plots = [], []
    for pattern in "ABC":
        f = camp / f"accuracy-centroids-{pattern}.json"
        step(log, f"accuracy centroids {pattern}", [rsms, "accuracy", "--mode", "centroids", "--pattern", pattern,
                                                    "--json", f, "--plot", camp / f"accuracy-centroids-{pattern}.svg"])
        campaigns.append(f)
        plots.append(camp / f"accuracy-centroids-{pattern}.svg")
    for fault in ("spurious", "missing"):
        f = camp / f"accuracy-centroids-C-{fault}.json"
        step(log, f"accuracy centroids C {fault}", [rsms, "accuracy", "--mode", "centroids", "--pattern", "C",
                                                    "--fault", fault, "--json", f])
        campaigns.append(f)
    f = camp / "accuracy-images.json"
    step(log, "accuracy images A,B,C", [rsms, "accuracy", "--mode", "images", "--pattern", "A,B,C",
                                        "--json", f, "--plot", camp / "accuracy-images.svg"])
    campaigns.append(f)
    plots += [camp / f"accuracy-images.{p}.svg" for p in "ABC"]
    # The seed sweep (issue 20 item 4): one seed's maximum is one draw; the package shows the distribution.
    sweep = camp / "seed-sweep"
    sweep.mkdir()
    sweep_files, sweep_started = [], time.monotonic()
    for pattern in "ABC":
        for noise in campaign_tables.SWEEP_NOISES_PX:
            for seed in range(1, campaign_tables.SWEEP_SEEDS + 1):
                f = sweep / f"accuracy-centroids-{pattern}-{noise}px-seed{seed}.json"
                code = subprocess.run([str(rsms), "accuracy", "--mode", "centroids", "--pattern", pattern,
                                       "--noise-px", str(noise), "--seed", str(seed), "--json", str(f)],
                                      stdout=subprocess.DEVNULL).returncode
                if code != 0:
                    raise SystemExit(f"certification: seed sweep {pattern} {noise} px seed {seed} failed ({code})")
                sweep_files.append(f)
    log.append({"step": f"seed sweep ({len(sweep_files)} runs)",
                "seconds": round(time.monotonic() - sweep_started, 1), "exit_code": 0})
    fault_args = []
    has_campaign = subprocess.run([rsms, "campaign", "--help"], capture_output=True).returncode == 0
    if has_campaign:
        f = camp / "fault-campaign.json"
        # A failing campaign fails the package: through HLR-FLT-001's evidence when it wrote its report (the
        # report says which fault and why), and as a step of its own when it did not.
        campaign_code = step(log, "fault campaign", [rsms, "campaign", "--json", f], check=False)
        if f.is_file():
            fault_args = ["--fault-campaign", f]

    # Every figure the evidence quotes traces to a results file of a named run at a commit of the history
    # (issue 20 item 3); --complete: an unsourced record or a commit that cannot be checked fails too.
    figures_code = step(log, "figures traced to results", [python, HERE / "check_figures.py", "--root", src,
                                                           "--complete", "--quiet"], check=False)

    # 6. The trace and the report.
    log.append({"step": "total so far", "seconds": round(time.monotonic() - started, 1), "exit_code": 0})
    (out / "package-steps.json").write_text(json.dumps(log, indent=1) + "\n", encoding="utf-8")
    trace = [python, HERE / "trace_matrix.py", "--root", src, "--results", cov / "test-results", "--out", out,
             "--build", cov, "--coverage-json", out / "coverage" / "coverage.json",
             "--coverage-html", "coverage/index.html", "--strict", "--complete"]
    if all(f.is_file() for f in core_runs):
        trace += ["--core-coverage-json", core_runs[0], "--core-coverage-repeat-json", core_runs[1]]
    for c in campaigns:
        trace += ["--campaign", c]
    for p in plots:
        trace += ["--plot", p]
    for f in sweep_files:
        trace += ["--seed-sweep", f]
    if mcdc_export:
        trace += ["--mcdc-json", mcdc_export, "--mcdc-unsupported-json", mcdc_unsupported]
    else:
        trace += ["--mcdc-missing", mcdc_missing]
    code = step(log, "trace tool", trace + fault_args, check=False)
    log.append({"step": "total", "seconds": round(time.monotonic() - started, 1), "exit_code": code})
    (out / "package-steps.json").write_text(json.dumps(log, indent=1) + "\n", encoding="utf-8")
    for entry in log:
        print(f"certification: {entry['step']}: {entry['seconds']} s (exit {entry['exit_code']})")
    if figures_code != 0:
        print("certification: a quoted figure does not trace to a results file (check_figures.py, above)")
    if has_campaign and campaign_code != 0:
        print(f"certification: the fault campaign failed (exit {campaign_code}); see its report and HLR-FLT-001")
    if tests_code != 0:
        print(f"certification: the test suite failed (exit {tests_code}); the report lists the failing tests")
    if build_code != 0:
        print(f"certification: the coverage build failed (exit {build_code}); see its output above")
    return code or tests_code or build_code or figures_code or (campaign_code if has_campaign else 0)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
