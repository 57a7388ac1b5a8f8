target_sources(fdi PRIVATE fdi_params.cpp scenario_loader.cpp)
