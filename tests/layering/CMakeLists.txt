# The core library (src/, include/slung) uses Eigen and the standard library only, and each module
# includes only the modules it links (SLUNG_DEPS_<module>, top CMakeLists.txt). Lists are passed
# comma-separated.
list(JOIN SLUNG_CORE_MODULES "," modules)
set(deps_args "")
foreach(module IN LISTS SLUNG_CORE_MODULES)
  list(JOIN SLUNG_DEPS_${module} "," deps)
  list(APPEND deps_args "-DDEPS_${module}=${deps}")
endforeach()
add_test(NAME layering.core_includes
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DMODULES=${modules} ${deps_args}
          -P ${PROJECT_SOURCE_DIR}/cmake/check_core_includes.cmake)
