#!/usr/bin/env bash
# Soak test: a platoon of N vehicles at HZ through the rsu_monitor and the
# host_console (SQLite history), with the console's web page open in headless chromium, for M
# minutes of wall time; every 10 s it samples each process and fails if memory or open files
# grow beyond a bound, a process dies or the pipeline stops making progress.
#
#   deploy/soak.sh --minutes M [--vehicles N] [--rate HZ] [--build-dir DIR] [--out DIR]
#                  [--max-rss-growth-mib X | KIND=X ...] [--max-fd-growth N] [--max-stall-s S]
#                  [--domain D] [--no-build]
#   deploy/soak.sh --check CSV [--max-rss-growth-mib X | KIND=X ...] [--max-fd-growth N]
#
# The run: deploy/launch_platoon.sh with a scenario made in OUT/scenario.yaml (N vehicles,
# default 20; period 1/HZ s, default 100 Hz; duration M minutes + 120 s so that it outlasts the
# soak; follower min(7, N-1)'s front range finder biased -0.08 m from 40 s to 70 s, so alarms are
# raised, stored and cleared), one vehicle_agent process per vehicle, --no-restart (a crash ends
# that process and fails the soak, instead of a restart hiding it), metrics on (Prometheus
# text of the monitor and the console on free loopback ports), the history in
# OUT/alarms.sqlite, the web console on a free loopback port, opened by deploy/lib/soak_page.mjs
# in headless chromium (playwright-core), which keeps the page live on its event stream and
# requests /api/history from the page every 10 s. The clock starts at the monitor's first
# frame; the run stops M minutes later (M may be fractional).
#
# Sampled every 10 s, for each vehicle_agent_I, rsu_monitor, host_console, chromium (every
# process of the browser summed: browser, zygotes, renderer, GPU, utilities) and soak_page (the
# node process driving it), from /proc/PID: VmRSS (status), CPU % of one core over the interval
# (utime+stime of stat), open files (entries of fd/), threads (status); and the history's size
# (alarms.sqlite + -wal). Written to OUT/soak.csv
# (time_s,process,rss_kib,cpu_pct,fds,threads,db_bytes; cpu_pct empty in the first row),
# OUT/progress.csv (time_s,frames,frames_incomplete,fleet_status,page_statuses), drawn by gnuplot
# into OUT/rss.png; the verdict in OUT/summary.txt. Logs: OUT/launcher.log, OUT/launch/,
# OUT/page.log. And what the page itself holds, measured by the page driver every 10 s after a
# full garbage collection (DevTools protocol), so that garbage awaiting collection is not
# counted: OUT/page.csv (time_s,page_heap_kib,js_heap_kib,dom_heap_kib,backing_store_kib,
# dom_nodes,event_listeners,documents; page_heap = the live JS heap + Blink's DOM heap +
# ArrayBuffer stores).
#
# Fails (exit 1, "soak: FAIL PROCESS: ..." with the figures) when:
#   - a process is gone (any sample), or the launcher or the page driver ended;
#   - no progress for S s (default 60): the monitor's fdi_monitor_frames_total, the console's
#     fdi_console_fleet_status_received_total or the page's received statuses did not increase
#     (60 s, not less: on the shared 2-core machine the console received as few as 0.13
#     FleetStatus/s of the monitor's 10/s; a hang shows as none at all);
#   - RSS grew beyond the bound of its kind: growth = median RSS of the last 3 samples minus the
#     baseline, the median RSS of the samples in [B, B + W) with W = min(60 s, run/4) and B =
#     max(W, the kind's warm-up) (minutes 1-2 of a long run; 30-60 s of a 2-minute one), so
#     start-up allocations (DDS discovery, the SQLite cache) are not counted. chromium warms up
#     for 360 s: its page keeps 330 s of trend for its plots (app.js RETAIN_S) and its renderer's
#     memory outside the JS heap (of what, not measured) rises over the first minutes (+78 to
#     +177 MiB in 2-minute runs, then level); a run that ends before 3 samples after 420 s
#     reports chromium's RSS, not judged (the page's heap below is judged in every run);
#   - the page's live heap (page_heap, after a full GC) grew beyond its bound, same baseline and
#     end as the processes without a warm-up, or its event listeners by more than 64;
#   - open files grew by more than N (default 16) from the same baseline to the same end.
# Default bounds (MiB) per kind, each well above the growth measured in healthy runs
# (docs/ROBUSTNESS.md, "Soak") plus allocator and cache slack, and below what a leak of one
# small allocation per sample or status reaches in an hour (100 Hz × 3600 s × 64 B ≈ 22 MiB
# for an agent): vehicle_agent 8, rsu_monitor 24, host_console 24 (glibc arenas
# of its HTTP workers, SQLite's page cache of ~2 MiB), chromium 128 (the summed processes' V8
# heaps and compositor tiles swing by tens of MiB between garbage collections), soak_page 32,
# page_heap 32 (the page's 330 s of trend fill it while the run is young).
# --max-rss-growth-mib X sets every kind, KIND=X one kind (repeatable; 0 fails on any growth).
#
# --check CSV: only the verdict on a soak.csv written before (the growth and file bounds; not
# deaths or stalls, which are judged live), and on the page.csv beside it when there is one:
# exit 0 or 1 with the same lines. It is how the
# failure path is tested (tests/integration/soak_test.sh: the 2-minute run's CSV with a bound of
# 0 must fail). The verdict is the program soak_verdict of the build (deploy/tools; built there
# first when missing, unless --no-build).
# --build-dir DIR (default build/): when it lacks vehicle_agent, rsu_monitor, host_console or
# soak_verdict, deploy/setup.sh is run and they are built there (cmake, Ninja); binaries present are used as
# they are (not rebuilt: run cmake --build first after a change). --no-build: never build (no
# setup.sh either). --out DIR (default out/soak): emptied of an earlier soak's files first.
# --domain D: the DDS domain (default: a free one of 100..230, taken under the lock the
# integration tests use, /tmp/fdi-test-domains, so a parallel test suite cannot hear it).
# Ctrl-C, SIGTERM, a failure or the end: every process it started is stopped (the launcher
# stops its own and removes their shared-memory files; leftovers are killed) and the domain's
# Fast DDS port files go. Exit status: 0 pass; 1 a check failed or a process could not start;
# 2 bad usage.
set -euo pipefail
# The whole script is one compound command, read before it runs: editing this file during a
# soak (an hour) cannot change the running one.
{
root=$(cd "$(dirname "$0")/.." && pwd)
minutes=""
vehicles=20
rate=100
build=$root/build
out=$root/out/soak
domain=""
no_build=0
check_csv=""
fd_bound=16
stall_s=60
interval=10
declare -A bound=([vehicle_agent]=8 [rsu_monitor]=24 [host_console]=24 [chromium]=128 [soak_page]=32 [page_heap]=32)
listener_bound=64
chromium_warmup_s=360

# shellcheck source=lib/script.sh
. "$root/deploy/lib/script.sh"
SCRIPT_NAME=soak
while [ $# -gt 0 ]; do
  case $1 in
    --minutes) need "$@"; minutes=$2; shift 2 ;;
    --vehicles) need "$@"; vehicles=$2; shift 2 ;;
    --rate) need "$@"; rate=$2; shift 2 ;;
    --build-dir) need "$@"; build=$2; shift 2 ;;
    --out) need "$@"; out=$2; shift 2 ;;
    --domain) need "$@"; domain=$2; shift 2 ;;
    --no-build) no_build=1; shift ;;
    --check) need "$@"; check_csv=$2; shift 2 ;;
    --max-fd-growth) need "$@"; fd_bound=$2; shift 2 ;;
    --max-stall-s) need "$@"; stall_s=$2; shift 2 ;;
    --max-rss-growth-mib)
      need "$@"
      if [[ $2 == *=* ]]; then
        k=${2%%=*} v=${2#*=}
        [ -n "${bound[$k]+x}" ] || bad_usage "--max-rss-growth-mib $2: no process kind '$k' (${!bound[*]})"
        is_number "$v" || bad_usage "--max-rss-growth-mib $2: expected MiB >= 0"
        bound[$k]=$v
      else
        is_number "$2" || bad_usage "--max-rss-growth-mib $2: expected MiB >= 0 (or KIND=MiB)"
        for k in "${!bound[@]}"; do bound[$k]=$2; done
      fi
      shift 2
      ;;
    -h|--help) usage; exit 0 ;;
    *) echo "soak: unknown argument $1" >&2; usage >&2; exit 2 ;;
  esac
