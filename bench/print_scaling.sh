#!/usr/bin/env bash
# What MPI costs a still on one machine: the same image rendered by plain `glyphtrace render` and
# by `mpirun -np N glyphtrace render` (tracer/distributed.h: rank 0 writes, every rank renders
# tiles), each output compared byte for byte with the plain render's. On one 2-core machine more
# ranks cannot be faster; the ratios to the plain render are the overhead (start-up of every
# rank, each rank preparing the frame and building its BVH, tiles sent to rank 0, the
# oversubscription of the cores). Runs alternate between the configurations, round after round,
# because the machine is shared.
#
#   bench/print_scaling.sh [--width W] [--height H] [--samples S] [--ao-samples A] [--reps R]
#                          [--scene FILE] [--out DIR] [--glyphtrace PATH] [--quick]
#
# Defaults: examples/quake.toml (the default figure) at 1600x1200, 16 samples, 8 AO rays, 1 round,
# output in /tmp/glyphtrace-mpi, binary build-bench/bin/glyphtrace (relative to the repository);
# --quick: 320x240, 4 samples, 4 AO rays. Configurations (threads per rank):
#   plain        glyphtrace render --threads 2            (the reference)
#   np 1 x 2     mpirun -np 1 ... --threads 2             (MPI start-up alone)
#   np 2 x 2     mpirun -np 2 ... --threads 2             (4 render threads on 2 cores)
#   np 2 x 1     mpirun -np 2 ... --threads 1             (2 render threads: not oversubscribed)
#   np 3 x 2     mpirun -np 3 ... --threads 2             (6 render threads)
#   np 3 x 1     mpirun -np 3 ... --threads 1             (3 render threads)
# Every run writes the same output path (the resolved scene, and so the path, is in the image's
# metadata), which is moved aside afterwards. Exit status 1 when any output differs from the
# plain render's bytes or a render fails.
set -euo pipefail

repo=$(cd "$(dirname "$0")/.." && pwd)
glyphtrace="$repo/build-bench/bin/glyphtrace"
scene="$repo/examples/quake.toml"
out=/tmp/glyphtrace-mpi
width=1600
height=1200
samples=16
ao=8
reps=1

while [[ $# -gt 0 ]]; do
  case "$1" in
    --width) width=$2; shift 2 ;;
    --height) height=$2; shift 2 ;;
    --samples) samples=$2; shift 2 ;;
    --ao-samples) ao=$2; shift 2 ;;
    --reps) reps=$2; shift 2 ;;
    --scene) scene=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --glyphtrace) glyphtrace=$2; shift 2 ;;
    --quick) width=320; height=240; samples=4; ao=4; shift ;;
    -h|--help) sed -n '2,24p' "$0"; exit 0 ;;
    *) echo "print_scaling.sh: unknown option $1" >&2; exit 2 ;;
  esac
done

command -v mpirun >/dev/null || { echo "print_scaling.sh: mpirun not found (Debian: openmpi-bin)" >&2; exit 1; }
[[ -x "$glyphtrace" ]] || { echo "print_scaling.sh: no $glyphtrace (build target glyphtrace)" >&2; exit 1; }
mkdir -p "$out"
still="$out/still.png"

# name | ranks (0: no mpirun) | threads per rank
configs=("plain|0|2" "np 1 x 2|1|2" "np 2 x 2|2|2" "np 2 x 1|2|1" "np 3 x 2|3|2" "np 3 x 1|3|1")
render=(render "$scene" -o "$still" -q --width "$width" --height "$height" --samples "$samples"
        --set "lighting.ao.samples=$ao")

# "wall user sys" of a command and everything it waited for (mpirun reaps its ranks), into $1;
# the command's own stderr stays on stderr.
TIMEFORMAT='%R %U %S'
timed() { local file=$1; shift; { time "$@" 2>&4; } 4>&2 2> "$file"; }
# best (smallest) and median of the numbers on stdin, "best / median"
stat() { sort -g | awk '{v[NR]=$1} END {printf "%7.2f / %7.2f", v[1], v[int(NR/2)+1]}'; }
slug() { echo "$1" | tr -d ' '; }

: > "$out/runs.tsv"
failed=0
for r in $(seq 1 "$reps"); do
  for c in "${configs[@]}"; do
    IFS='|' read -r name ranks threads <<< "$c"
    rm -f "$still"
    launch=()
    [[ $ranks -gt 0 ]] && launch=(mpirun --allow-run-as-root --oversubscribe -np "$ranks")
    timed "$out/time.txt" "${launch[@]}" "$glyphtrace" "${render[@]}" --threads "$threads" ||
      { echo "$name: render failed" >&2; failed=1; }
    [[ -f "$still" ]] && mv "$still" "$out/$(slug "$name").$r.png"
    read -r wall user sys < "$out/time.txt"
    printf '%s\t%s\t%s\n' "$name" "$wall" "$(echo "$user + $sys" | bc -l)" >> "$out/runs.tsv"
  done
done

echo "MPI overhead on one machine: $(basename "$scene") at ${width}x${height}, $samples samples, $ao AO rays,"
echo "  $reps alternating round(s); $(mpirun --version 2>&1 | head -1)"
echo "  machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), nproc $(nproc), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "Wall: best / median of the rounds; CPU: user + system of every process of the run, best; ratios"
echo "to plain: best vs best / median of the per-round ratios (CPU: best vs best)."
echo
echo "| configuration | ranks | threads per rank | wall s | wall vs plain | wall - plain, s | CPU s | CPU vs plain | CPU - plain, s | bytes equal to plain |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
column() { awk -F'\t' -v n="$1" -v c="$2" '$1 == n {print $c}' "$out/runs.tsv"; }
plainBest=$(column plain 2 | sort -g | head -1)
plainCpu=$(column plain 3 | sort -g | head -1)
for c in "${configs[@]}"; do
  IFS='|' read -r name ranks threads <<< "$c"
  times=$(column "$name" 2)
  best=$(echo "$times" | sort -g | head -1)
  cpu=$(column "$name" 3 | sort -g | head -1)
  # per-round ratio to the plain render of the same round, then their median
  ratios=$(paste <(column plain 2) <(echo "$times") | awk '{printf "%.6f\n", $2 / $1}')
  same=yes
  for r in $(seq 1 "$reps"); do
    f="$out/$(slug "$name").$r.png"
    if [[ ! -f "$f" ]] || ! cmp -s "$f" "$out/plain.$r.png"; then same=NO; failed=1; fi
  done
  printf '| %s | %s | %s | %s | %5.2f / %5.2f | %+6.2f | %7.2f | %5.2f | %+6.2f | %s |\n' \
    "$name" "${ranks/#0/-}" "$threads" "$(echo "$times" | stat)" "$(echo "$best / $plainBest" | bc -l)" \
    "$(echo "$ratios" | sort -g | awk '{v[NR]=$1} END {print v[int(NR/2)+1]}')" \
    "$(echo "$best - $plainBest" | bc -l)" "$cpu" "$(echo "$cpu / $plainCpu" | bc -l)" \
    "$(echo "$cpu - $plainCpu" | bc -l)" "$same"
done
echo
echo "outputs in $out ($(slug 'np 2 x 2').1.png, ...); runs in $out/runs.tsv"
exit "$failed"
