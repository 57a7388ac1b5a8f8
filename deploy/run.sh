#!/usr/bin/env bash
# The README's main-job command: installs what is missing, builds, and launches over Fast DDS
# one vehicle_agent per vehicle of a scenario (default: the paper's scenario C), the rsu_monitor
# and the host_console, showing the alarms and diagnoses as the console receives them.
#   deploy/run.sh [SCENARIO] [--time-scale X] [--duration S] [--profile NAME] [--domain N]
#                 [--db FILE] [--build-dir DIR] [--lab] [--http-port P | --no-web] ...
#       every process on this machine (--lab: each on an emulated host of its own)
#   deploy/run.sh --motorway FILE [--lab] [--time-scale X] [--db FILE] [--http-port P | --no-web] ...
#       a road of roadside units (deploy/motorways/*.yaml): one rsu_monitor per RSU, each
#       platoon handed from one to the next (--lab: each process on an emulated host, the lab's
#       radio between them; deploy/launch_motorway.sh --help, docs/MOTORWAY.md)
#   deploy/run.sh --site FILE --host NAME [--epoch UNIX_MS] [--db FILE] ...
#       one machine of a site inventory (deploy/sites/*.yaml): exactly that host's roles, with
#       the profile generated for it; run it on every host with the same --epoch (clocks in sync)
# All options: deploy/launch_platoon.sh --help. Ctrl-C (or SIGTERM) stops every process it
# started and removes their shared-memory files.
# The same FDI offline, in one process: build/bin/fdi diagnose --scenario FILE.
set -euo pipefail
case ${1:-} in
  -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; echo
    exec "$(dirname "$0")/launch_platoon.sh" --help ;;
esac
for a in "$@"; do
  if [ "$a" = --motorway ]; then exec "$(dirname "$0")/launch_motorway.sh" "$@"; fi
done
exec "$(dirname "$0")/launch_platoon.sh" "$@"
