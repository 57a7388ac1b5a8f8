#!/usr/bin/env bash
# The web console of a fleet: 10 platoons × 20 vehicles, one rsu_monitor --fleet,
# each platoon from its own platoon_publisher (one roadside scan per tick), at a quarter of real
# time (10 × 20 × 25 = 5000 samples/s: 20 000 do not fit on a 2-core machine beside a browser);
# platoon 4 has follower 7's front IR fault. In headless chromium (tests/web/console_fleet.mjs):
# the fleet list, the page's responsiveness, the drill-down to platoon 4 and its compact view.
# Then the history: the diagnosis under platoon 4, nothing for the other nine. Ten publishers,
# the monitor, the console and chromium on 2 cores stall one another for up to ≈ 0.3 s of wall
# clock (seen: frames assembled without a publisher's vehicles, and a vehicle called silent at
# the default 0.3 s): the monitor waits longer for a frame and for a silent vehicle here, as it
# would be told to on such a host; this test is of the console, not of those timeouts.
source "$(dirname "$0")/lib.sh"

require_browser
artifacts=$ARTIFACTS
platoons=10 faulty=4
ok=$SRC/tests/integration/scenarios/fleet20.yaml
bad=$SRC/tests/integration/scenarios/fleet20_fault.yaml
{
  echo "platoons:"
  for ((p = 0; p < platoons; ++p)); do
    echo "  - {platoon: $p, scenario: $([ $p -eq $faulty ] && echo "$bad" || echo "$ok")}"
  done
} >"$WORK/fleet.yaml"

start_console console
url=$(web_url console)
start monitor "$BIN/rsu_monitor" --fleet "$WORK/fleet.yaml" --roadside scan --frame-wait 0.5 \
  --max-frame-wait 2 --silence-timeout 2 "${DDS_ARGS[@]}"
wait_until 20 "the monitor of $platoons platoons" grep -q "monitor of platoon $((platoons - 1)) " \
  "$WORK/monitor.log"
# The browser first (its start takes the machine's cores for a few seconds), then the platoons.
start browser node "$SRC/tests/web/console_fleet.mjs" --url "$url" --platoons "$platoons" \
  --vehicles 20 --faulty "$faulty" --seconds 8 --artifacts "$artifacts"
wait_until 30 "the page to open" grep -q "^open " "$WORK/browser.log"
epoch=$(($(date +%s%3N) + 4000))
for ((p = 0; p < platoons; ++p)); do
  start "publisher$p" "$BIN/platoon_publisher" --scenario "$([ $p -eq $faulty ] && echo "$bad" || echo "$ok")" \
    --platoon "$p" --time-scale 0.25 --roadside scan --epoch "$epoch" "${DDS_ARGS[@]}"
done
wait_exit browser 110 || true
cat "$WORK/browser.log"
grep -q "ok   all fleet checks passed" "$WORK/browser.log" || fail "the fleet page checks failed"
wait_exit monitor 90
for ((p = 0; p < platoons; ++p)); do wait_exit "publisher$p" 20; done
grep "summary: " "$WORK/monitor.log" | while read -r line; do log "monitor: ${line##*] }"; done
for ((p = 0; p < platoons; ++p)); do
  incomplete=$(grep -oE "platoon $p: summary: frames=1200 incomplete=[0-9]+" "$WORK/monitor.log" |
    grep -oE "[0-9]+$") || fail "platoon $p: no summary of its 1200 frames"
  [ "$incomplete" -le 12 ] || fail "platoon $p: $incomplete of 1200 frames incomplete (over 1 %)"
done
wait_until 10 "the diagnosis in the console's history" has_changes 1 '"event":"diagnosis"'
history_json >"$WORK/history.jsonl"
diagnoses=$(jq -r 'select(.event == "diagnosis") | "\(.platoon) \(.vehicle) \(.component)"' \
  "$WORK/history.jsonl" | sort -u | tr '\n' ';')
[ "$diagnoses" = "$faulty 7 ir_front;" ] || fail "diagnoses: '$diagnoses' (expected '$faulty 7 ir_front;')"
others=$(jq -c "select(.platoon != $faulty)" "$WORK/history.jsonl" | head -n 3)
[ -z "$others" ] || fail "changes stored for fault-free platoons: $others"
log "ok"
