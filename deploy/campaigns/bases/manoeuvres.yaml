# A disturbance-rich base for campaigns (fdi evaluate --campaign): the leader weaves its speed
# (sinusoid 10–30 s), brakes (a step down at 45 s, back up at 60 s), dips (67–71 s), and the road
# curves twice (a left and a right bend). Fault-free: a campaign adds its fault.
name: manoeuvres
duration_s: 80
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
    - {kind: sinusoid, start_s: 10, duration_s: 20, amplitude_m_s: 0.02, period_s: 5}
    - {kind: step, start_s: 45, delta_m_s: -0.05}
    - {kind: step, start_s: 60, delta_m_s: 0.05}
    - {kind: speed_dip, start_s: 67, duration_s: 4, depth_m_s: 0.10}
road:
  - {start_m: 2, length_m: 1.5, curvature_1_m: 0.5}
  - {start_m: 8, length_m: 1.5, curvature_1_m: -0.5}
faults: []
