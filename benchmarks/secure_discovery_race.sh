#!/usr/bin/env bash
# Secure discovery race harness (not a test): how often DDS Security participants that start
# together fail to authenticate each other, or abort, with multicast discovery (the default
# profile) and with unicast discovery (--peers 127.0.0.1), the two side by side, alternating.
# Each round starts 4 secure listeners (dds_spy) and 4 secure writers (rogue_publisher in its
# own partition) at the same moment; the writers write for 12 s, the listeners listen for 15 s.
# A listener should match all 8 writers (4 × samples and truth); one that matched fewer has a
# writer whose participant it never authenticated in 12 s (docs/SECURITY.md, Fast DDS 2.9.1's
# SecurityManager race). A process killed by a signal is an abort.
#   benchmarks/secure_discovery_race.sh [BUILD_DIR] [ROUNDS]     (default build/, 10 rounds)
# Prints one line per failing listener or abort, then per mode: rounds, listeners short,
# aborts.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
rounds=${2:-10}
[[ $rounds =~ ^[1-9][0-9]*$ ]] || { echo "secure_discovery_race: ROUNDS must be a positive integer, got '$rounds'" >&2; exit 2; }
bin=$build/bin
cmake --build "$build" --target dds_spy rogue_publisher >/dev/null
work=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]+"${pids[@]}"}"; do kill -KILL "$p" 2>/dev/null || true; done; rm -rf "$work"' EXIT
"$root/deploy/security/make_pki.sh" --out "$work/pki" --days 2 >/dev/null
domain=$((150 + $$ % 50))
declare -A short aborts
modes=(multicast unicast)
for m in "${modes[@]}"; do short[$m]=0 aborts[$m]=0; done

for ((r = 1; r <= rounds; ++r)); do
  for m in "${modes[@]}"; do
    dds=(--domain "$domain" --profile default --secure "$work/pki")
    [ "$m" = unicast ] && dds+=(--peers 127.0.0.1)
    pids=()
    for k in 1 2 3 4; do
      "$bin/dds_spy" --duration 15 "${dds[@]}" --identity p0_monitor --partitions 'p0_veh_*' \
        >"$work/spy_$k.log" 2>&1 &
      pids+=($!)
      "$bin/rogue_publisher" --duration 12 --claim 1 "${dds[@]}" --identity p0_vehicle_1 \
        >"$work/writer_$k.log" 2>&1 &
      pids+=($!)
    done
    for p in "${pids[@]}"; do
      rc=0
      wait "$p" || rc=$?
      if [ $rc -ge 128 ]; then
        aborts[$m]=$((aborts[$m] + 1))
        echo "round $r, $m: a process ended by signal $((rc - 128))"
      fi
    done
    pids=()
    for k in 1 2 3 4; do
      n=$(grep -o "matched writers total [0-9]*" "$work/spy_$k.log" | grep -o "[0-9]*$" || echo 0)
      if [ "$n" -lt 8 ]; then
        short[$m]=$((short[$m] + 1))
        echo "round $r, $m: listener $k matched $n of 8 writers"
      fi
    done
  done
done
for m in "${modes[@]}"; do
  echo "$m discovery: $rounds rounds × 8 secure participants: listeners short ${short[$m]} of $((4 * rounds)), aborts ${aborts[$m]}"
done
