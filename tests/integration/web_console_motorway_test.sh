#!/usr/bin/env bash
# The web console of a motorway (deploy/run.sh --motorway, tests/integration/motorways/
# handovers.yaml, time-scale 2: the browser is on the page before the first handover) in
# headless chromium (tests/web/console_motorway.mjs): the badge names the RSU responsible for
# platoon 0 as it is handed from rsu_a to rsu_b to rsu_c, the plots mark both handovers, the
# fleet list names each platoon's RSU. Screenshot in build/artifacts/web_console.
source "$(dirname "$0")/lib.sh"

require_browser
port=$(free_port)
start launcher "$SRC/deploy/run.sh" --motorway "$SRC/tests/integration/motorways/handovers.yaml" \
  --time-scale 2 --no-build --http-port "$port" --db "$WORK/alarms.sqlite" --logs "$WORK/launch" \
  --domain "$DOMAIN"
wait_until 20 "the web console" grep -q "web console: http" "$WORK/launcher.log"
start browser node "$SRC/tests/web/console_motorway.mjs" --url "http://127.0.0.1:$port/" \
  --platoon 0 --rsus rsu_a,rsu_b,rsu_c --artifacts "$ARTIFACTS"
wait_exit browser 100 || true
cat "$WORK/browser.log"
grep -q "ok   all motorway checks passed" "$WORK/browser.log" || fail "the motorway page checks failed"
wait_exit launcher 60
log "ok"
