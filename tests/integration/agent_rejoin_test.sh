#!/usr/bin/env bash
# A restarted agent rejoins a platoon whose leader changed speed before the restart (issue
# #13): paper A (the leader's speed dips between 67 s and 71 s) at time-scale 8; agent 1 is
# killed at ≈ 73 s and started again at once, without --epoch: it adopts the running schedule,
# re-simulates its vehicle from tick 0 against its neighbours' past from a local run of the
# scenario (NeighbourReplay) and catches up. Its state at the tick it caught up is the
# uninterrupted run's (`fdi simulate`), to what the neighbours did differently while it was
# away; its communication alarm is raised and cleared, and the crash causes no other alarm.
source "$(dirname "$0")/lib.sh"

scenario=$SRC/deploy/scenarios/paper_a.yaml
"$BIN/fdi" simulate --scenario "$scenario" --out "$WORK/run.csv" >/dev/null
start_console console
start_platoon "$scenario" 8 100
# 73 s of simulated time at time-scale 8: 9.125 s of wall clock after tick 0.
sleep_past_epoch 9125
restart_agent 1 "$scenario" 8 100
wait_exit monitor 60
for i in 0 2 1b; do wait_exit "agent$i" 20; done
sleep 1
kill -INT "${PID_OF[console]}"
wait_exit console 10
grep -q "joined [0-9]* ticks after tick 0: the neighbours' past from a local run" "$WORK/agent1b.log" ||
  fail "the restarted agent did not replay the platoon's past"
expect_caught_up_with "$WORK/agent1b.log" "$WORK/run.csv" 1
history_json >"$WORK/history.jsonl"
cat "$WORK/history.jsonl"
grep -q '"alarm_id":"p0/communication/v1".*"communication_lost"\|"communication_lost".*"alarm_id":"p0/communication/v1"' "$WORK/history.jsonl" ||
  fail "no communication alarm for vehicle 1"
if grep -v '"alarm_id":"p0/communication/v1"' "$WORK/history.jsonl" | grep -q .; then
  fail "the crash and rejoin caused another alarm than vehicle 1's communication alarm"
fi
log "ok"
