#!/usr/bin/env bash
# The distributed main job: builds what is needed, then launches on this machine, over Fast DDS,
# one vehicle_agent per vehicle of a scenario, the rsu_monitor and the host_console, and shows
# the alarms as the console prints them; the web console is at http://127.0.0.1:8080/. Ctrl-C
# (or SIGTERM) stops every process it started and removes their shared-memory files.
#
#   deploy/launch_platoon.sh [SCENARIO] [--time-scale X] [--duration S] [--profile NAME]
#                            [--domain N] [--db FILE] [--build-dir DIR] [--epoch UNIX_MS]
#                            [--http-port P | --no-web] [--keep-console]
#                            [--lab [--medium PRESET|KBIT[,OVERHEAD] [--medium-force]]]
#                            [--logs DIR] [--no-build] [--qos-variant V] [--metrics-port P]
#                            [--secure [--pki DIR]] [--http-address A --tls-cert F --tls-key F
#                            --users F] [--no-restart] [--detector D]
#   deploy/launch_platoon.sh --site FILE (--host NAME | --lab) [--epoch UNIX_MS] [--db FILE]
#                            [--build-dir DIR] [--http-port P | --no-web] [--keep-console]
#                            [--logs DIR] [--no-build] [--secure [--pki DIR]] [--detector D]
#
# --lab: every process on an emulated host of its own (deploy/netlab.sh: network namespaces on
# one bridge, needs root), over UDP only (the profile is udp_only); the web console is forwarded
# to 127.0.0.1:P of this machine (socat); the lab is removed when the run ends. A scenario with
# a radio section (docs/FORMATS.md) gets the lab's distance-driven radio between each vehicle's
# host and the monitor's (deploy/netlab.sh radio). --medium: the hosts share one channel of a
# preset (802.15.4, 802.11p) or of KBIT kbit/s and OVERHEAD bytes a frame (deploy/netlab.sh
# medium); a platoon whose airtime does not fit it is refused before anything starts, exit 2,
# with the figures (netlab_medium check), unless --medium-force.
#
# --site FILE --host NAME: one machine of a site inventory (deploy/sites/*.yaml, checked by
# build/bin/fdi_site): starts exactly the roles of host NAME — its discovery server first
# (fast-discovery-server), then its console, its monitor, its agents — with the Fast DDS profile
# fdi_site generates for it (UDPv4 on its inventory address; multicast, initial peers or a
# Discovery Server client, as the inventory says). The scenario, time-scale, duration and domain
# are the inventory's (so every host runs the same; giving them here is an error). Tick 0: the
# inventory's run.epoch_unix_ms or --epoch, the same on every host; without one the agents agree
# on it themselves (vehicle 0 announces it on fdi/platoon_start). Either way the hosts' clocks
# must be synchronised (NTP/PTP; an offset shifts that vehicle's ticks). A host
# with a monitor or agents ends when they have; one with only a console or a discovery server
# runs until Ctrl-C / SIGTERM (--keep-console keeps the console after the run, as always).
# --site FILE --lab: the whole site on this machine, each inventory host on an emulated host of
# its own (netlab.sh up --site; multicast dropped for a Discovery Server site) running the very
# command above for its host; the console host's alarms shown here, its page forwarded.
#
# Defaults: SCENARIO deploy/scenarios/paper_c.yaml; time-scale 1 (real time; 10 runs paper C
# in 10 s); duration the scenario's; profile default (UDPv4, multicast discovery); domain 0;
# db out/alarms.sqlite (kept across runs); build dir build/; web console on port 8080 of the
# loopback; tick 0 agreed by the agents (--epoch sets it). --keep-console leaves the console (and its page)
# running after the run, until Ctrl-C. Logs go to out/launch/ (with --site: out/launch/HOST/),
# or DIR. --no-build: use the build dir's programs as they are (no deploy/setup.sh, no cmake).
# --qos-variant V: every process takes the topic QoS profiles TOPIC.V where the profiles file
# has them (deploy/profiles/fdi_profiles.xml ships best_effort for the sensor samples).
# --metrics-port P: Prometheus metrics of the monitor on 127.0.0.1:P/metrics, of the console on
# P+1 (services/README.md lists them; not with --lab).
# --secure: DDS Security for every process (authenticated, encrypted, access control by role;
# docs/SECURITY.md), with the PKI in out/security or --pki DIR, made by
# deploy/security/make_pki.sh when it lacks an identity the run needs (the CA is kept). With
# --site --host, copy the same folder to every machine first. Discovery is then unicast: to
# 127.0.0.1 on this machine, to every emulated host with --lab (--peers; a site inventory says
# `discovery: unicast`): Debian's Fast DDS 2.9.1 races when secure participants that start
# together find each other over multicast (docs/SECURITY.md).
# Supervision: a console, monitor or agent that crashes (a signal, or an exit status other than
# 0 and 2) is started again after 1, 2, 4 … 30 s, up to 5 times a minute, with a line on the
# terminal and in LOGS/restarts.log (deploy/lib/supervise.sh; systemd units for real machines
# in deploy/systemd/). --no-restart: a crash ends the run.
# --http-address A --tls-cert F --tls-key F --users F: passed to the console (its page beyond
# the loopback needs HTTPS and operator logins: services/host_console/README.md).
# --detector D: the monitor's evaluation of the spacing residuals (rsu_monitor --detector):
# adaptive (default, the paper's), fixed, cusum, glr or lag_compensated (docs/DESIGN.md §6).
# Exit status: 0; 1 a process failed; 2 bad usage or a bad inventory (the reason on stderr).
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
site=""
site_host=""
epoch=""
logs=""
no_build=0
run_options=()  # the options that --site takes from the inventory, when given
qos_variant=""
metrics_port=""
secure=0
pki=$root/out/security
console_web=()  # the console's HTTPS and login options, as given
restart=1
medium=""
medium_force=0
detector=""

