#!/usr/bin/env bash
# Installs everything RSMS needs to build and test, from Debian 12 packages only.
# Idempotent: when every package is already there it prints nothing and touches nothing.
# Works on a minimal Debian 12 (debootstrap --variant=minbase bookworm) as root, or with sudo.
set -euo pipefail

packages=(
  # toolchain and build tools
  build-essential cmake ninja-build ccache pkg-config git ca-certificates
  # middleware: Fast DDS 2.9 + Fast CDR 1.0 + fastddsgen 2.3 (kept paired: GEN_API_VER), tools (shm clean)
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools default-jre-headless
  # interoperability tests: another vendor's DDS (Cyclone DDS 0.10, C API, idlc)
  cyclonedds-dev cyclonedds-tools
  # maths, vision, runtime
  libeigen3-dev libopencv-dev libboost-dev libboost-program-options-dev libsqlite3-dev
  # configuration files: YAML parsed by yaml-cpp 0.7 (platform/config; OpenCV 4.6's parser hangs on damaged files)
  libyaml-cpp-dev
  # JSON in the ground tools and tests (never airborne): nlohmann-json 3.11, header-only
  nlohmann-json3-dev
  # real chessboard photographs (OpenCV's stereo sample pairs left01..right14) for the calibration tests
  opencv-doc
  # tests and benchmarks
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  # certification tooling (ground side): trace tool, coverage
  python3 gcovr
  # integration tests: pseudo-terminals, namespaces, captures
  iproute2 procps
  # multi-host tests: a network without multicast (nft drops it), for the discovery-server variant
  nftables
  # DDS Security: OpenSSL headers (security file checks) and the openssl command (the test PKI)
  libssl-dev openssl
  # fuzzing (fuzz/, -DRSMS_FUZZ=ON): clang with the libFuzzer runtime
  clang libclang-rt-14-dev
  # MC/DC of the core (RSMS_MCDC=ON, certification package): clang 19's -fcoverage-mcdc, llvm-cov-19, llvm-profdata-19; the profile runtime it links (libclang_rt.profile)
  clang-19 llvm-19 libclang-rt-19-dev
  # rsms view (ground): the charting library it serves itself, and headless Chromium for its browser tests
  libjs-dygraphs chromium
  # flight computer: sd_notify to systemd's watchdog; man pages from --help; the package test's clean Debian 12 root
  libsystemd-dev help2man debootstrap
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  [ "$status" = "installed" ] || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null 2>&1 || { echo "setup: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  SUDO=sudo
fi
echo "setup: installing ${#missing[@]} missing package(s): ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
