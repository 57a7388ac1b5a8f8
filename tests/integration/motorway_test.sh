#!/usr/bin/env bash
# A motorway of three RSUs and two platoons (tests/integration/motorways/handovers.yaml), run by
# the main job's launcher (deploy/run.sh --motorway) at time-scale 4: one rsu_monitor per RSU,
# each with its radio's range emulated, 7 agents, one console. Each platoon is handed over
# twice — once where the coverages overlap, once after a coverage gap — with the pipeline's
# state. Every fault (one 1 s before a handover) is diagnosed once, with the right vehicle and
# component; nothing else is; the history has the handovers the plan says, one monitoring run per
# platoon with every alarm's numbering unbroken, no communication alarm at an overlapping
# handover, the gap's communication alarms cleared by the next RSU; the monitoring gap at each
# handover (the former RSU's last status to the next one's first) is at most 0.2 s.
source "$(dirname "$0")/lib.sh"
# shellcheck source=motorway_checks.sh
source "$(dirname "$0")/motorway_checks.sh"

road=$SRC/tests/integration/motorways/handovers.yaml
"$BIN/fdi_motorway" plan "$road" --json >"$WORK/plan.json"
timeout 120 "$SRC/deploy/run.sh" --motorway "$road" --time-scale 4 --no-build --no-web \
  --db "$WORK/alarms.sqlite" --logs "$WORK/launch" --domain "$DOMAIN" >"$WORK/launch.log" 2>&1 ||
  { tail -n 30 "$WORK/launch.log"; fail "the motorway's launcher failed"; }
grep "launch_motorway: rsu" "$WORK/launch.log" | while read -r line; do log "$line"; done
history_json >"$WORK/history.jsonl"

expect_motorway_diagnoses

# The handovers, as the plan says, each recorded once.
for p in 0 1; do
  planned=$(jq -r ".[] | select(.platoon == $p) | .handovers[] | \"\(.from)>\(.to)\"" "$WORK/plan.json" | tr '\n' ' ')
  recorded=$(jq -r "select(.event == \"handover\" and .platoon == $p) | \"\(.from)>\(.to)\"" "$WORK/history.jsonl" | tr '\n' ' ')
  log "platoon $p: handovers planned $planned, recorded $recorded"
  [ "$recorded" = "$planned" ] || fail "platoon $p's handovers: '$recorded', planned '$planned'"
  [ "$(echo "$recorded" | wc -w)" -ge 2 ] || fail "platoon $p: fewer than 2 handovers"
  runs=$(jq -r "select(.platoon == $p) | .monitor_run" "$WORK/history.jsonl" | sort -u | wc -l)
  [ "$runs" -eq 1 ] || fail "platoon $p's alarms are of $runs monitoring runs (a handover is not a restart)"
  rsus=$(jq -r "select(.platoon == $p) | .rsu" "$WORK/history.jsonl" | sort -u | tr '\n' ' ')
  log "platoon $p: alarms published by $rsus"
  [ "$rsus" = "rsu_a rsu_b rsu_c " ] || fail "platoon $p's alarms were published by '$rsus'"
  # No communication alarm within 3 s of the overlapping handover (its plan's first).
  t_ab=$(jq -r ".[] | select(.platoon == $p) | .handovers[0].t_s" "$WORK/plan.json")
  near=$(jq -r "select(.platoon == $p and .event == \"communication_lost\" and
                      (.t_s - $t_ab | fabs) < 3) | .alarm_id" "$WORK/history.jsonl")
  [ -z "$near" ] || fail "platoon $p: communication alarms at the overlapping handover ($t_ab s): $near"
  # The gap before the second: its vehicles lost under the former RSU, heard again by the next
  # one, and no communication alarm left active.
  lost=$(jq -c "select(.platoon == $p and .event == \"communication_lost\")" "$WORK/history.jsonl" | wc -l)
  by_c=$(jq -c "select(.platoon == $p and .event == \"communication_restored\" and
                      .rsu == \"rsu_c\")" "$WORK/history.jsonl" | wc -l)
  left=$(jq -rs "map(select(.platoon == $p and .level == \"communication\" and .event != \"handover\")) |
    group_by(.alarm_id)[] | max_by(.seq) | select(.state == \"raised\") | .alarm_id" "$WORK/history.jsonl")
  log "platoon $p: $lost communication alarm(s), $by_c cleared by rsu_c after the gap"
  [ "$by_c" -ge 1 ] || fail "platoon $p: no vehicle lost in the gap was cleared by rsu_c"
  [ -z "$left" ] || fail "platoon $p: communication alarms left active: $left"
done
# An alarm raised under one RSU and cleared by the next (platoon 1's R3 transient of its encoder
# fault, raised 0.3 s after the onset under rsu_a, cleared ≈ 3 s later under rsu_b).
carried=$(jq -rs 'group_by(.alarm_id)[] | select(([.[].rsu] | unique | length) > 1 and
  any(.[]; .state == "raised") and (max_by(.seq) | .state == "cleared")) |
  "\(.[0].alarm_id) (\([.[] | "#\(.seq) \(.state) by \(.rsu)"] | join(", ")))"' "$WORK/history.jsonl")
log "alarms carried across a handover: $(echo "${carried:-none}" | paste -sd\; -)"
echo "$carried" | grep -q "p1/component/v2/R3" ||
  fail "platoon 1's R3 alarm was not raised under one RSU and cleared by the next"
who=$(jq -r 'select(.event == "diagnosis" and .platoon == 1 and .vehicle == 2) | .rsu' "$WORK/history.jsonl")
log "platoon 1's encoder fault (0.4 s before its handover) diagnosed by $who"
# Every alarm's changes numbered 1, 2, … across the RSUs: none twice, none missing.
expect_numbering_unbroken
# The monitoring gap at each handover.
expect_monitoring_gaps 4
log "ok"