done
is_count "$fd_bound" || bad_usage "--max-fd-growth takes a count >= 0, got '$fd_bound'"
{ is_count "$stall_s" && [ "$stall_s" -ge "$interval" ]; } ||
  bad_usage "--max-stall-s takes whole seconds >= $interval (the sampling period), got '$stall_s'"

# evaluate CSV [PAGE_CSV]: the growth verdict (deploy/tools/soak_verdict, its rules tested in
# tests/soak), one line per process and a FAIL line per violation; status 1 on a violation.
# Baseline: median of the samples in [B, B + W), W = min(60, T/4) with T the last sample's time,
# B = max(W, the kind's warm-up); end: median of the last 3 samples, all after the baseline's
# window (a kind whose warm-up the run does not outlast is reported, not judged). PAGE_CSV
# (page.csv): the page's heap and event listeners, judged the same way (warm-up 0).
evaluate() {
  local args=("$1") k
  [ -n "${2:-}" ] && args+=(--page-csv "$2")
  for k in "${!bound[@]}"; do args+=(--rss-bound "$k=${bound[$k]}"); done
  "$verdict" "${args[@]}" --max-fd-growth "$fd_bound" --max-listener-growth "$listener_bound" \
    --warm-up "chromium=$chromium_warmup_s"
}
# The verdict's program, built with the services (soak_verdict in BUILD/bin).
verdict=$build/bin/soak_verdict

