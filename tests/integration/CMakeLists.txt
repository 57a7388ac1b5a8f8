# Multi-process tests over real Fast DDS transports: each script starts real
# vehicle_agent / rsu_monitor / host_console processes on a DDS domain of its own.
if(NOT FDI_HAVE_DDS)
  return()
endif()

# fdi_add_dds_test(<name> <script> [PROFILE <profile>] [ENV VAR=value...]): one CTest test
# running a script of this folder with the services' folder and the source tree in its
# environment. Its label `realtime` marks it as a real-time multi-process test: deploy/test.sh
# tries those (and only those) a second time when they lose the race against a loaded machine.
function(fdi_add_dds_test name script)
  cmake_parse_arguments(arg "" "PROFILE" "ENV" ${ARGN})
  if(NOT arg_PROFILE)
    set(arg_PROFILE default)
  endif()
  add_test(NAME integration.${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script})
  set_tests_properties(integration.${name} PROPERTIES
    TIMEOUT 150
    LABELS "integration;realtime"
    # A lab test without root says so and is skipped (lib.sh lab_require).
    SKIP_RETURN_CODE 77
    # Each test runs five or more real-time processes: on a 2-core machine two of them at once
    # (or one beside the unit tests) starve each other, so they run alone.
    RUN_SERIAL TRUE
    ENVIRONMENT "FDI_BIN=${PROJECT_BINARY_DIR}/bin;FDI_SOURCE_DIR=${PROJECT_SOURCE_DIR};FDI_TEST_PROFILE=${arg_PROFILE};TEST_NAME=${name};${arg_ENV}")
endfunction()

