# shellcheck shell=bash
# Shared helpers of the multi-process DDS tests (sourced by each *_test.sh).
# Environment (set by CTest): FDI_BIN (the services), FDI_SOURCE_DIR.
# Every test: its own DDS domain (allocated under a lock, so concurrent suites cannot hear each
# other), its own work folder, every process it starts killed at exit even on failure, and the
# shared-memory segments of killed processes removed.
set -euo pipefail

BIN=${FDI_BIN:?FDI_BIN is not set}
SRC=${FDI_SOURCE_DIR:?FDI_SOURCE_DIR is not set}
# shellcheck source=../../deploy/lib/processes.sh
. "$SRC/deploy/lib/processes.sh"
# shellcheck source=../../deploy/lib/script.sh
. "$SRC/deploy/lib/script.sh"
TEST_NAME=${TEST_NAME:-$(basename "$0" .sh)}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/fdi_${TEST_NAME}.XXXXXX")
PROFILE=${FDI_TEST_PROFILE:-default}
PIDS=()
DOMAIN=""

log() { echo "[$TEST_NAME $(date +%H:%M:%S)] $*"; }

dump_logs() {
  # A test's own logs, and those of launchers it ran with --logs "$WORK/NAME".
  for f in "$WORK"/*.log "$WORK"/*/*.log; do
    [ -f "$f" ] || continue
    echo "----- $(basename "$f") (last 40 lines)"
    tail -n 40 "$f"
  done
}

fail() {
  echo "FAIL [$TEST_NAME]: $*" >&2
  dump_logs >&2
  exit 1
}

# alloc_domain: a DDS domain of this test's alone (deploy/lib/script.sh), in DOMAIN.
alloc_domain() {
  DOMAIN=$(claim_free_domain) || fail "no free DDS domain in 100..230"
}

LAB=""

