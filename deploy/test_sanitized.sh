#!/usr/bin/env bash
# The unit tests under AddressSanitizer (with LeakSanitizer) and UndefinedBehaviorSanitizer
# (docs/ROBUSTNESS.md, "Sanitizers"), in the sanitized build that the fuzzers use (build-fuzz/,
# deploy/lib/sanitized_build.sh: clang, ASan + UBSan without recovery on every target): builds
# it and runs the GoogleTest suite with CTest. The multi-process scripts of tests/integration
# (CTest names integration.* and deploy.*) are left out: they need real-time runs of several
# processes, which the sanitizers slow down beyond their timing. A sanitizer report fails its
# test. CI runs this after deploy/fuzz.sh (.ci/run).
#
#   deploy/test_sanitized.sh [--no-setup] [--jobs N] [CTEST ARGS...]
#
#   --no-setup  do not call deploy/setup.sh first
#   --jobs N    parallel compile and test jobs (default: the number of CPUs)
#   the rest goes to ctest (e.g. -R WebServer to run some tests only)
#
# Options: ASAN_OPTIONS new_delete_type_mismatch=0 — Fast DDS 2.9 (Debian's library) deletes a
# participant's RTPSReader through a base of another size (RTPSReader::~RTPSReader from
# WLP::~WLP), which ASan reports and which ends every test that deletes a participant; that
# one check is off, nothing else. Leaks: deploy/lsan.supp names Fast DDS frames whose memory is
# still held at exit (never a frame of ours). Exit status: ctest's.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
# shellcheck source=lib/script.sh
. "$top/deploy/lib/script.sh"
setup=1
jobs=$(nproc)
while [ $# -gt 0 ]; do
  case "$1" in
    -h | --help)
      usage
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
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || { echo "test_sanitized.sh: --jobs takes a positive integer (got '$jobs')" >&2; exit 2; }
[ "$setup" = 1 ] && ./deploy/setup.sh
# shellcheck source=lib/sanitized_build.sh
. "$top/deploy/lib/sanitized_build.sh"
out=$top/build-fuzz
configure_sanitized_build "$top" "$out"
start=$SECONDS
cmake --build "$out" -j"$jobs"
echo "test_sanitized.sh: built in $((SECONDS - start)) s"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:new_delete_type_mismatch=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$top/deploy/lsan.supp:print_suppressions=0
start=$SECONDS
rc=0
ctest --test-dir "$out" --output-on-failure -j"$jobs" --timeout 600 -E '^(integration|deploy)\.' "$@" || rc=$?
echo "test_sanitized.sh: tests ran in $((SECONDS - start)) s, status $rc"
exit $rc
