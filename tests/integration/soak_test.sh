#!/usr/bin/env bash
# The soak script, short: `deploy/soak.sh --minutes 1` (20 vehicle agents at 100 Hz —
# 8 until 2026-12-23: with the kernel's 208 KiB UDP buffers the 2-core CI machine did not carry
# 20, 100 % of the frames incomplete; with the services' 4 MiB it does, docs/ROBUSTNESS.md —
# the monitor, the console with its history, the page in headless chromium) passes, with a CSV
# row for every process at every 10 s sample, the page's heap after a full garbage collection in
# page.csv, and the RSS plot; chromium's RSS is not judged in a run shorter than its warm-up (and
# the summary says so); then its failure paths: the same CSV judged with a bound of 0 fails
# whenever a process grew at all, a CSV whose console grows 30 MiB (or whose agent opens 20 more
# files, or whose page's heap grows 40 MiB, or whose page gains 100 event listeners) fails naming
# it and the figures, the CSV stretched to 14 minutes judges chromium from its 360-420 s baseline
# (a chromium grown 200 MiB in its last samples fails, nothing else), and two short
# 3-vehicle runs fail live, at once — one whose agent is killed, one whose monitor is stopped
# (SIGSTOP): each names the process, and leaves no process behind.
source "$(dirname "$0")/lib.sh"
build=$(dirname "$BIN")
soak=$SRC/deploy/soak.sh

# --- bad usage: status 2 and the reason ---
usage_refused() {  # usage_refused PATTERN ARGS...
  local pattern=$1 rc=0
  shift
  "$soak" "$@" >"$WORK/usage.log" 2>&1 || rc=$?
  if [ $rc -ne 2 ] || ! grep -q -- "$pattern" "$WORK/usage.log"; then
    fail "soak.sh $*: status $rc, expected 2 and '$pattern': $(cat "$WORK/usage.log")"
  fi
}
usage_refused "--minutes M is required" --no-build
usage_refused "no process kind 'browser'" --minutes 2 --max-rss-growth-mib browser=3
usage_refused "--vehicles takes 2..100" --minutes 2 --vehicles 1
help=$("$soak" --help)
[[ $help == *"Fails (exit 1"*"Default bounds (MiB)"* ]] || fail "soak.sh --help does not say when it fails and its bounds"

# --- the 1-minute soak ---
out=$WORK/soak
rc=0
"$soak" --minutes 1 --vehicles 20 --build-dir "$build" --no-build --domain "$DOMAIN" --out "$out" >"$WORK/soak.log" 2>&1 || rc=$?
cat "$WORK/soak.log"
[ $rc -eq 0 ] || fail "soak.sh --minutes 1 exited with status $rc"
csv=$out/soak.csv
[ "$(head -n 1 "$csv")" = "time_s,process,rss_kib,cpu_pct,fds,threads,db_bytes" ] || fail "CSV header: $(head -n 1 "$csv")"
# 20 agents, monitor, console, chromium, soak_page at t = 0, 10, ..., 60 s.
for p in rsu_monitor host_console chromium soak_page vehicle_agent_0 vehicle_agent_7 vehicle_agent_19; do
  n=$(grep -c ",$p," "$csv" || true)
  [ "$n" -eq 7 ] || fail "$n samples of $p, expected 7"
done
[ "$(tail -n +2 "$csv" | wc -l)" -eq $((7 * 24)) ] || fail "expected 7 × 24 rows"
awk -F, 'NR > 1 && ($3 <= 0 || $5 <= 0 || $6 <= 0) { exit 1 }' "$csv" || fail "a row without RSS, files or threads"
awk -F, 'NR > 1 && $1 > 0 && $4 == "" { exit 1 }' "$csv" || fail "a row after the first without CPU %"
[ "$(head -c 4 "$out/rss.png" | tail -c 3)" = PNG ] || fail "no rss.png"
# The page, after a full GC: a row per sample of the page driver (every 10 s, its own clock), a
# heap of JS + DOM, its listeners and one document.
page_csv=$out/page.csv
[ "$(head -n 1 "$page_csv")" = "time_s,page_heap_kib,js_heap_kib,dom_heap_kib,backing_store_kib,dom_nodes,event_listeners,documents" ] ||
  fail "page.csv header: $(head -n 1 "$page_csv")"
