# integration.motorway (motorway_test.sh): three RSUs, two platoons (3 and 4 vehicles), two
# handovers each — one where the coverages overlap, one after a coverage gap — and faults
# before, across and after them (build/bin/fdi_motorway plan tests/integration/motorways/handovers.yaml).
name: handovers
road_length_m: 2000
channel: 802.11p-highway
duration_s: 80
rsus:
  - {name: rsu_a, position_m: 300, range_m: 350}
  - {name: rsu_b, position_m: 900, range_m: 350}
  - {name: rsu_c, position_m: 1620, range_m: 350}
platoons:
  - {platoon: 0, scenario: ../../../deploy/scenarios/paper_c.yaml, start_m: 100, speed_m_s: 20}
  - platoon: 1
    scenario: ../scenarios/paper_c_four.yaml
    start_m: 60
    gap_m: 20
    speed_m_s:
      - {until_s: 30, speed_m_s: 15}
      - {speed_m_s: 25}
faults:
  # 1 s before platoon 0's handover rsu_a → rsu_b (25.0 s): diagnosed within it, by rsu_a
  - {platoon: 0, vehicle: 1, component: ir_front, kind: bias, value: -0.08, at_m: 580}
  # far from any handover, under rsu_b
  - {platoon: 0, vehicle: 2, component: encoder_right, kind: gain, value: 0.5, start_s: 42}
  # 0.4 s before platoon 1's handover rsu_a → rsu_b (34.0 s): its diagnosis (≈ 1 s) falls after it,
  # by rsu_b, on the episode rsu_a began (its component alarms raised under rsu_a)
  - {platoon: 1, vehicle: 2, component: encoder_right, kind: gain, value: 0.5, start_s: 33.6}
  # after platoon 1's second handover (after the gap), under rsu_c
  - {platoon: 1, vehicle: 3, component: ir_front, kind: bias, value: -0.08, start_s: 72}
