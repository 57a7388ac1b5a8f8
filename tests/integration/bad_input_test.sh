#!/usr/bin/env bash
# Bad input found by hand: every malformed scenario and command-line value given to
# the real binaries (fdi, vehicle_agent, rsu_monitor, host_console) ends with exit status 2 and
# a message naming what is wrong, within seconds: never a signal (a crash), never 0, never a
# run that does not end. No DDS traffic: each process stops before it makes a participant (the
# test's own domain all the same, in case one does not).
source "$(dirname "$0")/lib.sh"
SCENARIO=$SRC/deploy/scenarios/paper_c.yaml

# expect_refused MESSAGE CMD...: CMD ends within 20 s with status 2 and MESSAGE (a fixed string)
# in its output.
expect_refused() {
  local message=$1 rc=0
  shift
  timeout 20 "$@" >"$WORK/out.txt" 2>&1 || rc=$?
  [ $rc -ne 124 ] || fail "did not end within 20 s: $*"
  [ $rc -lt 128 ] || fail "killed by signal $((rc - 128)): $* ($(tail -n 3 "$WORK/out.txt"))"
  [ $rc -eq 2 ] || fail "exit status $rc, not 2, of: $* ($(tail -n 3 "$WORK/out.txt"))"
  grep -qF -- "$message" "$WORK/out.txt" ||
    fail "no '$message' in the output of $*: $(tail -n 3 "$WORK/out.txt")"
  log "exit 2: $(grep -F -- "$message" "$WORK/out.txt" | head -n 1)"
}

# scenario NAME KEY VALUE: paper C with one top-level key's value replaced, in $WORK/NAME.yaml.
scenario() {
  sed -e "s/^$2: .*/$2: $3/" "$SCENARIO" >"$WORK/$1.yaml"
  grep -q "^$2: $3\$" "$WORK/$1.yaml" || fail "could not set $2 in $1.yaml"
  echo "$WORK/$1.yaml"
}
huge_duration=$(scenario huge_duration duration_s 1e17)
absurd_duration=$(scenario absurd_duration duration_s 1e300)
tiny_period=$(scenario tiny_period period_s 1e-9)
line=$(grep -n '^duration_s:' "$huge_duration" | cut -d: -f1)
period_line=$(grep -n '^period_s:' "$tiny_period" | cut -d: -f1)
# A 2 MiB scenario: valid YAML (a long comment) that must not even be parsed.
big=$WORK/big.yaml
{
  cat "$SCENARIO"
  head -c $((2 * 1024 * 1024)) /dev/zero | tr '\0' 'x' | sed 's/^/# /'
  echo
} >"$big"

AGENT=("$BIN/vehicle_agent" --vehicle 0 "${DDS_ARGS[@]}")
MONITOR=("$BIN/rsu_monitor" "${DDS_ARGS[@]}")
CONSOLE=("$BIN/host_console" --db "$WORK/alarms.sqlite" --no-web "${DDS_ARGS[@]}")
FDI=$BIN/fdi

# 1. Scenario bounds: the tick count and the period, named with file, line and key.
expect_refused "$huge_duration:$line: duration_s: must be at most 1e9 ticks of period_s" \
  "$FDI" simulate --scenario "$huge_duration" --out "$WORK/run.csv"
expect_refused "$huge_duration:$line: duration_s: must be at most 1e9 ticks" \
  "$FDI" diagnose --scenario "$huge_duration" --quiet
expect_refused "$absurd_duration:$line: duration_s: must be at most 1e9 ticks" \
  "$FDI" simulate --scenario "$absurd_duration" --out "$WORK/run.csv"
expect_refused "$tiny_period:$period_line: period_s: must be within [0.0001, 1] s" \
  "$FDI" simulate --scenario "$tiny_period" --out "$WORK/run.csv"
expect_refused "$tiny_period:$period_line: period_s: must be within [0.0001, 1] s" \
  "$FDI" evaluate --scenario "$tiny_period" --seeds 1
for service in AGENT MONITOR; do
  declare -n cmd=$service
  expect_refused "$huge_duration:$line: duration_s: must be at most 1e9 ticks" \
    "${cmd[@]}" --scenario "$huge_duration"
  expect_refused "$absurd_duration:$line: duration_s: must be at most 1e9 ticks" \
    "${cmd[@]}" --scenario "$absurd_duration"
  expect_refused "$tiny_period:$period_line: period_s: must be within [0.0001, 1] s" \
    "${cmd[@]}" --scenario "$tiny_period"
  unset -n cmd
