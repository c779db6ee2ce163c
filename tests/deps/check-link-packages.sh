#!/usr/bin/env bash
# Set-up guard (issue 10): every library file that the build's link lines use must belong to a
# Debian package that scripts/install-deps.sh installs, itself or through the dependencies of the
# packages it names. A library that is present only because some other package happened to pull
# it in (liblapack-dev on the developers' machines) fails this test on any machine.
# Usage: check-link-packages.sh BUILD_DIR     Exit: 0 covered, 1 not covered, 77 not a Debian system.
set -euo pipefail
build_dir="$1"
repo_root="$(cd "$(dirname "$0")/../.." && pwd)"
for tool in dpkg-query dpkg apt-cache gcc; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "check-link-packages: no $tool: not a Debian system, skipped"
    exit 77
  fi
done

# The packages the install script names, and everything installed that they depend on.
mapfile -t listed < <(bash "$repo_root/scripts/install-deps.sh" --list)
declare -A covered
while read -r p; do
  covered["${p%%:*}"]=1
done < <(apt-cache depends --recurse --installed --no-recommends --no-suggests --no-conflicts \
  --no-breaks --no-replaces --no-enhances "${listed[@]}" 2>/dev/null | grep -v '^ ' | sort -u)
for p in "${listed[@]}"; do covered["$p"]=1; done

# owner FILE: the package owning FILE or, for a symlink that no package owns (an alternatives
# link such as liblapack.so), the first owned file along its chain of links.
owner() {
  local f hops=0 out
  f="$(realpath -s "$1")"
  while [ $hops -lt 16 ]; do
    for candidate in "$f" "${f#/usr}" "/usr$f"; do
      if out=$(dpkg -S "$candidate" 2>/dev/null); then
        echo "${out%%:*}" | cut -d, -f1
        return 0
      fi
    done
    [ -L "$f" ] || break
    local target
    target="$(readlink "$f")"
    case "$target" in /*) f="$target" ;; *) f="$(dirname "$f")/$target" ;; esac
    f="$(realpath -s "$f")"
    hops=$((hops + 1))
  done
  return 1
}

mapfile -t link_files < <(find "$build_dir" -name link.txt -path '*CMakeFiles*')
if [ ${#link_files[@]} -eq 0 ]; then
  echo "check-link-packages: no link.txt under $build_dir (build it first)" >&2
  exit 1
fi
declare -A libs
for lt in "${link_files[@]}"; do
  for tok in $(cat "$lt"); do
    case "$tok" in
      -l*)
        name="${tok#-l}"
        f="$(gcc -print-file-name="lib$name.so")"
        [ "$f" = "lib$name.so" ] && f="$(gcc -print-file-name="lib$name.a")"
        libs["$f"]="$tok"
        ;;
      /*.so | /*.so.* | /*.a)
        case "$tok" in "$build_dir"/* | "$(realpath "$build_dir")"/*) continue ;; esac
        libs["$tok"]="$tok"
        ;;
    esac
  done
done

report="$(mktemp)"
trap 'rm -f "$report"' EXIT
status=0
for f in "${!libs[@]}"; do
  if [ "${f#/}" = "$f" ] || [ ! -e "$f" ]; then
    echo "NOT FOUND  ${libs[$f]}: the linker cannot find it ($f)" >>"$report"
    status=1
    continue
  fi
  if ! pkg=$(owner "$f"); then
    echo "UNOWNED    $f: no Debian package owns it (installed by hand?)" >>"$report"
    status=1
    continue
  fi
  if [ -n "${covered[$pkg]:-}" ]; then
    echo "ok         $f ($pkg)" >>"$report"
  else
    echo "NOT LISTED $f belongs to $pkg, which scripts/install-deps.sh does not install" >>"$report"
    status=1
  fi
done
sort "$report"
if [ "$status" -ne 0 ]; then
  echo "check-link-packages: add the packages above to scripts/install-deps.sh" >&2
fi
exit "$status"
