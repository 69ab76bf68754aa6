#!/usr/bin/env bash
# Times glyphtrace's full Renderer against Tachyon 0.99b6 (/usr/bin/tachyon) on the same spheres,
# camera, resolution, samples and thread count. `bench_glyphs --tachyon DIR` builds the scene,
# renders it with tracer/renderer.h (1 sample per pixel, AO only, AO rays unbounded as Tachyon's
# are) and writes DIR/scene.dat, the same scene in Tachyon's language; this script then runs
# tachyon on that file. Runs alternate (glyphtrace, tachyon, glyphtrace, ...) because the machine
# is shared. docs/performance.md explains how the two scenes are matched and what differs.
#
#   bench/compare_tachyon.sh [--glyphs N] [--width W] [--height H] [--ao-samples S]
#                            [--threads T] [--reps R] [--out DIR] [--bench PATH] [--quick]
#
# Defaults: 1000000 glyphs, 1920x1080, 16 AO samples, `nproc` threads, 3 runs, output in
# /tmp/glyphtrace-tachyon, bench binary build-bench/bin/bench_glyphs (relative to the repository).
set -euo pipefail

repo=$(cd "$(dirname "$0")/.." && pwd)
bench="$repo/build-bench/bin/bench_glyphs"
out=/tmp/glyphtrace-tachyon
glyphs=1000000
width=1920
height=1080
ao=16
threads=$(nproc)
reps=3

while [[ $# -gt 0 ]]; do
  case "$1" in
    --glyphs) glyphs=$2; shift 2 ;;
    --width) width=$2; shift 2 ;;
    --height) height=$2; shift 2 ;;
    --ao-samples) ao=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --reps) reps=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --bench) bench=$2; shift 2 ;;
    --quick) glyphs=64000; width=320; height=180; ao=8; shift ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "compare_tachyon.sh: unknown option $1" >&2; exit 2 ;;
  esac
done

command -v tachyon >/dev/null || { echo "compare_tachyon.sh: tachyon not found" >&2; exit 1; }
[[ -x "$bench" ]] || { echo "compare_tachyon.sh: no $bench (build target bench_glyphs)" >&2; exit 1; }
mkdir -p "$out"

now() { date +%s.%N; }
# key=value from bench_glyphs; "Label: N seconds" from tachyon.
kv() { sed -n "s/^$1=//p" "$2"; }
tach() { sed -n "s/^ *$1: *\([0-9.]*\) seconds.*/\1/p" "$2"; }
# best (smallest) and median of the numbers on stdin, "best / median"
stat() { sort -g | awk '{v[NR]=$1} END {printf "%8.3f / %8.3f", v[1], v[int(NR/2)+1]}'; }

common=(--glyphs "$glyphs" --width "$width" --height "$height" --ao-samples "$ao"
        --threads "$threads")
: > "$out/runs.tsv"
for r in $(seq 1 "$reps"); do
  dat=(); [[ $r -gt 1 ]] && dat=(--no-dat)
  "$bench" --tachyon "$out" "${common[@]}" --reps 1 --ao-distance inf "${dat[@]}" > "$out/glyphtrace.$r.txt"
  t0=$(now)
  tachyon "$out/scene.dat" -numthreads "$threads" -aasamples 0 -format TARGA \
    -o "$out/tachyon.tga" > "$out/tachyon.$r.txt" 2>&1
  t1=$(now)
  g="$out/glyphtrace.$r.txt"; t="$out/tachyon.$r.txt"
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' \
    "$(kv glyphtrace_build_best "$g")" "$(kv glyphtrace_render_best "$g")" \
    "$(tach 'Scene Parsing Time' "$t")" "$(tach 'Preprocessing Time' "$t")" \
    "$(tach 'Ray Tracing Time' "$t")" "$(tach 'Image I\/O Time' "$t")" \
    "$(echo "$t1 - $t0" | bc -l)" >> "$out/runs.tsv"
