#!/usr/bin/env bash
# Paper C in the lab on hosts whose clocks disagree (deploy/netlab.sh clock; docs/NETWORK.md
# "Clocks"), the agents agreeing on tick 0 themselves, at time-scale 4. LAB_CLOCKS selects:
#   apart  vehicle 0's host (the platoon clock's keeper) +1.5 s, vehicle 1's −300 ms drifting
#          200 ppm, vehicle 2's +2 s stepped by +1 s mid-run, the monitor's +500 ms, the
#          console's −300 ms: exactly the two diagnoses, one clock alarm (vehicle 2's step,
#          raised and cleared) and no other communication alarm, each host's offset from the
#          platoon clock reported within 1 ms of what the lab set.
#   delay  20 ± 5 ms of delay into every host, vehicle 1's host +1 s: the two diagnoses, no
#          communication alarm, the offsets within 2 ms.
source "$(dirname "$0")/lib.sh"
export FDI_BIN=$BIN # netlab.sh finds its clock and delay stages there
case=${LAB_CLOCKS:-apart}
SCENARIO=$SRC/deploy/scenarios/paper_c.yaml
lab_up 3

# Offsets set [ms] per host, against the real clock.
declare -A SET=([agent0]=0 [agent1]=0 [agent2]=0 [monitor]=0 [console]=0)
clock() {
  local host=$1
  shift
  netlab clock "$host" "$@"
  SET[$host]=$2
}
drift_ppm=0
case $case in
  apart)
    clock agent0 --offset 1500
    clock agent1 --offset -300 --drift 200
    drift_ppm=200
    clock agent2 --offset 2000 --step 1000 --at 8
    clock monitor --offset 500
    clock console --offset -300
    tolerance_ms=1
    ;;
  delay)
    for h in agent0 agent1 agent2 monitor console; do netlab impair "$h" --delay 20 --jitter 5; done
    clock agent1 --offset 1000
    tolerance_ms=2
    ;;
  *) fail "LAB_CLOCKS=$case: apart or delay" ;;
esac
set_at_ns=$(date +%s%N)

lab_start_console console
start monitor "${ON[@]}" monitor "$BIN/rsu_monitor" --scenario "$SCENARIO" --duration 58 \
  "${DDS_ARGS[@]}"
for i in 0 1 2; do
  start "agent$i" "${ON[@]}" "agent$i" "$BIN/vehicle_agent" --scenario "$SCENARIO" --vehicle "$i" \
    --time-scale 4 --duration 58 "${DDS_ARGS[@]}"
done
end_paper_c_run 90
ended_at_ns=$(date +%s%N)

log "$(monitor_summary)"
clocks=$(grep -o 'clocks: .*' "$WORK/monitor.log" | tail -n 1) || fail "no clocks line in the monitor's summary"
log "$clocks"
expect_paper_c_diagnoses
no_duplicate_changes || fail "an alarm change stored twice or lost"
history_json | grep -E '"event":"clock_' >"$WORK/clock_alarms.jsonl" || true
cat "$WORK/clock_alarms.jsonl"
if [ "$case" = apart ]; then
  grep -q "clock: agent2 step +1000" "/run/fdi-netlab/$LAB/events.log" || fail "the lab made no step"
  [ "$(grep -c '"event":"clock_fault"' "$WORK/clock_alarms.jsonl")" -eq 1 ] ||
    fail "expected one clock_fault, vehicle 2's step"
  grep -q '"event":"clock_fault".*"vehicle":2,' "$WORK/clock_alarms.jsonl" ||
    fail "the clock_fault is not vehicle 2's"
  grep -q '"event":"clock_fault".*stepped by +1.0' "$WORK/clock_alarms.jsonl" ||
    fail "the clock_fault does not say the step"
  grep -q '"event":"clock_restored".*"vehicle":2,' "$WORK/clock_alarms.jsonl" ||
    fail "vehicle 2's clock alarm was not cleared"
else
  [ -s "$WORK/clock_alarms.jsonl" ] && fail "a clock alarm without a clock fault"
fi
[ "$(count_json '"level":"communication"' | tr -d ' ')" -eq "$(wc -l <"$WORK/clock_alarms.jsonl")" ] ||
  fail "a communication alarm"

# The offsets the monitor reported, against the platoon clock (vehicle 0's host), and what the
# lab set: vehicle 1's drift counted to the end of the run (its last answer, ≤ 1 s before).
within() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; exit !(d <= t && -d <= t) }'; }
reported() { grep -oE "$1 [+-][0-9.]+ ms" <<<"$clocks" | head -n 1 | grep -oE '[+-][0-9.]+ ms' | cut -d' ' -f1; }
keeper=${SET[agent0]}
for i in 0 1 2; do
  want=$((${SET[agent$i]} - keeper))
  [ "$case" = apart ] && [ "$i" -eq 2 ] && want=$((want + 1000))
  if [ "$i" -eq 1 ] && [ "$drift_ppm" -ne 0 ]; then
    want=$(awk -v w="$want" -v p="$drift_ppm" -v s="$set_at_ns" -v e="$ended_at_ns" \
      'BEGIN { printf "%.3f", w + p * 1e-6 * (e - s) / 1e6 }')
  fi
  got=$(reported "vehicle $i") || fail "no offset reported for vehicle $i"
  log "vehicle $i: host clock $got ms off the platoon clock, set $want ms"
  within "$got" "$want" "$tolerance_ms" || fail "vehicle $i: $got ms reported, $want ms set"
done
got=$(reported "the monitor's host") || fail "no offset of the monitor's host"
want=$((SET[monitor] - keeper))
log "the monitor's host: $got ms off the platoon clock, set $want ms"
within "$got" "$want" "$tolerance_ms" || fail "the monitor: $got ms reported, $want ms set"
log "ok"
