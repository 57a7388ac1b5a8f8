target_sources(fdi PRIVATE fdi_event.cpp residual_evaluator.cpp two_level_isolator.cpp)
