# The sensitivity campaign with unequal gains (docs/EVALUATION.md, "Sensitivity: the fine
# sweep"): sensitivity.yaml's grid, each run's platoon with its controller gains spread by up to
# ±30 % (drawn from the run's seed), to set beside the equal-gain one.
#   fdi evaluate --campaign deploy/campaigns/unequal_gains.yaml --rows unequal_gains.rows.csv
name: unequal_gains
scenarios: [bases/manoeuvres.yaml]
vehicles: [3, 10]
detectors: [adaptive, lag_compensated]
gain_spreads: [0.3]       # each k_i × (1 ± up to 30 %), drawn per run (model::SpreadGains)
seeds: 3
duration_s: 80
horizon_s: 10
faults:
  - none
  - {component: ir_front, kind: bias, magnitude: [-0.005, -0.01, -0.015, -0.02, -0.03, -0.04, -0.06], vehicle: [1, 2], start_s: 35}
  - {component: encoder_right, kind: gain, magnitude: [0.98, 0.95, 0.9, 0.85, 0.8, 0.7, 0.6, 0.5], vehicle: [1, 2], start_s: 35}
  - {component: gps, kind: drift, magnitude: [0.005, 0.01, 0.02, 0.03, 0.05], vehicle: [1, 2], start_s: 35}
  - {component: gyro, kind: bias, magnitude: [0.01, 0.02, 0.05, 0.1, 0.2, 0.3], vehicle: [1, 2], start_s: 35}
  - {component: accelerometer, kind: noise, magnitude: [0.02, 0.05, 0.1, 0.2], vehicle: [1, 2], start_s: 35}
  - {component: actuator, kind: bias, magnitude: [-0.01, -0.02, -0.05, -0.1], vehicle: [1, 2], start_s: 35}