cleanup() {
  local rc=$?
  local f
  # Processes a test's helper started on its own (a restarted console) leave NAME.pid files.
  for f in "$WORK"/*.pid; do [ -f "$f" ] && PIDS+=("$(cat "$f")"); done
  stop_processes "${PIDS[@]}"
  # The emulated hosts of a lab test: every namespace, veth and rule of it.
  [ -n "$LAB" ] && "$SRC/deploy/netlab.sh" down --name "$LAB" >/dev/null 2>&1
  if [ -n "$DOMAIN" ]; then
    # The domain is this test's alone: every port file of its range is ours.
    clean_dds_shm "$DOMAIN" all
    release_domain "$DOMAIN"
  else
    fastdds shm clean >/dev/null 2>&1 || true
  fi
  if [ $rc -eq 0 ] || [ $rc -eq 77 ]; then
    rm -rf "$WORK"
  else
    echo "logs kept in $WORK" >&2
  fi
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

alloc_domain
DDS_ARGS=(--domain "$DOMAIN" --profile "$PROFILE")
log "domain $DOMAIN, profile $PROFILE, work $WORK"

# start NAME CMD...: runs CMD in the background, output in $WORK/NAME.log; its pid in
# PID_OF[NAME].
declare -A PID_OF=()
start() {
  local name=$1
  shift
  "$@" >"$WORK/$name.log" 2>&1 &
  PIDS+=($!)
  PID_OF[$name]=$!
}

# wait_until SECONDS DESCRIPTION CMD...: polls CMD every 0.1 s; fails with DESCRIPTION.
wait_until() {
  local timeout=$1 what=$2
  shift 2
  local end=$((SECONDS + timeout))
  until "$@"; do
    [ $SECONDS -ge $end ] && fail "timed out after ${timeout} s waiting for $what"
    sleep 0.1
  done
}

# wait_exit NAME SECONDS: waits for a started process to end; fails on timeout or non-zero.
wait_exit() {
  local name=$1 timeout=$2
  local pid=${PID_OF[$1]}
  local end=$((SECONDS + timeout))
  while kill -0 "$pid" 2>/dev/null; do
    [ $SECONDS -ge $end ] && fail "$name did not finish within ${timeout} s"
    sleep 0.1
  done
  local rc=0
  wait "$pid" || rc=$?
  [ $rc -eq 0 ] || fail "$name exited with status $rc"
}

# require_browser: node, Debian's chromium and playwright-core (deploy/setup.sh installs them),
# or the test fails saying which is missing; sets ARTIFACTS, the folder for screenshots
# ($FDI_ARTIFACTS_DIR, default build/artifacts/web_console).
require_browser() {
  command -v node >/dev/null || fail "node is not installed (deploy/setup.sh)"
  [ -x /usr/bin/chromium ] || fail "/usr/bin/chromium is not installed (deploy/setup.sh)"
  [ -d "$SRC/services/host_console/web/node_modules/playwright-core" ] ||
    fail "playwright-core is not installed (deploy/setup.sh runs npm ci)"
  ARTIFACTS=${FDI_ARTIFACTS_DIR:-$BIN/../artifacts/web_console}
  mkdir -p "$ARTIFACTS"
}

# start_console NAME [DB [HTTP_PORT]]: a host console storing into $WORK/alarms.sqlite, its web
# console on a free port (or HTTP_PORT) of the loopback.
start_console() {
  start "$1" "$BIN/host_console" --db "${2:-$WORK/alarms.sqlite}" --status-every 1 \
    --http-port "${3:-0}" "${DDS_ARGS[@]}"
}

# web_url NAME: the web console's URL (http:// or https://) from the log of console NAME (waits
# for it).
web_url() {
  wait_until 20 "the web console of $1" grep -qE "web console: https?://" "$WORK/$1.log"
  grep -oE "web console: https?://[^ ]*" "$WORK/$1.log" | head -n 1 | cut -d' ' -f3
}

# start_platoon SCENARIO TIME_SCALE DURATION [N]: the monitor (with the options in the array
# MONITOR_ARGS, if set), then N agents on a common epoch.
MONITOR_ARGS=()
start_platoon() {
  start monitor "$BIN/rsu_monitor" --scenario "$1" --duration "$3" "${DDS_ARGS[@]}" \
    "${MONITOR_ARGS[@]}"
  start_agents "$@"
}

# start_agents SCENARIO TIME_SCALE DURATION [N]: N agents (agent0 … agentN-1) on a common
# epoch EPOCH_LEAD_MS (default 2000: the agents' discovery takes ≈ 0.05 s and the monitor has
# their tick-0 announcement within ≈ 0.4 s, even in the lab) ahead, kept in EPOCH_MS (Unix ms of
# tick 0).
EPOCH_MS=""
start_agents() {
  local scenario=$1 scale=$2 duration=$3 n=${4:-3} lead_ms=${EPOCH_LEAD_MS:-2000}
  EPOCH_MS=$(($(date +%s%3N) + lead_ms))
  local i
  for ((i = 0; i < n; ++i)); do
    start "agent$i" "$BIN/vehicle_agent" --scenario "$scenario" --vehicle "$i" \
      --time-scale "$scale" --duration "$duration" --epoch "$EPOCH_MS" "${DDS_ARGS[@]}"
  done
}

# restart_agent VEHICLE SCENARIO TIME_SCALE DURATION: agent VEHICLE killed with SIGKILL and a
# new one (agentVEHICLEb) started at once, without --epoch: it joins the running schedule.
restart_agent() {
  local v=$1
  kill -KILL "${PID_OF[agent$v]}"
  wait "${PID_OF[agent$v]}" 2>/dev/null || true
  log "agent $v killed"
  start "agent${v}b" "$BIN/vehicle_agent" --scenario "$2" --vehicle "$v" --time-scale "$3" \
    --duration "$4" "${DDS_ARGS[@]}"
}

# sleep_past_epoch MS: sleeps until MS milliseconds of wall clock after tick 0 (EPOCH_MS).
sleep_past_epoch() {
  sleep "$(awk -v e="$EPOCH_MS" -v d="$1" -v now="$(date +%s%3N)" \
    'BEGIN { s = (e + d - now) / 1000; printf "%.3f", (s > 0 ? s : 0) }')"
}

# free_port: a TCP port of the loopback that nothing listens on now (20000..59999, at random).
free_port() {
  local p i
  for i in $(seq 1 200); do
    p=$((20000 + RANDOM % 40000))
    [ -z "$(ss -Hltn "sport = :$p")" ] && { echo "$p"; return; }
  done
  fail "no free TCP port found"
}

# history_json: the stored changes of $WORK/alarms.sqlite, one JSON line each.
history_json() { "$BIN/host_console" history --db "$WORK/alarms.sqlite" --json; }

# count_json PATTERN: stored changes whose JSON line matches the extended regex.
count_json() { history_json | grep -cE "$1" || true; }

monitor_summary() { grep -o 'summary: .*' "$WORK/monitor.log" || true; }

# expect_paper_c_diagnoses: the history holds exactly the two diagnoses of DESIGN §7 (vehicle 1
# ir_front, vehicle 2 encoder_right; corrected ones counted too), listed in
# $WORK/diagnoses.jsonl.
expect_paper_c_diagnoses() {
  history_json | grep -E '"event":"diagnosis' >"$WORK/diagnoses.jsonl" || true
  cat "$WORK/diagnoses.jsonl"
  [ "$(wc -l <"$WORK/diagnoses.jsonl")" -eq 2 ] || fail "expected exactly the 2 diagnoses of paper C"
  grep -qE '"vehicle":1,"component":"ir_front"' "$WORK/diagnoses.jsonl" || fail "no vehicle 1 ir_front"
  grep -qE '"vehicle":2,"component":"encoder_right"' "$WORK/diagnoses.jsonl" ||
    fail "no vehicle 2 encoder_right"
}

# expect_communication_cleared: the history's last change of every communication alarm restores
# it (each vehicle that went silent was heard again); logs how many changes there were.
expect_communication_cleared() {
  history_json | jq -r 'select(.event == "communication_lost" or .event == "communication_restored") |
    "\(.alarm_id) \(.event)"' >"$WORK/comm.txt"
  log "communication changes in the history: $(wc -l <"$WORK/comm.txt")"
  awk '{ last[$1] = $2 } END { for (a in last) if (last[a] != "communication_restored") { print a; bad = 1 } exit bad }' \
    "$WORK/comm.txt" || fail "a communication alarm left raised: $(tail -n 3 "$WORK/comm.txt")"
}

# end_paper_c_run MONITOR_TIMEOUT: the monitor (within MONITOR_TIMEOUT s) and agents 0..2 end,
# both diagnoses of paper C reach the console's history (the monitor's reliable writer is
# acknowledged a moment later), then the console is stopped.
end_paper_c_run() {
  wait_exit monitor "$1"
  local i
  for i in 0 1 2; do wait_exit "agent$i" 20; done
  wait_until 20 "both diagnoses in the console's history" has_changes 2 '"event":"diagnosis"'
  kill -INT "${PID_OF[console]}"
  wait_exit console 10
}

# expect_history_is_published PUBLISHED: the history (dumped to $WORK/history.jsonl) holds
# exactly PUBLISHED changes, each (monitor run, alarm id, seq) once.
expect_history_is_published() {
  local published=$1 stored unique
  history_json >"$WORK/history.jsonl"
  stored=$(wc -l <"$WORK/history.jsonl")
  unique=$(jq -r '"\(.monitor_run) \(.alarm_id) \(.seq)"' "$WORK/history.jsonl" | sort -u | wc -l)
  log "published $published, stored $stored, unique $unique"
  [ "$stored" -eq "$published" ] || fail "stored $stored changes, the monitor published $published"
  [ "$unique" -eq "$stored" ] || fail "duplicated changes in the history"
}

# clock_ms: now, in milliseconds of the day (local time, as the services stamp their lines).
clock_ms() { date +%H:%M:%S.%3N | awk -F'[:.]' '{ print (($1 * 60 + $2) * 60 + $3) * 1000 + $4 }'; }
# logged_ms FILE REGEX: when the first line of a service's log FILE matching REGEX was written,
# in milliseconds of the day (its "%H:%M:%S.%e" stamp); empty if no line matches.
logged_ms() {
  grep -m1 -E "$2" "$1" | awk '{ split($1, a, /[:.]/); print ((a[1] * 60 + a[2]) * 60 + a[3]) * 1000 + a[4] }'
}
# ms_between FROM TO: TO − FROM in ms, both milliseconds of the day (across midnight too).
ms_between() { echo $(((($2 - $1) % 86400000 + 86400000) % 86400000)); }

# expect_caught_up_with AGENT_LOG RUN_CSV VEHICLE: a restarted agent caught up with the platoon
# in the state of the uninterrupted run RUN_CSV (`fdi simulate --out`), within 0.01 m of its
# position at the tick the agent says it caught up.
expect_caught_up_with() {
  local line tick position expected off
  line=$(grep -o "caught up with the platoon at tick [0-9]*: position [0-9.]* m" "$1") ||
    fail "the restarted agent did not catch up"
  tick=$(echo "$line" | awk '{ print $8 }' | tr -d :)
  position=$(echo "$line" | awk '{ print $10 }')
  expected=$(awk -F, -v k="$tick" -v v="$3" 'NR == 1 { for (c = 1; c <= NF; ++c) if ($c == "position_m") p = c }
    NR > 1 && $1 == k && $3 == v { print $p }' "$2")
  [ -n "$expected" ] || fail "no row of tick $tick, vehicle $3 in the simulated run"
  off=$(awk -v a="$position" -v b="$expected" 'BEGIN { d = a - b; if (d < 0) d = -d; printf "%.6f", d }')
  log "caught up at tick $tick: position $position m, uninterrupted run $expected m (off by $off m)"
  awk -v d="$off" 'BEGIN { exit !(d <= 0.01) }' ||
    fail "the restarted vehicle is $off m from the uninterrupted run's state (at most 0.01 m)"
}

# has_changes N [PATTERN]: at least N stored changes match PATTERN (for wait_until).
has_changes() { [ "$(count_json "${2:-.}")" -ge "$1" ]; }

# --- network lab (deploy/netlab.sh): each process on an emulated host of its own ---

# lab_up [AGENTS]: a lab named after this test's domain (removed at exit), hosts agent0..,
# monitor and console; the DDS profile becomes udp_only (shared memory would bypass the lab).
lab_require() {
  # Without root there are no network namespaces: the test is skipped (CTest SKIP_RETURN_CODE
  # 77), saying why, rather than failed or passed.
  if [ "$(id -u)" -ne 0 ] || ! command -v iptables >/dev/null 2>&1; then
    echo "SKIP [$TEST_NAME]: the lab needs root and iptables (deploy/setup.sh installs iptables)"
    exit 77
  fi
}

lab_up() {
  lab_require
  LAB="lab$DOMAIN"
  "$SRC/deploy/netlab.sh" up --name "$LAB" --agents "${1:-3}" --owner $$ >"$WORK/netlab.log" 2>&1 ||
    fail "netlab up failed: $(cat "$WORK/netlab.log")"
  PROFILE=udp_only
  DDS_ARGS=(--domain "$DOMAIN" --profile "$PROFILE")
  # netlab.sh exec ends in `exec ip netns exec`: the started pid is the process itself.
  ON=("$SRC/deploy/netlab.sh" exec --name "$LAB")
  log "lab $LAB: $("$SRC/deploy/netlab.sh" hosts --name "$LAB" | tr '\n' ' '); profile $PROFILE"
}

# lab_up_site FILE [NETLAB_UP_OPTIONS...]: a lab of one emulated host per host of the site
# inventory FILE, with its names and addresses (netlab.sh up --site; removed at exit).
lab_up_site() {
  lab_require
  LAB="lab$DOMAIN"
  "$SRC/deploy/netlab.sh" up --name "$LAB" --site "$1" "${@:2}" --owner $$ >"$WORK/netlab.log" 2>&1 ||
    fail "netlab up --site failed: $(cat "$WORK/netlab.log")"
  ON=("$SRC/deploy/netlab.sh" exec --name "$LAB")
  log "lab $LAB of $1: $("$SRC/deploy/netlab.sh" hosts --name "$LAB" | tr '\n' ' ')"
}

# netlab VERB ARGS...: the lab tool on this test's lab, its events logged in $WORK/netlab.log.
netlab() {
  "$SRC/deploy/netlab.sh" "$1" --name "$LAB" "${@:2}" >>"$WORK/netlab.log" 2>&1 ||
    fail "netlab $*: $(tail -n 1 "$WORK/netlab.log")"
}

# on HOST CMD...: CMD on the lab's HOST. For `start`, use ON=(...) instead (a function would run
# in a subshell, whose pid is not the process's): start NAME "${ON[@]}" HOST CMD...
on() { local host=$1; shift; "$SRC/deploy/netlab.sh" exec --name "$LAB" "$host" "$@"; }
ON=()

# lab_start_console NAME: the console on host `console`, no web page.
lab_start_console() {
  start "$1" "${ON[@]}" console "$BIN/host_console" --db "$WORK/alarms.sqlite" --status-every 1 --no-web \
    "${DDS_ARGS[@]}"
}

# lab_start_platoon SCENARIO TIME_SCALE DURATION [N]: the monitor on host `monitor`, agent i on
# host `agent<i>`, on a common epoch EPOCH_LEAD_MS (default 2500: across the lab's bridge the
# monitor had the agents' tick-0 announcement and clock within 0.4 s of their start,
# 2026-12-24) ahead (Unix ms of tick 0 in EPOCH_MS). LAB_POSITIONS=1: each agent writes its
# position where the lab's radio reads it (netlab.sh radio).
lab_start_platoon() {
  local scenario=$1 scale=$2 duration=$3 n=${4:-3} lead_ms=${EPOCH_LEAD_MS:-2500}
  start monitor "${ON[@]}" monitor "$BIN/rsu_monitor" --scenario "$scenario" --duration "$duration" \
    "${DDS_ARGS[@]}"
  EPOCH_MS=$(($(date +%s%3N) + lead_ms))
  local epoch=$EPOCH_MS i
  local position=()
  for ((i = 0; i < n; ++i)); do
    [ "${LAB_POSITIONS:-0}" = 1 ] && position=(--position-file "/run/fdi-netlab/$LAB/positions/agent$i")
    start "agent$i" "${ON[@]}" "agent$i" "$BIN/vehicle_agent" --scenario "$scenario" --vehicle "$i" \
      --time-scale "$scale" --duration "$duration" --epoch "$epoch" "${position[@]+"${position[@]}"}" "${DDS_ARGS[@]}"
  done
}

# no_duplicate_changes: every (alarm id, seq) is stored once, and the seqs of each alarm are
# 1, 2, ... without a gap (the store's unique key would hide a duplicate; a gap is a lost change).
no_duplicate_changes() {
  local pairs
  pairs=$(history_json | grep -o '"alarm_id":"[^"]*","state":"[a-z]*","seq":[0-9]*' |
    sed -E 's/"alarm_id":"([^"]*)","state":"[a-z]*","seq":([0-9]*)/\1 \2/' | sort -k1,1 -k2,2n)
  [ -z "$(echo "$pairs" | uniq -d)" ] || return 1
  echo "$pairs" | awk '$1 != id { id = $1; want = 1 } { if ($2 != want) bad = 1; want++ } END { exit bad }'
}
