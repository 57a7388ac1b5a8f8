#!/usr/bin/env bash
# The lab's shared medium (netlab.sh medium, run.sh --lab --medium; docs/NETWORK.md "A shared
# medium"):
#  1. a platoon that does not fit the 802.15.4 channel (paper C: 4365 kbit/s of airtime against
#     250) is refused before anything starts: exit 2 with both figures, no lab left;
#  2. the medium is shared: two hosts sending 1.7 Mbit/s each through a 1000 kbit/s medium get
#     about 1000 kbit/s between them (a per-host cap would give each 1000), neither starved (the
#     queue is one FIFO: the split is not even, 26–74 % in one run);
#  3. a platoon that fits (paper C at time-scale 3 through 16 Mbit/s, 100 bytes a frame: 62 %)
#     runs with every frame complete and nothing dropped, and the medium carries the frames per
#     second netlab_medium's traffic model predicts (within 15 %).
source "$(dirname "$0")/lib.sh"
lab_require
build=$(dirname "$BIN")
scenario=$SRC/deploy/scenarios/paper_c.yaml

# 1. The refusal.
labs() { find /run/fdi-netlab -maxdepth 1 -name 'run*' 2>/dev/null | wc -l; }
before=$(labs)
status=0
"$SRC/deploy/launch_platoon.sh" "$scenario" --lab --medium 802.15.4 --no-web --no-build \
  --build-dir "$build" --logs "$WORK/refused" >"$WORK/refused.log" 2>&1 || status=$?
cat "$WORK/refused.log"
[ $status -eq 2 ] || fail "a platoon that does not fit 802.15.4: exit $status, not 2"
grep -qE "does not fit the medium: 3 vehicles at 100 Hz \(time-scale 1\) .* [0-9]{4} kbit/s of airtime .* 802.15.4 carries 250 kbit/s" \
  "$WORK/refused.log" || fail "the refusal does not give the platoon's airtime and the medium's rate"
[ "$(labs)" -eq "$before" ] || fail "a refused run left a lab"
[ ! -e "$WORK/refused/rsu_monitor.log" ] || fail "a refused run started the monitor"

# 2. Shared: two senders, one medium.
lab_up 3
netlab medium --rate 1000
monitor_ip=$("$SRC/deploy/netlab.sh" hosts --name "$LAB" | awk '$1 == "monitor" { print $2 }')
start rx0 "${ON[@]}" monitor "$BIN/netlab_probe" receive --port 47001 --count 6000 --timeout 8
start rx1 "${ON[@]}" monitor "$BIN/netlab_probe" receive --port 47002 --count 6000 --timeout 8
sleep 0.5
start tx0 "${ON[@]}" agent0 "$BIN/netlab_probe" send --to "$monitor_ip" --port 47001 --count 6000 --rate 1000 --size 172
start tx1 "${ON[@]}" agent1 "$BIN/netlab_probe" send --to "$monitor_ip" --port 47002 --count 6000 --rate 1000 --size 172
wait_exit rx0 15
wait_exit rx1 15
cat "$WORK/rx0.log" "$WORK/rx1.log"
got0=$(grep -o 'received [0-9]*' "$WORK/rx0.log" | awk '{ print $2 }')
got1=$(grep -o 'received [0-9]*' "$WORK/rx1.log" | awk '{ print $2 }')
# 6 s of 2 × 1000 datagrams/s of 214 bytes on the wire (172 + UDP, IP, Ethernet) offered; the
# medium carries 1000 kbit/s: ≈ 584 datagrams/s in all, ≈ 3500 in 6 s (the queue's 200 ms more).
awk -v a="$got0" -v b="$got1" 'BEGIN { t = a + b
    printf "shared medium: %d + %d = %d of 12000 datagrams carried (1000 kbit/s: about 3500 expected)\n", a, b, t
    exit !(t > 2900 && t < 4300 && a > 0.1 * t && b > 0.1 * t) }' ||
  fail "the two hosts did not share one 1000 kbit/s medium"
netlab medium --off
grep -q "medium: off after [0-9]* frames ([0-9]* bytes) carried, [1-9][0-9]* dropped" "$WORK/netlab.log" ||
  fail "the medium's last line (what it carried and dropped) is not in the event log"

# 3. A platoon that fits: paper C to 40 s at time-scale 3.
"$BIN/netlab_medium" check --scenario "$scenario" --time-scale 3 --rate 16000 --overhead 100 |
  tee "$WORK/fit.txt" || fail "paper C at time-scale 3 should fit 16000 kbit/s"
netlab medium --rate 16000 --overhead 100
lab_start_console console
lab_start_platoon "$scenario" 3 40
sleep_past_epoch 4000
medium_at() { "$SRC/deploy/netlab.sh" status --name "$LAB" | sed -n 's/.*carried\/bytes\/dropped\/overlimits: //p'; }
m1=$(medium_at) t1=$(date +%s%3N)
sleep 5
m2=$(medium_at) t2=$(date +%s%3N)
wait_exit monitor 40
for i in 0 1 2; do wait_exit "agent$i" 20; done
kill -INT "${PID_OF[console]}"
wait_exit console 10
log "$(monitor_summary)"
predicted=$(grep -o 'send about [0-9]* frames/s' "$WORK/fit.txt" | awk '{ print $3 }')
IFS=/ read -r f1 _ _ _ <<<"$m1"
IFS=/ read -r f2 _ d2 _ <<<"$m2"
awk -v a="$f1" -v b="$f2" -v t1="$t1" -v t2="$t2" -v p="$predicted" 'BEGIN { r = (b - a) / ((t2 - t1) / 1000)
    printf "the medium carried %.0f frames/s of the platoon; the model predicts %d\n", r, p
    d = r / p - 1; if (d < 0) d = -d; exit !(d <= 0.15) }' || fail "the traffic model is off by more than 15 %"
[ "$d2" -eq 0 ] || fail "the medium dropped $d2 frames of a platoon that fits it"
monitor_summary | grep -q 'frames=4000 incomplete=0 ' || fail "frames incomplete through a medium that fits: $(monitor_summary)"
