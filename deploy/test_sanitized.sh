#!/usr/bin/env bash
# The unit tests under AddressSanitizer (with LeakSanitizer) and UndefinedBehaviorSanitizer
# (docs/ROBUSTNESS.md, "Sanitizers"). Configures build-asan with FDI_SANITIZE=address,undefined
# (every target of the project instrumented, no benchmarks), builds it and runs the GoogleTest
# suite with CTest. The multi-process scripts of tests/integration (CTest names integration.*
# and deploy.*) are left out: they need real multi-process runs at real time, which the
# sanitizers slow down beyond their timing. A sanitizer report fails its test.
#
#   deploy/test_sanitized.sh [--no-setup] [--jobs N] [CTEST ARGS...]
#
#   --no-setup  do not call deploy/setup.sh first
#   --jobs N    parallel compile and test jobs (default: the number of CPUs)
#   the rest goes to ctest (e.g. -R web_server to run some tests only)
#
# Leaks: Fast DDS 2.9 frees some of its singletons' memory after LeakSanitizer looks;
# deploy/lsan.supp names those frames (and nothing of ours). Exit status: ctest's.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
setup=1
jobs=$(nproc)
while [ $# -gt 0 ]; do
  case "$1" in
    -h | --help)
      sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'
      exit 0
      ;;
    --no-setup) setup=0 ;;
    --jobs)
      jobs=$2
      shift
      ;;
    *) break ;;
  esac
  shift
done
[ "$setup" = 1 ] && ./deploy/setup.sh
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DFDI_SANITIZE=address,undefined -DFDI_BUILD_BENCHMARKS=OFF -DFDI_BUILD_TESTS=ON
cmake --build build-asan -j"$jobs"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$top/deploy/lsan.supp:print_suppressions=0
ctest --test-dir build-asan --output-on-failure -j"$jobs" -E '^(integration|deploy)\.' "$@"
