#!/usr/bin/env bash
# A whole site inventory in the lab with one command: `deploy/run.sh --site FILE --lab` builds
# one emulated host per inventory host (its address) and runs on each the very command of a real
# deployment, `deploy/run.sh --site FILE --host NAME`, with no --epoch (the agents agree on tick
# 0). Paper C's two diagnoses reach the console's history; the run ends by itself and leaves no
# namespace.
source "$(dirname "$0")/lib.sh"
lab_require
build=$(dirname "$BIN")
site=$WORK/site.yaml
cat >"$site" <<EOF_SITE
site: lab-site
discovery: {mode: multicast}
run:
  scenario: $SRC/deploy/scenarios/paper_c.yaml
  time_scale: 10
  duration_s: 58
  domain: $DOMAIN
hosts:
  - {name: rsu, address: 10.60.0.2, roles: [monitor, console]}
  - {name: car0, address: 10.60.0.10, roles: [{agent: 0}]}
  - {name: car1, address: 10.60.0.11, roles: [{agent: 1}]}
  - {name: car2, address: 10.60.1.12, roles: [{agent: 2}]}
EOF_SITE

"$SRC/deploy/run.sh" --site "$site" --lab --no-build --build-dir "$build" --logs "$WORK/hosts" \
  --db "$WORK/alarms.sqlite" --no-web >"$WORK/launch.log" 2>&1 &
launcher=$!
PIDS+=("$launcher")
wait_until 30 "the lab of the site" grep -q "in lab run" "$WORK/launch.log"
lab=$(grep -o 'in lab run[0-9]*' "$WORK/launch.log" | head -n 1 | cut -d' ' -f3)
ip netns list | grep -q "^$lab-car2" || fail "no namespace $lab-car2 while running"
wait_until 120 "the end of the run" bash -c "! kill -0 $launcher 2>/dev/null"
wait "$launcher" || fail "run.sh --site --lab exited with status $?: $(tail -5 "$WORK/launch.log")"
epochs=$(grep -ho 'tick 0 at [0-9]*' "$WORK"/hosts/car*/vehicle_agent_*.log | sort -u)
[ "$(echo "$epochs" | wc -l)" -eq 1 ] || fail "the agents disagree on tick 0: $epochs"
log "$(grep -ho 'summary: .*' "$WORK/hosts/rsu/rsu_monitor.log")"
expect_paper_c_diagnoses
if ip netns list | grep -q "^$lab-"; then fail "namespaces of $lab left after the run"; fi
log "ok"
