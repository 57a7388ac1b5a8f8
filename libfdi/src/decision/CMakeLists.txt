target_sources(fdi PRIVATE block_cusum.cpp candidate_likelihood.cpp data_fault_diagnoser.cpp fdi_event.cpp residual_evaluator.cpp sensor_exclusion.cpp
                           two_level_isolator.cpp)
