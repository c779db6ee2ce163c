#!/usr/bin/env bash
# Prints the seed corpus of one fuzz harness, one file a line: the shipped inputs of its kind
# (scenarios/, tests/data/), the malformed-input corpus (tests/data/malformed/, if present: every
# harness gets all of it, the wrong kinds are cheap) and the fixed crashers of
# fuzz/crashers/HARNESS/ (regressions; the open ones wait in fuzz/crashers/open/, fuzz/README.md).
# Usage: fuzz/seeds.sh HARNESS
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
h="${1:?usage: fuzz/seeds.sh HARNESS}"
cd "$root"
{
  case "$h" in
    scenario) ls scenarios/*.json tests/data/scenario/*.json ;;
    geojson) ls tests/data/geojson/*.geojson tests/data/scenario/routes/*.geojson ;;
    route_set) ls scenarios/*.jsonl tests/data/geojson/*.geojson ;;
    sweep) ls scenarios/gains-example.json ;;
    cli) ls fuzz/seeds/cli/* ;;
    *) echo "fuzz/seeds.sh: unknown harness $h" >&2; exit 2 ;;
  esac
  if [ "$h" != cli ] && [ -d tests/data/malformed ]; then
    find tests/data/malformed -type f -size -64k | sort
  fi
  if [ -d "fuzz/crashers/$h" ]; then find "fuzz/crashers/$h" -type f | sort; fi
} | sed "s|^|$root/|"
