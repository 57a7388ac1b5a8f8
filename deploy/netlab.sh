#!/usr/bin/env bash
# netlab: emulated machines for platoon-fdi — network namespaces on one bridge, one namespace
# ("host") per process role, so that the services talk over a real (virtual) network that can
# be impaired while they run. Needs root, iproute2 and iptables (deploy/setup.sh installs them).
#
#   deploy/netlab.sh up [--name NAME] [--agents N | --hosts H,H,... | --site FILE] [--drop-multicast] [--owner PID]
#       hosts agent0..agent{N-1} (default 3), monitor, console; each namespace NAME-HOST joined
#       to the bridge of namespace NAME-sw (multicast snooping off, so DDS discovery crosses it).
#       --hosts: instead, these hosts (2..90 names [a-z][a-z0-9_-]*, at most 31 characters; a
#       motorway's: deploy/run.sh --motorway FILE --lab).
#       --site FILE: instead, one host per host of a site inventory (deploy/sites/*.yaml, read by
#       fdi_site of $FDI_BIN or build/bin), with the inventory's name and address (as a /32 on
#       eth0, every other address on-link through the bridge, so any addressing plan works), so
#       that `deploy/netlab.sh exec --name NAME HOST deploy/run.sh --site FILE --host HOST` runs
#       on it what that machine would run. A bad inventory: exit 2 with fdi_site's message.
#       A host's `clock` of the inventory (offset_ms, drift_ppm, step_ms + step_at_s) is given
#       to it as by `clock` below, once the lab is up and before anything runs on it.
#       --drop-multicast: every host drops all multicast (224.0.0.0/4) in and out (iptables,
#       kept by heal), as a network without multicast does; `status` shows the drop counters.
#       --owner: the lab is removed by the next `up` or `gc` once that process is gone.
#   deploy/netlab.sh down [--name NAME]          remove every namespace, veth and rule of it
#   deploy/netlab.sh status [--name NAME]        hosts, addresses, impairments
#   deploy/netlab.sh hosts [--name NAME]         "HOST ADDRESS" per line
#   deploy/netlab.sh exec [--name NAME] HOST CMD...   run CMD on HOST
#   deploy/netlab.sh impair [--name NAME] HOST [--from SRC] [--loss PCT] [--delay MS [--jitter MS]] [--rate KBIT]
#           [--loss PCT --burst MS | --loss PCT --burst-packets N | --ge P,R[,BADLOSS[,GOODLOSS]]] [--seed N]
#       random loss of the packets into HOST (with --from: only those from host SRC, a pair of
#       hosts); delay of each packet into HOST (from SRC) by MS ± JITTER ms
#       (uniform; the netlab_delay stage of the build, found in $FDI_BIN or build/bin); a
#       bandwidth cap of KBIT kbit/s on what reaches HOST (tc tbf, 200 ms queue; 0 removes it).
#       Where the kernel has tc netem, a host's delay and cap are one netem qdisc instead.
#       Bursty loss instead of random (Gilbert–Elliott, two states Good/Bad, in the same stage
#       as the delay of HOST or of the pair, each kept when the other changes):
#         --loss PCT --burst MS        PCT % lost in fades of MS ms on average (in time)
#         --loss PCT --burst-packets N PCT % lost in bursts of N packets on average
#         --ge P,R[,BADLOSS[,GOODLOSS]] per packet, in %: P(Good→Bad), P(Bad→Good), the loss
#                in the Bad state (default 100) and in the Good state (default 0); netem's
#                `loss gemodel p r 1-h 1-k` (BADLOSS is netem's 1-h, GOODLOSS its 1-k)
#         --seed N    the model's seed (default: the stage's queue number + 1)
#       A plain --loss PCT replaces a bursty loss of HOST (or the pair) and the other way round.
#   deploy/netlab.sh radio [--name NAME] (--scenario FILE [--if-any] | --motorway FILE --rsu-name RSU --platoon P)
#           [--rsu HOST] [--vehicles H0,H1,...] [--traces DIR] | --off
#       the scenario's radio section (preset, RSU position, range; docs/FORMATS.md) between each
#       vehicle's host and the RSU's (default monitor), both ways: a vehicle loses packets (and
#       its retries delay them) at its distance to the RSU. Vehicle i is on agent<i> (or the
#       i-th of --vehicles); its agent writes where it is to /run/fdi-netlab/NAME/positions/HOST
#       (vehicle_agent --position-file); until it does, its packets pass. What each link set
#       and dropped at each position: DIR/radio_STAGE.tsv (default DIR /run/fdi-netlab/NAME;
#       deploy/lib/radio_figure.sh draws them). --off removes the radio (heal HOST the stages
#       into HOST).
#       --if-any: a scenario without a radio section is no error (nothing is done).
#       --motorway FILE --rsu-name RSU --platoon P: instead of a scenario's radio, the motorway
#       channel between RSU (its monitor on host --rsu) and the vehicles of platoon P (on
#       --vehicles, the leader first), each where the motorway file puts it at the time its
#       agent writes (services/motorway/motorway_radio.hpp); once per RSU and platoon.
#   deploy/netlab.sh medium [--name NAME] --preset 802.15.4|802.11p | --rate KBIT [--overhead BYTES] | --off
#       every host shares one channel's airtime: each frame any host sends waits in one token
#       bucket of RATE kbit/s (802.15.4: 250, 802.11p: 6000), costing its length plus OVERHEAD
#       bytes (802.15.4: 109, 802.11p: 100), up to 200 ms, and is dropped beyond. Kept by heal;
#       --off removes it and logs what it carried and dropped.
#   deploy/netlab.sh cut [--name NAME] HOST | heal [--name NAME] [HOST]
#       cut: HOST's link goes down; heal: back up, and every impairment and partition of HOST
#       (or of every host) removed, its clock back to 0
#   deploy/netlab.sh partition [--name NAME] HOST_A HOST_B   drop traffic between two hosts
#   deploy/netlab.sh clock [--name NAME] HOST --offset MS [--drift PPM] [--step MS --at S]
#       HOST's wall clock (CLOCK_REALTIME) MS ms off (negative: behind; |MS| ≤ 1 day), the offset
#       growing by PPM·1e-6 s per second from now (|PPM| ≤ 10000), and stepped by MS at S s
#       from now (an NTP step; |MS| ≤ 1 day, S ≤ 1 day); replaces HOST's earlier clock. Every
#       process started by `exec HOST` after it runs under libfaketime (its monotonic clock
#       untouched); later changes (another clock, the drift, the step, heal) reach those running
#       through the host's offset file. Hosts never given a clock run as they are. heal HOST
#       sets HOST's clock back to 0 (and new processes on it run without libfaketime).
#   deploy/netlab.sh gc                           remove the labs whose owner process is gone
#   deploy/netlab.sh campaign [OPTIONS]           a scenario over a grid of impairments and
#       seeds, with a table and plots (deploy/lib/campaign.sh --help; docs/NETWORK.md)
#
# Defaults: NAME fdilab. Addresses 10.213.K.0/24 (K allocated per lab), host i at .10+i (with
# --site: the inventory's); the traffic never leaves the lab's namespaces. Every change is logged, with its time, to
# /run/fdi-netlab/NAME/events.log (also printed). Exit status: 0, 1 failure, 2 bad usage.
set -euo pipefail

STATE_ROOT=/run/fdi-netlab
name=fdilab
agents=""
host_list=""
owner=""
site=""
drop_multicast=0

die() { echo "netlab: $*" >&2; exit 1; }
# shellcheck source=lib/script.sh
. "$(dirname "$0")/lib/script.sh"
SCRIPT_NAME=netlab SCRIPT_USAGE_ON_ERROR=1
stamp() { date +%Y-%m-%dT%H:%M:%S.%3N; }
log_event() {
  local line
  line="$(stamp) $*"
  echo "netlab: $line"
  [ -d "$STATE_ROOT/$name" ] && echo "$line" >>"$STATE_ROOT/$name/events.log"
  return 0
}

