#!/usr/bin/env python3
"""Turns the raw outputs of bench/run into results.json and BENCHMARKS.md (issue 9 item 3, LLR-BENCH-002).

Inputs (--raw DIR): one Google Benchmark JSON per program (<program>.json), the latency tool's JSON per mode
(e2e_latency_<mode>.json), the acquisition throughput tool's text (acquisition_throughput.txt), and the memory
run's RSS samples and summary (memory_rss.csv, memory_run.json).

results.json: {"machine": {...}, "run": {...}, "stages": [{"name", "benchmark", "median_ns", "p99_ns", "peer",
"peer_median_ns", "ratio", "peers": [...]}], "scaling": [...], "targets": [...], "figures": {...}}. Times are medians over the repetitions of
CPU time per iteration (the machine is shared: CPU time is what the code costs, wall time adds whatever
else ran), except where a stage says real_time. ratio = ours / peer: below 1, ours is faster. For the latency
stages median_ns is the p50, p99_ns the p99, and the ratio that of the p99s.

"run" names the run for the evidence (certification/tools/check_figures.py): id, what ran, the command(s), the
commit it ran at (bench/run passes the HEAD it built, --commit, with --tree-modified when the tracked files
differed from it: shown as +dirty), the date. "figures" is every measured number of the run under a flat key
with its unit (e.g. "rsms_blob_extraction_bench/BM_Ours_Extract.median_us": {"value": 10.62, "unit": "us"}),
so that a record quotes `10.6 us [RUN-ID#rsms_blob_extraction_bench/BM_Ours_Extract.median_us]` and the checker
compares the two. A results.json of a run at a commit in the history may be committed as
certification/results/RUN-ID.json as it is.
"""

import argparse
import datetime
import json
import os
import pathlib
import platform
import re
import subprocess
import sys

UNIT_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}

# (stage, program, benchmark, time field, note, [(peer label, program, benchmark[, ours])]); the first peer is "the"
# peer. A peer with an `ours` benchmark is compared with that one of ours instead (e.g. thread for thread).
STAGES = [
    ("Blob extraction (smart camera), 640 x 480 image, 8 disks", "rsms_blob_extraction_bench", "BM_Ours_Extract",
     "cpu_time", "SSE2 runs + union-find, area selection, saturation alarm",
     [("cv::threshold + cv::connectedComponentsWithStats", "rsms_blob_extraction_bench",
       "BM_OpenCv_ThresholdConnectedComponentsWithStats"),
      ("cv::threshold + cv::findContours + cv::moments", "rsms_blob_extraction_bench",
       "BM_OpenCv_ThresholdFindContoursMoments"),
      ("cv::SimpleBlobDetector", "rsms_blob_extraction_bench", "BM_OpenCv_SimpleBlobDetector"),
      ("cv::threshold alone (reference: binarisation only)", "rsms_blob_extraction_bench", "BM_OpenCv_Threshold")]),
    ("Smart camera per trigger: image -> blobs -> frame bytes", "rsms_blob_extraction_bench",
     "BM_Ours_ImageToFrameBytes", "cpu_time", "", []),
    ("Blob extraction, a third of the image in sunlight", "rsms_blob_extraction_bench", "BM_Ours_Extract_SunlitImage",
     "cpu_time", "worst case of the saturation alarm", []),
    ("Frame decoding, 1000 8-blob frames in 4 kB chunks", "rsms_acquisition_bench", "BM_DecodeFrames", "cpu_time",
     "per 1000 frames",
     [("CRC-16 over the same bytes (the floor of a checked decoder)", "rsms_acquisition_bench",
       "BM_DecodeFrames_Crc16Only")]),
    ("Frame encoding, one 8-blob frame", "rsms_acquisition_bench", "BM_EncodeFrame", "cpu_time", "", []),
    ("Stereo assembly: one trigger + its two frames", "rsms_acquisition_bench", "BM_AssembleStereoSample", "cpu_time",
     "", []),
    ("Disk matching, one image of 8 blobs (splitting line)", "rsms_sample_estimation_bench",
     "BM_MatchDisks_SplittingLine", "cpu_time", "Table 3 cases, pattern C",
     [("horizontal spacing (paper ref. [31]; mislabels some poses)", "rsms_sample_estimation_bench",
       "BM_MatchDisks_HorizontalSpacing"),
      ("least-squares line fit (mislabels some poses)", "rsms_sample_estimation_bench", "BM_MatchDisks_LineFit")]),
    ("Undistort + triangulate 8 pairs", "rsms_geometry_bench", "BM_UndistortTriangulate8_Rsms", "cpu_time", "",
     [("cv::undistortPoints + cv::triangulatePoints", "rsms_geometry_bench", "BM_UndistortTriangulate8_OpenCv")]),
    ("Attitude: rigid fit of 8 points (paper's SVD)", "rsms_geometry_bench", "BM_Fit_Svd", "cpu_time", "",
     [("Eigen::umeyama", "rsms_geometry_bench", "BM_Fit_EigenUmeyama"),
      ("pseudoinverse method (paper §3.1)", "rsms_geometry_bench", "BM_Fit_Pseudoinverse")]),
    ("1-sigma propagation per sample", "rsms_geometry_bench", "BM_SigmaPropagation", "cpu_time", "", []),
    ("Geometry of one sample (triangulate, fit, sigma)", "rsms_geometry_bench", "BM_GeometrySample", "cpu_time", "",
     []),
    ("Estimation per stereo sample (match, triangulate, fit, checks, sigma)", "rsms_sample_estimation_bench",
     "BM_SampleEstimate_Rsms", "cpu_time", "Table 3 cases, pattern C, 0.05 px noise",
     [("OpenCV-only pipeline (true labels, no checks, no sigma)", "rsms_sample_estimation_bench",
       "BM_SampleEstimate_OpenCvPeer")]),
    ("DEGRADED: monocular estimate, one camera (match, PnP, checks, sigma)", "rsms_sample_estimation_bench",
     "BM_MonocularEstimate_Left", "cpu_time", "Table 3 cases, left image, 0.05 px noise",
     [("cv::solvePnP iterative (true labels, no checks, no sigma)", "rsms_sample_estimation_bench",
       "BM_MonocularEstimate_OpenCvSolvePnP"),
      ("stereo estimate of the same samples", "rsms_sample_estimation_bench", "BM_SampleEstimate_Rsms")]),
    ("7-of-8 recovery, one spurious disk", "rsms_sample_estimation_bench", "BM_Recovery_Spurious", "cpu_time",
     "budget 50 us", [("estimation of a clean sample", "rsms_sample_estimation_bench", "BM_SampleEstimate_Rsms")]),
    ("7-of-8 recovery, one missing disk", "rsms_sample_estimation_bench", "BM_Recovery_Missing", "cpu_time",
     "budget 50 us", [("estimation of a clean sample", "rsms_sample_estimation_bench", "BM_SampleEstimate_Rsms")]),
    ("Harmonics of one revolution (7 samples)", "rsms_geometry_bench", "BM_HarmonicsRevolution7", "cpu_time",
     "mean and 3 harmonics of lag, flap, pitch; TPP tilt",
     [("Eigen column-pivoting QR least squares, the same three fits (no checks)", "rsms_geometry_bench",
       "BM_HarmonicsRevolution7_EigenLeastSquares")]),
    ("Rotor-state filter update, one blade (3 angles, H = 2, gate)", "rsms_rotor_state_bench",
     "BM_BladeFilterUpdate_Rsms", "cpu_time", "7/rev trimmed flight; goal under 2 us",
     [("plain fixed-size Eigen, the same equations (dense F P F^T, (I - K H) P)", "rsms_rotor_state_bench",
       "BM_BladeFilterUpdate_PlainEigen")]),
    ("Single-blade estimate of a five-blade rotor", "rsms_rotor_state_bench", "BM_SingleBladeEstimate5", "cpu_time",
     "prediction and transform of the 3 angles with covariance", []),
    ("Recording read-back, 20,000 rows", "rsms_replay_bench", "BM_ReadRows_RecordingReader", "real_time",
     "SELECT + CDR decode",
     [("bare SQLite SELECT of the same rows", "rsms_replay_bench", "BM_ReadRows_BareSqliteSelect")]),
    ("Reprocessing a recording, 20,000 samples", "rsms_replay_bench", "BM_Reprocess_Recording/workers:0", "real_time",
     "read + decode + estimate + compare, one estimating thread per hardware thread",
     [("bare estimator on blobs in memory, one thread (ours: all hardware threads)", "rsms_replay_bench",
       "BM_Reprocess_BareEstimatorInMemory"),
      ("the same reprocessing with one estimating thread", "rsms_replay_bench", "BM_Reprocess_Recording/workers:1"),
      # Thread for thread: our reprocessing on one estimating thread against the one-thread peer.
      ("bare estimator, one thread, against ours on one estimating thread (thread for thread)", "rsms_replay_bench",
       "BM_Reprocess_BareEstimatorInMemory", "BM_Reprocess_Recording/workers:1")]),
]

