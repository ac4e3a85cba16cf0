# OCP-QP solver tests: against the dense reference, LQR / closed-form unconstrained solutions,
# the shipped reference problem (data/qp, HPIPM's solution in tests/qp/data), statuses, input
# errors, allocation counting.
slung_add_gtest(slung_qp_tests
  SOURCES test_vs_dense.cpp test_unconstrained.cpp test_reference_problem.cpp
          test_status_errors.cpp test_warm_alloc.cpp test_decompose.cpp
  LIBS slung::qp slung::model slung::io slung_test_support
  ALLOC_COUNTER
  FLAKY_PRONE Status.TimeLimit* Separable.TimeLimit*)  # the time limit (on injected clocks)
target_include_directories(slung_qp_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench)
