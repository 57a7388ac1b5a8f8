# The distributed services: vehicle_agent, rsu_monitor, host_console, over the
# fdi::idl types. Needs Fast DDS 2.9 (idl/ decides) and SQLite 3 (the console's history).
if(NOT FDI_HAVE_DDS)
  return()
endif()
find_package(SQLite3 REQUIRED)
find_package(SQLiteCpp REQUIRED)
# The profiles file's endpoint profile names (Fast DDS logs an error for one asked for and absent).
find_package(tinyxml2 REQUIRED)
# The web console's HTTP server: Debian's libcpp-httplib-dev (compiled, with its defines).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
# OpenSSL 3 (libssl-dev): the services' checks of their DDS Security documents; the console's
# HTTPS (httplib::SSLServer), certificate checks, scrypt password hashes and session tokens.
find_package(OpenSSL 3 REQUIRED)
# Prometheus metrics of the monitor and the console (--metrics-port): Debian's
# prometheus-cpp-dev (core: the registry; pull: the HTTP exposer).
find_package(prometheus-cpp REQUIRED)

add_library(fdi_services_common STATIC
  common/src/alarm_id.cpp
  common/src/clock_service.cpp
  common/src/dds_node.cpp
  common/src/shm_janitor.cpp
  common/src/socket_buffers.cpp
  common/src/discovered_writers.cpp
  common/src/fault_decoder.cpp
  common/src/piece_gate.cpp
  common/src/listeners.cpp
  common/src/metrics.cpp
  common/src/runtime.cpp
  common/src/security.cpp
  common/src/unicast_discovery.cpp
  common/src/topics.cpp
  common/src/conversions.cpp)
add_library(fdi::services_common ALIAS fdi_services_common)
target_include_directories(fdi_services_common PUBLIC common/include)
target_link_libraries(fdi_services_common PUBLIC fdi::idl fdi::fdi fdi::option_checks
                      spdlog::spdlog CLI11::CLI11 prometheus-cpp::core prometheus-cpp::pull
                      PRIVATE tinyxml2::tinyxml2 OpenSSL::Crypto fdi_warnings)
target_compile_definitions(fdi_services_common PRIVATE
  FDI_DEFAULT_PROFILES_FILE="${PROJECT_SOURCE_DIR}/deploy/profiles/fdi_profiles.xml")

