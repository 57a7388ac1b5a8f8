#!/usr/bin/env bash
# A motorway of roadside units on this machine (docs/MOTORWAY.md): builds what is needed, then
# launches over Fast DDS one rsu_monitor per RSU of the motorway file, one vehicle_agent per
# vehicle of each of its platoons, and one host_console, and shows the alarms as the console
# prints them. Each RSU publishes a platoon's alarms and status only while it is the one
# responsible for it, and hands the platoon over to the next with its state. On this machine the
# radio's range is emulated by each monitor (a vehicle's pieces are used only while it is within
# the RSU's range). Ctrl-C (or SIGTERM) stops every process it started.
#
#   deploy/launch_motorway.sh FILE [--lab] [--time-scale X] [--db FILE] [--http-port P | --no-web]
#                             [--domain N] [--profile NAME] [--logs DIR] [--build-dir DIR] [--no-build]
#                             [--keep-console]
#
# --lab (root): every process on an emulated host of its own (deploy/netlab.sh up --hosts): the
# console on host console, each RSU's monitor on the RSU's host, vehicle i of platoon P on host
# pPvI; between every RSU's host and every vehicle's the motorway channel (netlab.sh radio
# --motorway: the file's preset, a tenth of the frames lost at the RSU's range_m, more beyond,
# at the vehicle's road position), so the radio — not the monitor — decides which RSU hears
# which vehicle; the RSUs and the console talk unimpaired (a wired backhaul). The profile
# udp_roaming (UDP only, a participant dropped after 5 min of silence:
# deploy/profiles/fdi_profiles.xml) and BEST_EFFORT samples (--qos-variant best_effort: 802.11p
# broadcasts are not repeated; with RELIABLE samples DDS's repairs let an RSU receive a platoon
# as well far beyond its range as within it, and take it there too early); the web console
# forwarded to 127.0.0.1:P here (a fixed --http-port); the radio's traces in LOGS/radio_*.tsv;
# the lab removed when the run ends.
#
# FILE: a motorway file (deploy/motorways/*.yaml, checked by build/bin/fdi_motorway check); its
# platoons run their scenarios with the motorway's faults instead of their own, for the
# motorway's duration (fdi_motorway scenarios writes them to LOGS/scenarios/). Defaults:
# time-scale 1, db out/alarms.sqlite, web console on port 8080 of the loopback, domain 0, the
# Fast DDS profile default (launch_platoon.sh --help lists the others), logs in
# out/launch/motorway/. The handovers are in the history (event "handover"):
#   build/bin/host_console history --db FILE --json
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
motorway=""
time_scale=1
db=$root/out/alarms.sqlite
web_args=(--http-port 8080)
domain=0
profile=default
logs=""
build=$root/build
no_build=0
keep_console=0
lab=""
# shellcheck source=lib/script.sh
. "$root/deploy/lib/script.sh"
SCRIPT_NAME=launch_motorway
while [ $# -gt 0 ]; do
  case $1 in
    --time-scale) need "$@"; time_scale=$2; shift 2 ;;
    --db) db=$2; shift 2 ;;
    --http-port) web_args=(--http-port "$2"); shift 2 ;;
    --no-web) web_args=(--no-web); shift ;;
    --domain) domain=$2; shift 2 ;;
    --profile) profile=$2; shift 2 ;;
    --logs) logs=$2; shift 2 ;;
    --build-dir) build=$2; shift 2 ;;
    --no-build) no_build=1; shift ;;
    --keep-console) keep_console=1; shift ;;
    --lab) lab=mw$(($$ % 1000000)); shift ;;
    --motorway) motorway=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    -*) bad_usage "unknown option $1" ;;
    *) [ -z "$motorway" ] || bad_usage "one motorway file, got $motorway and $1"; motorway=$1; shift ;;
  esac
