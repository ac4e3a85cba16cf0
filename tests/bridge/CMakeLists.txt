# The MAVLink bridge: frames, thrust model, clock, settings; and (with the simulator) the
# end-to-end runs of `slung sim --serve-mavlink` + `slung fly` over loopback UDP.
file(GLOB bridge_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER bridge_test_sources EXCLUDE REGEX "/e2e_test\\.cpp$")
slung_add_gtest(slung_bridge_tests SOURCES ${bridge_test_sources} LIBS slung::bridge ALLOC_COUNTER
  FLAKY_PRONE Planner/FlyTick.* FlyStaleness.* FlyLog.* FlySettings.* Mission.* Link.*)  # temp files, a thread, sockets

if(TARGET slung_sim_vehicle AND TARGET slung)
  slung_add_gtest(slung_bridge_e2e_tests SOURCES e2e_test.cpp LIBS slung::sim slung_sim_vehicle
    FLAKY_PRONE MavlinkEndToEnd.*)  # two processes on the wall clock, sockets, temp files
  target_compile_definitions(slung_bridge_e2e_tests PRIVATE SLUNG_EXECUTABLE="$<TARGET_FILE:slung>")
  add_dependencies(slung_bridge_e2e_tests slung)
  if(SLUNG_SANITIZE)
    target_compile_definitions(slung_bridge_e2e_tests PRIVATE SLUNG_SANITIZED)  # a larger QP budget
  endif()
endif()
