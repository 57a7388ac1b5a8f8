#!/usr/bin/env bash
# Replay: a recorded log of paper C (fdi simulate --out) replayed by three agents, the monitor
# taking its roadside spacings from the same log, gives the same two diagnoses.
source "$(dirname "$0")/lib.sh"

scenario=$SRC/deploy/scenarios/paper_c.yaml
"$BIN/fdi" simulate --scenario "$scenario" --out "$WORK/run.csv" >/dev/null 2>&1 ||
  fail "fdi simulate failed"
start_console console
start monitor "$BIN/rsu_monitor" --scenario "$scenario" --duration 58 --replay "$WORK/run.csv" \
  "${DDS_ARGS[@]}"
epoch=$(($(date +%s%3N) + 3000))
for i in 0 1 2; do
  start "agent$i" "$BIN/vehicle_agent" --scenario "$scenario" --vehicle "$i" --time-scale 10 \
    --duration 58 --epoch "$epoch" --replay "$WORK/run.csv" "${DDS_ARGS[@]}"
done
wait_exit monitor 60
for i in 0 1 2; do wait_exit "agent$i" 20; done
wait_until 10 "both diagnoses in the history" has_changes 2 '"event":"diagnosis"'
kill -INT "${PID_OF[console]}"
wait_exit console 10
log "$(monitor_summary)"
expect_paper_c_diagnoses
log "ok"
