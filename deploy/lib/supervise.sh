# shellcheck shell=bash
# Supervision of the launcher's services, as systemd's Restart=on-failure with
# RestartPreventExitStatus=2 would do it. Source it; it defines functions only.
#
# supervise NAME CMD...: runs CMD, and again when it fails (an exit status other than 0 and 2,
# or a signal: a crash, SIGKILL, SIGABRT), after a back-off of 1, 2, 4, 8, 16, 30, 30 … s; gives
# up after SUPERVISE_MAX_RESTARTS (default 5) restarts within SUPERVISE_WINDOW_S (default 60) s
# and ends with the last status. Status 0 (done) and 2 (bad input: a restart would fail the same
# way) end it at once. SIGINT or SIGTERM to the supervisor is passed to CMD and ends the
# supervision. Each restart is one line on stderr and in SUPERVISE_LOG (if set):
#   "<time> supervise: NAME (pid P) ended with status S (SIGNAL); restart 1 in 1 s"
# The running CMD's pid is in SUPERVISE_PID_DIR/NAME.pid (if set), for tests that kill it.
supervise() {
  local name=$1
  shift
  local max=${SUPERVISE_MAX_RESTARTS:-5} window=${SUPERVISE_WINDOW_S:-60}
  local child="" stopping=0 rc delay=1 restarts=() now why line
  trap 'stopping=1; [ -n "$child" ] && kill -INT "$child" 2>/dev/null' INT
  trap 'stopping=1; [ -n "$child" ] && kill -TERM "$child" 2>/dev/null' TERM
  local started
  while :; do
    started=$SECONDS
    "$@" &
    child=$!
    [ -n "${SUPERVISE_PID_DIR:-}" ] && echo "$child" >"$SUPERVISE_PID_DIR/$name.pid"
    rc=0
    # A trapped signal interrupts wait: wait again until the child has really ended.
    while :; do
      wait "$child" && rc=0 || rc=$?
      kill -0 "$child" 2>/dev/null || break
    done
    [ $stopping -eq 1 ] && return "$rc"
    [ "$rc" -eq 0 ] || [ "$rc" -eq 2 ] && return "$rc"
    now=$SECONDS
    # A run that lasted the whole window was healthy: the back-off starts again.
    [ $((now - started)) -ge "$window" ] && delay=1
    local kept=()
    for t in "${restarts[@]+"${restarts[@]}"}"; do [ $((now - t)) -lt "$window" ] && kept+=("$t"); done
    restarts=("${kept[@]+"${kept[@]}"}")
    if [ ${#restarts[@]} -ge "$max" ]; then
      line="$(date +%H:%M:%S) supervise: $name (pid $child) ended with status $rc; $max restarts within ${window} s: giving up"
      echo "$line" >&2
      [ -n "${SUPERVISE_LOG:-}" ] && echo "$line" >>"$SUPERVISE_LOG"
      return "$rc"
    fi
    why=""
    [ "$rc" -gt 128 ] && why=" (SIG$(kill -l $((rc - 128)) 2>/dev/null || echo $((rc - 128))))"
    restarts+=("$now")
    line="$(date +%H:%M:%S) supervise: $name (pid $child) ended with status $rc$why; restart ${#restarts[@]} in $delay s"
    echo "$line" >&2
    [ -n "${SUPERVISE_LOG:-}" ] && echo "$line" >>"$SUPERVISE_LOG"
    sleep "$delay" &
    wait $! || true
    [ $stopping -eq 1 ] && return "$rc"
    # A killed participant leaves its shared-memory ports behind. The restarted service's own
    # janitor removes them unless a live process still maps one (it writes to it: a participant
    # re-created on that port would stay deaf; the service then runs on UDPv4 alone). Not
    # `fastdds shm clean`, which removes them even then (docs/ROBUSTNESS.md).
    delay=$((delay * 2 > 30 ? 30 : delay * 2))
  done
}