done
# glyphtrace with its own default, bounded AO (4 x glyph size = 2 world units), for context.
"$bench" --tachyon "$out/bounded" "${common[@]}" --reps "$reps" --ao-distance 2 --no-dat \
  > "$out/glyphtrace.bounded.txt"

col() { cut -f"$1" "$out/runs.tsv"; }
sum() { paste -d+ <(col "$1") <(col "$2") | bc -l; }
g1="$out/glyphtrace.1.txt"
tachyon_version=$( (tachyon -version 2>&1 || true) | head -1 | sed "s/  */ /g; s/^ //")
echo "glyphtrace vs Tachyon: $(kv glyphs "$g1") spheres, ${width}x${height}, 1 sample/pixel,"
echo "  $ao AO rays per hit (unbounded), $threads threads, $reps alternating runs; $tachyon_version"
echo "  machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), nproc $(nproc), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo
printf '  %-44s %s\n' "seconds (best / median)" ""
printf '  %-44s %s\n' "glyphtrace BVH build" "$(col 1 | stat)"
printf '  %-44s %s\n' "glyphtrace render (Renderer::render)" "$(col 2 | stat)"
printf '  %-44s %s\n' "glyphtrace build + render" "$(sum 1 2 | stat)"
printf '  %-44s %s\n' "tachyon scene parsing (.dat)" "$(col 3 | stat)"
printf '  %-44s %s\n' "tachyon preprocessing (grid build)" "$(col 4 | stat)"
printf '  %-44s %s\n' "tachyon ray tracing" "$(col 5 | stat)"
printf '  %-44s %s\n' "tachyon image I/O" "$(col 6 | stat)"
printf '  %-44s %s\n' "tachyon preprocessing + ray tracing" "$(sum 4 5 | stat)"
printf '  %-44s %s\n' "tachyon process wall time" "$(col 7 | stat)"
echo
echo "  ratios, Tachyon time / glyphtrace time (> 1: glyphtrace is faster);"
echo "  best Tachyon / best glyphtrace, then the median of the per-run ratios:"
# $1: file of "tachyon glyphtrace" pairs, one run a line
ratios() {
  local best median
  best=$(awk 'NR == 1 || $1 < t {t = $1} NR == 1 || $2 < g {g = $2} END {print t / g}' "$1")
  median=$(awk '{print $1 / $2}' "$1" | sort -g | awk '{v[NR]=$1} END {print v[int(NR/2)+1]}')
  printf '%8.3f / %8.3f' "$best" "$median"
}
paste <(col 5) <(col 2) > "$out/pairs.trace.tsv"
paste <(sum 4 5) <(sum 1 2) > "$out/pairs.total.tsv"
printf '  %-44s %s\n' "ray tracing / render" "$(ratios "$out/pairs.trace.tsv")"
printf '  %-44s %s\n' "(preprocessing + tracing) / (build + render)" "$(ratios "$out/pairs.total.tsv")"
echo
echo "  glyphtrace rays traced per render: $(kv glyphtrace_rays "$g1") (incl. one extra AOV ray per pixel)"
echo "  glyphtrace with its default AO distance (2.0): render $(kv glyphtrace_render_best "$out/glyphtrace.bounded.txt") s best, $(kv glyphtrace_render_median "$out/glyphtrace.bounded.txt") s median"
if command -v oiiotool >/dev/null; then
  ga=$(oiiotool "$out/glyphtrace.exr" --printstats 2>/dev/null | sed -n 's/^ *Stats Avg: \([0-9.]*\) .*/\1/p')
  ta=$(oiiotool "$out/tachyon.tga" --printstats 2>/dev/null | sed -n 's/^ *Stats Avg: \([0-9.]*\) .*/\1/p')
  oiiotool "$out/tachyon.tga" -o "$out/tachyon.png" 2>/dev/null || true
  echo "  mean linear pixel value (red): glyphtrace $ga, tachyon $(awk -v a="$ta" 'BEGIN {printf "%.6f", a / 255}') (8-bit, clamped)"
  echo "  images: $out/glyphtrace.png $out/tachyon.png"
fi