require_tools() {
  [ "$(id -u)" -eq 0 ] || die "needs root (network namespaces); run it as root"
  local t
  for t in ip iptables; do
    command -v "$t" >/dev/null 2>&1 || die "needs '$t' (deploy/setup.sh installs it)"
  done
}

ns_of() { echo "$name-$1"; }
switch_ns() { echo "$name-sw"; }
state() { echo "$STATE_ROOT/$name"; }
lab_exists() { [ -f "$(state)/hosts" ]; }
host_ip() {
  awk -v h="$1" '$1 == h { print $2 }' "$(state)/hosts"
}
require_host() {
  lab_exists || die "no lab '$name' (deploy/netlab.sh up --name $name)"
  [ -n "$(host_ip "$1")" ] || die "lab '$name' has no host '$1' (hosts: $(awk '{printf "%s ", $1}' "$(state)/hosts"))"
}
in_ns() { local ns=$1; shift; ip netns exec "$ns" "$@"; }

# Rules of the lab carry this comment, so that heal removes exactly them.
RULE_TAG=fdi-netlab
# The multicast drop of --drop-multicast: a property of the emulated network, not an impairment,
# so its tag does not start with RULE_TAG and heal keeps it.
MCAST_TAG=fdi-lab-no-multicast

# libfaketime (a host's clock) makes a semaphore and a shared-memory object per process and
# removes them when the process exits; one killed hard leaves them: those of processes gone.
remove_dead_faketime_shm() {
  local f pid
  for f in /dev/shm/faketime_shm_*; do
    [ -e "$f" ] || continue
    pid=${f##*_}
    kill -0 "$pid" 2>/dev/null && continue
    rm -f "$f" "/dev/shm/sem.faketime_sem_$pid"
  done
}

remove_lab() {
  local n=$1 dir=$STATE_ROOT/$1 ns p
  for ns in $(ip netns list 2>/dev/null | awk '{print $1}'); do
    case $ns in
      "$n"-*)
        # Deleting a namespace does not end its processes (a delay stage, a forgotten run).
        for p in $(ip netns pids "$ns" 2>/dev/null); do kill -TERM "$p" 2>/dev/null || true; done
        ip netns del "$ns" 2>/dev/null || true
        ;;
    esac
  done
  if [ -f "$dir/subnet" ]; then rm -rf "${STATE_ROOT:?}/subnets/$(cat "$dir/subnet")"; fi
  rm -rf "$dir"
  remove_dead_faketime_shm
}

