# Test suite. Each module has its own folder with a CMakeLists.txt that calls slung_add_gtest.
find_package(GTest REQUIRED)
include(GoogleTest)

# Counts global operator new calls: link it into a test to prove a hot path allocates nothing.
add_library(slung_alloc_counter OBJECT support/alloc_counter.cpp)
target_include_directories(slung_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)

# The tests' own oracles (not part of the installed libraries): the dense-KKT reference solver
# and the condensed closed form the OCP-QP solver is checked against.
add_library(slung_test_support STATIC support/dense_reference.cpp)
target_include_directories(slung_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(slung_test_support PUBLIC slung::qp)
slung_set_warnings(slung_test_support)

# slung_add_gtest(NAME SOURCES a.cpp b.cpp LIBS slung::model [ALLOC_COUNTER]
#                 [FLAKY_PRONE Suite.Test Suite.Prefix* ...])
# FLAKY_PRONE: gtest filter patterns of this binary's tests that involve threads, the wall clock,
# sockets, temp files or random seeds. They get the ctest label `flaky-prone`, which
# scripts/flake_check.sh runs 200 times in a row beside a CPU hog (docs/contributing.md).
# NAME is slung_<module>[_<part>]_tests (slung_qp_tests, slung_control_mpc_tests), the module
# being the folder under tests/, so `build/bin/slung_*_tests` lists every test binary and a name
# says which module it tests.
function(slung_add_gtest name)
  cmake_parse_arguments(ARG "ALLOC_COUNTER" "" "SOURCES;LIBS;FLAKY_PRONE" ${ARGN})
  if(NOT name MATCHES "^slung_[a-z0-9]+(_[a-z0-9]+)*_tests$")
    message(FATAL_ERROR "slung_add_gtest(${name}): a test binary is named slung_<module>[_<part>]_tests, "
                        "e.g. slung_control_mpc_tests (docs/contributing.md, Names and files)")
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(${name} PRIVATE
    SLUNG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SLUNG_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  if(ARG_ALLOC_COUNTER)
    target_sources(${name} PRIVATE $<TARGET_OBJECTS:slung_alloc_counter>)
  endif()
  slung_set_warnings(${name})
  set(env "")
  if(SLUNG_SANITIZE)
    set(env ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/support/lsan.supp")
  endif()
  # PRE_TEST: discovery at ctest time, so building never runs a test binary.
  if(ARG_FLAKY_PRONE)
    list(JOIN ARG_FLAKY_PRONE ":" filter)
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
      TEST_FILTER "-${filter}" PROPERTIES ${env})
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
      TEST_FILTER "${filter}" PROPERTIES ${env} LABELS flaky-prone)
  else()
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 PROPERTIES ${env})
  endif()
endfunction()

file(GLOB test_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS test_dirs)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
    # Every test is labelled with its module, the folder: `ctest -L '^qp$'`.
    get_filename_component(module ${dir} NAME)
    set_property(DIRECTORY ${dir} PROPERTY LABELS ${module})
  endif()
endforeach()
