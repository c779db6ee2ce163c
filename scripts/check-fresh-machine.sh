#!/usr/bin/env bash
# Checks the README's set-up on a truly fresh Debian 12: builds a minimal Debian 12 (debootstrap
# --variant=minbase: apt and nothing else, no compiler, no CMake, no git) in a temporary directory,
# clones this repository into it, and runs both README commands inside it with chroot:
#   1. bash scripts/run-paper.sh   (installs the dependencies, builds, runs the main job)
#   2. bash scripts/test.sh        (builds and runs the whole test suite)
# Prints how long each step took. Not part of CI: it downloads ~1 GB of packages and takes
# about an hour on two cores. Cleans up (unmounts, removes the directory) on exit, error or
# interrupt.
#
# Usage (as root, on a Debian or Ubuntu host with network access to a Debian mirror):
#   bash scripts/check-fresh-machine.sh [--keep] [--ref REF] [--mirror URL] [--only-paper]
#     --keep        keep the chroot afterwards (its path is printed) instead of removing it
#     --ref REF     the commit to check (default HEAD of this repository; must be committed:
#                   the chroot gets a clone, not the working tree)
#     --mirror URL  Debian mirror (default http://deb.debian.org/debian)
#     --only-paper  run only command 1 (the main job)
set -euo pipefail

repo_root="$(cd "$(dirname "$0")/.." && pwd)"
keep=0
ref=HEAD
mirror=http://deb.debian.org/debian
only_paper=0
while [ $# -gt 0 ]; do
  case "$1" in
    --keep) keep=1 ;;
    --ref) ref="$2"; shift ;;
    --mirror) mirror="$2"; shift ;;
    --only-paper) only_paper=1 ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    *) echo "check-fresh-machine: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

if [ "$(id -u)" -ne 0 ]; then
  echo "check-fresh-machine: must run as root (debootstrap, mount, chroot)" >&2
  exit 2
fi
if ! command -v debootstrap >/dev/null 2>&1; then
  echo "check-fresh-machine: installing debootstrap"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends debootstrap
fi
commit="$(git -C "$repo_root" rev-parse --verify "$ref^{commit}")"

root="$(mktemp -d /var/tmp/acsroute-fresh.XXXXXX)"
# mktemp makes the directory 0700; as the chroot's / it must be 0755 like a real machine's, or
# no user but root can reach /bin/sh inside it (munge's postinst runs `su munge -s /bin/sh` and
# failed with "Permission denied"; apt's _apt sandbox user could not reach its cache either).
chmod 0755 "$root"
mounted=()

cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  # Unmount in reverse order; lazily if something inside still holds a mount.
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do
    umount "${mounted[i]}" 2>/dev/null || umount -l "${mounted[i]}" 2>/dev/null || true
  done
  # Never remove while anything is still mounted below the root: a bind-mounted /dev would be
  # deleted on the host.
  if grep -q " $root/" /proc/mounts; then
    echo "check-fresh-machine: mounts remain under $root; not removing it" >&2
    grep " $root/" /proc/mounts >&2
  elif [ "$keep" -eq 1 ]; then
    echo "check-fresh-machine: kept $root"
  else
    rm -rf --one-file-system "$root"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'echo "check-fresh-machine: interrupted" >&2; exit 130' INT TERM

bind() {  # bind SRC DEST-INSIDE-ROOT [mount options...]
  local src="$1" dest="$root$2"
  shift 2
  mkdir -p "$dest"
  mount "$@" "$src" "$dest"
  mounted+=("$dest")
}

elapsed() { local s=$1; printf '%dm%02ds' $((s / 60)) $((s % 60)); }
declare -A took

step_start=$SECONDS
echo "== debootstrap bookworm (minbase) into $root"
debootstrap --variant=minbase bookworm "$root" "$mirror" >"$root.debootstrap.log" 2>&1 || {
  tail -20 "$root.debootstrap.log" >&2
  rm -f "$root.debootstrap.log"
  exit 1
}
rm -f "$root.debootstrap.log"
# A fresh Debian 12 installation also has the updates and security suites.
cat >"$root/etc/apt/sources.list" <<EOF
deb $mirror bookworm main
deb $mirror bookworm-updates main
deb http://deb.debian.org/debian-security bookworm-security main
EOF
cp /etc/resolv.conf "$root/etc/resolv.conf"
took[debootstrap]=$((SECONDS - step_start))

echo "== clone $commit"
# The chroot has no git (nor anything else); clone from the host, as a user would have done
# before running the README's commands. The clone's origin is this repository's path.
git clone -q --no-local "$repo_root" "$root/root/acsroute"
git -C "$root/root/acsroute" checkout -q "$commit"

bind proc /proc -t proc
bind sysfs /sys -t sysfs
# A real machine has its cgroup filesystem under /sys/fs/cgroup (slurmd needs it); a fresh
# sysfs mount has none, so the host's is bound in, with its submounts (unmounted lazily).
if mountpoint -q /sys/fs/cgroup; then bind /sys/fs/cgroup /sys/fs/cgroup --rbind; fi
bind /dev /dev --bind
bind devpts /dev/pts -t devpts
bind tmpfs /dev/shm -t tmpfs

run_in_root() {  # run_in_root NAME COMMAND
  local name="$1" cmd="$2" start=$SECONDS
  echo "== [$name] $cmd"
  if ! chroot "$root" /usr/bin/env -i HOME=/root TERM=dumb PATH=/usr/sbin:/usr/bin:/sbin:/bin \
    LANG=C.UTF-8 /bin/bash -c "cd /root/acsroute && $cmd" 2>&1 | sed "s/^/[$name] /"; then
    took[$name]=$((SECONDS - start))
    echo "check-fresh-machine: '$cmd' FAILED after $(elapsed "${took[$name]}")" >&2
    return 1
  fi
  took[$name]=$((SECONDS - start))
  echo "== [$name] passed in $(elapsed "${took[$name]}")"
}

# The chroot's bash has pipefail off: take the command's status, not sed's.
run_status=0
run_in_root paper "set -o pipefail; bash scripts/run-paper.sh" || run_status=1
if [ "$run_status" -eq 0 ]; then
  ls "$root/root/acsroute/reports/paper-l1000.html" >/dev/null
  if [ "$only_paper" -eq 0 ]; then
    run_in_root test "set -o pipefail; bash scripts/test.sh" || run_status=1
  fi
fi

echo "== summary (commit $commit)"
for k in debootstrap paper test; do
  [ -n "${took[$k]:-}" ] && echo "  $k: $(elapsed "${took[$k]}")"
done
if [ "$run_status" -ne 0 ]; then
  echo "check-fresh-machine: FAILED" >&2
  exit 1
fi
echo "check-fresh-machine: both README commands passed on a fresh Debian 12"
