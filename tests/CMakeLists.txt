find_package(GTest REQUIRED)
include(GoogleTest)

# fdi_add_test(<name> [SOURCES <file>...] [LIBS <lib>...] [DEFINITIONS <def>...]
#              [DEPENDS <target>...] [INCLUDES <dir>...]): one GoogleTest executable built from
# <name>.cpp (and the extra SOURCES), linked with libfdi and the LIBS, compiled with the
# DEFINITIONS (NAME=value) and INCLUDES (and tests/support), built after the DEPENDS (the executables it runs), and
# registered with CTest by gtest_discover_tests. A bare source list, fdi_add_test(<name> a.cpp
# b.cpp), replaces <name>.cpp. Test data paths are reachable through FDI_SOURCE_DIR. Every
# discovered test has a timeout (FDI_UNIT_TEST_TIMEOUT, 120 s), so that a hang fails fast under
# the test's own name instead of eating CI's time limit.
set(FDI_UNIT_TEST_TIMEOUT 120 CACHE STRING "Timeout of each unit test [s]")
function(fdi_add_test name)
  cmake_parse_arguments(arg "" "" "SOURCES;LIBS;DEFINITIONS;DEPENDS;INCLUDES" ${ARGN})
  if(arg_UNPARSED_ARGUMENTS)
    set(sources ${arg_UNPARSED_ARGUMENTS} ${arg_SOURCES})
  else()
    set(sources ${name}.cpp ${arg_SOURCES})
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE fdi::fdi ${arg_LIBS} GTest::gtest GTest::gtest_main
                                        fdi_warnings)
  target_compile_definitions(${name} PRIVATE FDI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             FDI_BINARY_DIR="${PROJECT_BINARY_DIR}"
                                             ${arg_DEFINITIONS})
  # tests/support: helpers shared by the tests of several areas.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support ${arg_INCLUDES})
  if(arg_DEPENDS)
    add_dependencies(${name} ${arg_DEPENDS})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${FDI_UNIT_TEST_TIMEOUT})
endfunction()

# Every shell script of deploy/, tests/, benchmarks/ and .ci/ through shellcheck (seconds).
add_test(NAME lint.shellcheck COMMAND bash ${PROJECT_SOURCE_DIR}/deploy/lint_shell.sh)
set_tests_properties(lint.shellcheck PROPERTIES TIMEOUT 120 LABELS lint)

add_subdirectory(model)
add_subdirectory(sim)
add_subdirectory(scenario)
add_subdirectory(io)
add_subdirectory(cli)
add_subdirectory(pipeline)
add_subdirectory(residual)
add_subdirectory(decision)
add_subdirectory(soak)
add_subdirectory(lab)
if(FDI_BUILD_SERVICES)
  add_subdirectory(services_common)
  add_subdirectory(rsu_monitor)
  add_subdirectory(vehicle_agent)
  add_subdirectory(host_console)
  add_subdirectory(site)
  add_subdirectory(motorway)
  add_subdirectory(integration)
endif()
add_subdirectory(geometric)
