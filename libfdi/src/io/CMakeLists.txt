target_sources(fdi PRIVATE run_csv_writer.cpp)
