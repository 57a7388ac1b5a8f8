#!/usr/bin/env bash
# The lab's clock faults are what they say (deploy/netlab.sh clock): measured by netlab_clock's
# offset probe (CLOCK_REALTIME − CLOCK_MONOTONIC run on a host, against the same outside), each
# within 1 ms of what was set at that time: +300 ms on agent0, −300 ms on the console, the
# monitor untouched (and without libfaketime); a step of +1000 ms at 2 s, seen by a new process
# and by one already running; a 200 ppm drift, within 0.05 ms of the offset due at each probe's
# time (the probe is good to µs); heal resets each host to 0 (a process running under the old
# offset reads 0 too); every change is in the lab's event log; bad input exits 2 with the
# reason; Fast DDS processes (platoon_publisher, dds_spy) run under shifted clocks and end; a
# site inventory's clocks are given to its hosts by up --site (a bad one: exit 2, no lab); the
# campaign's clock axis sets the clock of its host for each run (the console's, 0 and +300 ms).
source "$(dirname "$0")/lib.sh"
export FDI_BIN=$BIN # netlab.sh finds its clock stage there
[ -x "$BIN/netlab_clock" ] || fail "no $BIN/netlab_clock (cmake --build build --target netlab_clock)"
lab_up 1
events=/run/fdi-netlab/$LAB/events.log
probe=("$BIN/netlab_clock" offset)
now_ns() { date +%s%N; }

# offset_ms HOST: HOST's clock offset [ms] (the probe on HOST − the probe here, just after).
offset_ms() {
  local inside outside
  inside=$(on "$1" "${probe[@]}") || fail "the probe failed on $1"
  outside=$("${probe[@]}")
  awk -v a="$inside" -v b="$outside" 'BEGIN { printf "%.4f", (a - b) / 1e6 }'
}
# expect_offset HOST WANT_MS [TOLERANCE_MS]: HOST's offset within TOLERANCE (default 1 ms) of WANT.
expect_offset() {
  local got
  got=$(offset_ms "$1")
  awk -v g="$got" -v w="$2" -v t="${3:-1}" 'BEGIN { d = g - w; exit !(d <= t && -d <= t) }' ||
    fail "$1: clock offset $got ms, expected $2 ms"
  log "$1: offset $got ms (set $2 ms)"
}

# Bad input: exit 2, the reason, and nothing changed.
bad() {
  local want=$1 rc=0
  shift
  "$SRC/deploy/netlab.sh" clock --name "$LAB" "$@" >"$WORK/bad.out" 2>&1 || rc=$?
  [ $rc -eq 2 ] || fail "clock $* exited $rc, expected 2: $(cat "$WORK/bad.out")"
  grep -qF -- "$want" "$WORK/bad.out" || fail "clock $*: no '$want' in: $(head -n 1 "$WORK/bad.out")"
}
bad "--offset must be a number of ms within ±86400000 (1 day), got 'soon'" agent0 --offset soon
bad "--offset must be a number of ms within ±86400000 (1 day), got '-86400001'" agent0 --offset -86400001
bad "--drift must be a number of ppm within ±10000, got '10001'" agent0 --offset 0 --drift 10001
bad "--step MS needs --at S" agent0 --offset 0 --step 1000
bad "--at S needs --step MS" agent0 --offset 0 --at 2
bad "--at must be a number of seconds in 0..86400 (1 day), got '-2'" agent0 --offset 0 --step 5 --at -2
bad "lab '$LAB' has no host 'agent7'" agent7 --offset 10
bad "give --offset MS" agent0 --drift 5
grep -q "clock:" "$events" && fail "bad input changed a clock: $(grep clock: "$events")"

# Constant offsets, a fraction of a ms included; the monitor keeps the kernel's clock.
netlab clock agent0 --offset 300
netlab clock console --offset -300.25
expect_offset agent0 300
expect_offset console -300.25
expect_offset monitor 0
on monitor env | grep -q FAKETIME && fail "the monitor's processes run under libfaketime"
status=$("$SRC/deploy/netlab.sh" status --name "$LAB")
echo "$status"
[[ $status =~ agent0[^$'\n']*clock\ \+300\ ms ]] || fail "status lacks agent0's clock"
[[ $status =~ monitor[^$'\n']*clock\ real ]] || fail "status lacks the monitor's real clock"

