#!/usr/bin/env bash
# The distance-driven radio (netlab.sh radio): deploy/scenarios/radio_uturn.yaml's robots drive
# out of their RSU's 802.15.4 range in a U-turn and back, on emulated hosts (UDP only,
# time-scale 3), each agent telling the lab where it is (--position-file). Every vehicle raises
# its communication alarm while it is out of range and clears it once back; nothing is
# diagnosed (the scenario has no fault); the radio's traces show what each uplink lost against
# what its model set at each distance: nothing within 3.5 m, and as many as the model's losses
# add up to (within 4 σ of a binomial count).
source "$(dirname "$0")/lib.sh"
scenario=$SRC/deploy/scenarios/radio_uturn.yaml scale=3
lab_up 3
netlab radio --scenario "$scenario"
grep -q "radio: vehicle 2 on agent2 <-> monitor: radio 802.15.4" "$WORK/netlab.log" ||
  fail "no radio in the lab's event log: $(tail -n 3 "$WORK/netlab.log")"
lab_start_console console
LAB_POSITIONS=1 lab_start_platoon "$scenario" "$scale" 60
wait_exit monitor 60
for i in 0 1 2; do wait_exit "agent$i" 20; done
wait_until 10 "every vehicle's communication back in the history" \
  has_changes 3 '"event":"communication_restored"'
kill -INT "${PID_OF[console]}"
wait_exit console 10
netlab radio --off
log "$(monitor_summary)"
grep "stage: .*by the radio" "$WORK/netlab.log" | sed 's/^/  /'
history_json >"$WORK/history.jsonl"
for i in 0 1 2; do
  [ "$(jq -c "select(.event == \"communication_lost\" and .vehicle == $i)" "$WORK/history.jsonl" | wc -l)" -ge 1 ] ||
    fail "vehicle $i drove out of range but raised no communication alarm"
done
expect_communication_cleared
if grep -q '"event":"diagnosis' "$WORK/history.jsonl"; then
  fail "a diagnosis in a run without a fault: $(grep '"event":"diagnosis' "$WORK/history.jsonl" | head -n 2)"
fi
# Set and measured against the distance, from the uplinks' traces (monitor_from_agent<i>).
traces=(/run/fdi-netlab/"$LAB"/radio_monitor_from_agent*.tsv)
{ [ ${#traces[@]} -eq 3 ] && [ -s "${traces[0]}" ]; } || fail "no radio traces: ${traces[*]}"
cat "${traces[@]}" | awk '!/^#/ { set = $7; p = $8; n = $9
    if ($4 < 3.5) { near_p += p; near_n += n }
    expected += set * p; variance += p * set * (1 - set); lost += n; all += p
    if ($4 > max) max = $4 }
  END { sd = sqrt(variance)
        printf "radio uplinks: %d datagrams, %d lost, the model set %.1f (σ %.1f); within 3.5 m %d datagrams, %d lost; farthest %.2f m\n",
          all, lost, expected, sd, near_p, near_n, max
        d = lost - expected; if (d < 0) d = -d
        exit !(near_p > 1000 && near_n == 0 && max > 3.9 && lost > 100 && d <= 4 * sd + 0.01 * expected + 3) }' ||
  fail "the radio's losses do not follow the model at the vehicles' distances"
no_duplicate_changes || fail "an alarm change stored twice"
