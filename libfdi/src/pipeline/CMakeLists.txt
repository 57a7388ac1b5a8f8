target_sources(fdi PRIVATE monitor_frame.cpp fdi_pipeline.cpp pipeline_options.cpp pipeline_state.cpp)
