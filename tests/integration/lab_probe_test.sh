#!/usr/bin/env bash
# The lab's impairments are what they say (deploy/netlab.sh): 2000 datagrams from agent0 to the
# monitor's host with 0 %, 10 % and 30 % loss set there, counted by netlab_probe: the measured
# loss is within ±3 points of the set value; a delay of 20 ms (and 20 ± 5 ms) on the monitor's
# host: the one-way median is within 10 % of 20 ms; the same per pair of hosts (agent0 → monitor
# impaired, console → monitor not); a bandwidth cap of 2000 kbit/s: 4 Mbit/s
# sent, 80–105 % of the cap received (tbf counts the headers too); a cut of the monitor's host stops every
# datagram and a heal lets them through again; every change is in the lab's event log.
# Bursty (Gilbert–Elliott) loss, per host and per pair, beside a delay: the measured mean loss
# and mean burst length within ±10 % of what was set (over 20000 datagrams each), a fade in
# time roughly as set; the event log, status, plain --loss replacing it, a bad --burst (exit 2),
# heal.
source "$(dirname "$0")/lib.sh"
lab_up 1
monitor_ip=$("$SRC/deploy/netlab.sh" hosts --name "$LAB" | awk '$1 == "monitor" { print $2 }')
[ -n "$monitor_ip" ] || fail "no address of the monitor's host"

# probe PORT COUNT [TIMEOUT]: sends COUNT datagrams agent0 → monitor; echoes the receiver's loss
# in %.
probe() {
  local port=$1 count=$2 timeout=${3:-5} size=${4:-16} rate=${5:-1000} from=${6:-agent0}
  on monitor "$BIN/netlab_probe" receive --port "$port" --count "$count" --timeout "$timeout" \
    >"$WORK/probe_$port.log" 2>&1 &
  local rx=$!
  wait_until 5 "the probe receiver" grep -q listening "$WORK/probe_$port.log"
  on "$from" "$BIN/netlab_probe" send --to "$monitor_ip" --port "$port" --count "$count" \
    --rate "$rate" --size "$size" >/dev/null || fail "netlab_probe send failed"
  wait "$rx" || fail "netlab_probe receive failed: $(cat "$WORK/probe_$port.log")"
  log "$(tail -n 1 "$WORK/probe_$port.log")" >&2
  sed -nE 's/.*\(([0-9.]+) %\).*/\1/p' "$WORK/probe_$port.log"
}
# median_ms PORT: the one-way median of the last probe on PORT.
median_ms() { sed -nE 's/.*p50 ([0-9.]+) ms.*/\1/p' "$WORK/probe_$1.log"; }

port=47100
for set in 0 10 30; do
  netlab impair monitor --loss "$set"
  got=$(probe $port 2000)
  port=$((port + 1))
  awk -v g="$got" -v s="$set" 'BEGIN { d = g - s; if (d < 0) d = -d; exit !(d <= 3) }' ||
    fail "loss set to $set %, measured $got %"
done
netlab heal monitor
for jitter in 0 5; do
  netlab impair monitor --delay 20 --jitter "$jitter"
  probe $port 1000 >/dev/null
  got=$(median_ms $port)
  port=$((port + 1))
  awk -v g="$got" 'BEGIN { exit !(g >= 18 && g <= 22) }' ||
    fail "delay set to 20 ± $jitter ms, measured median $got ms"
done
netlab heal monitor
# A pair of hosts: loss and delay of what agent0 sends the monitor only; the console's
# datagrams to it pass untouched.
netlab impair monitor --from agent0 --loss 30 --delay 20
got=$(probe $port 2000 8 16 1000 agent0)
port=$((port + 1))
awk -v g="$got" 'BEGIN { d = g - 30; if (d < 0) d = -d; exit !(d <= 3) }' ||
  fail "loss set to 30 % from agent0, measured $got %"
got=$(median_ms $((port - 1)))
awk -v g="$got" 'BEGIN { exit !(g >= 18 && g <= 22) }' || fail "delay 20 ms from agent0, median $got ms"
got=$(probe $port 1000 5 16 1000 console)
port=$((port + 1))
[ "${got%.*}" -eq 0 ] || fail "the console's datagrams lost $got % (only agent0's are impaired)"
got=$(median_ms $((port - 1)))
awk -v g="$got" 'BEGIN { exit !(g < 5) }' || fail "the console's datagrams delayed: median $got ms"
netlab heal monitor
netlab impair monitor --rate 2000
# 1000 datagrams of 1000 bytes at 500/s: 4 Mbit/s offered for 2 s.
probe $port 1000 5 1000 500 >/dev/null
got=$(sed -nE 's/.*throughput ([0-9]+) kbit.*/\1/p' "$WORK/probe_$port.log")
port=$((port + 1))
awk -v g="$got" 'BEGIN { exit !(g >= 1600 && g <= 2100) }' ||
  fail "bandwidth capped at 2000 kbit/s, measured $got kbit/s"
