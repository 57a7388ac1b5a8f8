# shellcheck shell=bash
# The one sanitized build of the project (docs/ROBUSTNESS.md, "Fuzzing" and "Sanitizers"),
# shared by deploy/fuzz.sh (the libFuzzer targets) and deploy/test_sanitized.sh (the unit
# tests): clang, AddressSanitizer + UndefinedBehaviorSanitizer (no recovery) and libFuzzer's
# coverage instrumentation on every target (FDI_BUILD_FUZZERS), the tests included. One
# configuration, so that the project's code is compiled once for both.
#
#   configure_sanitized_build TOP DIR   configures DIR (a build folder) from the sources in TOP,
#                                       and has ccache (FDI_CCACHE) take paths relative to TOP,
#                                       so that a clone in another folder (CI's) hits the cache
configure_sanitized_build() {
  export CCACHE_BASEDIR=$1 CCACHE_NOHASHDIR=true
  cmake -S "$1" -B "$2" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DFDI_BUILD_FUZZERS=ON -DFDI_BUILD_TESTS=ON -DFDI_BUILD_BENCHMARKS=OFF >/dev/null
}
