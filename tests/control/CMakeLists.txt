# Control tests. One executable per controller; add yours below with slung_add_gtest.

# SE(3) baseline: reference shaper, velocity estimator, controller ticks
# (NaN/bad input, no allocation) and closed loops on the nonlinear model (slung::model::Dynamics).
slung_add_gtest(slung_control_se3_tests
  SOURCES
    reference_shaper_test.cpp
    se3_velocity_estimator_test.cpp
    se3_controller_test.cpp
    se3_closed_loop_test.cpp
  LIBS slung::control
  ALLOC_COUNTER
  FLAKY_PRONE Se3ClosedLoop.HoversWithinCentimetresOnNoisyFixes  # seeded noise
              Se3VelocityEstimator.IsUnbiasedAndConsistentWithItsCovarianceOnNoisyFixes)

# MPC: DARE, LQR equivalence, closed loops on the nonlinear model, fallbacks, runtime tuning,
# no allocation in the tick.
slung_add_gtest(slung_control_mpc_tests
  SOURCES mpc_controller_test.cpp
  LIBS slung::control
  ALLOC_COUNTER
  FLAKY_PRONE MpcFallback.SolverFailureUsesPreviousPlanThenHover)  # the QP's time limit

# The full controller (filter + generator + MPC) in closed loop on the nonlinear model.
slung_add_gtest(slung_control_slung_controller_tests
  SOURCES mpc_slung_controller_test.cpp
  LIBS slung::control
  ALLOC_COUNTER
  FLAKY_PRONE SlungController.PlanTimeReportedOnTheTicksAPlanIsAdopted)  # wall-clock plan time

# Sway-free trajectory generator and its planner wrapper (threaded + deterministic modes).
slung_add_gtest(slung_control_generator_tests
  SOURCES trajectory_generator_test.cpp
  LIBS slung::control
  ALLOC_COUNTER
  FLAKY_PRONE TrajectoryPlanner.Threaded*)  # a worker thread

# The one function that fuses a Measurement into the filter (every controller with a filter uses it).
slung_add_gtest(slung_control_fusion_tests
  SOURCES measurement_fusion_test.cpp
  LIBS slung::control)
