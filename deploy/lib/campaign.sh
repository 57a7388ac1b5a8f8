#!/usr/bin/env bash
# netlab campaign: one scenario over a grid of network impairments and seeds, every process on
# an emulated host of its own (deploy/netlab.sh, UDP only), and a table and plots of what the FDI
# did in each run. Run as `deploy/netlab.sh campaign [OPTIONS]` (root).
#
#   --scenario FILE      default deploy/scenarios/paper_c.yaml
#   --time-scale X       default 1: a network delay is wall-clock time, so at time-scale X
#                        it weighs X times as much against the FDI's simulated time constants
#   --duration S         simulated s, default 70 (paper C: faults at 28 and 53 s)
#   --seeds LIST         noise seeds, default: the scenario's own (e.g. 1,2,3)
#   --loss LIST          % random loss into the impaired host, default 0,5,20,40
#   --delay LIST         ms delay into the impaired host, default 0,20,100 (grid with --loss)
#   --burst LIST         ms mean fade of the loss (Gilbert–Elliott, netlab.sh impair --burst;
#                        0: independent loss per packet), default 0: a dimension of the grid
#   --impair HOST        the host the grid impairs: monitor (default), console, agent<i>
#   --jitter MS          ± ms on every delay but 0, default 5
#   --clock-offset LIST  ms of the wall clock of the --clock-host (netlab.sh clock, set before
#                        the run's processes start; negative: behind), default 0: a third
#                        dimension of the grid (loss × delay × clock offset)
#   --clock-host HOST    the host whose clock is off: monitor (default), console, agent<i>
#   --cut LIST           s of a cut of the last vehicle's host at --cut-at, default 5,30
#   --cut-at S           simulated s of the cuts, default 35
#   --partition-console S   the console's host cut off from all others for S s, default 30
#   --partition-at S     simulated s of the partition, default 20
#   --out DIR            default out/campaign-<time>; results.tsv, runs/, plots *.svg, table.md
#   --qos-variant V      every service takes the topic QoS variant V (e.g. best_effort: the
#                        sensor samples BEST_EFFORT; deploy/profiles/fdi_profiles.xml)
#   --build-dir DIR      default build (the services must be built: cmake --build build)
#   --name NAME          lab name, default fdicamp
#   An empty list (e.g. --cut "") leaves that part out.
#
# Each run: console, monitor, one agent per vehicle, agents agreeing on tick 0 by themselves;
# the impairment starts once the monitor hears every vehicle. Measured per run, against the
# same scenario and seed run offline (`fdi diagnose`, the reference): diagnoses right (as the
# reference's), false (any other) and corrected (provisional ones a later diagnosis replaced,
# not counted as false), communication alarms, detection delay (first alarm of a
# fault after its onset) and isolation delay (its diagnosis after its onset), sample → alarm
# latency p50/p99 (the console's reception − the sample's scheduled time from tick 0; one
# clock in the lab), frames incomplete, alarm changes published by the monitor and stored by
# the console. Exit status 0 (the table written), 1 failure, 2 bad usage.
set -euo pipefail

top=$(cd "$(dirname "$0")/../.." && pwd)
netlab=$top/deploy/netlab.sh
# shellcheck source=processes.sh
. "$top/deploy/lib/processes.sh"

scenario=$top/deploy/scenarios/paper_c.yaml
time_scale=1
duration=70
seeds=""
losses=0,5,20,40
delays=0,20,100
jitter=5
cuts=5,30
cut_at=35
partition_s=30
partition_at=20
out=""
build=$top/build
lab=fdicamp
domain=77
qos_variant=""
impair_host=monitor
clock_offsets=0
clock_host=monitor
bursts=0

# shellcheck source=script.sh
. "$top/deploy/lib/script.sh"
SCRIPT_NAME=campaign SCRIPT_USAGE_ON_ERROR=1
die() { echo "campaign: $*" >&2; exit 1; }
is_list() { [[ $1 =~ ^([0-9]+(\.[0-9]+)?(,[0-9]+(\.[0-9]+)?)*)?$ ]]; }
# is_signed_list X: numbers with an optional minus, comma-separated (-300,0,300).
is_signed_list() { [[ $1 =~ ^-?[0-9]+(\.[0-9]+)?(,-?[0-9]+(\.[0-9]+)?)*$ ]]; }

