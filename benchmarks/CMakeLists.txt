# fdi_add_benchmark(<name> <source>...): one Google Benchmark executable linked with libfdi.
function(fdi_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE fdi::fdi benchmark::benchmark benchmark::benchmark_main
                                        fdi_warnings)
endfunction()

fdi_add_benchmark(simulator_benchmark simulator_benchmark.cpp)
fdi_add_benchmark(geometric_benchmark geometric_benchmark.cpp)
fdi_add_benchmark(pipeline_benchmark pipeline_benchmark.cpp)
