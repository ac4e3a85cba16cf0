# OCP-QP solver tests: against the dense reference, LQR / closed-form unconstrained solutions,
# the shipped reference problem (data/qp, HPIPM's solution in tests/qp/data), statuses, input
# errors, allocation counting.
slung_add_gtest(slung_qp_tests
  SOURCES vs_dense_test.cpp unconstrained_test.cpp reference_problem_test.cpp
          status_errors_test.cpp warm_alloc_test.cpp decompose_test.cpp
          data_change_test.cpp kernels_test.cpp lanes_test.cpp
  LIBS slung::qp slung::io slung_test_support
  ALLOC_COUNTER
  FLAKY_PRONE Status.TimeLimit* Separable.TimeLimit*)  # the time limit (on injected clocks)
# kernels_test.cpp tests the solver's private kernels header.
target_include_directories(slung_qp_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench ${PROJECT_SOURCE_DIR}/src/qp)
