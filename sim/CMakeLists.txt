# slung::sim — the MuJoCo plant, inner loop, sensors, disturbances, scenarios, logs and metrics.
# Kept apart from the core library, which must never depend on it.
find_package(mujoco REQUIRED)
# Headless rendering (--render): OSMesa for the GL context, lodepng for the PNG files.
find_library(SLUNG_OSMESA_LIB OSMesa REQUIRED)
find_library(SLUNG_LODEPNG_LIB lodepng REQUIRED)
file(GLOB_RECURSE sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(sim_sources)
  add_library(slung_sim STATIC ${sim_sources})
  add_library(slung::sim ALIAS slung_sim)
  target_include_directories(slung_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(slung_sim PUBLIC slung_core slung_io mujoco::mujoco
                        PRIVATE ${SLUNG_OSMESA_LIB} ${SLUNG_LODEPNG_LIB})
  target_compile_definitions(slung_sim PUBLIC SLUNG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  slung_set_warnings(slung_sim)
endif()