# shellcheck source=lib/script.sh
. "$root/deploy/lib/script.sh"
SCRIPT_NAME=launch_platoon
while [ $# -gt 0 ]; do
  case $1 in
    --time-scale) time_scale=$2; run_options+=("$1"); shift 2 ;;
    --duration) duration=$2; run_options+=("$1"); shift 2 ;;
    --profile) profile=$2; run_options+=("$1"); shift 2 ;;
    --domain) domain=$2; run_options+=("$1"); shift 2 ;;
    --db) db=$2; shift 2 ;;
    --build-dir) build=$2; shift 2 ;;
    --http-port) web_args=(--http-port "$2"); shift 2 ;;
    --no-web) web_args=(--no-web); shift ;;
    --keep-console) keep_console=1; shift ;;
    --lab) lab=run$(($$ % 1000000)); shift ;;
    --site) site=$2; shift 2 ;;
    --host) site_host=$2; shift 2 ;;
    --epoch) epoch=$2; shift 2 ;;
    --qos-variant) qos_variant=$2; shift 2 ;;
    --metrics-port) metrics_port=$2; shift 2 ;;
    --secure) secure=1; shift ;;
    --no-restart) restart=0; shift ;;
    --http-address|--tls-cert|--tls-key|--users) console_web+=("$1" "$2"); shift 2 ;;
    --pki) pki=$2; shift 2 ;;
    --logs) logs=$2; shift 2 ;;
    --no-build) no_build=1; shift ;;
    --medium) medium=$2; shift 2 ;;
    --medium-force) medium_force=1; shift ;;
    --detector) detector=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "launch_platoon: unknown option $1" >&2; usage >&2; exit 2 ;;
    *) scenario=$1; run_options+=("SCENARIO"); shift ;;
  esac