# (title, program, ours family, peer label, peer family): benchmarks with a /N argument.
SCALING = [
    ("Blob extraction vs disks per 640 x 480 image", "rsms_blob_extraction_bench", "BM_Ours_Extract_BlobCount",
     "cv::threshold + cv::connectedComponentsWithStats", "BM_OpenCv_ThresholdConnectedComponentsWithStats_BlobCount"),
    ("Frame decoding vs blobs per frame (1000 frames)", "rsms_acquisition_bench", "BM_DecodeFrames_BlobCount", None,
     None),
]


def load_gbench(raw):
    """{program: {benchmark name: {"cpu_time": ns, "real_time": ns, "repetitions": n}}} from the JSON files."""
    out = {}
    for path in sorted(raw.glob("rsms_*_bench.json")):
        try:
            data = json.loads(path.read_text())
        except (OSError, json.JSONDecodeError) as e:
            print(f"summarize.py: {path}: {e}", file=sys.stderr)
            continue
        runs = {}
        for b in data.get("benchmarks", []):
            if b.get("error_occurred"):
                runs[b.get("run_name", b["name"]).removesuffix("/real_time")] = {
                    "error": b.get("error_message", "error")}
                continue
            # "BM_X/real_time" (UseRealTime) and "BM_X" name the same benchmark here.
            name = b.get("run_name", b["name"]).removesuffix("/real_time")
            median = b.get("run_type") == "aggregate" and b.get("aggregate_name") == "median"
            single = b.get("run_type", "iteration") == "iteration"
            if not (median or (single and name not in runs)):
                continue
            scale = UNIT_NS[b.get("time_unit", "ns")]
            runs[name] = {"cpu_time": b["cpu_time"] * scale, "real_time": b["real_time"] * scale,
                          "repetitions": b.get("repetitions", 1)}
        out[path.stem] = {"context": data.get("context", {}), "runs": runs}
    return out


def median_of(gb, program, bench, field):
    run = gb.get(program, {}).get("runs", {}).get(bench)
    if not run or "error" in run:
        return None
    return run[field]


def stages_of(gb):
    stages = []
    for name, program, bench, field, note, peers in STAGES:
        ours = median_of(gb, program, bench, field)
        peer_rows = []
        for label, peer_program, peer_bench, *against in peers:
            peer = median_of(gb, peer_program, peer_bench, field)
            mine = median_of(gb, program, against[0], field) if against else ours
            row = {"name": label, "benchmark": f"{peer_program}/{peer_bench}", "median_ns": peer,
                   "ratio": mine / peer if mine and peer else None}
            if against:
                row.update({"ours_benchmark": f"{program}/{against[0]}", "ours_median_ns": mine})
            peer_rows.append(row)
        first = peer_rows[0] if peer_rows else {}
        stages.append({"name": name, "benchmark": f"{program}/{bench}", "time": field, "note": note,
                       "median_ns": ours, "p99_ns": None, "peer": first.get("name"),
                       "peer_median_ns": first.get("median_ns"), "ratio": first.get("ratio"), "peers": peer_rows})
    return stages


