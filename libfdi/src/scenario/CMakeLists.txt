target_sources(fdi PRIVATE scenario_loader.cpp)
