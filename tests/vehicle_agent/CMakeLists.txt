if(NOT FDI_HAVE_DDS)
  return()
endif()
# The vehicle agent's parts in process, without DDS.
fdi_add_test(tick_zero_test LIBS fdi_vehicle_agent_lib)
# A late agent's replay of its neighbours' past (a local run of the scenario, no DDS).
fdi_add_test(neighbour_replay_test LIBS fdi_vehicle_agent_lib fdi::fdi)
# The platoon's run-time fault log: merging, its bound, and its trip over the wire.
fdi_add_test(fault_log_test LIBS fdi_vehicle_agent_lib fdi::fdi)
# The neighbours' truth an agent uses for its true gaps: the gate, the ring, the wait, the
# extrapolation (no participant).
fdi_add_test(neighbour_truth_test LIBS fdi_vehicle_agent_lib fdi::fdi)
# The fault commands an agent takes, the logs it merges, its vehicle's past applied again.
fdi_add_test(fault_commands_test LIBS fdi_vehicle_agent_lib fdi::fdi)