function(fdi_add_service name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE fdi::services_common fdi_warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endfunction()

# The platoon's tick clock and the platoon clock (agents and monitor), without DDS.
add_library(fdi_platoon_schedule STATIC common/src/platoon_schedule.cpp
  common/src/platoon_clock.cpp common/src/clock_estimator.cpp)
target_include_directories(fdi_platoon_schedule PUBLIC common/include)
target_link_libraries(fdi_platoon_schedule PUBLIC fdi::fdi spdlog::spdlog PRIVATE fdi_warnings)
target_link_libraries(fdi_services_common PUBLIC fdi_platoon_schedule)

# The agent's parts are a library so that tests can use them (only StartAgreement needs a
# participant).
add_library(fdi_vehicle_agent_lib STATIC
  vehicle_agent/fault_commands.cpp
  vehicle_agent/fault_log.cpp
  vehicle_agent/neighbour_replay.cpp
  vehicle_agent/neighbour_truth.cpp
  vehicle_agent/past_replay.cpp
  vehicle_agent/start_agreement.cpp
  vehicle_agent/tick_zero.cpp)
target_include_directories(fdi_vehicle_agent_lib PUBLIC vehicle_agent)
target_link_libraries(fdi_vehicle_agent_lib PUBLIC fdi::services_common PRIVATE fdi_warnings)
fdi_add_service(vehicle_agent vehicle_agent/main.cpp vehicle_agent/vehicle_agent_app.cpp)
target_link_libraries(vehicle_agent PRIVATE fdi_vehicle_agent_lib)
# The monitor's parts are a library so that tests can use them without DDS.
add_library(fdi_rsu_monitor_lib STATIC
  rsu_monitor/alarm_publisher.cpp
  rsu_monitor/fleet_file.cpp
  rsu_monitor/fleet_status_builder.cpp
  rsu_monitor/frame_assembler.cpp
  rsu_monitor/gap_bridge.cpp
  rsu_monitor/monitor_metrics.cpp
  rsu_monitor/network_stats.cpp
  rsu_monitor/platoon_monitor.cpp
  rsu_monitor/reception_window.cpp
  rsu_monitor/roadside_source.cpp
  rsu_monitor/silence_cause.cpp
  rsu_monitor/vehicle_liveness.cpp
  rsu_monitor/clock_watch.cpp
  rsu_monitor/handover_coordinator.cpp
  rsu_monitor/handover_state.cpp)
target_include_directories(fdi_rsu_monitor_lib PUBLIC rsu_monitor)
target_link_libraries(fdi_rsu_monitor_lib PUBLIC fdi::services_common fdi_motorway_lib PRIVATE yaml-cpp fdi_warnings)
fdi_add_service(rsu_monitor rsu_monitor/main.cpp rsu_monitor/rsu_monitor_app.cpp)
target_link_libraries(rsu_monitor PRIVATE fdi_rsu_monitor_lib)
# The console's store and JSON form are a library so that tests can use them.
add_library(fdi_host_console_lib STATIC
  host_console/host_console_app.cpp
  host_console/ack_command.cpp
  host_console/alarm_change_columns.cpp
  host_console/alarm_store.cpp
  host_console/alarm_board.cpp
  host_console/console_metrics.cpp
  host_console/fault_command.cpp
  host_console/history_command.cpp
  host_console/history_query.cpp
  host_console/history_writer.cpp
  host_console/operator_accounts.cpp
  host_console/terminal_view.cpp
  host_console/tls_files.cpp
  host_console/user_command.cpp
  host_console/web_connections.cpp
  host_console/web_hub.cpp
  host_console/web_json.cpp
  host_console/web_login.cpp
  host_console/web_request.cpp
  host_console/web_routes.cpp
  host_console/web_streams.cpp
  host_console/web_server.cpp)
target_include_directories(fdi_host_console_lib PUBLIC host_console)
target_link_libraries(fdi_host_console_lib PUBLIC fdi::services_common SQLiteCpp OpenSSL::Crypto
                      PRIVATE nlohmann_json::nlohmann_json PkgConfig::HTTPLIB OpenSSL::SSL
                      fdi_warnings)
fdi_add_service(host_console host_console/main.cpp)
target_link_libraries(host_console PRIVATE fdi_host_console_lib fdi_motorway_lib)
# The page and uPlot (npm, installed by deploy/setup.sh) are served from the source tree.
target_compile_definitions(host_console PRIVATE
  FDI_WEB_ROOT="${CMAKE_CURRENT_SOURCE_DIR}/host_console/web")
# Test tool: a rogue participant that publishes garbage samples (tests/integration).
fdi_add_service(rogue_publisher tools/rogue_publisher.cpp)
# Test tool: an eavesdropper that counts the writers it matched and the samples it heard.
fdi_add_service(dds_spy tools/dds_spy.cpp)
# A whole simulated platoon from one process (the web console's load test, demos).
fdi_add_service(platoon_publisher tools/platoon_publisher.cpp)
# UDP loss and delay through the network lab (deploy/netlab.sh; its tests).
fdi_add_service(netlab_probe tools/netlab_probe.cpp)
# The lab's channel stage, its bursty loss and its delay (no netem in this kernel):
# libnetfilter-queue, installed by setup.sh.
pkg_check_modules(NFQUEUE IMPORTED_TARGET libnetfilter_queue)
if(NFQUEUE_FOUND)
  fdi_add_service(netlab_delay tools/netlab_delay.cpp)
  target_link_libraries(netlab_delay PRIVATE PkgConfig::NFQUEUE fdi_gilbert_elliott fdi_radio_channel
                        fdi_motorway_radio)
else()
  message(WARNING "libnetfilter-queue not found: no netlab_delay (deploy/setup.sh installs it)")
endif()
# The motorway file (deploy/motorways/*.yaml): a road, its roadside units and the platoons that
# drive it; checks it and plans who monitors each platoon when (services/motorway/README.md).
add_library(fdi_motorway_lib STATIC motorway/motorway_file.cpp motorway/motorway_plan.cpp
  motorway/radio_range.cpp motorway/road_json.cpp)
target_include_directories(fdi_motorway_lib PUBLIC motorway)
target_link_libraries(fdi_motorway_lib PUBLIC fdi::fdi nlohmann_json::nlohmann_json
                      PRIVATE yaml-cpp fdi_warnings)
add_executable(fdi_motorway motorway/main.cpp)
target_link_libraries(fdi_motorway PRIVATE fdi_motorway_lib CLI11::CLI11 yaml-cpp
                                           nlohmann_json::nlohmann_json fdi_warnings)
set_target_properties(fdi_motorway PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# The lab's radio between a motorway's RSUs and its vehicles (netlab_delay --motorway).
add_library(fdi_motorway_radio STATIC motorway/motorway_radio.cpp)
target_link_libraries(fdi_motorway_radio PUBLIC fdi_motorway_lib fdi_radio_channel PRIVATE fdi_warnings)

# The site inventory (deploy/sites/*.yaml) for deploy/run.sh --site and netlab.sh up --site:
# checks it, lists hosts and roles, writes each host's Fast DDS profile (services/site/README.md).
add_library(fdi_site_lib STATIC site/site_inventory.cpp site/site_profile.cpp)
target_include_directories(fdi_site_lib PUBLIC site)
target_link_libraries(fdi_site_lib PUBLIC fdi::fdi PRIVATE yaml-cpp fdi_warnings)
add_executable(fdi_site site/main.cpp)
target_link_libraries(fdi_site PRIVATE fdi_site_lib CLI11::CLI11 fdi_warnings)
set_target_properties(fdi_site PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

if(FDI_BUILD_BENCHMARKS)
  # Not a test: benchmarks/latency_harness.sh runs it (docs/PERFORMANCE.md).
  fdi_add_service(latency_harness ${PROJECT_SOURCE_DIR}/benchmarks/latency_harness.cpp)
  # Not a test: the floor of benchmarks/monitor_throughput.sh (docs/PERFORMANCE.md).
  fdi_add_service(bare_subscriber ${PROJECT_SOURCE_DIR}/benchmarks/bare_subscriber.cpp)
endif()
