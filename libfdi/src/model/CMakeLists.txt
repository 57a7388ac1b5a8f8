target_sources(fdi PRIVATE platoon_params.cpp monitor_model.cpp)