done
if [ -n "$site" ]; then
  [ -f "$site" ] || bad_usage "no inventory file $site"
  if [ -n "$lab" ]; then
    [ -z "$site_host" ] || bad_usage "--lab --site runs every host of the inventory, each on an emulated host: no --host"
  else
    [ -n "$site_host" ] || bad_usage "--site needs --host NAME (the inventory host this machine is), or --lab (every host in the lab)"
  fi
  [ ${#run_options[@]} -eq 0 ] ||
    bad_usage "--site takes the scenario, time-scale, duration, profile and domain from the inventory (so that every host runs the same): drop ${run_options[*]}"
  site=$(cd "$(dirname "$site")" && pwd)/$(basename "$site")
else
  [ -z "$site_host" ] || bad_usage "--host is for --site FILE"
  [ -f "$scenario" ] || bad_usage "no scenario file $scenario"
  scenario=$(cd "$(dirname "$scenario")" && pwd)/$(basename "$scenario")
fi
monitor_metrics=() console_metrics=()
monitor_detector=()
if [ -n "$detector" ]; then
  # rsu_monitor --help lists the same (decision::DetectorNames); checked here before anything starts.
  case $detector in
    adaptive | fixed | cusum | glr | lag_compensated) monitor_detector=(--detector "$detector") ;;
    *) bad_usage "--detector takes adaptive, fixed, cusum, glr or lag_compensated, got '$detector'" ;;
  esac
fi
if [ -n "$metrics_port" ]; then
  is_count_in "$metrics_port" 1 65534 ||
    bad_usage "--metrics-port takes a TCP port in 1..65534 (the console gets the next one), got '$metrics_port'"
  [ -z "$lab" ] || bad_usage "--metrics-port is for a run on this machine's loopback: in the lab, scrape from an emulated host (deploy/netlab.sh exec HOST curl ...)"
  monitor_metrics=(--metrics-port "$metrics_port")
  console_metrics=(--metrics-port "$((metrics_port + 1))")
fi
if [ -n "$epoch" ]; then
  [[ $epoch =~ ^[0-9]{13}$ ]] || bad_usage "--epoch takes Unix milliseconds (13 digits), got '$epoch'"
fi

secure_args=()
if [ $secure -eq 1 ]; then
  mkdir -p "$pki" && pki=$(cd "$pki" && pwd)
  secure_args=(--secure "$pki")
fi
# ensure_pki VEHICLES: the PKI has every identity of a platoon of VEHICLES (else it is made or
# renewed, the CA kept).
ensure_pki() {
  [ $secure -eq 1 ] || return 0
  local missing=0 v
  for v in p0_monitor console_main $(seq -f 'p0_vehicle_%g' 0 $(($1 - 1))); do
    [ -s "$pki/identities/$v/cert.pem" ] || missing=1
  done
  if [ $missing -eq 1 ]; then
    echo "launch_platoon: making the DDS Security PKI for $1 vehicles in $pki"
    "$root/deploy/security/make_pki.sh" --out "$pki" --vehicles "$1" >/dev/null
  fi
  echo "launch_platoon: DDS Security on, PKI $pki (docs/SECURITY.md)"
}

bin=$build/bin
# The lab's stages (deploy/netlab.sh) are this build's too.
export FDI_BIN=$bin
if [ $no_build -eq 0 ]; then
  # Build if needed (incremental: a no-op when everything is up to date).
  [ -x "$root/deploy/setup.sh" ] && "$root/deploy/setup.sh"
  if [ ! -f "$build/build.ninja" ]; then
    echo "launch_platoon: configuring $build"
    cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  fi
  echo "launch_platoon: building the services in $build (minutes the first time)"
  targets=(vehicle_agent rsu_monitor host_console)
  [ -n "$site" ] && targets+=(fdi_site)
  cmake --build "$build" -j"$(nproc)" --target "${targets[@]}"
fi
for p in vehicle_agent rsu_monitor host_console ${site:+fdi_site}; do
  [ -x "$bin/$p" ] || { echo "launch_platoon: no $bin/$p (build it, or drop --no-build)" >&2; exit 1; }
done

