#!/usr/bin/env bash
# Proves the README's commands on a minimal Debian 12: builds (or reuses from the cache) a debootstrap
# --variant=minbase bookworm root, clones the commit under test into it and runs each COMMAND there as
# root with a clean environment (env -i), from the clone's top folder. Exits non-zero when anything fails.
#
# usage: scripts/fresh-machine-check.sh [--commit REV] [--keep] [COMMAND...]
#   COMMAND...  default: ./scripts/test.sh ./scripts/demo.sh (the README's test and main commands; the
#               root has no display, so demo.sh runs headless)
#   --commit    what to test (default HEAD of this checkout; uncommitted changes are not tested)
#   --keep      leave the root in place afterwards (its path is printed)
# Environment: STRAPDOWN_FRESH_CACHE, the cache folder (default /var/cache/strapdown-fresh-root): it holds
#   the finished base root as a tarball, so a rerun costs only apt, build and tests. Delete it to start over.
#   STRAPDOWN_FRESH_WORK, where roots are made (default /var/tmp). Both are outside the work tree.
# The mirror is the one the machine's own apt sources name; nothing here names a host.
set -euo pipefail

repo=$(cd "$(dirname "$0")/.." && pwd)
commit=HEAD
keep=0
commands=()
while [ $# -gt 0 ]; do
  case "$1" in
    --commit) commit=$2; shift 2 ;;
    --keep) keep=1; shift ;;
    -h|--help) sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) commands+=("$1"); shift ;;
  esac
done
[ ${#commands[@]} -eq 0 ] && commands=(./scripts/test.sh ./scripts/demo.sh)

say() { echo "fresh-machine-check: $*" >&2; }
die() { say "FAILED: $*"; exit 1; }

[ "$(id -u)" -eq 0 ] || exec sudo -E "$0" --commit "$commit" $([ $keep -eq 1 ] && echo --keep) "${commands[@]}"

suite=bookworm
arch=$(dpkg --print-architecture)
cache=${STRAPDOWN_FRESH_CACHE:-/var/cache/strapdown-fresh-root}
base_tar=$cache/debian-$suite-minbase-$arch.tar
sha=$(git -C "$repo" rev-parse --verify "$commit^{commit}") || die "no commit '$commit' in $repo"

# The first Debian archive URI of the machine's apt sources (deb822 .sources first, then one-line .list).
mirror() {
  local f uri
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    uri=$(awk '/^URIs:/ {print $2; exit}' "$f")
    case "$uri" in *security*|"") ;; *) echo "$uri"; return 0 ;; esac
  done
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [ -f "$f" ] || continue
    uri=$(awk '$1 == "deb" { for (i = 2; i <= NF; i++) if ($i ~ /^[a-z]+:\/\//) { print $i; exit } }' "$f")
    case "$uri" in *security*|"") ;; *) echo "$uri"; return 0 ;; esac
  done
  return 1
}