gc_labs() {
  local dir n p
  for dir in "$STATE_ROOT"/*/; do
    [ -f "$dir/owner" ] || continue
    n=$(basename "$dir")
    p=$(cat "$dir/owner")
    if [ -n "$p" ] && ! kill -0 "$p" 2>/dev/null; then
      echo "netlab: removing lab '$n' left by a process that is gone (pid $p)"
      remove_lab "$n"
    fi
  done
}

alloc_subnet() {
  mkdir -p "$STATE_ROOT/subnets"
  local k
  for k in $(seq 1 250); do
    if mkdir "$STATE_ROOT/subnets/$k" 2>/dev/null; then
      echo "$k"
      return
    fi
  done
  die "no free lab subnet (10.213.1..250.0/24 all taken: deploy/netlab.sh gc)"
}

cmd_up() {
  require_tools
  mkdir -p "$STATE_ROOT"
  gc_labs
  lab_exists && die "lab '$name' is up already (deploy/netlab.sh down --name $name)"
  local hosts=() addresses=() h a site_clocks=""
  if [ -n "$host_list" ]; then
    { [ -z "$agents" ] && [ -z "$site" ]; } || bad_usage "up: one of --agents N, --hosts H,H,... and --site FILE"
    IFS=, read -ra hosts <<<"$host_list"
    { [ ${#hosts[@]} -ge 2 ] && [ ${#hosts[@]} -le 90 ]; } || bad_usage "up: --hosts takes 2..90 hosts, got ${#hosts[@]}"
    local seen=" "
    for h in "${hosts[@]}"; do
      [[ $h =~ ^[a-z][a-z0-9_-]{0,30}$ ]] || bad_usage "up: a host name is [a-z][a-z0-9_-]*, at most 31 characters (got '$h')"
      [ "$h" != sw ] || bad_usage "up: 'sw' is the lab's switch, not a host name"
      [[ $seen != *" $h "* ]] || bad_usage "up: host '$h' is given twice"
      seen+="$h "
    done
  elif [ -n "$site" ]; then
    [ -z "$agents" ] || bad_usage "up: --agents N or --site FILE, not both"
    [ -f "$site" ] || bad_usage "up: no inventory file $site"
    site=$(realpath "$site")
    local tool listing
    tool=$(build_bin fdi_site)
    [ -n "$tool" ] || die "no fdi_site program (build it: cmake --build build --target fdi_site)"
    # A bad inventory is bad usage: fdi_site's message (file, line, key) and exit status 2.
    listing=$("$tool" hosts "$site") || exit $?
    while read -r h a; do
      hosts+=("$h")
      addresses+=("$a")
    done <<<"$listing"
    # "HOST OFFSET_MS DRIFT_PPM STEP_MS STEP_AT_S" per host with a clock ("- -": no step).
    site_clocks=$("$tool" clocks "$site") || exit $?
  else
    agents=${agents:-3}
    is_count_in "$agents" 1 200 ||
      bad_usage "--agents must be 1..200, got '$agents'"
    local i
    for ((i = 0; i < agents; ++i)); do hosts+=("agent$i"); done
    hosts+=(monitor console)
  fi
  # Leftovers of a lab whose state was lost.
  remove_lab "$name"
  mkdir -p "$(state)"
  local k
  k=$(alloc_subnet)
  echo "$k" >"$(state)/subnet"
  [ -n "$owner" ] && echo "$owner" >"$(state)/owner"
  [ -n "$site" ] && echo "$site" >"$(state)/site"
  : >"$(state)/events.log"
  local sw
  sw=$(switch_ns)
  ip netns add "$sw"
  in_ns "$sw" ip link set lo up
  in_ns "$sw" ip link add br0 type bridge
  # No IGMP querier here: with snooping on, the bridge silently drops DDS's multicast discovery.
  in_ns "$sw" ip link set br0 type bridge mcast_snooping 0
  in_ns "$sw" ip link set br0 up
  : >"$(state)/hosts"
  local idx=0 ns ip tmp_a tmp_b
  for h in "${hosts[@]}"; do
    ns=$(ns_of "$h")
    if [ -n "$site" ]; then ip=${addresses[$idx]}; else ip="10.213.$k.$((10 + idx))"; fi
    tmp_a="fdv$$x$idx"
    tmp_b="fdw$$x$idx"
    ip netns add "$ns"
    ip link add "${tmp_a:0:15}" type veth peer name "${tmp_b:0:15}"
    ip link set "${tmp_a:0:15}" netns "$ns"
    ip link set "${tmp_b:0:15}" netns "$sw"
    in_ns "$ns" ip link set "${tmp_a:0:15}" name eth0
    in_ns "$sw" ip link set "${tmp_b:0:15}" name "p$idx"
    in_ns "$sw" ip link set "p$idx" master br0 up
    in_ns "$ns" ip link set lo up
    if [ -n "$site" ]; then
      # The inventory's address, whatever its subnet: every destination is on-link (ARP across
      # the bridge), so hosts of different subnets reach each other as through a router.
      in_ns "$ns" ip addr add "$ip/32" dev eth0
      in_ns "$ns" ip link set eth0 up
      in_ns "$ns" ip route add default dev eth0
    else
      in_ns "$ns" ip addr add "$ip/24" dev eth0
      in_ns "$ns" ip link set eth0 up
    fi
    # DDS discovery is multicast (239.255.0.1): its route goes to the lab, not anywhere else.
    in_ns "$ns" ip route add 224.0.0.0/4 dev eth0
    if [ $drop_multicast -eq 1 ]; then
      in_ns "$ns" iptables -A OUTPUT -d 224.0.0.0/4 -m comment --comment "$MCAST_TAG" -j DROP
      in_ns "$ns" iptables -A INPUT -d 224.0.0.0/4 -m comment --comment "$MCAST_TAG" -j DROP
    fi
    echo "$h $ip $ns p$idx" >>"$(state)/hosts"
    idx=$((idx + 1))
  done
  [ $drop_multicast -eq 1 ] && : >"$(state)/no_multicast"
  local where="on 10.213.$k.0/24" extra=""
  [ -n "$site" ] && where="of the site $site"
  [ $drop_multicast -eq 1 ] && extra=", multicast dropped on every host"
  log_event "up: lab $name, ${#hosts[@]} hosts $where (${hosts[*]})$extra"
  local c_offset c_drift c_step c_at
  while read -r h c_offset c_drift c_step c_at; do
    [ -n "$h" ] || continue
    [ "$c_step" = - ] && c_step="" c_at=""
    set_clock "$h" "$c_offset" "$c_drift" "$c_step" "$c_at"
  done <<<"$site_clocks"
}

cmd_down() {
  [ "$(id -u)" -eq 0 ] || die "needs root"
  if ! lab_exists && [ -z "$(ip netns list 2>/dev/null | awk -v n="$name-" 'index($1, n) == 1')" ]; then
    echo "netlab: no lab '$name'"
    return 0
  fi
  log_event "down: lab $name"
  remove_lab "$name"
}

cmd_status() {
  lab_exists || { echo "netlab: no lab '$name'"; return 0; }
  echo "lab $name (owner $(cat "$(state)/owner" 2>/dev/null || echo none))$([ -f "$(state)/site" ] && echo ", site $(cat "$(state)/site")")$([ -f "$(state)/no_multicast" ] && echo ", multicast dropped")"
  local h ip ns port link rules drops cap ge
  while read -r h ip ns port; do
    link=$(in_ns "$ns" cat /sys/class/net/eth0/operstate 2>/dev/null || echo "?")
    rules=$(in_ns "$ns" iptables -S 2>/dev/null | grep -c "$RULE_TAG" || true)
    drops=""
    [ -f "$(state)/no_multicast" ] && drops=" multicast dropped out/in $(mcast_drops "$ns" | tr ' ' /)"
    cap=$(in_ns "$(switch_ns)" tc qdisc show dev "$port" 2>/dev/null | grep -o 'rate [0-9A-Za-z]*' || true)
    printf '  %-10s %-15s link %-5s impairment rules %s%s%s %s\n' "$h" "$ip" "$link" "$rules" "$drops" \
      "${cap:+ bandwidth ${cap#rate }}" "$(clock_status "$h")"
    # Its Gilbert–Elliott losses (the channel stages of the host and of its pairs).
    for ge in "$(state)/loss_$h.conf" "$(state)/loss_${h}_from_"*.conf; do
      if [ -f "$ge" ]; then echo "    $h $(sed -n 2p "$ge")"; fi
    done
  done <"$(state)/hosts"
  if [ -f "$(state)/medium" ]; then
    local r o pr st
    read -r r o pr <"$(state)/medium"
    st=$(medium_stats)
    echo "  medium: ${r} kbit/s shared$([ "$pr" != - ] && echo " ($pr)"), ${o} bytes per frame; carried/bytes/dropped/overlimits: ${st// //}"
  fi
  echo "events: $(state)/events.log"
}

# build_bin NAME: a program of the build ($FDI_BIN, else build/bin), or nothing.
build_bin() {
  local b
  for b in "${FDI_BIN:-}/$1" "$(cd "$(dirname "$0")/.." && pwd)/build/bin/$1"; do
    [ -x "$b" ] && { echo "$b"; return; }
  done
  return 0
}

# stage_bin NAME [HINT]: the lab's stage program NAME of the build, or a stop saying how to build it.
stage_bin() {
  local b
  b=$(build_bin "$1")
  [ -n "$b" ] || die "no $1 program (build it: cmake --build build --target $1${2:+; $2})"
  echo "$b"
}
# The channel stage's binary (bursty loss and delay).
delay_bin() { stage_bin netlab_delay "it needs libnetfilter-queue-dev, which deploy/setup.sh installs"; }

# mcast_drops NS: "OUT IN", the packets the multicast drop rules of NS have dropped.
mcast_drops() {
  local chain out=() n
  for chain in OUTPUT INPUT; do
    n=$(in_ns "$1" iptables -nvxL "$chain" 2>/dev/null | awk -v t="$MCAST_TAG" 'index($0, t) { s += $1 } END { print s + 0 }')
    out+=("$n")
  done
  echo "${out[*]}"
}

# running PID: the process exists and has not exited (a zombie has).
running() {
  local st
  # The state follows the command's name in parentheses (which may hold spaces).
  st=$(sed -E 's/.*\) ([A-Za-z]).*/\1/' "/proc/$1/stat" 2>/dev/null) || return 1
  [ -n "$st" ] && [ "$st" != Z ] && [ "$st" != X ]
}

# stop_delay STAGE: the channel stage HOST (every packet into HOST) or HOST_from_SRC (a pair);
# what its loss model dropped goes to the event log.
stop_delay() {
  local stage=$1 f p _i summary
  f="$(state)/delay_$stage.pid"
  [ -f "$f" ] || return 0
  p=$(cat "$f")
  kill -TERM "$p" 2>/dev/null || true
  # Its queue is free only once it has gone (exited: a zombie holds no queue, and its reaper,
  # not us, since the netlab.sh that started it has gone, may take a second to reap it).
  for _i in $(seq 50); do running "$p" || break; sleep 0.05; done
  kill -KILL "$p" 2>/dev/null || true
  rm -f "$f"
  summary=$(grep -o 'stopped after .*dropped.*' "$(state)/delay_$stage.log" 2>/dev/null || true)
  [ -z "$summary" ] || log_event "stage: $stage ${summary#stopped after }"
  return 0
}

# have_netem: whether this kernel has netem (tried once per lab, on a scratch namespace's lo).
have_netem() {
  local f
  f="$(state)/netem"
  if [ ! -f "$f" ]; then
    local probe="$name-netemprobe"
    ip netns add "$probe" 2>/dev/null || true
    if ip netns exec "$probe" tc qdisc add dev lo root netem delay 1ms 2>/dev/null; then echo yes >"$f"; else echo no >"$f"; fi
    ip netns del "$probe" 2>/dev/null || true
  fi
  [ "$(cat "$f")" = yes ]
}

# shape_port HOST: the qdisc of the switch's port towards HOST from its state
# ($(state)/shape_HOST: "DELAY JITTER RATE", "-" for none): with netem, one netem qdisc for the
# delay and the rate; without, a tbf for the rate (the delay is then the NFQUEUE stage's).
shape_port() {
  local host=$1 port d j r f
  port=$(awk -v h="$host" '$1 == h { print $4 }' "$(state)/hosts")
  f="$(state)/shape_$host"
  d=- j=- r=-
  [ -f "$f" ] && read -r d j r <"$f"
  in_ns "$(switch_ns)" tc qdisc del dev "$port" root 2>/dev/null || true
  if have_netem && { [ "$d" != - ] || [ "$r" != - ]; }; then
    local args=()
    [ "$d" != - ] && args+=(delay "${d}ms" "${j}ms")
    [ "$r" != - ] && args+=(rate "${r}kbit")
    in_ns "$(switch_ns)" tc qdisc add dev "$port" root netem "${args[@]}" limit 10000 ||
      die "tc netem on $host's port failed"
  elif [ "$r" != - ]; then
    in_ns "$(switch_ns)" tc qdisc add dev "$port" root tbf rate "${r}kbit" burst 16kb latency 200ms ||
      die "tc tbf on $host's port failed (is sch_tbf in this kernel?)"
  fi
}

