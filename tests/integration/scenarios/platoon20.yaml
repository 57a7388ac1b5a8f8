# 20 vehicles at 100 Hz for the web console's load test: follower 7's front range finder reads
# 0.08 m short from 12 s (so the page has alarms to show beside 19 spacings and 40 plots).
name: platoon20
duration_s: 30
period_s: 0.01
seed: 11
platoon:
  vehicles: 20
faults:
  - {vehicle: 7, component: ir_front, kind: bias, value: -0.08, start_s: 12}
