#!/usr/bin/env bash
# The console killed hard 20 times during paper C: at random moments (0.3–1.5 s
# after each start: before it matched, while alarms arrive, right after a web acknowledgement),
# each time restarted on the same SQLite file, without cleaning shared memory by hand (the
# default profile: a restarted console must not stay deaf). After the run the history holds
# every change the monitor published, each once; every acknowledgement the page answered 200 is
# stored; PRAGMA integrity_check is ok.
source "$(dirname "$0")/lib.sh"

db=$WORK/alarms.sqlite
cycles=${KILL_CYCLES:-20}
# Paper C to 76 s (38 s at time-scale 2, both faults diagnosed by 60 s): longer than the 20
# cycles (≈ 25 s), even on a loaded machine.
start_platoon "$SRC/deploy/scenarios/paper_c.yaml" 2 76
RANDOM=13  # the moments are random, the run reproducible
acks=0
for ((c = 1; c <= cycles; ++c)); do
  start "console$c" "$BIN/host_console" --db "$db" --status-every 1 --http-port 0 "${DDS_ARGS[@]}"
  pid=${PID_OF[console$c]}
  # An acknowledgement from the page in every other cycle, of whatever the board holds.
  if ((c % 2 == 0)) && url=$(web_url "console$c") && url=${url%/}; then
    # Whatever the board holds once this console has caught up with the history.
    for ((k = 0; k < 20; ++k)); do
      curl -sf --max-time 1 "$url/api/state" | jq -e '.alarms | length > 0' >/dev/null && break
      sleep 0.05
    done
    id=$(curl -sf --max-time 2 "$url/api/state" | jq -r '[.alarms[] | select(.acknowledged | not)][0].alarm_id // empty' || true)
    if [ -n "$id" ] && curl -sf --max-time 2 -X POST -H 'Content-Type: application/json' -d '{"operator":"cycle'"$c"'"}' \
      "$url/api/alarms/$(jq -rn --arg i "$id" '$i | @uri')/ack" >/dev/null; then
      echo "$id cycle$c" >>"$WORK/acks.txt"
      acks=$((acks + 1))
    fi
  fi
  sleep "$(awk -v r=$RANDOM 'BEGIN { printf "%.2f", 0.3 + 1.2 * r / 32767 }')"
  kill -KILL "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
done
log "$cycles consoles killed, $acks acknowledgement(s) answered"
kill -0 "${PID_OF[monitor]}" 2>/dev/null || fail "the run ended before the kill cycles did (too loaded a machine)"
start_console console "$db"
wait_until 20 "the last console matching the monitor" grep -q "1 alarm writer(s) matched" "$WORK/console.log"
wait_exit monitor 90
for i in 0 1 2; do wait_exit "agent$i" 20; done
summary=$(monitor_summary)
[[ $summary =~ alarms=([0-9]+) ]] || fail "no monitor summary"
published=${BASH_REMATCH[1]}
wait_until 20 "all $published changes in the history" has_changes "$published"
kill -INT "${PID_OF[console]}"
wait_exit console 10
log "$summary"
expect_history_is_published "$published"
no_duplicate_changes || fail "a change lost or stored twice (a gap or a repeat in an alarm's seq)"
[ "$(sqlite3 "$db" 'PRAGMA integrity_check;')" = ok ] || fail "integrity_check: $(sqlite3 "$db" 'PRAGMA integrity_check;')"
if [ -f "$WORK/acks.txt" ]; then
  while read -r id who; do
    [ "$(sqlite3 "$db" "SELECT COUNT(*) FROM alarm_ack WHERE alarm_id = '$id' AND operator = '$who'")" -ge 1 ] ||
      fail "the acknowledgement of $id by $who (answered 200) is not stored"
  done <"$WORK/acks.txt"
fi
[ "$(grep -c '"event":"diagnosis"' "$WORK/history.jsonl")" -eq 2 ] || fail "expected 2 diagnoses"
log "ok"
