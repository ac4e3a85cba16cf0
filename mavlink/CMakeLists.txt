# MAVLink v2 codec: framing, CRC, a streaming parser and typed messages. Standard library only,
# so it builds wherever a C++20 compiler does (companion computers included).
file(GLOB mavlink_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(slung_mavlink STATIC ${mavlink_sources})
add_library(slung::mavlink ALIAS slung_mavlink)
target_include_directories(slung_mavlink PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(slung_mavlink PROPERTIES EXPORT_NAME mavlink)
slung_set_warnings(slung_mavlink)
