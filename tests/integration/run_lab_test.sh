#!/usr/bin/env bash
# The main job in the lab: `deploy/run.sh --lab` (launch_platoon.sh) runs paper C with every
# process on an emulated host of its own (UDP only): the two DESIGN §7 diagnoses reach the
# history, the web console of the console's host answers on 127.0.0.1 of this machine, and when
# the run is over no namespace of the lab is left.
source "$(dirname "$0")/lib.sh"
lab_require
port=$((18000 + DOMAIN))
build=$(dirname "$BIN")

"$SRC/deploy/launch_platoon.sh" "$SRC/deploy/scenarios/paper_c.yaml" --lab --time-scale 10 \
  --duration 58 --domain "$DOMAIN" --db "$WORK/alarms.sqlite" --build-dir "$build" \
  --http-port "$port" >"$WORK/launch.log" 2>&1 &
launcher=$!
PIDS+=($launcher)

# The page's API from this machine, through the forwarder, while the run goes on.
api_state() {
  exec 3<>"/dev/tcp/127.0.0.1/$port" || return 1
  printf 'GET /api/state HTTP/1.0\r\nHost: 127.0.0.1:%s\r\n\r\n' "$port" >&3
  timeout 3 cat <&3 >"$WORK/state.http"
  exec 3<&-
  grep -q '"monitor"' "$WORK/state.http"
}
wait_until 60 "the web console's API on 127.0.0.1:$port" api_state
lab=$(grep -o 'lab run[0-9]*' "$WORK/launch.log" | head -n 1 | cut -d' ' -f2)
[ -n "$lab" ] || fail "the launcher did not say which lab it made"
ip netns list | grep -q "^$lab-monitor" || fail "no namespace $lab-monitor while running"

wait_until 90 "the end of the run" bash -c "! kill -0 $launcher 2>/dev/null"
wait "$launcher" || fail "launch_platoon --lab exited with status $?: $(tail -5 "$WORK/launch.log")"
log "$(grep -o 'rsu_monitor summary: .*' "$WORK/launch.log")"
expect_paper_c_diagnoses
if ip netns list | grep -q "^$lab-"; then fail "namespaces of $lab left after the run"; fi
STATUS=0
