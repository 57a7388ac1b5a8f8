# The detectors at equal false-alarm rates (docs/EVALUATION.md "ROC"): each of the
# five system-level detectors at threshold scales from 1/4 to 8 (θ and ε of the adaptive
# threshold, θ of the fixed one, h of CUSUM and GLR, θ and ε_τ of the lag-compensated one, all
# × the scale), on the two
# disturbance-rich bases, fault-free and with four faults that reach the control loop (a GPS
# fault never does: it is for the component level alone) from 50 s, 5 seeds.
#   fdi evaluate --campaign deploy/campaigns/roc.yaml --rows roc.rows.csv --plots roc_plots
name: roc
scenarios: [../scenarios/paper_a.yaml, bases/manoeuvres.yaml]
vehicles: [3, 5]
detectors: [adaptive, fixed, cusum, glr, lag_compensated]
threshold_scales: [0.25, 0.5, 1, 2, 4, 8]
seeds: 5
duration_s: 80
horizon_s: 10
faults:
  - none
  - {component: ir_front, kind: bias, magnitude: -0.04, vehicle: [1, 2], start_s: 50}
  - {component: encoder_right, kind: gain, magnitude: 0.5, vehicle: [1, 2], start_s: 50}
  - {component: actuator, kind: bias, magnitude: -0.1, vehicle: [1, 2], start_s: 50}
  - {component: ir_front, kind: bias, magnitude: -0.02, vehicle: [1, 2], start_s: 50}
