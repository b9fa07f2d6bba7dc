"""The configuration that was tested: git revision, compiler, tool and Debian package versions.

Package versions come from dpkg-query for every package scripts/setup.sh installs (the build's only source of
dependencies), so the list cannot drift from what the build uses.
"""

import pathlib
import re
import subprocess


def run(args, cwd=None):
    """First line of a command's output, or 'not available' (the report says so instead of failing)."""
    try:
        out = subprocess.run(args, cwd=cwd, capture_output=True, text=True, timeout=30)
        text = (out.stdout or out.stderr).strip()
        return text.splitlines()[0] if out.returncode == 0 and text else "not available"
    except (OSError, subprocess.TimeoutExpired):
        return "not available"


def setup_packages(root):
    """The package names of scripts/setup.sh's `packages=( ... )` list."""
    setup = root / "scripts" / "setup.sh"
    if not setup.is_file():
        return []
    text = setup.read_text(encoding="utf-8")
    match = re.search(r"^packages=\((.*?)^\)", text, re.M | re.S)
    names = []
    for line in (match.group(1) if match else "").splitlines():
        names += line.split("#", 1)[0].split()
    return names


def cmake_cache(build_dir):
    values = {}
    cache = pathlib.Path(build_dir) / "CMakeCache.txt" if build_dir else None
    if cache and cache.is_file():
        for line in cache.read_text(encoding="utf-8", errors="replace").splitlines():
            m = re.match(r"^([A-Za-z_0-9]+):[A-Z]+=(.*)$", line)
            if m:
                values[m.group(1)] = m.group(2)
    return values


def collect(root, build_dir=None):
    """Returns {"items": [(name, value)], "packages": [(package, version)]}."""
    cache = cmake_cache(build_dir)
    compiler = cache.get("CMAKE_CXX_COMPILER", "c++")
    status = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=root,
                            capture_output=True, text=True).stdout.splitlines() if (root / ".git").exists() else []
    items = [
        ("git revision", run(["git", "rev-parse", "HEAD"], cwd=root)),
        ("git commit", run(["git", "log", "-1", "--format=%cI %s"], cwd=root)),
        ("working tree", "clean" if not status else f"{len(status)} modified tracked file(s): "
                                                     + ", ".join(s[3:] for s in status[:8])
                                                     + (" ..." if len(status) > 8 else "")),
        ("build folder", str(build_dir) if build_dir else "not given"),
        ("build type", cache.get("CMAKE_BUILD_TYPE", "not given")),
        ("C++ compiler", f"{compiler}: {run([compiler, '--version'])}"),
        ("compiler flags (build type)", cache.get("CMAKE_CXX_FLAGS_" + cache.get("CMAKE_BUILD_TYPE", "").upper(), "-")),
        ("options", ", ".join(f"{k}={cache[k]}" for k in sorted(cache) if k.startswith("RSMS_")) or "-"),
        ("cmake", run(["cmake", "--version"])),
        ("fastddsgen", run(["fastddsgen", "-version"])),
        ("gcovr", run(["gcovr", "--version"])),
        ("python3", run(["python3", "--version"])),
        ("operating system", run(["sh", "-c", ". /etc/os-release && echo \"$PRETTY_NAME\""])),
        ("kernel", run(["uname", "-srm"])),
    ]
    packages = []
    for name in setup_packages(root):
        version = run(["dpkg-query", "-W", "-f=${Version}", name])
        packages.append((name, version if version != "not available" else "not installed"))
    return {"items": items, "packages": packages}
