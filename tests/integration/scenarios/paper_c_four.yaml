# Paper scenario C (DESIGN §7): two faults one after the other on a straight road.
# IR bias -0.08 m on follower 1's front range finder at 28 s; follower 2's right wheel
# encoder reads half its speed (gain 0.5) from 53 s.
name: paper_c_four
duration_s: 100
period_s: 0.01
seed: 1
platoon:
  vehicles: 4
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
faults: []