if [ -n "$check_csv" ]; then
  [ -f "$check_csv" ] || bad_usage "no CSV file $check_csv"
  [ -z "$minutes" ] || bad_usage "--check judges a CSV written before: no --minutes"
  [ -x "$verdict" ] || [ $no_build -eq 1 ] || [ ! -f "$build/build.ninja" ] ||
    cmake --build "$build" --target soak_verdict >/dev/null
  [ -x "$verdict" ] || { echo "soak: no $verdict (build it: cmake --build BUILD --target soak_verdict; --build-dir BUILD)" >&2; exit 1; }
  page_csv=$(dirname "$check_csv")/page.csv
  [ -f "$page_csv" ] || page_csv=""
  evaluate "$check_csv" "$page_csv" && { echo "soak: pass (bounds from the CSV only: deaths and stalls are judged live)"; exit 0; }
  exit 1
fi

[ -n "$minutes" ] || bad_usage "--minutes M is required (--help)"
{ is_number "$minutes" && awk -v m="$minutes" 'BEGIN { exit !(m > 0 && m <= 1440) }'; } ||
  bad_usage "--minutes takes a number of minutes in (0, 1440], got '$minutes'"
is_count_in "$vehicles" 2 100 ||
  bad_usage "--vehicles takes 2..100, got '$vehicles'"
{ is_number "$rate" && awk -v r="$rate" 'BEGIN { exit !(r >= 1 && r <= 1000) }'; } ||
  bad_usage "--rate takes 1..1000 Hz, got '$rate'"
if [ -n "$domain" ]; then
  is_count_in "$domain" 0 232 || bad_usage "--domain takes 0..232, got '$domain'"
fi
run_s=$(awk -v m="$minutes" 'BEGIN { printf "%d", m * 60 + 0.5 }')
[ "$run_s" -ge 40 ] || bad_usage "--minutes $minutes is under 40 s: too short for a baseline"
period=$(awk -v r="$rate" 'BEGIN { printf "%.6g", 1 / r }')

bin=$build/bin
services=(vehicle_agent rsu_monitor host_console soak_verdict)
missing=0
for p in "${services[@]}"; do [ -x "$bin/$p" ] || missing=1; done
if [ $no_build -eq 0 ]; then
  [ -x "$root/deploy/setup.sh" ] && "$root/deploy/setup.sh"
  if [ $missing -eq 1 ]; then
    if [ ! -f "$build/build.ninja" ]; then
      echo "soak: configuring $build"
      cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
    fi
    echo "soak: building the services in $build (minutes the first time)"
    cmake --build "$build" -j"$(nproc)" --target "${services[@]}"
  fi