# --- --lab --site: every host of the inventory on an emulated host of its own ---
if [ -n "$site" ] && [ -n "$lab" ]; then
  [ "$(id -u)" -eq 0 ] || { echo "launch_platoon: --lab needs root (network namespaces)" >&2; exit 2; }
  "$bin/fdi_site" check "$site" >/dev/null || exit 2
  if [ "${web_args[0]}" = --http-port ] && [ "${web_args[1]}" = 0 ]; then
    echo "launch_platoon: --lab forwards a fixed web port: give --http-port P (not 0)" >&2
    exit 2
  fi
  [ -n "$logs" ] || logs=$root/out/launch
  mkdir -p "$logs" "$(dirname "$db")"
  # shellcheck source=lib/processes.sh
  . "$root/deploy/lib/processes.sh"
  site_hosts=$("$bin/fdi_site" hosts "$site" | awk '{print $1}')
  roles_of() { "$bin/fdi_site" plan "$site" --host "$1" | awk '$1 == "process" { print $2 }' | sort -u | tr '\n' ' '; }
  # A Discovery Server site is tested as deployed where multicast does not pass: dropped.
  mc=()
  "$bin/fdi_site" plan "$site" --host "$(echo "$site_hosts" | head -n 1)" | grep -q '^discovery server' &&
    mc=(--drop-multicast)
  lab_pids=()
  lab_stop() {
    stop_processes "${lab_pids[@]+"${lab_pids[@]}"}"
    "$root/deploy/netlab.sh" down --name "$lab" >/dev/null 2>&1 || true
  }
  trap 'echo; echo "launch_platoon: stopping"; lab_stop; exit 130' INT TERM
  trap lab_stop EXIT
  ensure_pki "$("$bin/fdi_site" plan "$site" --host "$(echo "$site_hosts" | head -n 1)" | awk '$1 == "vehicles" { print $2 }')"
  "$root/deploy/netlab.sh" up --name "$lab" --site "$site" "${mc[@]+"${mc[@]}"}" --owner $$
  host_cmd=("$root/deploy/launch_platoon.sh" --site "$site" --no-build --build-dir "$build"
    ${epoch:+--epoch "$epoch"} ${qos_variant:+--qos-variant "$qos_variant"}
    ${detector:+--detector "$detector"})
  [ $secure -eq 1 ] && host_cmd+=(--secure --pki "$pki")
  # on_host HOST ARGS...: that host's launcher on its emulated host, logs in $logs/HOST/.
  on_host() {
    local h=$1
    shift
    "$root/deploy/netlab.sh" exec --name "$lab" "$h" "${host_cmd[@]}" --host "$h" --logs "$logs/$h" "$@"
  }
  # The discovery server's host first (the others' clients would retry meanwhile).
  ordered=()
  for h in $site_hosts; do [[ " $(roles_of "$h")" == *" discovery_server "* ]] && ordered=("$h" "${ordered[@]+"${ordered[@]}"}") || ordered+=("$h"); done
  running=()
  echo "launch_platoon: site $(basename "$site") in lab $lab: ${ordered[*]}; logs in $logs/HOST/"
  for h in "${ordered[@]}"; do
    r=$(roles_of "$h")
    if [[ " $r" == *" console "* ]]; then
      # The console's host prints the alarms here, as the main job does.
      on_host "$h" --db "$db" "${web_args[@]}" "${console_web[@]+"${console_web[@]}"}" &
      if [ "${web_args[0]}" = --http-port ]; then
        port=${web_args[1]}
        forward_lab_port "$lab" "$h" "$port"
        lab_pids+=($!)
        echo "launch_platoon: the web console of host $h at http://127.0.0.1:$port/"
      fi
    else
      mkdir -p "$logs/$h"
      on_host "$h" >"$logs/$h.log" 2>&1 &
    fi
    lab_pids+=($!)
    [[ " $r" == *" monitor "* || " $r" == *" agent "* ]] && running+=($!)
    if [[ " $r" == *" discovery_server "* ]]; then
      for _ in $(seq 100); do grep -qs "discovery server up" "$logs/$h.log" && break; sleep 0.1; done
      grep -qs "discovery server up" "$logs/$h.log" ||
        { echo "launch_platoon: host $h's discovery server did not start: $(tail -n 3 "$logs/$h.log")" >&2; exit 1; }
    fi
  done
  # The run is over when every host with a monitor or agents has ended; the serving ones
  # (console, discovery server) are stopped then.
  rc=0
  for p in "${running[@]+"${running[@]}"}"; do wait "$p" || rc=1; done
  sleep 1
  if [ $keep_console -eq 1 ] && [ $rc -eq 0 ]; then
    echo "launch_platoon: the run is over; the console stays up (Ctrl-C to stop)"
    wait
  fi
  lab_stop
  trap - EXIT
  [ $rc -eq 0 ] || { echo "launch_platoon: a host's run failed; see $logs/HOST.log and $logs/HOST/" >&2; exit 1; }
  echo "launch_platoon: done. The history: $bin/host_console history --db $db [--json]"
  exit 0
