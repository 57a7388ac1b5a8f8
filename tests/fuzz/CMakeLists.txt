# libFuzzer targets (docs/ROBUSTNESS.md, "Fuzzing"; run by deploy/fuzz.sh). Built
# with FDI_BUILD_FUZZERS=ON and clang: the project's code is instrumented by the top-level
# CMakeLists (fuzzer-no-link, address, undefined); each target here links libFuzzer's main.
# One file per target, each saying what it exercises; seed corpora in corpus/<target>/.

# fdi_add_fuzzer(<name> <source> [LIBS <lib>...]): one fuzzer executable in bin/fuzz/.
function(fdi_add_fuzzer name source)
  cmake_parse_arguments(arg "" "" "LIBS" ${ARGN})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE fdi::fdi ${arg_LIBS} fdi_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE FDI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # tests/support: the fakes the unit tests share (discovery_fakes.hpp: announced writers).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin/fuzz)
  add_dependencies(fuzzers ${name})
endfunction()

add_custom_target(fuzzers)
fdi_add_fuzzer(scenario_fuzzer scenario_fuzzer.cpp)
fdi_add_fuzzer(run_csv_fuzzer run_csv_fuzzer.cpp)
if(FDI_HAVE_DDS)
  fdi_add_fuzzer(cdr_fuzzer cdr_fuzzer.cpp
                 LIBS fdi_rsu_monitor_lib fdi_host_console_lib fdi_vehicle_agent_lib)
  fdi_add_fuzzer(web_request_fuzzer web_request_fuzzer.cpp LIBS fdi_host_console_lib)
  target_compile_definitions(web_request_fuzzer PRIVATE
    FDI_WEB_ROOT="${PROJECT_SOURCE_DIR}/services/host_console/web")
  fdi_add_fuzzer(xml_profiles_fuzzer xml_profiles_fuzzer.cpp LIBS fdi::services_common)
else()
  message(WARNING "no Fast DDS: the fuzzers of the wire types, the web server and the XML "
                  "profiles are not built")
endif()
if(FDI_HAVE_DDS)
  # Writes the seed corpus of cdr_fuzzer: bin/fuzz/make_cdr_seeds tests/fuzz/corpus/cdr_fuzzer
  add_executable(make_cdr_seeds make_cdr_seeds.cpp)
  target_link_libraries(make_cdr_seeds PRIVATE fdi::services_common fdi_warnings)
  target_compile_definitions(make_cdr_seeds PRIVATE FDI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(make_cdr_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                  ${PROJECT_BINARY_DIR}/bin/fuzz)
  add_dependencies(fuzzers make_cdr_seeds)
endif()