done

# 2. A scenario file over 1 MiB, refused before parsing.
expect_refused "$big: the scenario file is larger than 1 MiB" \
  "$FDI" simulate --scenario "$big" --out "$WORK/run.csv"
expect_refused "$big: the scenario file is larger than 1 MiB" "$FDI" diagnose --scenario "$big"
expect_refused "$big: the scenario file is larger than 1 MiB" "${AGENT[@]}" --scenario "$big"
expect_refused "$big: the scenario file is larger than 1 MiB" "${MONITOR[@]}" --scenario "$big"

# 3. Command-line values: the log level, seeds, NaN and out-of-range numbers, history times.
for service in AGENT MONITOR; do
  declare -n cmd=$service
  expect_refused "--log-level: bogus not in" "${cmd[@]}" --scenario "$SCENARIO" --log-level bogus
  expect_refused "--seed: must be an integer in [0, 18446744073709551615]" \
    "${cmd[@]}" --scenario "$SCENARIO" --seed -1
  expect_refused "--duration: must be a finite number" \
    "${cmd[@]}" --scenario "$SCENARIO" --duration nan
  expect_refused "--duration: must be a finite number" \
    "${cmd[@]}" --scenario "$SCENARIO" --duration 1e300
  unset -n cmd
done
expect_refused "--log-level: bogus not in" "${CONSOLE[@]}" --log-level bogus
expect_refused "--time-scale: must be a finite number > 0, got 'nan'" \
  "${AGENT[@]}" --scenario "$SCENARIO" --time-scale nan
expect_refused "--time-scale 1e-12: the run would last" \
  "${AGENT[@]}" --scenario "$SCENARIO" --time-scale 1e-12
expect_refused "--neighbour-wait: must be a finite number" \
  "${AGENT[@]}" --scenario "$SCENARIO" --neighbour-wait -1
expect_refused "--discovery-timeout: must be a finite number" \
  "${AGENT[@]}" --scenario "$SCENARIO" --discovery-timeout inf
# --epoch: seconds instead of milliseconds, a run already over, a tick 0 a year ahead.
now_ms=$(date +%s%3N)
expect_refused "is not a time between 2000 and 3000 in Unix milliseconds" \
  "${AGENT[@]}" --scenario "$SCENARIO" --epoch "$((now_ms / 1000))"
expect_refused "s ago and it lasts 100.0 s: it is over" \
  "${AGENT[@]}" --scenario "$SCENARIO" --epoch "$((now_ms - 200000))"
expect_refused "h ahead of this host's clock (at most 24 h)" \
  "${AGENT[@]}" --scenario "$SCENARIO" --epoch "$((now_ms + 365 * 86400000))"
for option in --frame-wait --max-frame-wait --silence-timeout --network-window; do
  expect_refused "$option: must be a finite number" "${MONITOR[@]}" --scenario "$SCENARIO" "$option" nan
done
expect_refused "--detector: magic not in {adaptive,fixed,cusum,glr,lag_compensated}" \
  "${MONITOR[@]}" --scenario "$SCENARIO" --detector magic
expect_refused "--gap-hold: must be a finite number" \
  "${MONITOR[@]}" --scenario "$SCENARIO" --gap-hold -0.1
# One RSU of a motorway: an RSU the file does not have, no --rsu, or a scenario beside it.
road=$SRC/deploy/motorways/three_rsus.yaml
expect_refused "$road has no RSU 'rsu_x' (its RSUs: rsu_a, rsu_b, rsu_c)" \
  "${MONITOR[@]}" --motorway "$road" --rsu rsu_x
expect_refused "--motorway requires --rsu" "${MONITOR[@]}" --motorway "$road"
expect_refused "--scenario excludes --motorway" \
  "${MONITOR[@]}" --motorway "$road" --rsu rsu_a --scenario "$SCENARIO"
expect_refused "launch_motorway: no motorway file $WORK/none.yaml" \
  "$SRC/deploy/run.sh" --motorway "$WORK/none.yaml" --no-build
