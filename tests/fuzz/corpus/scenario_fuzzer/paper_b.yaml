# Paper scenario B (DESIGN §7): one sensor fault: IR bias -0.08 m on follower 1's
# front range finder from 40 s. Only r_1 may fire; vehicle 1 ir_front is isolated.
name: paper_b
duration_s: 100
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
noise: {ir_m: 0.005, wheel_rad_s: 0.05, gyro_rad_s: 0.005, accel_m_s2: 0.01, roadside_m: 0.005,
        gps_speed_m_s: 0.03, gps_rate_hz: 10}
leader:
  profile: []
faults:
  - {vehicle: 1, component: ir_front, kind: bias, value: -0.08, start_s: 40}
