#!/usr/bin/env bash
# DDS Security against outsiders and impersonation. A secure platoon (paper C) runs
# while outsiders listen and publish on its domain: a participant without security, one whose
# certificates come from another CA with the very same subjects, and one with a certificate of
# the platoon's CA but permissions signed by a CA of its own (granting itself everything).
# Each matches nothing, hears nothing and injects nothing: the monitor counts nothing foreign,
# the console's SQLite holds no forged alarm, the diagnoses are the paper's. Then, inside the
# PKI: vehicle 1's identity cannot write vehicle 2's partition, what it writes in its own in
# vehicle 2's name is never fused, a vehicle cannot write alarms or fault commands, the monitor
# cannot write fault commands, and a console can.
source "$(dirname "$0")/lib.sh"
# shellcheck source=../../deploy/security/pki_lib.sh
source "$SRC/deploy/security/pki_lib.sh"

GOOD=$WORK/pki
OTHER=$WORK/other
INTRUDER=$WORK/intruder
"$SRC/deploy/security/make_pki.sh" --out "$GOOD" --days 2 >/dev/null
"$SRC/deploy/security/make_pki.sh" --out "$OTHER" --days 2 >/dev/null
# The intruder: an identity the platoon's CA signed, permissions from its own CA granting every
# topic in every partition.
mkdir -p "$INTRUDER/identities"
cp "$GOOD/ca.pem" "$INTRUDER/ca.pem"
cp "$OTHER/ca.pem" "$INTRUDER/permissions_ca.pem"
pki_make_identity "$GOOD" "$INTRUDER/identities/intruder" intruder 2
all='<publish><topics><topic>*</topic></topics><partitions><partition>*</partition></partitions></publish><subscribe><topics><topic>*</topic></topics><partitions><partition>*</partition></partitions></subscribe>'
pki_permissions "$(pki_grant intruder "$(pki_stamp -1)" "$(pki_stamp 2)" \
  "<allow_rule><domains><id_range><min>0</min><max>232</max></id_range></domains>$all</allow_rule>")" \
  >"$INTRUDER/permissions.xml"
pki_governance >"$INTRUDER/governance.xml"
pki_sign "$OTHER" "$INTRUDER/permissions.xml" "$INTRUDER/permissions.p7s"
pki_sign "$OTHER" "$INTRUDER/governance.xml" "$INTRUDER/governance.p7s"

# Unicast discovery, as deploy/run.sh --secure has it: over multicast, Fast DDS 2.9.1's
# SecurityManager races when participants that start together find each other (docs/SECURITY.md:
# a vehicle its monitor never authenticates, or an abort).
DDS_ARGS+=(--peers 127.0.0.1)
PLAIN_ARGS=("${DDS_ARGS[@]}")
DDS_ARGS+=(--secure "$GOOD")
SCENARIO=$SRC/deploy/scenarios/paper_c.yaml

# --- 1. Outsiders beside a secure paper C run ---
start_console console
wait_until 20 "the console's participant" grep -q "security: identity" "$WORK/console.log"
# The platoon first (every vehicle heard), then the listeners, then the writing outsiders
# (outsiders hear each other).
EPOCH_LEAD_MS=3000 start_platoon "$SCENARIO" 2 58
for v in 0 1 2; do
  wait_until 30 "vehicle $v heard" grep -q "vehicle $v heard from" "$WORK/monitor.log"
done
SPIES=(spy_plain spy_other_monitor spy_other_console spy_intruder)
start spy_plain "$BIN/dds_spy" --duration 8 "${PLAIN_ARGS[@]}"
start spy_other_monitor "$BIN/dds_spy" --duration 8 "${PLAIN_ARGS[@]}" --secure "$OTHER" \
  --identity p0_monitor --partitions 'p0_veh_*'
start spy_other_console "$BIN/dds_spy" --duration 8 "${PLAIN_ARGS[@]}" --secure "$OTHER" \
  --identity console_main --partitions default
start spy_intruder "$BIN/dds_spy" --duration 8 "${PLAIN_ARGS[@]}" --secure "$INTRUDER" \
  --identity intruder
for s in "${SPIES[@]}"; do wait_exit "$s" 30; done
start rogue_plain "$BIN/rogue_publisher" --duration 6 --claim 1 "${PLAIN_ARGS[@]}"
start rogue_other "$BIN/rogue_publisher" --duration 6 --claim 1 "${PLAIN_ARGS[@]}" \
  --secure "$OTHER" --identity p0_vehicle_1
start rogue_intruder "$BIN/rogue_publisher" --duration 6 --claim 1 "${PLAIN_ARGS[@]}" \
  --secure "$INTRUDER" --identity intruder
start forge_intruder "$BIN/rogue_publisher" --duration 6 --claim 1 --forge alarm \
  "${PLAIN_ARGS[@]}" --secure "$INTRUDER" --identity intruder