fi

# --- the processes of this machine ---
run_console=1
run_monitor=1
agent_ids=()
server_cmd=()
dds_extra=()
if [ -n "$site" ]; then
  plan=$("$bin/fdi_site" plan "$site" --host "$site_host") || exit $?
  site_epoch=""
  run_console=0
  run_monitor=0
  while read -r key value; do
    case $key in
      scenario) scenario=$value ;;
      time_scale) time_scale=$value ;;
      duration_s) [ "$value" = scenario ] || duration=$value ;;
      domain) domain=$value ;;
      epoch_unix_ms) [ "$value" = none ] || site_epoch=$value ;;
      agent_hosts) ;;  # informational (tick 0 is agreed however many hosts run agents)
      discovery) discovery=$value ;;
      process)
        case $value in
          console) run_console=1 ;;
          monitor) run_monitor=1 ;;
          agent\ *) agent_ids+=("${value#agent }") ;;
          discovery_server\ *) read -r -a server_cmd <<<"${value#discovery_server }" ;;
        esac
        ;;
    esac
  done <<<"$plan"
  [ -n "$logs" ] || logs=$root/out/launch/$site_host
  mkdir -p "$logs"
  profile=site
  "$bin/fdi_site" profile "$site" --host "$site_host" --out "$logs/profile.xml"
  dds_extra=(--profiles-file "$logs/profile.xml")
  # The inventory decides the discovery: Fast DDS would make every participant a client of the
  # servers this variable names.
  unset ROS_DISCOVERY_SERVER
  if [ -z "$epoch" ] && [ -n "$site_epoch" ]; then epoch=$site_epoch; fi
  if [ ${#agent_ids[@]} -gt 0 ] && [ -n "$epoch" ] && [ "$epoch" -lt "$(date +%s%3N)" ]; then
    bad_usage "the epoch $epoch is $((($(date +%s%3N) - epoch) / 1000)) s in the past: the agents would start behind (give a later one; are the clocks in sync?)"
  fi
  [ ${#server_cmd[@]} -eq 0 ] || command -v "${server_cmd[0]}" >/dev/null 2>&1 ||
    { echo "launch_platoon: no ${server_cmd[0]} (package fastdds-tools, deploy/setup.sh installs it)" >&2; exit 1; }
fi
n=$("$bin/vehicle_agent" --scenario "$scenario" --count-vehicles)
if [ -z "$site" ]; then
  for ((i = 0; i < n; ++i)); do agent_ids+=("$i"); done
  [ -n "$logs" ] || logs=$root/out/launch
fi
mkdir -p "$logs" "$(dirname "$db")"
if [ -n "$site" ] && [ $secure -eq 1 ]; then
  # One machine of a site: the PKI was made once and copied here; nothing is made.
  [ -s "$pki/ca.pem" ] || bad_usage "--secure: no PKI in $pki (make it once with deploy/security/make_pki.sh and copy it to every host)"
else
  ensure_pki "$n"
fi
dds_extra+=(${qos_variant:+--qos-variant "$qos_variant"} "${secure_args[@]+"${secure_args[@]}"}")
# secure_discovery PEERS: under DDS Security a multicast profile's participants announce
# themselves to PEERS instead (unicast discovery, docs/SECURITY.md).
secure_peers=()
secure_discovery() {
  [ $secure -eq 1 ] && [ -z "$site" ] || return 0
  case $profile in
    default|udp_only) secure_peers=(--peers "$1")
      echo "launch_platoon: discovery unicast to $1 (multicast discovery races under DDS Security in Fast DDS 2.9.1)" ;;
  esac
}
[ -n "$lab" ] || secure_discovery 127.0.0.1
dds=(--domain "$domain" --profile "$profile" "${dds_extra[@]+"${dds_extra[@]}"}" "${secure_peers[@]+"${secure_peers[@]}"}")
run_args=(--scenario "$scenario")
[ -n "$duration" ] && run_args+=(--duration "$duration")

# shellcheck source=lib/processes.sh
. "$root/deploy/lib/processes.sh"
# shellcheck source=lib/supervise.sh
. "$root/deploy/lib/supervise.sh"
export SUPERVISE_LOG=$logs/restarts.log SUPERVISE_PID_DIR=$logs
[ $restart -eq 1 ] || export SUPERVISE_MAX_RESTARTS=0
: >"$SUPERVISE_LOG"
pids=()
stop_all() {
  trap - INT TERM EXIT
  stop_launched "$logs" "$domain" "${pids[@]+"${pids[@]}"}"
  if [ -n "$lab" ]; then
    # What the shared medium carried and dropped (its line of the lab's event log).
    if [ -f "/run/fdi-netlab/$lab/medium" ]; then
      "$root/deploy/netlab.sh" medium --name "$lab" --off | sed 's/^netlab: [^ ]* /launch_platoon: /' || true
    fi
    "$root/deploy/netlab.sh" down --name "$lab" >/dev/null
  fi
  return 0
}
# A host that only serves (a console, a discovery server) ends on a signal: that is success.
serving=0
trap 'echo; echo "launch_platoon: stopping"; stop_all; [ $serving -eq 1 ] && exit 0; exit 130' INT TERM
trap stop_all EXIT

# --medium SPEC: the lab's hosts share one channel (netlab.sh medium), and a platoon whose
# airtime does not fit it is refused before anything starts (--medium-force: run it anyway).
medium_args=()
if [ -n "$medium" ]; then
  { [ -n "$lab" ] && [ -z "$site" ]; } || bad_usage "--medium is the lab's shared channel: it needs --lab (and no --site)"
  # KBIT[,OVERHEAD] (whole numbers, as netlab.sh medium takes them), else a preset's name.
  if [[ $medium =~ ^[0-9]+(,[0-9]+)?$ ]]; then
    IFS=, read -r m_rate m_overhead <<<"$medium"
    medium_args=(--rate "$m_rate" --overhead "${m_overhead:-0}")
  else
    medium_args=(--preset "$medium")
  fi
  verdict=0
  fit=$("$bin/netlab_medium" check --scenario "$scenario" --time-scale "$time_scale" "${medium_args[@]}" 2>&1) || verdict=$?
  case $verdict in
    0) echo "launch_platoon: $fit" ;;
    3) if [ $medium_force -eq 1 ]; then
         echo "launch_platoon: $fit; run anyway (--medium-force): expect its samples lost (docs/NETWORK.md \"A shared medium\")"
       else
         bad_usage "the platoon does not fit the medium: $fit. Fewer vehicles, a lower time-scale or a faster medium; --medium-force runs it anyway (docs/NETWORK.md \"A shared medium\")"
       fi ;;
    *) bad_usage "--medium $medium: ${fit#netlab_medium: }" ;;
  esac