fdi_add_dds_test(scenario_c scenario_c_test.sh)
fdi_add_dds_test(scenario_c_lag_compensated scenario_c_test.sh ENV DETECTOR=lag_compensated)
fdi_add_dds_test(scenario_a scenario_a_test.sh)
fdi_add_dds_test(agent_silence agent_silence_test.sh)
fdi_add_dds_test(agent_rejoin agent_rejoin_test.sh)
# A restarted agent replays the faults commanded at run time before its restart.
fdi_add_dds_test(agent_rejoin_faults agent_rejoin_faults_test.sh)
fdi_add_dds_test(twelve_vehicles twelve_vehicles_test.sh)
# 20 agents in real time beside 16 busy loops: no communication alarm (about 50 s).
fdi_add_dds_test(cpu_overload cpu_overload_test.sh)
set_tests_properties(integration.cpu_overload PROPERTIES TIMEOUT 240)
fdi_add_dds_test(rogue_participant rogue_participant_test.sh)
fdi_add_dds_test(rogue_before_start rogue_before_start_test.sh)
fdi_add_dds_test(console_restart console_restart_test.sh)
# A shared-memory participant killed hard and started again hears its live peers.
fdi_add_dds_test(shm_restart shm_restart_test.sh)
# A monitor killed and restarted mid-run: the old run's alarms closed, the restart recorded, the
# new run warmed up from its first frame.
fdi_add_dds_test(monitor_restart monitor_restart_test.sh)
# The console killed hard 20 times during paper C: nothing lost, nothing twice.
fdi_add_dds_test(console_kill_cycles console_kill_cycles_test.sh)
fdi_add_dds_test(replay replay_test.sh)
# The roadside sensor as its own publisher: one scan per tick instead of every truth.
fdi_add_dds_test(roadside_scan roadside_scan_test.sh)
# One monitor for three platoons (rsu_monitor --fleet).
fdi_add_dds_test(fleet_monitor fleet_monitor_test.sh)
# Two monitors share three platoons; one is killed and reported for its platoon.
fdi_add_dds_test(fleet_two_monitors fleet_two_monitors_test.sh)
# A motorway of three RSUs (deploy/run.sh --motorway): two platoons handed over twice each.
fdi_add_dds_test(motorway motorway_test.sh)
fdi_add_dds_test(fault_command fault_command_test.sh)
fdi_add_dds_test(tick_zero tick_zero_test.sh)
# Hosts whose clocks disagree (libfaketime per process): the platoon clock corrects them.
fdi_add_dds_test(clock_offsets clock_offsets_test.sh)
# The web console in headless chromium (Playwright): scenario C end to end, and 20 vehicles at
# 100 Hz. Screenshots in build/artifacts/web_console.
fdi_add_dds_test(web_console web_console_test.sh)
fdi_add_dds_test(web_console_load web_console_load_test.sh)
# The console of a fleet: 10 platoons × 20 vehicles from one monitor, the fleet list, the
# drill-down to the faulty platoon, its heat map and compact view.
fdi_add_dds_test(web_console_fleet web_console_fleet_test.sh)
# The console of a motorway: the RSU responsible for a platoon named as it is handed over, each
# handover marked on the plots.
fdi_add_dds_test(web_console_motorway web_console_motorway_test.sh)
# The web console over HTTPS with an operator login: accounts, refusals beyond
# loopback, scenario C in chromium logged in, plain HTTP on the TLS port refused.
fdi_add_dds_test(web_console_tls web_console_tls_test.sh)
# Prometheus metrics: the real prometheus server on loopback scrapes the monitor and the console
# (skipped only without the prometheus binary; deploy/setup.sh installs it).
fdi_add_dds_test(metrics metrics_test.sh)
# The same over UDPv4 only (no shared memory), on the loopback interface.
fdi_add_dds_test(scenario_c_udp scenario_c_test.sh PROFILE udp_loopback)
fdi_add_dds_test(agent_silence_udp agent_silence_test.sh PROFILE udp_loopback)
# The network lab (deploy/netlab.sh, needs root): every process on an emulated host of its own,
# UDP only, with the network impaired.
fdi_add_dds_test(lab_probe lab_probe_test.sh)
fdi_add_dds_test(lab_cut lab_cut_test.sh)
fdi_add_dds_test(run_lab run_lab_test.sh)
fdi_add_dds_test(lab_partition lab_partition_test.sh)
fdi_add_dds_test(lab_delay lab_delay_test.sh)
# The same delay into every vehicle's host (the agents' truth exchange and the samples' repairs).
fdi_add_dds_test(lab_delay_vehicles lab_delay_test.sh ENV "LAB_DELAY_HOSTS=agent0 agent1 agent2")
fdi_add_dds_test(lab_campaign lab_campaign_test.sh)
# Paper C on emulated hosts whose clocks disagree (offsets, a drift, a step; and under delay).
fdi_add_dds_test(lab_clocks_apart lab_clocks_test.sh ENV LAB_CLOCKS=apart)
fdi_add_dds_test(lab_clocks_delay lab_clocks_test.sh ENV LAB_CLOCKS=delay)
# Clock faults (netlab.sh clock): offsets, a step, a drift and heal probed on the hosts, an
# inventory's clocks, and the campaign's clock axis (two runs of paper C at time-scale 10).
fdi_add_dds_test(lab_clock lab_clock_test.sh)
# A site inventory in the lab: its hosts emulated, multicast dropped on all of them, the
# Discovery Server mode, each host running deploy/run.sh --site FILE --host NAME.
fdi_add_dds_test(lab_discovery_server lab_discovery_server_test.sh)
# The inventory mode's bad input: deploy/run.sh --site and netlab.sh up --site exit 2 with the
# reason (no lab is made; no root needed).
fdi_add_dds_test(site_usage site_usage_test.sh)
# The whole inventory in the lab with one command (deploy/run.sh --site FILE --lab).
fdi_add_dds_test(run_lab_site run_lab_site_test.sh)
# 5 % is lab_campaign's run (2 right, 0 false, 0 communication alarms asserted there).
foreach(loss 20 40)
  fdi_add_dds_test(lab_loss_${loss} lab_loss_test.sh ENV LAB_LOSS=${loss})
endforeach()
# Bursty loss (Gilbert–Elliott): 20 % in fades of 0.5 s on average, paper C to 72 s at time-scale 3.
fdi_add_dds_test(lab_loss_fades lab_loss_test.sh
                 ENV LAB_LOSS=20 LAB_BURST_MS=500 LAB_SCALE=3 LAB_DURATION=72)
