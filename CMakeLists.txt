cmake_minimum_required(VERSION 3.25)
project(platoon_fdi VERSION 0.1.0 LANGUAGES CXX)

# Options (defaults in parentheses):
#   FDI_BUILD_TESTS (ON)       GoogleTest suite under tests/, registered with CTest.
#   FDI_BUILD_BENCHMARKS (ON)  Google Benchmark harnesses under benchmarks/.
#   FDI_WARNINGS_AS_ERRORS (OFF) Treat -Wall -Wextra warnings as errors.
#   FDI_BUILD_SERVICES (ON)    The DDS layer: idl/, services/ (needs Fast DDS 2.9, fastddsgen).
option(FDI_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FDI_BUILD_BENCHMARKS "Build the Google Benchmark harnesses" ON)
option(FDI_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(FDI_BUILD_SERVICES "Build the DDS services" ON)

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

add_subdirectory(libfdi)
# The DDS layer (idl/, services/) is added when present; it needs Fast DDS 2.9 and fastddsgen.
if(FDI_BUILD_SERVICES AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/services/CMakeLists.txt)
  add_subdirectory(idl)
  add_subdirectory(services)
endif()

if(FDI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(FDI_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
