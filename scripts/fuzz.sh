#!/usr/bin/env bash
# Builds the libFuzzer harnesses of fuzz/ (clang, -fsanitize=fuzzer,address,undefined plus the
# clang-only UBSan checks of cmake/Sanitizers.cmake) and runs each for a fixed time on its seed
# corpus (fuzz/seeds.sh) with its generated dictionary (fuzz/dict.sh). Fails if any harness finds
# a crash, a sanitizer report, a leak, an uncaught exception, a timeout or an out-of-memory; the
# input is kept under BUILD/fuzz-artifacts/HARNESS/. fuzz/README.md.
#
# Usage: scripts/fuzz.sh [SECONDS [HARNESS...]]     (default 60 s each, every harness)
# Environment: ACSROUTE_FUZZ_BUILD  build directory (default build-fuzz; scripts/test.sh passes
#                                   its clang sanitizer build, which has the harnesses already)
#              ACSROUTE_FUZZ_FLAGS  extra libFuzzer flags (e.g. -jobs=2 -workers=2)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
build="${ACSROUTE_FUZZ_BUILD:-build-fuzz}"

if [ ! -f "$build/CMakeCache.txt" ]; then
  launcher=()
  if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
  cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug \
    -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DACSROUTE_WERROR=ON -DACSROUTE_SANITIZE=ON \
    -DACSROUTE_FUZZ=ON -DACSROUTE_BUILD_TESTS=OFF -DACSROUTE_BUILD_BENCH=OFF "${launcher[@]}"
fi
if [ $# -gt 0 ]; then
  harnesses=("$@")
else
  read -r -a harnesses < <(sed -n 's/^ACSROUTE_FUZZ_HARNESSES:INTERNAL=//p' "$build/CMakeCache.txt" |
    tr ';' ' ')
  if [ ${#harnesses[@]} -eq 0 ]; then  # not cached: ask the build
    mapfile -t harnesses < <(ls fuzz/fuzz_*.cpp | sed 's|fuzz/fuzz_\(.*\)\.cpp|\1|')
  fi
fi
cmake --build "$build" -j2 --target "${harnesses[@]/#/fuzz_}"

# Limits per input: 10 s and 2 GB (a larger single allocation counts as out-of-memory too). Inputs
# up to 64 KiB: enough for every shipped file and for deep nesting, and each execution stays short.
flags=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536
  -print_final_stats=1 -use_value_profile=1)
# Leak checking on; UBSan reports are fatal already (-fno-sanitize-recover=all).
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

failed=()
printf '%-10s %10s %10s %8s %s\n' harness execs execs/s status artifacts >"$build/fuzz-summary.txt"
for h in "${harnesses[@]}"; do
  corpus="$build/fuzz-corpus/$h"  # grows across runs of this build directory
  artifacts="$build/fuzz-artifacts/$h"
  mkdir -p "$corpus" "$artifacts"
  bash fuzz/seeds.sh "$h" | xargs -r cp -t "$corpus" --
  bash fuzz/dict.sh "$h" >"$build/fuzz-$h.dict"
  log="$build/fuzz-$h.log"
  echo "== fuzz $h: ${seconds} s ($(ls "$corpus" | wc -l) corpus files, log $log)"
  status=ok
  # shellcheck disable=SC2086  # ACSROUTE_FUZZ_FLAGS is a list of flags
  if ! "$build/fuzz/fuzz_$h" "${flags[@]}" -dict="$build/fuzz-$h.dict" \
    -artifact_prefix="$artifacts/" ${ACSROUTE_FUZZ_FLAGS:-} "$corpus" >"$log" 2>&1; then
    status=FAILED
    failed+=("$h")
    grep -E '^(==[0-9]+==ERROR|SUMMARY|.*runtime error|.*uncaught exception|.*terminate called)' \
      "$log" | head -20 || true
    grep -E 'Test unit written to|artifact_prefix' "$log" | tail -2 || true
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  printf '%-10s %10s %10s %8s %s\n' "$h" "${execs:-?}" "${rate:-?}" "$status" \
    "$(ls "$artifacts" | wc -l)" | tee -a "$build/fuzz-summary.txt"
done
cat "$build/fuzz-summary.txt"
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: FAILED: ${failed[*]} (inputs under $build/fuzz-artifacts/; reproduce with" \
    "$build/fuzz/fuzz_HARNESS FILE)" >&2
  exit 1
fi
echo "fuzz: all ${#harnesses[@]} harnesses clean for ${seconds} s each"
