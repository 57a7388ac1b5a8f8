#!/usr/bin/env bash
# The web console stays responsive with a 20-vehicle platoon at 100 Hz in real time: the
# platoon (20 vehicles from one platoon_publisher process: 20 vehicle_agent processes and a
# browser do not fit on a 2-core machine), the monitor and the console over Fast DDS, and the
# page in headless chromium
# (tests/web/console_load.mjs) measuring the statuses it is sent (decimated to --web-rate 5 Hz,
# not the 100 Hz of the samples), its event-loop lag, long tasks, frame rate and the latency of
# a filter change. Figures are printed; the screenshot goes to $FDI_ARTIFACTS_DIR.
source "$(dirname "$0")/lib.sh"

require_browser
artifacts=$ARTIFACTS

start_console console
url=$(web_url console)
# The browser first (its start takes the machine's cores for a few seconds), then the platoon.
start browser node "$SRC/tests/web/console_load.mjs" --url "$url" --vehicles 20 --seconds 12 \
  --artifacts "$artifacts" --max-rate 5
wait_until 30 "the page to open" grep -q "^open " "$WORK/browser.log"
scenario=$(dirname "$0")/scenarios/platoon20.yaml
start monitor "$BIN/rsu_monitor" --scenario "$scenario" "${DDS_ARGS[@]}"
# Tick 0 three seconds ahead: the monitor has discovered the publisher by then.
start publisher "$BIN/platoon_publisher" --scenario "$scenario" \
  --epoch $(($(date +%s%3N) + 3000)) "${DDS_ARGS[@]}"
wait_exit browser 90 || true
wait_exit publisher 60
cat "$WORK/browser.log"
grep -q '"ok": true' "$WORK/browser.log" || fail "the load test failed"
wait_exit monitor 60
summary=$(monitor_summary)
log "$summary"
# The monitor ran at 100 Hz: all 3000 frames of the 30 s.
[[ $summary =~ frames=3000\ incomplete=0\  ]] ||
  fail "the monitor did not assemble all 3000 frames complete"
log "ok"
