"""The accuracy and fault campaigns in the report: our figures beside the paper's, and the requirements they verify.

Inputs are the JSON files the campaigns write: `rsms accuracy --mode centroids|images --pattern P --json F`
(one object with cases and summary; images with several patterns: {"patterns": [...]}) and, when it exists,
the fault campaign's report (issue 7: samples, wrong, counters_add_up, faults[]).
"""

import json
import pathlib

ANGLES = ("lag", "flap", "pitch")

# The paper's Table 4 (Zappa et al., §6.2.1): signed error per angle over the 40 poses of Table 3, deg, and
# the number of poses with wrongly detected blobs. "Med" in the paper is the mean.
PAPER_TABLE4 = {
    "A": {"max": (0.00, 0.22, 0.25), "min": (-0.22, -0.45, -0.03), "mean": (-0.16, -0.06, 0.07), "wrong_blobs": 12},
    "B": {"max": (0.02, 0.15, 0.16), "min": (-0.24, -0.32, -0.04), "mean": (-0.16, -0.05, 0.05), "wrong_blobs": 8},
    "C": {"max": (0.00, 0.13, 0.19), "min": (-0.28, -0.36, -0.01), "mean": (-0.21, -0.08, 0.08), "wrong_blobs": 3},
}
PAPER_NOTE = ("Paper Table 4 (§6.2.1): robot-arm tests of the real system, 40 poses of Table 3; pattern C's "
              "|error| below 0.36 deg without the wrongly detected cases (§6.2.1); the paper's 7-of-8 recovery "
              "came after these tests.")
MANDATORY_DEG, DESIRED_DEG = 0.5, 0.1
# The fault campaign's per-fault verdicts (tools/docs/campaign.md) that pass HLR-FLT-001 by themselves.
FAULT_VERDICTS_PASSING = ("DETECTED", "NOTHING DAMAGED")


def runs_of(document):
    """The per-pattern runs of one campaign JSON document."""
    if "patterns" in document:
        return [dict(run, mode=run.get("mode", document.get("mode"))) for run in document["patterns"]]
    return [document]


def row_of(run, source):
    """One accuracy table row: counts and signed max/min/mean error per angle over the cases not INVALID."""
    measured = [c for c in run.get("cases", []) if c.get("status") != "INVALID" and c.get("error_deg")]
    signed = {a: [c["error_deg"][a] for c in measured if c["error_deg"].get(a) is not None] for a in ANGLES}
    s = run.get("summary", {})
    condition = run.get("fault", "none") if run.get("mode") == "centroids" else f"sun {run.get('sun', 'none')}"
    return {
        "source": source, "mode": run.get("mode", "?"), "pattern": run.get("pattern", "?"), "condition": condition,
        "cases": s.get("cases", len(run.get("cases", []))), "valid": s.get("valid"), "recovered": s.get("recovered"),
        "invalid": s.get("invalid"), "wrong": s.get("wrong"),
        "max": tuple(max(v) if v else None for v in signed.values()),
        "min": tuple(min(v) if v else None for v in signed.values()),
        "mean": tuple(sum(v) / len(v) if v else None for v in signed.values()),
        "max_abs": tuple(s.get("max_abs_error_deg", {}).get(a) for a in ANGLES),
        "raw_blobs_wrong": s.get("raw_blobs_wrong"),
    }


def load_accuracy(paths, report):
    rows = []
    for path in paths:
        try:
            document = json.loads(pathlib.Path(path).read_text(encoding="utf-8"))
            rows += [row_of(run, pathlib.Path(path).name) for run in runs_of(document)]
        except (OSError, ValueError, KeyError, TypeError, AttributeError) as e:
            report.error(path, f"unreadable campaign JSON: {e}")
    return rows


# The seed sweep of the package (issue 20 item 4): Table 3 through the centroid model for each pattern, at each of
# these centroid noises (1 sigma, px: 0.05 is the default, 0.1 closer to the paper's type-A scatter; see
# simulation/docs/README.md), with this many noise seeds: one seed's maximum is one draw, not the distribution.
SWEEP_NOISES_PX = (0.05, 0.1)
SWEEP_SEEDS = 20


def load_seed_sweep(paths, report):
    """Groups the sweep's accuracy JSON files by (pattern, noise_px); per group, each seed's max |error| per angle
    (None when the angle had no output) and INVALID count. A file that cannot be read is a checker error."""
    groups = {}
    for path in paths:
        try:
            run = json.loads(pathlib.Path(path).read_text(encoding="utf-8"))
            s = run["summary"]
            groups.setdefault((run["pattern"], run["noise_px"]), []).append(
                {"seed": run["seed"], "invalid": s["invalid"], "cases": s["cases"],
                 "max_abs": tuple(s["max_abs_error_deg"].get(a) for a in ANGLES)})
        except (OSError, ValueError, KeyError, TypeError, AttributeError) as e:
            report.error(path, f"unreadable seed-sweep JSON: {e}")
    return [sweep_row(pattern, noise, sorted(runs, key=lambda r: r["seed"]))
            for (pattern, noise), runs in sorted(groups.items())]


