target_sources(fdi PRIVATE data_fault_diagnoser.cpp fdi_event.cpp residual_evaluator.cpp
                           two_level_isolator.cpp)
