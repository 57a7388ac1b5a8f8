#!/usr/bin/env bash
# The console's host partitioned from every other host for 20 s while both faults of paper C
# happen (time-scale 3, the partition from ≈20 s to ≈80 s of simulated time): after the heal the
# console's SQLite holds every alarm change the monitor published — as many as the monitor
# counts, none duplicated, none lost (Alarm is RELIABLE and TRANSIENT_LOCAL: the rediscovered
# console gets the history).
source "$(dirname "$0")/lib.sh"
scale=3

lab_up 3
lab_start_console console
lab_start_platoon "$SRC/deploy/scenarios/paper_c.yaml" "$scale" 90
cut_at=$((EPOCH_MS + 20000 / scale))
while [ "$(date +%s%3N)" -lt "$cut_at" ]; do sleep 0.05; done
for h in monitor agent0 agent1 agent2; do netlab partition console "$h"; done
log "console partitioned"
sleep 20
stored_during=$(history_json | wc -l)
netlab heal console
log "console healed; $stored_during changes stored before the heal"
wait_exit monitor 60
for i in 0 1 2; do wait_exit "agent$i" 20; done
summary=$(monitor_summary)
[[ $summary =~ alarms=([0-9]+) ]] || fail "no monitor summary"
published=${BASH_REMATCH[1]}
wait_until 20 "all $published changes in the console's history" has_changes "$published"
kill -INT "${PID_OF[console]}"
wait_exit console 10
log "$summary; stored $(history_json | wc -l) of $published"
[ "$(history_json | wc -l)" -eq "$published" ] || fail "stored $(history_json | wc -l), published $published"
no_duplicate_changes || fail "an alarm change stored twice or lost"
[ "$stored_during" -lt "$published" ] || fail "the partition held nothing back: not a partition"
[ "$(count_json '"event":"diagnosis"')" -eq 2 ] || fail "expected the 2 diagnoses of paper C"
