# `slung sweep`: sweep files, cases, criteria, the runner and the shipped smoke sweep. Only with the sim.
if(NOT TARGET slung_sweep)
  return()
endif()
file(GLOB sweep_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
slung_add_gtest(slung_sweep_tests SOURCES ${sweep_test_sources} LIBS slung::sweep slung::sim slung::io)
