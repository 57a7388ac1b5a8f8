cmake_minimum_required(VERSION 3.25)
project(platoon_fdi VERSION 0.1.0 LANGUAGES CXX)

# Options (defaults in parentheses):
#   FDI_BUILD_TESTS (ON)       GoogleTest suite under tests/, registered with CTest.
#   FDI_BUILD_BENCHMARKS (ON)  Google Benchmark harnesses under benchmarks/.
#   FDI_WARNINGS_AS_ERRORS (OFF) Treat -Wall -Wextra warnings as errors.
#   FDI_BUILD_SERVICES (ON)    The DDS layer: idl/, services/ (needs Fast DDS 2.9, fastddsgen).
#   FDI_SANITIZE ("")          Sanitizers for every target of the project, a -fsanitize= list
#                              such as address,undefined (gcc or clang; deploy/test_sanitized.sh
#                              uses the fuzzers' build below instead).
#   FDI_BUILD_FUZZERS (OFF)    libFuzzer targets under tests/fuzz/, every target instrumented
#                              with -fsanitize=fuzzer-no-link,address,undefined (clang only;
#                              deploy/fuzz.sh).
#   FDI_CCACHE (ON)            Compile through ccache when it is on the PATH (deploy/setup.sh
#                              installs it): a rebuild of an unchanged file is a cache hit.
option(FDI_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FDI_BUILD_BENCHMARKS "Build the Google Benchmark harnesses" ON)
option(FDI_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(FDI_BUILD_SERVICES "Build the DDS services" ON)
set(FDI_SANITIZE "" CACHE STRING "Sanitizers for every target (-fsanitize= list), e.g. address,undefined")
option(FDI_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
option(FDI_CCACHE "Compile through ccache when it is installed" ON)

if(FDI_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(FDI_CCACHE_PROGRAM ccache)
  if(FDI_CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${FDI_CCACHE_PROGRAM})
  endif()
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Warning flags shared by every target of this project.
add_library(fdi_warnings INTERFACE)
target_compile_options(fdi_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${FDI_WARNINGS_AS_ERRORS}>:-Werror>)

# Sanitizers (docs/ROBUSTNESS.md, "Sanitizers"): on every target, so that a report names the
# frame of ours that did it. An undefined-behaviour report ends the test (no recovery), as an
# address report does.
if(FDI_SANITIZE)
  add_compile_options(-fsanitize=${FDI_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${FDI_SANITIZE})
  if(FDI_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
  # gcc's flow analysis under ASan reports -Wmaybe-uninitialized inside libstdc++'s <regex>
  # (std::function moves, GCC bug 105562): not a finding of ours, and noise in every build log.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()
# libFuzzer (docs/ROBUSTNESS.md, "Fuzzing"): the coverage instrumentation and the sanitizers on
# every target; only the fuzzers' executables link libFuzzer's main (tests/fuzz).
if(FDI_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FDI_BUILD_FUZZERS needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID} "
                        "${CMAKE_CXX_COMPILER}: configure with -DCMAKE_CXX_COMPILER=clang++ "
                        "(deploy/fuzz.sh does; Debian 12: apt-get install clang libclang-rt-14-dev)")
  endif()
  if(FDI_SANITIZE)
    message(FATAL_ERROR "FDI_BUILD_FUZZERS brings its own sanitizers: leave FDI_SANITIZE empty")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(libfdi)
# The deploy scripts' tools (deploy/soak.sh's verdict).
add_subdirectory(deploy/tools)
if(FDI_BUILD_FUZZERS)
  # The DDS layer's and the fuzzers' translation units are mostly Fast DDS, httplib and JSON
  # headers: at -O1 (what ASan's documentation advises) with line tables only (enough for a
  # symbolized report) they compile much faster than at -O2 -g, which matters on a 2-core
  # machine; libfdi's numerics keep the build type's flags.
  add_compile_options(-O1 -gline-tables-only)
endif()
# The DDS layer (idl/, services/); it needs Fast DDS 2.9 and fastddsgen.
if(FDI_BUILD_SERVICES)
  add_subdirectory(idl)
  add_subdirectory(services)
endif()

if(FDI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(FDI_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

if(FDI_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
