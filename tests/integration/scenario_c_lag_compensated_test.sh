#!/usr/bin/env bash
# Paper scenario C over DDS with the monitor's lag-compensated detector (rsu_monitor
# --detector lag_compensated, DESIGN §6): the same two diagnoses of DESIGN §7 in the console's
# history, and the monitor says which detector it runs.
source "$(dirname "$0")/lib.sh"

MONITOR_ARGS=(--detector lag_compensated)
start_console console
start_platoon "$SRC/deploy/scenarios/paper_c.yaml" 10 58
end_paper_c_run 60

log "$(monitor_summary)"
grep -q "detector lag_compensated" "$WORK/monitor.log" || fail "the monitor does not name its detector"
expect_paper_c_diagnoses
grep -E '"vehicle":1,' "$WORK/diagnoses.jsonl" | grep -qE '"t_s":(28|29)\.' || fail "r1 diagnosis time"
grep -E '"vehicle":2,' "$WORK/diagnoses.jsonl" | grep -qE '"t_s":(53|54|55)\.' || fail "r2 diagnosis time"
[ "$(count_json '"level":"communication"')" -eq 0 ] || fail "unexpected communication alarm"
log "ok"
