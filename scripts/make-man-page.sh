#!/usr/bin/env bash
# Generates the man page acsroute.1 from the program's own help (Debian's help2man): the main
# --help and --version, then one subsection per subcommand with its --help (options, exit codes,
# an example), so the page says what the program does, and nothing the program does not.
# Usage: bash scripts/make-man-page.sh ACSROUTE_BIN OUT.1   (the build runs it: CMakeLists.txt)
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: $0 ACSROUTE_BIN OUT.1" >&2
  exit 2
fi
bin="$1"
out="$2"
command -v help2man >/dev/null || { echo "make-man-page: help2man is missing (Debian: help2man)" >&2; exit 2; }
inc="$(mktemp)"
trap 'rm -f "$inc" "$out.partial"' EXIT
# roff-safe verbatim text: backslashes doubled, a leading '.' or "'" protected.
verbatim() { sed -e 's/\\/\\e/g' -e "s/^\([.']\)/\\\\\&\1/"; }
{
  echo "[COMMANDS]"
  for c in $("$bin" --help | awk '/^Subcommands:/ { on = 1; next } on && NF { print $1 }'); do
    echo ".SS $c"
    echo ".nf"
    "$bin" "$c" --help | sed 1d | sed -E "s#^Usage: [^ ]*acsroute#Usage: acsroute#" | verbatim
    echo ".fi"
  done
  echo "[FILES]"
  echo "Scenario files are JSON; their format is docs/scenario-format.md in the source tree, and"
  echo ".B acsroute schema"
  echo "prints its JSON Schema."
  echo "[SEE ALSO]"
  echo "The documentation in docs/ of the source tree (docs/cli.md: every command and option)."
  echo "Method: Mashtakov & Tkachev, Effect of disturbances on attitude precision of the remote"
  echo "sensing satellite, Keldysh Institute preprint 18, 2016."
} >"$inc"
# The date comes from SOURCE_DATE_EPOCH when set (help2man honours it): reproducible pages.
help2man --no-info --no-discard-stderr --section 1 --include "$inc" \
  --name "route-imaging feasibility and ACS design sizing for push-broom satellites" \
  --output "$out.partial" "$bin"
mv "$out.partial" "$out"
