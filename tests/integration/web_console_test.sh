#!/usr/bin/env bash
# The web console end to end in a real browser (Debian chromium, headless, driven by
# playwright-core: tests/web/console_e2e.mjs) against scenario C over Fast DDS at time-scale 2:
# the first alarm appears on the page, the operator acknowledges it, the state changes on the
# page and in SQLite, the plots have data, bad requests get clear HTTP errors, the history view
# filters by level, a page opened mid-run has the same board and its plots at once; then the
# console is restarted on the same port and database and the page reconnects by itself with
# the acknowledged state and its plots. The acknowledgement reaches a second console over
# fdi/alarm_ack. The server listens on loopback only.
# Screenshots: $FDI_ARTIFACTS_DIR (default build/artifacts/web_console).
source "$(dirname "$0")/lib.sh"

require_browser
artifacts=$ARTIFACTS

db=$WORK/alarms.sqlite
start_console console "$db"
url=$(web_url console)
port=${url##*:}
port=${port%/}
log "web console at $url"
# Loopback only by default: the listening socket is bound to 127.0.0.1, nothing else.
listening=$(ss -Hltn "sport = :$port" | awk '{print $4}')
[ "$listening" = "127.0.0.1:$port" ] || fail "the web console listens on '$listening'"

# A second console (terminal only): an acknowledgement made on the page reaches it over
# fdi/alarm_ack.
start console_b "$BIN/host_console" --db "$WORK/other.sqlite" --no-web --status-every 5 \
  "${DDS_ARGS[@]}"
start_platoon "$SRC/deploy/scenarios/paper_c.yaml" 2 100

# The restart the browser test asks for: stop the console, start it again on the same port and
# database (its pid in a .pid file, so that the test's cleanup stops it too).
cat >"$WORK/restart_console.sh" <<RESTART
#!/usr/bin/env bash
set -e
kill -INT ${PID_OF[console]} 2>/dev/null || true
while kill -0 ${PID_OF[console]} 2>/dev/null; do sleep 0.1; done
"$BIN/host_console" --db "$db" --status-every 1 --http-port $port ${DDS_ARGS[*]} \
  >"$WORK/console2.log" 2>&1 &
echo \$! >"$WORK/console2.pid"
RESTART
chmod +x "$WORK/restart_console.sh"

node "$SRC/tests/web/console_e2e.mjs" --url "$url" --db "$db" --host-console "$BIN/host_console" \
  --artifacts "$artifacts" --restart "$WORK/restart_console.sh" --timeout 90 \
  >"$WORK/browser.log" 2>&1 || { cat "$WORK/browser.log"; fail "the browser test failed"; }
cat "$WORK/browser.log"
acked=$(grep -o '"alarm_acked": "[^"]*"' "$WORK/browser.log" | cut -d'"' -f4)
[ -n "$acked" ] || fail "the browser test names no acknowledged alarm"
acked_in_other() {
  "$BIN/host_console" history --db "$WORK/other.sqlite" --json |
    grep "\"alarm_id\":\"$acked\"" | tail -n 1 | grep -q '"acknowledged":true'
}
wait_until 10 "the other console to store the acknowledgement of $acked" acked_in_other
grep -q "ACK        $acked by" "$WORK/console_b.log" || fail "the other console did not print the ACK"
log "the other console stored and printed the acknowledgement of $acked"
[ -s "$artifacts/web_console.png" ] || fail "no screenshot"
log "ok (screenshots in $artifacts)"