def scaling_of(gb):
    tables = []
    for title, program, ours, peer_label, peer in SCALING:
        rows = []
        runs = gb.get(program, {}).get("runs", {})
        for n in (8, 16, 24, 32):
            o = median_of(gb, program, f"{ours}/{n}", "cpu_time")
            p = median_of(gb, program, f"{peer}/{n}", "cpu_time") if peer else None
            if o is None and not runs:
                continue
            rows.append({"n": n, "median_ns": o, "peer_median_ns": p, "ratio": o / p if o and p else None})
        tables.append({"name": title, "benchmark": f"{program}/{ours}", "peer": peer_label, "rows": rows})
    return tables


def latency_of(raw):
    """The latency tool's reports, one stage per mode."""
    stages = []
    for mode in ("same-process", "two-process", "two-process-realtime"):
        path = raw / f"e2e_latency_{mode}.json"
        if not path.exists():
            continue
        try:
            data = json.loads(path.read_text())
        except json.JSONDecodeError as e:
            print(f"summarize.py: {path}: {e}", file=sys.stderr)
            continue
        r, b = data["paths"]["rsms"], data["paths"]["fastdds_bare"]
        stages.append({
            "name": f"End-to-end host latency, {mode} (pty bytes in -> DDS subscriber)",
            "benchmark": ("rsms_e2e_latency --mode two-process --realtime 50" if mode.endswith("realtime")
                          else f"rsms_e2e_latency --mode {mode}"), "time": "latency", "mode": mode,
            "note": f"{data['samples']} samples at {data['rate_hz']:g} Hz, {data['transport']}",
            "median_ns": r["p50_ns"], "p90_ns": r["p90_ns"], "p99_ns": r["p99_ns"], "max_ns": r["max_ns"],
            "received": r["received"], "measured": r["measured"],
            "peer": "Fast DDS bare one-way, same message and profile", "peer_median_ns": b["p50_ns"],
            "peer_p90_ns": b["p90_ns"], "peer_p99_ns": b["p99_ns"], "peer_max_ns": b["max_ns"],
            "peer_received": b["received"], "ratio": data["ratio_p99"], "ratio_p50": data["ratio_p50"],
            "ratio_kind": "p99 / p99",
            "split_at_link": {k: r.get(k) for k in ("link_p50_ns", "link_p99_ns", "read_to_reader_p50_ns",
                                                    "read_to_reader_p99_ns")},
            # Issue 6's metric (frame bytes read -> BladeState in the subscriber) and its paths, when measured.
            "issue6": data.get("issue6"),
            "blade_state": data["paths"].get("rsms_blade_state"),
            "bare_blade_state": data["paths"].get("fastdds_bare_blade_state"),
        })
    return stages


def throughput_of(raw):
    path = raw / "acquisition_throughput.txt"
    if not path.exists():
        return None
    text = path.read_text()

    def grab(pattern, cast=float):
        m = re.search(pattern, text)
        return cast(m.group(1)) if m else None

    return {
        "name": "Acquisition throughput: ptys -> paired StereoCentroids, one thread",
        "benchmark": "rsms_acquisition_throughput",
        "requested_per_s": grab(r"requested (\d+) stereo frames/s"),
        "achieved_per_s": grab(r"-> (\d+) paired stereo frames/s"),
        "cpu_us_per_frame": grab(r"\(([0-9.]+) us per stereo frame\)"),
        "cpu_share_percent": grab(r"= (\d+) % of one core"),
        "latency_p50_ns": (grab(r"p50 ([0-9.]+)") or 0) * 1e3 or None,
        "latency_p99_ns": (grab(r"p99 ([0-9.]+)") or 0) * 1e3 or None,
        "latency_max_ns": (grab(r"max ([0-9.]+)") or 0) * 1e3 or None,
        "missing": grab(r"MISSING (\d+)", int),
        "passed": "PASSED" in text,
        "last_line": text.strip().splitlines()[-1] if text.strip() else "",
    }


def chain_scaling_of(raw):
    """The host chain (acquisition + estimation, one thread) per number of blades and image rate."""
    rows = []
    for path in sorted(raw.glob("chain_b*_r*.txt")):
        m = re.match(r"chain_b(\d+)_r(\d+)\.txt", path.name)
        text = path.read_text()

        def grab(pattern, cast=float):
            g = re.search(pattern, text)
            return cast(g.group(1)) if g else None

        rows.append({
            "blades": int(m.group(1)), "rate_hz": int(m.group(2)),
            "achieved_per_blade_hz": grab(r"-> (\d+) paired stereo frames/s per blade"),
            "core_percent": grab(r"wall = (\d+) % of one core"),
            "core_percent_per_blade": grab(r"per blade: ([0-9.]+) % of one core"),
            "cpu_us_per_frame": grab(r"\(([0-9.]+) us per stereo frame\)"),
            "missing": grab(r"MISSING (\d+)", int),
            "valid": grab(r"(\d+) of \d+ samples VALID", int), "samples": grab(r"\d+ of (\d+) samples VALID", int),
            "passed": "PASSED" in text,
        })
    rows.sort(key=lambda r: (r["blades"], r["rate_hz"]))
    return rows


def memory_of(raw):
    """`rsms run` over the memory run: RSS every 5 s (memory_rss.csv) and the run's own summary."""
    csv_path, summary_path = raw / "memory_rss.csv", raw / "memory_run.json"
    if not csv_path.exists():
        return None
    samples = []
    for line in csv_path.read_text().splitlines()[1:]:
        t, kb = line.split(",")
        samples.append((int(t), int(kb)))
    summary = json.loads(summary_path.read_text()) if summary_path.exists() else {}
    kb = summary.get("memory_kb", {})
    duration = samples[-1][0] if samples else 0
    # Growth once warm: the last sample against the first after a minute (start-up, discovery and the first
    # revolutions' allocations are done by then), and the least-squares slope over the same span.
    warm = [(t, k) for t, k in samples if t >= 60]
    after_minute = [k for _, k in warm]
    slope = None
    if len(warm) >= 3:
        n = len(warm)
        mt = sum(t for t, _ in warm) / n
        mk = sum(k for _, k in warm) / n
        den = sum((t - mt) ** 2 for t, _ in warm)
        slope = sum((t - mt) * (k - mk) for t, k in warm) / den * 60 if den else 0.0
    return {
        "name": "rsms run on the virtual rig (the main job): resident memory",
        "duration_s": duration,
        "samples": samples,
        "rss_first_kb": samples[0][1] if samples else None,
        "rss_after_60s_kb": after_minute[0] if after_minute else None,
        "rss_end_kb": samples[-1][1] if samples else None,
        "rss_min_after_60s_kb": min(after_minute) if after_minute else None,
        "rss_max_after_60s_kb": max(after_minute) if after_minute else None,
        "growth_after_60s_kb": after_minute[-1] - after_minute[0] if after_minute else None,
        "slope_after_60s_kb_per_min": slope,
        "peak_kb": kb.get("peak"),
        "run_growth_after_10s_kb": kb.get("rss_growth_after_10s"),
        "triggers": summary.get("triggers"),
    }


