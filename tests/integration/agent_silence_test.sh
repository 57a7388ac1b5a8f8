#!/usr/bin/env bash
# A vehicle that goes silent: agent 2 is stopped (SIGSTOP) for 1 s, resumed, then killed
# (SIGKILL). The monitor raises a communication alarm for vehicle 2 each time (within 0.5 s of
# wall time), clears it when the agent is heard again, and raises nothing for vehicles 0 and 1.
# The restoration says why vehicle 2 was silent: its agent was behind its schedule (the tick it
# resumed with was written about 1 s after it was due), not the network.
source "$(dirname "$0")/lib.sh"

scenario=$SRC/deploy/scenarios/paper_a.yaml
start_console console
start_platoon "$scenario" 5 40
wait_until 20 "the monitor hears vehicle 2" grep -q "vehicle 2 heard from" "$WORK/monitor.log"
sleep 2
kill -STOP "${PID_OF[agent2]}"
t_stop=$(clock_ms)
wait_until 5 "communication_lost for vehicle 2" grep -q "communication/v2 #1 communication_lost" "$WORK/monitor.log"
sleep 1
kill -CONT "${PID_OF[agent2]}"
wait_until 10 "communication_restored for vehicle 2" \
  grep -q "communication/v2 #2 communication_restored" "$WORK/monitor.log"
sleep 1
kill -KILL "${PID_OF[agent2]}"
t_kill=$(clock_ms)
wait_until 5 "communication_lost again for vehicle 2" \
  grep -q "communication/v2 #3 communication_lost" "$WORK/monitor.log"
wait_exit monitor 60
wait_exit agent0 20
wait_exit agent1 20
sleep 1
kill -INT "${PID_OF[console]}"
wait_exit console 10
# How soon: the monitor's own stamp of the alarm line against the moment of the signal.
stop_ms=$(ms_between "$t_stop" "$(logged_ms "$WORK/monitor.log" "communication/v2 #1 communication_lost")")
kill_ms=$(ms_between "$t_kill" "$(logged_ms "$WORK/monitor.log" "communication/v2 #3 communication_lost")")
log "$(monitor_summary); alarm $stop_ms ms after SIGSTOP, $kill_ms ms after SIGKILL"
[ "$stop_ms" -le 500 ] || fail "the alarm came $stop_ms ms after SIGSTOP (promised: within 500 ms)"
[ "$kill_ms" -le 500 ] || fail "the alarm came $kill_ms ms after SIGKILL (promised: within 500 ms)"
history_json >"$WORK/history.jsonl"
cat "$WORK/history.jsonl"
[ "$(grep -c '"alarm_id":"p0/communication/v2"' "$WORK/history.jsonl")" -eq 3 ] ||
  fail "expected 3 changes of p0/communication/v2 in the history"
restored=$(grep '"event":"communication_restored"' "$WORK/history.jsonl" | head -n 1)
case $restored in
  *"its agent was behind its schedule"*"not the network"*) ;;
  *) fail "the restoration does not say the agent was behind its schedule: $restored" ;;
esac
grep -q "silences ended by cause: agent_behind=1$" "$WORK/monitor.log" ||
  fail "the monitor's summary does not count one silence of an agent behind its schedule"
if grep -v '"vehicle":2' "$WORK/history.jsonl" | grep -q .; then
  fail "an alarm for another vehicle than 2"
fi
[ "$(grep -c '"event":"diagnosis"' "$WORK/history.jsonl")" -eq 0 ] || fail "unexpected diagnosis"
log "ok"
