# integration.motorway_lab (motorway_lab_test.sh): three RSUs, each on its own emulated host,
# two platoons (3 and 4 vehicles), each vehicle on its own host, and the lab's motorway channel
# between every RSU's host and every vehicle's (deploy/run.sh --motorway FILE --lab): a tenth of
# the frames lost at range_m, half some 20 % further. The coverages overlap by 200 m: two
# handovers per platoon, each where the next RSU hears the whole platoon while the former still
# does. Faults before, across and after the handovers
# (build/bin/fdi_motorway plan tests/integration/motorways/lab_handovers.yaml).
name: lab_handovers
road_length_m: 1800
channel: 802.11p-highway
shadowing_db: 1
channel_seed: 5
duration_s: 60
rsus:
  - {name: rsu_a, position_m: 300, range_m: 350}
  - {name: rsu_b, position_m: 800, range_m: 350}
  - {name: rsu_c, position_m: 1300, range_m: 350}
platoons:
  - {platoon: 0, scenario: ../../../deploy/scenarios/paper_c.yaml, start_m: 100, speed_m_s: 20}
  - {platoon: 1, scenario: ../scenarios/paper_c_four.yaml, start_m: 80, gap_m: 20, speed_m_s: 22}
faults:
  # before any handover, under rsu_a
  - {platoon: 0, vehicle: 1, component: ir_front, kind: bias, value: -0.08, start_s: 10}
  # about 1 s before platoon 1's first handover (19.55 s in the plan; in the lab, where rsu_b
  # receives the platoon well, 18.7-18.9 s): its diagnosis (≈ 1 s) by whichever RSU holds the
  # platoon then
  - {platoon: 1, vehicle: 2, component: encoder_right, kind: gain, value: 0.5, start_s: 17.7}
  # after both platoons' second handovers (42.3 s and 45 s), under rsu_c
  - {platoon: 0, vehicle: 2, component: encoder_right, kind: gain, value: 0.5, start_s: 50}
  - {platoon: 1, vehicle: 3, component: ir_front, kind: bias, value: -0.08, start_s: 50}
