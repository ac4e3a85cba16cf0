slung_add_gtest(slung_estimation_tests
  SOURCES settings_test.cpp heading_test.cpp consistency_test.cpp convergence_test.cpp
          disturbance_test.cpp bad_input_test.cpp allocation_test.cpp observability_test.cpp
          specific_force_test.cpp jump_detector_test.cpp hover_tuning_test.cpp cable_tension_test.cpp
          vertical_thrust_test.cpp gust_adaptation_test.cpp
  LIBS slung::estimation
  ALLOC_COUNTER
  FLAKY_PRONE KickDetector.NoFalseKickInQuietHover JumpDetector.WithoutAJumpTheStatisticIsChiSquare)  # seeds

# The YAML loader and the observer wrapper (they sit in io and control, on top of estimation).
slung_add_gtest(slung_estimation_io_tests
  SOURCES estimator_yaml_test.cpp observed_controller_test.cpp
  LIBS slung::io slung::control
  ALLOC_COUNTER)

# The filter beside the SE(3) baseline on the MuJoCo plant (thesis 6.2.2, impulse at hover).
if(TARGET slung_sim)
  slung_add_gtest(slung_estimation_sim_tests SOURCES sim_impulse_test.cpp LIBS slung::sim slung::io slung::control)
endif()
