# 12 vehicles (over Fast DDS's default limit of 10 instances per reader): the last follower's
# front range finder reads 0.08 m short from 10 s.
name: platoon12
duration_s: 20
period_s: 0.01
seed: 7
platoon:
  vehicles: 12
faults:
  - {vehicle: 11, component: ir_front, kind: bias, value: -0.08, start_s: 10}
