#!/usr/bin/env bash
# The lab's impairments are what they say (deploy/netlab.sh): 2000 datagrams from agent0 to the
# monitor's host with 0 %, 10 % and 30 % loss set there, counted by netlab_probe: the measured
# loss is within ±3 points of the set value; a delay of 20 ms (and 20 ± 5 ms) on the monitor's
# host: the one-way median is within 10 % of 20 ms; the same per pair of hosts (agent0 → monitor
# impaired, console → monitor not); a bandwidth cap of 2000 kbit/s: 4 Mbit/s
# sent, 80–105 % of the cap received (tbf counts the headers too); a cut of the monitor's host stops every
# datagram and a heal lets them through again; every change is in the lab's event log.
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
