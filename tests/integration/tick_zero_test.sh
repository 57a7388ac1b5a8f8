#!/usr/bin/env bash
# Agents started apart without --epoch agree on tick 0 by themselves (fdi/platoon_start):
# vehicles 2 and 1 start first and wait; vehicle 0 starts last and decides. Every agent runs on
# the one tick 0, the monitor's frames are complete, paper C gives its two diagnoses. An agent
# that joins with another time scale is refused (exit 2) with the reason.
source "$(dirname "$0")/lib.sh"

scenario=$SRC/deploy/scenarios/paper_c.yaml
agent() {
  start "agent$1" "$BIN/vehicle_agent" --scenario "$scenario" --vehicle "$1" --time-scale 10 \
    --duration 58 "${DDS_ARGS[@]}"
}
start_console console
start monitor "$BIN/rsu_monitor" --scenario "$scenario" --duration 58 "${DDS_ARGS[@]}"
agent 2
agent 1
wait_until 20 "vehicles 1 and 2 matched" grep -q "discovery took" "$WORK/agent2.log"
# Vehicles 1 and 2 now wait for a tick 0 that nobody has announced.
grep -q "tick 0 at" "$WORK/agent2.log" && fail "vehicle 2 started before vehicle 0 announced"
agent 0
wait_until 20 "every agent on a tick 0" \
  bash -c "grep -l 'tick 0 at' '$WORK'/agent[012].log | wc -l | grep -qx 3"
epochs=$(grep -ho 'tick 0 at [0-9]*' "$WORK"/agent[012].log | sort -u)
log "$epochs"
[ "$(echo "$epochs" | wc -l)" -eq 1 ] || fail "the agents disagree on tick 0: $epochs"
grep -q "decided by this leader" "$WORK/agent0.log" || fail "vehicle 0 did not decide"
for i in 1 2; do
  grep -q "announced by vehicle 0" "$WORK/agent$i.log" || fail "vehicle $i did not adopt vehicle 0's"
done

# A late agent with another time scale: refused, not run out of step.
start odd "$BIN/vehicle_agent" --scenario "$scenario" --vehicle 1 --platoon 0 --time-scale 5 \
  --duration 58 "${DDS_ARGS[@]}"
rc=0
wait "${PID_OF[odd]}" || rc=$?
[ $rc -eq 2 ] || fail "an agent at another time scale exited with $rc, not 2"
grep -q "runs at time-scale 10, this agent at 5" "$WORK/odd.log" || fail "no reason given"

end_paper_c_run 70

summary=$(monitor_summary)
log "$summary"
incomplete=$(echo "$summary" | grep -o 'incomplete=[0-9]*' | cut -d= -f2)
# Frames are complete but for the odd few a loaded machine leaves late (not the thousands of a
# schedule skew: 10000/10000 before this mechanism in namespaces).
[ "${incomplete:-99999}" -le 60 ] || fail "$incomplete of 5800 frames incomplete"
expect_paper_c_diagnoses
[ "$(count_json '"level":"communication"')" -eq 0 ] || fail "unexpected communication alarm"
log "ok"
