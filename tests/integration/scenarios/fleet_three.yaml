# integration.fleet_monitor: three platoons of one roadside unit (rsu_monitor --fleet), time-
# scaled by the test: 0 paper C (both diagnoses), 1 paper A cut before its speed dip (no alarm),
# 2 paper C cut at 40 s (the first diagnosis only).
platoons:
  - {platoon: 0, scenario: ../../../deploy/scenarios/paper_c.yaml, duration_s: 58}
  - {platoon: 1, scenario: ../../../deploy/scenarios/paper_a.yaml, duration_s: 58}
  - {platoon: 2, scenario: ../../../deploy/scenarios/paper_c.yaml, duration_s: 40}
