#!/usr/bin/env bash
# Discovery Server mode with multicast blocked: scenario C end to end. A site inventory whose
# hosts sit in four subnets, one of them running fast-discovery-server; the lab builds one
# emulated host per inventory host with its address (netlab.sh up --site) and every host drops
# all multicast in and out (--drop-multicast); each host runs the very command of a real
# deployment, deploy/run.sh --site FILE --host NAME, with one common --epoch. Shows: multicast
# really is dropped (a datagram to the SPDP group is refused and counted on every host), the
# services are Discovery Server clients, and exactly the two paper-C diagnoses reach the
# console's SQLite. Time-scale 3 (as lab_cut and lab_partition): at 10, on the 2-core machine
# loaded by other builds, runs of this test lost ~45 % of the samples (so did run_lab then;
# docs/NETWORK.md); the communication alarms are logged, not asserted (a starved monitor on
# that machine once went 0.8 s without samples of two vehicles).
source "$(dirname "$0")/lib.sh"
lab_require
scale=3
build=$(dirname "$BIN")
site=$WORK/site.yaml
cat >"$site" <<EOF_SITE
site: lab-discovery-server
discovery:
  mode: server
  server: {host: ds, port: 11811, id: 0}
run:
  scenario: $SRC/deploy/scenarios/paper_c.yaml
  time_scale: $scale
  duration_s: 58
  domain: $DOMAIN
hosts:
  - name: ds
    address: 10.20.0.2
    roles: [discovery_server]
  - name: rsu
    address: 10.20.0.3
    roles: [monitor]
  - name: office
    address: 10.30.0.5
    roles: [console]
  - name: car0
    address: 10.40.0.10
    roles: [{agent: 0}]
  - name: car1
    address: 10.40.0.11
    roles: [{agent: 1}]
  - name: car2
    address: 10.41.0.12
    roles: [{agent: 2}]
EOF_SITE
hosts=(ds rsu office car0 car1 car2)
lab_up_site "$site" --drop-multicast

# multicast_out HOST: packets the multicast rule of HOST's OUTPUT chain has dropped.
multicast_out() {
  on "$1" iptables -nvxL OUTPUT | awk '/fdi-lab-no-multicast/ { s += $1 } END { print s + 0 }'
}
for h in "${hosts[@]}"; do
  before=$(multicast_out "$h")
  if on "$h" bash -c 'echo probe >/dev/udp/239.255.0.1/7400' 2>/dev/null; then
    fail "host $h could send a datagram to the SPDP multicast group"
  fi
  [ "$(multicast_out "$h")" -gt "$before" ] || fail "host $h: the multicast probe was not dropped by the rule"
done
log "multicast refused and counted on every host"

# run_host NAME [OPTIONS...]: deploy/run.sh --site for host NAME, on its emulated host.
run_host() {
  start "$1" "${ON[@]}" "$1" "$SRC/deploy/run.sh" --site "$site" --host "$1" --epoch "$epoch" \
    --no-build --build-dir "$build" --logs "$WORK/$1" "${@:2}"
}
epoch=$(($(date +%s%3N) + 8000))
run_host ds
wait_until 10 "the discovery server" grep -q "discovery server up" "$WORK/ds.log"
run_host office --db "$WORK/alarms.sqlite" --no-web
run_host rsu
for i in 0 1 2; do run_host "car$i"; done
vehicles_heard() {
  local c
  c=$(grep -c "heard from at tick" "$WORK/rsu/rsu_monitor.log" 2>/dev/null || true)
  [ "${c:-0}" -ge 3 ]
}
wait_until 30 "the monitor hearing all three vehicles" vehicles_heard
for h in rsu office car0 car1 car2; do
  grep -q '<discoveryProtocol>CLIENT</discoveryProtocol>' "$WORK/$h/profile.xml" ||
    fail "the profile of $h is not a Discovery Server client"
done
wait_exit rsu 90
for i in 0 1 2; do wait_exit "car$i" 20; done
wait_until 20 "both diagnoses in the console's history" has_changes 2 '"event":"diagnosis"'
# The serving hosts end on SIGTERM (what Ctrl-C would do), with status 0.
kill -TERM "${PID_OF[office]}"
wait_exit office 15
kill -TERM "${PID_OF[ds]}"
wait_exit ds 15

drops=""
for h in "${hosts[@]}"; do drops+="$h $(multicast_out "$h") "; done
log "$(grep -o 'summary: .*' "$WORK/rsu/rsu_monitor.log"); multicast dropped out per host: $drops"
log "communication alarm changes: $(count_json '"level":"communication"')"
expect_paper_c_diagnoses