fi
for p in "${services[@]}"; do
  [ -x "$bin/$p" ] || { echo "soak: no $bin/$p (build it, or drop --no-build)" >&2; exit 1; }
done
for tool in node curl gnuplot /usr/bin/chromium; do
  command -v "$tool" >/dev/null || { echo "soak: $tool is not installed (deploy/setup.sh)" >&2; exit 1; }
done
[ -d "$root/services/host_console/web/node_modules/playwright-core" ] ||
  { echo "soak: playwright-core is not installed (deploy/setup.sh runs npm ci)" >&2; exit 1; }

mkdir -p "$out"
out=$(cd "$out" && pwd)
rm -rf "$out/launch"
rm -f "$out"/{soak.csv,page.csv,progress.csv,rss.dat,rss.png,summary.txt,launcher.log,page.log,scenario.yaml} \
  "$out"/alarms.sqlite{,-wal,-shm}
db=$out/alarms.sqlite
logs=$out/launch

# shellcheck source=lib/processes.sh
. "$root/deploy/lib/processes.sh"
own_domain=0
if [ -z "$domain" ]; then
  domain=$(claim_free_domain) ||
    { echo "soak: no free DDS domain in 100..230 ($FDI_DOMAIN_LOCK_DIR)" >&2; exit 1; }
  own_domain=1
fi
# free_port: a TCP port of the loopback that nothing listens on (nor on the next one).
free_port() {
  local p
  for _ in $(seq 200); do
    p=$((20000 + RANDOM % 40000))
    [ -z "$(ss -Hltn "sport = :$p or sport = :$((p + 1))")" ] && { echo "$p"; return; }
  done
  echo "soak: no free TCP port" >&2
  exit 1
}
http_port=$(free_port)
metrics_port=$(free_port)
while [ $((metrics_port - http_port)) -ge -1 ] && [ $((metrics_port - http_port)) -le 1 ]; do metrics_port=$(free_port); done
console_metrics=$((metrics_port + 1))

fault_vehicle=$((vehicles - 1 < 7 ? vehicles - 1 : 7))
cat >"$out/scenario.yaml" <<YAML
# Made by deploy/soak.sh: $vehicles vehicles at $rate Hz for the ${minutes}-minute soak (+120 s so
# that the platoon outlasts it); one fault that comes and goes, so alarms are stored and cleared.
name: soak
duration_s: $((run_s + 120))
period_s: $period
seed: 13
platoon:
  vehicles: $vehicles
faults:
  - {vehicle: $fault_vehicle, component: ir_front, kind: bias, value: -0.08, start_s: 40, end_s: 70}
YAML

