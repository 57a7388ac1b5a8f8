# A small fault campaign (fdi evaluate --campaign deploy/campaigns/small.yaml): a few minutes on
# 2 cores. Every list is an axis of the grid; the runs are every combination (docs/EVALUATION.md,
# "Campaigns"). A campaign replaces each base scenario's own faults with its one fault a run.
name: small
# The base scenarios: platoon, gains, leader manoeuvres, noise, FDI parameters (paths relative to
# this file). paper_a is fault-free paper A (speed changes of the leader).
scenarios: [../scenarios/paper_a.yaml]
vehicles: [3, 5]
detectors: [adaptive, cusum]
seeds: 2                   # seeds 1..2 of each combination
duration_s: 80              # the leader's speed dip is at 67–71 s
horizon_s: 10              # a fault must be detected and isolated within 10 s of its onset
faults:
  - none                   # fault-free runs: false alarms
  - {component: ir_front, kind: bias, magnitude: [-0.02, -0.08], vehicle: [1, 2], start_s: 30}
  - {component: encoder_right, kind: gain, magnitude: 1.1, vehicle: 2, start_s: 30}
  - {component: gps, kind: drift, magnitude: 0.5, vehicle: 1, start_s: 30}
