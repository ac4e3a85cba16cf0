# The `slung` program. Each sub-command lives in its own cmd_*.cpp and registers itself
# (see command.hpp), so commands are added without touching main.cpp.
find_package(CLI11 REQUIRED)
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT TARGET slung_sim)
  list(FILTER app_sources EXCLUDE REGEX "/cmd_sim_[^/]*\\.cpp$")
endif()
add_executable(slung ${app_sources})
target_link_libraries(slung PRIVATE slung_core slung_io slung_bridge CLI11::CLI11)
if(TARGET slung_sim)
  target_link_libraries(slung PRIVATE slung_sim slung_sim_vehicle slung_sweep)
  target_compile_definitions(slung PRIVATE SLUNG_HAVE_SIM=1)
endif()
target_compile_definitions(slung PRIVATE SLUNG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                         SLUNG_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
slung_set_warnings(slung)
