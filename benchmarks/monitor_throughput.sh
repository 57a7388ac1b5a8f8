#!/usr/bin/env bash
# Monitor throughput harness (not a test; docs/PERFORMANCE.md). For each load point — P
# platoons of N vehicles at 100 Hz × time-scale S, each published by its platoon_publisher
# process, served by one monitor (with P > 1 a monitor of a fleet, rsu_monitor --fleet) —
# it runs, in the same run and beside each other, the real rsu_monitor and a bare Fast DDS
# subscriber of fdi/sensor_sample with the same QoS (bare_subscriber), plus a console-like
# subscriber that times every alarm (latency_harness alarms). It prints per point: samples/s
# offered and taken, frames complete / incomplete, CPU per sample of the monitor and of the
# bare subscriber and their ratio, sample → alarm latency p50 / p99; then a table, and last:
#   monitor/bare CPU per sample: R at S samples/s
# for the heaviest load at which every frame was complete.
#
#   benchmarks/monitor_throughput.sh [BUILD_DIR] [--quick] [--seconds W] [--points LIST]
#       [--roadside scan|truth] [--qos-variant V] [--csv FILE] [--plot FILE.png] [--logs DIR]
#       [-- EXTRA MONITOR OPTIONS]
# --quick: three load points of 15 s (a few minutes). --points: N×S pairs (one platoon) or
# P×N×S triples (P platoons), e.g. 10x1,100x2,4x20x1.
# --seconds: wall seconds of load per point (default 30). --csv: one row per point.
# --plot: CPU per sample (monitor, bare) and incomplete frames against the offered load (gnuplot).
# --logs: keep every process's log there (DIR/POINT/*.log; default: removed at the end).
# --roadside: the monitor's spacings from one fdi/roadside_scan per tick (scan, default) or from
# every vehicle's fdi/vehicle_truth (truth: the emulation the agents' platoons use).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
usage() { sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//'; }
build=$root/build
quick=0 seconds="" points="" variant=() csv="" plot="" logs="" roadside=scan monitor_extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1 ;;
    --seconds) seconds=${2:?--seconds needs a value}; shift ;;
    --points) points=${2:?--points needs a value}; shift ;;
    --qos-variant) variant=(--qos-variant "${2:?--qos-variant needs a value}"); shift ;;
    --csv) csv=${2:?--csv needs a file}; shift ;;
    --logs) logs=${2:?--logs needs a folder}; shift ;;
    --plot) plot=${2:?--plot needs a file}; shift ;;
    --roadside) roadside=${2:?--roadside needs scan or truth}; shift ;;
    -h | --help) usage; exit 0 ;;
    --) shift; monitor_extra=("$@"); break ;;
    -*) echo "monitor_throughput: unknown option $1" >&2; usage >&2; exit 2 ;;
    *) build=$1 ;;
  esac
  shift
done
case "$roadside" in scan | truth) ;; *)
  echo "monitor_throughput: --roadside is scan or truth, not '$roadside'" >&2; exit 2 ;;
esac
if [ $quick -eq 1 ]; then
  points=${points:-10x1,40x1,80x1}
  seconds=${seconds:-15}
else
  points=${points:-10x1,20x1,40x1,60x1,80x1,100x1,100x1.25}
  seconds=${seconds:-30}
fi
{ [[ "$seconds" =~ ^[0-9]+$ ]] && [ "$seconds" -ge 5 ]; } ||
  { echo "monitor_throughput: --seconds must be a whole number ≥ 5, not '$seconds'" >&2; exit 2; }
IFS=, read -r -a point_list <<<"$points"
for p in "${point_list[@]}"; do
  { [[ "$p" =~ ^(([0-9]+)x)?([0-9]+)x([0-9]+(\.[0-9]+)?)$ ]] && [ "${BASH_REMATCH[3]}" -ge 2 ] &&
    [ "${BASH_REMATCH[2]:-1}" -ge 1 ]; } ||
    { echo "monitor_throughput: a point is [PLATOONSx]VEHICLESxTIME_SCALE with ≥ 2 vehicles and ≥ 1 platoon, not '$p'" >&2; exit 2; }
done
if [ -n "$plot" ]; then
  command -v gnuplot >/dev/null || { echo "monitor_throughput: --plot needs gnuplot (deploy/setup.sh)" >&2; exit 2; }
