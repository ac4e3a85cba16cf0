# The bridge between slung's core and MAVLink autopilots: frame conversions, the link, the
# offboard state machine and `slung fly`'s loop. A thin layer: the control law stays in the core.
file(GLOB bridge_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(slung_bridge STATIC ${bridge_sources})
add_library(slung::bridge ALIAS slung_bridge)
target_include_directories(slung_bridge PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(slung_bridge PUBLIC slung_control slung_mavlink slung_io)
slung_set_warnings(slung_bridge)

# The simulated PX4 vehicle behind `slung sim --serve-mavlink` (only with the simulator).
if(TARGET slung_sim)
  add_library(slung_sim_vehicle STATIC ${CMAKE_CURRENT_SOURCE_DIR}/sim_src/sim_vehicle.cpp)
  target_link_libraries(slung_sim_vehicle PUBLIC slung_bridge slung_sim)
  slung_set_warnings(slung_sim_vehicle)
endif()
