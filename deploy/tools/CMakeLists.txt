# Tools of the deploy scripts. soak_verdict: deploy/soak.sh's growth verdict on its CSVs (the
# library is tested in tests/soak).
add_library(fdi_soak_verdict STATIC soak_verdict.cpp)
target_include_directories(fdi_soak_verdict PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fdi_soak_verdict PRIVATE fdi_warnings)
add_executable(soak_verdict soak_verdict_main.cpp)
set_target_properties(soak_verdict PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(soak_verdict PRIVATE fdi_soak_verdict CLI11::CLI11 fdi_warnings)
