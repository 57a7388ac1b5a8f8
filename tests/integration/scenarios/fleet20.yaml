# One fault-free platoon of 20 vehicles for the fleet console's browser test (10 of them from one
# monitor: web_console_fleet_test.sh). Warm-up 4 s, so that the run is short.
name: fleet20
duration_s: 12
period_s: 0.01
seed: 11
platoon:
  vehicles: 20
fdi:
  warmup_s: 4
