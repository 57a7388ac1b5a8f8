#!/usr/bin/env bash
# Paper scenario C with every process on an emulated host of its own (deploy/netlab.sh, UDP
# only) and LAB_LOSS % random loss of every packet into the monitor's host: the console's SQLite
# history has exactly the two diagnoses of DESIGN §7 (vehicle 1 ir_front, vehicle 2
# encoder_right), no other diagnosis, no communication alarm and no duplicated change. What
# makes it hold: 50 ms heartbeats on the reliable sample stream (a lost sample is asked for again
# within the frame wait) and the monitor's GapBridge for what is still late.
source "$(dirname "$0")/lib.sh"
loss=${LAB_LOSS:-5}

lab_up 3
lab_start_console console
lab_start_platoon "$SRC/deploy/scenarios/paper_c.yaml" 10 58
# The loss starts once the monitor hears every vehicle (tick 0): what is tested is the run, not
# discovery (with 40 % from the start, discovery of one agent once failed within the run: the
# monitor then reports it as never heard, docs/NETWORK.md).
vehicles_heard() { [ "$(grep -c "heard from at tick" "$WORK/monitor.log")" -ge 3 ]; }
wait_until 20 "the monitor hearing all three vehicles" vehicles_heard
netlab impair monitor --loss "$loss"
end_paper_c_run 90

log "loss ${loss}% into the monitor's host; $(monitor_summary)"
# Each vehicle's stream as the monitor measured it (NetworkStats: samples lost for good, and the
# one-way latency the repairs cost).
grep -o 'network: vehicle .*' "$WORK/monitor.log" | while read -r line; do log "$line"; done
expect_paper_c_diagnoses
[ "$(count_json '"level":"communication"')" -eq 0 ] || fail "a communication alarm under loss"
no_duplicate_changes || fail "an alarm change stored twice"
