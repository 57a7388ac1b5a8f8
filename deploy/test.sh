#!/usr/bin/env bash
# The README's test command: installs what is missing, builds everything (libfdi, the fdi
# tool, tests, benchmarks) and runs the whole suite with CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
./deploy/setup.sh
jobs=$(nproc)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build -j"$jobs"
# The multi-process DDS tests run in real time and alone (RUN_SERIAL); one that loses the race
# against a loaded machine is tried once more, and a test that fails twice fails the run.
ctest --test-dir build --output-on-failure -j"$jobs" --repeat until-pass:2 "$@"
