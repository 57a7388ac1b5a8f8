# shellcheck shell=bash
# Process and shared-memory clean-up shared by deploy/launch_platoon.sh and the integration
# tests (tests/integration/lib.sh). Source it; it defines functions only.

# stop_processes PID...: SIGINT (a clean shutdown: every service stops on it), up to 2 s for
# them to end, then SIGTERM to those left, up to 3 s more, then SIGKILL; reaps them. The SIGTERM:
# a script started in the background by a non-interactive shell (a test's launcher) ignores
# SIGINT, and so do its subshells, which cannot trap a signal ignored at their start — a
# supervisor (supervise.sh) would not pass SIGINT on, and its service would outlive it.
stop_processes() {
  local p alive i
  for p in "$@"; do kill -INT "$p" 2>/dev/null || true; done
  for ((i = 0; i < 50; ++i)); do
    alive=0
    for p in "$@"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ $alive -eq 0 ] && break
    if [ $i -eq 20 ]; then
      for p in "$@"; do kill -TERM "$p" 2>/dev/null || true; done
    fi
    sleep 0.1
  done
  for p in "$@"; do kill -KILL "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
}

# stop_launched PID_DIR DOMAIN PID...: a launcher's end: stop_processes PID..., then SIGKILL for
# each service whose supervisor had to be killed (its PID_DIR/*.pid, supervise.sh), and the
# shared-memory files the killed ones left (clean_dds_shm DOMAIN unmapped: the domain may be
# shared, so live participants' files stay).
stop_launched() {
  local dir=$1 domain=$2 f
  shift 2
  stop_processes "$@"
  for f in "$dir"/*.pid; do
    if [ -f "$f" ]; then kill -KILL "$(cat "$f")" 2>/dev/null || true; fi
  done
  rm -f "$dir"/*.pid
  clean_dds_shm "$domain" unmapped
}

# clean_dds_shm DOMAIN [unmapped|all]: removes the Fast DDS shared-memory files a killed
# participant left. The port files of the domain's range (7400 + 250·DOMAIN + 0..249): only those
# no process maps any more (unmapped, the default: the domain may be shared), or every one (all:
# the domain is the caller's alone). Fast DDS 2.9 caches a port it opened by number, so a live
# process that still maps a dead port writes to it, and a participant that re-created that port
# would not hear it (services/common's shm_janitor, which every service runs before it creates its
# participant, keeps such ports for the same reason). `fastdds shm clean` judges a port by its
# lock alone, not by who maps it, so it runs in the all mode only; unmapped removes the dead
# segments itself (remove_dead_shm_segments) and leaves the ports to the loop below.
clean_dds_shm() {
  local domain=$1 which=${2:-unmapped} port f
  if [ "$which" = all ]; then
    fastdds shm clean >/dev/null 2>&1 || true
  else
    remove_dead_shm_segments
  fi
  for ((port = 7400 + 250 * domain; port < 7650 + 250 * domain; ++port)); do
    f=/dev/shm/fastrtps_port$port
    [ -e "$f" ] || continue
    if [ "$which" = all ] || ! grep -qs "$f" /proc/[0-9]*/maps; then
      rm -f "$f" "/dev/shm/sem.fastrtps_port${port}_mutex"
    fi
  done
}

# remove_dead_shm_segments: every Fast DDS segment (fastrtps_<16 characters>) whose lock file
# (<segment>_el, flock()ed by its owner while it lives) no process holds, with that lock; ports
# are left alone.
remove_dead_shm_segments() {
  local lock
  for lock in /dev/shm/fastrtps_????????????????_el; do
    [ -e "$lock" ] || continue
    flock -n -x "$lock" true 2>/dev/null || continue
    rm -f "${lock%_el}" "$lock"
  done
}

# on HOST CMD...: execs CMD on HOST of the lab named by $lab (deploy/netlab.sh exec under $root),
# or here when $lab is empty: how a launcher's supervised services start.
on() {
  local host=$1
  shift
  if [ -n "${lab:-}" ]; then exec "${root:?}/deploy/netlab.sh" exec --name "$lab" "$host" "$@"; fi
  exec "$@"
}

# forward_lab_port LAB HOST PORT: 127.0.0.1:PORT of this machine forwarded to 127.0.0.1:PORT on
# HOST of the lab (socat, in the background: its pid in $!), for a web console in the lab.
forward_lab_port() {
  socat "TCP-LISTEN:$3,bind=127.0.0.1,reuseaddr,fork" \
    "EXEC:${root:?}/deploy/netlab.sh exec --name $1 $2 socat STDIO TCP\:127.0.0.1\:$3" &
}