launcher="" page=""
declare -A pid_of  # service name → pid (from the launcher's pid files)
chromium_seen=()
stopped=0
stop_all() {
  [ $stopped -eq 0 ] || return 0
  stopped=1
  trap - INT TERM
  # The page first (it closes its browser) and every service with SIGINT (a clean shutdown:
  # the monitor prints its summary, the launcher then ends by itself), then the launcher with
  # SIGTERM (it stops what is left and removes the shared-memory files); whatever is left after
  # that is killed.
  local p alive n
  [ -n "$page" ] && kill -TERM "$page" 2>/dev/null
  for n in "${!pid_of[@]}"; do kill -INT "${pid_of[$n]}" 2>/dev/null || true; done
  # (A stopped one — SIGSTOP, a debugger — must run to end.)
  for n in "${!pid_of[@]}"; do kill -CONT "${pid_of[$n]}" 2>/dev/null || true; done
  # until_gone TENTHS PID...: waits until every PID has ended, at most TENTHS × 0.1 s.
  until_gone() {
    local tenths=$1
    shift
    for _ in $(seq "$tenths"); do
      alive=0
      for p in "$@"; do kill -0 "$p" 2>/dev/null && alive=1; done
      [ $alive -eq 0 ] && return 0
      sleep 0.1
    done
  }
  until_gone 100 $page "${pid_of[@]+"${pid_of[@]}"}"
  [ -n "$launcher" ] && kill -TERM "$launcher" 2>/dev/null
  until_gone 150 $launcher
  for p in $page $launcher "${chromium_seen[@]+"${chromium_seen[@]}"}"; do kill -KILL "$p" 2>/dev/null || true; done
  local f
  for f in "$logs"/*.pid; do [ -f "$f" ] && { kill -KILL "$(cat "$f")" 2>/dev/null || true; }; done
  wait 2>/dev/null || true
  if [ $own_domain -eq 1 ]; then
    clean_dds_shm "$domain" all
    release_domain "$domain"
  else
    clean_dds_shm "$domain" unmapped
  fi
}
trap 'echo; echo "soak: stopping (signal)"; stop_all; exit 130' INT TERM
trap stop_all EXIT
fail() {
  echo "soak: FAIL $*" | tee -a "$out/summary.txt" >&2
  stop_all
  echo "soak: logs in $out (launcher.log, launch/, page.log)" >&2
  exit 1
}

echo "soak: $vehicles vehicles at $rate Hz for $minutes min (domain $domain), out $out"
"$root/deploy/launch_platoon.sh" "$out/scenario.yaml" --build-dir "$build" --no-build --no-restart \
  --domain "$domain" --db "$db" --http-port "$http_port" --metrics-port "$metrics_port" \
  --logs "$logs" >"$out/launcher.log" 2>&1 &
launcher=$!
url=http://127.0.0.1:$http_port/
# wait_for SECONDS WHAT CMD...: polls CMD every 0.2 s while the launcher runs.
wait_for() {
  local end=$((SECONDS + $1)) what=$2
  shift 2
  until "$@"; do
    kill -0 "$launcher" 2>/dev/null || fail "the launcher ended while waiting for $what: $(tail -n 5 "$out/launcher.log")"
    [ $SECONDS -lt $end ] || fail "no $what after $1 s"
    sleep 0.2
  done
}
# shellcheck disable=SC2317  # called through wait_for
http_ok() { curl -fsS -o /dev/null --max-time 2 "$1" 2>/dev/null; }
wait_for 60 "web console on $url" http_ok "${url}api/state"
node "$root/deploy/lib/soak_page.mjs" --url "$url" --period "$interval" >"$out/page.log" 2>&1 &
page=$!
# shellcheck disable=SC2317  # called through wait_for
page_live() { kill -0 "$page" 2>/dev/null || fail "the page driver ended: $(tail -n 3 "$out/page.log")"; grep -q '^live$' "$out/page.log"; }
wait_for 90 "live page in chromium" page_live
names=(rsu_monitor host_console)
for ((i = 0; i < vehicles; ++i)); do names+=("vehicle_agent_$i"); done
# shellcheck disable=SC2317  # called through wait_for
all_pid_files() { local n; for n in "${names[@]}"; do [ -s "$logs/$n.pid" ] || return 1; done; }
wait_for 60 "pid files of the $vehicles agents, the monitor and the console in $logs" all_pid_files
for n in "${names[@]}"; do pid_of[$n]=$(cat "$logs/$n.pid"); done

# metric PORT NAME: the sum of a metric's series in the Prometheus text of 127.0.0.1:PORT.
metric() {
  curl -fsS --max-time 3 "http://127.0.0.1:$1/metrics" 2>/dev/null |
    awk -v m="$2" '$1 == m || index($1, m "{") == 1 { s += $2; f = 1 } END { if (f) printf "%.0f\n", s }' || true
}
# shellcheck disable=SC2317  # called through wait_for
first_frame() { local f; f=$(metric "$metrics_port" fdi_monitor_frames_total); [ -n "$f" ] && [ "$f" -gt 0 ]; }
wait_for 180 "first frame of the monitor (tick 0 agreed by the $vehicles agents)" first_frame
echo "soak: platoon running; sampling every $interval s for $run_s s (web console $url)"

clk=$(getconf CLK_TCK)
# proc_table PID...: P_RSS[pid] (KiB), P_THREADS[pid], P_TICKS[pid] (utime+stime) of every
# PID alive (not a zombie), read by one awk: each /proc file whole, in one read (bash's read
# builtin re-reads a changing /proc file in pieces and can drop a line).
declare -A P_RSS P_THREADS P_TICKS
proc_table() {
  P_RSS=() P_THREADS=() P_TICKS=()
  local pid rss threads ticks
  while read -r pid rss threads ticks; do
    P_RSS[$pid]=$rss P_THREADS[$pid]=$threads P_TICKS[$pid]=$ticks
  done < <(awk 'BEGIN {
      for (i = 1; i < ARGC; ++i) {
        p = ARGV[i]; f = "/proc/" p "/status"; rss = 0; thr = 0; st = ""
        while ((getline l < f) > 0) {
          split(l, w, /[ \t]+/)
          if (w[1] == "VmRSS:") rss = w[2]; else if (w[1] == "Threads:") thr = w[2]; else if (w[1] == "State:") st = w[2]
        }
        close(f)
        if (st == "" || st == "Z") continue
        f = "/proc/" p "/stat"
        if ((getline l < f) <= 0) { close(f); continue }
        close(f)
        sub(/.*\) /, "", l); split(l, s, " ")
        print p, rss, thr, s[12] + s[13]
      }
    }' "$@")
}
# read_proc PID: R_RSS, R_TICKS, R_THREADS of PID from the last proc_table, R_FDS (entries of
# /proc/PID/fd); status 1 if it is gone.
read_proc() {
  local p=$1
  [ -n "${P_RSS[$p]+x}" ] || return 1
  R_RSS=${P_RSS[$p]} R_THREADS=${P_THREADS[$p]} R_TICKS=${P_TICKS[$p]} R_FDS=0
  local -a fd
  fd=("/proc/$p/fd/"*)
  [ -e "${fd[0]}" ] && R_FDS=${#fd[@]}
  return 0
}
# descendants PID: every process below PID (the browser's tree under the page driver).
descendants() {
  ps -e -o pid=,ppid= | awk -v root="$1" '
    { parent[$1] = $2 }
    END { for (p in parent) { q = parent[p]; while (q != "" && q != root && q > 1) q = parent[q]; if (q == root) print p } }'
}
declare -A last_ticks
# sample NAME PID...: one CSV row into rows (time t, wall now), the figures of PID... summed.
sample() {
  local name=$1 rss=0 ticks=0 fds=0 threads=0 p cpu="" n=0
  shift
  for p in "$@"; do
    read_proc "$p" || continue
    n=$((n + 1))
    rss=$((rss + R_RSS)) ticks=$((ticks + R_TICKS)) fds=$((fds + R_FDS)) threads=$((threads + R_THREADS))
  done
  [ $n -gt 0 ] || return 1
  if [ -n "$last_wall" ] && [ -n "${last_ticks[$name]:-}" ]; then
    cpu=$(awk -v d=$((ticks - last_ticks[$name])) -v w=$((now - last_wall)) -v c="$clk" \
      'BEGIN { printf "%.1f", d < 0 ? 0 : 100 * d / c / (w / 1e9) }')
  fi
  last_ticks[$name]=$ticks
  rows+="$t,$name,$rss,$cpu,$fds,$threads,$db_bytes"$'\n'
}
last_wall=""
echo "time_s,process,rss_kib,cpu_pct,fds,threads,db_bytes" >"$out/soak.csv"
echo "time_s,frames,frames_incomplete,fleet_status,page_statuses" >"$out/progress.csv"
echo "time_s,page_heap_kib,js_heap_kib,dom_heap_kib,backing_store_kib,dom_nodes,event_listeners,documents" >"$out/page.csv"
# page_field KEY LINE: the number of "KEY": in the page driver's JSON line (empty if none).
page_field() { sed -n "s/.*\"$1\":\([0-9.]*\).*/\1/p" <<<"$2"; }
kib() { [ -n "$1" ] && awk -v b="$1" 'BEGIN { printf "%.0f", b / 1024 }'; }
last_page_t=""
last_frames=-1 last_fleet=-1 last_page=-1
frames_at=0 fleet_at=0 page_at=0
t0=$(date +%s%N)
next=0
while :; do
  now=$(date +%s%N)
  t=$(((now - t0) / 1000000000))
  db_bytes=$(($(stat -c %s "$db" 2>/dev/null || echo 0) + $(stat -c %s "$db-wal" 2>/dev/null || echo 0)))
  kill -0 "$launcher" 2>/dev/null || fail "the launcher ended at $t s: $(tail -n 5 "$out/launcher.log")"
  kill -0 "$page" 2>/dev/null || fail "chromium: the page driver ended at $t s: $(tail -n 3 "$out/page.log")"
  rows=""
  mapfile -t browser_pids < <(descendants "$page")
  [ ${#browser_pids[@]} -gt 0 ] || fail "chromium: no browser process under the page driver at $t s"
  proc_table "${pid_of[@]}" "${browser_pids[@]}" "$page"
  for n in "${names[@]}"; do
    sample "$n" "${pid_of[$n]}" || fail "$n (pid ${pid_of[$n]}) is gone at $t s; its log: $(tail -n 3 "$logs/$n.log" 2>/dev/null || tail -n 3 "$out/launcher.log")"
  done
  for p in "${browser_pids[@]}"; do [[ " ${chromium_seen[*]-} " == *" $p "* ]] || chromium_seen+=("$p"); done
  sample chromium "${browser_pids[@]}" || fail "chromium: its processes are gone at $t s"
  sample soak_page "$page" || fail "soak_page (pid $page) is gone at $t s"
  printf '%s' "$rows" >>"$out/soak.csv"
  last_wall=$now
  # The page's own figures, after a full garbage collection: its newest line (once).
  page_line=$({ grep '^{' "$out/page.log" || true; } | tail -n 1)
  page_t=$(page_field t_s "$page_line")
  if [ -n "$page_t" ] && [ "$page_t" != "$last_page_t" ]; then
    last_page_t=$page_t
    echo "$t,$(kib "$(page_field page_heap_bytes "$page_line")"),$(kib "$(page_field js_heap_bytes "$page_line")"),$(kib "$(page_field dom_heap_bytes "$page_line")"),$(kib "$(page_field backing_store_bytes "$page_line")"),$(page_field dom_nodes "$page_line"),$(page_field event_listeners "$page_line"),$(page_field documents "$page_line")" >>"$out/page.csv"
  fi

  # Progress: the monitor's frames, the console's statuses, the page's statuses.
  frames=$(metric "$metrics_port" fdi_monitor_frames_total)
  incomplete=$(metric "$metrics_port" fdi_monitor_frames_incomplete_total)
  fleet=$(metric "$console_metrics" fdi_console_fleet_status_received_total)
  page_count=$({ grep -o '"status_count":[0-9]*' "$out/page.log" || true; } | tail -n 1 | cut -d: -f2)
  echo "$t,${frames:-},${incomplete:-},${fleet:-},${page_count:-}" >>"$out/progress.csv"
  [ -n "$frames" ] && [ "$frames" -gt "$last_frames" ] && { last_frames=$frames; frames_at=$t; }
  [ -n "$fleet" ] && [ "$fleet" -gt "$last_fleet" ] && { last_fleet=$fleet; fleet_at=$t; }
  [ -n "$page_count" ] && [ "$page_count" -gt "$last_page" ] && { last_page=$page_count; page_at=$t; }
  [ $((t - frames_at)) -le "$stall_s" ] ||
    fail "rsu_monitor: no new frame for $((t - frames_at)) s (fdi_monitor_frames_total ${last_frames} since $frames_at s; now '${frames:-no answer}')"
  [ $((t - fleet_at)) -le "$stall_s" ] ||
    fail "host_console: no new FleetStatus for $((t - fleet_at)) s (fdi_console_fleet_status_received_total ${last_fleet} since $fleet_at s; now '${fleet:-no answer}')"
  [ $((t - page_at)) -le "$stall_s" ] ||
    fail "chromium: the page received no status for $((t - page_at)) s (${last_page} statuses since $page_at s)"
  grep -q '^pageerror ' "$out/page.log" && fail "chromium: the page logged an error: $(grep -m 1 '^pageerror ' "$out/page.log")"
  printf 'soak: %4d s  frames %s  statuses %s (page %s)  history %s bytes\n' "$t" "${frames:-?}" \
    "${fleet:-?}" "${page_count:-?}" "$db_bytes"

  [ "$t" -lt "$run_s" ] || break
  next=$((next + interval))
  [ "$next" -le "$run_s" ] || next=$run_s
  wait_ns=$((t0 + next * 1000000000 - $(date +%s%N)))
  [ "$wait_ns" -le 0 ] || sleep "$(awk -v n="$wait_ns" 'BEGIN { printf "%.3f", n / 1e9 }')"
done
stop_all
summary=$(grep -o 'summary: .*' "$logs/rsu_monitor.log" | tail -n 1 || true)

# RSS over time: one column per process (MiB), the services and the browser above, the agents
# below.
awk -F, 'NR > 1 { if (!($2 in col)) { col[$2] = ++nc; name[nc] = $2 } if (!($1 in row)) { row[$1] = ++nr; tm[nr] = $1 }
  v[row[$1], col[$2]] = $3 / 1024 }
  END { printf "time_s"; for (c = 1; c <= nc; ++c) printf " %s", name[c]; print ""
        for (r = 1; r <= nr; ++r) { printf "%s", tm[r]; for (c = 1; c <= nc; ++c) printf " %s", ((r, c) in v) ? v[r, c] : "NaN"; print "" } }' \
  "$out/soak.csv" >"$out/rss.dat"
ncols=$(head -n 1 "$out/rss.dat" | wc -w)
gnuplot <<GP
set terminal pngcairo noenhanced size 1200,1200 font "sans,10"
set output "$out/rss.png"
set datafile separator whitespace
set key autotitle columnhead outside right
set grid
set xlabel "time since the first frame [s]"
set ylabel "RSS [MiB]"
set multiplot layout 3,1 title "deploy/soak.sh: $vehicles vehicles at $rate Hz, $minutes min ($(date -u +%Y-%m-%dT%H:%MZ)); RSS sampled every $interval s"
set title "chromium (VmRSS of all its processes summed: shared pages counted in each)"
plot "$out/rss.dat" using 1:$((ncols - 1)) with linespoints lw 2
set title "monitor, console, page driver (node)"
plot for [i=2:3] "$out/rss.dat" using 1:i with linespoints lw 2, \
     "$out/rss.dat" using 1:$ncols with linespoints lw 2
set title "vehicle agents (one line each)"
plot for [i=4:$((ncols - 2))] "$out/rss.dat" using 1:i with lines notitle
unset multiplot
GP

{
  echo "deploy/soak.sh --minutes $minutes --vehicles $vehicles --rate $rate: $(date -u +%Y-%m-%dT%H:%M:%SZ), $run_s s sampled every $interval s"
  echo "machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) at the end"
  echo "progress: $(tail -n 1 "$out/progress.csv") (time_s,frames,frames_incomplete,fleet_status,page_statuses)"
  [ -n "$summary" ] && echo "rsu_monitor $summary"
  # Rates between the first and the last sample, and over the last minute.
  awk -F, 'NR > 1 && $2 != "" { n++; t[n] = $1; f[n] = $2; inc[n] = $3; s[n] = $4; pg[n] = $5 }
    function rates(a, b, what) {
      if (b <= a || t[b] <= t[a]) return
      printf "%s (%g-%g s): %.1f frames/s (%.1f %% incomplete), %.2f FleetStatus/s at the console, %.2f statuses/s on the page\n",
        what, t[a], t[b], (f[b] - f[a]) / (t[b] - t[a]), (f[b] > f[a] ? 100 * (inc[b] - inc[a]) / (f[b] - f[a]) : 0),
        (s[b] - s[a]) / (t[b] - t[a]), (pg[b] - pg[a]) / (t[b] - t[a])
    }
    END { rates(2, n, "rates"); for (i = n; i > 1 && t[n] - t[i] < 60; --i); rates(i, n, "last minute") }' "$out/progress.csv"
} >>"$out/summary.txt"
last=$(tail -n 1 "$out/progress.csv")
awk -F, -v v="$vehicles" -v r="$rate" '$2 > 0 && $3 / $2 > 0.5 {
    printf "soak: WARNING %.1f %% of the frames incomplete (a vehicle'"'"'s sample missing): this machine did not carry %d agents at %g Hz; the figures are those of a degraded run\n", 100 * $3 / $2, v, r }' \
  <<<"$last" | tee -a "$out/summary.txt" >&2
rc=0
evaluate "$out/soak.csv" "$out/page.csv" >>"$out/summary.txt" || rc=1
cat "$out/summary.txt"
if [ $rc -ne 0 ]; then
  echo "soak: FAILED (bounds above; CSV $out/soak.csv, plot $out/rss.png)" >&2
  exit 1
fi
echo "soak: pass (CSV $out/soak.csv, plot $out/rss.png, summary $out/summary.txt)"
exit 0
}
