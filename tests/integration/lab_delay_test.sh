#!/usr/bin/env bash
# Paper C with LAB_DELAY_MS ± LAB_JITTER_MS of delay on every packet into the hosts
# LAB_DELAY_HOSTS (default the monitor's and the console's: the FDI's path, vehicles → monitor →
# console; "agent0 agent1 agent2": every vehicle's host, which delays the neighbours' truth the
# agents simulate their range finders from, and the monitor's acknowledgements), through the
# lab's NFQUEUE delay stage (which also reorders): exactly the two diagnoses of DESIGN §7, no
# other, no communication alarm; at most 10 % of the frames incomplete; with the monitor's host
# delayed, its measured one-way sample latency (FleetStatus, NetworkStats) is the delay set.
source "$(dirname "$0")/lib.sh"
delay=${LAB_DELAY_MS:-20}
jitter=${LAB_JITTER_MS:-5}
read -r -a delayed <<<"${LAB_DELAY_HOSTS:-monitor console}"
export FDI_BIN=$BIN  # netlab.sh finds its delay stage there

lab_up 3
for h in "${delayed[@]}"; do netlab impair "$h" --delay "$delay" --jitter "$jitter"; done
lab_start_console console
lab_start_platoon "$SRC/deploy/scenarios/paper_c.yaml" 5 58
end_paper_c_run 90

summary=$(monitor_summary)
log "delay $delay ± $jitter ms into ${delayed[*]}; $summary"
expect_paper_c_diagnoses
[ "$(count_json '"level":"communication"')" -eq 0 ] || fail "a communication alarm under delay"
[[ $summary =~ frames=([0-9]+)\ incomplete=([0-9]+) ]] || fail "no monitor summary"
[ $((BASH_REMATCH[2] * 10)) -le "${BASH_REMATCH[1]}" ] ||
  fail "${BASH_REMATCH[2]} of ${BASH_REMATCH[1]} frames incomplete"
no_duplicate_changes || fail "an alarm change stored twice or lost"
# The monitor's one-way sample latency (NetworkStats, in the platoon clock): each vehicle's
# median over the last window is the delay set, within the jitter, a few ms of the DDS stack and
# the delay stage (measured 23.6 ms with 20 ± 5 ms set and one shared clock), and the two
# platoon clocks' uncertainties: the lab delays only what enters a host, so the monitor's clock
# exchanges are asymmetric, which no four-timestamp exchange can tell from an offset (it reads
# 14 ms, the monitor's clock ± ≈ 11 ms).
[[ " ${delayed[*]} " == *" monitor "* ]] || exit 0
clocks=$(grep -o 'clocks: .*' "$WORK/monitor.log" | tail -n 1) || fail "no clocks line"
log "$clocks"
monitor_u=$(grep -oE "the monitor's host [+-][0-9.]+ ms \(±[0-9.]+" <<<"$clocks" | grep -oE '[0-9.]+$')
for i in 0 1 2; do
  line=$(grep -o "network: vehicle $i .*" "$WORK/monitor.log") || fail "no network line for vehicle $i"
  log "$line"
  p50=$(echo "$line" | grep -o 'p50=[0-9.-]*' | cut -d= -f2)
  vehicle_u=$(grep -oE "vehicle $i [+-][0-9.]+ ms \(±[0-9.]+" <<<"$clocks" | grep -oE '[0-9.]+$' || echo 0)
  awk -v p="$p50" -v d="$delay" -v j="$jitter" -v u="${monitor_u:-0}" -v v="$vehicle_u" \
    'BEGIN { exit !(p >= d - j - u - v && p <= d + 2 * j + 5 + u + v) }' ||
    fail "vehicle $i: median one-way latency $p50 ms with $delay ± $jitter ms set (clocks ± ${monitor_u} and ± ${vehicle_u} ms)"
done
