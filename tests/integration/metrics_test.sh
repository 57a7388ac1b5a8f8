#!/usr/bin/env bash
# Prometheus metrics end to end: paper C (time-scale 10) with --metrics-port on the monitor and
# the console; the real Prometheus server (Debian `prometheus`) on loopback scrapes both every
# second, and its HTTP API must answer what the processes themselves say: the monitor's samples,
# frames, incomplete/late/duplicate counts and alarms equal to its summary line, the latency
# histogram counting every sample received, alarms by level (system and component nonzero),
# every published alarm change stored once by the console, every sample an agent published either
# received or counted lost (per vehicle), the DDS matches, `up` for both jobs.
# The exposers are read directly too, and a bad or taken --metrics-port is refused (status 2).
# Skipped (77) only where there is no prometheus binary (deploy/setup.sh installs it).
source "$(dirname "$0")/lib.sh"

PROMETHEUS=$(command -v prometheus || true)
if [ -z "$PROMETHEUS" ]; then
  echo "SKIP [$TEST_NAME]: no prometheus binary (Debian package prometheus; deploy/setup.sh installs it)"
  exit 77
fi
for tool in curl jq; do command -v $tool >/dev/null || fail "$tool is not installed (deploy/setup.sh)"; done
scenario=$SRC/deploy/scenarios/paper_c.yaml

# --- bad input: exit status 2 and a message naming the option ---
refused() {  # refused WHAT PATTERN CMD...: CMD exits 2 and prints PATTERN
  local what=$1 pattern=$2 rc=0
  shift 2
  timeout 20 "$@" >"$WORK/refused.log" 2>&1 || rc=$?
  [ $rc -eq 2 ] || fail "$what: exit status $rc, expected 2: $(cat "$WORK/refused.log")"
  grep -qE -- "$pattern" "$WORK/refused.log" || fail "$what: no '$pattern' in: $(cat "$WORK/refused.log")"
  log "$what: refused ($(grep -E -- "$pattern" "$WORK/refused.log" | head -n 1))"
}
refused "rsu_monitor --metrics-port 70000" "--metrics-port" \
  "$BIN/rsu_monitor" --scenario "$scenario" --metrics-port 70000 "${DDS_ARGS[@]}"
refused "host_console --metrics-port abc" "--metrics-port" \
  "$BIN/host_console" --db "$WORK/refused.sqlite" --no-web --metrics-port abc "${DDS_ARGS[@]}"

monitor_port=$(free_port)
console_port=$(free_port)
while [ "$console_port" = "$monitor_port" ]; do console_port=$(free_port); done
prom_port=$(free_port)
while [ "$prom_port" = "$monitor_port" ] || [ "$prom_port" = "$console_port" ]; do prom_port=$(free_port); done

# --- Prometheus on loopback, its own storage, scraping both every second ---
cat >"$WORK/prometheus.yml" <<YAML
global:
  scrape_interval: 1s
  scrape_timeout: 1s
scrape_configs:
  - job_name: monitor
    static_configs: [{targets: ["127.0.0.1:$monitor_port"]}]
  - job_name: console
    static_configs: [{targets: ["127.0.0.1:$console_port"]}]
YAML
start prometheus "$PROMETHEUS" --config.file="$WORK/prometheus.yml" \
  --storage.tsdb.path="$WORK/prometheus-data" --web.listen-address="127.0.0.1:$prom_port" \
  --log.level=warn
PROM_URL="http://127.0.0.1:$prom_port"
prom_ready() { curl -fsS "$PROM_URL/-/ready" >/dev/null 2>&1; }
wait_until 30 "Prometheus to be ready on 127.0.0.1:$prom_port" prom_ready

# prom QUERY: the value of the query's first result ("" if none).
prom() {
  curl -fsS -G "$PROM_URL/api/v1/query" --data-urlencode "query=$1" |
    jq -r 'if .status == "success" then (.data.result[0].value[1] // "") else error(.error) end'
}
prom_is() { [ "$(prom "$1")" = "$2" ]; }

# --- the run: the console and the monitor with metrics; the monitor stays after the last tick
# (--forever, no silence alarm for the agents that finished) so that its final counts are scraped
start "console" "$BIN/host_console" --db "$WORK/alarms.sqlite" --status-every 5 --no-web \
  --metrics-port "$console_port" "${DDS_ARGS[@]}"
wait_until 20 "the console's metrics" grep -q "metrics: http://127.0.0.1:$console_port/metrics" \
  "$WORK/console.log"
