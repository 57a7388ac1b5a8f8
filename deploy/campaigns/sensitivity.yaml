# The sensitivity campaign (docs/EVALUATION.md, "Sensitivity"): the adaptive and the
# lag-compensated thresholds against fault sizes fine enough to find where detection and
# isolation start, for every fault kind with a size, on followers 1 and 2 of 3- and 10-vehicle
# platoons over the manoeuvres base, 3 seeds each, and the fault-free runs.
#   fdi evaluate --campaign deploy/campaigns/sensitivity.yaml --rows sensitivity.rows.csv --plots DIR
name: sensitivity
scenarios: [bases/manoeuvres.yaml]
vehicles: [3, 10]
detectors: [adaptive, lag_compensated]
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