# A process running under the console's offset before its heal (lines 100 ms apart).
start console_probe "${ON[@]}" console "${probe[@]}" --count 1000 --every-ms 100
wait_until 5 "the console's running probe" test -s "$WORK/console_probe.log"

# Fast DDS under shifted clocks: a platoon published from the console's host (−300 ms) heard
# on agent0's (+300 ms); both end on their own.
start spy "${ON[@]}" agent0 "$BIN/dds_spy" --duration 6 "${DDS_ARGS[@]}"
start publisher "${ON[@]}" console "$BIN/platoon_publisher" \
  --scenario "$SRC/deploy/scenarios/paper_c.yaml" --time-scale 10 --duration 20 "${DDS_ARGS[@]}"
wait_exit publisher 30
wait_exit spy 20
grep -E "spy: .*samples total [1-9]" "$WORK/spy.log" || fail "dds_spy under +300 ms heard no sample"

# A step of +1000 ms 2 s from now, on the monitor: before it 0, after it 1000, also for a
# process started before the step.
netlab clock monitor --offset 0 --step 1000 --at 2
start monitor_probe "${ON[@]}" monitor "${probe[@]}" --count 40 --every-ms 100
expect_offset monitor 0
wait_until 5 "the step" grep -q "clock: monitor step +1000.000 ms" "$events"
expect_offset monitor 1000
wait_exit monitor_probe 10
reference=$("${probe[@]}")
awk -v r="$reference" 'NR == 1 { first = ($1 - r) / 1e6 } { last = ($1 - r) / 1e6 }
  END { printf "the running probe: first %.3f ms, last %.3f ms\n", first, last
        exit !(first > -1 && first < 1 && last > 999 && last < 1001) }' "$WORK/monitor_probe.log" ||
  fail "a process running across the step did not see it: $(head -n 1 "$WORK/monitor_probe.log") ... $(tail -n 1 "$WORK/monitor_probe.log") (reference $reference)"

# A 200 ppm drift from 0 on agent0 (0.2 ms per s), probed every second for 4 s: each within
# 0.05 ms of the offset due between the probe's start and end.
before=$(now_ns)
netlab clock agent0 --offset 0 --drift 200
after=$(now_ns)
for _ in 1 2 3 4; do
  sleep 1
  lo=$(now_ns)
  inside=$(on agent0 "${probe[@]}")
  hi=$(now_ns)
  outside=$("${probe[@]}")
  awk -v a="$inside" -v b="$outside" -v lo="$lo" -v hi="$hi" -v s0="$before" -v s1="$after" 'BEGIN {
      got = (a - b) / 1e6; want_lo = 200e-3 * (lo - s1) / 1e9; want_hi = 200e-3 * (hi - s0) / 1e9
      printf "drift 200 ppm, %.2f s on: offset %.4f ms, due %.4f..%.4f ms\n", (lo - s1) / 1e9, got, want_lo, want_hi
      exit !(got >= want_lo - 0.05 && got <= want_hi + 0.05) }' ||
    fail "agent0's drifting clock is off what is due"
done

# heal: one host, then all; the console's running probe reads 0 after the heal.
netlab heal agent0
expect_offset agent0 0
on agent0 env | grep -q FAKETIME && fail "after heal, agent0's new processes still run under libfaketime"
netlab heal
expect_offset console 0
expect_offset monitor 0
# A running process re-reads the offset file when the second of the real clock changes.
sleep 1.3
reference=$("${probe[@]}")
last=$(tail -n 1 "$WORK/console_probe.log")
first=$(head -n 1 "$WORK/console_probe.log")
awk -v f="$first" -v l="$last" -v r="$reference" 'BEGIN {
    printf "the console'"'"'s running probe: %.3f ms before the heal, %.3f ms after\n", (f - r) / 1e6, (l - r) / 1e6
    exit !((f - r) / 1e6 < -299 && (f - r) / 1e6 > -301.5 && (l - r) / 1e6 > -1 && (l - r) / 1e6 < 1) }' ||
  fail "the console's running process did not follow its clock back to 0"
status=$("$SRC/deploy/netlab.sh" status --name "$LAB")
[[ $status == *"clock +"[0-9]* || $status == *"clock -"[0-9]* ]] && fail "status after heal: $status"
pgrep -f "netlab_clock stage.*$LAB/" >/dev/null && fail "a clock stage outlived the heal"

