# slung::io — loading vehicle files (YAML) and OCP-QP problem files (JSON) into the core
# library's validated structs.
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
file(GLOB_RECURSE io_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
set(io_scope PUBLIC)
if(io_sources)
  add_library(slung_io STATIC ${io_sources})
else()  # nothing to compile yet: keep the target so dependants and the export stay valid
  add_library(slung_io INTERFACE)
  set(io_scope INTERFACE)
endif()
add_library(slung::io ALIAS slung_io)
set_target_properties(slung_io PROPERTIES EXPORT_NAME io)
target_include_directories(slung_io ${io_scope}
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(slung_io ${io_scope} slung_core yaml-cpp)
if(io_sources)
  target_link_libraries(slung_io PRIVATE nlohmann_json::nlohmann_json)
  slung_set_warnings(slung_io)
endif()
