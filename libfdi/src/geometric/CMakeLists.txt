target_sources(
  fdi
  PRIVATE subspace.cpp
          subspace_iteration.cpp
          conditioned_invariant.cpp
          unobservability_subspace.cpp
          pole_placement.cpp
          zero_order_hold.cpp
          residual_generator_design.cpp
          residual_generator.cpp
          bank_analysis.cpp
          monitor_bank.cpp)