lab_status() { "$SRC/deploy/netlab.sh" status --name "$LAB"; }
[[ $(lab_status) =~ monitor[^$'\n']*bandwidth\ 2Mbit ]] || fail "status does not show the monitor's cap: $(lab_status)"
netlab heal monitor
[[ $(lab_status) =~ bandwidth ]] && fail "heal left the bandwidth cap: $(lab_status)"
netlab cut monitor
got=$(probe $port 200 3)
port=$((port + 1))
[ "${got%.*}" -eq 100 ] || fail "a cut host received datagrams (loss $got %)"
netlab heal monitor
got=$(probe $port 200)
[ "${got%.*}" -eq 0 ] || fail "after heal: loss $got %"
for what in "impair: monitor loss 30%" "impair: monitor delay 20 ms ± 5 ms" \
  "impair: monitor loss 30% of packets from agent0" "impair: monitor delay 20 ms ± 0 ms on packets from agent0" \
  "impair: monitor bandwidth 2000 kbit/s" "cut: monitor" \
  "heal: monitor"; do
  grep -q "$what" "/run/fdi-netlab/$LAB/events.log" || fail "'$what' is not in the lab's event log"
done

# Bursty loss (Gilbert–Elliott, the channel stage's loss model): three flows at once, 20000
# datagrams each at 2000/s (10 s):
#  - console → monitor through the monitor's own stage: 30 % in bursts of 3 packets, with a
#    5 ms delay set after it (the stage keeps the loss);
#  - agent0 → monitor through the pair's stage (before the host's in the chain): netem's
#    p 15 %, r 30 % (mean loss p/(p+r) = 33.3 %, bursts of 1/r = 3.33 packets), set after a
#    5 ms delay of the pair (the stage keeps the delay);
#  - agent0 → console, in time: 20 % in fades of 20 ms.
# The per-packet ones: measured mean loss and mean burst within ±10 % of what was set. Their
# standard errors over 20000 packets (a two-state chain of λ = 1 − p − r: var(loss) ≈
# π(1−π)(1+λ)/(1−λ)/n; a geometric burst of mean 1/r over K ≈ n·L·r bursts: √(1−r)/√K):
# loss 1.9 % of its value, burst 1.8 % (K ≈ 2000), so ±10 % is more than 5 standard errors.
# The one in time has only about 100 fades in 10 s (loss and fade length then vary by ~10 %):
# it is checked loosely (loss 10–30 %, fades 10–40 ms), that the stage runs it in time.
burst_of() { sed -nE 's/.*mean burst ([0-9.]+) packets \(([0-9.]+) ms\).*/\1 \2/p' "$WORK/probe_$1.log"; }
loss_of() { sed -nE 's/.*\(([0-9.]+) %\).*/\1/p' "$WORK/probe_$1.log"; }
within10() { awk -v g="$1" -v s="$2" 'BEGIN { d = g - s; if (d < 0) d = -d; exit !(d <= 0.1 * s) }'; }
console_ip=$("$SRC/deploy/netlab.sh" hosts --name "$LAB" | awk '$1 == "console" { print $2 }')
netlab impair monitor --loss 30 --burst-packets 3 --seed 11
netlab impair monitor --delay 5
netlab impair monitor --from agent0 --delay 5
netlab impair monitor --from agent0 --ge 15,30 --seed 12
netlab impair console --loss 20 --burst 20 --seed 13
ge_port=$port
declare -A ge_rx
for flow in "console monitor" "agent0 monitor" "agent0 console"; do
  read -r src dst <<<"$flow"
  on "$dst" "$BIN/netlab_probe" receive --port "$ge_port" --count 20000 --timeout 12 \
    >"$WORK/probe_$ge_port.log" 2>&1 &
  ge_rx[$ge_port]=$!
  ge_port=$((ge_port + 1))
done
for p in "${!ge_rx[@]}"; do wait_until 5 "the probe receiver on $p" grep -q listening "$WORK/probe_$p.log"; done
ge_tx=()
for flow in "console $monitor_ip" "agent0 $monitor_ip" "agent0 $console_ip"; do
  read -r src to <<<"$flow"
  on "$src" "$BIN/netlab_probe" send --to "$to" --port "$((port + ${#ge_tx[@]}))" --count 20000 \
    --rate 2000 >/dev/null &
  ge_tx+=($!)
