#!/usr/bin/env bash
# Main job: install dependencies, build, and run acsroute on the shipped paper scenario,
# writing the results into reports/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2 --target acsroute
mkdir -p reports
# The feasibility screen exits 1 for an infeasible route; the paper's l = 1000 route is feasible.
./build/acsroute check scenarios/paper-l1000.json | tee reports/paper-l1000-check.txt
./build/acsroute check scenarios/paper-l1000.json --json > reports/paper-l1000-check.json
./build/acsroute simulate scenarios/paper-l1000.json --csv reports/paper-l1000-simulation.csv \
  | tee reports/paper-l1000-simulation.txt
./build/acsroute simulate scenarios/paper-l1000.json --json > reports/paper-l1000-simulation.json
./build/acsroute reference scenarios/paper-l1000.json --csv reports/paper-l1000-reference.csv \
  | tee reports/paper-l1000-reference.txt
./build/acsroute reference scenarios/paper-l1000.json --json > reports/paper-l1000-reference.json
# Gain design (NLopt and Ipopt) with its closed-loop confirmation.
./build/acsroute tune scenarios/paper-l1000.json | tee reports/paper-l1000-tune.txt
./build/acsroute tune scenarios/paper-l1000.json --json > reports/paper-l1000-tune.json
# The whole pipeline with the feasibility reports (HTML self-contained; Markdown with SVG plots).
./build/acsroute run scenarios/paper-l1000.json --report reports/paper-l1000.html \
  --report reports/paper-l1000.md | tee reports/paper-l1000-run.txt
echo "wrote reports/paper-l1000.{html,md} (+ paper-l1000-plots/), and"
echo "reports/paper-l1000-{check,simulation,reference,tune,run}.{txt,json} (+ CSV time series)"
