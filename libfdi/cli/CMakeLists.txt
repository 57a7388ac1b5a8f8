# The checks of command-line values shared by the fdi tool and the services (CLI11 validators
# that refuse NaN, ±Inf, negative seeds, unknown log levels).
add_library(fdi_option_checks STATIC option_checks.cpp)
add_library(fdi::option_checks ALIAS fdi_option_checks)
target_include_directories(fdi_option_checks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fdi_option_checks PUBLIC CLI11::CLI11 PRIVATE fdi_warnings)

# The `fdi` command-line tool: one source file per subcommand.
set(FDI_CLI_SOURCES main.cpp simulate_command.cpp diagnose_command.cpp diagnosis_run.cpp
                     event_format.cpp plot_writer.cpp evaluate_command.cpp evaluation.cpp
                     campaign_file.cpp campaign_row.cpp campaign_runner.cpp
                     campaign_analysis.cpp campaign_plots.cpp campaign_report.cpp
                     campaign_command.cpp design_command.cpp)
add_executable(fdi_cli ${FDI_CLI_SOURCES})
set_target_properties(fdi_cli PROPERTIES OUTPUT_NAME fdi RUNTIME_OUTPUT_DIRECTORY
                                         ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(fdi_cli PRIVATE fdi::fdi fdi::option_checks CLI11::CLI11
                                      nlohmann_json::nlohmann_json spdlog::spdlog yaml-cpp
                                      fdi_warnings)