# set_shape HOST FIELD VALUE: one field (1 delay, 2 jitter, 3 rate) of HOST's port state.
set_shape() {
  local f d=- j=- r=-
  f="$(state)/shape_$1"
  [ -f "$f" ] && read -r d j r <"$f"
  case $2 in 1) d=$3 ;; 2) j=$3 ;; 3) r=$3 ;; esac
  echo "$d $j $r" >"$f"
}


# The channel stage of a host (STAGE HOST) or a pair (STAGE HOST_from_SRC): one netlab_delay
# process on the host's NFQUEUE, applying the stage's Gilbert–Elliott loss model, then its delay
# (one program: a packet accepted by one NFQUEUE stage leaves the chain, so a second stage would
# never see it). Its settings, each kept while the other changes:
#   $(state)/delay_STAGE.conf  "DELAY JITTER" (ms), the delay when the stage does it (not netem)
#   $(state)/loss_STAGE.conf   line 1 the loss model's options of netlab_delay, line 2 its
#                              description for the event log and status
# stage_queue HOST [SRC]: the stage's NFQUEUE number (per host 1000+idx, per pair
# 2000+100·idx+srcidx, idx the host's port on the switch).
port_idx() { awk -v h="$1" '$1 == h { sub(/^p/, "", $4); print $4 }' "$(state)/hosts"; }
stage_queue() {
  local idx
  idx=$(port_idx "$1")
  if [ -n "${2:-}" ]; then echo $((2000 + 100 * idx + $(port_idx "$2"))); else echo $((1000 + idx)); fi
}

# run_stage HOST [SRC]: (re)starts the channel stage of HOST (or of the pair SRC → HOST) from its
# settings, or leaves it stopped when it has none.
run_stage() {
  local host=$1 from=${2:-} ns pair="all_" src=() stage=$1
  ns=$(ns_of "$host")
  if [ -n "$from" ]; then
    pair="${from}_" stage="${host}_from_$from"
    src=(-s "$(host_ip "$from")")
  fi
  stop_delay "$stage"
  remove_rules "$ns" "$RULE_TAG-delay-$pair"
  local dconf gconf
  dconf="$(state)/delay_$stage.conf" gconf="$(state)/loss_$stage.conf"
  [ -f "$dconf" ] || [ -f "$gconf" ] || return 0
  local bin queue log at="" d=0 j=0 model=()
  bin=$(delay_bin)
  queue=$(stage_queue "$host" "$from")
  [ -f "$dconf" ] && read -r d j <"$dconf"
  # The loss model's options carry their seed; without one the stage's seed is queue + 1.
  [ -f "$gconf" ] && read -ra model <"$gconf"
  [[ " ${model[*]-} " == *" --seed "* ]] || model+=(--seed "$((queue + 1))")
  if [ -n "$from" ]; then
    # Before the host's own stage rule (a queued packet accepted leaves the chain), after the
    # random loss rules (loss comes first).
    at=$(($(in_ns "$ns" iptables -S INPUT | grep -cF -- "--comment $RULE_TAG-loss-" || true) + 1))
  fi
  log="$(state)/delay_$stage.log"
  # Not through in_ns: a function in the background is a subshell, whose pid is not the
  # stage's.
  ip netns exec "$ns" setsid "$bin" --queue "$queue" --delay "$d" --jitter "$j" "${model[@]}" \
    >"$log" 2>&1 </dev/null &
  echo $! >"$(state)/delay_$stage.pid"
  local _i
  for _i in $(seq 50); do grep -q "netlab_delay: queue" "$log" && break; sleep 0.1; done
  grep -q "netlab_delay: queue" "$log" || die "the channel stage of $stage did not start: $(cat "$log")"
  if [ -n "$at" ]; then
    in_ns "$ns" iptables -I INPUT "$at" -i eth0 "${src[@]}" -m comment --comment "$RULE_TAG-delay-$pair" \
      -j NFQUEUE --queue-num "$queue" --queue-bypass
  else
    in_ns "$ns" iptables -A INPUT -i eth0 -m comment --comment "$RULE_TAG-delay-$pair" \
      -j NFQUEUE --queue-num "$queue" --queue-bypass
  fi
}