def run(cmd, cwd=None):
    try:
        return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, check=False).stdout.strip()
    except OSError:
        return ""


def git_state(root, raw, commit=None, tree_modified=None):
    """(revision, modified, modified files): the given commit (bench/run's HEAD at build time, with the
    `git status --porcelain` of that moment in raw/git_status.txt) or, without one, HEAD and the tree now."""
    revision = commit or run(["git", "rev-parse", "HEAD"], cwd=root)
    status = ""
    if commit:
        if (raw / "git_status.txt").exists():
            status = (raw / "git_status.txt").read_text()
    else:
        try:  # not run(): its strip() would cut the first line's leading status column
            status = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=root,
                                    capture_output=True, text=True, check=False).stdout
        except OSError:
            pass
    files = sorted(line[3:] for line in status.splitlines() if len(line) > 3)
    modified = bool(files) if tree_modified is None else tree_modified
    return revision, modified, files if modified else []


def machine_of(root, build_dir, raw, commit=None, tree_modified=None):
    cpu = ""
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    compiler = ""
    cache = build_dir / "CMakeCache.txt"
    build_type = ""
    if cache.exists():
        text = cache.read_text()
        m = re.search(r"^CMAKE_CXX_COMPILER:\w+=(.*)$", text, re.M)
        if m:
            compiler = run([m.group(1), "--version"]).splitlines()[0] if run([m.group(1), "--version"]) else m.group(1)
        m = re.search(r"^CMAKE_BUILD_TYPE:\w+=(.*)$", text, re.M)
        build_type = m.group(1) if m else ""
    revision, dirty, modified_files = git_state(root, raw, commit, tree_modified)
    try:
        load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        load = ""
    return {
        "cpu": cpu, "cores": os.cpu_count(), "kernel": platform.release(), "os": platform.platform(),
        "compiler": compiler, "build_type": build_type,
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "git_revision": revision, "git_tree_modified": bool(dirty), "git_modified_files": modified_files,
        "git_describe": revision + ("+dirty" if dirty else ""), "load_average_at_summary": load,
    }


def find(stages, benchmark):
    return next((s for s in stages if s["benchmark"] == benchmark), None)


# Flat: the main job's resident memory grows by less than this from its first minute to the end of 10 minutes
# (allocator pages come and go by a few hundred kB; a leak of one record per sample would be megabytes).
FLAT_GROWTH_KB = 1024


