# fleet20.yaml with follower 7's front range finder reading 0.08 m short from 5 s: the platoon of
# the fleet that has alarms (offline, `fdi diagnose`: R1 of vehicle 7 at 5.42 s, r7 and the
# diagnosis "vehicle 7 ir_front" at 5.79 s; fleet20.yaml alone: no event).
name: fleet20_fault
duration_s: 12
period_s: 0.01
seed: 11
platoon:
  vehicles: 20
fdi:
  warmup_s: 4
faults:
  - {vehicle: 7, component: ir_front, kind: bias, value: -0.08, start_s: 5}
