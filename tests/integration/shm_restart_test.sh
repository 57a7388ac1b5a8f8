#!/usr/bin/env bash
# A participant restarted after `kill -9` on the shared-memory transport hears its live peers
#. Fast DDS 2.9 caches a shared-memory port it opened by number: a process that
# outlived a killed one writes to the dead port's memory until it happens to regenerate it, so
# a participant that re-created the port on the same number at once heard nothing (measured
# with the janitor that removed every dead port at start: 7 of 10 cycles under 300 samples, 5
# under 100, 2 not even matched). Now the janitor keeps a dead port that a live process still
# maps, and a participant that finds one of its domain runs on UDPv4 alone, with a warning.
# Five cycles, each: a platoon's writers (platoon_publisher --shared-memory), a reader
# (dds_spy --shared-memory) killed with SIGKILL after 1.5 s and another started at once: it
# says it runs on UDPv4 alone and hears every writer (≥ 300 of the ≈ 900 samples of its 3 s).
# The writers then end cleanly (Fast DDS removes the dead ports they had opened), within 10 s of
# SIGINT. Their end takes ≈ 6 s (each writer waits 2 s for the killed reader's acknowledgement),
# so the cycles alternate between two domains: cycle i+1 runs on the other domain while the
# publisher of cycle i ends, and a cycle starts on a domain only once the publisher of the
# cycle before on it has ended — each cycle finds its domain as the one-domain run did.
source "$(dirname "$0")/lib.sh"

scenario=$SRC/deploy/scenarios/paper_a.yaml
OTHER_DOMAIN=$(claim_free_domain) || fail "no second free DDS domain in 100..230"
# lib.sh's cleanup releases DOMAIN; the second domain is released (and its ports removed) first.
cleanup_both() {
  local rc=$?
  clean_dds_shm "$OTHER_DOMAIN" all
  release_domain "$OTHER_DOMAIN"
  (exit $rc)
  cleanup
}
trap cleanup_both EXIT
declare -a ARGS_A=("${DDS_ARGS[@]}") ARGS_B=(--domain "$OTHER_DOMAIN" --profile "$PROFILE")
declare -A INT_AT=()
# ended_within_10s I: publisher I ended with status 0 within 10 s of its SIGINT.
ended_within_10s() {
  local left=$((INT_AT[$1] + 10 - SECONDS))
  wait_exit "publisher$1" $((left > 0 ? left : 0))
}
for i in 1 2 3 4 5; do
  if ((i % 2)); then args=("${ARGS_A[@]}"); else args=("${ARGS_B[@]}"); fi
  # The publisher of the cycle before on this domain has ended.
  ((i <= 2)) || ended_within_10s $((i - 2))
  # The reader first: the publisher waits for a reader of each topic before it starts.
  start "killed$i" "$BIN/dds_spy" --shared-memory --duration 30 "${args[@]}"
  start "publisher$i" "$BIN/platoon_publisher" --scenario "$scenario" --shared-memory \
    --duration 100 "${args[@]}"
  wait_until 20 "the publisher's first ticks" grep -q "platoon 0 (3 vehicles)" "$WORK/publisher$i.log"
  sleep 1.5 # the writers write to the reader's ports
  kill -KILL "${PID_OF[killed$i]}"
  wait "${PID_OF[killed$i]}" 2>/dev/null || true
  "$BIN/dds_spy" --shared-memory --duration 3 "${args[@]}" >"$WORK/spy$i.log" 2>&1 ||
    fail "reader $i failed: $(tail -3 "$WORK/spy$i.log")"
  heard=$(grep -o "fdi/sensor_sample in \*: matched [0-9]* writer(s), [0-9]* sample(s)" "$WORK/spy$i.log")
  log "cycle $i, the reader started after the kill: $heard"
  grep -q "runs on UDPv4 alone" "$WORK/spy$i.log" ||
    fail "reader $i kept shared memory beside a dead port: $(grep -i 'shared memory' "$WORK/spy$i.log")"
  writers=$(awk '{ print $5 }' <<<"$heard")
  samples=$(awk '{ print $7 }' <<<"$heard")
  [ "${writers:-0}" -eq 3 ] || fail "reader $i matched ${writers:-0} of the 3 writers"
  [ "${samples:-0}" -ge 300 ] || fail "reader $i heard ${samples:-0} samples in 3 s (deaf)"
  kill -INT "${PID_OF[publisher$i]}"
  INT_AT[$i]=$SECONDS
done
ended_within_10s 4
ended_within_10s 5
grep -m1 "runs on UDPv4 alone" "$WORK/spy1.log" | sed 's/^/    /'
log "ok"