# ge_options LOSS BURST_MS BURST_PACKETS GE SEED: the loss model's options of netlab_delay
# (words on one line, without the seed), after checking the shape of each value (bad usage otherwise; the
# ranges are the stage's own --check, in check_ge).
ge_options() {
  local loss=$1 burst=$2 burst_packets=$3 ge=$4 seed=$5 n=0 v
  [ -z "$burst" ] || n=$((n + 1))
  [ -z "$burst_packets" ] || n=$((n + 1))
  [ -z "$ge" ] || n=$((n + 1))
  [ $n -le 1 ] || bad_usage "impair: one of --burst MS, --burst-packets N and --ge P,R[,BADLOSS[,GOODLOSS]]"
  [ -z "$seed" ] || is_count "$seed" || bad_usage "impair: --seed must be a whole number ≥ 0, got '$seed'"
  local out=(--loss-model ge)
  if [ -n "$ge" ]; then
    [ -z "$loss" ] || bad_usage "impair: --ge P,R[,BADLOSS[,GOODLOSS]] gives the loss itself: no --loss with it"
    local fields names=(--ge-p --ge-r --ge-bad-loss --ge-good-loss) i=0
    IFS=, read -ra fields <<<"$ge"
    { [ ${#fields[@]} -ge 2 ] && [ ${#fields[@]} -le 4 ] && [[ $ge != *, ]]; } ||
      bad_usage "impair: --ge takes P,R[,BADLOSS[,GOODLOSS]] (percentages), got '$ge'"
    for v in "${fields[@]}"; do
      is_number "$v" || bad_usage "impair: --ge takes P,R[,BADLOSS[,GOODLOSS]] (percentages), got '$ge'"
      out+=("${names[$i]}" "$v")
      i=$((i + 1))
    done
  else
    [ -n "$loss" ] || bad_usage "impair: --burst MS and --burst-packets N need --loss PCT (the mean loss)"
    is_number "$loss" || bad_usage "impair: --loss must be a percentage in 0..100, got '$loss'"
    if [ -n "$burst" ]; then
      is_number "$burst" || bad_usage "impair: --burst must be a number of ms > 0, got '$burst'"
      out+=(--loss "$loss" --burst-ms "$burst")
    else
      is_number "$burst_packets" || bad_usage "impair: --burst-packets must be a number of packets ≥ 1, got '$burst_packets'"
      out+=(--loss "$loss" --burst-packets "$burst_packets")
    fi
  fi
  echo "${out[*]}"
}

# check_ge OPTIONS...: bad usage with the stage's reason unless netlab_delay takes the loss model.
check_ge() {
  local msg
  msg=$("$(delay_bin)" --check "$@" 2>&1) || bad_usage "impair: ${msg#netlab_delay: }"
}

cmd_impair() {
  local host=$1
  shift
  require_host "$host"
  local loss="" delay="" jitter=0 rate="" from="" burst="" burst_packets="" ge="" seed=""
  while [ $# -gt 0 ]; do
    case $1 in
      --from) need "$@"; from=$2; shift 2 ;;
      --loss) need "$@"; loss=$2; shift 2 ;;
      --burst) need "$@"; burst=$2; shift 2 ;;
      --burst-packets) need "$@"; burst_packets=$2; shift 2 ;;
      --ge) need "$@"; ge=$2; shift 2 ;;
      --seed) need "$@"; seed=$2; shift 2 ;;
      --delay) need "$@"; delay=$2; shift 2 ;;
      --jitter) need "$@"; jitter=$2; shift 2 ;;
      --rate) need "$@"; rate=$2; shift 2 ;;
      *) bad_usage "impair: unknown option $1 (--from HOST, --loss PCT [--burst MS | --burst-packets N], --ge P,R[,BADLOSS[,GOODLOSS]], --seed N, --delay MS, --jitter MS, --rate KBIT)" ;;
    esac
  done
  [ -n "$loss$burst$burst_packets$ge" ] || [ -n "$delay" ] || [ -n "$rate" ] ||
    bad_usage "impair: give --loss PCT (--burst MS, --burst-packets N), --ge P,R, --delay MS and/or --rate KBIT"
  local bursty=0
  [ -z "$burst$burst_packets$ge" ] || bursty=1
  [ $bursty -eq 1 ] || [ -z "$seed" ] || bad_usage "impair: --seed N goes with --burst, --burst-packets or --ge"
  local ns
  ns=$(ns_of "$host")
  # --from SRC: only the packets from SRC's address (a pair of hosts); tags end in "_" so that
  # one pair's rules are told from another's (agent1_ is not agent10_).
  local pair="all_" src=() what="incoming packets" stage=$host
  if [ -n "$from" ]; then
    require_host "$from"
    [ "$from" != "$host" ] || bad_usage "impair: --from must be another host than $host"
    [ -z "$rate" ] || bad_usage "impair: --rate is per host (the switch's port to it), not with --from"
    pair="${from}_"
    src=(-s "$(host_ip "$from")")
    what="packets from $from"
    stage="${host}_from_$from"
  fi
  local ge_opts="" gconf restage=0 events=()
  gconf="$(state)/loss_$stage.conf"
  if [ $bursty -eq 1 ]; then
    ge_opts=$(ge_options "$loss" "$burst" "$burst_packets" "$ge" "$seed")
    # shellcheck disable=SC2086  # the options' words, split on purpose
    check_ge $ge_opts
  fi
  if [ -n "$delay" ]; then
    is_number "$delay" || bad_usage "impair: --delay must be a number of ms ≥ 0, got '$delay'"
    is_number "$jitter" || bad_usage "impair: --jitter must be a number of ms ≥ 0, got '$jitter'"
  fi
  if [ $bursty -eq 1 ]; then
    # The Gilbert–Elliott model replaces the random loss rule of this host (or pair).
    remove_rules "$ns" "$RULE_TAG-loss-$pair"
    local s=${seed:-$(($(stage_queue "$host" "$from") + 1))} desc
    if [ -n "$ge" ]; then
      local f=() g
      IFS=, read -ra f <<<"$ge"
      g="p ${f[0]}%, r ${f[1]}%, loss in the bad state ${f[2]:-100}%, in the good state ${f[3]:-0}%"
      desc="loss Gilbert–Elliott $g (seed $s) of $what"
    elif [ -n "$burst" ]; then
      desc="loss ${loss}% in bursts of $burst ms (Gilbert–Elliott, seed $s) of $what"
    else
      desc="loss ${loss}% in bursts of $burst_packets packets (Gilbert–Elliott, seed $s) of $what"
    fi
    printf '%s\n%s\n' "$ge_opts --seed $s" "$desc" >"$gconf"
    restage=1
    events+=("impair: $host $desc")
  elif [ -n "$loss" ]; then
    { is_number "$loss" && awk -v p="$loss" 'BEGIN { exit !(p <= 100) }'; } ||
      bad_usage "impair: --loss must be a percentage in 0..100, got '$loss'"
    # Replace an earlier loss of this host (or pair), random or bursty; first in the chain,
    # before a delay stage.
    remove_rules "$ns" "$RULE_TAG-loss-$pair"
    if [ -f "$gconf" ]; then
      rm -f "$gconf"
      restage=1
    fi
    if awk -v p="$loss" 'BEGIN { exit !(p > 0) }'; then
      in_ns "$ns" iptables -I INPUT 1 -i eth0 "${src[@]+"${src[@]}"}" -m comment --comment "$RULE_TAG-loss-$pair" \
        -m statistic --mode random --probability "$(awk -v p="$loss" 'BEGIN { printf "%.6f", p / 100 }')" -j DROP
    fi
    events+=("impair: $host loss ${loss}% of $what")
  fi
  if [ -n "$delay" ]; then
    local on=1 via=netlab_delay dconf
    dconf="$(state)/delay_$stage.conf"
    awk -v d="$delay" -v j="$jitter" 'BEGIN { exit !(d > 0 || j > 0) }' || on=0
    if [ -z "$from" ] && have_netem; then
      # netem where the kernel has it (on the switch's port towards HOST).
      if [ $on -eq 1 ]; then set_shape "$host" 1 "$delay"; set_shape "$host" 2 "$jitter"; else set_shape "$host" 1 -; fi
      shape_port "$host"
      on=0 via=netem
    fi
    if [ $on -eq 1 ]; then echo "$delay $jitter" >"$dconf"; else rm -f "$dconf"; fi
    restage=1
    events+=("impair: $host delay ${delay} ms ± ${jitter} ms on $what ($via)")
  fi
  [ $restage -eq 0 ] || run_stage "$host" "$from"
  local e
  for e in "${events[@]+"${events[@]}"}"; do log_event "$e"; done
  if [ -n "$rate" ]; then
    is_count "$rate" || bad_usage "impair: --rate must be a whole number of kbit/s ≥ 0, got '$rate'"
    # A token bucket on the switch's port towards HOST (what reaches the host): packets beyond
    # the rate wait up to 200 ms in its queue, then are dropped. 0 removes the cap.
    if [ "$rate" -gt 0 ]; then set_shape "$host" 3 "$rate"; else set_shape "$host" 3 -; fi
    shape_port "$host"
    if [ "$rate" -gt 0 ]; then
      log_event "impair: $host bandwidth ${rate} kbit/s on incoming packets ($(have_netem && echo netem || echo "tbf, 200 ms queue"))"
    else
      log_event "impair: $host bandwidth cap removed"
    fi
  fi
}

# --- The distance-driven radio (docs/NETWORK.md "Distance-driven loss"): each vehicle host's
# link to the RSU's host, both ways, is a pair stage whose loss model is the vehicle's radio at
# its distance to the RSU. The vehicle's agent tells where it is through its position file
# (vehicle_agent --position-file $(state)/positions/HOST), outside the network.
position_file() { echo "$(state)/positions/$1"; }

