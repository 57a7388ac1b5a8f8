find_package(GTest REQUIRED)
include(GoogleTest)

# fdi_add_test(<name> <source>...): one GoogleTest executable, linked with libfdi, registered
# with CTest by gtest_discover_tests. Test data paths are reachable through FDI_SOURCE_DIR.
# Every discovered test has a timeout (FDI_UNIT_TEST_TIMEOUT, 120 s), so that a hang fails
# fast under the test's own name instead of eating CI's time limit.
set(FDI_UNIT_TEST_TIMEOUT 120 CACHE STRING "Timeout of each unit test [s]")
function(fdi_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE fdi::fdi GTest::gtest GTest::gtest_main fdi_warnings)
  target_compile_definitions(${name} PRIVATE FDI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             FDI_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${FDI_UNIT_TEST_TIMEOUT})
endfunction()

add_subdirectory(model)
add_subdirectory(sim)
add_subdirectory(scenario)
add_subdirectory(io)
add_subdirectory(cli)
add_subdirectory(pipeline)
add_subdirectory(residual)
add_subdirectory(decision)
if(FDI_BUILD_SERVICES)
  add_subdirectory(services_common)
  add_subdirectory(rsu_monitor)
  add_subdirectory(vehicle_agent)
  add_subdirectory(host_console)
  add_subdirectory(site)
  add_subdirectory(integration)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/geometric/CMakeLists.txt)
  add_subdirectory(geometric)
endif()