n=$(tail -n +2 "$page_csv" | wc -l)
[ "$n" -ge 5 ] || fail "$n rows in page.csv, expected at least 5"
awk -F, 'NR > 1 && !($2 > 1024 && $3 > 0 && $4 > 0 && $2 >= $3 + $4 && $6 > 0 && $7 > 0 && $8 == 1) { exit 1 }' "$page_csv" ||
  fail "a page.csv row without a heap, nodes, listeners or one document: $(cat "$page_csv")"
grep -qE "^page_heap +[0-9.]+ +[0-9.]+ +[+-][0-9.]+ +32 " "$out/summary.txt" || fail "no page_heap row in the summary"
grep -q "^soak: note chromium: RSS growth not judged: its baseline is the median over 360-375 s" "$out/summary.txt" ||
  fail "the 1-minute summary does not say that chromium's RSS is not judged"
db_end=$(tail -n 1 "$csv" | cut -d, -f7)
[ "$db_end" -gt 0 ] || fail "no history size in the CSV"
grep -q "history (alarms.sqlite + -wal)" "$out/summary.txt" || fail "no history growth in the summary"
changes=$("$BIN/host_console" history --db "$out/alarms.sqlite" --json | grep -c . || true)
[ "$changes" -gt 0 ] || fail "no alarm change reached the history"
# Vehicle 7's fault (40-70 s) is diagnosed only when the machine carried the 20 agents: a
# degraded run (the summary's WARNING: most frames incomplete) suppresses the alarms beside
# absent vehicles. The soak judges memory and endurance; the FDI is judged elsewhere.
if grep -q "WARNING" "$out/summary.txt"; then
  log "degraded run ($changes changes stored): the check of vehicle 7's fault is skipped"
else
  "$BIN/host_console" history --db "$out/alarms.sqlite" --json | grep -q '"vehicle":7' ||
    fail "the fault of vehicle 7 (40-70 s) is not in the history"
fi
# Nothing of it is left: no process started with its folder, no page driver on its URL.
left=$(grep -laF -- "$out/" /proc/[0-9]*/cmdline 2>/dev/null || true)
[ -z "$left" ] || fail "processes of the soak are left: $left"
page_url=$(sed -n 's/^open //p' "$out/page.log")
! pgrep -f "soak_page.mjs --url $page_url" >/dev/null || fail "the page driver on $page_url is left"

# --- the failure path of the bounds, on that CSV ---
rc=0
"$soak" --check "$csv" --build-dir "$build" --max-rss-growth-mib 0 >"$WORK/check0.log" 2>&1 || rc=$?
cat "$WORK/check0.log"
grew=$(awk '$4 ~ /^\+[0-9.]+$/ && $4 + 0 > 0 { n++ } END { print n + 0 }' "$WORK/check0.log")
if [ "$grew" -gt 0 ]; then
  [ $rc -eq 1 ] || fail "with a bound of 0 and $grew process(es) grown, --check exited $rc"
  grep -qE "^soak: FAIL [a-z_0-9]+: RSS grew [0-9.]+ MiB \(baseline [0-9.]+ MiB" "$WORK/check0.log" ||
    fail "no FAIL line naming the process and the figures"
else
  log "(no process grew at all in this run: a bound of 0 holds)"
