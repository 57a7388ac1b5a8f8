#!/usr/bin/env bash
# A motorway in the lab (tests/integration/motorways/lab_handovers.yaml): `deploy/run.sh
# --motorway FILE --lab` at time-scale 2 — three RSUs, each rsu_monitor on an emulated host of
# its own, two platoons of 3 and 4 vehicles, each agent on its own host, and the lab's motorway
# channel between every RSU's host and every vehicle's, which alone decides which RSU hears
# which vehicle (the monitors emulate no range: --lab-radio). Every fault (before, across and
# after the handovers) is diagnosed once with the right vehicle and component, nothing else is;
# each platoon is handed over twice, rsu_a → rsu_b → rsu_c, with one monitoring run; no
# communication alarm near a handover (the coverages overlap) and none left active; the monitoring
# gap at each handover is at most 0.2 s; the radio's traces show a far RSU losing what a near one
# receives; no namespace of the lab is left.
source "$(dirname "$0")/lib.sh"
# shellcheck source=motorway_checks.sh
source "$(dirname "$0")/motorway_checks.sh"
lab_require

road=$SRC/tests/integration/motorways/lab_handovers.yaml
"$BIN/fdi_motorway" plan "$road" --json >"$WORK/plan.json"
timeout 200 "$SRC/deploy/run.sh" --motorway "$road" --lab --time-scale 2 --no-build --no-web \
  --db "$WORK/alarms.sqlite" --logs "$WORK/launch" --domain "$DOMAIN" >"$WORK/launch.log" 2>&1 ||
  { tail -n 30 "$WORK/launch.log"; fail "the motorway's launcher failed in the lab"; }
grep "launch_motorway: \(lab\|rsu\)" "$WORK/launch.log" | while read -r line; do log "$line"; done
lab=$(grep -o 'lab mw[0-9]*' "$WORK/launch.log" | head -n 1 | cut -d' ' -f2)
[ -n "$lab" ] || fail "the launcher did not say which lab it made"
left=$(ip netns list | grep "^$lab-" || true)
[ -z "$left" ] || fail "namespaces of the lab are left: $left"
history_json >"$WORK/history.jsonl"

# The radio decided: no monitor dropped a piece for its range, and the traces of the motorway
# channel show platoon 0's leader heard by rsu_a at the start and lost by rsu_c there.
! grep -h "pieces out of" "$WORK"/launch/rsu_monitor_*.log | grep -v " 0 pieces" ||
  fail "a monitor emulated the range in the lab"
# loss_at TRACE FROM_S TO_S: the fraction dropped over the trace's lines of scenario time FROM..TO.
loss_at() {
  awk -v a="$2" -v b="$3" '!/^#/ && $2 >= a && $2 < b { p += $8; d += $9 }
    END { if (p == 0) print "none"; else printf "%.3f", d / p }' "$1"
}
near=$(loss_at "$WORK/launch/radio_rsu_a_from_p0v0.tsv" 0 10)
far=$(loss_at "$WORK/launch/radio_rsu_c_from_p0v0.tsv" 0 10)
log "platoon 0's leader, 0-10 s: rsu_a's host loses $near of its datagrams, rsu_c's $far"
awk -v n="$near" -v f="$far" 'BEGIN { exit !(n != "none" && f != "none" && n < 0.05 && f > 0.95) }' ||
  fail "the radio did not decide who hears the leader (rsu_a lost $near, rsu_c $far)"

expect_motorway_diagnoses
jq -r 'select(.event == "diagnosis") | "diagnosis: platoon \(.platoon) vehicle \(.vehicle) \(.component) at \(.t_s) s by \(.rsu)"' \
  "$WORK/history.jsonl" | while read -r line; do log "$line"; done

for p in 0 1; do
  recorded=$(jq -r "select(.event == \"handover\" and .platoon == $p) | \"\(.from)>\(.to)\"" "$WORK/history.jsonl" | tr '\n' ' ')
  times=$(jq -r "select(.event == \"handover\" and .platoon == $p) | .t_s" "$WORK/history.jsonl" | tr '\n' ' ')
  planned=$(jq -r ".[] | select(.platoon == $p) | .handovers[] | \"\(.from)>\(.to) at \(.t_s)\"" "$WORK/plan.json" | paste -sd, -)
  log "platoon $p: handovers $recorded at $times s (planned $planned)"
  [ "$recorded" = "rsu_a>rsu_b rsu_b>rsu_c " ] || fail "platoon $p's handovers: '$recorded'"
  runs=$(jq -r "select(.platoon == $p) | .monitor_run" "$WORK/history.jsonl" | sort -u | wc -l)
  [ "$runs" -eq 1 ] || fail "platoon $p's alarms are of $runs monitoring runs (a handover is not a restart)"
  for t in $times; do
    close=$(jq -r "select(.platoon == $p and .event == \"communication_lost\" and
                         (.t_s - $t | fabs) < 3) | .alarm_id" "$WORK/history.jsonl")
    [ -z "$close" ] || fail "platoon $p: communication alarms at the handover at $t s: $close"
  done
  lost=$(jq -c "select(.platoon == $p and .event == \"communication_lost\")" "$WORK/history.jsonl" | wc -l)
  log "platoon $p: $lost communication alarm(s) in the run"
  active=$(jq -rs "map(select(.platoon == $p and .level == \"communication\" and .event != \"handover\")) |
    group_by(.alarm_id)[] | max_by(.seq) | select(.state == \"raised\") | .alarm_id" "$WORK/history.jsonl")
  [ -z "$active" ] || fail "platoon $p: communication alarms left active: $active"
done
expect_numbering_unbroken
expect_monitoring_gaps 4
log "ok"
