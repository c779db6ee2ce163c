#!/usr/bin/env bash
# Determinism (issue 12): the results do not depend on the compiler nor on the thread count.
# Runs, with each given build and with 1 and 2 threads, `check --json`, `tune --json` and
# `simulate --json` on the paper scenario and `batch` on 8 candidates of the example route set
# (--shard 0/3), canonicalises the JSON (tests/determinism/json_canon.cpp: sorted members,
# shortest round-trip numbers, results.jsonl lines sorted since they are written in completion
# order) and requires every output, exit code included, to be byte-identical across thread counts
# and across the builds. Timing keys are the only ones removed: see timing_keys below.
#
# Usage: scripts/determinism.sh BUILD [OTHER_BUILD]    e.g. build build-clang (scripts/test.sh)
# Exit: 0 identical, 1 a difference (shown as a diff), 2 usage or a build lacking a binary.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -lt 1 ] || [ $# -gt 2 ]; then
  echo "usage: scripts/determinism.sh BUILD [OTHER_BUILD]" >&2
  exit 2
fi
# The keys whose values are wall-clock measurements, removed at any depth before comparing:
#   time_s    tune --json solvers[].time_s and tuning.solvers[].time_s (each solver's run time)
#   timing_s  tune --json timing_s (wall time of check, tune, simulate)
timing_keys=(time_s timing_s)
drop=()
for k in "${timing_keys[@]}"; do drop+=(--drop "$k"); done

scenario=scenarios/paper-l1000.json
run_build() {  # BUILD: writes BUILD/determinism/threads-T/*
  local build="$1" t bin canon out rc
  bin="$build/acsroute"
  canon="$build/tests/determinism/acsroute_json_canon"
  for f in "$bin" "$canon"; do
    [ -x "$f" ] || { echo "determinism: $f missing (build it first)" >&2; exit 2; }
  done
  for t in 1 2; do
    out="$build/determinism/threads-$t"
    rm -rf "$out"
    mkdir -p "$out/raw"
    for cmd in check tune simulate; do
      rc=0
      OMP_NUM_THREADS=$t "$bin" "$cmd" "$scenario" --json >"$out/raw/$cmd.json" || rc=$?
      echo "$rc" >"$out/$cmd.exit"
      "$canon" "${drop[@]}" "$out/raw/$cmd.json" >"$out/$cmd.json"
    done
    rc=0
    "$bin" batch scenarios/batch-example.jsonl --base "$scenario" --out "$out/raw/batch" \
      --threads "$t" --shard 0/3 >/dev/null 2>&1 || rc=$?
    echo "$rc" >"$out/batch.exit"
    "$canon" --jsonl "${drop[@]}" "$out/raw/batch/results.jsonl" >"$out/batch-results.jsonl"
    sort "$out/raw/batch/summary.csv" >"$out/batch-summary.csv"
  done
}
compare() {  # DIR_A DIR_B WHAT
  if ! diff -r -x raw "$1" "$2"; then
    echo "determinism: $3 differ ($1 vs $2)" >&2
    exit 1
  fi
}
for build in "$@"; do
  run_build "$build"
  compare "$build/determinism/threads-1" "$build/determinism/threads-2" \
    "1 and 2 threads of $build"
done
if [ $# -eq 2 ]; then
  compare "$1/determinism/threads-1" "$2/determinism/threads-1" "the builds $1 and $2"
fi
echo "determinism: identical across ${*} and 1/2 threads ($(ls "$1/determinism/threads-1" | grep -vc raw) outputs)"
