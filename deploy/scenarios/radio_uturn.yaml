# The paper's robots (DESIGN §7) drive 3.5 m away from a roadside unit, make a U-turn of
# 0.5 m radius and come back, with no fault. The RSU's 802.15.4 radio is weak (50 % of its frames
# lost at 3.9 m): every vehicle drives out of its range in the turn and back into it. In the lab
# (deploy/run.sh --lab, deploy/netlab.sh radio) each vehicle then raises its communication alarm
# and clears it when it is back; nothing else is diagnosed.
name: radio_uturn
duration_s: 60
period_s: 0.01
seed: 1
platoon:
  vehicles: 3
  length_m: 0.25
  gains: 1.0
  engine_tau_s: 0.20
  headway_s: 2.0
  min_gap_m: 0.10
  cruise_speed_m_s: 0.20
  wheel_radius_m: 0.033
  wheelbase_m: 0.16
  origin: {lat_deg: 45.75, lon_deg: 21.23, heading_deg: 0}
road:
  - {start_m: 3.5, length_m: 1.5708, curvature_1_m: 2.0}
radio:
  preset: 802.15.4
  rsu: {x_m: 0, y_m: 0}
  range_m: 3.9
  shadowing_db: 0
