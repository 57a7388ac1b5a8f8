#!/usr/bin/env bash
# A 5 s cut of vehicle 2's emulated host mid-run (paper C at time-scale 3, the cut from ≈35 s to
# ≈50 s of simulated time, between the two faults): a communication alarm for vehicle 2 reaches the
# console within 0.5 s of the cut and clears after the heal; the cut causes no sensor or system
# diagnosis; the later encoder fault of vehicle 2 is still diagnosed. The restoration says why
# vehicle 2 was silent: samples its agent wrote during the cut never arrived (lost on the way,
# not an agent behind its schedule).
source "$(dirname "$0")/lib.sh"
scale=3

lab_up 3
lab_start_console console
lab_start_platoon "$SRC/deploy/scenarios/paper_c.yaml" "$scale" 60
# Wait for 35 s of simulated time, then cut.
cut_at=$((EPOCH_MS + 35000 / scale))
while [ "$(date +%s%3N)" -lt "$cut_at" ]; do sleep 0.05; done
netlab cut agent2
t_cut=$(date +%s%3N)
wait_until 5 "a communication alarm for vehicle 2" \
  has_changes 1 '"event":"communication_lost".*"vehicle":2'
sleep $((5 - ($(date +%s%3N) - t_cut) / 1000))
netlab heal agent2
wait_until 10 "vehicle 2 heard again" has_changes 1 '"event":"communication_restored"'
wait_exit monitor 60
for i in 0 1 2; do wait_exit "agent$i" 20; done
wait_until 10 "the encoder diagnosis" has_changes 1 '"component":"encoder_right"'
kill -INT "${PID_OF[console]}"
wait_exit console 10

t_alarm=$(history_json | grep '"event":"communication_lost"' | grep '"vehicle":2' | head -n 1 |
  sed -E 's/.*"received_unix_ms":([0-9]+).*/\1/')
log "$(monitor_summary); communication alarm $((t_alarm - t_cut)) ms after the cut"
[ $((t_alarm - t_cut)) -le 500 ] || fail "the communication alarm came $((t_alarm - t_cut)) ms after the cut"
expect_paper_c_diagnoses
[ "$(count_json '"level":"communication".*"vehicle":[01],')" -eq 0 ] ||
  fail "a communication alarm for a vehicle that was not cut"
no_duplicate_changes || fail "an alarm change stored twice or lost"
restored=$(history_json | grep '"event":"communication_restored"' | head -n 1)
case $restored in
  *"its agent wrote meanwhile never arrived"*) ;;
  *) fail "the restoration does not say the samples of the cut were lost on the way: $restored" ;;
esac
