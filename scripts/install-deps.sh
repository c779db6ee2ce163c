#!/usr/bin/env bash
# Installs the Debian packages acsroute needs, skipping those already present.
# Usage: bash scripts/install-deps.sh   (as root, or with sudo available)
set -euo pipefail
packages=(
  g++ make cmake pkg-config clang-format
  libeigen3-dev libnlopt-cxx-dev coinor-libipopt-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  # Report tests: headless rendering of the HTML report (large, ~100 MB with its libraries) and
  # an independent XML parser (xmllint). The tests skip with a message when these are absent.
  chromium libxml2-utils
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
