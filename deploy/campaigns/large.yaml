# A large fault campaign (docs/EVALUATION.md, "Campaigns", for its run time): two disturbance-
# rich bases × platoons of 3, 5, 10 and 20 × the five detectors × every component with faults of
# several kinds and magnitudes on followers 1 and 2 × 5 seeds, and the fault-free runs.
#   fdi evaluate --campaign deploy/campaigns/large.yaml --rows large.rows.csv
# It resumes where it stopped (the rows say which runs are done).
name: large
scenarios: [../scenarios/paper_a.yaml, bases/manoeuvres.yaml]
vehicles: [3, 5, 10, 20]
detectors: [adaptive, fixed, cusum, glr, lag_compensated]
seeds: 5
duration_s: 80
horizon_s: 10
faults:
  - none
  - {component: ir_front, kind: bias, magnitude: [-0.02, -0.04, -0.08], vehicle: [1, 2], start_s: 35}
  - {component: ir_rear, kind: stuck, vehicle: [1, 2], start_s: 35}
  - {component: encoder_right, kind: gain, magnitude: [0.5, 0.8, 1.2], vehicle: [1, 2], start_s: 35}
  - {component: encoder_left, kind: dropout, vehicle: [1, 2], start_s: 35}
  - {component: gps, kind: drift, magnitude: [0.05, 0.1, 0.2], vehicle: [1, 2], start_s: 35}
  - {component: gyro, kind: bias, magnitude: [0.1, 0.3], vehicle: [1, 2], start_s: 35}
  - {component: accelerometer, kind: noise, magnitude: 0.2, vehicle: [1, 2], start_s: 35}
  - {component: actuator, kind: bias, magnitude: -0.1, vehicle: [1, 2], start_s: 35}
