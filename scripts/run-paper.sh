#!/usr/bin/env bash
# Main job: install dependencies, build, and run acsroute on the shipped paper scenario,
# writing the results into reports/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DACSROUTE_BUILD_TESTS=OFF -DACSROUTE_BUILD_BENCH=OFF
cmake --build build -j2 --target acsroute
mkdir -p reports
./build/acsroute reference scenarios/paper-l1000.json --csv reports/paper-l1000-reference.csv \
  | tee reports/paper-l1000-reference.txt
./build/acsroute reference scenarios/paper-l1000.json --json > reports/paper-l1000-reference.json
echo "wrote reports/paper-l1000-reference.{txt,json,csv}"
