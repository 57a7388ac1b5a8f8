#!/usr/bin/env bash
# Latency harness (not a test): runs the latency_harness scenario at time-scale 1 (40 s) with
# the monitor and three agents, the raw two-hop relay beside it, and prints the sample → alarm
# latency at a console-like subscriber next to the relay's, plus the monitor's CPU per sample.
#   benchmarks/latency_harness.sh [BUILD_DIR] [PROFILE] [--secure] [--shared-memory]
# (default build/ and profile default; --secure: every participant with DDS Security, a PKI
# made for the run by deploy/security/make_pki.sh --bench; --shared-memory: every participant
# keeps the profile's shared-memory transport, which the services leave off by default)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
secure=0
shm=()
args=()
for a in "$@"; do
  case "$a" in
    --secure) secure=1 ;;
    --shared-memory) shm=(--shared-memory) ;;
    *) args+=("$a") ;;
  esac
done
build=${args[0]:-$root/build}
profile=${args[1]:-default}
bin=$build/bin
cmake --build "$build" --target vehicle_agent rsu_monitor latency_harness >/dev/null
scenario=$root/benchmarks/latency_harness_scenario.yaml
domain=$((150 + $$ % 50))
dds=(--domain "$domain" --profile "$profile" "${shm[@]+"${shm[@]}"}")
out=$(mktemp -d)
pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  wait
  rm -rf "$out"
}
trap cleanup EXIT
relay_id=() measure_id=()
if [ $secure -eq 1 ]; then
  "$root/deploy/security/make_pki.sh" --out "$out/pki" --bench --days 1 >/dev/null
  dds+=(--secure "$out/pki")
  relay_id=(--identity bench_relay) measure_id=(--identity bench_measure)
fi
"$bin/latency_harness" relay "${dds[@]}" "${relay_id[@]+"${relay_id[@]}"}" &
pids+=($!)
"$bin/rsu_monitor" --scenario "$scenario" "${dds[@]}" >"$out/monitor.log" 2>&1 &
monitor=$!
pids+=("$monitor")
epoch=$(($(date +%s%3N) + 3000))
for i in 0 1 2; do
  "$bin/vehicle_agent" --scenario "$scenario" --vehicle "$i" --epoch "$epoch" "${dds[@]}" \
    >"$out/agent$i.log" 2>&1 &
  pids+=($!)
done
echo "latency_harness: domain $domain, profile $profile, $(nproc) cores, 40 s at time-scale 1," \
  "security $([ $secure -eq 1 ] && echo on || echo off)," \
  "shared memory $([ ${#shm[@]} -gt 0 ] && echo on || echo off)"
${FDI_HARNESS_WRAPPER:-} "$bin/latency_harness" measure --duration 44 --rate 300 "${dds[@]}" \
  "${measure_id[@]+"${measure_id[@]}"}"
wait "$monitor" || true
grep -o 'summary: .*' "$out/monitor.log" | sed 's/^/rsu_monitor /'
