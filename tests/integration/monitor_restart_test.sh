#!/usr/bin/env bash
# A monitor killed and restarted mid-run: paper C at time-scale 4; the monitor is
# killed (SIGKILL) at t ≈ 35 s, after vehicle 1's front IR diagnosis, and a new one started on
# the running platoon. The console records the restart (one p0/monitor change) and closes every
# alarm the dead run left active (one monitor_restarted change each, in the new run) instead of
# leaving them active forever; the page shows the restart and the closed alarms until they are
# acknowledged. The new run warms up from its first frame (no decision in its first 5 s), finds
# again the IR fault still present and diagnoses the encoder fault of 53 s: nothing else.
source "$(dirname "$0")/lib.sh"

start_console console
url=$(web_url console)
url=${url%/}
start_platoon "$SRC/deploy/scenarios/paper_c.yaml" 4 62
wait_until 30 "the r1 diagnosis" grep -q "diagnosis/v1/ir_front #1" "$WORK/monitor.log"
wait_until 20 "t ≥ 35 s on the console" grep -qE "status platoon 0 t= +(3[5-9]|4[0-9])\." "$WORK/console.log"
log "killing the monitor (pid ${PID_OF[monitor]}) with SIGKILL"
kill -KILL "${PID_OF[monitor]}"
wait "${PID_OF[monitor]}" 2>/dev/null || true
# No clean-up by hand: a supervised restart gets none either.
start monitor2 "$BIN/rsu_monitor" --scenario "$SRC/deploy/scenarios/paper_c.yaml" --duration 62 \
  "${DDS_ARGS[@]}"
wait_until 20 "the console following the new run" grep -q "replaced run" "$WORK/console.log"
log "$(grep -o 'monitor run .* closed' "$WORK/console.log")"
# The page: the restart is on the board, to be acknowledged; nothing of the old run is active.
state=$(curl -sf "$url/api/state") || fail "no /api/state"
echo "$state" | jq -e '.alarms[] | select(.alarm_id == "p0/monitor" and .event == "monitor_restarted"
  and .isa_state == "cleared_unacknowledged")' >/dev/null || fail "the page shows no restart: $state"
wait_exit monitor2 60
for i in 0 1 2; do wait_exit "agent$i" 20; done
wait_until 20 "the encoder diagnosis of the new run" has_changes 1 '"vehicle":2,"component":"encoder_right"'
kill -INT "${PID_OF[console]}"
wait_exit console 10
history_json >"$WORK/history.jsonl"
log "$(grep -o 'summary: .*' "$WORK/monitor2.log")"

restart=$(jq -c 'select(.alarm_id == "p0/monitor")' "$WORK/history.jsonl")
[ "$(echo "$restart" | grep -c .)" -eq 1 ] || fail "expected one restart change, got: $restart"
run1=$(jq -r 'select(.seq > 0) | .monitor_run' "$WORK/history.jsonl" | head -1)
run2=$(echo "$restart" | jq -r .monitor_run)
t_restart=$(echo "$restart" | jq -r .t_s)
log "run $run1 → run $run2 at t = $t_restart s"
[ "$run1" != "$run2" ] || fail "the restart did not change the run"
# Every alarm the dead run left active is closed, once, by the new run; none other.
active=$(jq -rs --arg r "$run1" 'map(select(.monitor_run == $r)) | group_by(.alarm_id)
  | map(last | select(.state == "raised" or (.event | startswith("diagnosis"))) | .alarm_id) | sort | .[]' \
  "$WORK/history.jsonl")
closed=$(jq -rs --arg r "$run2" 'map(select(.monitor_run == $r and .event == "monitor_restarted"
  and .alarm_id != "p0/monitor")) | map(.alarm_id) | sort | .[]' "$WORK/history.jsonl")
log "active at the kill: ${active//$'\n'/ }; closed: ${closed//$'\n'/ }"
echo "$active" | grep -qx "p0/diagnosis/v1/ir_front" || fail "the old run's diagnosis was not active"
[ "$active" = "$closed" ] || fail "closed ≠ active at the kill"
# The new run: the IR fault found again after its warm-up, the encoder fault, nothing else; no
# system or component decision within 5 s of its first frame.
diagnoses=$(jq -rc --arg r "$run2" 'select(.monitor_run == $r and (.event | startswith("diagnosis")))
  | "\(.vehicle) \(.component)"' "$WORK/history.jsonl" | sort -u)
log "diagnoses of the new run: ${diagnoses//$'\n'/ }"
[ "$diagnoses" = $'1 ir_front\n2 encoder_right' ] || fail "the new run's diagnoses: $diagnoses"
# Its warm-up counts from its first frame with data: not before the first sample it heard (each
# vehicle's first sample is logged). Frames it assembled before, of the platoon's truth alone,
# do not count (counted, frames from tick 4518 and a first sample at 4785 left 2.3 s of data).
first_tick=$(grep -oE "heard from at tick [0-9]+" "$WORK/monitor2.log" | grep -oE "[0-9]+" |
  sort -n | head -1)
[ -n "$first_tick" ] || fail "the new run heard no sample"
t_first=$(awk -v k="$first_tick" 'BEGIN { printf "%.2f", k * 0.01 }')
log "the new run's first sample: tick $first_tick (t = $t_first s)"
early=$(jq -c --arg r "$run2" --argjson t "$t_first" 'select(.monitor_run == $r and .seq > 0
  and (.level == "system" or .level == "component") and .t_s < $t + 4.99)' "$WORK/history.jsonl")
[ -z "$early" ] || fail "decisions within the new run's warm-up: $early"
log "ok"
