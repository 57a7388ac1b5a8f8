#!/usr/bin/env bash
# The cost of DDS Security (not a test): the latency harness plain and secure, alternated ROUNDS
# times (default 2) in one run on one machine, so that both see the same load; prints each
# run's sample → alarm latency, raw relay latency and monitor CPU per sample, then a table.
#   benchmarks/security_cost.sh [BUILD_DIR] [PROFILE] [ROUNDS]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
profile=${2:-default}
rounds=${3:-2}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for ((r = 1; r <= rounds; ++r)); do
  for mode in plain secure; do
    echo "security_cost: round $r/$rounds, $mode"
    flag=()
    [ $mode = secure ] && flag=(--secure)
    "$root/benchmarks/latency_harness.sh" "$build" "$profile" "${flag[@]+"${flag[@]}"}" |
      tee "$out/$mode.$r.txt" | grep -E "relay|alarm at console|summary"
  done
done
echo
echo "| run | security | sample → alarm p50 | p99 | raw relay p50 | p99 | monitor CPU per sample |"
echo "|---|---|---|---|---|---|---|"
for ((r = 1; r <= rounds; ++r)); do
  for mode in plain secure; do
    f=$out/$mode.$r.txt
    alarm=$(grep "alarm at console" "$f" | sed -E 's/.*p50= *([0-9.]+) us +p99= *([0-9.]+) us.*/\1 µs | \2 µs/')
    relay=$(grep "raw two-hop relay" "$f" | sed -E 's/.*p50= *([0-9.]+) us +p99= *([0-9.]+) us.*/\1 µs | \2 µs/')
    cpu=$(grep -o "cpu_us_per_sample=[0-9.]*" "$f" | cut -d= -f2)
    echo "| $r | $mode | $alarm | $relay | $cpu µs |"
  done
done