# A second exposer on the console's port: refused, naming the port.
refused "a taken --metrics-port" "--metrics-port $console_port: cannot listen on 127.0.0.1:$console_port \(is the port taken\?\)" \
  "$BIN/host_console" --db "$WORK/second.sqlite" --no-web --exit-after 5 \
  --metrics-port "$console_port" "${DDS_ARGS[@]}"

MONITOR_ARGS=(--metrics-port "$monitor_port" --forever --silence-timeout 30)
start_platoon "$scenario" 10 58
wait_until 30 "both scrape targets up" prom_is 'sum(up{job=~"monitor|console"})' 2
log "Prometheus on 127.0.0.1:$prom_port scrapes the monitor (:$monitor_port) and the console (:$console_port)"
for i in 0 1 2; do wait_exit "agent$i" 90; done

# The exposers themselves, in the text format.
curl -fsS "http://127.0.0.1:$monitor_port/metrics" >"$WORK/monitor_metrics.txt" ||
  fail "GET /metrics of the monitor failed"
curl -fsS "http://127.0.0.1:$console_port/metrics" >"$WORK/console_metrics.txt" ||
  fail "GET /metrics of the console failed"
for series in 'fdi_monitor_samples_total{platoon="0",vehicle="0"}' 'fdi_monitor_samples_total{platoon="0",vehicle="2"}' \
  'fdi_monitor_frames_incomplete_total{platoon="0"}' 'fdi_monitor_sample_latency_seconds_bucket{platoon="0",vehicle="1",le="0.005"}' \
  'fdi_monitor_samples_bridged_total{platoon="0"}' 'fdi_monitor_dds_matched_readers{topic="fdi/alarm"}'; do
  grep -qF "$series " "$WORK/monitor_metrics.txt" || fail "the monitor's /metrics has no $series"
done
grep -q '^# TYPE fdi_monitor_sample_latency_seconds histogram' "$WORK/monitor_metrics.txt" ||
  fail "no latency histogram"
grep -qF 'fdi_console_alarms_stored_total ' "$WORK/console_metrics.txt" ||
  fail "the console's /metrics has no fdi_console_alarms_stored_total"

# The counts are final once the last frame is released and two scrapes agree.
stable() {
  local a b
  a=$(prom 'sum(fdi_monitor_samples_total) + sum(fdi_monitor_sample_latency_seconds_count) + sum(fdi_console_alarms_stored_total) + sum(fdi_monitor_frames_total)')
  sleep 2.5
  b=$(prom 'sum(fdi_monitor_samples_total) + sum(fdi_monitor_sample_latency_seconds_count) + sum(fdi_console_alarms_stored_total) + sum(fdi_monitor_frames_total)')
  [ -n "$a" ] && [ "$a" = "$b" ]
}
wait_until 30 "the scraped counts to settle after the run" stable

p_samples=$(prom 'sum(fdi_monitor_samples_total)')
p_frames=$(prom 'sum(fdi_monitor_frames_total)')
p_incomplete=$(prom 'sum(fdi_monitor_frames_incomplete_total)')
p_late=$(prom 'sum(fdi_monitor_samples_late_total)')
p_duplicate=$(prom 'sum(fdi_monitor_samples_duplicate_total)')
p_lost=$(prom 'sum(fdi_monitor_samples_lost_total)')
p_bridged=$(prom 'sum(fdi_monitor_samples_bridged_total)')
p_observed=$(prom 'sum(fdi_monitor_sample_latency_seconds_count)')
p_alarms=$(prom 'sum(fdi_monitor_alarms_published_total)')
p_system=$(prom 'sum(fdi_monitor_alarms_published_total{level="system"})')
p_component=$(prom 'sum(fdi_monitor_alarms_published_total{level="component"})')
p_stored=$(prom 'sum(fdi_console_alarms_stored_total)')
p_console_system=$(prom 'sum(fdi_console_alarms_received_total{level="system"})')
p_p50=$(prom 'histogram_quantile(0.5, sum by (le) (fdi_monitor_sample_latency_seconds_bucket))')
p_sample_writers=$(prom 'max_over_time(fdi_monitor_dds_matched_writers{topic="fdi/sensor_sample"}[5m])')
p_console_alarm_writers=$(prom 'fdi_console_dds_matched_writers{topic="fdi/alarm"}')
p_up=$(prom 'sum(up{job=~"monitor|console"})')
accounted_by_vehicle=()
for i in 0 1 2; do
  accounted_by_vehicle[i]=$(prom "sum(fdi_monitor_samples_total{vehicle=\"$i\"}) + sum(fdi_monitor_samples_late_total{vehicle=\"$i\"}) + sum(fdi_monitor_samples_duplicate_total{vehicle=\"$i\"}) + sum(fdi_monitor_samples_lost_total{vehicle=\"$i\"})")
