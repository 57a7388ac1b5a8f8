# Three platoons watched by one roadside unit (rsu_monitor --fleet deploy/fleets/three_platoons.yaml):
# each its own scenario (roster, parameters, roadside sensor), run, pipeline and alarms.
# Scenario paths are relative to this file. Per platoon: platoon and scenario (required);
# duration_s, seed, vehicles (optional: override the scenario's, as --duration, --seed,
# --vehicles do for a monitor of one platoon).
platoons:
  - {platoon: 0, scenario: ../scenarios/paper_c.yaml}
  - {platoon: 1, scenario: ../scenarios/paper_a.yaml, duration_s: 58}
  - {platoon: 2, scenario: ../scenarios/paper_c.yaml, duration_s: 40}
