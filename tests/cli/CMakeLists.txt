# End-to-end tests of the `slung` program: they run the built executable on real files.
if(NOT TARGET slung OR NOT TARGET slung_sim)
  return()
endif()
file(GLOB cli_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
slung_add_gtest(slung_cli_tests SOURCES ${cli_test_sources})
target_compile_definitions(slung_cli_tests PRIVATE SLUNG_EXE="$<TARGET_FILE:slung>")
add_dependencies(slung_cli_tests slung)
