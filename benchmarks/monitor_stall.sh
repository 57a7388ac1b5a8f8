#!/usr/bin/env bash
# Monitor stall harness (not a test): does a monitor that stops for a while (a
# stand-in for a starved process: SIGSTOP, then SIGCONT) raise communication alarms when it
# resumes, with no fault? Paper A (fault-free) through rsu_monitor and three vehicle agents at
# TIME_SCALE; the monitor is stopped 6 times for STOP_S seconds, 2 s apart.
#   benchmarks/monitor_stall.sh [BUILD_DIR] [STOP_S] [TIME_SCALE]   (default build/, 0.5, 4)
# Prints the communication alarms raised (false by construction), then the monitor's summary
# and network lines (what it lost while stopped, per vehicle).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
stop_s=${2:-0.5}
scale=${3:-4}
for v in "$stop_s" "$scale"; do
  { [[ $v =~ ^[0-9]+(\.[0-9]+)?$ ]] && [ "$(awk -v x="$v" 'BEGIN { print (x > 0) }')" = 1 ]; } ||
    { echo "monitor_stall: STOP_S and TIME_SCALE must be positive numbers, got '$v'" >&2; exit 2; }
done
bin=$build/bin
cmake --build "$build" --target rsu_monitor vehicle_agent >/dev/null
scenario=$root/deploy/scenarios/paper_a.yaml
work=$(mktemp -d)
pids=()
cleanup() {
  local p
  for p in "${pids[@]+"${pids[@]}"}"; do
    kill -CONT "$p" 2>/dev/null || true
    kill -KILL "$p" 2>/dev/null || true
  done
  rm -rf "$work"
}
trap cleanup EXIT
domain=$((150 + $$ % 50))
"$bin/rsu_monitor" --scenario "$scenario" --duration 100 --domain "$domain" >"$work/monitor.log" 2>&1 &
monitor=$!
pids+=("$monitor")
epoch=$(($(date +%s%3N) + 3000))
for i in 0 1 2; do
  "$bin/vehicle_agent" --scenario "$scenario" --vehicle "$i" --time-scale "$scale" --duration 100 \
    --epoch "$epoch" --domain "$domain" >"$work/agent$i.log" 2>&1 &
  pids+=($!)
done
sleep 6
for _ in 1 2 3 4 5 6; do
  kill -STOP "$monitor"
  sleep "$stop_s"
  kill -CONT "$monitor"
  sleep 2
done
wait "$monitor"
echo "monitor stopped 6 × $stop_s s at time-scale $scale: $(grep -c communication_lost "$work/monitor.log" || true) communication alarm(s)"
grep -E "communication_lost" "$work/monitor.log" || true
grep -oE "(summary|network): .*" "$work/monitor.log"
