fdi_add_test(yaml_reader_test LIBS yaml-cpp)
