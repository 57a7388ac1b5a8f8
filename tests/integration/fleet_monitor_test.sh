#!/usr/bin/env bash
# One monitor serves three platoons (rsu_monitor --fleet): each platoon published by
# its own platoon_publisher (--platoon P, one roadside scan per tick), each with its own roster,
# schedule, pipeline and alarms. The console's history has each platoon's diagnoses under that
# platoon and no other: platoon 0 paper C's two, platoon 1 (paper A, fault-free) none,
# platoon 2 (paper C cut at 40 s) the first one only; every frame of every platoon complete;
# the console sees each platoon's run end (not its monitor lost).
source "$(dirname "$0")/lib.sh"

fleet=$SRC/tests/integration/scenarios/fleet_three.yaml
c=$SRC/deploy/scenarios/paper_c.yaml
a=$SRC/deploy/scenarios/paper_a.yaml
start_console console
start monitor "$BIN/rsu_monitor" --fleet "$fleet" --roadside scan "${DDS_ARGS[@]}"
wait_until 20 "the monitor of three platoons" grep -q "monitor of platoon 2 " "$WORK/monitor.log"
epoch=$(($(date +%s%3N) + 3000))
for p in 0 1 2; do
  case $p in 0) s=$c d=58 ;; 1) s=$a d=58 ;; 2) s=$c d=40 ;; esac
  start "publisher$p" "$BIN/platoon_publisher" --scenario "$s" --duration "$d" --platoon "$p" \
    --time-scale 10 --roadside scan --epoch "$epoch" "${DDS_ARGS[@]}"
done
wait_exit monitor 60
for p in 0 1 2; do wait_exit "publisher$p" 20; done
wait_until 20 "three diagnoses in the console's history" has_changes 3 '"event":"diagnosis"'
# Longer than the console's 2 s of silence before it calls a platoon's monitor lost: a monitor
# that ended its runs said so in its last statuses (FleetStatus.run_ended).
sleep 3
kill -INT "${PID_OF[console]}"
wait_exit console 10
for p in 0 1 2; do
  grep -q "platoon $p: its monitor ended run" "$WORK/console.log" ||
    fail "the console did not see platoon $p's run end"
done
if grep -q "no status from its monitor" "$WORK/console.log"; then
  fail "the console called a monitor that ended its runs lost: $(grep 'no status from its monitor' "$WORK/console.log")"
fi
grep -o 'platoon [0-9]: summary: .*' "$WORK/monitor.log" | while read -r line; do log "$line"; done
for expected in "platoon 0: summary: frames=5800 incomplete=0 " \
  "platoon 1: summary: frames=5800 incomplete=0 " "platoon 2: summary: frames=4000 incomplete=0 "; do
  grep -q "$expected" "$WORK/monitor.log" || fail "no '$expected' in the monitor's log"
done
history_json >"$WORK/history.jsonl"
jq -c 'select(.event == "diagnosis") | {platoon, vehicle, component, t_s}' "$WORK/history.jsonl"
diag() { jq -r "select(.event == \"diagnosis\" and .platoon == $1) | \"\(.vehicle) \(.component)\"" \
  "$WORK/history.jsonl" | sort | tr '\n' ';'; }
[ "$(diag 0)" = "1 ir_front;2 encoder_right;" ] || fail "platoon 0's diagnoses: '$(diag 0)'"
[ "$(diag 1)" = "" ] || fail "platoon 1 (fault-free) has diagnoses: '$(diag 1)'"
[ "$(diag 2)" = "1 ir_front;" ] || fail "platoon 2's diagnoses: '$(diag 2)'"
[ "$(jq -c 'select(.platoon == 1)' "$WORK/history.jsonl" | wc -l)" -eq 0 ] ||
  fail "an alarm of the fault-free platoon 1"
# Each alarm id names its platoon (p<P>/...), and one monitor run serves all three.
if jq -r '"\(.platoon) \(.alarm_id)"' "$WORK/history.jsonl" | awk '{ if (index($2, "p" $1 "/") != 1) bad = 1 } END { exit !bad }'; then
  fail "an alarm id of another platoon than its own"
fi
[ "$(jq -r .monitor_run "$WORK/history.jsonl" | sort -u | wc -l)" -eq 1 ] || fail "more than one monitor run"
log "ok"
