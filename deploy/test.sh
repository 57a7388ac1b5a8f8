#!/usr/bin/env bash
# The README's test command: installs what is missing, builds everything (libfdi, the fdi
# tool, tests, benchmarks) and runs the whole suite with CTest.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
./deploy/setup.sh
# ccache (FDI_CCACHE) with paths relative to the tree: a clone in another folder (CI's) hits the
# cache of this one.
export CCACHE_BASEDIR=$top CCACHE_NOHASHDIR=true
jobs=$(nproc)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build -j"$jobs"
# The unit tests first, tried once. Then the multi-process DDS tests (CTest label realtime,
# tests/integration/CMakeLists.txt): they run in real time and alone (RUN_SERIAL); one that
# loses the race against a loaded machine is tried once more, and a test that fails twice fails
# the run. Both runs take the same CTest arguments; the status is 0 only if both passed.
rc=0
ctest --test-dir build --output-on-failure -j"$jobs" -LE realtime "$@" || rc=$?
ctest --test-dir build --output-on-failure -j"$jobs" -L realtime --repeat until-pass:2 "$@" || rc=$?
exit $rc