fi
# fails_alone NAME CSV PATTERN: `--check CSV` exits 1 with a line matching PATTERN and no
# other FAIL line.
fails_alone() {
  local name=$1 rc=0
  "$soak" --check "$2" --build-dir "$build" >"$WORK/$name.log" 2>&1 || rc=$?
  cat "$WORK/$name.log"
  [ $rc -eq 1 ] || fail "$name: --check exited $rc, expected 1"
  grep -qE "$3" "$WORK/$name.log" || fail "$name: no line '$3'"
  [ "$(grep -c '^soak: FAIL' "$WORK/$name.log")" -eq 1 ] || fail "$name: more than one FAIL line"
}
# A console that grows 30 MiB in its last 3 samples: over the default bound of 24 MiB.
awk -F, -v OFS=, 'NR > 1 && $2 == "host_console" && $1 >= 40 { $3 += 30 * 1024 } { print }' "$csv" >"$WORK/grown.csv"
fails_alone grown "$WORK/grown.csv" "^soak: FAIL host_console: RSS grew 3[0-9][.][0-9] MiB .* > bound 24 MiB for host_console"
awk -F, -v OFS=, 'NR > 1 && $2 == "vehicle_agent_3" && $1 >= 40 { $5 += 20 } { print }' "$csv" >"$WORK/fds.csv"
rc=0
"$soak" --check "$WORK/fds.csv" --build-dir "$build" >"$WORK/fds.log" 2>&1 || rc=$?
if [ $rc -ne 1 ] || ! grep -qE "^soak: FAIL vehicle_agent_3: open files grew from [0-9]+ to [0-9]+ \(> 16 more\)" "$WORK/fds.log"; then
  fail "20 more files of agent 3 not failed: $(cat "$WORK/fds.log")"
fi

# The page's heap grown 40 MiB in its last samples, or 100 more event listeners: over the bounds
# (32 MiB, 64); --check reads page.csv beside the CSV.
judge_page() {  # judge_page NAME AWK-EDIT PATTERN: a copy of the run whose page.csv is edited
  mkdir -p "$WORK/$1"
  cp "$csv" "$WORK/$1/soak.csv"
  awk -F, -v OFS=, "$2" "$page_csv" >"$WORK/$1/page.csv"
  fails_alone "$1" "$WORK/$1/soak.csv" "$3"
}
# shellcheck disable=SC2016  # awk programs, expanded by awk
judge_page page_grown 'NR > 1 && $1 >= 40 { $2 += 40 * 1024 } { print }' \
  "^soak: FAIL page_heap: the page's live heap grew 4[0-9][.][0-9] MiB .* > bound 32 MiB"
# shellcheck disable=SC2016  # awk programs, expanded by awk
judge_page page_listeners 'NR > 1 && $1 >= 40 { $7 += 100 } { print }' \
  "^soak: FAIL page: event listeners grew from [0-9]+ to [0-9]+ \(> 64 more\)"
# Stretched ×12 (a 14-minute run: each sample at 12 t, held for 12 samples 10 s apart), chromium
# is judged from its 360-420 s baseline: as it is it passes or fails on its figures; grown
# 200 MiB from 480 s on it fails, and only it.
mkdir -p "$WORK/long"
{
  head -n 1 "$csv"
  awk -F, -v OFS=, 'NR > 1 { t = $1; for (i = 0; i < 12; ++i) { $1 = 12 * t + 10 * i; print } }' "$csv" |
    sort -t, -k1,1n -s
} >"$WORK/long/soak.csv"
"$soak" --check "$WORK/long/soak.csv" --build-dir "$build" >"$WORK/long.log" 2>&1 || true
grep -qE "^chromium +[0-9.]+ +[0-9.]+ +[+-][0-9.]+ +128 " "$WORK/long.log" || fail "chromium not judged over 14 minutes: $(cat "$WORK/long.log")"
! grep -q "note chromium" "$WORK/long.log" || fail "a 14-minute run still says chromium is not judged"
awk -F, -v OFS=, 'NR > 1 && $2 == "chromium" && $1 >= 480 { $3 += 200 * 1024 } { print }' "$WORK/long/soak.csv" >"$WORK/long/grown.csv"
fails_alone long_grown "$WORK/long/grown.csv" \
  "^soak: FAIL chromium: RSS grew [0-9.]+ MiB \(baseline [0-9.]+ MiB, median over 360-420 s"

