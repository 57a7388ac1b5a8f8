

name: paper_c            # *
duration_s: 10           # * ≥ period_s, ≤ 1e9·period_s (at most 10^9 ticks)
period_s: 0.01           # * control/sample period T, [0.0001, 1]; substep = largest h ≤ 1 ms dividing T
seed: 1                  # * noise seed, in [0, 2^63)
platoon:                 # *
  vehicles: 3            # * n in [2, 10000]; vehicle 0 is the leader
  length_m: 0.25         # per vehicle: a scalar or a list of n
  gains: 1.0             # k_i > 0, per vehicle
  engine_tau_s: 0.20     # τ_i > 0, per vehicle
  headway_s: 2.0         # t_h ≥ 0
  min_gap_m: 0.10        # Δd > 0; desired spacing d* = t_h·v_ref + Δd
  cruise_speed_m_s: 0.20 # v_c ≥ 0
  wheel_radius_m: 0.033
  wheelbase_m: 0.16
  origin: {lat_deg: 45.75, lon_deg: 21.23, heading_deg: 0}   # heading from east, CCW
noise:                   # 1σ; all ≥ 0
  ir_m: 0.005
  wheel_rad_s: 0.05
  gyro_rad_s: 0.005
  accel_m_s2: 0.01
  roadside_m: 0.005
  gps_speed_m_s: 0.03    # σ of the speed from two consecutive fixes (position σ = this/(rate·√2))
  gps_rate_hz: 10        # fixes per second, ≤ 1/period_s
leader:
  profile:               # added to the cruise speed
    - {kind: speed_dip, start_s: 67, duration_s: 4, depth_m_s: 0.10}   # raised cosine
    - {kind: step, start_s: 80, delta_m_s: 0.05}
    - {kind: sinusoid, start_s: 10, duration_s: 20, amplitude_m_s: 0.02, period_s: 5}
road:                    # curved stretches by arc length; straight elsewhere; ω = κ(s)·v
  - {start_m: 5, length_m: 3, curvature_1_m: 0.5}   # κ > 0 turns left
initial:                 # start away from equilibrium (default: at equilibrium)
  gap_error_m: 0.0       # d_j(0) − d*, scalar or n−1 list
  speed_error_m_s: 0.0   # v_i(0) − v_ref(0), scalar or n list
faults:
  - {vehicle: 1, component: ir_front, kind: bias, value: -0.08, start_s: 28, end_s: 60}
fdi:                     # detector parameters (DESIGN §6–§7)
  pole_s: -2.0
  residual_filter_s: 0.5
  epsilon: 0.6
  theta_m_s: 0.012
  window_s: 3.0
  confirm_samples: 20
  warmup_s: 5.0
  isolation_window_s: 5.0
  component: {filter_s: 0.5, gps_filter_s: 1.0, ir_m: 0.03, wheel_gyro_rad_s: 0.3,
              increment_m_s: 0.02, increment_window_s: 2.0, gps_m_s: 0.03}
```

