# An actuator fault of the leader: its engine gets 0.1 m/s² less than its controller asks for
# from 40 s (DESIGN §3.2: a fault f = Δu/k in the control law). No sensor is wrong, so no
# component residual moves: the two-level isolation must conclude "actuator or unmonitored"
# (for the leader: every residual in alarm), within 1.5 s of the system alarm.
name: actuator_leader
duration_s: 60
period_s: 0.01
seed: 1
platoon:
  vehicles: 3
noise: {ir_m: 0.005, wheel_rad_s: 0.05, gyro_rad_s: 0.005, accel_m_s2: 0.01, roadside_m: 0.005,
        gps_speed_m_s: 0.03, gps_rate_hz: 10}
faults:
  - {vehicle: 0, component: actuator, kind: bias, value: -0.1, start_s: 40}