done
log "Prometheus: samples=$p_samples frames=$p_frames incomplete=$p_incomplete late=$p_late duplicate=$p_duplicate lost=$p_lost bridged=$p_bridged latency_observed=$p_observed p50=${p_p50}s alarms=$p_alarms (system $p_system, component $p_component) console_stored=$p_stored matched_sample_writers=$p_sample_writers up=$p_up"
stored_rows=$(history_json | wc -l)

kill -INT "${PID_OF[monitor]}"
wait_exit monitor 20
summary=$(monitor_summary)
log "$summary"
grep -o 'network: vehicle .*' "$WORK/monitor.log" | while read -r line; do log "$line"; done
[[ $summary =~ frames=([0-9]+)\ incomplete=([0-9]+)\ empty=[0-9]+\ skipped_ticks=[0-9]+\ samples=([0-9]+)\ late=([0-9]+)\ duplicate=([0-9]+)\ unknown=([0-9]+)\ foreign_writer=([0-9]+)\ invalid=([0-9]+)\ ahead=[0-9]+\ unscheduled=[0-9]+\ bridged=([0-9]+)\ suppressed=([0-9]+)\ alarms=([0-9]+)\ lost=([0-9]+) ]] ||
  fail "no monitor summary"
s_frames=${BASH_REMATCH[1]} s_incomplete=${BASH_REMATCH[2]} s_samples=${BASH_REMATCH[3]}
s_late=${BASH_REMATCH[4]} s_duplicate=${BASH_REMATCH[5]} s_invalid=${BASH_REMATCH[8]}
s_bridged=${BASH_REMATCH[9]} s_alarms=${BASH_REMATCH[11]} s_lost=${BASH_REMATCH[12]}

same() { [ "$2" = "$3" ] || fail "$1: Prometheus says '$2', the monitor's summary $3"; }
same "samples" "$p_samples" "$s_samples"
same "frames" "$p_frames" "$s_frames"
same "incomplete frames" "$p_incomplete" "$s_incomplete"
same "late samples" "$p_late" "$s_late"
same "duplicate samples" "$p_duplicate" "$s_duplicate"
same "lost samples" "$p_lost" "$s_lost"
same "bridged samples" "$p_bridged" "$s_bridged"
same "alarm changes" "$p_alarms" "$s_alarms"
# Every sample received from its owner has its latency observed.
same "latency observations" "$p_observed" "$((s_samples + s_late + s_duplicate + s_invalid))"
{ [ "$s_frames" -gt 0 ] && [ "$s_frames" -le 5800 ]; } || fail "$s_frames frames of the 5800 ticks"
# The loss accounting end to end: every sample an agent published was received by the monitor
# (accepted, late or duplicate) or counted lost from the gaps of its numbering — per vehicle.
[ "$s_invalid" -eq 0 ] || fail "$s_invalid invalid samples in a clean run"
for i in 0 1 2; do
  published=$(grep -o "vehicle $i finished after [0-9]* samples" "$WORK/agent$i.log" | grep -o '[0-9]* samples' | cut -d' ' -f1)
  [ -n "$published" ] || fail "agent $i did not say how many samples it published"
  accounted=${accounted_by_vehicle[$i]}
  [ "$accounted" = "$published" ] ||
    fail "vehicle $i: Prometheus accounts for $accounted samples (received + lost), the agent published $published"
done
log "every published sample accounted for: received or lost (${accounted_by_vehicle[*]})"
# Every change the monitor published is stored once by the console.
same "changes stored by the console" "$p_stored" "$s_alarms"
[ "$stored_rows" -eq "$s_alarms" ] || fail "the console's history has $stored_rows rows, the monitor published $s_alarms"
[ "${p_system:-0}" -gt 0 ] || fail "no system-level alarm counted"
[ "${p_component:-0}" -gt 0 ] || fail "no component-level alarm counted"
[ "${p_console_system:-0}" -gt 0 ] || fail "the console counted no system-level alarm received"
# One host: the one-way latency is exact (one clock); its median is a fraction of a millisecond
# on an idle machine, a few on a busy one — in seconds, not ms or ns.
awk -v p="$p_p50" 'BEGIN { exit !(p > 0 && p < 0.05) }' || fail "median sample latency ${p_p50} s"
same "matched sample writers (the three agents)" "$p_sample_writers" 3
same "alarm writers matched to the console" "$p_console_alarm_writers" 1
same "targets up" "$p_up" 2

kill -INT "${PID_OF[console]}"
wait_exit console 10
# (The diagnoses themselves are scenario_c's to check: this test's promise is the metrics.)
log "ok"
