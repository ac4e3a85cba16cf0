slung_add_gtest(slung_model_tests
  SOURCES validation_test.cpp dynamics_test.cpp linearization_test.cpp discretization_test.cpp
          helpers_test.cpp attitude_test.cpp allocation_test.cpp
  LIBS slung::model
  ALLOC_COUNTER
  FLAKY_PRONE MatrixExponential.DiagonalNilpotentAndInverse)  # Eigen's Random()
