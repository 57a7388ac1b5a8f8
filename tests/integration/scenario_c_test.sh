#!/usr/bin/env bash
# Paper scenario C over DDS (time-scaled, cut after the second fault's diagnosis): the console's
# SQLite history ends with exactly the two diagnoses of DESIGN §7. DETECTOR=NAME (CMake's ENV):
# the monitor runs that detector (rsu_monitor --detector) and its log names it.
source "$(dirname "$0")/lib.sh"

[ -n "${DETECTOR:-}" ] && MONITOR_ARGS=(--detector "$DETECTOR")
start_console console
start_platoon "$SRC/deploy/scenarios/paper_c.yaml" 10 58
end_paper_c_run 60

log "$(monitor_summary)"
if [ -n "${DETECTOR:-}" ]; then
  grep -q "detector $DETECTOR" "$WORK/monitor.log" || fail "the monitor does not name its detector"
fi
expect_paper_c_diagnoses
# r1 at ≈28.7 s (DESIGN §7: within a second of the 28 s onset), r2 at ≈54 s.
grep -E '"vehicle":1,' "$WORK/diagnoses.jsonl" | grep -qE '"t_s":(28|29)\.' || fail "r1 diagnosis time"
grep -E '"vehicle":2,' "$WORK/diagnoses.jsonl" | grep -qE '"t_s":(53|54|55)\.' || fail "r2 diagnosis time"
[ "$(count_json '"level":"communication"')" -eq 0 ] || fail "unexpected communication alarm"
log "ok"