def median(values):
    v = sorted(values)
    return None if not v else (v[len(v) // 2] if len(v) % 2 else (v[len(v) // 2 - 1] + v[len(v) // 2]) / 2)


def sweep_row(pattern, noise, runs):
    """One row of the sweep table: per angle min/median/max over the seeds of each seed's max |error|, and how
    many seeds missed each bound (a seed with an INVALID case misses both: the bound was not shown for that pose)."""
    per_angle = []
    for i in range(len(ANGLES)):
        v = [r["max_abs"][i] for r in runs if r["max_abs"][i] is not None]
        per_angle.append((min(v) if v else None, median(v), max(v) if v else None))

    def misses(bound):
        return sum(1 for r in runs if r["invalid"] > 0 or any(m is None or m > bound for m in r["max_abs"]))

    return {"pattern": pattern, "noise_px": noise, "seeds": [r["seed"] for r in runs],
            "invalid_seeds": sum(1 for r in runs if r["invalid"] > 0), "per_angle": per_angle,
            "missed_mandatory": misses(MANDATORY_DEG), "missed_desired": misses(DESIRED_DEG)}


def sweep_evidence(rows):
    """HLR-ACC-001 over the sweep: the mandatory bound on every seed of every pattern and noise, with every seed of
    the plan present. The desired bound is reported (how often it is missed), not required: HLR-ACC-002 is a
    'should', judged on the delivered pattern C at the default noise by the accuracy campaigns."""
    out = []
    for r in rows:
        complete = len(r["seeds"]) == SWEEP_SEEDS
        out.append(("HLR-ACC-001", f"seed sweep {r['pattern']} at {r['noise_px']} px: {r['missed_mandatory']} of "
                    f"{len(r['seeds'])} seeds over {MANDATORY_DEG} deg or with a case INVALID"
                    f"{'' if complete else f' (the plan has {SWEEP_SEEDS} seeds)'}",
                    complete and r["missed_mandatory"] == 0))
    if {(r["pattern"], r["noise_px"]) for r in rows} != {(p, n) for p in "ABC" for n in SWEEP_NOISES_PX} and rows:
        out.append(("HLR-ACC-001", "seed sweep: a pattern or noise of the plan is missing", False))
    return out


def load_fault_campaign(path, report):
    """The fault campaign's report, or None when it was not run (issue 7 delivers it)."""
    if not path:
        return None
    try:
        document = json.loads(pathlib.Path(path).read_text(encoding="utf-8"))
        return {"source": pathlib.Path(path).name, "samples": document.get("samples"),
                "wrong": document.get("wrong"), "counters_add_up": document.get("counters_add_up"),
                "passed": document.get("passed"), "complete": document.get("complete"),
                "not_resumed": document.get("not_resumed"), "faults": document.get("faults", [])}
    except (OSError, ValueError, AttributeError) as e:
        report.error(path, f"unreadable fault campaign JSON: {e}")
        return None


def worst(values):
    present = [v for v in values if v is not None]
    return max(present) if present else None


def requirement_evidence(rows, fault, sweep=()):
    """{requirement id: [(what, passed)]} from the campaigns: the system-level figures they verify."""
    evidence = {}
    for rid, what, passed in sweep_evidence(sweep):
        evidence.setdefault(rid, []).append((what, passed))
    clean = [r for r in rows if r["condition"] in ("none", "sun none")]

    def add(rid, what, passed):
        evidence.setdefault(rid, []).append((what, passed))

    for r in rows:
        label = f"{r['mode']} {r['pattern']} ({r['condition']})"
        add("HLR-REC-002", f"{label}: {r['wrong']} wrong outputs (> 0.5 deg, not INVALID)", r["wrong"] == 0)
    for r in clean:
        label = f"{r['mode']} {r['pattern']}"
        w = worst(r["max_abs"])
        # A bound holds only over every case: an INVALID pose is one the bound was not shown for (issue 20 item 4).
        every = r["invalid"] == 0
        add("HLR-ACC-001", f"{label}: max |error| {fmt(w)} deg <= {MANDATORY_DEG} over all {r['cases']} cases "
            f"({r['invalid']} INVALID)", every and w is not None and w <= MANDATORY_DEG)
        add("HLR-RNG-001", f"{label}: {r['invalid']} of {r['cases']} Table 3 poses INVALID", r["invalid"] == 0)
        if r["pattern"] == "C":  # the paper's chosen pattern (§6.2.1) and the delivered target
            add("HLR-ACC-002", f"{label}: max |error| {fmt(w)} deg <= {DESIRED_DEG} over all {r['cases']} cases "
                f"({r['invalid']} INVALID)", every and w is not None and w <= DESIRED_DEG)
    for r in rows:
        if r["condition"] in ("spurious", "missing"):
            add("HLR-REC-001", f"{r['mode']} {r['pattern']} ({r['condition']} disk per frame): {r['invalid']} INVALID, "
                f"{r['wrong']} wrong", r["invalid"] == 0 and r["wrong"] == 0)
    if fault is not None:
        add("HLR-FLT-001", f"fault campaign: {fault['wrong']} wrong, counters add up: {fault['counters_add_up']}",
            fault["wrong"] == 0 and fault["counters_add_up"] is True)
        # The campaign's own verdict, and each fault by what it caused (issue 20 item 2): a fault passes when it was
        # detected, or damaged nothing, or was not injected and the plan marks it optional; a field the campaign
        # did not write is a failure, never a pass.
        add("HLR-FLT-001", f"fault campaign passed: {fault['passed']}, complete: {fault['complete']}",
            fault["passed"] is True and fault["complete"] is True)
        add("HLR-FLT-001", f"fault campaign: {fault['not_resumed']} kills or partitions after which BladeState did "
            "not resume", fault["not_resumed"] == 0)
        for f in fault["faults"]:
            verdict = f.get("verdict")
            ok = verdict in FAULT_VERDICTS_PASSING or (verdict == "NOT INJECTED" and f.get("optional") is True)
            add("HLR-FLT-001", f"fault {f.get('name', '?')}: {verdict or 'no verdict'}"
                f"{' (optional)' if f.get('optional') else ''}", ok)
    return evidence


def fmt(v, digits=3):
    return "-" if v is None else f"{v:.{digits}f}"
