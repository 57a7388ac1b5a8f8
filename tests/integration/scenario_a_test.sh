#!/usr/bin/env bash
# Paper scenario A over DDS (fault-free, leader speed dip at 67–71 s; time-scaled, cut at 76 s):
# the console's history ends with no alarm at all.
source "$(dirname "$0")/lib.sh"

start_console console
start_platoon "$SRC/deploy/scenarios/paper_a.yaml" 12 76
wait_exit monitor 60
for i in 0 1 2; do wait_exit "agent$i" 20; done
sleep 1
kill -INT "${PID_OF[console]}"
wait_exit console 10
log "$(monitor_summary)"
grep -q 'summary: frames=7600 ' "$WORK/monitor.log" || fail "the monitor did not assemble all 7600 frames"
n=$(count_json .)
[ "$n" -eq 0 ] || { history_json; fail "expected no alarm, the history has $n changes"; }
log "ok"