done
[ -n "$motorway" ] || bad_usage "give a motorway file (deploy/motorways/*.yaml)"
{ is_number "$time_scale" && [ "$time_scale" != 0 ]; } || bad_usage "--time-scale takes a number > 0, got '$time_scale'"
is_count_in "$domain" 0 232 || bad_usage "--domain takes 0..232, got '$domain'"
[ -f "$motorway" ] || bad_usage "no motorway file $motorway"
if [ -n "$lab" ]; then
  [ "$(id -u)" -eq 0 ] || { echo "launch_motorway: --lab needs root (network namespaces)" >&2; exit 2; }
  [ "${web_args[0]}" = --no-web ] || [ "${web_args[1]}" != 0 ] ||
    bad_usage "--lab forwards a fixed web port: give --http-port P (not 0)"
  case $profile in
    default) profile=udp_roaming ;;
    udp_only|udp_roaming) ;;
    *) bad_usage "--lab runs a UDP-only profile, udp_roaming (default) or udp_only (shared memory would bypass the emulated radio), not $profile" ;;
  esac
fi
motorway=$(cd "$(dirname "$motorway")" && pwd)/$(basename "$motorway")
[ -n "$logs" ] || logs=$root/out/launch/motorway
bin=$build/bin
if [ $no_build -eq 0 ]; then
  [ -x "$root/deploy/setup.sh" ] && "$root/deploy/setup.sh"
  if [ ! -f "$build/build.ninja" ]; then
    echo "launch_motorway: configuring $build"
    cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  fi
  echo "launch_motorway: building the services in $build (minutes the first time)"
  cmake --build "$build" -j"$(nproc)" --target vehicle_agent rsu_monitor host_console fdi_motorway
fi
for p in vehicle_agent rsu_monitor host_console fdi_motorway; do
  [ -x "$bin/$p" ] || { echo "launch_motorway: no $bin/$p (build it, or drop --no-build)" >&2; exit 1; }
done
mkdir -p "$logs" "$(dirname "$db")"
# A bad file stops here, with its FILE:LINE: key: problem (exit 2).
layout=$("$bin/fdi_motorway" scenarios "$motorway" --out "$logs/scenarios") || exit $?
platoons=() rsus=()
declare -A vehicles scenario_of host_of
while read -r kind a b c; do
  case $kind in
    platoon) platoons+=("$a"); vehicles[$a]=$b; scenario_of[$a]=$c ;;
    rsu) rsus+=("$a"); host_of[$a]=$b ;;
  esac