def targets_of(stages, latency, chain=(), memory=None):
    """The numbers of issue 9 with pass or short."""
    out = []

    def add(text, measured, ok, how, value=None, unit=""):
        # value/unit: the judged number, for the spread over runs (spread_over_runs).
        out.append({"target": text, "measured": measured, "status": None if ok is None else ("pass" if ok else "short"),
                    "from": how, "value": value, "unit": unit})

    est = find(stages, "rsms_sample_estimation_bench/BM_SampleEstimate_Rsms")
    v = est["median_ns"] if est else None
    add("Estimation per stereo sample <= 5 us median", f"{v / 1e3:.2f} us" if v else "not measured",
        v <= 5000 if v else None, "BM_SampleEstimate_Rsms", v / 1e3 if v else None, "us")
    blob = find(stages, "rsms_blob_extraction_bench/BM_Ours_Extract")
    v = blob["median_ns"] if blob else None
    add("Blob extraction <= 50 us per 640 x 480 image", f"{v / 1e3:.1f} us" if v else "not measured",
        v <= 50000 if v else None, "BM_Ours_Extract", v / 1e3 if v else None, "us")
    if blob and v:
        paths = [p for p in blob["peers"] if not p["name"].startswith("cv::threshold alone")]
        slowest_ratio = max((p["ratio"] for p in paths if p["ratio"]), default=None)
        add("Blob extraction faster than every OpenCV path",
            ", ".join(f"{p['name']}: {p['median_ns'] / 1e3:.1f} us" for p in paths if p["median_ns"]),
            slowest_ratio < 1.0 if slowest_ratio else None, "BM_Ours_Extract vs BM_OpenCv_*")
    for bench, what in (("BM_Recovery_Spurious", "spurious"), ("BM_Recovery_Missing", "missing")):
        rec = find(stages, f"rsms_sample_estimation_bench/{bench}")
        v = rec["median_ns"] if rec else None
        add(f"7-of-8 recovery, one {what} disk, <= 50 us median (issue 3 budget)",
            f"{v / 1e3:.1f} us" if v else "not measured", v <= 50000 if v else None, bench, v / 1e3 if v else None,
            "us")
    dec = find(stages, "rsms_acquisition_bench/BM_DecodeFrames")
    v = dec["median_ns"] if dec else None
    rate = 1000.0 / (v * 1e-9) if v else None
    add("Frame decoding >= 5 M frames/s", f"{rate / 1e6:.1f} M frames/s" if rate else "not measured",
        rate >= 5e6 if rate else None, "BM_DecodeFrames (1000 frames per iteration)", rate / 1e6 if rate else None,
        "M frames/s")
    two = next((s for s in latency if s["mode"] == "two-process"), None)
    # The target is judged on the airborne configuration (SCHED_FIFO) when it was measured; the normal
    # scheduler's figure is shown beside it.
    for run in [s for s in latency if s["mode"] in ("two-process-realtime", "two-process")]:
        if not (run.get("issue6") and run.get("blade_state") and run.get("bare_blade_state")):
            continue
        i6, bl, bb = run["issue6"], run["blade_state"], run["bare_blade_state"]
        complete = bl["received"] == bl["measured"] and bb["received"] == bb["measured"]
        how = "SCHED_FIFO 50, as deployed" if run["mode"].endswith("realtime") else "normal scheduler"
        add(f"End-to-end host latency p99 <= 0.3 ms across processes (frame bytes read -> BladeState; {how})",
            f"{i6['p99_ns'] / 1e3:.0f} us (p50 {i6['p50_ns'] / 1e3:.0f} us)", i6["p99_ns"] <= 300000 and complete,
            run["benchmark"], i6["p99_ns"] / 1e3, "us")
        add(f"... within 3x of Fast DDS's bare one-way p99 for the same message (BladeState; {how})",
            f"{i6['ratio_p99']:.2f} x (bare p99 {i6['bare_p99_ns'] / 1e3:.0f} us)",
            i6["ratio_p99"] <= 3.0 and complete, run["benchmark"], i6["ratio_p99"], "x")
    if two:
        complete = two["received"] == two["measured"] and two["peer_received"] == two["measured"]
        add("Pty bytes written -> StereoCentroids p99 <= 0.3 ms across processes", f"{two['p99_ns'] / 1e3:.0f} us",
            two["p99_ns"] <= 300000 and complete, "rsms_e2e_latency --mode two-process", two["p99_ns"] / 1e3, "us")
        add("... within 3x of Fast DDS's bare one-way p99 for the same message",
            f"{two['ratio']:.2f} x (bare p99 {two['peer_p99_ns'] / 1e3:.0f} us)", two["ratio"] <= 3.0 and complete,
            "rsms_e2e_latency --mode two-process", two["ratio"], "x")
    else:
        add("End-to-end host latency p99 <= 0.3 ms across processes", "not measured", None, "rsms_e2e_latency")
    five = next((r for r in chain if r["blades"] == 5 and r["rate_hz"] == 35), None)
    if five and five["core_percent_per_blade"] is not None:
        total = 5 * five["core_percent_per_blade"]
        # What the figure leaves out, in the row itself: the tool measures its one thread's CPU clock.
        add("Five blades at 35 Hz each use < 2 % of one core (the acquisition + estimation thread only: without "
            "the DDS writes, the simulated cameras and the other threads of rsms run)",
            f"{total:.2f} % of one core for all five", total < 2.0 and five["passed"],
            "rsms_acquisition_throughput --estimate --blades 5 --rate 35", total, "%")
    rep = find(stages, "rsms_replay_bench/BM_Reprocess_Recording/workers:0")
    v = rep["median_ns"] if rep else None
    rate = 20000 / (v * 1e-9) if v else None  # the bench's recording holds 20,000 samples
    add("Replay reprocessing >= 200,000 samples/s (one estimating thread per hardware thread)",
        f"{rate / 1e3:,.0f} k samples/s" if rate else "not measured",
        rate >= 2e5 if rate else None, "BM_Reprocess_Recording/workers:0 (20,000 samples)",
        rate / 1e3 if rate else None, "k samples/s")
    if memory and memory["growth_after_60s_kb"] is not None:
        full = memory["duration_s"] >= 595
        add("Memory of `rsms run` over 10 minutes: peak, and flat (< 1 MiB growth after the first minute)",
            f"peak {memory['peak_kb'] or 0:,} kB; growth {memory['growth_after_60s_kb']:+,} kB from 60 s to "
            f"{memory['duration_s']} s (slope {memory['slope_after_60s_kb_per_min'] or 0:+.1f} kB/min)",
            memory["growth_after_60s_kb"] < FLAT_GROWTH_KB if full else None,
            f"rsms run --duration {memory['duration_s']}, VmRSS every 5 s"
            + ("" if full else " (shorter than 10 min: not judged)"), memory["growth_after_60s_kb"], "kB growth")
    else:
        add("Memory of `rsms run` over 10 minutes: peak, and flat", "not measured", None, "rsms run (bench/run)")
    return out


def figures_of(results):
    """Every measured number of the run under a flat key, with its unit: what records quote (see the doc)."""
    out = {}

    def put(key, value, unit=""):
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            out[key] = {"value": float(f"{value:.6g}"), "unit": unit}

    def times(bench, ns, real):
        if ns is not None:
            put(f"{bench}.median_us", ns / 1e3, "us")
            if real:
                put(f"{bench}.median_ms", ns / 1e6, "ms")

    for s in results["stages"]:
        if s["time"] == "latency":
            base = f"rsms_e2e_latency/{s['mode']}"
            for q in ("median", "p90", "p99", "max"):
                put(f"{base}.{'p50' if q == 'median' else q}_us", (s.get(f"{q}_ns") or 0) / 1e3 or None, "us")
                put(f"{base}.bare_{'p50' if q == 'median' else q}_us", (s.get(f"peer_{q}_ns") or 0) / 1e3 or None,
                    "us")
            put(f"{base}.ratio_p99", s.get("ratio"))
            put(f"{base}.ratio_p50", s.get("ratio_p50"))
            for k, v in (s.get("split_at_link") or {}).items():
                put(f"{base}.{k.removesuffix('_ns')}_us", v / 1e3 if v is not None else None, "us")
            for k, v in (s.get("issue6") or {}).items():
                if k.endswith("_ns"):
                    put(f"{base}.issue6.{k.removesuffix('_ns')}_us", v / 1e3 if v is not None else None, "us")
                elif k.startswith("ratio"):
                    put(f"{base}.issue6.{k}", v)
            continue
        real = s["time"] == "real_time"
        times(s["benchmark"], s["median_ns"], real)
        for p in s["peers"]:
            times(p["benchmark"], p["median_ns"], real)
            put(f"{p.get('ours_benchmark', s['benchmark'])}.ratio/{p['benchmark']}", p["ratio"])
    dec = find(results["stages"], "rsms_acquisition_bench/BM_DecodeFrames")
    if dec and dec["median_ns"]:
        put("rsms_acquisition_bench/BM_DecodeFrames.frames_per_s_m", 1000.0 / (dec["median_ns"] * 1e-9) / 1e6,
            "M frames/s")
    rep = find(results["stages"], "rsms_replay_bench/BM_Reprocess_Recording/workers:0")
    if rep and rep["median_ns"]:
        put("rsms_replay_bench/BM_Reprocess_Recording/workers:0.samples_per_s", 20000 / (rep["median_ns"] * 1e-9),
            "samples/s")
    tp = results.get("throughput") or {}
    for k, unit in (("requested_per_s", "stereo frames/s"), ("achieved_per_s", "stereo frames/s"),
                    ("cpu_us_per_frame", "us"), ("cpu_share_percent", "%"), ("missing", "")):
        put(f"rsms_acquisition_throughput.{k}", tp.get(k), unit)
    for k in ("latency_p50_ns", "latency_p99_ns"):
        put(f"rsms_acquisition_throughput.{k.removesuffix('_ns')}_us", (tp.get(k) or 0) / 1e3 or None, "us")
    for r in results.get("chain_scaling") or []:
        base = f"chain/b{r['blades']}_r{r['rate_hz']}"
        for k, unit in (("achieved_per_blade_hz", "Hz"), ("core_percent", "%"), ("core_percent_per_blade", "%"),
                        ("cpu_us_per_frame", "us"), ("missing", "")):
            put(f"{base}.{k}", r.get(k), unit)
    mem = results.get("memory") or {}
    for k, unit in (("duration_s", "s"), ("triggers", ""), ("peak_kb", "kB"), ("rss_first_kb", "kB"),
                    ("rss_after_60s_kb", "kB"), ("rss_end_kb", "kB"), ("growth_after_60s_kb", "kB"),
                    ("slope_after_60s_kb_per_min", "kB/min")):
        put(f"memory.{k}", mem.get(k), unit)
    targets = results.get("targets") or []
    put("targets.count", len(targets))
    for status in ("pass", "short"):
        put(f"targets.{status}", sum(1 for t in targets if t["status"] == status))
    put("targets.not_measured", sum(1 for t in targets if t["status"] is None))
    put("run.wall_s", results["run"].get("wall_s") or None, "s")
    return out


