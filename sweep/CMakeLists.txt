# slung::sweep — Monte-Carlo and grid evaluation of the controllers (`slung sweep`): sweep files,
# cases, parallel runs of the simulator, the envelope's criteria and the reports. On top of
# slung::sim; not installed.
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
file(GLOB_RECURSE sweep_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(slung_sweep STATIC ${sweep_sources})
add_library(slung::sweep ALIAS slung_sweep)
target_include_directories(slung_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slung_sweep PUBLIC slung_sim PRIVATE yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
slung_set_warnings(slung_sweep)
