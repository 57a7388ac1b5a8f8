#!/usr/bin/env bash
# The main job in the lab: `deploy/run.sh --lab` (launch_platoon.sh) runs paper C with every
# process on an emulated host of its own (UDP only): the two DESIGN §7 diagnoses reach the
# history, the web console of the console's host answers on 127.0.0.1 of this machine, and when
# the run is over no namespace of the lab is left. LAB_SECURE=1: `deploy/run.sh --lab --secure`,
# every process with DDS Security (the PKI made by the launcher) and the same diagnoses.
source "$(dirname "$0")/lib.sh"
lab_require
port=$((18000 + DOMAIN))
build=$(dirname "$BIN")
scale=10 secure=()
if [ "${LAB_SECURE:-0}" = 1 ]; then
  # Security costs CPU on both sides (docs/PERFORMANCE.md): a slower clock on 2 cores.
  scale=2 secure=(--secure --pki "$WORK/pki")
fi

"$SRC/deploy/launch_platoon.sh" "$SRC/deploy/scenarios/paper_c.yaml" --lab --time-scale "$scale" \
  --duration 58 --domain "$DOMAIN" --db "$WORK/alarms.sqlite" --build-dir "$build" \
  --http-port "$port" --logs "$WORK/launch" "${secure[@]+"${secure[@]}"}" >"$WORK/launch.log" 2>&1 &
launcher=$!
PIDS+=("$launcher")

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
if [ ${#secure[@]} -gt 0 ]; then
  grep -q "DDS Security on, PKI $WORK/pki" "$WORK/launch.log" || fail "the launcher did not say it runs secure"
  # The console prints to the launcher's output, the others to their logs.
  secured=$(grep -l "security: identity" "$WORK"/launch/*.log | wc -l)
  [ "$secured" -eq 4 ] || fail "$secured of the monitor and 3 agents ran secure"
  grep -q "host_console info security: identity console_main" "$WORK/launch.log" ||
    fail "the console did not run secure"
  [ "$(stat -c %a "$WORK/pki/identities/p0_monitor/key.pem")" = 600 ] || fail "a key is not 0600"
  # Unicast discovery to every emulated host (Fast DDS 2.9.1's race over multicast), and no
  # service warned of multicast discovery under security.
  grep -qE "discovery unicast to 10\.213\.[0-9]+\.[0-9]+(,10\.213\.[0-9]+\.[0-9]+){4}" \
    "$WORK/launch.log" || fail "the launcher did not make the lab's discovery unicast to its 5 hosts"
  if grep -q "security: .*multicast group" "$WORK/launch.log" "$WORK"/launch/*.log; then
    fail "a service warned of multicast discovery under security"
  fi
fi
if ip netns list | grep -q "^$lab-"; then fail "namespaces of $lab left after the run"; fi
