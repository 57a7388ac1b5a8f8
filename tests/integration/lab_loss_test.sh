#!/usr/bin/env bash
# Paper scenario C with every process on an emulated host of its own (deploy/netlab.sh, UDP
# only) and LAB_LOSS % loss of every packet into the monitor's host — independent per packet,
# or with LAB_BURST_MS in fades of that many ms on average (Gilbert–Elliott, seeded), at
# LAB_SCALE (default 10) to LAB_DURATION (default 58): the console's SQLite history has exactly
# the two diagnoses of DESIGN §7 (vehicle 1 ir_front, vehicle 2 encoder_right), no other
# diagnosis, no communication alarm (in fades: each cleared) and no duplicated change. What
# makes it hold: 50 ms heartbeats on the reliable sample stream (a lost sample is asked for
# again within the frame wait), the monitor's GapBridge for what is still late, and the
# isolator's evidence clock across fades (docs/ROBUSTNESS.md, "Outages").
source "$(dirname "$0")/lib.sh"
loss=${LAB_LOSS:-5}
burst_ms=${LAB_BURST_MS:-0}
scale=${LAB_SCALE:-10}
# Simulated seconds: fades need time after the encoder's onset (53 s) for its evidence once the
# data is back (a fade of 4 s of wall clock at time-scale 3 once covered 45–57 s).
duration=${LAB_DURATION:-58}

lab_up 3
lab_start_console console
lab_start_platoon "$SRC/deploy/scenarios/paper_c.yaml" "$scale" "$duration"
# The loss starts once the monitor hears every vehicle (tick 0): what is tested is the run, not
# discovery (with 40 % from the start, discovery of one agent once failed within the run: the
# monitor then reports it as never heard, docs/NETWORK.md).
vehicles_heard() { [ "$(grep -c "heard from at tick" "$WORK/monitor.log")" -ge 3 ]; }
wait_until 20 "the monitor hearing all three vehicles" vehicles_heard
bursts=()
[ "$burst_ms" != 0 ] && bursts=(--burst "$burst_ms" --seed 7)
netlab impair monitor --loss "$loss" "${bursts[@]}"
end_paper_c_run 90
netlab heal monitor  # the stage says what it dropped

log "loss ${loss}%$([ "$burst_ms" = 0 ] || echo " in ${burst_ms} ms fades") into the monitor's host; $(monitor_summary)"
{ grep -o "stage: monitor .*dropped.*" "$WORK/netlab.log" || true; } | while read -r line; do log "$line"; done
# Each vehicle's stream as the monitor measured it (NetworkStats: samples lost for good, and the
# one-way latency the repairs cost).
grep -o 'network: vehicle .*' "$WORK/monitor.log" | while read -r line; do log "$line"; done
expect_paper_c_diagnoses
if [ "$burst_ms" = 0 ]; then
  [ "$(count_json '"level":"communication"')" -eq 0 ] || fail "a communication alarm under loss"
else
  # A fade longer than the silence timeout (0.3 s) is a communication alarm; each is cleared.
  history_json | jq -r 'select(.event == "communication_lost" or .event == "communication_restored") |
    "\(.alarm_id) \(.event)"' >"$WORK/comm.txt"
  log "communication changes: $(wc -l <"$WORK/comm.txt")"
  awk '{ last[$1] = $2 } END { for (a in last) if (last[a] != "communication_restored") { print a; bad = 1 } exit bad }' \
    "$WORK/comm.txt" || fail "a communication alarm left raised after the fades"
fi
no_duplicate_changes || fail "an alarm change stored twice"
