#!/usr/bin/env bash
# The README's two commands on a machine that has never seen glyphtrace: a fresh Debian 12
# (bookworm) root made with debootstrap, the commit copied in with `git archive HEAD`, then
#   1. the README's second command (install, Release build and tests, ASan + UBSan build and
#      tests), unchanged,
#   2. with GLYPHTRACE_CI_FUZZ=1, the fuzz step: scripts/fuzz.sh --seconds 30 (every libFuzzer
#      target of fuzz/, 30 s each; off until it has run clean once, docs/reliability.md),
#   3. the README's first command, unchanged, and a check that quake.png is a 1920 x 1080 image
#      that is not one flat colour.
# Each stage's time is printed. .ci/run is this script.
#
#   scripts/fresh-root-check.sh [--keep DIR]
#
# --keep DIR   make the root in DIR (absent or empty) and leave it there afterwards, to look into
#              or to chroot into; without it the root goes in a temporary folder that is removed.
#
# Nothing built or installed on the host reaches the root. Only apt's downloaded .deb files are
# shared (the host's /var/cache/apt/archives is bind-mounted as the root's), which saves
# downloads without hiding a missing package: apt still has to be asked for every one.
# Everything runs in a private mount and PID namespace (unshare), so the mounts (/proc, /sys,
# /dev, /dev/pts, /dev/shm, the apt cache) and every process started inside vanish with it,
# however the run ends: success, failure, Ctrl-C or SIGKILL. Runs as root; the network it needs
# is the Debian package registry (GLYPHTRACE_DEBIAN_MIRROR, default deb.debian.org).
set -euo pipefail

usage() {
  sed -n '/^#   scripts/,/^# --keep/p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
}

mirror="${GLYPHTRACE_DEBIAN_MIRROR:-http://deb.debian.org/debian}"
security_mirror="${GLYPHTRACE_DEBIAN_SECURITY_MIRROR:-http://deb.debian.org/debian-security}"
apt_cache=/var/cache/apt/archives

# The README's fenced commands: the line after "# 1." and the line after "# 2.".
readme_command() {
  awk -v n="$1" '$0 ~ "^# " n "\\." { getline; print; exit }' "$2"
}

stage_start=0
stage_name=""
declare -a stage_report=()
stage() {  # stage NAME: starts timing NAME
  stage_name="$1"
  stage_start=$SECONDS
  printf '\n[fresh-root] ==== %s\n' "$stage_name"
}
stage_done() {  # stage_done [NOTE]: the stage in progress took this long
  local took=$((SECONDS - stage_start))
  stage_report+=("$(printf '%-22s %5d s%s' "$stage_name" "$took" "${1:+  $1}")")
  printf '[fresh-root] ==== %s: %d s%s\n' "$stage_name" "$took" "${1:+ ($1)}"
  stage_name=""
}
report() {  # on exit: every stage's time, the one that failed included
  [ -z "$stage_name" ] || stage_done "FAILED"
  printf '\n[fresh-root] stage times\n'
  local line
  for line in "${stage_report[@]}"; do printf '[fresh-root]   %s\n' "$line"; done
}

# ---- inside the private namespaces -------------------------------------------------------------
if [ "${1:-}" = "--inside" ]; then
  root="$2"
  src="$3"

  # Mounts live only in this namespace; unmount anyway on every exit, innermost first, so a
  # namespace that outlives us (it cannot: we are its init) would hold nothing either.
  mounted=()
  unmount_all() {
    local i
    for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do
      umount "${mounted[$i]}" 2>/dev/null || umount -l "${mounted[$i]}" 2>/dev/null || true
    done
    mounted=()
  }
  trap 'exit 130' INT TERM
  mount_at() {  # mount_at TARGET mount-arguments...
    local target="$1"
    shift
    [ -e "$target" ] || mkdir -p "$target"
    mount "$@" "$target"
    mounted+=("$target")
  }
  # Nothing mounted here propagates back to the host's namespace.
  mount --make-rprivate /

  trap 'unmount_all; report' EXIT

  stage "root (debootstrap)"
  # debootstrap mounts /proc and /sys in the target itself while it works; in this namespace.
  debootstrap --variant=minbase --cache-dir="$apt_cache" bookworm "$root" "$mirror"
  cat >"$root/etc/apt/sources.list" <<EOF
