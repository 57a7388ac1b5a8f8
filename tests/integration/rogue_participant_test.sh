#!/usr/bin/env bash
# A rogue participant joins a fault-free run (paper A, cut at 40 s) and publishes garbage with
# the services' QoS: samples and truth claiming vehicle 1, samples of unknown vehicle ids, NaN,
# ±Inf and absurd values, impossible ticks. The monitor neither crashes nor diagnoses anything;
# it counts the garbage and flags the duplicate source and the unknown vehicle.
source "$(dirname "$0")/lib.sh"

start_console console
start_platoon "$SRC/deploy/scenarios/paper_a.yaml" 5 40
wait_until 20 "the monitor hears vehicle 1" grep -q "vehicle 1 heard from" "$WORK/monitor.log"
sleep 1
start rogue "$BIN/rogue_publisher" --duration 3 --claim 1 "${DDS_ARGS[@]}"
wait_exit rogue 30
wait_exit monitor 60
for i in 0 1 2; do wait_exit "agent$i" 20; done
sleep 1
kill -INT "${PID_OF[console]}"
wait_exit console 10
summary=$(monitor_summary)
log "$summary"
{ [[ $summary =~ foreign_writer=([0-9]+) ]] && [ "${BASH_REMATCH[1]}" -gt 0 ]; } ||
  fail "the monitor counted no foreign-writer sample"
{ [[ $summary =~ unknown=([0-9]+) ]] && [ "${BASH_REMATCH[1]}" -gt 0 ]; } ||
  fail "the monitor counted no unknown-vehicle sample"
[[ $summary =~ frames=4000 ]] || fail "the monitor did not assemble all 4000 frames"
history_json >"$WORK/history.jsonl"
cat "$WORK/history.jsonl"
grep -q '"alarm_id":"p0/communication/v1/duplicate_source"' "$WORK/history.jsonl" ||
  fail "no duplicate_source alarm for vehicle 1"
grep -q '"alarm_id":"p0/communication/unknown_vehicle"' "$WORK/history.jsonl" ||
  fail "no unknown_vehicle alarm"
if grep -vE '"level":"communication"' "$WORK/history.jsonl" | grep -q .; then
  fail "an alarm other than the communication flags"
fi
log "ok"
