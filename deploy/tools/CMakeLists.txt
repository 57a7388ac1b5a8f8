# Tools of the deploy scripts. soak_verdict: deploy/soak.sh's growth verdict on its CSVs (the
# library is tested in tests/soak).
add_library(fdi_soak_verdict STATIC soak_verdict.cpp)
target_include_directories(fdi_soak_verdict PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fdi_soak_verdict PRIVATE fdi_warnings)
add_executable(soak_verdict soak_verdict_main.cpp)
set_target_properties(soak_verdict PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(soak_verdict PRIVATE fdi_soak_verdict CLI11::CLI11 fdi_warnings)
# clock_estimator_table: ClockEstimator's error over the clock simulator of the tests, as a table
# (offset × jitter × drift). The estimator is plain C++ (no DDS): its source is built in here, so
# that the tool builds where services/ does not.
add_executable(clock_estimator_table clock_estimator_table.cpp
               ${PROJECT_SOURCE_DIR}/services/common/src/clock_estimator.cpp)
set_target_properties(clock_estimator_table PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_include_directories(clock_estimator_table PRIVATE ${PROJECT_SOURCE_DIR}/services/common/include
                           ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(clock_estimator_table PRIVATE fdi::fdi spdlog::spdlog CLI11::CLI11 fdi_warnings)

# netlab_clock: the clock faults of deploy/netlab.sh (its offset probe and the stage that writes a
# host's libfaketime offset file under a drift or a step).
add_library(fdi_lab_clock STATIC lab_clock.cpp)
target_include_directories(fdi_lab_clock PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fdi_lab_clock PRIVATE fdi_warnings)
add_executable(netlab_clock netlab_clock_main.cpp)
set_target_properties(netlab_clock PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(netlab_clock PRIVATE fdi_lab_clock CLI11::CLI11 fdi_warnings)

# The Gilbert–Elliott loss model of the lab's channel stage (services/tools/netlab_delay.cpp,
# deploy/netlab.sh impair --burst/--burst-packets/--ge).
add_library(fdi_gilbert_elliott STATIC gilbert_elliott.cpp)
target_include_directories(fdi_gilbert_elliott PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fdi_gilbert_elliott PUBLIC fdi::fdi PRIVATE fdi_warnings)

# The distance-driven radio channel of the lab (path loss, correlated shadowing, frame errors and
# retries of the 802.11p-highway and 802.15.4 presets; docs/NETWORK.md "Distance-driven loss").
add_library(fdi_radio_channel STATIC radio_channel.cpp radio_link.cpp radio_stage.cpp)
target_include_directories(fdi_radio_channel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fdi_radio_channel PUBLIC fdi::fdi PRIVATE fdi_warnings)

# The lab's shared medium (deploy/netlab.sh medium, deploy/run.sh --lab --medium): its presets and
# a platoon's airtime against it.
add_library(fdi_medium_airtime STATIC medium_airtime.cpp)
target_include_directories(fdi_medium_airtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fdi_medium_airtime PUBLIC fdi::fdi PRIVATE fdi_warnings)
add_executable(netlab_medium netlab_medium_main.cpp)
set_target_properties(netlab_medium PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(netlab_medium PRIVATE fdi_medium_airtime fdi::option_checks CLI11::CLI11 fdi_warnings)