cmd_radio() {
  local scenario="" rsu=monitor vehicles="" off=0 if_any=0 traces motorway="" rsu_name="" platoon=""
  traces=$(state)
  while [ $# -gt 0 ]; do
    case $1 in
      --scenario) need "$@"; scenario=$2; shift 2 ;;
      --motorway) need "$@"; motorway=$2; shift 2 ;;
      --rsu-name) need "$@"; rsu_name=$2; shift 2 ;;
      --platoon) need "$@"; platoon=$2; shift 2 ;;
      --traces) need "$@"; traces=$2; shift 2 ;;
      --if-any) if_any=1; shift ;;
      --rsu) need "$@"; rsu=$2; shift 2 ;;
      --vehicles) need "$@"; vehicles=$2; shift 2 ;;
      --off) off=1; shift ;;
      *) bad_usage "radio: unknown option '$1' (--scenario FILE [--if-any] | --motorway FILE --rsu-name RSU --platoon P, --rsu HOST, --vehicles HOST,HOST,..., --traces DIR, --off)" ;;
    esac
  done
  lab_exists || die "no lab '$name' (deploy/netlab.sh up --name $name)"
  require_host "$rsu"
  local hosts=() h
  if [ -n "$vehicles" ]; then
    IFS=, read -ra hosts <<<"$vehicles"
    for h in "${hosts[@]}"; do require_host "$h"; [ "$h" != "$rsu" ] || bad_usage "radio: the RSU's host $rsu is not a vehicle"; done
  else
    # agent0, agent1, ... as `up --agents N` names them: vehicle i on agent<i>.
    local i=0
    while [ -n "$(host_ip "agent$i")" ]; do hosts+=("agent$i"); i=$((i + 1)); done
    [ ${#hosts[@]} -gt 0 ] || bad_usage "radio: lab '$name' has no host agent0: give --vehicles HOST,HOST,... (vehicle 0 first)"
  fi
  if [ $off -eq 1 ]; then
    { [ -z "$scenario" ] && [ -z "$motorway" ]; } || bad_usage "radio: --off takes no --scenario or --motorway"
    for h in "${hosts[@]}"; do
      rm -f "$(state)/loss_${rsu}_from_$h.conf" "$(state)/loss_${h}_from_$rsu.conf"
      run_stage "$rsu" "$h"
      run_stage "$h" "$rsu"
    done
    log_event "radio: off between $rsu and ${hosts[*]}"
    return 0
  fi
  local desc model=()
  if [ -n "$motorway" ]; then
    [ -z "$scenario" ] || bad_usage "radio: --scenario FILE or --motorway FILE, not both"
    { [ -n "$rsu_name" ] && [ -n "$platoon" ]; } || bad_usage "radio: --motorway FILE needs --rsu-name RSU and --platoon P"
    [ -f "$motorway" ] || bad_usage "radio: no motorway file $motorway"
    motorway=$(realpath "$motorway")
    # The stage's own check of the file, the RSU and the platoon (FILE:LINE: key: problem).
    desc=$("$(delay_bin)" --check --loss-model radio --motorway "$motorway" --rsu "$rsu_name" \
      --platoon "$platoon" --vehicle $((${#hosts[@]} - 1)) --position-file /dev/null 2>&1) ||
      bad_usage "radio: ${desc#netlab_delay: }"
    desc=${desc#*ms, }
    desc=${desc% (shadowing seed*}
    desc=${desc%, platoon *}
    model=(--loss-model radio --motorway "$motorway" --rsu "$rsu_name" --platoon "$platoon")
  else
    [ -z "$rsu_name$platoon" ] || bad_usage "radio: --rsu-name and --platoon go with --motorway"
    [ -n "$scenario" ] || bad_usage "radio: give --scenario FILE (its radio section: preset, RSU, range) or --motorway FILE"
    [ -f "$scenario" ] || bad_usage "radio: no scenario file $scenario"
    scenario=$(realpath "$scenario")
    desc=$("$(delay_bin)" --radio-of "$scenario" 2>&1) || bad_usage "radio: ${desc#netlab_delay: }"
    if [ "$desc" = none ]; then
      [ $if_any -eq 1 ] && return 0
      bad_usage "radio: $scenario has no radio section (docs/FORMATS.md)"
    fi
    model=(--loss-model radio --radio-scenario "$scenario")
  fi
  mkdir -p "$(state)/positions"
  mkdir -p "$traces" || bad_usage "radio: cannot make the traces' folder $traces"
  traces=$(realpath "$traces")
  local i=0 pos stage vehicle=()
  for h in "${hosts[@]}"; do
    pos=$(position_file "$h")
    [ -z "$motorway" ] || vehicle=(--vehicle "$i")
    for stage in "${rsu}_from_$h" "${h}_from_$rsu"; do
      printf '%s\n%s\n' "${model[*]} ${vehicle[*]+"${vehicle[*]}"} --position-file $pos --trace $traces/radio_$stage.tsv" \
        "$desc, vehicle $i" >"$(state)/loss_$stage.conf"
    done
    run_stage "$rsu" "$h"
    run_stage "$h" "$rsu"
    log_event "radio: vehicle $i on $h <-> $rsu: $desc; position file $pos"
    i=$((i + 1))
  done
}

# --- A shared medium (docs/NETWORK.md "A shared medium"): every frame a host sends into the
# switch, unicast or multicast, first waits in one token bucket of the switch's (an IFB device
# that every port's ingress is redirected to), so the hosts share one channel's airtime as
# radios on one channel do: RATE kbit/s, each frame costing its length plus OVERHEAD bytes
# (tc's size table), queued up to 200 ms, dropped beyond. The presets (a channel's rate and
# per-frame cost) are netlab_medium's (deploy/tools/medium_airtime.hpp).
MEDIUM_DEV=ifb0

# medium_stats: "SENT_PACKETS SENT_BYTES DROPPED OVERLIMITS" of the medium's queue (empty without one).
medium_stats() {
  in_ns "$(switch_ns)" tc -s qdisc show dev "$MEDIUM_DEV" 2>/dev/null |
    awk '/Sent/ { for (i = 1; i <= NF; ++i) { if ($i == "Sent") b = $(i + 1); if ($i == "pkt") p = $(i - 1)
      if ($i == "(dropped") d = $(i + 1); if ($i == "overlimits") o = $(i + 1) } }
      END { if (p != "") { sub(/,/, "", d); print p, b, d, o } }'
}

remove_medium() {
  [ -f "$(state)/medium" ] || return 0
  local stats port
  stats=$(medium_stats)
  while read -r _ _ _ port; do
    in_ns "$(switch_ns)" tc qdisc del dev "$port" ingress 2>/dev/null || true
  done <"$(state)/hosts"
  in_ns "$(switch_ns)" ip link del "$MEDIUM_DEV" 2>/dev/null || true
  rm -f "$(state)/medium"
  # shellcheck disable=SC2086  # the four figures
  set -- $stats
  [ -z "${1:-}" ] || log_event "medium: off after $1 frames ($2 bytes) carried, $3 dropped"
  return 0
}

cmd_medium() {
  local rate="" overhead=0 preset="" off=0
  while [ $# -gt 0 ]; do
    case $1 in
      --rate) need "$@"; rate=$2; shift 2 ;;
      --overhead) need "$@"; overhead=$2; shift 2 ;;
      --preset) need "$@"; preset=$2; shift 2 ;;
      --off) off=1; shift ;;
      *) bad_usage "medium: unknown option '$1' (--preset 802.15.4|802.11p, --rate KBIT [--overhead BYTES], --off)" ;;
    esac
  done
  lab_exists || die "no lab '$name' (deploy/netlab.sh up --name $name)"
  if [ $off -eq 1 ]; then
    [ -z "$rate$preset" ] || bad_usage "medium: --off takes no rate"
    remove_medium
    return 0
  fi
  if [ -n "$preset" ]; then
    [ -z "$rate" ] || bad_usage "medium: --preset or --rate, not both"
    local p
    p=$("$(stage_bin netlab_medium)" preset "$preset" 2>&1) || bad_usage "medium: ${p#netlab_medium: }"
    read -r rate overhead <<<"$p"
  fi
  [ -n "$rate" ] || bad_usage "medium: give --preset NAME or --rate KBIT"
  { is_count "$rate" && [ "$rate" -ge 8 ] && [ "$rate" -le 10000000 ]; } ||
    bad_usage "medium: --rate must be a whole number of kbit/s in 8..10000000, got '$rate'"
  { is_count "$overhead" && [ "$overhead" -le 10000 ]; } ||
    bad_usage "medium: --overhead must be a whole number of bytes in 0..10000, got '$overhead'"
  remove_medium
  local sw burst port
  sw=$(switch_ns)
  # The bucket: at least two full frames, else 10 ms of the rate.
  burst=$((rate * 10 / 8))
  [ "$burst" -ge 3200 ] || burst=3200
  in_ns "$sw" ip link add "$MEDIUM_DEV" type ifb || die "medium: cannot make an IFB device (is ifb in this kernel?)"
  in_ns "$sw" ip link set "$MEDIUM_DEV" up
  # tc refuses a size table of overhead 0: none then.
  local stab=()
  [ "$overhead" -eq 0 ] || stab=(stab overhead "$overhead")
  in_ns "$sw" tc qdisc add dev "$MEDIUM_DEV" root "${stab[@]+"${stab[@]}"}" tbf rate "${rate}kbit" \
    burst "$burst" latency 200ms || die "medium: tc tbf (with its size table) failed on $MEDIUM_DEV"
  while read -r _ _ _ port; do
    in_ns "$sw" tc qdisc add dev "$port" handle ffff: ingress
    in_ns "$sw" tc filter add dev "$port" parent ffff: protocol all u32 match u32 0 0 \
      action mirred egress redirect dev "$MEDIUM_DEV" ||
      die "medium: cannot redirect $port to $MEDIUM_DEV (tc's u32 and mirred)"
  done <"$(state)/hosts"
  echo "$rate $overhead ${preset:--}" >"$(state)/medium"
  log_event "medium: every host shares ${rate} kbit/s${preset:+ ($preset)}, ${overhead} bytes of airtime per frame beside its length, 200 ms queue"
}

cmd_cut() {
  require_host "$1"
  in_ns "$(ns_of "$1")" ip link set eth0 down
  log_event "cut: $1's link down"
}

# remove_rules NS TAG: deletes the iptables rules of NS whose comment starts with TAG.
remove_rules() {
  local ns=$1 tag=$2 rule
  while read -r rule; do
    [ -n "$rule" ] || continue
    # shellcheck disable=SC2086
    in_ns "$ns" iptables ${rule/-A/-D} 2>/dev/null || true
  done < <(in_ns "$ns" iptables -S 2>/dev/null | grep -F -- "--comment $tag" || true)
}

heal_host() {
  local host=$1 ns f
  ns=$(ns_of "$host")
  stop_delay "$host"
  for f in "$(state)/delay_${host}_from_"*.pid; do
    [ -f "$f" ] || continue
    f=${f##*/delay_}
    stop_delay "${f%.pid}"
  done
  # The channel stages' settings (delay, Gilbert–Elliott loss) of HOST and of its pairs.
  rm -f "$(state)/delay_$host.conf" "$(state)/loss_$host.conf" "$(state)/delay_${host}_from_"*.conf \
    "$(state)/loss_${host}_from_"*.conf
  rm -f "$(state)/shape_$host"
  shape_port "$host"
  in_ns "$ns" ip link set eth0 up
  # A link down takes its routes with it.
  [ -f "$(state)/site" ] && in_ns "$ns" ip route replace default dev eth0
  in_ns "$ns" ip route replace 224.0.0.0/4 dev eth0
  remove_rules "$ns" "$RULE_TAG"
  heal_clock "$host"
}

# remove_partitions_with HOST: the partition rules of the other hosts that drop HOST's traffic.
remove_partitions_with() {
  local ip h ns rule
  ip=$(host_ip "$1")
  while read -r h _ ns _; do
    [ "$h" = "$1" ] && continue
    while read -r rule; do
      [ -n "$rule" ] || continue
      # shellcheck disable=SC2086  # the rule's words are iptables' arguments, split on purpose
      in_ns "$ns" iptables ${rule/-A/-D} 2>/dev/null || true
    done < <(in_ns "$ns" iptables -S 2>/dev/null | grep -- "-s $ip/32" | grep -- "--comment $RULE_TAG-part" || true)
  done <"$(state)/hosts"
}

cmd_heal() {
  if [ $# -gt 0 ]; then
    require_host "$1"
    heal_host "$1"
    remove_partitions_with "$1"
    log_event "heal: $1 (link up, its impairments and partitions removed, its clock 0)"
  else
    lab_exists || die "no lab '$name'"
    local h
    while read -r h _; do heal_host "$h"; done <"$(state)/hosts"
    log_event "heal: every host (links up, impairments removed, clocks 0)"
  fi
}

cmd_partition() {
  require_host "$1"
  require_host "$2"
  local a b
  a=$(host_ip "$1")
  b=$(host_ip "$2")
  in_ns "$(ns_of "$1")" iptables -I INPUT 1 -i eth0 -s "$b" -m comment --comment "$RULE_TAG-part" -j DROP
  in_ns "$(ns_of "$2")" iptables -I INPUT 1 -i eth0 -s "$a" -m comment --comment "$RULE_TAG-part" -j DROP
  log_event "partition: $1 and $2 cannot reach each other"
}

# --- Clock faults (docs/NETWORK.md, "Clock faults in the lab"). The hosts share the kernel's
# clock, so a host's wall clock is shifted per process: libfaketime preloaded into each process
# `exec HOST` starts once HOST has a clock, reading the host's offset file (libfaketime's
# FAKETIME_TIMESTAMP_FILE, "+S.NNNNNNNNN") again whenever the real clock's second changes
# (FAKETIME_CACHE_DURATION=0; re-read on every call, FAKETIME_NO_CACHE=1, stalled a paper C
# agent's DDS threads by 150 ms), so that a change of the file reaches the running processes
# within a second. The monotonic clock is left alone
# (FAKETIME_DONT_FAKE_MONOTONIC=1: faked, it hung the agents' timed waits); no speed factor
# (it made sleeps fail): a drift is the file rewritten every 100 ms by the host's clock stage
# (netlab_clock stage, in the host's namespace, so that down and gc end it with the host).
FAKETIME_LIB=${FDI_FAKETIME_LIB:-/usr/lib/$(uname -m)-linux-gnu/faketime/libfaketimeMT.so.1}
# clock_state HOST: "OFFSET_MS DRIFT_PPM STEP_MS STEP_AT_S SINCE_UNIX_NS" while HOST has a clock
# (STEP_AT_S -1: no step).
clock_state() { echo "$(state)/clock_$1"; }
clock_file() { echo "$(state)/clock_$1.faketime"; }

clock_bin() { stage_bin netlab_clock; }

# stop_clock HOST: ends HOST's clock stage, if it has one.
stop_clock() {
  local f p _i
  f="$(state)/clock_$1.pid"
  [ -f "$f" ] || return 0
  p=$(cat "$f")
  kill -TERM "$p" 2>/dev/null || true
  for _i in $(seq 20); do kill -0 "$p" 2>/dev/null || break; sleep 0.05; done
  kill -KILL "$p" 2>/dev/null || true
  rm -f "$f"
}

# is_signed_number X: a decimal number with an optional sign (-300, +0.5, 12).
is_signed_number() { is_number "${1#[+-]}"; }
# within X LIMIT: |X| ≤ LIMIT.
within() { awk -v x="$1" -v m="$2" 'BEGIN { x += 0; exit !(x <= m && -x <= m) }'; }
# signed X: X with its sign (+300, -0.5) for the event log.
signed() { case $1 in [+-]*) echo "$1" ;; *) echo "+$1" ;; esac; }

# check_clock OFFSET DRIFT STEP AT: bad usage unless each is a number in its range (STEP and AT
# empty: no step).
check_clock() {
  local offset=$1 drift=$2 step=$3 at=$4
  { is_signed_number "$offset" && within "$offset" 86400000; } ||
    bad_usage "clock: --offset must be a number of ms within ±86400000 (1 day), got '$offset'"
  { is_signed_number "$drift" && within "$drift" 10000; } ||
    bad_usage "clock: --drift must be a number of ppm within ±10000, got '$drift'"
  [ -n "$step" ] || [ -z "$at" ] || bad_usage "clock: --at S needs --step MS"
  [ -z "$step" ] || [ -n "$at" ] || bad_usage "clock: --step MS needs --at S (seconds from now)"
  if [ -n "$step" ]; then
    { is_signed_number "$step" && within "$step" 86400000; } ||
      bad_usage "clock: --step must be a number of ms within ±86400000 (1 day), got '$step'"
    { is_number "$at" && within "$at" 86400; } ||
      bad_usage "clock: --at must be a number of seconds in 0..86400 (1 day), got '$at'"
  fi
  return 0
}

# set_clock HOST OFFSET DRIFT STEP AT: HOST's clock from now (checked already; STEP and AT
# empty: no step), replacing its earlier one.
set_clock() {
  local host=$1 offset=$2 drift=$3 step=$4 at=$5 bin since args
  [ -f "$FAKETIME_LIB" ] || die "needs libfaketime's $FAKETIME_LIB (deploy/setup.sh installs the package faketime)"
  bin=$(clock_bin)
  stop_clock "$host"
  since=$(date +%s%N)
  args=(--file "$(clock_file "$host")" --offset-ms "$offset" --since-unix-ns "$since")
  # The file first (what the processes read from now on), then the stage if it changes.
  "$bin" stage "${args[@]}" || die "cannot write $(clock_file "$host")"
  local what
  what="clock: $host offset $(signed "$offset") ms"
  args+=(--drift-ppm "$drift" --events "$(state)/events.log" --host "$host")
  [ -n "$step" ] && args+=(--step-ms "$step" --step-at-s "$at")
  awk -v d="$drift" 'BEGIN { exit !(d != 0) }' && what+=", drift $(signed "$drift") ppm"
  [ -n "$step" ] && what+=", step $(signed "$step") ms at $at s"
  if [ -n "$step" ] || awk -v d="$drift" 'BEGIN { exit !(d != 0) }'; then
    local log
    log="$(state)/clock_$host.log"
    # Not through in_ns (see the delay stage): $! is the stage itself.
    ip netns exec "$(ns_of "$host")" setsid "$bin" stage "${args[@]}" >"$log" 2>&1 </dev/null &
    echo $! >"$(state)/clock_$host.pid"
  fi
  echo "$offset $drift ${step:-0} ${at:--1} $since" >"$(clock_state "$host")"
  log_event "$what"
}

cmd_clock() {
  local host=$1
  shift
  local offset="" drift=0 step="" at=""
  while [ $# -gt 0 ]; do
    case $1 in
      --offset) need "$@"; offset=$2; shift 2 ;;
      --drift) need "$@"; drift=$2; shift 2 ;;
      --step) need "$@"; step=$2; shift 2 ;;
      --at) need "$@"; at=$2; shift 2 ;;
      *) bad_usage "clock: unknown option '$1' (--offset MS, --drift PPM, --step MS --at S)" ;;
    esac
  done
  [ -n "$offset" ] || bad_usage "clock: give --offset MS (0 for none)"
  check_clock "$offset" "$drift" "$step" "$at"
  lab_exists || die "no lab '$name' (deploy/netlab.sh up --name $name)"
  [ -n "$(host_ip "$host")" ] ||
    bad_usage "clock: lab '$name' has no host '$host' (hosts: $(awk '{printf "%s ", $1}' "$(state)/hosts"))"
  set_clock "$host" "$offset" "$drift" "$step" "$at"
}

