#!/usr/bin/env bash
# The roadside sensor as its own publisher: paper scenario C from one
# platoon_publisher that writes one fdi/roadside_scan per tick instead of every vehicle's truth,
# and a monitor that takes its spacings from the scans (--roadside scan, no truth reader). The
# console's history ends with exactly the two diagnoses of DESIGN §7, every frame complete.
source "$(dirname "$0")/lib.sh"

scenario=$SRC/deploy/scenarios/paper_c.yaml
start_console console
start monitor "$BIN/rsu_monitor" --scenario "$scenario" --duration 58 --roadside scan \
  "${DDS_ARGS[@]}"
start publisher "$BIN/platoon_publisher" --scenario "$scenario" --duration 58 --time-scale 10 \
  --roadside scan --epoch $(($(date +%s%3N) + 3000)) "${DDS_ARGS[@]}"
wait_exit monitor 60
wait_exit publisher 20
wait_until 20 "both diagnoses in the console's history" has_changes 2 '"event":"diagnosis"'
kill -INT "${PID_OF[console]}"
wait_exit console 10
log "$(monitor_summary)"
grep -q "roadside spacings from fdi/roadside_scan" "$WORK/monitor.log" ||
  fail "the monitor did not take its spacings from the scans"
grep -q 'summary: frames=5800 incomplete=0 ' "$WORK/monitor.log" ||
  fail "the monitor did not assemble 5800 complete frames"
grep -qE 'summary: .* invalid=0 ' "$WORK/monitor.log" || fail "pieces refused as invalid"
expect_paper_c_diagnoses
[ "$(count_json '"level":"communication"')" -eq 0 ] || fail "unexpected communication alarm"
log "ok"
