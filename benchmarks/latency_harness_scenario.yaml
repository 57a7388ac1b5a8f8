# Latency harness scenario (benchmarks/latency_harness.sh): paper parameters, 3 vehicles,
# and sensor faults switched on and off every second so that the monitor raises and clears
# many alarms: follower 1's front IR and the leader's rear IR, alternately, from 6 s.
name: latency_harness
duration_s: 40
period_s: 0.01
seed: 3
platoon:
  vehicles: 3
faults:
  - {vehicle: 1, component: ir_front, kind: bias, value: -0.08, start_s: 6, end_s: 7}
  - {vehicle: 0, component: ir_rear, kind: bias, value: 0.08, start_s: 7, end_s: 8}
  - {vehicle: 1, component: ir_front, kind: bias, value: -0.08, start_s: 8, end_s: 9}
  - {vehicle: 0, component: ir_rear, kind: bias, value: 0.08, start_s: 9, end_s: 10}
  - {vehicle: 1, component: ir_front, kind: bias, value: -0.08, start_s: 10, end_s: 11}
  - {vehicle: 0, component: ir_rear, kind: bias, value: 0.08, start_s: 11, end_s: 12}
  - {vehicle: 1, component: ir_front, kind: bias, value: -0.08, start_s: 12, end_s: 13}
  - {vehicle: 0, component: ir_rear, kind: bias, value: 0.08, start_s: 13, end_s: 14}
  - {vehicle: 1, component: ir_front, kind: bias, value: -0.08, start_s: 14, end_s: 15}
  - {vehicle: 0, component: ir_rear, kind: bias, value: 0.08, start_s: 15, end_s: 16}
  - {vehicle: 1, component: ir_front, kind: bias, value: -0.08, start_s: 16, end_s: 17}
  - {vehicle: 0, component: ir_rear, kind: bias, value: 0.08, start_s: 17, end_s: 18}
  - {vehicle: 1, component: ir_front, kind: bias, value: -0.08, start_s: 18, end_s: 19}
  - {vehicle: 0, component: ir_rear, kind: bias, value: 0.08, start_s: 19, end_s: 20}
  - {vehicle: 1, component: ir_front, kind: bias, value: -0.08, start_s: 20, end_s: 21}
  - {vehicle: 0, component: ir_rear, kind: bias, value: 0.08, start_s: 21, end_s: 22}
  - {vehicle: 1, component: ir_front, kind: bias, value: -0.08, start_s: 22, end_s: 23}
  - {vehicle: 0, component: ir_rear, kind: bias, value: 0.08, start_s: 23, end_s: 24}
  - {vehicle: 1, component: ir_front, kind: bias, value: -0.08, start_s: 24, end_s: 25}
  - {vehicle: 0, component: ir_rear, kind: bias, value: 0.08, start_s: 25, end_s: 26}
  - {vehicle: 1, component: ir_front, kind: bias, value: -0.08, start_s: 26, end_s: 27}
  - {vehicle: 0, component: ir_rear, kind: bias, value: 0.08, start_s: 27, end_s: 28}
  - {vehicle: 1, component: ir_front, kind: bias, value: -0.08, start_s: 28, end_s: 29}
  - {vehicle: 0, component: ir_rear, kind: bias, value: 0.08, start_s: 29, end_s: 30}
  - {vehicle: 1, component: ir_front, kind: bias, value: -0.08, start_s: 30, end_s: 31}
  - {vehicle: 0, component: ir_rear, kind: bias, value: 0.08, start_s: 31, end_s: 32}
  - {vehicle: 1, component: ir_front, kind: bias, value: -0.08, start_s: 32, end_s: 33}
  - {vehicle: 0, component: ir_rear, kind: bias, value: 0.08, start_s: 33, end_s: 34}
  - {vehicle: 1, component: ir_front, kind: bias, value: -0.08, start_s: 34, end_s: 35}
  - {vehicle: 0, component: ir_rear, kind: bias, value: 0.08, start_s: 35, end_s: 36}
  - {vehicle: 1, component: ir_front, kind: bias, value: -0.08, start_s: 36, end_s: 37}
  - {vehicle: 0, component: ir_rear, kind: bias, value: 0.08, start_s: 37, end_s: 38}
  - {vehicle: 1, component: ir_front, kind: bias, value: -0.08, start_s: 38, end_s: 39}
  - {vehicle: 0, component: ir_rear, kind: bias, value: 0.08, start_s: 39, end_s: 40}
