#!/usr/bin/env bash
# Communication alarms under CPU load (not a test): a fault-free platoon of VEHICLES
# agents at TIME_SCALE through rsu_monitor for DURATION s of simulated time, beside HOGS busy
# loops at nice 0 (0: none); with --stop-agent S, agent 1 is also stopped (SIGSTOP) for S
# seconds, then continued, every 5 s (a stand-in for an agent starved of CPU); --socket-buffer B
# is given to every service (0: the kernel's default buffers, the behaviour before 2026-12-23).
#   benchmarks/load_alarms.sh [--build-dir DIR] [--vehicles N] [--hogs H] [--time-scale X]
#                             [--duration S] [--stop-agent S] [--socket-buffer B] [--keep DIR]
# Defaults: build/, 3 vehicles, 8 hogs, time-scale 1, 60 s, no stop. Prints the communication
# alarms (false by construction: no fault, no agent dies), each silence's cause as the
# restoration names it, the monitor's summary (silences by cause, per-vehicle network) and the
# UDP datagrams the kernel dropped for full receive buffers meanwhile (all of this machine's).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build vehicles=3 hogs=8 scale=1 duration=60 stop_s="" keep="" buffer=()
usage() { awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; }
number() { [[ $2 =~ ^[0-9]+(\.[0-9]+)?$ ]] || { echo "load_alarms: $1 must be a number ≥ 0, got '$2'" >&2; exit 2; }; }
while [ $# -gt 0 ]; do
  case $1 in
    -h|--help) usage; exit 0 ;;
    --build-dir) build=${2:?}; shift 2 ;;
    --vehicles) number "$1" "${2:-}"; vehicles=$2; shift 2 ;;
    --hogs) number "$1" "${2:-}"; hogs=$2; shift 2 ;;
    --time-scale) number "$1" "${2:-}"; scale=$2; shift 2 ;;
    --duration) number "$1" "${2:-}"; duration=$2; shift 2 ;;
    --stop-agent) number "$1" "${2:-}"; stop_s=$2; shift 2 ;;
    --socket-buffer) number "$1" "${2:-}"; buffer=(--socket-buffer "$2"); shift 2 ;;
    --keep) keep=${2:?}; shift 2 ;;
    *) echo "load_alarms: unknown argument $1" >&2; usage >&2; exit 2 ;;
  esac
done
{ [[ $vehicles =~ ^[0-9]+$ ]] && [ "$vehicles" -ge 2 ]; } || { echo "load_alarms: --vehicles must be an integer ≥ 2" >&2; exit 2; }
[[ $hogs =~ ^[0-9]+$ ]] || { echo "load_alarms: --hogs must be an integer" >&2; exit 2; }
[ "$(awk -v x="$scale" 'BEGIN { print (x > 0) }')" = 1 ] || { echo "load_alarms: --time-scale must be > 0" >&2; exit 2; }
bin=$build/bin
cmake --build "$build" --target rsu_monitor vehicle_agent >/dev/null
work=$(mktemp -d)
pids=() hog_pids=()
cleanup() {
  for p in "${hog_pids[@]+"${hog_pids[@]}"}" "${pids[@]+"${pids[@]}"}"; do
    kill -CONT "$p" 2>/dev/null || true
    kill -KILL "$p" 2>/dev/null || true
  done
  if [ -n "$keep" ]; then mkdir -p "$keep" && cp "$work"/*.log "$work"/scenario.yaml "$keep"/; fi
  rm -rf "$work"
}
trap cleanup EXIT
cat >"$work/scenario.yaml" <<YAML
# Made by benchmarks/load_alarms.sh: fault-free, $vehicles vehicles.
name: load_alarms
duration_s: $duration
period_s: 0.01
seed: 7
platoon:
  vehicles: $vehicles
YAML
domain=$((150 + $$ % 50))
# RcvbufErrors of /proc/net/snmp's Udp line.
rcvbuf_errors() { awk '/^Udp:/ && $2 ~ /^[0-9]+$/ { print $6 }' /proc/net/snmp; }
drops0=$(rcvbuf_errors)
for _ in $(seq "$hogs"); do
  (while :; do :; done) &
  hog_pids+=($!)
done
"$bin/rsu_monitor" --scenario "$work/scenario.yaml" --domain "$domain" "${buffer[@]+"${buffer[@]}"}" >"$work/monitor.log" 2>&1 &
monitor=$!
pids+=("$monitor")
epoch=$(($(date +%s%3N) + 4000))
for i in $(seq 0 $((vehicles - 1))); do
  "$bin/vehicle_agent" --scenario "$work/scenario.yaml" --vehicle "$i" --time-scale "$scale" \
    --epoch "$epoch" --domain "$domain" "${buffer[@]+"${buffer[@]}"}" >"$work/agent$i.log" 2>&1 &
  pids+=($!)
done
if [ -n "$stop_s" ]; then
  agent1=${pids[2]}
  sleep 8
  while kill -0 "$monitor" 2>/dev/null && kill -0 "$agent1" 2>/dev/null; do
    kill -STOP "$agent1"; sleep "$stop_s"; kill -CONT "$agent1"; sleep 5
  done &
  pids+=($!)
fi
wait "$monitor" || true
echo "load_alarms: $vehicles vehicles, time-scale $scale, $duration s, $hogs hog(s)${stop_s:+, agent 1 stopped $stop_s s every 5 s}${buffer[1]:+, --socket-buffer ${buffer[1]}}; load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "UDP datagrams dropped for full receive buffers (this machine): $(($(rcvbuf_errors) - drops0))"
echo "communication alarms raised: $(grep -c 'communication_lost' "$work/monitor.log" || true)"
grep -oE "vehicle [0-9]+ (went silent after tick [0-9]+|is heard from again .*)" "$work/monitor.log" || true
grep -oE "(summary|silences ended by cause|network): .*" "$work/monitor.log" || true