fi
if [ -n "$lab" ]; then
  [ "$(id -u)" -eq 0 ] || { echo "launch_platoon: --lab needs root (network namespaces)" >&2; exit 2; }
  if [ "${web_args[0]}" = --http-port ] && [ "${web_args[1]}" = 0 ]; then
    echo "launch_platoon: --lab forwards a fixed web port: give --http-port P (not 0)" >&2
    exit 2
  fi
  profile=udp_only
  "$root/deploy/netlab.sh" up --name "$lab" --agents "$n" --owner $$
  # The scenario's radio section, if it has one: each vehicle's link to the monitor's host at
  # its distance to the RSU (the agents write their positions for it).
  rm -f "$logs"/radio_*.tsv  # an earlier run's traces
  "$root/deploy/netlab.sh" radio --name "$lab" --scenario "$scenario" --if-any --traces "$logs"
  if [ -n "$medium" ]; then "$root/deploy/netlab.sh" medium --name "$lab" "${medium_args[@]}"; fi
  secure_discovery "$("$root/deploy/netlab.sh" hosts --name "$lab" | awk '{print $2}' | paste -sd,)"
  dds=(--domain "$domain" --profile "$profile" ${qos_variant:+--qos-variant "$qos_variant"}
    "${secure_args[@]+"${secure_args[@]}"}" "${secure_peers[@]+"${secure_peers[@]}"}")
