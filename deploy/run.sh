#!/usr/bin/env bash
# The README's main-job command: installs what is missing, builds the fdi tool and runs the
# paper's scenario C (or the scenario given as the first argument) offline, printing what
# happened. The distributed services (vehicle agents, RSU monitor, host console) replace
# this offline run once they exist.
set -euo pipefail
cd "$(dirname "$0")/.."
scenario=${1:-deploy/scenarios/paper_c.yaml}
./deploy/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j"$(nproc)" --target fdi_cli >/dev/null
mkdir -p out
name=$(basename "$scenario" .yaml)
./build/bin/fdi simulate --scenario "$scenario" --out "out/$name.csv"