deb $mirror bookworm main
deb $mirror bookworm-updates main
deb $security_mirror bookworm-security main
EOF
  cp /etc/resolv.conf "$root/etc/resolv.conf" 2>/dev/null || true
  # Keep what apt downloads in the shared cache (the minbase root cleans nothing by itself, but
  # say so explicitly: Debian's docker images delete .debs after each install).
  echo 'Binary::apt::APT::Keep-Downloaded-Packages "true";' >"$root/etc/apt/apt.conf.d/10keep-debs"
  mkdir -p "$root/root/glyphtrace"
  (cd "$src" && git archive --format=tar HEAD) | tar -x -C "$root/root/glyphtrace"
  stage_done

  # The commands as the copied README states them.
  readme="$root/root/glyphtrace/README.md"
  second=$(readme_command 2 "$readme")
  first=$(readme_command 1 "$readme")
  [ -n "$first" ] && [ -n "$second" ] || {
    echo "fresh-root-check: README.md has no '# 1.' or '# 2.' command" >&2
    exit 1
  }

  mount_at "$root/proc" -t proc proc
  mount_at "$root/sys" -t sysfs sysfs
  mount_at "$root/dev" --bind /dev
  # A pseudo-terminal instance of the root's own (the progress-bar test runs under script(1)).
  mount_at "$root/dev/pts" -t devpts devpts -o newinstance,ptmxmode=0666,mode=620,gid=5
  mount_at "$root/dev/ptmx" --bind "$root/dev/pts/ptmx"
  mount_at "$root/dev/shm" -t tmpfs tmpfs -o mode=1777  # MPI's shared memory, Mesa
  mount_at "$root/var/cache/apt/archives" --bind "$apt_cache"

  in_root() {  # the command line, as root's login shell would run it in the copied tree
    chroot "$root" /usr/bin/env -i HOME=/root TERM=dumb LANG=C.UTF-8 CI="${CI:-}" \
      PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
      bash -c "cd /root/glyphtrace && $1"
  }
  # Runs a README command part by part (its parts are joined by ' && ', so this is the same
  # command), timing each part as a stage named by `names`.
  run_readme_command() {
    local command="$1"
    shift
    local -a names=("$@")
    local rest="$command" part i=0
    while [ -n "$rest" ]; do
      if [[ "$rest" == *" && "* ]]; then
        part="${rest%% && *}"
        rest="${rest#* && }"
      else
        part="$rest"
        rest=""
      fi
      stage "${names[$i]:-step $((i + 1))}"
      echo "[fresh-root] \$ $part"
      in_root "$part"
      stage_done
      i=$((i + 1))
    done
  }

  run_readme_command "$second" "dependencies" "release configure" "release build" \
    "release tests" "asan configure" "asan build" "asan tests"
  # The fuzz step (issue 17, docs/reliability.md): every libFuzzer target 30 s on its corpus; a
  # finding fails the run, and scripts/fuzz.sh prints its reproducer. Opt-in
  # (GLYPHTRACE_CI_FUZZ=1) until it has run clean here once (docs/reliability.md).
  if [ "${GLYPHTRACE_CI_FUZZ:-0}" = 1 ]; then
    stage "fuzz (30 s a target)"
    in_root "./scripts/fuzz.sh --seconds 30"
    stage_done
  fi
  run_readme_command "$first" "first: dependencies" "first: configure" "first: build" \
    "first: render"

  stage "check quake.png"
  info=$(in_root "identify -format '%w %h %[fx:standard_deviation]' quake.png")
  echo "[fresh-root] quake.png: width height stddev = $info"
  read -r w h sd <<<"$info"
  if [ "$w" != 1920 ] || [ "$h" != 1080 ]; then
    echo "fresh-root-check: quake.png is ${w}x${h}, expected 1920x1080" >&2
    exit 1
  fi
  if ! awk -v s="$sd" 'BEGIN { exit !(s > 0.01) }'; then
    echo "fresh-root-check: quake.png is (nearly) one flat colour (standard deviation $sd)" >&2
    exit 1
  fi
  stage_done
  printf '\n[fresh-root] passed\n'
  exit 0
fi

# ---- on the host --------------------------------------------------------------------------------
keep=""
while [ $# -gt 0 ]; do
  case "$1" in
    --keep)
      [ $# -ge 2 ] || usage
      keep="$2"
      shift 2
      ;;
    -h | --help) usage ;;
    *)
      echo "fresh-root-check: unknown argument '$1'" >&2
      usage
      ;;
  esac
done

[ "$(id -u)" = 0 ] || {
  echo "fresh-root-check: must run as root (debootstrap, chroot, mounts)" >&2
  exit 1
}
src=$(git -C "$(dirname "$0")/.." rev-parse --show-toplevel)

host_needs=()
command -v debootstrap >/dev/null || host_needs+=(debootstrap)
command -v unshare >/dev/null || host_needs+=(util-linux)
if [ ${#host_needs[@]} -gt 0 ]; then
  echo "fresh-root-check: installing ${host_needs[*]} on the host"
  apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${host_needs[@]}"
fi
mkdir -p "$apt_cache/partial"

if [ -n "$keep" ]; then
  mkdir -p "$keep"
  root=$(cd "$keep" && pwd)
  if [ -n "$(ls -A "$root")" ]; then
    echo "fresh-root-check: --keep $keep is not empty; give a new folder (the root must be fresh)" >&2
    exit 2
  fi
else
  root=$(mktemp -d /var/tmp/glyphtrace-fresh-root.XXXXXX)
fi

# Removes the root, but never through a mount: the namespace's mounts are gone once unshare
# returns, and this refuses to delete anything while the host still shows one below the root.
remove_root() {
  [ -z "$keep" ] || return 0
  if grep -qF " $root/" /proc/self/mountinfo || grep -qF " $root " /proc/self/mountinfo; then
    echo "fresh-root-check: something is still mounted under $root; not removing it" >&2
    return 0
  fi
  rm -rf --one-file-system "$root"
}
trap remove_root EXIT

echo "[fresh-root] root: $root${keep:+ (kept)}; commit $(git -C "$src" rev-parse --short HEAD)"
total_start=$SECONDS
status=0
# --kill-child: if unshare itself is killed, the namespace's init (and so everything in it) dies.
unshare --mount --pid --fork --kill-child --propagation private \
  bash "$src/scripts/fresh-root-check.sh" --inside "$root" "$src" || status=$?
printf '[fresh-root] total: %d s (%s)\n' $((SECONDS - total_start)) \
  "$([ $status = 0 ] && echo passed || echo "failed, exit $status")"
exit $status