fi

# alive_for PID TENTHS WHAT: PID still runs after TENTHS × 0.1 s, else stop with its message.
alive_for() {
  local _i
  for ((_i = 0; _i < $2; ++_i)); do
    kill -0 "$1" 2>/dev/null || { echo "launch_platoon: $3 did not start (see its message above)" >&2; exit 1; }
    sleep 0.1
  done
}

if [ -n "$site" ]; then
  roles=""
  [ ${#server_cmd[@]} -gt 0 ] && roles+="discovery server, "
  [ $run_console -eq 1 ] && roles+="console, "
  [ $run_monitor -eq 1 ] && roles+="monitor, "
  roles+="${#agent_ids[@]} agents${agent_ids[*]:+ (${agent_ids[*]})}"
  echo "launch_platoon: site $(basename "$site"), host $site_host: $roles; discovery $discovery;" \
    "$(basename "$scenario"), time-scale $time_scale, domain $domain; logs and profile in $logs"
else
  echo "launch_platoon: $(basename "$scenario"), $n vehicles, time-scale $time_scale, domain $domain," \
    "profile $profile${lab:+, lab $lab}; logs in $logs, history in $db"
fi
if [ ${#server_cmd[@]} -gt 0 ]; then
  # The binary itself, not `fastdds discovery` (a wrapper that does not pass SIGTERM on).
  "${server_cmd[@]}" >"$logs/discovery_server.log" 2>&1 &
  server=$!
  pids+=("$server")
  port=${server_cmd[-1]}
  for _ in $(seq 50); do
    kill -0 "$server" 2>/dev/null ||
      { echo "launch_platoon: the discovery server did not start: $(tail -3 "$logs/discovery_server.log")" >&2; exit 1; }
    ss -Hlun 2>/dev/null | awk -v p=":$port" '$4 ~ p"$" { f = 1 } END { exit !f }' && break
    sleep 0.1
  done
  ss -Hlun 2>/dev/null | awk -v p=":$port" '$4 ~ p"$" { f = 1 } END { exit !f }' ||
    { echo "launch_platoon: the discovery server does not listen on UDP $port after 5 s" >&2; exit 1; }
  echo "launch_platoon: discovery server up (${server_cmd[*]}), pid $server"
fi
if [ $run_console -eq 1 ]; then
  (supervise host_console on console "$bin/host_console" --db "$db" "${web_args[@]}" "${console_web[@]+"${console_web[@]}"}" "${console_metrics[@]+"${console_metrics[@]}"}" "${dds[@]}") &
  console=$!
  pids+=("$console")
  if [ -n "$lab" ] && [ "${web_args[0]}" = --http-port ]; then
    # The page, from this machine: 127.0.0.1:P here → 127.0.0.1:P on the console's host.
    port=${web_args[1]}
    forward_lab_port "$lab" console "$port"
    pids+=($!)
    echo "launch_platoon: the web console of the lab's console host at http://127.0.0.1:$port/"
  fi
  # The console refuses to start on a busy port (or a bad database): stop here if it did.
  alive_for "$console" 20 host_console
fi
monitor=""
if [ $run_monitor -eq 1 ]; then
  (supervise rsu_monitor on monitor "$bin/rsu_monitor" "${run_args[@]}" "${monitor_metrics[@]+"${monitor_metrics[@]}"}" "${monitor_detector[@]+"${monitor_detector[@]}"}" "${dds[@]}") >"$logs/rsu_monitor.log" 2>&1 &
  monitor=$!
  pids+=("$monitor")
fi
# Tick 0: the --epoch given (or the inventory's), else the agents agree on it themselves
# (vehicle 0 announces it on fdi/platoon_start once the others have matched).
epoch_args=()
[ -n "$epoch" ] && epoch_args=(--epoch "$epoch")
agents=()
position=()
for i in "${agent_ids[@]+"${agent_ids[@]}"}"; do
  # With the lab's radio on (netlab.sh radio made its positions folder).
  [ -n "$lab" ] && [ -d "/run/fdi-netlab/$lab/positions" ] && position=(--position-file "/run/fdi-netlab/$lab/positions/agent$i")
  (supervise "vehicle_agent_$i" on "agent$i" "$bin/vehicle_agent" "${run_args[@]}" --vehicle "$i" --time-scale "$time_scale" \
    "${position[@]+"${position[@]}"}" "${epoch_args[@]+"${epoch_args[@]}"}" "${dds[@]}") >"$logs/vehicle_agent_$i.log" 2>&1 &
  pids+=($!)
  agents+=($!)
done
if [ ${#agent_ids[@]} -gt 0 ] && [ -n "$epoch" ]; then
  echo "launch_platoon: tick 0 at $epoch (Unix ms), in $(((epoch - $(date +%s%3N)) / 1000)) s"
fi

rc=0
agent_rc=0
if [ -n "$monitor" ]; then
  # The run is over when the monitor has processed the last tick (the agents are stopped).
  wait "$monitor" || rc=$?
  sleep 1
elif [ ${#agents[@]} -gt 0 ]; then
  for p in "${agents[@]}"; do wait "$p" || agent_rc=$?; done
else
  # Only a console and/or a discovery server here: they serve the other hosts until stopped.
  serving=1
  echo "launch_platoon: serving the site until Ctrl-C / SIGTERM"
  wait -n "${pids[@]}" || true
  echo "launch_platoon: a process of this host ended by itself" >&2
  rc=1
fi
if [ $keep_console -eq 1 ] && [ $rc -eq 0 ] && [ $run_console -eq 1 ] && kill -0 "$console" 2>/dev/null; then
  echo "launch_platoon: the run is over; the console stays up (Ctrl-C to stop)"
  wait "$console" || true
fi
stop_all
echo
if [ $rc -ne 0 ] && [ -n "$monitor" ]; then
  echo "launch_platoon: rsu_monitor failed (status $rc); see $logs/rsu_monitor.log" >&2
  tail -5 "$logs/rsu_monitor.log" >&2
  exit 1
fi
[ $rc -eq 0 ] || exit 1
if [ $agent_rc -ne 0 ]; then
  echo "launch_platoon: a vehicle_agent failed (status $agent_rc); see $logs/vehicle_agent_*.log" >&2
  exit 1
fi
if [ -n "$monitor" ]; then
  grep -o 'summary: .*' "$logs/rsu_monitor.log" | sed 's/^/rsu_monitor /' || true
fi
if [ -s "$SUPERVISE_LOG" ]; then
  echo "launch_platoon: $(wc -l <"$SUPERVISE_LOG") restart(s) of crashed services (see $SUPERVISE_LOG)"
fi
if [ $run_console -eq 1 ]; then
  echo "launch_platoon: done. The history: $bin/host_console history --db $db [--json]"
else
  echo "launch_platoon: done."
fi
