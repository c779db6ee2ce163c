#!/usr/bin/env bash
# Builds and runs the whole test suite: formatting check, a Release build with warnings as
# errors, the install rules checked with a consumer project against the installed package
# (scripts/check-install.sh, from that build), then the same tests built with AddressSanitizer +
# UndefinedBehaviorSanitizer.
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

echo "== ASan/UBSan build + tests"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DACSROUTE_WERROR=ON \
  -DACSROUTE_SANITIZE=ON -DACSROUTE_BUILD_BENCH=OFF
cmake --build build-asan -j2
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j2 --timeout 600

echo "== benchmarks build (smoke run)"
./build/acsroute_bench --benchmark_min_time=0.01 >/dev/null
echo "all tests passed"
