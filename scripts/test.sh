#!/usr/bin/env bash
# Builds and runs the whole test suite: formatting check, a Release build with warnings as
# errors (GCC), the install rules checked with a consumer project against the installed package
# (scripts/check-install.sh, from that build), a Slurm job array of the example batch merged and
# compared with an unsharded run (scripts/slurm-test.sh), the CZML output read by CesiumJS in headless
# Chromium (scripts/cesium-test.sh), then the same tests built by clang with
# AddressSanitizer + UndefinedBehaviorSanitizer (plus clang's float-cast-overflow and
# implicit-conversion checks, cmake/Sanitizers.cmake) and libFuzzer instrumentation, the
# determinism check across the two compilers and thread counts (scripts/determinism.sh), and
# every fuzz harness of that build for 5 s (scripts/fuzz.sh). About 25 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh

echo "== clang-format check"
git ls-files -- '*.cpp' '*.hpp' | xargs clang-format --dry-run -Werror

# The report tests must find chromium and xmllint here (installed above), not skip.
export ACSROUTE_REQUIRE_TOOLS=1

echo "== Release build + tests"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DACSROUTE_WERROR=ON
cmake --build build -j2
ctest --test-dir build --output-on-failure -j2 --timeout 300

echo "== install + consumer project"
bash scripts/check-install.sh build  # reuses the Release build

echo "== Slurm: the example batch as a job array on a single-node cluster, merged"
# Exit 3: the cluster could not start on this machine (its daemons' logs are above). That is
# reported as loudly as it gets, but does not fail the suite: whether the CI machine can run
# slurmd (cgroup filesystem, systemd) is not known yet. Any wrong result (exit 1) fails it.
slurm_rc=0
bash scripts/slurm-test.sh build || slurm_rc=$?
if [ "$slurm_rc" -eq 3 ]; then
  printf '\n%s\n%s\n%s\n\n' "!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!" \
    "!!! THE SLURM TEST DID NOT RUN: Slurm cannot start on this machine (see above)" \
    "!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!" >&2
elif [ "$slurm_rc" -ne 0 ]; then
  exit "$slurm_rc"
fi

echo "== Cesium: the CZML output loaded by CesiumJS in headless Chromium"
bash scripts/cesium-test.sh build

# One clang build serves the sanitizer suite and the fuzzers: every target is instrumented with
# -fsanitize=fuzzer-no-link and the harnesses link into it (GCC's own ASan/UBSan build is left
# out: clang's checks are a superset, and GCC's warnings are covered by the Release build).
echo "== clang ASan/UBSan build + tests (+ fuzz harnesses)"
cmake -S . -B build-clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DACSROUTE_WERROR=ON -DACSROUTE_SANITIZE=ON -DACSROUTE_FUZZ=ON \
  -DACSROUTE_BUILD_BENCH=OFF
cmake --build build-clang -j2
# halt_on_error=1 also makes the recoverable implicit-conversion checks fatal.
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-clang --output-on-failure -j2 --timeout 600

echo "== determinism: GCC Release vs clang, 1 and 2 threads"
bash scripts/determinism.sh build build-clang

echo "== fuzz: every harness 5 s"
ACSROUTE_FUZZ_BUILD=build-clang bash scripts/fuzz.sh 5

echo "== benchmarks build (smoke run)"
./build/acsroute_bench --benchmark_min_time=0.01 >/dev/null
echo "all tests passed"
