#!/usr/bin/env bash
# Start-up cost of the glyphtrace executable: the CPU time (user + system) of the calls that
# should never load the rendering stack (--version, a subcommand's --help, a usage error), and
# of one that must (a render whose scene file is missing: the commands module loads, then it
# fails), against oiiotool --version, which loads the same OpenImageIO stack (the peer, run in
# the same loop so that a noisy machine affects both alike).
#
#   bench/startup.sh [GLYPHTRACE ...]     default: build/bin/glyphtrace; N=50 runs each
#
# It also prints the dynamic loader's own account (LD_DEBUG=statistics) of `--version`.
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${N:-50}"
[ $# -gt 0 ] || set -- build/bin/glyphtrace

cpu_ms() {  # cpu_ms COMMAND...: mean CPU milliseconds per run of COMMAND over $runs runs
  local TIMEFORMAT='%U %S' t
  t=$( { time (for ((i = 0; i < runs; i++)); do "$@" >/dev/null 2>&1 || true; done); } 2>&1)
  awk -v t="$t" -v n="$runs" 'BEGIN { split(t, a, " "); printf "%.1f", (a[1] + a[2]) * 1000 / n }'
}

peer=$(cpu_ms oiiotool --version)
printf '%-40s %-22s %10s %12s\n' binary call "CPU ms" "/ oiiotool"
for binary in "$@"; do
  for call in "--version" "render --help" "render" "render /nonexistent.toml"; do
    # shellcheck disable=SC2086
    ms=$(cpu_ms "$binary" $call)
    printf '%-40s %-22s %10s %12s\n' "$binary" "$call" "$ms" \
      "$(awk -v a="$ms" -v b="$peer" 'BEGIN { printf "%.3f", a / b }')"
  done
  LD_DEBUG=statistics "$binary" --version 2>&1 >/dev/null |
    sed -n 's/^ *[0-9]*:[[:space:]]*//; /total startup time\|final number of relocations/p' |
    sed "s|^|    $binary --version: |"
done
printf '%-40s %-22s %10s\n' oiiotool "--version (peer)" "$peer"
