#!/usr/bin/env bash
# Time against RMSE for glyphtrace's fixed and adaptive AO (lighting.ao.error) and Tachyon's, on
# bench/compare_tachyon.sh's scene (bench_glyphs --tachyon: spheres, 1 sample per pixel, AO only,
# unbounded AO rays), all in one run because the machine is shared. Each renderer is measured
# against its own high-sample reference (adaptive AO converges to fixed sampling's value, so the
# two share glyphtrace's). Times are the rendering phase only: glyphtrace's Renderer::render,
# Tachyon's "Ray Tracing Time"; neither's scene build. Prints the curves and each one's time to
# RMSE 0.01, interpolated log-log between the points that bracket it.
#
#   bench/ao_convergence.sh [--glyphs N] [--width W] [--height H] [--threads T] [--ref S]
#                           [--out DIR] [--bench PATH]
#
# Defaults: 128000 glyphs, 320x240, `nproc` threads, references at 4096 AO rays, output in
# /tmp/glyphtrace-ao-curve, bench binary build-bench/bin/bench_glyphs (relative to the repository).
set -euo pipefail

repo=$(cd "$(dirname "$0")/.." && pwd)
bench="$repo/build-bench/bin/bench_glyphs"
out=/tmp/glyphtrace-ao-curve
glyphs=128000
width=320
height=240
threads=$(nproc)
ref=4096
fixed_samples="4 8 16 32 64 128 256"
adaptive_errors="0.2 0.1 0.07 0.05 0.04 0.03 0.02"
adaptive_max=1024  # lighting.ao.samples with adaptive AO: the most rays a hit may take
adaptive_min=4
tachyon_samples="16 64 256 1024 2048"

while [[ $# -gt 0 ]]; do
  case "$1" in
    --glyphs) glyphs=$2; shift 2 ;;
    --width) width=$2; shift 2 ;;
    --height) height=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --ref) ref=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --bench) bench=$2; shift 2 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "ao_convergence.sh: unknown option $1" >&2; exit 2 ;;
  esac
done

command -v tachyon >/dev/null || { echo "ao_convergence.sh: tachyon not found" >&2; exit 1; }
command -v oiiotool >/dev/null || { echo "ao_convergence.sh: oiiotool not found" >&2; exit 1; }
[[ -x "$bench" ]] || { echo "ao_convergence.sh: no $bench (build target bench_glyphs)" >&2; exit 1; }
mkdir -p "$out"

kv() { sed -n "s/^$1=//p" "$2"; }
common=(--glyphs "$glyphs" --width "$width" --height "$height" --threads "$threads" --reps 1
        --ao-distance inf)
# glyphtrace: $1 = run name, then bench_glyphs options; prints the render seconds.
glyph() {
  local name=$1; shift
  "$bench" --tachyon "$out/$name" "${common[@]}" --no-dat "$@" > "$out/$name.txt"
  kv glyphtrace_render_best "$out/$name.txt"
}
# tachyon at $1 AO samples: the reference run's scene.dat with its SAMPLES line changed.
tach() {
  sed -E "s/^( *SAMPLES ).*/\1$1/" "$out/ref/scene.dat" > "$out/tachyon.$1.dat"
  tachyon "$out/tachyon.$1.dat" -numthreads "$threads" -aasamples 0 -format TARGA \
    -o "$out/tachyon.$1.tga" > "$out/tachyon.$1.txt" 2>&1
  sed -n 's/^ *Ray Tracing Time: *\([0-9.]*\) seconds.*/\1/p' "$out/tachyon.$1.txt"
}
rmse() {
  (oiiotool "$1" --ch R "$2" --ch R --diff 2>&1 || true) | sed -n 's/^ *RMS error = *\([0-9.e+-]*\).*/\1/p'
}

"$bench" --tachyon "$out/ref" "${common[@]}" --ao-samples "$ref" > "$out/ref.txt"
cp "$out/ref/scene.dat" "$out/scene.dat"
tach "$ref" > /dev/null
mv "$out/tachyon.$ref.tga" "$out/tachyon.ref.tga"

: > "$out/curve.tsv"  # renderer, setting, seconds, rmse, AO rays+primary rays
for s in $fixed_samples; do
  t=$(glyph "fixed.$s" --ao-samples "$s")
  printf 'fixed\t%s\t%s\t%s\t%s\n' "samples=$s" "$t" \
    "$(rmse "$out/fixed.$s/glyphtrace.exr" "$out/ref/glyphtrace.exr")" \
    "$(kv glyphtrace_rays "$out/fixed.$s.txt")" >> "$out/curve.tsv"
done
for e in $adaptive_errors; do
  t=$(glyph "adaptive.$e" --ao-samples "$adaptive_max" --ao-error "$e" --ao-min-samples "$adaptive_min")
  printf 'adaptive\t%s\t%s\t%s\t%s\n' "error=$e" "$t" \
    "$(rmse "$out/adaptive.$e/glyphtrace.exr" "$out/ref/glyphtrace.exr")" \
    "$(kv glyphtrace_rays "$out/adaptive.$e.txt")" >> "$out/curve.tsv"
done
for s in $tachyon_samples; do
  t=$(tach "$s")
  # Raw, like glyphtrace's: how Tachyon's random AO rays relate to its reference's (nested
  # prefixes or independent) is not known, so its reference's own error is not taken out.
  printf 'tachyon\t%s\t%s\t%s\t-\n' "samples=$s" "$t" \
    "$(rmse "$out/tachyon.$s.tga" "$out/tachyon.ref.tga")" \
    >> "$out/curve.tsv"
done

echo "AO time against RMSE: $(kv glyphs "$out/ref.txt") spheres, ${width}x${height}, 1 sample/pixel,"
echo "  unbounded AO, $threads threads, references at $ref AO rays; adaptive: samples $adaptive_max,"
echo "  min_samples $adaptive_min; machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load $(cut -d' ' -f1-3 /proc/loadavg)"
printf '  %-9s %-14s %9s %10s %12s\n' renderer setting seconds rmse rays
awk -F'\t' '{printf "  %-9s %-14s %9.3f %10.5f %12s\n", $1, $2, $3, $4, $5}' "$out/curve.tsv"
# Time to RMSE 0.01: log-log interpolation between the bracketing points (or extrapolation
# from the last two, marked "extrapolated").
to001() {
  awk -F'\t' -v r="$1" 'BEGIN {n = 0; a = -1} $1 == r {t[n] = $3; e[n] = $4; n++}
    END {
      for (i = 1; i < n; i++) if ((e[i-1] - 0.01) * (e[i] - 0.01) <= 0) { a = i - 1; break }
      tag = ""; if (a < 0) { a = n - 2; tag = " (extrapolated)" }
      b = a + 1
      f = (log(0.01) - log(e[a])) / (log(e[b]) - log(e[a]))
      printf "%.3f%s", exp(log(t[a]) + f * (log(t[b]) - log(t[a]))), tag
    }' "$out/curve.tsv"
}
tf=$(to001 fixed); ta=$(to001 adaptive); tt=$(to001 tachyon)
echo
echo "  time to RMSE 0.01: fixed $tf s, adaptive $ta s, tachyon $tt s"
awk -v f="${tf%% *}" -v a="${ta%% *}" -v t="${tt%% *}" \
  'BEGIN {printf "  Tachyon / fixed %.2fx, Tachyon / adaptive %.2fx, fixed / adaptive %.2fx\n", t / f, t / a, f / a}'
