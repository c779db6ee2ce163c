#!/usr/bin/env bash
# Times acsroute's closed-loop simulation against the Python/SciPy re-implementation
# (bench/python/closed_loop.py) in one run and prints the ratios (issue 15).
#
# Usage: bench/compare_python.sh BUILD_DIR [SCENARIO]
#   BUILD_DIR  a build with acsroute (and acsroute_bench for the in-process time)
#   SCENARIO   default: scenarios/paper-l1000.json of this checkout
# Environment: PYTHON (an interpreter with NumPy and SciPy; default: the first of python3,
#   /usr/bin/python3 that has them), RUNS (runs of each process timing, default 3),
#   BENCH_REPETITIONS (Google Benchmark repetitions, default 5).
#
# What is timed:
#   acsroute in process   BM_SimulatePaperSpan (bench/simulation_bench.cpp): Simulate() alone on
#                         the paper scenario, reference synthesised outside the timed loop; the
#                         median of BENCH_REPETITIONS repetitions, wall (real) and CPU time.
#                         Only when SCENARIO is the paper scenario the benchmark is built for.
#   acsroute process      `acsroute simulate SCENARIO --json`, wall clock of the whole process
#                         (scenario loading, reference synthesis, simulation, JSON); median of RUNS.
#   python in process     closed_loop.py's own perf_counter/process_time around simulate() (no
#                         imports, no scenario/CSV reading); median over the RUNS processes.
#   python process        `python3 closed_loop.py SCENARIO REFERENCE.csv`, wall clock of the
#                         whole process (interpreter start, NumPy/SciPy imports, CSV reading,
#                         simulation); median of RUNS. The reference CSV is written once before
#                         (`acsroute reference --csv`, not timed).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/.." && pwd)
[[ $# -ge 1 && $# -le 2 ]] || { sed -n '2,9p' "$0" >&2; exit 2; }
build=$(cd "$1" && pwd)
scenario=${2:-$root/scenarios/paper-l1000.json}
runs=${RUNS:-3}
reps=${BENCH_REPETITIONS:-5}
acsroute=$build/acsroute
bench=$build/acsroute_bench
[[ -x $acsroute ]] || { echo "error: $acsroute not found (build the acsroute target)" >&2; exit 2; }

python=${PYTHON:-}
if [[ -z $python ]]; then
  for p in python3 /usr/bin/python3; do
    if command -v "$p" >/dev/null && "$p" -c 'import numpy, scipy' 2>/dev/null; then
      python=$p
      break
    fi
  done
fi
[[ -n $python ]] || { echo "error: no python3 with NumPy and SciPy (apt-get install python3-numpy python3-scipy, or set PYTHON)" >&2; exit 2; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

now() { date +%s.%N; }
median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }

"$acsroute" reference "$scenario" --csv "$tmp/reference.csv" >/dev/null

# acsroute in process: the Google Benchmark of Simulate(), if built and for this scenario.
bench_scenario=""
if [[ -f $build/CMakeCache.txt ]]; then
  src=$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$build/CMakeCache.txt")
  bench_scenario=$src/scenarios/paper-l1000.json
fi
cpp_wall=NA cpp_cpu=NA
if [[ -x $bench && -f $bench_scenario ]] && cmp -s "$scenario" "$bench_scenario"; then
  "$bench" --benchmark_filter='^BM_SimulatePaperSpan$' --benchmark_format=json \
    --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
    >"$tmp/bench.json" 2>/dev/null
  read -r cpp_wall cpp_cpu < <("$python" - "$tmp/bench.json" <<'EOF'
import json, sys
scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
for b in json.load(open(sys.argv[1]))["benchmarks"]:
    if b.get("aggregate_name") == "median":
        f = scale[b["time_unit"]]
        print(b["real_time"] * f, b["cpu_time"] * f)
EOF
  )
else
  echo "note: no in-process acsroute time (needs $bench, and SCENARIO = the benchmark's $bench_scenario)" >&2
fi

# Whole processes, RUNS each; the Python runs also report their in-process times.
: >"$tmp/cpp_proc" && : >"$tmp/py_proc" && : >"$tmp/py_wall" && : >"$tmp/py_cpu"
for ((i = 0; i < runs; ++i)); do
  t0=$(now)
  "$acsroute" simulate "$scenario" --json >"$tmp/sim.json" || [[ $? -eq 1 ]]
  t1=$(now)
  awk -v a="$t0" -v b="$t1" 'BEGIN {print b - a}' >>"$tmp/cpp_proc"
  t0=$(now)
  "$python" "$here/python/closed_loop.py" "$scenario" "$tmp/reference.csv" --out "$tmp/py.json"
  t1=$(now)
  awk -v a="$t0" -v b="$t1" 'BEGIN {print b - a}' >>"$tmp/py_proc"
  "$python" -c 'import json, sys; t = json.load(open(sys.argv[1]))["timing"]; print(t["simulate_s"][0], t["simulate_cpu_s"][0])' \
    "$tmp/py.json" | { read -r w c; echo "$w" >>"$tmp/py_wall"; echo "$c" >>"$tmp/py_cpu"; }
done
cpp_proc=$(median <"$tmp/cpp_proc")
py_proc=$(median <"$tmp/py_proc")
py_wall=$(median <"$tmp/py_wall")
py_cpu=$(median <"$tmp/py_cpu")

"$python" - "$cpp_wall" "$cpp_cpu" "$cpp_proc" "$py_wall" "$py_cpu" "$py_proc" "$tmp/sim.json" "$tmp/py.json" <<'EOF'
import json, sys
cpp_wall, cpp_cpu, cpp_proc, py_wall, py_cpu, py_proc = (
    None if a == "NA" else float(a) for a in sys.argv[1:7])
sim, py = json.load(open(sys.argv[7])), json.load(open(sys.argv[8]))

def fmt(s):
    return "n/a" if s is None else f"{s * 1e3:.3f} ms" if s < 1 else f"{s:.3f} s"

def ratio(p, c):
    return "n/a" if p is None or c is None else f"{p / c:,.0f}x"

rows = [("simulation in process, wall", cpp_wall, py_wall),
        ("simulation in process, CPU", cpp_cpu, py_cpu),
        ("whole process, wall", cpp_proc, py_proc)]
print(f"scenario {sim['scenario']}: {sim['steps']} RK4 steps, {sim['duration_s']:g} s simulated")
print(f"{'':<30} {'acsroute':>12} {'python':>12} {'python/acsroute':>16}")
for name, c, p in rows:
    print(f"{name:<30} {fmt(c):>12} {fmt(p):>12} {ratio(p, c):>16}")
d = abs(sim["max_displacement_m"] - py["max_displacement_m"])
print(f"same loop: max displacement {sim['max_displacement_m']:.9f} m (acsroute), "
      f"{py['max_displacement_m']:.9f} m (python), |diff| {d:.2g} m "
      f"(bench/python/check_closed_loop.py compares every maximum)")
EOF
echo "machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg); $("$python" -c 'import sys, numpy, scipy; print(f"Python {sys.version.split()[0]}, NumPy {numpy.__version__}, SciPy {scipy.__version__}")')"