end_paper_c_run 90
for r in rogue_plain rogue_other rogue_intruder forge_intruder; do wait_exit "$r" 30; done

log "$(monitor_summary)"
expect_paper_c_diagnoses
if grep -q "security: .*multicast group" "$WORK"/*.log; then
  fail "a participant warned of multicast discovery under --peers"
fi
for s in "${SPIES[@]}"; do
  line=$(grep -o "spy: [0-9]* readers, matched writers total [0-9]*, samples total [0-9]*" \
    "$WORK/$s.log") || fail "$s printed no total"
  log "$s: $line"
  echo "$line" | grep -qE "^spy: ([2-9]|[1-9][0-9]) readers" || fail "$s had fewer than 2 readers"
  echo "$line" | grep -qE "matched writers total 0, samples total 0$" || fail "$s heard the platoon"
done
for r in rogue_plain rogue_other rogue_intruder; do
  grep -q "matched readers: samples 0, truth 0" "$WORK/$r.log" || fail "$r matched a reader"
done
grep -q "forged alarm messages sent, matched readers 0" "$WORK/forge_intruder.log" ||
  fail "the intruder's forged alarms matched a reader"
monitor_summary | grep -qE "unknown=0 foreign_writer=0 invalid=0" ||
  fail "the monitor took samples from an outsider"
[ "$(count_json 'forged')" -eq 0 ] || fail "a forged alarm reached the console's history"
[ "$(count_json '"level":"communication"')" -eq 0 ] || fail "an outsider caused a communication alarm"

# --- 2. Inside the PKI: a vehicle speaking for another, a vehicle or monitor forging ---
rm -f "$WORK/alarms.sqlite"
start_console console
wait_until 20 "the console's participant" grep -q "security: identity" "$WORK/console.log"
EPOCH_LEAD_MS=4000 start_platoon "$SCENARIO" 2 24
wait_until 30 "vehicle 2 heard" grep -q "vehicle 2 heard from" "$WORK/monitor.log"
# refused CASE PATTERN ARGS...: rogue_publisher with ARGS fails (status 1) saying PATTERN.
refused() {
  local name=$1 pattern=$2 rc=0
  shift 2
  timeout 30 "$BIN/rogue_publisher" --duration 3 "${DDS_ARGS[@]}" "$@" >"$WORK/$name.log" 2>&1 ||
    rc=$?
  [ $rc -eq 1 ] || fail "$name: rogue_publisher exited $rc (not 1): $(tail -3 "$WORK/$name.log")"
  grep -qF "$pattern" "$WORK/$name.log" || fail "$name: no '$pattern': $(tail -3 "$WORK/$name.log")"
  log "$name: refused ($(grep -o "cannot create a writer on [^(]*" "$WORK/$name.log"))"
}
refused vehicle1_in_partition_of_2 "cannot create a writer on fdi/sensor_sample in the partition p0_veh_2" \
  --identity p0_vehicle_1 --claim 2
refused vehicle1_forges_alarm "cannot create a writer on fdi/alarm" --identity p0_vehicle_1 \
  --forge alarm
refused vehicle1_forges_fault "cannot create a writer on fdi/fault_command" \
  --identity p0_vehicle_1 --forge fault_command
refused monitor_forges_fault "cannot create a writer on fdi/fault_command" --identity p0_monitor \
  --forge fault_command
# Vehicle 1's identity, in its own partition, in vehicle 2's name: matched, never fused.
start impostor "$BIN/rogue_publisher" --duration 4 --claim 2 --partition p0_veh_1 "${DDS_ARGS[@]}" \
  --identity p0_vehicle_1
# A console may command faults (every agent acknowledges it).
timeout 30 "$BIN/host_console" fault 0 gyro bias --value 0.0 "${DDS_ARGS[@]}" \
  >"$WORK/fault.log" 2>&1 || fail "the console could not send a fault command: $(cat "$WORK/fault.log")"
wait_exit impostor 30
end_paper_c_run_short() {
  wait_exit monitor 60
  local i
  for i in 0 1 2; do wait_exit "agent$i" 20; done
  kill -INT "${PID_OF[console]}"
  wait_exit console 10
}
end_paper_c_run_short
log "$(monitor_summary)"
grep -qE "matched readers: samples [1-9]" "$WORK/impostor.log" ||
  fail "the impostor (a valid vehicle identity) matched no reader"
grep -q "claims vehicle 2 (partition p0_veh_2): its samples are ignored" "$WORK/monitor.log" ||
  fail "the monitor did not report the impostor"
monitor_summary | grep -qE "foreign_writer=[1-9]" || fail "the monitor counted no foreign sample"
monitor_summary | grep -qE "invalid=0" || fail "the monitor validated (fused) impostor samples"
[ "$(count_json '"event":"diagnosis')" -eq 0 ] || fail "a diagnosis in a fault-free run"
log "ok"