while [ $# -gt 0 ]; do
  case $1 in
    --scenario) scenario=$2; shift 2 ;;
    --time-scale) time_scale=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --seeds) seeds=$2; shift 2 ;;
    --loss) losses=$2; shift 2 ;;
    --delay) delays=$2; shift 2 ;;
    --burst) bursts=${2:-0}; shift 2 ;;
    --jitter) jitter=$2; shift 2 ;;
    --cut) cuts=$2; shift 2 ;;
    --cut-at) cut_at=$2; shift 2 ;;
    --partition-console) partition_s=$2; shift 2 ;;
    --partition-at) partition_at=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --build-dir) build=$(cd "$2" && pwd); shift 2 ;;
    --name) lab=$2; shift 2 ;;
    --qos-variant) qos_variant=$2; shift 2 ;;
    --impair) impair_host=$2; shift 2 ;;
    --clock-offset) clock_offsets=${2:-0}; shift 2 ;;
    --clock-host) clock_host=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) bad_usage "unknown option '$1'" ;;
  esac
done
[ -f "$scenario" ] || bad_usage "--scenario: no file '$scenario'"
for v in "$losses" "$delays" "$cuts" "$seeds" "$bursts"; do is_list "$v" || bad_usage "not a list of numbers: '$v'"; done
is_signed_list "$clock_offsets" || bad_usage "--clock-offset: not a list of numbers of ms: '$clock_offsets'"
for v in ${clock_offsets//,/ }; do
  awk -v x="$v" 'BEGIN { exit !(x <= 86400000 && -x <= 86400000) }' ||
    bad_usage "--clock-offset: $v ms is beyond ±86400000 (1 day)"
done
for v in "$time_scale" "$jitter" "$cut_at" "$partition_s" "$partition_at" ${duration:+"$duration"}; do
  is_number "$v" || bad_usage "not a number: '$v'"
done
[ "$(id -u)" -eq 0 ] || die "needs root (the lab's network namespaces)"
bin=$build/bin
for b in vehicle_agent rsu_monitor host_console fdi netlab_delay; do
  [ -x "$bin/$b" ] || die "no $bin/$b: build first (cmake --build ${build#"$top"/})"
done
command -v gnuplot >/dev/null 2>&1 || die "needs gnuplot (deploy/setup.sh installs gnuplot-nox)"
out=${out:-$top/out/campaign-$(date +%Y%m%d-%H%M%S)}
mkdir -p "$out/runs"
out=$(cd "$out" && pwd)
export FDI_BIN=$bin

n=$("$bin/vehicle_agent" --scenario "$scenario" --count-vehicles)
last=$((n - 1))
run_args=(--scenario "$scenario" ${duration:+--duration "$duration"})
IFS=, read -r -a seed_list <<<"${seeds:-default}"

# The runs: "KIND VALUE LOSS DELAY SEED CLOCK_MS BURST_MS" per line (KIND grid, cut or
# partition).
plan=()
IFS=, read -r -a clocks <<<"$clock_offsets"
IFS=, read -r -a burst_list <<<"$bursts"
for seed in "${seed_list[@]}"; do
  IFS=, read -r -a ls <<<"$losses"
  IFS=, read -r -a ds <<<"$delays"
  for l in "${ls[@]}"; do for d in "${ds[@]}"; do for c in "${clocks[@]}"; do
    for b in "${burst_list[@]}"; do
      # Bursts of no loss are the same run as without bursts: once.
      [ "$l" = 0 ] && [ "$b" != "${burst_list[0]}" ] && continue
      plan+=("grid - $l $d $seed $c $([ "$l" = 0 ] && echo 0 || echo "$b")")
    done
  done; done; done
  IFS=, read -r -a cs <<<"$cuts"
  for c in "${cs[@]}"; do plan+=("cut $c 0 0 $seed 0 0"); done
  [ "$partition_s" != 0 ] && plan+=("partition $partition_s 0 0 $seed 0 0")
done
[ ${#plan[@]} -gt 0 ] || bad_usage "nothing to run"

pids=()
cleanup() {
  local rc=$?
  stop_processes "${pids[@]+"${pids[@]}"}"
  "$netlab" down --name "$lab" >/dev/null 2>&1 || true
  exit $rc
}
trap cleanup EXIT
trap 'echo; echo "campaign: interrupted; the runs so far are in $out/results.tsv"; exit 130' INT TERM

"$netlab" up --name "$lab" --agents "$n" --owner $$ >"$out/netlab.log" 2>&1 ||
  die "netlab up failed: $(tail -n 3 "$out/netlab.log")"
"$netlab" hosts --name "$lab" | awk -v h="$impair_host" '$1 == h { f = 1 } END { exit !f }' ||
  bad_usage "--impair: no host '$impair_host' (hosts: $("$netlab" hosts --name "$lab" | awk '{printf "%s ", $1}'))"
"$netlab" hosts --name "$lab" | awk -v h="$clock_host" '$1 == h { f = 1 } END { exit !f }' ||
  bad_usage "--clock-host: no host '$clock_host' (hosts: $("$netlab" hosts --name "$lab" | awk '{printf "%s ", $1}'))"
dds=(--domain "$domain" --profile udp_only ${qos_variant:+--qos-variant "$qos_variant"})
on() { local h=$1; shift; "$netlab" exec --name "$lab" "$h" "$@"; }

# The offline reference of each seed: the faults' onsets and the diagnoses without a network.
reference() {
  local seed=$1 f=$out/runs/reference-$1
  [ -f "$f.diag" ] && return
  local seed_arg=()
  [ "$seed" != default ] && seed_arg=(--seed "$seed")
  "$bin/fdi" diagnose --scenario "$scenario" "${seed_arg[@]}" --events "$f.jsonl" --quiet \
    >"$f.log" 2>&1 || die "fdi diagnose failed: $(tail -n 2 "$f.log")"
  # "injected: vehicle 2 encoder_right gain 0.5 from 53 s" → "2 encoder_right 53"
  sed -nE 's/.*injected: vehicle ([0-9]+) ([a-z_]+) .* from ([0-9.]+) s.*/\1 \2 \3/p' "$f.log" >"$f.faults"
  grep '"event":"diagnosis"' "$f.jsonl" | sed -E 's/.*"vehicle":([0-9]+),"component":"([a-z_]+)".*/\1 \2/' |
    sort -u >"$f.diag" || true
}

json_num() { sed -nE "s/.*\"$1\":(-?[0-9.e+-]+).*/\1/p"; }
json_str() { sed -nE "s/.*\"$1\":\"([^\"]*)\".*/\1/p"; }

# run_one INDEX KIND VALUE LOSS DELAY SEED CLOCK_MS BURST_MS: one run; appends its row to
# results.tsv.
run_one() {
  local k=$1 kind=$2 value=$3 loss=$4 delay=$5 seed=$6 clock=$7 burst=$8 dir clock_on=0
  awk -v c="$clock" 'BEGIN { exit !(c != 0) }' && clock_on=1
  dir=$out/runs/$(printf %02d "$k")-$kind-$value-l$loss-d$delay-s$seed
  [ $clock_on -eq 1 ] && dir+="-c$clock"
  [ "$burst" != 0 ] && dir+="-b$burst"
  mkdir -p "$dir"
  reference "$seed"
  local seed_arg=()
  [ "$seed" != default ] && seed_arg=(--seed "$seed")
  "$netlab" heal --name "$lab" >>"$out/netlab.log" 2>&1
  # The clock applies to the processes started after it: set before any of the run's.
  if [ $clock_on -eq 1 ]; then
    "$netlab" clock --name "$lab" "$clock_host" --offset "$clock" >>"$out/netlab.log" 2>&1 ||
      die "netlab clock $clock_host --offset $clock failed: $(tail -n 1 "$out/netlab.log")"
  fi
  pids=()
  on console "$bin/host_console" --db "$dir/alarms.sqlite" --no-web --status-every 1 "${dds[@]}" \
    >"$dir/console.log" 2>&1 &
  pids+=($!)
  on monitor "$bin/rsu_monitor" "${run_args[@]}" "${seed_arg[@]}" "${dds[@]}" >"$dir/monitor.log" 2>&1 &
  local monitor=$!
  pids+=("$monitor")
  local i
  for ((i = 0; i < n; ++i)); do
    on "agent$i" "$bin/vehicle_agent" "${run_args[@]}" "${seed_arg[@]}" --vehicle "$i" \
      --time-scale "$time_scale" "${dds[@]}" >"$dir/agent$i.log" 2>&1 &
    pids+=($!)
  done
  # The impairment starts once the monitor hears every vehicle (the run, not discovery).
  local end=$((SECONDS + 60))
  until [ "$(grep -c "heard from at tick" "$dir/monitor.log" 2>/dev/null)" -ge "$n" ]; do
    [ $SECONDS -ge $end ] && { echo "  the monitor did not hear every vehicle within 60 s" >>"$dir/notes"; break; }
    kill -0 "$monitor" 2>/dev/null || break
    sleep 0.1
  done
  local epoch
  epoch=$(grep -ho 'tick 0 at [0-9]*' "$dir/agent0.log" | head -n 1 | awk '{print $4}' || true)
  [ -n "$epoch" ] || echo "  no tick 0 in vehicle 0's log: latency and cut times unknown" >>"$dir/notes"
  case $kind in
    grid)
      local args=()
      [ "$loss" != 0 ] && args+=(--loss "$loss")
      # Bursty loss: the fades' random draws seeded with the run's noise seed.
      [ "$loss" != 0 ] && [ "$burst" != 0 ] &&
        args+=(--burst "$burst" --seed "$([ "$seed" = default ] && echo 1 || echo "$seed")")
      [ "$delay" != 0 ] && args+=(--delay "$delay" --jitter "$jitter")
      if [ ${#args[@]} -gt 0 ]; then
        "$netlab" impair --name "$lab" "$impair_host" "${args[@]}" >>"$out/netlab.log" 2>&1 ||
          die "netlab impair $impair_host ${args[*]} failed: $(tail -n 1 "$out/netlab.log")"
      fi
      ;;
    cut | partition)
      [ -n "$epoch" ] || epoch=$(date +%s%3N)
      # At --cut-at simulated seconds for VALUE simulated seconds, on the agents' schedule.
      local host=agent$last at=$cut_at at_ms heal_ms
      [ "$kind" = partition ] && host=console at=$partition_at
      at_ms=$(awk -v e="$epoch" -v t="$at" -v s="$time_scale" 'BEGIN { printf "%.0f", e + t * 1000 / s }')
      heal_ms=$(awk -v a="$at_ms" -v v="$value" -v s="$time_scale" 'BEGIN { printf "%.0f", a + v * 1000 / s }')
      (
        while [ "$(date +%s%3N)" -lt "$at_ms" ]; do sleep 0.02; done
        if [ "$kind" = cut ]; then
          "$netlab" cut --name "$lab" "$host"
        else
          local h
          for h in $("$netlab" hosts --name "$lab" | awk '$1 != "console" {print $1}'); do
            "$netlab" partition --name "$lab" console "$h"
          done
        fi
        while [ "$(date +%s%3N)" -lt "$heal_ms" ]; do sleep 0.02; done
        "$netlab" heal --name "$lab" "$host"
      ) >>"$out/netlab.log" 2>&1 &
      pids+=($!)
      ;;
  esac
  local rc=0
  wait "$monitor" || rc=$?
  [ $rc -eq 0 ] || echo "  monitor exited with $rc" >>"$dir/notes"
  "$netlab" heal --name "$lab" >>"$out/netlab.log" 2>&1
  # The console has the monitor's changes once its reliable writer was acknowledged.
  local published stored
  published=$(grep -o 'summary: .*' "$dir/monitor.log" | grep -o ' alarms=[0-9]*' | cut -d= -f2 || true)
  end=$((SECONDS + 20))
  while :; do
    stored=$("$bin/host_console" history --db "$dir/alarms.sqlite" --json 2>/dev/null | wc -l)
    [ "$stored" -ge "${published:-0}" ] || [ $SECONDS -ge $end ] && break
    sleep 0.2
  done
  stop_processes "${pids[@]}"
  pids=()
  "$bin/host_console" history --db "$dir/alarms.sqlite" --json >"$dir/history.jsonl" 2>/dev/null || true
  row "$kind" "$value" "$loss" "$delay" "$seed" "$dir" "$epoch" "${published:-0}" "$stored" "$clock" "$burst" \
    >>"$out/results.tsv"
}

# row ...: the figures of one run, tab-separated (the header below).
row() {
  local kind=$1 value=$2 loss=$3 delay=$4 seed=$5 dir=$6 epoch=$7 published=$8 stored=$9 clock=${10}
  local burst=${11}
  local ref=$out/runs/reference-$seed summary incomplete frames
  summary=$(grep -o 'summary: .*' "$dir/monitor.log" || true)
  frames=$(echo "$summary" | grep -o 'frames=[0-9]*' | cut -d= -f2 || true)
  incomplete=$(echo "$summary" | grep -o 'incomplete=[0-9]*' | cut -d= -f2 || true)
  # A provisional diagnosis that a later one corrected (diagnosis_corrected names it) is not a
  # false one: it is counted as corrected.
  grep '"event":"diagnosis_corrected"' "$dir/history.jsonl" |
    sed -E 's/.*"corrects_vehicle":([0-9]+),"corrects_component":"([a-z_]+)".*/\1 \2/' |
    sort -u >"$dir/corrected" || true
  grep '"event":"diagnosis' "$dir/history.jsonl" |
    sed -E 's/.*"vehicle":([0-9]+),"component":"([a-z_]+)".*/\1 \2/' | sort |
    { if [ -s "$dir/corrected" ]; then grep -vxFf "$dir/corrected"; else cat; fi; } >"$dir/diag" || true
  local right false comm corrected missed
  right=$(sort -u "$dir/diag" | comm -12 - "$ref.diag" | wc -l)
  missed=$(($(wc -l <"$ref.diag") - right))
  false=$(grep -cvxFf "$ref.diag" "$dir/diag" || true)
  corrected=$(wc -l <"$dir/corrected")
  comm=$(grep -c '"event":"communication_lost"' "$dir/history.jsonl" || true)
  # Delays per fault of the reference: first raise at or after its onset on the fault's
  # vehicle or a spacing beside it (detection); its diagnosis (isolation).
  local det=() iso=() v c onset d
  while read -r v c onset; do
    d=$(grep '"event":"alarm_raised"' "$dir/history.jsonl" | awk -v o="$onset" -v v="$v" '
      { t = ""; if (match($0, /"t_s":[-0-9.e+]+/)) t = substr($0, RSTART + 6, RLENGTH - 6) + 0
        sp = -1; if (match($0, /"spacing":-?[0-9]+/)) sp = substr($0, RSTART + 10, RLENGTH - 10) + 0
        ve = -1; if (match($0, /"vehicle":-?[0-9]+/)) ve = substr($0, RSTART + 10, RLENGTH - 10) + 0
        near = (ve == v || sp == v || sp == v - 1)
        if (t != "" && t >= o && near && (best == "" || t < best)) best = t }
      END { if (best != "") printf "%.2f", best - o }' || true)
    det+=("${d:--}")
    d=$(grep '"event":"diagnosis' "$dir/history.jsonl" | grep "\"vehicle\":$v,\"component\":\"$c\"" |
      head -n 1 | json_num t_s | awk -v o="$onset" '{ printf "%.2f", $1 - o }' || true)
    iso+=("${d:--}")
  done <"$ref.faults"
  # Sample → alarm: the console's reception − the scheduled wall time of the sample's tick.
  local lat
  lat=$(awk -v e="${epoch:-0}" -v s="$time_scale" '
      match($0, /"t_s":[-0-9.e+]+/) { t = substr($0, RSTART + 6, RLENGTH - 6) + 0
        if (match($0, /"received_unix_ms":[0-9]+/)) { r = substr($0, RSTART + 19, RLENGTH - 19) + 0
          x[n++] = r - (e + t * 1000 / s) } }
      END { if (n == 0) { print "- -"; exit }
        for (i = 0; i < n; i++) for (j = i + 1; j < n; j++) if (x[j] < x[i]) { y = x[i]; x[i] = x[j]; x[j] = y }
        p50 = x[int(0.5 * (n - 1))]; p99 = x[int(0.99 * (n - 1) + 0.5)]
        printf "%.0f %.0f", p50, p99 }' "$dir/history.jsonl")
  # One column each, a value per fault of the reference joined by "/".
  local dets isos
  dets=$(IFS=/; echo "${det[*]:--}")
  isos=$(IFS=/; echo "${iso[*]:--}")
  printf '%s\t' "$kind" "$value" "$loss" "$delay" "$seed" "$right" "$false" "$comm" "$dets" "$isos" \
    "${lat% *}" "${lat#* }" "${incomplete:--}" "${frames:--}" "$published" "$stored"
  printf '%s\t%s\t%s\t%s\n' "$corrected" "$clock" "$burst" "$missed"
}

printf 'kind\tvalue\tloss_pct\tdelay_ms\tseed\tright\tfalse\tcomm_alarms\tdetect_s\tisolate_s\tlatency_p50_ms\tlatency_p99_ms\tincomplete\tframes\tpublished\tstored\tcorrected\tclock_offset_ms\tburst_ms\tmissed\n' >"$out/results.tsv"
total=${#plan[@]}
started=$SECONDS
cr='' nl='\n'
[ -t 1 ] && cr='\r' nl=
echo "campaign: $(basename "$scenario"), $n vehicles, time-scale $time_scale, ${duration:-all} s, $total runs; results in $out"
clock_note=""
[ "$clock_offsets" != 0 ] && clock_note=", clock offsets $clock_offsets ms on the $clock_host host"
echo "$(basename "$scenario") time-scale $time_scale duration ${duration:-all} jitter $jitter cut-at $cut_at partition-at $partition_at${qos_variant:+ qos-variant $qos_variant}; the grid impairs the $impair_host host$clock_note" >"$out/settings"
for ((k = 0; k < total; ++k)); do
  read -r kind value loss delay seed clock burst <<<"${plan[$k]}"
  done_s=$((SECONDS - started))
  eta=""
  [ $k -gt 0 ] && eta=", ~$(((total - k) * done_s / k)) s left"
  filled=$((30 * k / total))
  # A bar redrawn in place on a terminal, a line per run in a log.
  printf "$cr"'campaign: [%-30s] %d/%d %s%s%s'"$nl" "$(printf '%*s' "$filled" '' | tr ' ' '#')" "$k" \
    "$total" "$kind ${value/-/} loss $loss %$([ "$burst" = 0 ] || echo " in ${burst} ms fades") delay $delay ms seed $seed$([ "$clock" = 0 ] || echo " clock $clock ms")" "$eta" "    "
  run_one "$k" "$kind" "$value" "$loss" "$delay" "$seed" "$clock" "$burst"
done
printf "$cr"'campaign: [%-30s] %d/%d done in %d s%40s\n' "$(printf '%*s' 30 '' | tr ' ' '#')" "$total" "$total" \
  $((SECONDS - started)) ""

"$top/deploy/lib/campaign_report.sh" "$out"
echo "campaign: $out/table.md, $out/*.svg"
