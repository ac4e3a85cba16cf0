# Simulator tests (MuJoCo plant, inner loop, sensors, scenarios, closed loop). Only with the sim.
if(NOT TARGET slung_sim)
  return()
endif()
file(GLOB sim_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
slung_add_gtest(slung_sim_tests SOURCES ${sim_test_sources} LIBS slung::sim slung::io slung::control ${SLUNG_LODEPNG_LIB}
  FLAKY_PRONE Render.*  # a temp file
              Plant.SameSeedSameLogOtherSeedOtherLog Accelerometer.NoiseHasItsStandardDeviation*)  # seeds
