# Paper scenario A (DESIGN §7): fault-free, with a disturbance: the leader's reference
# speed dips by 0.10 m/s (raised cosine) between 67 s and 71 s. No alarm may be raised.
name: paper_a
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
  profile:
    - {kind: speed_dip, start_s: 67, duration_s: 4, depth_m_s: 0.10}
faults: []
