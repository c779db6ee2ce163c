#!/usr/bin/env bash
# Installs the Debian packages acsroute needs, skipping those already present.
# Usage: bash scripts/install-deps.sh   (as root, or with sudo available)
#        bash scripts/install-deps.sh --list   (print the package list only)
set -euo pipefail
# Every package is named here, also those another one happens to pull in today: a bare Debian 12
# (debootstrap --variant=minbase) has nothing else. scripts/check-fresh-machine.sh proves it there;
# tests/deps/check-link-packages.sh (a CTest test) checks that every library the build links is
# owned by a package this list installs.
packages=(
  # Toolchain. git: the test script lists the sources with git ls-files.
  g++ make cmake pkg-config clang-format git
  libeigen3-dev libnlopt-cxx-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  # Ipopt. Its pkg-config file links -llapack -lblas -ldmumps_seq -lgfortran -lquadmath, but
  # coinor-libipopt-dev pulls only the runtime liblapack3/libblas3: the development links (.so)
  # come from liblapack-dev and libblas-dev (issue 10), gfortran's from libgfortran-12-dev.
  coinor-libipopt-dev libmumps-seq-dev liblapack-dev libblas-dev libgfortran-12-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  # Dated scenarios (issue 13): ERFA for time scales, Earth orientation and the Sun;
  # python3-sgp4 is the independent SGP4 the committed test vectors come from (the test that
  # regenerates them runs it).
  liberfa-dev python3-sgp4
  # Reports carry the SHA-256 of their input files (issue 16): OpenSSL's libcrypto. The man
  # page is generated from the program's help by help2man (scripts/make-man-page.sh).
  libssl-dev help2man
  # The scenario schema test (issue 16, tests/io/validate_scenario_schema.py): an independent
  # JSON Schema validator. Debian 12's python3-jsonschema 4.10 implements draft-07 fully, the
  # draft `acsroute schema` writes.
  python3-jsonschema
  # The clang sanitizer build and the fuzzers (issue 12, scripts/test.sh, scripts/fuzz.sh): clang
  # itself; libclang-rt-14-dev, clang's sanitizer and libFuzzer runtimes (only recommended by
  # clang); libomp-14-dev, LLVM's OpenMP runtime, which clang's -fopenmp links (g++ uses libgomp).
  clang libclang-rt-14-dev libomp-14-dev
  # Report tests: headless rendering of the HTML report (large, ~100 MB with its libraries) and
  # an independent XML parser (xmllint). The tests skip with a message when these are absent.
  chromium libxml2-utils
  # The Slurm test (scripts/slurm-test.sh): a single-node cluster (slurmctld, slurmd) runs the
  # example batch as a job array; munge authenticates its daemons and clients; iproute2's `ss`
  # finds free ports (not in a minimal Debian: the fresh-machine check found it missing).
  slurm-wlm munge iproute2
)
# The Cesium browser test (scripts/cesium-test.sh): Node.js and npm install the pinned CesiumJS
# and playwright-core (tests/cesium/package-lock.json, which runs on Debian 12's Node 18 and on
# Node 20). Installed only when the command is missing: a machine with another Node.js (e.g.
# NodeSource's, which bundles npm and conflicts with Debian's npm package) keeps its own.
command_packages=(node:nodejs npm:npm)
if [ "${1:-}" = "--list" ]; then  # the package list, one per line (tests/deps uses it)
  printf '%s\n' "${packages[@]}"
  for cp in "${command_packages[@]}"; do printf '%s\n' "${cp#*:}"; done
  exit 0
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
for cp in "${command_packages[@]}"; do
  command -v "${cp%%:*}" >/dev/null 2>&1 || missing+=("${cp#*:}")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all $((${#packages[@]} + ${#command_packages[@]})) packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
