target_sources(fdi PRIVATE run_csv_writer.cpp run_csv_reader.cpp file_error.cpp yaml_reader.cpp
                           position_file.cpp)