done <<<"$layout"
# vehicle_host P I: the lab host of vehicle I of platoon P.
vehicle_host() { echo "p$1v$2"; }
lab_hosts=(console)
if [ -n "$lab" ]; then
  declare -A rsu_on
  for r in "${rsus[@]}"; do
    h=${host_of[$r]}
    [ -z "${rsu_on[$h]:-}" ] || bad_usage "RSUs ${rsu_on[$h]} and $r share the host $h: in the lab each RSU needs a host of its own"
    if [ "$h" = console ] || [[ $h =~ ^p[0-9]+v[0-9]+$ ]]; then
      bad_usage "RSU $r's host '$h' is a name the lab gives the console or a vehicle"
    fi
    rsu_on[$h]=$r
    lab_hosts+=("$h")
  done
  for p in "${platoons[@]}"; do
    for ((i = 0; i < ${vehicles[$p]}; ++i)); do lab_hosts+=("$(vehicle_host "$p" "$i")"); done
  done
  [ ${#lab_hosts[@]} -le 90 ] || bad_usage "--lab takes up to 90 hosts; this motorway needs ${#lab_hosts[@]}"
fi
"$bin/fdi_motorway" plan "$motorway" | sed 's/^/launch_motorway: plan: /'

# shellcheck source=lib/processes.sh
. "$root/deploy/lib/processes.sh"
# shellcheck source=lib/supervise.sh
. "$root/deploy/lib/supervise.sh"
export SUPERVISE_LOG=$logs/restarts.log SUPERVISE_PID_DIR=$logs
: >"$SUPERVISE_LOG"
dds=(--domain "$domain" --profile "$profile")
pids=()
stop_all() {
  trap - INT TERM EXIT
  stop_launched "$logs" "$domain" "${pids[@]+"${pids[@]}"}"
  [ -z "$lab" ] || "$root/deploy/netlab.sh" down --name "$lab" >/dev/null 2>&1 || true
  return 0
}
trap 'echo; echo "launch_motorway: stopping"; stop_all; exit 130' INT TERM
trap stop_all EXIT

monitor_radio=()
if [ -n "$lab" ]; then
  "$root/deploy/netlab.sh" up --name "$lab" --hosts "$(IFS=,; echo "${lab_hosts[*]}")" --owner $$ |
    sed 's/^netlab: [^ ]* /launch_motorway: /'
  rm -f "$logs"/radio_*.tsv  # an earlier run's traces
  for p in "${platoons[@]}"; do
    hosts=()
    for ((i = 0; i < ${vehicles[$p]}; ++i)); do hosts+=("$(vehicle_host "$p" "$i")"); done
    for r in "${rsus[@]}"; do
      "$root/deploy/netlab.sh" radio --name "$lab" --motorway "$motorway" --rsu-name "$r" --platoon "$p" \
        --rsu "${host_of[$r]}" --vehicles "$(IFS=,; echo "${hosts[*]}")" --traces "$logs" >/dev/null
    done
  done
  echo "launch_motorway: lab $lab: ${#lab_hosts[@]} hosts; the motorway channel between each RSU's host and each vehicle's"
  monitor_radio=(--lab-radio)
  # What an RSU receives is what the radio carried: no DDS repairs of the samples.
  dds+=(--qos-variant best_effort)
fi

echo "launch_motorway: $(basename "$motorway"): ${#rsus[@]} RSUs (${rsus[*]}), ${#platoons[@]}" \
  "platoons, time-scale $time_scale, domain $domain, profile $profile${lab:+, lab $lab}; logs in $logs, history in $db"
(supervise host_console on console "$bin/host_console" --db "$db" "${web_args[@]}" --motorway "$motorway" "${dds[@]}") &
console=$!
pids+=("$console")
if [ -n "$lab" ] && [ "${web_args[0]}" = --http-port ]; then
  # The page, from this machine: 127.0.0.1:P here → 127.0.0.1:P on the console's host.
  port=${web_args[1]}
  forward_lab_port "$lab" console "$port"
  pids+=($!)
  echo "launch_motorway: the web console of the lab's console host at http://127.0.0.1:$port/"
fi
for _ in $(seq 20); do
  kill -0 "$console" 2>/dev/null || { echo "launch_motorway: host_console did not start (see its message above)" >&2; exit 1; }
  sleep 0.1
done
monitors=()
for r in "${rsus[@]}"; do
  (supervise "rsu_monitor_$r" on "${host_of[$r]}" "$bin/rsu_monitor" --motorway "$motorway" --rsu "$r" \
    "${monitor_radio[@]+"${monitor_radio[@]}"}" "${dds[@]}") \
    >"$logs/rsu_monitor_$r.log" 2>&1 &
  pids+=($!)
  monitors+=($!)
done
for p in "${platoons[@]}"; do
  for ((i = 0; i < ${vehicles[$p]}; ++i)); do
    position=()
    [ -z "$lab" ] || position=(--position-file "/run/fdi-netlab/$lab/positions/$(vehicle_host "$p" "$i")")
    (supervise "vehicle_agent_p${p}_$i" on "$(vehicle_host "$p" "$i")" "$bin/vehicle_agent" \
      --scenario "${scenario_of[$p]}" --platoon "$p" --vehicle "$i" --time-scale "$time_scale" \
      "${position[@]+"${position[@]}"}" "${dds[@]}") \
      >"$logs/vehicle_agent_p${p}_$i.log" 2>&1 &
    pids+=($!)
  done
done

# The run is over when every RSU's monitor has processed (or given up on) the last tick.
rc=0
for m in "${monitors[@]}"; do wait "$m" || rc=1; done
sleep 1
if [ $keep_console -eq 1 ] && [ $rc -eq 0 ] && kill -0 "$console" 2>/dev/null; then
  echo "launch_motorway: the run is over; the console stays up (Ctrl-C to stop)"
  wait "$console" || true
fi
stop_all
echo
for r in "${rsus[@]}"; do
  grep -ho 'platoon [0-9]*: \(taken over\|handed over\).*\|monitoring gap at the handover.*' \
    "$logs/rsu_monitor_$r.log" | sed "s/^/launch_motorway: $r: /" || true
done
[ $rc -eq 0 ] || { echo "launch_motorway: an RSU's monitor failed; see $logs/rsu_monitor_*.log" >&2; exit 1; }
echo "launch_motorway: done. The history: $bin/host_console history --db $db [--json]"