# heal_clock HOST: HOST's clock back to 0: the stage ended, the file at +0 for the processes
# still running under libfaketime, and new ones started without it.
heal_clock() {
  local host=$1
  [ -f "$(clock_state "$host")" ] || return 0
  stop_clock "$host"
  "$(clock_bin)" stage --file "$(clock_file "$host")" --offset-ms 0 --since-unix-ns "$(date +%s%N)" ||
    die "cannot write $(clock_file "$host")"
  rm -f "$(clock_state "$host")"
  log_event "clock: $host back to 0 (heal)"
}

# clock_status HOST: "clock real", or HOST's setting and its offset now.
clock_status() {
  local f offset drift step at since
  f=$(clock_state "$1")
  [ -f "$f" ] || { echo "clock real"; return; }
  read -r offset drift step at since <"$f"
  awk -v o="$offset" -v d="$drift" -v s="$step" -v a="$at" -v t0="$since" -v now="$(date +%s%N)" 'BEGIN {
    e = (now - t0) / 1e9; cur = o + d * 1e-3 * e; if (a >= 0 && e >= a) cur += s
    printf "clock %+g ms", o; if (d != 0) printf " drift %+g ppm", d
    if (a >= 0) printf " step %+g ms at %g s%s", s, a, (e >= a ? " (done)" : "")
    printf " (now %+.3f ms)", cur }'
}

