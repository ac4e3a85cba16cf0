# The MAVLink bridge: frames, and (with the simulator) the end-to-end runs.
file(GLOB bridge_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
slung_add_gtest(slung_bridge_tests SOURCES ${bridge_test_sources} LIBS slung::bridge ALLOC_COUNTER)
