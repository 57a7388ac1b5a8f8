#!/usr/bin/env bash
# Restarting the console loses no alarm and duplicates none: during paper C (time-scale 5), the
# console is stopped before the first fault, a second one is started on the same SQLite file
# while the first diagnosis happens, and it is killed hard (SIGKILL) and started again before
# the end. The file then holds every change the monitor published, each once.
source "$(dirname "$0")/lib.sh"

db=$WORK/alarms.sqlite
start_console console1 "$db"
start_platoon "$SRC/deploy/scenarios/paper_c.yaml" 5 58
wait_until 20 "the monitor hears vehicle 0" grep -q "vehicle 0 heard from" "$WORK/monitor.log"
kill -INT "${PID_OF[console1]}"
wait_exit console1 10
# Down while r1 and its diagnosis are published (≈28.9 s).
wait_until 30 "the r1 diagnosis" grep -q "diagnosis/v1/ir_front #1" "$WORK/monitor.log"
start_console console2 "$db"
wait_until 20 "the late console receives the r1 diagnosis" \
  has_changes 1 '"alarm_id":"p0/diagnosis/v1/ir_front"'
kill -KILL "${PID_OF[console2]}"
wait "${PID_OF[console2]}" 2>/dev/null || true
# A SIGKILLed participant leaves its shared-memory port locked (DESIGN §8); the restarted
# console could reuse it and hear nothing.
fastdds shm clean >/dev/null 2>&1 || true
start_console console3 "$db"
wait_until 20 "the restarted console matching the monitor" \
  grep -q "1 alarm writer(s) matched" "$WORK/console3.log"
wait_exit monitor 60
for i in 0 1 2; do wait_exit "agent$i" 20; done
summary=$(monitor_summary)
[[ $summary =~ alarms=([0-9]+) ]] || fail "no monitor summary"
published=${BASH_REMATCH[1]}
wait_until 15 "all $published changes in the history" has_changes "$published"
kill -INT "${PID_OF[console3]}"
wait_exit console3 10
log "$summary"
expect_history_is_published "$published"
[ "$(grep -c '"event":"diagnosis"' "$WORK/history.jsonl")" -eq 2 ] || fail "expected 2 diagnoses"
"$BIN/host_console" history --db "$db" | head -3 >/dev/null || fail "text history failed"
log "ok"
