#!/usr/bin/env bash
# deploy/lib/supervise.sh on its own (no DDS): a crash (status 1, SIGABRT, SIGKILL) is restarted
# after a growing back-off with one line each; 0 and 2 are not restarted; the restarts stop at
# the limit with the last status; SIGTERM to the supervisor reaches the service and ends both.
set -euo pipefail
SRC=${FDI_SOURCE_DIR:?FDI_SOURCE_DIR is not set}
# shellcheck source=../../deploy/lib/supervise.sh
. "$SRC/deploy/lib/supervise.sh"
WORK=$(mktemp -d "${TMPDIR:-/tmp}/fdi_supervise.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL [supervise]: $*" >&2; cat "$WORK"/*.log >&2 2>/dev/null || true; exit 1; }
export SUPERVISE_LOG=$WORK/restarts.log SUPERVISE_PID_DIR=$WORK

# A service that fails the first times it runs (counted in a file), then ends well.
flaky() { # FAILURES HOW
  local n
  n=$(($(cat "$WORK/runs" 2>/dev/null || echo 0) + 1))
  echo "$n" >"$WORK/runs"
  if [ "$n" -le "$1" ]; then
    case $2 in
      status) exit 1 ;;
      abort) kill -ABRT $BASHPID ;;
      kill) kill -KILL $BASHPID ;;
    esac
  fi
  exit 0
}

# 1. Status 1, then SIGABRT, then SIGKILL... each restarted, then success: status 0.
for how in status abort kill; do
  rm -f "$WORK/runs" && : >"$SUPERVISE_LOG"
  rc=0
  (supervise svc flaky 2 "$how") 2>"$WORK/err.log" || rc=$?
  [ $rc -eq 0 ] || fail "$how: supervise ended with $rc, expected 0 after the restarts"
  [ "$(cat "$WORK/runs")" -eq 3 ] || fail "$how: ran $(cat "$WORK/runs") times, expected 3"
  [ "$(wc -l <"$SUPERVISE_LOG")" -eq 2 ] || fail "$how: $(wc -l <"$SUPERVISE_LOG") restart lines, expected 2"
  grep -q "restart 1 in 1 s" "$SUPERVISE_LOG" || fail "$how: no first restart after 1 s"
  grep -q "restart 2 in 2 s" "$SUPERVISE_LOG" || fail "$how: the back-off did not grow"
  case $how in
    abort) grep -q "status 134 (SIGABRT)" "$SUPERVISE_LOG" || fail "SIGABRT not named" ;;
    kill) grep -q "status 137 (SIGKILL)" "$SUPERVISE_LOG" || fail "SIGKILL not named" ;;
  esac
  while IFS= read -r line; do
    grep -qxF "$line" "$WORK/err.log" || fail "$how: '$line' is not on stderr too"
  done <"$SUPERVISE_LOG"
  echo "ok $how: $(tail -n 1 "$SUPERVISE_LOG")"
done

# 2. Status 2 (bad input) and 0 are not restarted.
for status in 0 2; do
  : >"$SUPERVISE_LOG"
  rc=0
  (supervise svc bash -c "exit $status") 2>/dev/null || rc=$?
  [ $rc -eq "$status" ] || fail "status $status: supervise ended with $rc"
  [ ! -s "$SUPERVISE_LOG" ] || fail "status $status was restarted"
done
echo "ok 0 and 2 not restarted"

# 3. The limit: 2 restarts within the window, then the last status.
: >"$SUPERVISE_LOG"
rc=0
(SUPERVISE_MAX_RESTARTS=2 supervise svc bash -c 'exit 7') 2>/dev/null || rc=$?
[ $rc -eq 7 ] || fail "the limit: supervise ended with $rc, expected 7"
grep -q "2 restarts within 60 s: giving up" "$SUPERVISE_LOG" || fail "no giving-up line"
[ "$(grep -c "restart [0-9] in" "$SUPERVISE_LOG")" -eq 2 ] || fail "not exactly 2 restarts"
echo "ok the limit"

# 4. SIGTERM to the supervisor ends the service (which would otherwise run 60 s) and itself.
supervise svc sleep 60 2>/dev/null &
sup=$!
for _ in $(seq 50); do [ -s "$WORK/svc.pid" ] && break; sleep 0.1; done
child=$(cat "$WORK/svc.pid")
kill -0 "$child" || fail "no service running under the supervisor"
kill -TERM "$sup"
for _ in $(seq 50); do kill -0 "$sup" 2>/dev/null || break; sleep 0.1; done
kill -0 "$sup" 2>/dev/null && fail "the supervisor outlived SIGTERM"
kill -0 "$child" 2>/dev/null && fail "the service outlived its supervisor's SIGTERM"
echo "ok SIGTERM"
echo "supervise: ok"
