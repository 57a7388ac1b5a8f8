#!/usr/bin/env bash
# A restarted agent replays the faults commanded at run time before its restart:
# paper A at time-scale 2 is given paper C's two faults by `host_console fault` at 2 s of
# simulated time (vehicle 1's front IR 8 cm short from 28 s, vehicle 2's right encoder half its
# speed from 53 s), run for 66 s (before its speed dip: with both faults active the dip adds
# three actuator diagnoses even uninterrupted). Agent 1 is killed at 58 s and started again at
# once: it learns the platoon's fault log from the other agents' fdi/platoon_start
# announcements (its own vehicle's fault was applied by the agent that died), re-simulates its
# vehicle with its own fault and its neighbours' past with vehicle 2's, and catches up in the
# state of the uninterrupted run with both faults in the scenario (`fdi simulate`), within
# 0.01 m (what the neighbours did differently while it was away grows with the absence: at
# time-scale 4, 1–3.5 s of simulated absence left it 0.007–6 mm off). Without the log it is
# 0.27 m off (at 59 s the IR fault has moved vehicle 1 by 0.8 m, vehicle 2's fault by 0.07 m).
# Paper C's two diagnoses are the only ones: the restart loses neither fault.
source "$(dirname "$0")/lib.sh"

scenario=$SRC/deploy/scenarios/paper_a.yaml
sed 's/^faults: \[\]$/faults:\
  - {vehicle: 1, component: ir_front, kind: bias, value: -0.08, start_s: 28}\
  - {vehicle: 2, component: encoder_right, kind: gain, value: 0.5, start_s: 53}/' \
  "$scenario" | sed 's/^duration_s: 100$/duration_s: 66/' >"$WORK/uninterrupted.yaml"
grep -q "^duration_s: 66$" "$WORK/uninterrupted.yaml" || fail "paper A's duration line not found"
grep -q "encoder_right" "$WORK/uninterrupted.yaml" || fail "paper A's 'faults: []' line not found"
"$BIN/fdi" simulate --scenario "$WORK/uninterrupted.yaml" --out "$WORK/run.csv" >/dev/null
start_console console
start_platoon "$scenario" 2 66
# 2 s of simulated time: 1 s of wall clock after tick 0.
sleep_past_epoch 1000
"$BIN/host_console" fault 1 ir_front bias --value -0.08 --start 28 "${DDS_ARGS[@]}" \
  >"$WORK/fault1.out" 2>&1 &
f1=$!
"$BIN/host_console" fault 2 encoder_right gain --value 0.5 --start 53 "${DDS_ARGS[@]}" \
  >"$WORK/fault2.out" 2>&1 &
f2=$!
wait "$f1" || fail "fault command 1 failed: $(cat "$WORK/fault1.out")"
wait "$f2" || fail "fault command 2 failed: $(cat "$WORK/fault2.out")"
log "$(cat "$WORK/fault1.out" "$WORK/fault2.out")"
# 58 s of simulated time: 29 s of wall clock after tick 0.
sleep_past_epoch 29000
restart_agent 1 "$scenario" 2 66
wait_exit monitor 60
for i in 0 2 1b; do wait_exit "agent$i" 20; done
wait_until 20 "both diagnoses in the console's history" has_changes 2 '"event":"diagnosis"'
sleep 1
kill -INT "${PID_OF[console]}"
wait_exit console 10

# What the restarted agent learned: both faults, each applied before its start (else the
# uninterrupted run would not be the reference).
learned=$(grep -o "run-time faults of the platoon before this join: .*" "$WORK/agent1b.log") ||
  fail "the restarted agent did not say which run-time faults it learned"
log "$learned"
grep -q "before this join: 2 (1 of this vehicle)" <<<"$learned" ||
  fail "the restarted agent did not learn both faults"
for f in "vehicle 1 ir_front bias -0.08 from 28 s:2800" "vehicle 2 encoder_right gain 0.5 from 53 s:5300"; do
  tick=$(grep -oE "${f%:*} \(applied at tick [0-9]+\)" <<<"$learned" | grep -oE "[0-9]+\)$" | tr -d ')')
  [ -n "$tick" ] || fail "'${f%:*}' not in the log learned"
  [ "$tick" -lt "${f#*:}" ] || fail "'${f%:*}' was applied at tick $tick, after its start: no reference run"
done
grep -q "fault of this vehicle's past, applied again at tick [0-9]*: vehicle 1 ir_front bias -0.08" \
  "$WORK/agent1b.log" || fail "the restarted agent did not apply its vehicle's fault again"
grep -q "joined [0-9]* ticks after tick 0: .* 2 run-time faults replayed" "$WORK/agent1b.log" ||
  fail "the neighbours' past was not replayed with the run-time faults"
expect_caught_up_with "$WORK/agent1b.log" "$WORK/run.csv" 1
has_changes 1 '"alarm_id":"p0/communication/v1".*"state":"raised"' ||
  fail "no communication alarm for the killed vehicle 1"
expect_paper_c_diagnoses
log "ok"