# clock_env HOST: the environment of a process of HOST under its clock (nothing without one).
clock_env() {
  [ -f "$(clock_state "$1")" ] || return 0
  # FAKETIME set would win over the file: unset.
  printf '%s\n' env -u FAKETIME "LD_PRELOAD=${LD_PRELOAD:+$LD_PRELOAD:}$FAKETIME_LIB" \
    "FAKETIME_TIMESTAMP_FILE=$(clock_file "$1")" FAKETIME_CACHE_DURATION=0 FAKETIME_DONT_FAKE_MONOTONIC=1
}

cmd_exec() {
  local host=$1
  shift
  require_host "$host"
  [ $# -gt 0 ] || bad_usage "exec: give a command"
  local prefix=()
  mapfile -t prefix < <(clock_env "$host")
  exec ip netns exec "$(ns_of "$host")" "${prefix[@]+"${prefix[@]}"}" "$@"
}

[ $# -gt 0 ] || { usage >&2; exit 2; }
verb=$1
shift
# campaign: its own options (deploy/lib/campaign.sh), its own lab.
[ "$verb" = campaign ] && exec "$(dirname "$0")/lib/campaign.sh" "$@"
args=()
while [ $# -gt 0 ]; do
  # exec HOST CMD...: the command's own arguments are not the tool's.
  if [ "$verb" = exec ] && [ ${#args[@]} -ge 1 ]; then
    args+=("$@")
    break
  fi
  case $1 in
    --name) name=$2; shift 2 ;;
    --agents) agents=$2; shift 2 ;;
    --hosts) [ "$verb" = up ] || bad_usage "--hosts is up's"; host_list=$2; shift 2 ;;
    --site) site=$2; shift 2 ;;
    --drop-multicast) drop_multicast=1; shift ;;
    --owner) owner=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) args+=("$1"); shift ;;
  esac
done
[[ $name =~ ^[a-z][a-z0-9]{0,9}$ ]] || bad_usage "--name must be 1-10 lowercase letters/digits, starting with a letter (got '$name')"
set -- "${args[@]+"${args[@]}"}"
case $verb in
  up) [ $# -eq 0 ] || bad_usage "up: unexpected '$*'"; cmd_up ;;
  down) cmd_down ;;
  status) cmd_status ;;
  hosts) lab_exists || die "no lab '$name'"; awk '{print $1, $2}' "$(state)/hosts" ;;
  exec) [ $# -ge 1 ] || bad_usage "exec HOST CMD..."; cmd_exec "$@" ;;
  impair) [ $# -ge 1 ] || bad_usage "impair HOST [--from SRC] [--loss PCT [--burst MS | --burst-packets N] | --ge P,R[,BADLOSS[,GOODLOSS]]] [--seed N] [--delay MS [--jitter MS]] [--rate KBIT]"; require_tools; cmd_impair "$@" ;;
  cut) [ $# -eq 1 ] || bad_usage "cut HOST"; cmd_cut "$1" ;;
  radio) require_tools; cmd_radio "$@" ;;
  medium) require_tools; cmd_medium "$@" ;;
  heal) cmd_heal "$@" ;;
  partition) [ $# -eq 2 ] || bad_usage "partition HOST_A HOST_B"; cmd_partition "$1" "$2" ;;
  clock) [ $# -ge 1 ] || bad_usage "clock HOST --offset MS [--drift PPM] [--step MS --at S]"; require_tools; cmd_clock "$@" ;;
  gc) mkdir -p "$STATE_ROOT"; gc_labs ;;
  -h|--help|help) usage ;;
  *) bad_usage "unknown verb '$verb'" ;;
esac
