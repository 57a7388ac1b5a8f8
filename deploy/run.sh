#!/usr/bin/env bash
# The README's main-job command: installs what is missing, builds, and launches on this
# machine, over Fast DDS, one vehicle_agent per vehicle of a scenario (default: the paper's
# scenario C), the rsu_monitor and the host_console, showing the alarms and diagnoses as the
# console receives them. Options are those of deploy/launch_platoon.sh:
#   deploy/run.sh [SCENARIO] [--time-scale X] [--duration S] [--profile NAME] [--domain N]
#                 [--db FILE] [--build-dir DIR]
# Ctrl-C stops every process it started and removes their shared-memory files.
# The same FDI offline, in one process: build/bin/fdi diagnose --scenario FILE.
set -euo pipefail
exec "$(dirname "$0")/launch_platoon.sh" "$@"
