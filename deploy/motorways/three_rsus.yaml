# Three roadside units along 2 km of motorway and two platoons driving it (fdi_motorway plan
# deploy/motorways/three_rsus.yaml). rsu_a's and rsu_b's coverages overlap by 100 m; between
# rsu_b's and rsu_c's there are 20 m that neither covers. The platoons' sensors, dynamics and FDI are their scenarios'; the
# road only places them (leader at start_m + ∫speed, each vehicle gap_m behind), for which RSU
# hears which vehicle. Scenario paths are relative to this file.
name: three_rsus
road_length_m: 2000
channel: 802.11p-highway
duration_s: 80
rsus:
  - {name: rsu_a, position_m: 300, range_m: 350}
  - {name: rsu_b, position_m: 900, range_m: 350}
  - {name: rsu_c, position_m: 1620, range_m: 350}
platoons:
  - {platoon: 0, scenario: ../scenarios/paper_c.yaml, start_m: 100, speed_m_s: 20}
  - platoon: 1
    scenario: ../scenarios/paper_a.yaml
    start_m: 0
    gap_m: 30
    speed_m_s:
      - {until_s: 30, speed_m_s: 15}
      - {speed_m_s: 25}
faults:
  # 1 s before platoon 0's handover from rsu_a to rsu_b (at 25 s: its last vehicle, 50 m behind
  # the leader, enters rsu_b's coverage at 550 m)
  - {platoon: 0, vehicle: 1, component: ir_front, kind: bias, value: -0.08, at_m: 580}
  - {platoon: 1, vehicle: 2, component: encoder_right, kind: gain, value: 0.5, start_s: 50}
