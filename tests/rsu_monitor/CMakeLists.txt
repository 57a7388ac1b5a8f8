if(NOT FDI_HAVE_DDS)
  return()
endif()
# The RSU monitor's parts in process, without DDS.
foreach(unit frame_assembler gap_bridge vehicle_liveness silence_cause alarm_publisher
            fleet_status_builder network_stats monitor_metrics fleet_file platoon_monitor
            clock_watch outage handover_coordinator handover_state reception_window)
  fdi_add_test(${unit}_test LIBS fdi_rsu_monitor_lib)
endforeach()
