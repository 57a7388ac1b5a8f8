#!/usr/bin/env bash
# CPU overload (communication alarms under heavy CPU load with no fault): 20 agents
# at 100 Hz in real time, the monitor and the console beside 16 busy loops at nice 0 on the
# test machine's cores (2 in CI; load average ≈ 20), follower 7's front range finder biased
# from 12 s. No vehicle is called silent (no communication alarm), the fault is diagnosed and
# nothing else, and the monitor completes at least 99 % of its frames. Before the services'
# 4 MiB UDP socket buffers (socket_buffers.hpp), the kernel's 208 KiB ones overflowed whenever
# a process went a moment without CPU: each dropped datagram stalls its writer's reliable
# stream until it is repaired, a vehicle fell 0.3 s behind the others and was called silent,
# and the repairs' load collapsed the streams (docs/ROBUSTNESS.md, "CPU overload": with the
# kernel's buffers this test failed in 4 of 5 runs). FDI_TEST_SOCKET_BUFFER=0 runs it with the
# kernel's buffers, to see it fail.
source "$(dirname "$0")/lib.sh"
[ -n "${FDI_TEST_SOCKET_BUFFER:-}" ] && DDS_ARGS+=(--socket-buffer "$FDI_TEST_SOCKET_BUFFER")

scenario=$(dirname "$0")/scenarios/platoon20.yaml
# RcvbufErrors of /proc/net/snmp's Udp line: datagrams dropped for a full receive buffer.
rcvbuf_errors() { awk '/^Udp:/ && $2 ~ /^[0-9]+$/ { print $6 }' /proc/net/snmp; }
drops0=$(rcvbuf_errors)
for i in $(seq 16); do start "hog$i" bash -c 'while :; do :; done'; done
start_console console
EPOCH_LEAD_MS=8000 start_platoon "$scenario" 1 30 20
wait_exit monitor 120
for i in $(seq 0 19); do wait_exit "agent$i" 30; done
load=$(cut -d' ' -f1 /proc/loadavg)
for i in $(seq 16); do kill -KILL "${PID_OF[hog$i]}" 2>/dev/null || true; done
wait_until 20 "the diagnosis in the history" has_changes 1 '"event":"diagnosis"'
kill -INT "${PID_OF[console]}"
wait_exit console 20
summary=$(monitor_summary)
log "$summary; load average $load; UDP datagrams dropped for full receive buffers: $(($(rcvbuf_errors) - drops0))"
history_json >"$WORK/history.jsonl"
communication=$(grep -c '"level":"communication"' "$WORK/history.jsonl" || true)
[ "$communication" -eq 0 ] || {
  grep '"level":"communication"' "$WORK/history.jsonl" | head -n 10
  fail "$communication communication alarm change(s) under CPU load with no agent gone"
}
[[ $summary =~ frames=3000\ incomplete=([0-9]+) ]] || fail "the monitor did not assemble all 3000 frames"
[ "${BASH_REMATCH[1]}" -le 30 ] || fail "${BASH_REMATCH[1]} of 3000 frames incomplete (more than 1 %)"
[ "$(grep -c '"event":"diagnosis"' "$WORK/history.jsonl")" -eq 1 ] || {
  grep '"event":"diagnosis"' "$WORK/history.jsonl"
  fail "expected 1 diagnosis"
}
grep '"event":"diagnosis"' "$WORK/history.jsonl" | grep -q '"vehicle":7,"component":"ir_front"' ||
  fail "the diagnosis is not vehicle 7 ir_front"
log "ok"