# Radio fades: everything into the monitor's host dropped for 2 s of paper C (time-scale 3) six
# times around the onsets: both diagnoses once the data is back, every communication alarm
# cleared.
fdi_add_dds_test(lab_fades lab_fades_test.sh)
# The distance-driven radio: deploy/scenarios/radio_uturn.yaml's robots drive out of their RSU's
# 802.15.4 range and back: each vehicle's communication alarm raised and cleared, no
# diagnosis, the losses those of the model at each distance.
fdi_add_dds_test(lab_radio lab_radio_test.sh)
# A motorway in the lab (deploy/run.sh --motorway FILE --lab): three RSU hosts, seven vehicle
# hosts, the motorway channel between them deciding who hears whom; two handovers per platoon,
# every fault diagnosed once, nothing false.
fdi_add_dds_test(motorway_lab motorway_lab_test.sh)
set_tests_properties(integration.motorway_lab PROPERTIES TIMEOUT 240)
# The shared medium: a platoon that does not fit 802.15.4 refused with its figures, two hosts
# sharing one 1000 kbit/s medium, paper C through a medium it fits at the model's frame rate.
fdi_add_dds_test(lab_medium lab_medium_test.sh)
# DDS Security: paper C in the lab with every service secure (run.sh --lab --secure).
fdi_add_dds_test(run_lab_secure run_lab_test.sh ENV LAB_SECURE=1)
# Bad security documents: every service exits 2 naming the file and the reason. Its processes
# stop at their participant's creation or live 0.5 s: nothing of it is real-time, so it runs beside
# the unit tests.
fdi_add_dds_test(secure_documents secure_documents_test.sh)
set_tests_properties(integration.secure_documents PROPERTIES LABELS integration RUN_SERIAL FALSE)
# Outsiders (no security, another CA with the same subjects, self-signed permissions) and
# impersonation inside the PKI, beside a secure platoon.
fdi_add_dds_test(secure_outsiders secure_outsiders_test.sh)
# deploy/lib/supervise.sh alone (no DDS): restarts, back-off, the limit, SIGTERM.
add_test(NAME deploy.supervise COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/supervise_test.sh)
set_tests_properties(deploy.supervise PROPERTIES TIMEOUT 60
  ENVIRONMENT "FDI_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
# The launcher's supervision: a killed agent and an aborted console restarted mid-run.
fdi_add_dds_test(run_supervised run_supervised_test.sh)
# deploy/systemd's units checked by systemd-analyze verify against this build.
add_test(NAME deploy.systemd_units COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/systemd_units_test.sh)
set_tests_properties(deploy.systemd_units PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77
  ENVIRONMENT "FDI_SOURCE_DIR=${PROJECT_SOURCE_DIR};FDI_BIN=${PROJECT_BINARY_DIR}/bin")
# Bad input by hand: malformed scenarios (a run of 1e17 s, a period of 1 ns, a 2 MiB
# file) and command-line values (--log-level bogus, --seed -1, NaN and infinite times, history
# --since 1e300) given to fdi and the three services: exit 2 with the reason, never a signal or
# a hang. Every process stops before DDS, so it need not run alone.
add_test(NAME integration.bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_test.sh)
set_tests_properties(integration.bad_input PROPERTIES
  TIMEOUT 120
  LABELS integration
  ENVIRONMENT "FDI_BIN=${PROJECT_BINARY_DIR}/bin;FDI_SOURCE_DIR=${PROJECT_SOURCE_DIR};FDI_TEST_PROFILE=default;TEST_NAME=bad_input")
# The soak script, 1 minute: deploy/soak.sh --minutes 1 (20 agents at 100 Hz, the
# monitor, the console and its page in chromium) passes with its CSV and plot; the bounds' failure
# path on that CSV; a killed agent and a stopped monitor fail two short runs live. The longer
# soaks are run by hand (docs/ROBUSTNESS.md, "Soak").
fdi_add_dds_test(soak soak_test.sh)
set_tests_properties(integration.soak PROPERTIES TIMEOUT 600 LABELS "integration;realtime;soak")
