#!/usr/bin/env bash
# A rogue participant that starts before the agents: it publishes garbage claiming
# vehicle 1 (rogue_publisher: ticks 0, 1, 2 … as fast as it can, NaN and absurd values) while the
# monitor waits for its platoon, and goes on through the whole run. The monitor ignores samples
# until a tick 0 is announced on fdi/platoon_start, then refuses every piece ahead of that
# schedule and disqualifies their writer: the real agent owns vehicle 1 from its tick 0, every
# frame of the real run (paper A, cut at 20 s) is assembled, nothing is diagnosed, and the
# monitor ends with the real run, not before its tick 0. The agents refuse the rogue's truth
# of vehicle 1 the same way.
source "$(dirname "$0")/lib.sh"

scenario=$SRC/deploy/scenarios/paper_a.yaml
start_console console
start monitor "$BIN/rsu_monitor" --scenario "$scenario" --duration 20 "${DDS_ARGS[@]}"
start rogue "$BIN/rogue_publisher" --duration 12 --claim 1 "${DDS_ARGS[@]}"
wait_until 20 "the monitor ignoring samples before any tick 0" \
  grep -q "arrive before any tick 0 is announced" "$WORK/monitor.log"
start_agents "$scenario" 5 20
wait_exit monitor 60
for i in 0 1 2; do wait_exit "agent$i" 20; done
wait_exit rogue 30
sleep 1
kill -INT "${PID_OF[console]}"
wait_exit console 10
summary=$(monitor_summary)
log "$summary"
grep -q "the platoon's tick 0 is at" "$WORK/monitor.log" || fail "the monitor followed no schedule"
grep -q "vehicle 1's samples wrote tick" "$WORK/monitor.log" ||
  fail "the monitor did not disqualify the rogue's sample writer"
grep -q "vehicle 1's truth wrote tick" "$WORK/monitor.log" ||
  fail "the monitor did not disqualify the rogue's truth writer"
# Before tick 0 (the schedule's tick negative): the rogue never spoke for vehicle 1, not even
# with a tick within the clock-skew allowance at the platoon's start.
before_tick_zero() { grep -qE "vehicle 1's $2 wrote tick -?[0-9]+ while the platoon's schedule is at tick -[0-9]+:" "$WORK/$1.log"; }
for i in 0 2; do
  before_tick_zero "agent$i" truth ||
    fail "agent $i did not disqualify the rogue's truth of vehicle 1 before tick 0: $(grep "truth wrote tick" "$WORK/agent$i.log")"
done
before_tick_zero monitor samples || fail "the monitor did not disqualify the rogue's samples before tick 0"
grep -q "vehicle 1 heard from at tick 0$" "$WORK/monitor.log" ||
  fail "vehicle 1 was not heard from the real run's tick 0: $(grep 'vehicle 1 heard' "$WORK/monitor.log")"
[[ $summary =~ frames=2000\ incomplete=0 ]] || fail "not every frame of the real run was complete"
[[ $summary =~ invalid=0\ ahead=([0-9]+)\ unscheduled=([0-9]+) ]] ||
  fail "the summary has no ahead= / unscheduled= counts (or invalid samples were fused)"
[ "${BASH_REMATCH[1]}" -gt 0 ] || fail "no sample counted ahead of the schedule"
[ "${BASH_REMATCH[2]}" -gt 0 ] || fail "no sample counted before the schedule"
history_json >"$WORK/history.jsonl"
cat "$WORK/history.jsonl"
grep -q '"alarm_id":"p0/communication/v1/duplicate_source"' "$WORK/history.jsonl" ||
  fail "no duplicate_source alarm for vehicle 1 while the rogue wrote through the run"
if grep -vE '"level":"communication"' "$WORK/history.jsonl" | grep -q .; then
  fail "an alarm other than the communication flags"
fi
if grep -q '"communication_lost"' "$WORK/history.jsonl"; then
  fail "a vehicle was reported silent"
fi
log "ok"