for what in "clock: agent0 offset +300 ms" "clock: console offset -300.25 ms" \
  "clock: monitor offset +0 ms, step +1000 ms at 2 s" "clock: monitor step +1000.000 ms at 2 s" \
  "clock: agent0 offset +0 ms, drift +200 ppm" "clock: agent0 back to 0 (heal)" \
  "clock: console back to 0 (heal)" "clock: monitor back to 0 (heal)"; do
  grep -qF "$what" "$events" || fail "'$what' is not in the lab's event log"
done

# A site inventory's clocks (hosts[].clock), given by `up --site` before anything runs.
"$SRC/deploy/netlab.sh" down --name "$LAB" >>"$WORK/netlab.log" 2>&1
cat >"$WORK/site.yaml" <<EOF
site: clock-site
discovery: {mode: multicast}
run: {scenario: $SRC/deploy/scenarios/paper_c.yaml}
hosts:
  - name: rsu
    address: 10.77.0.2
    roles: [monitor, console]
    clock: {offset_ms: -120.5}
  - name: car0
    address: 10.77.0.10
    roles: [{agent: [0, 1, 2]}]
    clock: {offset_ms: 40, step_ms: 500, step_at_s: 1}
EOF
"$SRC/deploy/netlab.sh" up --name "$LAB" --site "$WORK/site.yaml" --owner $$ >>"$WORK/netlab.log" 2>&1 ||
  fail "netlab up --site failed: $(tail -n 3 "$WORK/netlab.log")"
expect_offset rsu -120.5
wait_until 5 "car0's step" grep -q "clock: car0 step +500.000 ms" "$events"
expect_offset car0 540
grep -qF "clock: rsu offset -120.5 ms" "$events" || fail "the inventory's clock of rsu is not in the log"
# A bad clock of the inventory: exit 2 with fdi_site's message, no lab.
sed -i 's/offset_ms: -120.5/offset_ms: -90000000/' "$WORK/site.yaml"
"$SRC/deploy/netlab.sh" down --name "$LAB" >>"$WORK/netlab.log" 2>&1
rc=0
"$SRC/deploy/netlab.sh" up --name "$LAB" --site "$WORK/site.yaml" >"$WORK/bad.out" 2>&1 || rc=$?
[ $rc -eq 2 ] || fail "up --site with a bad clock exited $rc: $(cat "$WORK/bad.out")"
grep -qF "hosts[0].clock.offset_ms: must be within ±86400000 ms (1 day), got -90000000" "$WORK/bad.out" ||
  fail "up --site with a bad clock: $(cat "$WORK/bad.out")"
ip netns list | grep -q "^$LAB-" && fail "a lab was made from a bad inventory"

# The campaign's clock axis: paper C (time-scale 10) with the console's clock at 0 and +300 ms.
# Its sample → alarm latency is the console's reception against tick 0 (agent0's clock), so the
# offset is in it; the column says which run had which.
"$SRC/deploy/netlab.sh" campaign --name "ck$DOMAIN" --build-dir "$(dirname "$BIN")" --out "$WORK/campaign" \
  --time-scale 10 --duration 58 --loss 0 --delay 0 --cut "" --partition-console 0 \
  --clock-offset 0,300 --clock-host console >"$WORK/campaign.log" 2>&1 ||
  fail "the campaign failed: $(tail -n 5 "$WORK/campaign.log")"
tsv=$WORK/campaign/results.tsv
cut -f 1-12,18 "$tsv"
head -n 1 "$tsv" | cut -f 18 | grep -qx clock_offset_ms || fail "results.tsv has no clock_offset_ms column"
awk -F'\t' 'NR == 2 { z = ($18 == 0 && $11 < 250) } NR == 3 { t = ($18 == 300 && $11 >= 290) }
  END { exit !(NR == 3 && z && t) }' "$tsv" ||
  fail "the runs at clock offsets 0 and 300 ms on the console do not show it in their latency"
# loss 0, fade 0, delay 0, clock +300 ms.
grep -q "| loss × delay | 0 | 0 | 0 | 300 |" "$WORK/campaign/table.md" || fail "the table lacks the clock offset"
grep -qF "clock: console offset +300 ms" "$WORK/campaign/netlab.log" || fail "the campaign set no clock"
log "ok"
