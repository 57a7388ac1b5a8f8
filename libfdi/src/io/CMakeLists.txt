target_sources(fdi PRIVATE)
