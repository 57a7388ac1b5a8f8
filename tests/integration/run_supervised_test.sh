#!/usr/bin/env bash
# Supervision in the main job: `deploy/run.sh` runs paper C at time-scale 4; vehicle
# agent 1 is killed (SIGKILL) and the console aborted (SIGABRT) mid-run. The launcher restarts
# both after its back-off, with a line each; the restarted agent is heard again (the monitor
# lets its new writer take the vehicle over), the communication alarm it caused is raised and
# cleared (raised within 0.5 s of the kill), the crash causes no diagnosis (paper C's two
# only), the console stores on, every change once; the launcher ends with status 0 and
# reports the restarts. No duplicate-source alarm: the old writer's lost liveliness releases the
# vehicle to the new one at once, in the monitor and in the neighbours' agents.
source "$(dirname "$0")/lib.sh"
build=$(dirname "$BIN")
logs=$WORK/launch

"$SRC/deploy/launch_platoon.sh" "$SRC/deploy/scenarios/paper_c.yaml" --time-scale 4 \
  --duration 58 --domain "$DOMAIN" --profile "$PROFILE" --db "$WORK/alarms.sqlite" \
  --build-dir "$build" --no-build --http-port 0 --logs "$logs" >"$WORK/launch.log" 2>&1 &
launcher=$!
PIDS+=("$launcher")

heard() { grep -q "vehicle $1 heard from" "$logs/rsu_monitor.log" 2>/dev/null; }
for v in 0 1 2; do wait_until 30 "vehicle $v heard" heard "$v"; done
sleep 2
agent=$(cat "$logs/vehicle_agent_1.pid")
log "killing vehicle agent 1 (pid $agent) with SIGKILL"
kill -KILL "$agent"
t_kill=$(clock_ms)
wait_until 20 "the agent's restart" grep -q "vehicle_agent_1 (pid $agent) ended with status 137 (SIGKILL); restart 1 in 1 s" "$logs/restarts.log"
wait_until 20 "the restarted agent heard" grep -q "a new writer took over vehicle 1" "$logs/rsu_monitor.log"
console=$(cat "$logs/host_console.pid")
log "aborting the console (pid $console) with SIGABRT"
kill -ABRT "$console"
wait_until 20 "the console's restart" grep -q "host_console (pid $console) ended with status 134 (SIGABRT); restart 1 in 1 s" "$logs/restarts.log"

wait_until 90 "the end of the run" bash -c "! kill -0 $launcher 2>/dev/null"
rc=0
wait "$launcher" || rc=$?
[ $rc -eq 0 ] || fail "the launcher exited with status $rc: $(tail -5 "$WORK/launch.log")"
log "$(grep -o 'rsu_monitor summary: .*' "$WORK/launch.log")"
grep -q "launch_platoon: 2 restart(s) of crashed services" "$WORK/launch.log" ||
  fail "the launcher did not report the 2 restarts"
[ "$(wc -l <"$logs/restarts.log")" -eq 2 ] || fail "not exactly 2 restarts: $(cat "$logs/restarts.log")"
# The crash shows as the vehicle's communication alarm, raised and cleared again.
has_changes 1 '"alarm_id":"p0/communication/v1".*"state":"raised"' ||
  fail "no communication alarm for the killed vehicle 1"
has_changes 1 '"alarm_id":"p0/communication/v1".*"state":"cleared"' ||
  fail "vehicle 1's communication alarm was not cleared after its restart"
# Within 0.5 s of the kill (the monitor's stamp of its alarm line).
lost_ms=$(ms_between "$t_kill" "$(logged_ms "$logs/rsu_monitor.log" "communication/v1 #1 communication_lost")")
log "vehicle 1's communication alarm $lost_ms ms after SIGKILL"
[ "$lost_ms" -le 500 ] || fail "the communication alarm came $lost_ms ms after SIGKILL (promised: within 500 ms)"
# The neighbours (vehicles 0 and 2) extrapolate vehicle 1 only until its restarted agent's truth
# comes: its old truth writer's lost liveliness hands the vehicle over at once. (Taken over
# after the owner's silence instead, it would be 5 s or more after the kill.)
for nb in 0 2; do
  took=$(logged_ms "$logs/vehicle_agent_$nb.log" "a new writer took over vehicle 1's truth")
  [ -n "$took" ] || fail "vehicle $nb never took vehicle 1's truth from its restarted agent"
  log "vehicle $nb: vehicle 1's new truth writer taken $(ms_between "$t_kill" "$took") ms after the kill"
  [ "$(ms_between "$t_kill" "$took")" -lt 4500 ] ||
    fail "vehicle $nb extrapolated vehicle 1 until its silence take-over, not its lost liveliness"
done
# The crash and the rejoin cause no diagnosis: the run's two faults are found, nothing else.
expect_paper_c_diagnoses
# The restarted agent's new writer took the vehicle over at once (its old one lost its
# liveliness): no second-source alarm.
[ "$(count_json '"event":"duplicate_source"')" -eq 0 ] ||
  fail "the restarted agent was taken for a second source"
no_duplicate_changes || fail "a change stored twice or lost across the console's restart"
# The console stored changes after its restart too (its log is the launcher's output).
[ "$(grep -c "host console: history in" "$WORK/launch.log")" -eq 2 ] ||
  fail "the console did not start a second time"
log "ok"
