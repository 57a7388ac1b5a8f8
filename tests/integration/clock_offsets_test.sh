#!/usr/bin/env bash
# Hosts whose clocks disagree (docs/NETWORK.md "Clocks"), on one machine: each process's
# CLOCK_REALTIME shifted by libfaketime (Debian's faketime), its monotonic clock left alone.
# Paper C at time-scale 4 with vehicle 0's agent (the platoon clock's keeper) +1.5 s, vehicle 1's
# −0.3 s, vehicle 2's +2 s and the monitor's +0.5 s: exactly the two diagnoses, no other alarm,
# and the monitor reports each host's offset from the platoon clock within 1 ms of what was set.
# Then an agent 60 s off is refused: exit 2, the figure and the host in its message.
source "$(dirname "$0")/lib.sh"

FAKETIME_LIB=/usr/lib/x86_64-linux-gnu/faketime/libfaketimeMT.so.1
[ -f "$FAKETIME_LIB" ] || fail "$FAKETIME_LIB is missing (deploy/setup.sh installs faketime)"
# faked OFFSET_S CMD...: CMD with its realtime clock OFFSET_S ahead (a signed decimal).
faked() {
  local offset=$1
  shift
  env LD_PRELOAD="$FAKETIME_LIB" FAKETIME="$offset" FAKETIME_DONT_FAKE_MONOTONIC=1 "$@"
}

SCENARIO=$SRC/deploy/scenarios/paper_c.yaml
declare -A OFFSET=([0]=+1.5 [1]=-0.3 [2]=+2.0)
start_console console
start monitor faked +0.5 "$BIN/rsu_monitor" --scenario "$SCENARIO" --duration 58 "${DDS_ARGS[@]}"
for i in 0 1 2; do
  # The agents agree on tick 0 themselves (no --epoch): vehicle 0 decides it in the platoon clock.
  start "agent$i" faked "${OFFSET[$i]}" "$BIN/vehicle_agent" --scenario "$SCENARIO" --vehicle "$i" \
    --time-scale 4 --duration 58 "${DDS_ARGS[@]}"
done
end_paper_c_run 60

log "$(monitor_summary)"
grep -o 'clocks: .*' "$WORK/monitor.log" || fail "no clocks line in the monitor's summary"
expect_paper_c_diagnoses
[ "$(count_json '"level":"communication"')" -eq 0 ] || fail "a communication or clock alarm"
[ "$(count_json '"vehicle":0,')" -eq 0 ] || fail "an alarm of vehicle 0, which has no fault"
grep -q "extrapolating" "$WORK/agent1.log" "$WORK/agent2.log" &&
  log "note: an agent extrapolated a neighbour's truth for a moment (a loaded machine)"

# The offsets as the monitor reports them, against the platoon clock (vehicle 0's, +1.5 s).
clocks=$(grep -o 'clocks: .*' "$WORK/monitor.log" | tail -n 1)
offset_of() { grep -oE "vehicle $1 [+-][0-9.]+ ms" <<<"$clocks" | grep -oE '[+-][0-9.]+'; }
within_ms() { awk -v a="$1" -v b="$2" -v tol="$3" 'BEGIN { d = a - b; exit !(d <= tol && -d <= tol) }'; }
for i in 0 1 2; do
  want=$(awk -v o="${OFFSET[$i]}" 'BEGIN { printf "%.3f", 1000 * (o - 1.5) }')
  got=$(offset_of "$i") || fail "no offset reported for vehicle $i"
  log "vehicle $i: host clock $got ms off the platoon clock (set: $want ms)"
  within_ms "$got" "$want" 1 || fail "vehicle $i's host offset $got ms, set $want ms"
done
console_offset=$(grep -oE "platoon 0 clock: this console's host clock is [+-][0-9.]+ ms" "$WORK/console.log" |
  grep -oE '[+-][0-9.]+') || fail "the console did not tell its host's clock"
within_ms "$console_offset" -1500 1 || fail "the console's host offset $console_offset ms, set -1500 ms"
monitor_offset=$(grep -oE "the monitor's host [+-][0-9.]+ ms" <<<"$clocks" | grep -oE '[+-][0-9.]+')
within_ms "$monitor_offset" -1000 1 || fail "the monitor's host offset $monitor_offset ms, set -1000 ms"

# Refused: a host 60 s ahead of the platoon clock.
# Vehicle 0 keeps the platoon clock once vehicle 1 matched or 3 s passed (vehicle 2 never comes).
start keeper "$BIN/vehicle_agent" --scenario "$SCENARIO" --vehicle 0 --time-scale 4 --duration 8 \
  --discovery-timeout 3 "${DDS_ARGS[@]}"
start refused faked +60 "$BIN/vehicle_agent" --scenario "$SCENARIO" --vehicle 1 --time-scale 4 \
  --duration 8 --discovery-timeout 3 "${DDS_ARGS[@]}"
rc=0
wait "${PID_OF[refused]}" || rc=$?
cat "$WORK/refused.log"
[ "$rc" -eq 2 ] || fail "the agent 60 s off exited with $rc, not 2"
grep -qE "is 60\.0[0-9]* s ahead of the platoon clock \(as vehicle 0's agent gives it" "$WORK/refused.log" ||
  fail "the refusal does not give the figure"
grep -q "the clock of host $(hostname)" "$WORK/refused.log" || fail "the refusal does not name the host"
kill -INT "${PID_OF[keeper]}" 2>/dev/null || true
log "ok"