fi
bin=$build/bin
cmake --build "$build" --target rsu_monitor platoon_publisher bare_subscriber latency_harness >/dev/null
out=$(mktemp -d "${TMPDIR:-/tmp}/monitor_throughput.XXXXXX")
pids=()
stop_all() {
  for p in "${pids[@]+"${pids[@]}"}"; do kill -INT "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap 'stop_all; if [ -n "$logs" ]; then mkdir -p "$logs" && cp -r "$out"/. "$logs"/; fi; rm -rf "$out"' EXIT
domain=$((150 + $$ % 50))
dds=(--domain "$domain" "${variant[@]+"${variant[@]}"}")
echo "monitor_throughput: $(nproc) cores, domain $domain, ${seconds} s per point," \
  "QoS ${variant[1]:-built-in (reliable)}, roadside $roadside, points $points"

# The scenario of a point: N vehicles at 100 Hz, long enough for the warm-up and `seconds` of
# load; follower 1's front IR reads 8 cm short every other second from 6 s (alarms to time).
write_scenario() {
  local n=$1 duration=$2 f=$3 t
  {
    echo "name: throughput_$n"
    echo "duration_s: $duration"
    echo "period_s: 0.01"
    echo "seed: 5"
    echo "platoon:"
    echo "  vehicles: $n"
    echo "faults:"
    for ((t = 6; t + 1 < duration; t += 2)); do
      echo "  - {vehicle: 1, component: ir_front, kind: bias, value: -0.08, start_s: $t, end_s: $((t + 1))}"
    done
  } >"$f"
}

# The rows go to --csv, or for --plot alone to a file of the run's own.
[ -n "$csv" ] || [ -z "$plot" ] || csv=$out/points.csv
field() { grep -o "$1=[^ ]*" <<<"$2" | head -n1 | cut -d= -f2; }
[ -z "$csv" ] || echo "platoons,vehicles,time_scale,offered_per_s,taken_per_s,frames,incomplete,monitor_us,bare_us,ratio,bare_lost,alarm_p50_us,alarm_p99_us" >"$csv"
rows=()
best=""
for p in "${point_list[@]}"; do
  [[ "$p" =~ ^(([0-9]+)x)?([0-9]+)x([0-9.]+)$ ]]
  np=${BASH_REMATCH[2]:-1} n=${BASH_REMATCH[3]} scale=${BASH_REMATCH[4]}
  # Simulated seconds: the load's wall seconds × scale, plus the 5 s warm-up.
  duration=$(awk -v s="$seconds" -v k="$scale" 'BEGIN { printf "%d", s * k + 6 }')
  scenario=$out/throughput_$n.yaml
  write_scenario "$n" "$duration" "$scenario"
  log=$out/$p
  mkdir -p "$log"
  pids=()
  if [ "$np" -eq 1 ]; then
    served=(--scenario "$scenario")
  else
    {
      echo "platoons:"
      for ((k = 0; k < np; ++k)); do echo "  - {platoon: $k, scenario: $scenario}"; done
    } >"$log/fleet.yaml"
    served=(--fleet "$log/fleet.yaml")
  fi
  "$bin/rsu_monitor" "${served[@]}" --roadside "$roadside" "${dds[@]}" "${monitor_extra[@]+"${monitor_extra[@]}"}" \
    >"$log/monitor.log" 2>&1 &
  monitor=$!
  pids+=("$monitor")
  "$bin/bare_subscriber" --idle 3 --platoons "$np" "${dds[@]}" >"$log/bare.log" 2>&1 &
  bare=$!
  pids+=("$bare")
  wall=$(awk -v d="$duration" -v k="$scale" 'BEGIN { printf "%d", d / k + 0.999 }')
  "$bin/latency_harness" alarms --duration $((wall + 8)) "${dds[@]}" >"$log/alarms.log" 2>&1 &
  alarms=$!
  pids+=("$alarms")
  # Tick 0 after the publishers' 2 N P writers are discovered (≈ 20 ms each here) and 2 s more.
  lead_ms=$((3000 + 20 * n * np))
  epoch=$(($(date +%s%3N) + lead_ms))
  publishers=()
  for ((k = 0; k < np; ++k)); do
    "$bin/platoon_publisher" --scenario "$scenario" --platoon "$k" --time-scale "$scale" \
      --roadside "$roadside" --epoch "$epoch" "${dds[@]}" >"$log/publisher$k.log" 2>&1 &
    publishers+=($!)
    pids+=($!)
  done
  echo "point ${np} platoon(s) × ${n} vehicles × ${scale}: $((100 * n * np)) × $scale samples/s for ${wall} s (+ $((lead_ms / 1000)) s lead)"
  t_end=$((SECONDS + wall + lead_ms / 1000 + 30))
  # The monitor ends at the last tick; if the stream collapsed it never does.
  while kill -0 "$monitor" 2>/dev/null && [ $SECONDS -lt $t_end ]; do sleep 1; done
  kill -INT "$monitor" "${publishers[@]}" 2>/dev/null || true
  wait "$monitor" "${publishers[@]}" 2>/dev/null || true
  wait "$bare" 2>/dev/null || true
  wait "$alarms" 2>/dev/null || true
  pids=()
  # One summary line a platoon; the CPU (the process's) is on each.
  summary=$(grep -o 'summary: .*' "$log/monitor.log" || true)
  bare_line=$(grep -o 'bare_subscriber: .*' "$log/bare.log" || true)
  if [ -z "$summary" ] || [ -z "$bare_line" ]; then
    echo "  no summary from the monitor or the bare subscriber; last lines:"
    tail -n 5 "$log/monitor.log" "$log/bare.log" "$log/publisher0.log" | sed 's/^/  /'
    continue
  fi
  sum_of() { grep -o " $1=[0-9]*" <<<"$summary" | cut -d= -f2 | awk '{ s += $1 } END { print s + 0 }'; }
  frames=$(sum_of frames) incomplete=$(sum_of incomplete) samples=$(sum_of samples)
  m_us=$(field cpu_us_per_sample "$summary")
  b_us=$(field cpu_us_per_sample "$bare_line") b_lost=$(field lost "$bare_line")
  alarm_line=$(grep 'sample -> alarm' "$log/alarms.log" || true)
  a50=$(sed -n 's/.*p50= *\([0-9.]*\).*/\1/p' <<<"$alarm_line")
  a99=$(sed -n 's/.*p99= *\([0-9.]*\).*/\1/p' <<<"$alarm_line")
  offered=$(awk -v n="$n" -v k="$scale" -v p="$np" 'BEGIN { printf "%d", 100 * n * k * p }')
  # Taken per second of load: the samples over the run's wall time (ticks / (100 × scale)).
  ticks=$(awk -v d="$duration" -v p="$np" 'BEGIN { printf "%d", d * 100 * p }')
  taken=$(awk -v s="$samples" -v t="$ticks" -v o="$offered" -v n="$n" \
    'BEGIN { printf "%d", s / (t * n) * o }')
  ratio=$(awk -v m="$m_us" -v b="$b_us" 'BEGIN { printf "%.2f", (b > 0 ? m / b : 0) }')
  echo "  offered $offered/s, taken $taken/s; frames $frames, incomplete $incomplete;" \
    "CPU per sample: monitor $m_us µs, bare $b_us µs (ratio $ratio; bare lost $b_lost);" \
    "sample → alarm p50 ${a50:-–} µs, p99 ${a99:-–} µs"
  rows+=("| $np × $n × $scale | $offered | $taken | $frames | $incomplete | $m_us | $b_us | $ratio | $b_lost | ${a50:-–} | ${a99:-–} |")
  [ -z "$csv" ] || echo "$np,$n,$scale,$offered,$taken,$frames,$incomplete,$m_us,$b_us,$ratio,$b_lost,${a50:-},${a99:-}" >>"$csv"
  if [ "$incomplete" = 0 ] && [ "$frames" -ge "$ticks" ]; then
    if [ -z "$best" ] || [ "$offered" -ge "${best#* at }" ]; then best="$ratio at $offered"; fi
  fi
done
echo
echo "| platoons × vehicles × time-scale | offered [samples/s] | taken [samples/s] | frames | incomplete | monitor CPU/sample [µs] | bare CPU/sample [µs] | monitor/bare | bare lost | sample → alarm p50 [µs] | p99 [µs] |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
printf '%s\n' "${rows[@]+"${rows[@]}"}"
if [ -n "$plot" ]; then
  # Incomplete frames in % of the frames the run should have had.
  awk -F, 'NR > 1 { print $4, $8, $9, ($6 > 0 ? 100 * $7 / $6 : 100) }' "$csv" |
    sort -n >"$out/plot.dat"
  gnuplot <<GP
set terminal pngcairo size 900,700 font ",10" noenhanced
set output "$plot"
set multiplot layout 2,1 title "rsu_monitor beside a bare subscriber (roadside $roadside, $(nproc) cores)"
set grid
set xlabel "offered load [samples/s]"
set ylabel "CPU per sample [µs]"
set key top left
plot "$out/plot.dat" using 1:2 with linespoints title "rsu_monitor", \
     "$out/plot.dat" using 1:3 with linespoints title "bare subscriber"
set ylabel "incomplete frames [%]"
set yrange [0:100]
plot "$out/plot.dat" using 1:4 with linespoints title "rsu_monitor" lc rgb "red"
unset multiplot
GP
  echo "plot: $plot"
fi
echo
if [ -n "$best" ]; then
  echo "monitor/bare CPU per sample: ${best% at *} at ${best#* at } samples/s"
else
  echo "monitor/bare CPU per sample: no load point had every frame complete"
  exit 1
fi
