slung_add_gtest(slung_io_tests
  SOURCES yaml_reader_test.cpp vehicle_yaml_test.cpp mpc_yaml_test.cpp qp_problem_json_test.cpp
  LIBS slung::io
  FLAKY_PRONE VehicleYaml.* MpcYaml.*)  # temp files
