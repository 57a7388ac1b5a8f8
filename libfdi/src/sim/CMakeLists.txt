target_sources(fdi PRIVATE
  fault.cpp
  gaussian_noise.cpp
  local_tangent_plane.cpp
  longitudinal_dynamics.cpp
  platoon_simulator.cpp
  reference_profile.cpp
  roadside_sensor.cpp
  sensor_fault_injector.cpp
  simulated_vehicle.cpp
  simulation_config.cpp
  spacing_controller.cpp)