done
for p in "${ge_tx[@]}"; do wait "$p" || fail "netlab_probe send failed"; done
for p in "${!ge_rx[@]}"; do
  wait "${ge_rx[$p]}" || fail "netlab_probe receive failed: $(cat "$WORK/probe_$p.log")"
  log "$(tail -n 1 "$WORK/probe_$p.log")"
done
read -r got_n got_ms <<<"$(burst_of $port)"
within10 "$(loss_of $port)" 30 || fail "30 % in bursts of 3 packets: measured loss $(loss_of $port) %"
within10 "$got_n" 3 || fail "30 % in bursts of 3 packets: measured bursts of $got_n packets"
got=$(median_ms $port)
awk -v g="$got" 'BEGIN { exit !(g >= 4.5 && g <= 6) }' || fail "the monitor's 5 ms delay beside its bursty loss: median $got ms"
port=$((port + 1))
read -r got_n got_ms <<<"$(burst_of $port)"
within10 "$(loss_of $port)" 33.333 || fail "--ge 15,30 from agent0: measured loss $(loss_of $port) % (set 33.3 %)"
within10 "$got_n" 3.333 || fail "--ge 15,30 from agent0: measured bursts of $got_n packets (set 3.33)"
got=$(median_ms $port)
awk -v g="$got" 'BEGIN { exit !(g >= 4.5 && g <= 6) }' || fail "the pair's 5 ms delay beside its bursty loss: median $got ms"
port=$((port + 1))
read -r got_n got_ms <<<"$(burst_of $port)"
awk -v g="$(loss_of $port)" 'BEGIN { exit !(g >= 10 && g <= 30) }' ||
  fail "20 % in fades of 20 ms on the console: measured loss $(loss_of $port) %"
awk -v g="$got_ms" 'BEGIN { exit !(g >= 10 && g <= 40) }' ||
  fail "20 % in fades of 20 ms on the console: measured fades of $got_ms ms"
port=$((port + 3))
for what in "impair: monitor loss 30% in bursts of 3 packets (Gilbert–Elliott, seed 11) of incoming packets" \
  "impair: monitor loss Gilbert–Elliott p 15%, r 30%, loss in the bad state 100%, in the good state 0% (seed 12) of packets from agent0" \
  "impair: console loss 20% in bursts of 20 ms (Gilbert–Elliott, seed 13) of incoming packets"; do
  grep -qF "$what" "/run/fdi-netlab/$LAB/events.log" || fail "'$what' is not in the lab's event log"
done
status=$(lab_status)
for what in "monitor loss 30% in bursts of 3 packets" "monitor loss Gilbert–Elliott p 15%, r 30%" \
  "console loss 20% in bursts of 20 ms"; do
  [[ $status == *"$what"* ]] || fail "status does not show '$what': $status"
done
# A plain --loss replaces the host's bursty loss (an iptables random rule again), and the other
# way round; the pair's is untouched.
netlab impair monitor --loss 10
status=$(lab_status)
[[ $status == *"monitor loss 30% in bursts"* ]] && fail "--loss 10 left the monitor's bursty loss: $status"
[[ $status == *"monitor loss Gilbert–Elliott p 15%"* ]] || fail "--loss 10 on the monitor removed the pair's bursty loss: $status"
on monitor iptables -S INPUT | grep -q "fdi-netlab-loss-all_.*statistic" || fail "--loss 10: no random loss rule"
netlab impair monitor --loss 25 --burst 50
on monitor iptables -S INPUT | grep -q "fdi-netlab-loss-all_" && fail "--burst left the random loss rule"
# A bad burst: exit 2 with the reason, nothing changed.
rc=0
"$SRC/deploy/netlab.sh" impair --name "$LAB" monitor --loss 20 --burst 0 >"$WORK/bad_burst.log" 2>&1 || rc=$?
[ "$rc" -eq 2 ] || fail "--burst 0 exited $rc, not 2"
grep -q "mean burst duration must be" "$WORK/bad_burst.log" || fail "--burst 0 without its reason: $(head -n 1 "$WORK/bad_burst.log")"
[[ $(lab_status) == *"monitor loss 25% in bursts of 50 ms"* ]] || fail "a refused --burst changed the monitor's loss"
netlab heal monitor
netlab heal console
status=$(lab_status)
[[ $status == *Gilbert* ]] && fail "heal left a bursty loss: $status"
ls "/run/fdi-netlab/$LAB"/delay_*.pid >/dev/null 2>&1 && fail "heal left a channel stage running"
grep -q "stage: monitor_from_agent0 .* dropped" "/run/fdi-netlab/$LAB/events.log" ||
  fail "the pair's stage did not log its drops on heal"
