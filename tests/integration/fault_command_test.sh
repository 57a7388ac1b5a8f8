#!/usr/bin/env bash
# A fault injected at run time (fdi/fault_command, `host_console fault`) into a running
# fault-free platoon (paper A at time-scale 5) is detected and isolated like a scripted one, and
# clearing it returns the component residual to normal: vehicle 1's front IR reads 0.08 m short
# from ≈15 s → diagnosis vehicle 1 ir_front, nothing else; cleared → R1 back below its threshold.
# Bad commands are refused with a message before anything is sent.
source "$(dirname "$0")/lib.sh"

fault() { "$BIN/host_console" fault "$@" "${DDS_ARGS[@]}"; }

# Refused before anything is sent (exit 2, the message names the problem).
out=$(fault 1 ir_front nonsense 2>&1) && fail "an unknown kind was accepted"
grep -q "unknown fault kind 'nonsense'" <<<"$out" || fail "unclear message: $out"
out=$(fault 1 ir_front bias 2>&1) && fail "a bias without --value was accepted"
grep -q "needs --value" <<<"$out" || fail "unclear message: $out"

start_console console
start_platoon "$SRC/deploy/scenarios/paper_a.yaml" 5 60
# The console's status line carries the simulated time: inject after the 5 s warm-up.
sim_time_past() {
  local t
  t=$(grep -oE "t= *[0-9.]+ s" "$WORK/console.log" | tail -n 1 | grep -oE "[0-9]+" | head -n 1)
  [ -n "$t" ] && [ "$t" -ge "$1" ]
}
wait_until 40 "simulated time 12 s" sim_time_past 12
fault 1 ir_front bias --value -0.08 >"$WORK/fault.out" 2>&1 || { cat "$WORK/fault.out"; fail "fault command failed"; }
log "$(cat "$WORK/fault.out")"
wait_until 10 "agent 1 to take the fault" grep -q "fault command: vehicle 1" "$WORK/agent1.log"
wait_until 30 "the diagnosis vehicle 1 ir_front" has_changes 1 '"alarm_id":"p0/diagnosis/v1/ir_front"'

fault 1 ir_front --clear >"$WORK/clear.out" 2>&1 || { cat "$WORK/clear.out"; fail "clear failed"; }
log "$(cat "$WORK/clear.out")"
wait_until 30 "R1 of vehicle 1 back below its threshold" \
  has_changes 1 '"alarm_id":"p0/component/v1/R1","state":"cleared"'
grep -q "fault command: cleared the faults of ir_front" "$WORK/agent1.log" ||
  fail "agent 1 did not log the clear"
grep "fault command" "$WORK/agent1.log" | sed 's/^/    /'
wait_exit monitor 60
history_json >"$WORK/history.jsonl"
[ "$(grep -c '"event":"diagnosis"' "$WORK/history.jsonl")" -eq 1 ] || {
  cat "$WORK/history.jsonl"
  fail "expected exactly one diagnosis"
}
log "ok"
