#!/usr/bin/env bash
# Paper scenario C on emulated hosts (UDP only, time-scale 3) through radio fades: every packet
# into the monitor's host dropped for 2 s of the scenario (0.67 s of wall clock) about every 10 s,
# at scenario times chosen around the faults' onsets (28 s, 53 s): the IR fault's component
# evidence raised just before a fade and its system alarm after it (the fade at 28.6 s), the
# encoder's onset inside one (52.5 s). The console's history has exactly the two diagnoses of
# DESIGN §7 (vehicle 1 ir_front, vehicle 2 encoder_right), found once the data came back
# (docs/ROBUSTNESS.md, "Outages"); every communication alarm the fades raise is cleared; no
# change is stored twice. FADES overrides the fades' start times (scenario seconds).
source "$(dirname "$0")/lib.sh"
read -r -a fades_at <<<"${FADES:-8.5 18.5 28.6 38.5 47.5 52.5}"
fade_s=2 scale=3  # scenario seconds
# A netlab call takes ≈ 0.25 s of wall clock before its rule holds (measured: the monitor's
# empty ticks began 0.5 s of the scenario after the nominal start at time-scale 2): each call is
# made that much early.
lead_s=$(awk -v k="$scale" 'BEGIN { print 0.25 * k }')
lab_up 3
lab_start_console console
lab_start_platoon "$SRC/deploy/scenarios/paper_c.yaml" "$scale" 62
vehicles_heard() { [ "$(grep -c "heard from at tick" "$WORK/monitor.log")" -ge 3 ]; }
# at_scenario_s T: sleeps until the scenario's time T (tick 0 at EPOCH_MS).
at_scenario_s() {
  local until_ms wait_ms
  until_ms=$(awk -v e="$EPOCH_MS" -v t="$1" -v k="$scale" 'BEGIN { printf "%.0f", e + 1000 * t / k }')
  wait_ms=$((until_ms - $(date +%s%3N)))
  if [ "$wait_ms" -gt 0 ]; then sleep "$(awk -v w="$wait_ms" 'BEGIN { printf "%.3f", w / 1000 }')"; fi
}
wait_until 20 "the monitor hearing all three vehicles" vehicles_heard
log "every vehicle heard $(( $(date +%s%3N) - EPOCH_MS )) ms after tick 0"
[ "$(date +%s%3N)" -lt "$(awk -v e="$EPOCH_MS" -v t="${fades_at[0]}" -v k="$scale" 'BEGIN { printf "%.0f", e + 1000 * t / k }')" ] ||
  fail "the monitor heard every vehicle only after ${fades_at[0]} s of the scenario"
fades=0
for start in "${fades_at[@]}"; do
  at_scenario_s "$(awk -v s="$start" -v l="$lead_s" 'BEGIN { print s - l }')"
  netlab impair monitor --loss 100
  at_scenario_s "$(awk -v s="$start" -v d="$fade_s" -v l="$lead_s" 'BEGIN { print s + d - l }')"
  netlab impair monitor --loss 0
  fades=$((fades + 1))
done
end_paper_c_run 90
log "$fades fades of ${fade_s} s (scenario time) from ${fades_at[*]} s into the monitor's host; $(monitor_summary)"
grep -q "impair: monitor loss 100%" "$WORK/netlab.log" || fail "no fade in the lab's event log"
expect_paper_c_diagnoses
# Every communication alarm the fades raised was cleared once the data came back.
expect_communication_cleared
no_duplicate_changes || fail "an alarm change stored twice"
