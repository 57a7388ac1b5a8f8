#!/usr/bin/env bash
# A 12-vehicle platoon (over Fast DDS's default max_instances of 10): 12 agents, the monitor
# and the console, in real time (16 processes on the test machine's cores); the fault on the
# last follower is diagnosed, and nothing else.
source "$(dirname "$0")/lib.sh"

scenario=$(dirname "$0")/scenarios/platoon12.yaml
start_console console
EPOCH_LEAD_MS=6000 start_platoon "$scenario" 1 14 12
wait_exit monitor 90
for i in $(seq 0 11); do wait_exit "agent$i" 20; done
wait_until 10 "the diagnosis in the history" has_changes 1 '"event":"diagnosis"'
kill -INT "${PID_OF[console]}"
wait_exit console 10
summary=$(monitor_summary)
log "$summary"
[[ $summary =~ frames=1400\  ]] || fail "the monitor did not assemble all 1400 frames"
{ [[ $summary =~ samples=([0-9]+) ]] && [ "${BASH_REMATCH[1]}" -ge 16000 ]; } || fail "the monitor received too few samples"
history_json >"$WORK/history.jsonl"
cat "$WORK/history.jsonl"
[ "$(grep -c '"event":"diagnosis"' "$WORK/history.jsonl")" -eq 1 ] || fail "expected 1 diagnosis"
grep '"event":"diagnosis"' "$WORK/history.jsonl" | grep -q '"vehicle":11,"component":"ir_front"' ||
  fail "the diagnosis is not vehicle 11 ir_front"
grep -q '"level":"communication"' "$WORK/history.jsonl" && fail "unexpected communication alarm"
log "ok"
