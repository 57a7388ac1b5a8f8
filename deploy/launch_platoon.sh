#!/usr/bin/env bash
# The distributed main job: builds what is needed, then launches on this machine, over Fast DDS,
# one vehicle_agent per vehicle of a scenario, the rsu_monitor and the host_console, and shows
# the alarms as the console prints them; the web console is at http://127.0.0.1:8080/. Ctrl-C
# stops every process it started and removes their shared-memory files.
#
#   deploy/launch_platoon.sh [SCENARIO] [--time-scale X] [--duration S] [--profile NAME]
#                            [--domain N] [--db FILE] [--build-dir DIR]
#                            [--http-port P | --no-web] [--keep-console] [--lab]
#
# --lab: every process on an emulated host of its own (deploy/netlab.sh: network namespaces on
# one bridge, needs root), over UDP only (the profile is udp_only); the web console is forwarded
# to 127.0.0.1:P of this machine (socat); the lab is removed when the run ends.
#
# Defaults: SCENARIO deploy/scenarios/paper_c.yaml; time-scale 1 (real time; 10 runs paper C
# in 10 s); duration the scenario's; profile default (shared memory + UDP); domain 0;
# db out/alarms.sqlite (kept across runs); build dir build/; web console on port 8080 of the
# loopback. --keep-console leaves the console (and its page) running after the run, until
# Ctrl-C. Logs go to out/launch/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
scenario=$root/deploy/scenarios/paper_c.yaml
time_scale=1
duration=""
profile=default
domain=0
db=$root/out/alarms.sqlite
build=$root/build
web_args=(--http-port 8080)
keep_console=0
lab=""

usage() { sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
  case $1 in
    --time-scale) time_scale=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --profile) profile=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --db) db=$2; shift 2 ;;
    --build-dir) build=$2; shift 2 ;;
    --http-port) web_args=(--http-port "$2"); shift 2 ;;
    --no-web) web_args=(--no-web); shift ;;
    --keep-console) keep_console=1; shift ;;
    --lab) lab=run$(($$ % 1000000)); shift ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "launch_platoon: unknown option $1" >&2; usage >&2; exit 2 ;;
    *) scenario=$1; shift ;;
  esac
done
[ -f "$scenario" ] || { echo "launch_platoon: no scenario file $scenario" >&2; exit 2; }
scenario=$(cd "$(dirname "$scenario")" && pwd)/$(basename "$scenario")

# Build if needed (incremental: a no-op when everything is up to date).
[ -x "$root/deploy/setup.sh" ] && "$root/deploy/setup.sh"
if [ ! -f "$build/build.ninja" ]; then
  echo "launch_platoon: configuring $build"
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
fi
echo "launch_platoon: building the services in $build (minutes the first time)"
cmake --build "$build" -j"$(nproc)" --target vehicle_agent rsu_monitor host_console
bin=$build/bin

n=$("$bin/vehicle_agent" --scenario "$scenario" --count-vehicles)
logs=$root/out/launch
mkdir -p "$logs" "$(dirname "$db")"
dds=(--domain "$domain" --profile "$profile")
run_args=(--scenario "$scenario")
[ -n "$duration" ] && run_args+=(--duration "$duration")

# shellcheck source=lib/processes.sh
. "$root/deploy/lib/processes.sh"
pids=()
stop_all() {
  trap - INT TERM EXIT
  stop_processes "${pids[@]}"
  # What a killed process left; the domain may be shared, so live participants' files stay.
  clean_dds_shm "$domain" unmapped
  [ -n "$lab" ] && "$root/deploy/netlab.sh" down --name "$lab" >/dev/null
  return 0
}
trap 'echo; echo "launch_platoon: stopping"; stop_all; exit 130' INT TERM
trap stop_all EXIT

# on HOST CMD...: runs CMD on HOST of the lab (as it is without --lab).
on() {
  local host=$1
  shift
  if [ -n "$lab" ]; then exec "$root/deploy/netlab.sh" exec --name "$lab" "$host" "$@"; fi
  exec "$@"
}
if [ -n "$lab" ]; then
  [ "$(id -u)" -eq 0 ] || { echo "launch_platoon: --lab needs root (network namespaces)" >&2; exit 2; }
  if [ "${web_args[0]}" = --http-port ] && [ "${web_args[1]}" = 0 ]; then
    echo "launch_platoon: --lab forwards a fixed web port: give --http-port P (not 0)" >&2
    exit 2
  fi
  profile=udp_only
  dds=(--domain "$domain" --profile "$profile")
  "$root/deploy/netlab.sh" up --name "$lab" --agents "$n" --owner $$
fi

echo "launch_platoon: $(basename "$scenario"), $n vehicles, time-scale $time_scale, domain $domain," \
  "profile $profile${lab:+, lab $lab}; logs in $logs, history in $db"
(on console "$bin/host_console" --db "$db" "${web_args[@]}" "${dds[@]}") &
console=$!
pids+=($console)
if [ -n "$lab" ] && [ "${web_args[0]}" = --http-port ]; then
  # The page, from this machine: 127.0.0.1:P here → 127.0.0.1:P on the console's host.
  port=${web_args[1]}
  socat "TCP-LISTEN:$port,bind=127.0.0.1,reuseaddr,fork" \
    "EXEC:$root/deploy/netlab.sh exec --name $lab console socat STDIO TCP\:127.0.0.1\:$port" &
  pids+=($!)
  echo "launch_platoon: the web console of the lab's console host at http://127.0.0.1:$port/"
fi
# The console refuses to start on a busy port (or a bad database): stop here if it did.
for _ in $(seq 20); do
  kill -0 "$console" 2>/dev/null || {
    echo "launch_platoon: host_console did not start (see its message above)" >&2
    exit 1
  }
  sleep 0.1
done
(on monitor "$bin/rsu_monitor" "${run_args[@]}" "${dds[@]}") >"$logs/rsu_monitor.log" 2>&1 &
monitor=$!
pids+=($monitor)
# No common --epoch: the agents agree on tick 0 themselves (vehicle 0 announces it on
# fdi/platoon_start once the others have matched).
for ((i = 0; i < n; ++i)); do
  (on "agent$i" "$bin/vehicle_agent" "${run_args[@]}" --vehicle "$i" --time-scale "$time_scale" \
    "${dds[@]}") >"$logs/vehicle_agent_$i.log" 2>&1 &
  pids+=($!)
done

rc=0
wait "$monitor" || rc=$?
sleep 1
if [ $keep_console -eq 1 ] && [ $rc -eq 0 ] && kill -0 "$console" 2>/dev/null; then
  echo "launch_platoon: the run is over; the console stays up (Ctrl-C to stop)"
  wait "$console" || true
fi
stop_all
echo
if [ $rc -ne 0 ]; then
  echo "launch_platoon: rsu_monitor failed (status $rc); see $logs/rsu_monitor.log" >&2
  tail -5 "$logs/rsu_monitor.log" >&2
  exit 1
fi
grep -o 'summary: .*' "$logs/rsu_monitor.log" | sed 's/^/rsu_monitor /' || true
echo "launch_platoon: done. The history: $bin/host_console history --db $db [--json]"