work=$(mktemp -d "${STRAPDOWN_FRESH_WORK:-/var/tmp}/strapdown-fresh.XXXXXX")
root=$work/root
mounted=()
# Processes whose root is the fresh root (a command interrupted mid-build leaves compilers behind).
inside() {
  local p r
  for p in /proc/[0-9]*; do
    r=$(readlink "$p/root" 2>/dev/null) || continue
    case "$r" in "$root"|"$root"/*) echo "${p#/proc/}" ;; esac
  done
}
cleanup() {
  local rc=$? m pids
  pids=$(inside)
  if [ -n "$pids" ]; then
    kill $pids 2>/dev/null || true
    sleep 2
    pids=$(inside)
    [ -z "$pids" ] || kill -9 $pids 2>/dev/null || true
  fi
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do
    m=${mounted[i]}
    umount -R "$m" 2>/dev/null || umount -R -l "$m" 2>/dev/null || say "could not unmount $m"
  done
  if [ $keep -eq 1 ]; then say "root kept at $root"; else rm -rf --one-file-system "$work"; fi
  exit $rc
}
trap cleanup EXIT
# On a signal, stop what runs inside the root first, so the pipeline we wait on ends and cleanup runs.
trap 'kill $(inside) 2>/dev/null; exit 130' INT TERM

# 1. The base root: debootstrap once, then from the cache.
if [ -f "$base_tar" ]; then
  say "base root from the cache ($base_tar)"
else
  if ! command -v debootstrap >/dev/null; then
    say "installing debootstrap"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends debootstrap >/dev/null ||
      { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends debootstrap >/dev/null; } ||
      die "cannot install debootstrap"
  fi
  url=$(mirror) || die "no Debian archive in the machine's apt sources (/etc/apt/sources.list*)"
  say "debootstrap --variant=minbase $suite from the machine's mirror $url"
  start=$SECONDS
  debootstrap --variant=minbase "$suite" "$work/base" "$url" >"$work/debootstrap.log" 2>&1 ||
    { tail -20 "$work/debootstrap.log" >&2; die "debootstrap failed (log above)"; }
  # The machine's own sources (with updates and security) and its apt acquire settings, as a fresh
  # install on this network would have them.
  rm -f "$work/base/etc/apt/sources.list"
  cp -a /etc/apt/sources.list "$work/base/etc/apt/" 2>/dev/null || true
  cp -a /etc/apt/sources.list.d/*.sources /etc/apt/sources.list.d/*.list "$work/base/etc/apt/sources.list.d/" 2>/dev/null || true
  for f in /etc/apt/apt.conf.d/*; do
    grep -q '^[[:space:]]*Acquire::' "$f" 2>/dev/null && cp -a "$f" "$work/base/etc/apt/apt.conf.d/"
  done
  chroot "$work/base" apt-get clean
  mkdir -p "$cache"
  tar -C "$work/base" -cf "$base_tar.part" . && mv "$base_tar.part" "$base_tar" || die "cannot write $base_tar"
  rm -rf --one-file-system "$work/base"
  say "base root made in $((SECONDS - start)) s and cached"
fi
mkdir -p "$root"
tar -C "$root" -xf "$base_tar" || die "cannot unpack $base_tar"

# 2. What a booted machine has: /proc, /sys, /dev, name resolution; no services started by packages.
for d in proc sys dev; do
  case $d in
    proc) mount -t proc proc "$root/proc" ;;
    *) mount --rbind "/$d" "$root/$d" && mount --make-rslave "$root/$d" ;;
  esac || die "cannot mount /$d in the root"
  mounted+=("$root/$d")
done
cp -L /etc/resolv.conf "$root/etc/resolv.conf"
printf '#!/bin/sh\nexit 101\n' >"$root/usr/sbin/policy-rc.d" && chmod +x "$root/usr/sbin/policy-rc.d"

# 3. The commit under test, cloned; the shared reference data beside it (read-only) when present, so
#    the tests that use real recordings run too.
dest=/work/strapdown-studio
mkdir -p "$root/work"
git clone --quiet --no-hardlinks "$repo" "$root$dest" || die "git clone failed"
git -C "$root$dest" checkout --quiet --detach "$sha" || die "cannot check out $sha"
if [ -d "$repo/../shared" ]; then
  mkdir -p "$root/work/shared"
  mount --bind "$(cd "$repo/../shared" && pwd)" "$root/work/shared" && mount -o remount,bind,ro "$root/work/shared" &&
    mounted+=("$root/work/shared") || die "cannot mount ../shared read-only in the root"
fi
say "testing $sha in $root (Debian $(cat "$root/etc/debian_version"))"

# 4. Each command as root with a clean environment, logged.
status=0
for cmd in "${commands[@]}"; do
  log=$work/$(basename "$cmd").log
  say "== $cmd"
  start=$SECONDS
  set +e
  # In the background and waited for, so a signal reaches our trap at once (pipefail: the chroot's status).
  chroot "$root" /usr/bin/env -i HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    /bin/bash -c "cd $dest && $cmd" 2>&1 | tee "$log" &
  wait $!
  rc=$?
  set -e
  summary=$(grep -E "tests passed|tests failed out of|No tests were found" "$log" | tail -1 || true)
  say "== $cmd: exit $rc in $((SECONDS - start)) s${summary:+; $summary}"
  [ "$rc" -eq 0 ] || status=1
done
[ $status -eq 0 ] && say "all commands passed on a fresh Debian $(cat "$root/etc/debian_version") root" ||
  say "FAILED: see the output above"
exit $status
