#!/usr/bin/env bash
# Builds rigcal's libFuzzer targets (tools/fuzz/*.cc) with clang, ASan and
# UBSan into ./build-fuzz, and runs each for a bounded time, starting from the
# seed corpora in tests/fuzz_corpus/<name>/ (read only; new inputs collect in
# build-fuzz/corpus/<name>/, crashes in build-fuzz/findings/<target>/).
#   tools/fuzz/run_fuzzers.sh [SECONDS per target, default 60] [TARGET ...]
# Needs clang and libclang-rt-14-dev (libFuzzer). Exit status 1 when any
# target found a crash, leak, timeout or sanitizer report; reproduce one with
#   build-fuzz/<target> build-fuzz/findings/<target>/crash-...
# Environment: RIGCAL_JOBS (default 2) for the build.
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds="${1:-60}"
[ $# -gt 0 ] && shift
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(fuzz_target_yaml fuzz_camchain_yaml fuzz_scene_yaml fuzz_observations_csv fuzz_image_detect fuzz_calibrate)
jobs="${RIGCAL_JOBS:-2}"

generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
[ -f build-fuzz/CMakeCache.txt ] && generator=()
CC="${CC:-clang}" CXX="${CXX:-clang++}" cmake -S tools/fuzz -B build-fuzz "${generator[@]}" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build-fuzz --parallel "$jobs" --target "${targets[@]}"

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
# OpenCV refuses images above this many pixels before allocating them (its
# default, 2^30, would let a 20-byte PGM header ask for 1 GB: over -rss_limit_mb).
export OPENCV_IO_MAX_IMAGE_PIXELS=4000000
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# fontconfig and libltdl keep process-lifetime globals once the report's plots load them
# (fuzz_calibrate): the same suppressions as tools/sanitize.sh.
export LSAN_OPTIONS="suppressions=$PWD/tools/lsan.supp:print_suppressions=0"
failed=0
summary=""
for target in "${targets[@]}"; do
  name="${target#fuzz_}"
  corpus="build-fuzz/corpus/$name"
  findings="build-fuzz/findings/$target"
  mkdir -p "$corpus" "$findings"
  max_len=4096
  [ "$name" = image_detect ] && max_len=100000
  # Multi-frame observation files (a frame of a 6x6 AprilGrid is about 9 KB of rows).
  [ "$name" = observations_csv ] && max_len=65536
  [ "$name" = calibrate ] && max_len=65536
  dict=()
  [ -f "tools/fuzz/$name.dict" ] && dict=(-dict="tools/fuzz/$name.dict")
  log="build-fuzz/$target.log"
  echo "== $target: $seconds s"
  status=0
  "build-fuzz/$target" "$corpus" "tests/fuzz_corpus/$name" "${dict[@]}" \
    -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len="$max_len" \
    -artifact_prefix="$findings/" -print_final_stats=1 >"$log" 2>&1 || status=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  # libFuzzer's final corpus: inputs and total size (seeds included).
  corp=$(grep -E '^#[0-9]+[[:space:]]+DONE' "$log" | grep -o 'corp: [^ ]*' | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1)
  result=ok
  if [ "$status" -ne 0 ]; then
    result="FINDING (exit $status, see $log and $findings/)"
    failed=1
    grep -E 'ERROR|SUMMARY|runtime error|deadly signal' "$log" | head -5 || true
  fi
  summary+=$(printf '%-24s %8s execs %6s exec/s  %-16s %-9s %s' \
    "$target" "${execs:-?}" "${rate:-?}" "${corp:-corp: ?}" "$cov" "$result")$'\n'
done
echo
printf '%s' "$summary"
exit "$failed"
