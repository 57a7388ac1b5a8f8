if(NOT FDI_HAVE_DDS)
  return()
endif()
# services/common in process (no participant is created).
fdi_add_test(writer_ownership_test LIBS fdi::services_common)
# Which writer may speak for which vehicle (partitions from discovery; no participant).
fdi_add_test(discovered_writers_test LIBS fdi::services_common)
fdi_add_test(alarm_id_test LIBS fdi::services_common)
fdi_add_test(conversions_test LIBS fdi::services_common)
# The topics' QoS from the profiles file (creates participants on domain 232, no discovery
# peers needed).
fdi_add_test(topic_qos_test LIBS fdi::services_common)
# The Prometheus endpoint: an HTTP client on loopback.
fdi_add_test(metrics_test LIBS fdi::services_common PkgConfig::HTTPLIB)
# The shared options' checks, LoadRun and the wall-clock bound (no participant).
fdi_add_test(runtime_test LIBS fdi::services_common)
# Shared-memory files of dead participants removed, live ones kept (a temporary folder).
fdi_add_test(shm_janitor_test LIBS fdi::services_common)
# Malformed payloads refused by the services' type support (CheckedPubSubType; no participant).
fdi_add_test(checked_type_test LIBS fdi::services_common)
# The platoon's tick clock: which ticks a vehicle may have written by now (no DDS).
fdi_add_test(platoon_schedule_test LIBS fdi_platoon_schedule)
# --peers (unicast discovery) and which participant profiles expose DDS Security to Fast DDS
# 2.9.1's discovery race (the shipped profiles file; no participant).
fdi_add_test(unicast_discovery_test LIBS fdi::services_common)
# The UDP socket buffers of every transport and of a participant's sockets (domain 232).
fdi_add_test(socket_buffers_test LIBS fdi::services_common)
# The gate a piece of a stream passes before it is used: partition, schedule, owner writer.
fdi_add_test(piece_gate_test LIBS fdi::services_common)
# A fault command's fields decoded into a fault or a clear, or the reason why not.
fdi_add_test(fault_decoder_test LIBS fdi::services_common)
# The platoon clock's estimator (NTP's four timestamps) against a simulated true clock (no DDS).
fdi_add_test(clock_estimator_test LIBS fdi::services_common)
# The platoon clock on one process: kept (exact) or followed through exchanges (no DDS).
fdi_add_test(platoon_clock_test LIBS fdi_platoon_schedule)
