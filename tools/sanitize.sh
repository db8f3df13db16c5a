#!/usr/bin/env bash
# Builds rigcal with AddressSanitizer + UndefinedBehaviorSanitizer
# (-DRIGCAL_SANITIZE=ON, gcc's runtimes: nothing beyond tools/install_deps.sh)
# into ./build-asan and runs the unit tests under them. Any memory error,
# leak or undefined behaviour aborts its test, so the run fails.
#   tools/sanitize.sh [ctest args]     e.g. tools/sanitize.sh -R robustness
# Environment: RIGCAL_JOBS (default: nproc) for the build and ctest.
#
# Left out, for time only (both still run in the normal ctest of tools/test.sh):
#  - simulation/*: the Monte Carlo and paper-scenario suites, thousands of Ceres
#    solves over synthetic data that the other suites already cover;
#  - the benchmarks in tools/bench (not tests).
# And install/consumer_project, which builds a project of its own against the installed
# libraries without the sanitizer flags (it runs in tools/test.sh).
# The full-length render fixtures (render/full_*, detection/render_*) run the
# Release build's rigcal (./build/rigcal, when tools/build.sh has made it):
# under ASan each takes minutes. The renderer's own tests still run here.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${RIGCAL_JOBS:-$(nproc)}"
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
[ -f build-asan/CMakeCache.txt ] && generator=()
start=$(date +%s)
renderer=""
[ -x build/rigcal ] && renderer="$PWD/build/rigcal"
# -g1: line tables and function names, enough for the sanitizers' stack
# traces, and a quicker build than -g's full debug information.
cmake -S . -B build-asan "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRIGCAL_SANITIZE=ON \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
  -DRIGCAL_RENDERER="$renderer"
# The tests and the binary only (tools/bench is not run here).
targets=(all)
if [ -f build-asan/build.ninja ]; then
  mapfile -t targets < <(ninja -C build-asan -t targets all |
    sed -n 's/^\([a-z0-9_]*_test\): phony$/\1/p' | grep -v -e '^simulation_' -e '^cmake_')
  targets+=(rigcal)
fi
cmake --build build-asan --parallel "$jobs" --target "${targets[@]}"
# detect_leaks: LeakSanitizer too. ODR checks off: OpenCV and Ceres are
# uninstrumented system libraries. UBSan prints the stack and aborts.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:detect_odr_violation=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$PWD/tools/lsan.supp:print_suppressions=0"
ctest --test-dir build-asan --output-on-failure --parallel "$jobs" --timeout 1200 \
  -E '^(simulation|install)/' "$@"
echo "sanitize: finished in $(( $(date +%s) - start )) s"