def spread_over_runs(targets, history):
    """Each target judged differently in this run and the earlier ones (--history: their results.json) gets the
    spread of its number over the runs, so a target met in one run and missed in another shows both."""
    for t in targets:
        if t.get("value") is None:
            continue
        runs = [(t["value"], t["status"])]
        for h in history:
            old = next((o for o in h.get("targets", []) if o.get("target") == t["target"]), None)
            if old and old.get("value") is not None and old.get("status"):
                runs.append((old["value"], old["status"]))
        if len({status for _, status in runs}) > 1:
            values = [v for v, _ in runs]
            met = sum(1 for _, status in runs if status == "pass")
            t["spread"] = {"runs": len(runs), "met": met, "min": min(values), "max": max(values)}
            t["measured"] += (f"; over {len(runs)} runs {min(values):.3g}-{max(values):.3g} {t['unit']}, "
                              f"met in {met} of {len(runs)}")
    return targets


def us(ns, digits=2):
    if ns is None:
        return "—"
    v = ns / 1e3
    if v >= 1000:
        return f"{v:,.0f}"
    return f"{v:.{digits}f}" if v < 100 else f"{v:.0f}"


def faster(ratio):
    if not ratio:
        return "—"
    return f"{1 / ratio:.1f}x faster" if ratio < 1 else f"{ratio:.1f}x slower"


