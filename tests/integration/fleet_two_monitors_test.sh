#!/usr/bin/env bash
# Two monitors share a fleet of three platoons: monitor A serves platoons 0 and 1,
# monitor B platoon 2 (each its fleet file; a monitor subscribes to its platoons' partitions
# only). Paper C in every platoon, each from its own platoon_publisher. The console (showing
# platoon 1's status, --platoon 1) stores every platoon's alarms under its platoon. Monitor B
# is killed (SIGKILL) once platoon 2's first diagnosis is stored: the console reports that
# platoon's monitor as stopped, and nothing of the kind for A's platoons, whose runs end
# normally with both diagnoses each.
source "$(dirname "$0")/lib.sh"

c=$SRC/deploy/scenarios/paper_c.yaml
printf 'platoons:\n  - {platoon: 0, scenario: %s, duration_s: 58}\n  - {platoon: 1, scenario: %s, duration_s: 58}\n' \
  "$c" "$c" >"$WORK/fleet_a.yaml"
printf 'platoons:\n  - {platoon: 2, scenario: %s, duration_s: 58}\n' "$c" >"$WORK/fleet_b.yaml"
start console "$BIN/host_console" --db "$WORK/alarms.sqlite" --status-every 1 --http-port 0 \
  --platoon 1 "${DDS_ARGS[@]}"
start monitor_a "$BIN/rsu_monitor" --fleet "$WORK/fleet_a.yaml" --roadside scan "${DDS_ARGS[@]}"
start monitor_b "$BIN/rsu_monitor" --fleet "$WORK/fleet_b.yaml" --roadside scan "${DDS_ARGS[@]}"
for m in monitor_a monitor_b; do
  wait_until 20 "$m to start" grep -q "monitor of platoon" "$WORK/$m.log"
done
epoch=$(($(date +%s%3N) + 3000))
for p in 0 1 2; do
  start "publisher$p" "$BIN/platoon_publisher" --scenario "$c" --duration 58 --platoon "$p" \
    --time-scale 5 --roadside scan --epoch "$epoch" "${DDS_ARGS[@]}"
done
platoon2_diagnosed() { history_json | jq -c 'select(.platoon == 2 and .event == "diagnosis")' | grep -q .; }
wait_until 30 "platoon 2's first diagnosis in the history" platoon2_diagnosed
kill -KILL "${PID_OF[monitor_b]}"
log "monitor B killed"
wait_exit monitor_a 60
for p in 0 1 2; do wait_exit "publisher$p" 20; done
wait_until 20 "five diagnoses in the console's history" has_changes 5 '"event":"diagnosis"'
wait_until 10 "the console to report platoon 2's monitor" \
  grep -q "platoon 2: no status from its monitor" "$WORK/console.log"
sleep 1
kill -INT "${PID_OF[console]}"
wait_exit console 10
grep -E "platoon [0-9]: (no status|its monitor)|statuses of platoon" "$WORK/console.log" |
  while read -r line; do log "console: $line"; done
for p in 0 1; do
  grep -q "platoon $p: summary: frames=5800 incomplete=0 " "$WORK/monitor_a.log" ||
    fail "monitor A did not assemble platoon $p's 5800 frames complete"
done
if grep -qE "platoon [01]: no status from its monitor" "$WORK/console.log"; then
  fail "a platoon of the running monitor A was reported as lost"
fi
for p in 0 1; do
  grep -q "platoon $p: its monitor ended run" "$WORK/console.log" ||
    fail "the console did not see platoon $p's run end"
done
for p in 0 2; do
  grep -q "statuses of platoon $p arrive too: this console's status line shows platoon 1" \
    "$WORK/console.log" || fail "the console did not say it shows platoon 1, not $p"
done
if grep -E "^status platoon [02] " "$WORK/console.log" | grep -q .; then
  fail "the status line showed another platoon than 1"
fi
grep -qE "^status platoon 1 " "$WORK/console.log" || fail "no status line of platoon 1"
history_json >"$WORK/history.jsonl"
diag() { jq -r "select(.event == \"diagnosis\" and .platoon == $1) | \"\(.vehicle) \(.component)\"" \
  "$WORK/history.jsonl" | sort | tr '\n' ';'; }
for p in 0 1; do
  [ "$(diag $p)" = "1 ir_front;2 encoder_right;" ] || fail "platoon $p's diagnoses: '$(diag $p)'"
done
[ "$(diag 2)" = "1 ir_front;" ] || fail "platoon 2's diagnoses (its monitor killed at ≈ 30 s): '$(diag 2)'"
run_of() { jq -r "select(.platoon == $1) | .monitor_run" "$WORK/history.jsonl" | sort -u | tr '\n' ' '; }
log "runs: platoon 0 $(run_of 0)| 1 $(run_of 1)| 2 $(run_of 2)"
[ "$(run_of 0)" = "$(run_of 1)" ] || fail "platoons 0 and 1 not served by one monitor run"
[ "$(run_of 0)" != "$(run_of 2)" ] || fail "platoon 2 served by monitor A's run"
[ "$(run_of 2 | wc -w)" -eq 1 ] || fail "platoon 2's alarms of more than one run"
log "ok"
