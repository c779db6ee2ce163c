#!/usr/bin/env bash
# Writes the libFuzzer dictionary of one harness to stdout, generated from the sources so that it
# follows the input formats without upkeep: every identifier-like string literal of the readers
# (the JSON keys and enumerated values they accept: AllowOnly lists, Number("key"), route types),
# the JSON tokens, and numbers at the edges of the double range. For the CLI harness: the option
# and subcommand names of src/cli/. Usage: fuzz/dict.sh HARNESS
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
h="${1:?usage: fuzz/dict.sh HARNESS}"
cd "$root"
literals() {  # FILE...: the string literals that look like a key, a value or an option
  grep -ohE '"(--?)?[A-Za-z_][A-Za-z0-9_.-]*"' "$@" | sort -u
}
case "$h" in
  cli)
    literals src/cli/*.cpp
    printf '%s\n' '"-"' '"--"' '"="' '"1/2"' '"nan"' '"inf"' '"-1"' '"1e999"'
    exit 0
    ;;
  # The scenario's keys and choices are declared in scenario_keys.cpp (the loader's tables).
  scenario | sweep) sources=(src/io/scenario.cpp src/io/scenario_keys.cpp src/io/json_reader.cpp
                             src/io/geojson.cpp src/batch/gain_table.cpp src/batch/sweep.cpp) ;;
  geojson) sources=(src/io/geojson.cpp src/io/json_reader.cpp) ;;
  route_set) sources=(src/batch/route_set.cpp src/io/scenario.cpp src/io/scenario_keys.cpp
                      src/io/geojson.cpp src/io/json_reader.cpp) ;;
  *) echo "fuzz/dict.sh: unknown harness $h" >&2; exit 2 ;;
esac
# As JSON strings: "\"route\"" is the 7 bytes "route" with its quotes.
literals "${sources[@]}" | sed 's/^"\(.*\)"$/"\\"\1\\""/'
# JSON structure, and numbers and strings at the edges.
printf '%s\n' '"{"' '"}"' '"["' '"]"' '":"' '","' '"\""' '"true"' '"false"' '"null"' \
  '"-0"' '"1e308"' '"1e-308"' '"4.9e-324"' '"1e999"' '"18446744073709551616"' \
  '"9223372036854775807"' '"\\u0000"' '"\\ud800"' '"\xef\xbb\xbf"' '"\x0a"'