def markdown(results, quick, wall_s, results_path):
    m = results["machine"]
    lines = [
        "# RSMS benchmarks",
        "",
        "Written by `bench/run" + (" --quick" if quick else "") + "` (`bench/summarize.py`); the numbers are in "
        f"`{results_path}` and the programs' own outputs in `{results_path.parent / 'raw'}/`. Do not edit by hand: "
        "run `bench/run` again.",
        "",
        f"Machine: {m['cpu']}, {m['cores']} cores, Linux {m['kernel']}; {m['compiler']} ({m['build_type']}); "
        f"{m['date']}; git {m['git_revision'][:12]}{'+dirty' if m['git_tree_modified'] else ''}; "
        f"load average at the end {m['load_average_at_summary']}; the run took {wall_s} s"
        + (" (--quick: 3 repetitions of at least 0.05 s, short tool runs)" if quick else " (5 repetitions)") + ".",
        "",
        "Times are medians over the repetitions of CPU time per iteration (the machine is shared: CPU time is what "
        "the code costs), real time where marked. Ratio = ours / peer. Only ratios carry over between machines.",
        "",
        "## Targets (issue 9)",
        "",
        "| target | measured | status | from |",
        "| --- | --- | --- | --- |",
    ]
    for t in results["targets"]:
        lines.append(f"| {t['target']} | {t['measured']} | {t['status'] or 'not measured'} | `{t['from']}` |")
    lines += ["", "## Stages and their peers", "",
              "| stage | ours (us) | peer | peer (us) | ours / peer | note |", "| --- | ---: | --- | ---: | ---: | --- |"]
    for s in (s for s in results["stages"] if s["time"] != "latency"):
        note = s["note"] + (" (real time)" if s["time"] == "real_time" else "")
        if not s["peers"]:
            lines.append(f"| {s['name']} | {us(s['median_ns'])} | — | — | — | {note} |")
        for i, p in enumerate(s["peers"]):
            name = s["name"] if i == 0 else "″"
            ours = us(s["median_ns"]) if i == 0 else us(p["ours_median_ns"]) if "ours_benchmark" in p else ""
            lines.append(f"| {name} | {ours} | {p['name']} | {us(p['median_ns'])} | "
                         f"{p['ratio']:.2f} ({faster(p['ratio'])}) | {note if i == 0 else ''} |" if p["ratio"] else
                         f"| {name} | {ours} | {p['name']} | {us(p['median_ns'])} | — | {note if i == 0 else ''} |")
    lines += ["", "## End-to-end host latency (bytes in -> subscriber) beside Fast DDS", "",
              "RSMS host path: encoded camera-link frames written into two pseudo-terminals -> AcquisitionComponent "
              "-> StereoCentroids on the project's DDS writer -> a DDS reader. Peer: the same StereoCentroids written "
              "by a DDS writer straight to the reader. Same topic, QoS and participant profile (UDPv4 on 127.0.0.1 "
              "only); latency on CLOCK_MONOTONIC from just before the last byte is handed over to the reader's "
              "handler.", "",
              "| mode | path | received | p50 (us) | p90 (us) | p99 (us) | max (us) |",
              "| --- | --- | ---: | ---: | ---: | ---: | ---: |"]
    latency = [s for s in results["stages"] if s["time"] == "latency"]
    for s in latency:
        lines.append(f"| {s['mode']} | RSMS host path | {s['received']}/{s['measured']} | {us(s['median_ns'], 1)} | "
                     f"{us(s['p90_ns'], 1)} | {us(s['p99_ns'], 1)} | {us(s['max_ns'], 1)} |")
        lines.append(f"| {s['mode']} | Fast DDS bare one-way | {s['peer_received']}/{s['measured']} | "
                     f"{us(s['peer_median_ns'], 1)} | {us(s['peer_p90_ns'], 1)} | {us(s['peer_p99_ns'], 1)} | "
                     f"{us(s['peer_max_ns'], 1)} |")
        lines.append(f"| {s['mode']} | ratio RSMS / bare | | {s['ratio_p50']:.2f} | | {s['ratio']:.2f} | |")
    if latency:
        lines += ["", f"({latency[0]['note']}.) Where the RSMS time goes, split at the link by the sample's own "
                  "`frame_bytes_time_ns` (when the acquisition read the last byte):", "",
                  "| mode | bytes handed to the pty -> read by the acquisition, p50 / p99 (us) | "
                  "read -> subscriber, p50 / p99 (us) |", "| --- | ---: | ---: |"]
        for s in latency:
            k = s["split_at_link"]
            lines.append(f"| {s['mode']} | {us(k['link_p50_ns'], 1)} / {us(k['link_p99_ns'], 1)} | "
                         f"{us(k['read_to_reader_p50_ns'], 1)} / {us(k['read_to_reader_p99_ns'], 1)} |")
        lines += ["", "A pseudo-terminal hands written bytes to its reader through a kernel worker thread, so the RSMS "
                  "path needs two thread wake-ups more than bare DDS (that worker and the acquisition's io thread); on a "
                  "loaded machine each can wait a scheduler slice, which is what the pty column's tail shows. The "
                  "acquisition's own work (decode, pair, publish) is in the second column with the bus. More in "
                  "`bench/docs/README.md`."]
    blade = [s for s in latency if s.get("issue6") and s.get("blade_state")]
    if blade:
        lines += ["", "With the estimation (issue 6's metric): the frames carry the virtual rig's disks, the acquisition "
                  "hands each StereoCentroids to the EstimationComponent (as `rsms run` does) and the subscriber takes "
                  "BladeState. Latency from the time the acquisition read the frame's last byte (kept by seq no in the "
                  "publishing process: BladeState does not carry it) to the BladeState in the subscriber's handler; "
                  "peer: a VALID BladeState written straight to a BladeState reader, same run.", "",
                  "| mode | VALID | bytes read -> BladeState p50 / p99 (us) | bare BladeState p50 / p99 (us) | "
                  "ratio p99 | pty bytes -> BladeState p50 / p99 (us) |", "| --- | ---: | ---: | ---: | ---: | ---: |"]
        for s in blade:
            i6, bl = s["issue6"], s["blade_state"]
            lines.append(f"| {s['mode']} | {bl.get('valid', 0)}/{bl['measured']} | {us(i6['p50_ns'], 1)} / "
                         f"{us(i6['p99_ns'], 1)} | {us(i6['bare_p50_ns'], 1)} / {us(i6['bare_p99_ns'], 1)} | "
                         f"{i6['ratio_p99']:.2f} | {us(bl['p50_ns'], 1)} / {us(bl['p99_ns'], 1)} |")
    tp = results.get("throughput")
    if tp:
        lines += ["", "## Acquisition throughput", "",
                  f"`rsms_acquisition_throughput`: requested {tp['requested_per_s']:.0f} stereo frames/s through two real "
                  f"ptys, achieved {tp['achieved_per_s'] or 0:.0f}/s on one acquisition thread using "
                  f"{tp['cpu_share_percent'] or 0:.0f} % of a core ({tp['cpu_us_per_frame'] or 0:.1f} us CPU per stereo "
                  f"frame); latency last byte read -> sink p50 {us(tp['latency_p50_ns'], 1)} us, p99 "
                  f"{us(tp['latency_p99_ns'], 1)} us. Verdict: `{tp['last_line']}`."]
    chain = results.get("chain_scaling") or []
    if chain:
        lines += ["", "## Scaling: the host chain vs blades and image rate", "",
                  "`rsms_acquisition_throughput --estimate --blades B --rate R`: B stereo systems on one host, each with "
                  "two simulated cameras on real ptys sending the virtual rig's target, acquisition and estimation of "
                  "every blade on ONE thread (the DDS writes are not included). Rates go up per number of blades until "
                  "a run loses frames or falls short: that rate is where it saturates.", "",
                  "| blades | rate per blade (Hz) | achieved per blade (Hz) | one core, all blades | per blade | "
                  "us CPU per stereo frame | MISSING | VALID | verdict |",
                  "| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |"]
        for r in chain:
            lines.append(f"| {r['blades']} | {r['rate_hz']} | {r['achieved_per_blade_hz'] or 0:.0f} | "
                         f"{r['core_percent'] or 0:.0f} % | {r['core_percent_per_blade'] or 0:.3f} % | "
                         f"{r['cpu_us_per_frame'] or 0:.1f} | {r['missing']} | {r['valid']}/{r['samples']} | "
                         f"{'PASSED' if r['passed'] else 'FAILED (saturated)'} |")
    mem = results.get("memory")
    if mem and mem["samples"]:
        lines += ["", "## Memory: `rsms run` (issue 9 item 4)", "",
                  f"The main job on the virtual rig for {mem['duration_s']} s ({mem['triggers'] or 0:,} triggers), its "
                  "resident memory (VmRSS) read from /proc every 5 s; peak = the kernel's high-water mark (VmHWM) "
                  "at the end.", "",
                  "| first sample | after 60 s | end | min / max after 60 s | peak | growth after 60 s | slope after 60 s |",
                  "| ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
                  f"| {mem['rss_first_kb']:,} kB | {mem['rss_after_60s_kb'] or 0:,} kB | {mem['rss_end_kb']:,} kB | "
                  f"{mem['rss_min_after_60s_kb'] or 0:,} / {mem['rss_max_after_60s_kb'] or 0:,} kB | {mem['peak_kb'] or 0:,} kB | "
                  f"{mem['growth_after_60s_kb'] if mem['growth_after_60s_kb'] is not None else 0:+,} kB | "
                  f"{mem['slope_after_60s_kb_per_min'] or 0:+.1f} kB/min |", "",
                  "RSS per minute (kB): " + ", ".join(f"{k:,}" for t, k in mem["samples"] if t % 60 < 5) + "."]
    for table in results["scaling"]:
        lines += ["", f"## Scaling: {table['name']}", ""]
        if table["peer"]:
            lines += [f"| blobs | ours (us) | {table['peer']} (us) | ours / peer |", "| ---: | ---: | ---: | ---: |"]
            for r in table["rows"]:
                ratio = f"{r['ratio']:.2f}" if r["ratio"] else "—"
                lines.append(f"| {r['n']} | {us(r['median_ns'])} | {us(r['peer_median_ns'])} | {ratio} |")
        else:
            lines += ["| blobs | ours (us) | per frame (ns) |", "| ---: | ---: | ---: |"]
            for r in table["rows"]:
                per = f"{r['median_ns'] / 1000:.1f}" if r["median_ns"] else "—"
                lines.append(f"| {r['n']} | {us(r['median_ns'])} | {per} |")
    lines += ["", "## Reproduce", "", "```sh",
              "bench/run            # full run: 5 repetitions, long tool runs",
              "bench/run --quick    # within 5 minutes on a 2-core machine once built",
              "bench/run --build-dir build-bench   # another build directory (results in build-bench/bench/)",
              "build/bench/rsms_e2e_latency --help",
              "```", "",
              "Each Google Benchmark program can be run alone (`build/bench/rsms_geometry_bench "
              "--benchmark_repetitions=5 --benchmark_report_aggregates_only=true`). On a shared machine the spread "
              "between runs is several tens of percent for the sub-microsecond stages and more for the latency tails; "
              "compare ratios, and run again on a quiet machine before reading a single number. "
              "What each benchmark measures: the header comment of its source in `bench/`; "
              "requirements in `bench/docs/README.md`.", ""]
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", type=pathlib.Path, required=True)
    ap.add_argument("--build-dir", type=pathlib.Path, required=True)
    ap.add_argument("--raw", type=pathlib.Path, required=True)
    ap.add_argument("--results", type=pathlib.Path, required=True)
    ap.add_argument("--markdown", type=pathlib.Path, help="BENCHMARKS.md to write (none when not given)")
    ap.add_argument("--quick", type=int, default=0)
    ap.add_argument("--wall-s", type=int, default=0)
    ap.add_argument("--run-id", help="the run's name (default bench-DATE); certification/results/RUN-ID.json")
    ap.add_argument("--what", default="", help="what ran (default: bench/run [--quick])")
    ap.add_argument("--command", action="append", default=[], help="a command of the run (repeat)")
    ap.add_argument("--commit", help="the git revision the run built (bench/run: HEAD before the build)")
    ap.add_argument("--tree-modified", type=int, choices=(0, 1),
                    help="1: the tracked files differed from --commit when it was built (+dirty)")
    ap.add_argument("--history", type=pathlib.Path, action="append", default=[],
                    help="an earlier run's results.json (repeat): a target met in one run and missed in another "
                         "shows its spread over the runs")
    ap.add_argument("--note", default="", help="anything a reader of the run must know (kept in run.note)")
    args = ap.parse_args()

    gb = load_gbench(args.raw)
    stages = stages_of(gb)
    latency = latency_of(args.raw)
    results = {
        "machine": machine_of(args.root, args.build_dir, args.raw, args.commit,
                              None if args.tree_modified is None else bool(args.tree_modified)),
        "run": {"quick": bool(args.quick), "wall_s": args.wall_s},
        "definitions": {
            "median_ns": "median over the repetitions of the time per iteration (CPU time unless time = real_time); "
                         "for latency stages the p50",
            "p99_ns": "latency stages only: the 99th percentile over the measured samples",
            "ratio": "ours / peer (below 1: ours is faster); latency stages: RSMS p99 / bare Fast DDS p99",
        },
        "stages": stages + latency,
        "throughput": throughput_of(args.raw),
        "scaling": scaling_of(gb),
        "chain_scaling": chain_scaling_of(args.raw),
        "memory": memory_of(args.raw),
    }
    history = []
    for h in args.history:
        try:
            history.append(json.loads(h.read_text()))
        except (OSError, json.JSONDecodeError) as e:
            print(f"summarize.py: --history {h}: {e}", file=sys.stderr)
    results["targets"] = spread_over_runs(
        targets_of(stages, latency, results["chain_scaling"], results["memory"]), history)
    m = results["machine"]
    results["run"].update({
        "id": args.run_id or f"bench-{m['date'][:10]}",
        "what": args.what or ("bench/run --quick" if args.quick else "bench/run"),
        "command": args.command or ["bench/run" + (" --quick" if args.quick else "")],
        "commit": m["git_revision"], "tree_modified": m["git_tree_modified"],
        "modified_files": m["git_modified_files"], "date": m["date"],
    })
    if args.note:
        results["run"]["note"] = args.note
    results["figures"] = figures_of(results)
    args.results.parent.mkdir(parents=True, exist_ok=True)
    args.results.write_text(json.dumps(results, indent=1) + "\n")
    try:
        shown = args.results.resolve().relative_to(args.root.resolve())
    except ValueError:
        shown = args.results
    if args.markdown:
        args.markdown.write_text(markdown(results, args.quick, args.wall_s, shown))
    for t in results["targets"]:
        print(f"  {t['status'] or 'not measured':>12}  {t['target']}: {t['measured']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
