#!/usr/bin/env bash
# Paper scenario C with every process on an emulated host of its own (deploy/netlab.sh, UDP
# only) and LAB_LOSS % loss of every packet into the monitor's host — independent per packet,
# or with LAB_BURST_MS in fades of that many ms on average (Gilbert–Elliott, seeded), at
# LAB_SCALE (default 10) to LAB_DURATION (default 58): the console's SQLite history has exactly
# the two diagnoses of DESIGN §7 (vehicle 1 ir_front, vehicle 2 encoder_right), no other
# diagnosis, no communication alarm (in fades, healed 4 s before the end: each cleared) and no
# duplicated change. What makes it hold: 50 ms heartbeats on the reliable sample stream (a
# lost sample is asked for again within the frame wait), the monitor's GapBridge for what is
# still late, and the isolator's evidence clock across fades (docs/ROBUSTNESS.md, "Outages").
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
if [ "$burst_ms" = 0 ]; then
  netlab impair monitor --loss "$loss"
else
  netlab impair monitor --loss "$loss" --burst "$burst_ms" --seed 7
  # Healed 4 s of the scenario before its end, so that a fade never covers the end: every
  # vehicle is heard again before the run ends (a fade over the end once left two
  # communication alarms raised at the monitor's last frame).
  heal_ms=$(awk -v e="$EPOCH_MS" -v d="$duration" -v k="$scale" 'BEGIN { printf "%.0f", e + 1000 * (d - 4) / k }')
  while [ "$(date +%s%3N)" -lt "$heal_ms" ]; do sleep 0.05; done
fi
netlab heal monitor  # the stage says what it dropped
end_paper_c_run 90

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
  expect_communication_cleared
fi
no_duplicate_changes || fail "an alarm change stored twice"