# --- live failures: a killed agent, a stopped monitor ---
# Two 3-vehicle soaks at once, each on a DDS domain of its own (the killed one on the test's,
# the stalled one on the one soak.sh claims): they are independent, and together they take the
# time of one.
# short_run_start NAME [ARGS...]: a 3-vehicle soak of 1 minute in the background (SHORT_PID[NAME]).
declare -A SHORT_PID=()
short_run_start() {
  local name=$1
  shift
  "$soak" --minutes 1 --vehicles 3 --max-stall-s 10 --build-dir "$build" --no-build "$@" \
    --out "$WORK/$name" >"$WORK/$name.log" 2>&1 &
  SHORT_PID[$name]=$!
  PIDS+=("$!")
}
# short_run_act NAME ACTION: once the soak samples, ACTION on a service's pid (SHORT_ACTED[NAME]:
# when).
declare -A SHORT_ACTED=()
short_run_act() {
  wait_until 120 "the $1 soak sampling" grep -q "^soak:    0 s" "$WORK/$1.log"
  $2 "$WORK/$1"
  SHORT_ACTED[$1]=$SECONDS
}
# short_runs_wait NAME...: until each soak NAME has said FAIL and exited, polled together: it
# must say FAIL within 50 s of its action (a stall is judged at a sample, every 10 s, once no
# frame came for more than 10 s: up to 30 s after the last sample before it; each sample then
# waits 2 × 3 s for the stopped monitor's metrics; an idle run: 26 s) and exit within 90 s of it
# (its shutdown waits up to 10 s for the services and 15 s for the launcher, longer on a loaded
# machine).
declare -A SHORT_FAILED=() SHORT_EXITED=()
short_runs_wait() {
  local name pending=1 after
  while [ $pending -eq 1 ]; do
    pending=0
    for name in "$@"; do
      after=$((SECONDS - ${SHORT_ACTED[$name]}))
      if [ -z "${SHORT_FAILED[$name]:-}" ]; then
        if grep -q "^soak: FAIL" "$WORK/$name.log"; then SHORT_FAILED[$name]=$after; else
          [ $after -le 50 ] || fail "the $name soak said no FAIL within 50 s: $(tail -n 5 "$WORK/$name.log")"
          pending=1
        fi
      fi
      if [ -z "${SHORT_EXITED[$name]:-}" ]; then
        if ! kill -0 "${SHORT_PID[$name]}" 2>/dev/null; then SHORT_EXITED[$name]=$after; else
          [ $after -le 90 ] || fail "the $name soak did not exit within 90 s of the action"
          pending=1
        fi
      fi
    done
    [ $pending -eq 0 ] || sleep 0.5
  done
  for name in "$@"; do
    log "the $name soak said FAIL ${SHORT_FAILED[$name]} s after the action, exited after ${SHORT_EXITED[$name]} s"
  done
}
# short_run_check NAME PATTERN: the soak exited with status 1 naming the process (PATTERN), and
# left no process behind.
short_run_check() {
  local name=$1 pattern=$2 dir=$WORK/$1 pid=${SHORT_PID[$1]} rc=0
  wait "$pid" || rc=$?
  cat "$WORK/$name.log"
  [ $rc -eq 1 ] || fail "the $name soak exited with status $rc, expected 1"
  grep -qE "$pattern" "$WORK/$name.log" || fail "the $name soak did not say '$pattern'"
  # Nothing of it is left: no service of its logs folder, no page driver (nor its browser).
  local f url
  for f in "$dir"/launch/*.pid; do
    [ -f "$f" ] || continue
    ! kill -0 "$(cat "$f")" 2>/dev/null || fail "$(basename "$f" .pid) still runs after the $name soak"
  done
  url=$(sed -n 's/^open //p' "$dir/page.log")
  ! pgrep -f "soak_page.mjs --url $url" >/dev/null || fail "the page driver on $url is left after the $name soak"
}
kill_agent() { kill -KILL "$(cat "$1/launch/vehicle_agent_1.pid")"; }
stop_monitor() { kill -STOP "$(cat "$1/launch/rsu_monitor.pid")"; }
short_run_start killed --domain "$DOMAIN"
short_run_start stalled
short_run_act killed kill_agent
short_run_act stalled stop_monitor
short_runs_wait killed stalled
short_run_check killed "^soak: FAIL vehicle_agent_1 \(pid [0-9]+\) is gone at [0-9]+ s"
short_run_check stalled "^soak: FAIL rsu_monitor: no new frame for [0-9]+ s"
# shellcheck disable=SC2034  # lib.sh's
log "ok"
