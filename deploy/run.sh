#!/usr/bin/env bash
# The README's main-job command: installs what is missing, builds the fdi tool and runs the
# paper's scenario C (or the scenario given as the first argument) offline, in one process:
# the platoon simulation, the spacing residual bank, the component residuals and the
# two-level isolation. It prints every alarm and diagnosis, writes the events as JSON lines
# and the plots (spacings, residuals with thresholds, component residuals) under out/.
set -euo pipefail
cd "$(dirname "$0")/.."
scenario=${1:-deploy/scenarios/paper_c.yaml}
./deploy/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j"$(nproc)" --target fdi_cli >/dev/null
name=$(basename "$scenario" .yaml)
mkdir -p "out/$name"
./build/bin/fdi diagnose --scenario "$scenario" --events "out/$name/events.jsonl" --plots "out/$name"
