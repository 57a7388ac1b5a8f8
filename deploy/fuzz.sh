#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang (build-fuzz/, FDI_BUILD_FUZZERS=ON:
# AddressSanitizer, UndefinedBehaviorSanitizer and libFuzzer's coverage on the project's code;
# the build deploy/test_sanitized.sh runs the unit tests of, deploy/lib/sanitized_build.sh)
# and runs each for SECONDS (default 60) from its seed corpus (docs/ROBUSTNESS.md, "Fuzzing").
#
#   deploy/fuzz.sh [SECONDS] [--target NAME]... [--parallel 1|2] [--no-setup] [--no-build]
#
#   SECONDS        wall-clock time per target (libFuzzer -max_total_time)
#   --target NAME  run only this target (repeatable); the targets are scenario_fuzzer,
#                  run_csv_fuzzer, cdr_fuzzer, web_request_fuzzer, xml_profiles_fuzzer
#   --parallel N   run N targets at a time, 1 (default) or 2
#   --no-setup     do not call deploy/setup.sh first (it installs clang and libFuzzer's
#                  runtime, libclang-rt-14-dev, with the rest)
#   --no-build     run what build-fuzz has
#
# Each target starts from tests/fuzz/corpus/TARGET (read only) and adds what it finds to
# build-fuzz/corpus/TARGET, which later runs start from too; limits per input: -max_len (per
# target), -timeout=10 s, -rss_limit_mb=2048. A crash, a sanitizer report, a timeout, an
# out-of-memory or a leak stops the target; its input is kept as
# build-fuzz/artifacts/TARGET/{crash,timeout,oom,leak}-SHA1 (replay it: build-fuzz/bin/fuzz/TARGET
# FILE). Printed per target: the time, the CPU seconds it used (user + system, /usr/bin/time),
# execs and execs/s, libFuzzer's coverage (cov: edges, ft: features), the corpus size and one
# result line; the full log is build-fuzz/logs/TARGET.log. Exit status 1 if any target found
# something, 2 on bad usage, else 0.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"

# shellcheck source=lib/script.sh
. "$top/deploy/lib/script.sh"
seconds=60
targets=()
parallel=1
setup=1
build=1
all_targets=(scenario_fuzzer run_csv_fuzzer cdr_fuzzer web_request_fuzzer xml_profiles_fuzzer)
while [ $# -gt 0 ]; do
  case "$1" in
    -h | --help) usage; exit 0 ;;
    --target) targets+=("$2"); shift ;;
    --parallel) parallel=$2; shift ;;
    --no-setup) setup=0 ;;
    --no-build) build=0 ;;
    [0-9]*) seconds=$1 ;;
    *) echo "fuzz.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
  shift
done
if ! is_count "$seconds" || [ "$seconds" -lt 1 ]; then
  echo "fuzz.sh: SECONDS must be a positive integer (got '$seconds')" >&2
  exit 2
fi
if [ "$parallel" != 1 ] && [ "$parallel" != 2 ]; then
  echo "fuzz.sh: --parallel takes 1 or 2 (got '$parallel')" >&2
  exit 2
fi
[ ${#targets[@]} -eq 0 ] && targets=("${all_targets[@]}")
for t in "${targets[@]}"; do
  [[ " ${all_targets[*]} " == *" $t "* ]] || { echo "fuzz.sh: no target '$t'" >&2; exit 2; }
done

[ "$setup" = 1 ] && ./deploy/setup.sh
out=$top/build-fuzz
if [ "$build" = 1 ]; then
  # shellcheck source=lib/sanitized_build.sh
  . "$top/deploy/lib/sanitized_build.sh"
  configure_sanitized_build "$top" "$out"
  cmake --build "$out" --target fuzzers -j"$(nproc)"
fi

max_len_of() {
  case "$1" in
    scenario_fuzzer) echo 8192 ;;
    run_csv_fuzzer) echo 16384 ;;
    cdr_fuzzer) echo 4096 ;;
    web_request_fuzzer) echo 8192 ;;
    xml_profiles_fuzzer) echo 32768 ;;
  esac
}

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

# run_one TARGET: runs it, writes build-fuzz/logs/TARGET.{log,time,summary}.
run_one() {
  local t=$1
  local bin=$out/bin/fuzz/$t
  mkdir -p "$out/corpus/$t" "$out/artifacts/$t" "$out/logs"
  local log=$out/logs/$t.log
  local rc=0
  local seeds=()
  [ -d "$top/tests/fuzz/corpus/$t" ] && seeds=("$top/tests/fuzz/corpus/$t")
  /usr/bin/time -f '%U %S %e' -o "$out/logs/$t.time" \
    "$bin" -max_total_time="$seconds" -max_len="$(max_len_of "$t")" -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$out/artifacts/$t/" \
    "$out/corpus/$t" "${seeds[@]}" >"$log" 2>&1 || rc=$?
  local user sys wall
  read -r user sys wall <<<"$(tail -1 "$out/logs/$t.time")"
  local execs rate cov ft corpus found
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  corpus=$(find "$out/corpus/$t" -type f | wc -l)
  found=$(find "$out/artifacts/$t" -type f -newer "$out/logs/$t.start" 2>/dev/null | head -1)
  local result="ok"
  if [ -n "$found" ]; then
    result="FOUND (status $rc): $found"
  elif grep -q "libFuzzer: run interrupted" "$log"; then
    # SIGINT or SIGTERM (libFuzzer's -interrupted_exitcode 72): stopped, nothing found.
    result="interrupted after ${wall%.*} s: nothing found"
    rc=0
  elif [ "$rc" -ne 0 ]; then
    result="FOUND (status $rc): see $log"
  fi
  printf '%-20s %5s s, cpu %7.1f s, %9s execs (%6s/s), cov %5s, ft %6s, corpus %5s: %s\n' \
    "$t" "${wall%.*}" "$(awk -v u="$user" -v s="$sys" 'BEGIN { print u + s }')" "${execs:-?}" "${rate:-?}" "${cov:-?}" \
    "${ft:-?}" "$corpus" "$result" | tee "$out/logs/$t.summary"
  [ "$rc" -eq 0 ] && [ -z "$found" ]
}

echo "fuzz.sh: ${#targets[@]} target(s), $seconds s each, $parallel at a time; logs in build-fuzz/logs"
status=0
pids=()
for t in "${targets[@]}"; do
  mkdir -p "$out/logs"
  touch "$out/logs/$t.start"
  run_one "$t" &
  pids+=($!)
  if [ ${#pids[@]} -ge "$parallel" ]; then
    wait "${pids[0]}" || status=1
    pids=("${pids[@]:1}")
  fi
done
for p in "${pids[@]}"; do wait "$p" || status=1; done
if [ "$status" -ne 0 ]; then
  echo "fuzz.sh: findings: inputs kept in build-fuzz/artifacts/ (replay: build-fuzz/bin/fuzz/TARGET FILE)"
fi
exit "$status"
