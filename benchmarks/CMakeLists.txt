# fdi_add_benchmark(<name> <source>...): one Google Benchmark executable linked with libfdi.
function(fdi_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE fdi::fdi benchmark::benchmark benchmark::benchmark_main
                                        fdi_warnings)
endfunction()

fdi_add_benchmark(simulator_benchmark simulator_benchmark.cpp)
fdi_add_benchmark(geometric_benchmark geometric_benchmark.cpp)
fdi_add_benchmark(pipeline_benchmark pipeline_benchmark.cpp)
# Save and restore of the pipeline's state (the RSU handover), mid-run of the manoeuvres base.
fdi_add_benchmark(pipeline_state_benchmark pipeline_state_benchmark.cpp)
target_compile_definitions(pipeline_state_benchmark PRIVATE FDI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
