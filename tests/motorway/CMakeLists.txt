# The motorway file (services/motorway): its checks, the coverage plan against positions worked
# out by hand, and the fdi_motorway tool's exit statuses and messages.
if(NOT TARGET fdi_motorway_lib)
  return()
endif()
fdi_add_test(motorway_file_test LIBS fdi_motorway_lib)
fdi_add_test(motorway_plan_test LIBS fdi_motorway_lib)
fdi_add_test(fdi_motorway_command_test DEPENDS fdi_motorway INCLUDES ${PROJECT_SOURCE_DIR}/tests/cli)
# The lab's radio on a motorway: the RSU on the road, the vehicle where the file puts it, the
# channel's edge at the RSU's range.
fdi_add_test(motorway_radio_test LIBS fdi_motorway_radio)
