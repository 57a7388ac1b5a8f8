# shellcheck shell=bash
# The checks both motorway tests make of $WORK/history.jsonl (the console's history as JSON
# lines) and of the monitors' logs in $WORK/launch/ (sourced after lib.sh). Both roads carry
# platoon 0 (3 vehicles, faults of vehicles 1 and 2) and platoon 1 (4 vehicles, faults of 2 and 3).

# expect_motorway_diagnoses: each fault diagnosed once with its vehicle and component, none
# corrected, and no system or component alarm of a fault-free vehicle (or of the spacing ahead
# of it).
expect_motorway_diagnoses() {
  local p got expected=("1 ir_front;2 encoder_right;" "2 encoder_right;3 ir_front;")
  for p in 0 1; do
    got=$(jq -r "select(.event == \"diagnosis\" and .platoon == $p) | \"\(.vehicle) \(.component)\"" \
      "$WORK/history.jsonl" | sort | tr '\n' ';')
    [ "$got" = "${expected[$p]}" ] || fail "platoon $p's diagnoses: '$got', expected '${expected[$p]}'"
  done
  local corrected false_alarms
  corrected=$(jq -c 'select(.event == "diagnosis_corrected")' "$WORK/history.jsonl")
  [ -z "$corrected" ] || fail "a diagnosis was corrected: $corrected"
  false_alarms=$(jq -r 'select(.event == "alarm_raised") |
    select((.platoon == 0 and ((.vehicle // -1) as $v | (.residual // "") as $r |
              ($v == 0 or $r == "r0"))) or
           (.platoon == 1 and ((.vehicle // -1) as $v | (.residual // "") as $r |
              ($v == 0 or $v == 1 or $r == "r0" or $r == "r1")))) | .alarm_id' "$WORK/history.jsonl")
  [ -z "$false_alarms" ] || fail "alarms of fault-free vehicles: $false_alarms"
}

# expect_numbering_unbroken: every alarm's changes numbered 1, 2, … across the RSUs.
expect_numbering_unbroken() {
  local broken
  broken=$(jq -rs 'group_by(.alarm_id)[] | select([.[].seq] | sort != [range(1; length + 1)]) |
    .[0].alarm_id' "$WORK/history.jsonl")
  [ -z "$broken" ] || fail "alarms whose numbering is broken across the handovers: $broken"
}

# expect_monitoring_gaps N: N handovers measured in the monitors' logs, each gap ≤ 200 ms.
expect_monitoring_gaps() {
  local gaps g
  gaps=$(grep -ho 'monitoring gap at the handover from [a-z_]*: [0-9.]* ms' "$WORK"/launch/rsu_monitor_*.log |
    awk '{ print $(NF - 1) }' | sort -n | tr '\n' ' ')
  log "monitoring gaps at the handovers [ms]: $gaps"
  [ "$(echo "$gaps" | wc -w)" -eq "$1" ] || fail "$1 handovers, $(echo "$gaps" | wc -w) gaps measured"
  for g in $gaps; do
    awk -v g="$g" 'BEGIN { exit !(g <= 200) }' || fail "a monitoring gap of $g ms at a handover (goal ≤ 200)"
  done
}