expect_refused "--lab-radio requires --motorway" "${MONITOR[@]}" --scenario "$SCENARIO" --lab-radio
# The lab's motorway: two RSUs on one host, a bad host name, the channel stage without its RSU.
sed -e "s#\.\./scenarios/#$SRC/deploy/scenarios/#" \
  -e 's/{name: rsu_b, position_m: 900, range_m: 350}/{name: rsu_b, position_m: 900, range_m: 350, host: rsu_a}/' \
  "$road" >"$WORK/shared_host.yaml"
if [ "$(id -u)" -eq 0 ]; then
  expect_refused "RSUs rsu_a and rsu_b share the host rsu_a: in the lab each RSU needs a host of its own" \
    "$SRC/deploy/run.sh" --motorway "$WORK/shared_host.yaml" --lab --no-build --build-dir "$(dirname "$BIN")" --no-web
  expect_refused "up: a host name is [a-z][a-z0-9_-]*, at most 31 characters (got 'Rsu')" \
    "$SRC/deploy/netlab.sh" up --name "bad$DOMAIN" --hosts console,Rsu
  expect_refused "up: host 'a' is given twice" "$SRC/deploy/netlab.sh" up --name "bad$DOMAIN" --hosts a,b,a
fi
expect_refused "--motorway FILE goes with --rsu NAME, --platoon P and --vehicle I" \
  "$BIN/netlab_delay" --check --loss-model radio --motorway "$road" --position-file /dev/null
expect_refused "no RSU 'rsu_x' in the motorway" \
  "$BIN/netlab_delay" --check --loss-model radio --motorway "$road" --rsu rsu_x --platoon 0 \
  --vehicle 0 --position-file /dev/null
expect_refused "platoon 0 of $road has 3 vehicles: no vehicle 5" \
  "$BIN/netlab_delay" --check --loss-model radio --motorway "$road" --rsu rsu_a --platoon 0 \
  --vehicle 5 --position-file /dev/null
expect_refused "--startup-grace: must be a finite number" \
  "${MONITOR[@]}" --scenario "$SCENARIO" --startup-grace inf
# A monitor of several platoons: the fleet file's mistakes name its line and key;
# neither --scenario nor --fleet, or both, are refused.
printf 'platoons:\n  - {platoon: 0, scenario: %s}\n  - {platoon: 0, scenario: %s}\n' \
  "$SCENARIO" "$SCENARIO" >"$WORK/fleet_twice.yaml"
expect_refused "fleet_twice.yaml:3: platoons[1].platoon: platoon 0 is listed twice" \
  "${MONITOR[@]}" --fleet "$WORK/fleet_twice.yaml"
printf 'platoons:\n  - {platoon: 0, scenario: nowhere.yaml}\n' >"$WORK/fleet_missing.yaml"
expect_refused "platoons[0].scenario: no such file" "${MONITOR[@]}" --fleet "$WORK/fleet_missing.yaml"
expect_refused "--scenario, --fleet or --motorway is required" "${MONITOR[@]}"
expect_refused "excludes" "${MONITOR[@]}" --fleet "$WORK/fleet_twice.yaml" --scenario "$SCENARIO"
expect_refused "--web-rate: must be a finite number in [0.1, 100], got 'nan'" \
  "${CONSOLE[@]}" --web-rate nan
expect_refused "--exit-after: must be a finite number" "${CONSOLE[@]}" --exit-after nan
expect_refused "--exit-after: must be a finite number" "${CONSOLE[@]}" --exit-after -5
expect_refused "--status-every: must be a finite number" "${CONSOLE[@]}" --status-every 0
expect_refused "--seed: must be an integer" \
  "$FDI" simulate --scenario "$SCENARIO" --out "$WORK/run.csv" --seed -1
expect_refused "--seed: must be an integer" "$FDI" diagnose --scenario "$SCENARIO" --seed 1e3
expect_refused "--horizon: must be a finite number" \
  "$FDI" evaluate --scenario "$SCENARIO" --seeds 1 --horizon nan
# history --since/--until: the file exists (the times are checked before it is read).
: >"$WORK/history.sqlite"
for value in 1e300 nan -1 1969-12-31T23:59:59; do
  expect_refused "history: since '$value': expected Unix seconds (0 .. 253402300799)" \
    "$BIN/host_console" history --db "$WORK/history.sqlite" --since "$value"
done
expect_refused "history: until '1e300'" \
  "$BIN/host_console" history --db "$WORK/history.sqlite" --until 1e300
log "ok"
