#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, docs/reliability.md) with clang-14 and runs each on its
# corpus for a while. CI (scripts/fresh-root-check.sh) runs `scripts/fuzz.sh --seconds 30` in
# the fresh root after the test suite; the 1-CPU-hour runs of docs/reliability.md are
# `scripts/fuzz.sh --seconds 3600 --jobs 2`.
#
#   scripts/fuzz.sh [--seconds N] [--jobs N] [--build DIR] [TARGET...]
#
# --seconds N  how long each target runs (default 30)
# --jobs N     targets run at once (default: the number of cores)
# --build DIR  the fuzz build (default build-fuzz); configured and built when needed
# TARGET       the targets to run (default all: fuzz/CMakeLists.txt's gt_add_fuzz_target lines)
#
# Each target runs with -rss_limit_mb=2048 -timeout=10: an input that allocates more, or runs
# longer, is a finding, as a crash, a leak or undefined behaviour is. A target's new inputs go to
# DIR/corpus/TARGET (the checked-in fuzz/corpus/TARGET is only read), its findings to
# DIR/findings/TARGET-*. Any finding ends the run with status 1 after printing the reproducer:
# the input (base64 when it is short), and the command that replays it in any build.
# The last lines are a table of each target's coverage (libFuzzer's cov and ft), corpus size and
# executions per second, as docs/reliability.md records them.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=30
jobs=$(nproc)
build=build-fuzz
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    -h | --help) sed -n '/^#   scripts/,/^# TARGET/p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "fuzz.sh: unknown option '$1'" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
all_targets=$(sed -n 's/^gt_add_fuzz_target(\([a-z0-9_]*\) .*/\1/p' fuzz/CMakeLists.txt)
[ ${#targets[@]} -gt 0 ] || mapfile -t targets <<<"$all_targets"
for t in "${targets[@]}"; do
  grep -qx "$t" <<<"$all_targets" || {
    echo "fuzz.sh: no target '$t'; the targets: $(echo $all_targets)" >&2
    exit 2
  }
done

./scripts/install-deps.sh --fuzz
if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release \
    -DGLYPHTRACE_FUZZ=ON -DGLYPHTRACE_BUILD_TESTS=OFF -DGLYPHTRACE_BUILD_BENCH=OFF \
    -DGLYPHTRACE_PYTHON=OFF -DGLYPHTRACE_MPI=OFF
fi
cmake --build "$build" -j"$(nproc)" --target $(printf 'fuzz_%s ' "${targets[@]}")

mkdir -p "$build/corpus" "$build/findings" "$build/logs"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}"
export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"

run_one() {  # run_one TARGET: fuzzes it; its log is $build/logs/TARGET
  local t="$1" dict=()
  case "$t" in scene_parser | scene_render) dict=(-dict=fuzz/scene.dict) ;; esac
  mkdir -p "$build/corpus/$t"
  rm -f "$build/findings/$t-"*
  "$build/bin/fuzz_$t" "${dict[@]}" -rss_limit_mb=2048 -timeout=10 -max_total_time="$seconds" \
    -print_final_stats=1 -artifact_prefix="$build/findings/$t-" \
    "$build/corpus/$t" "fuzz/corpus/$t" >"$build/logs/$t" 2>&1
}

status=0
running=0
for t in "${targets[@]}"; do
  run_one "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n || true
    running=$((running - 1))
  fi
done
wait || true

printf '\n| target | seconds | cov | ft | corpus | exec/s | findings |\n'
printf '|---|---|---|---|---|---|---|\n'
for t in "${targets[@]}"; do
  log="$build/logs/$t"
  # libFuzzer's last status line: "#N DONE cov: C ft: F corp: K/SIZE ... exec/s: E ..."
  line=$(grep -E '^#[0-9]+\s+(DONE|INITED|NEW|REDUCE|pulse)' "$log" | tail -1 || true)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$line")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$line")
  corp=$(sed -n 's/.* corp: \([0-9]*\/[0-9a-zA-Z]*\).*/\1/p' <<<"$line")
  eps=$(sed -n 's/.*stat::average_exec_per_sec: *\([0-9]*\).*/\1/p' "$log")
  findings=$(find "$build/findings" -name "$t-*" -type f | wc -l)
  printf '| `%s` | %s | %s | %s | %s | %s | %s |\n' "$t" "$seconds" "${cov:-?}" "${ft:-?}" \
    "${corp:-?}" "${eps:-?}" "$findings"
  if [ "$findings" -gt 0 ] || ! grep -q '^#[0-9]*\s*DONE' "$log"; then
    status=1
    echo
    echo "fuzz.sh: FINDING in $t (log: $log):"
    grep -E 'ERROR|SUMMARY|runtime error|#[0-9]+ in ' "$log" | head -30
    for f in $(find "$build/findings" -name "$t-*" -type f); do
      echo "reproducer: $f ($(stat -c %s "$f") bytes); replay it with:"
      echo "  build/bin/fuzz_${t}_replay $f    # or $build/bin/fuzz_$t $f"
      if [ "$(stat -c %s "$f")" -le 4096 ]; then
        echo "  its bytes, base64 (base64 -d > input):"
        base64 "$f" | sed 's/^/    /'
      fi
    done
  fi
done
exit "$status"
