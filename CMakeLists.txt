cmake_minimum_required(VERSION 3.25)
project(slung VERSION 0.1.0 LANGUAGES CXX)

# Release unless the user asks otherwise: the controller's timing figures mean nothing at -O0.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SLUNG_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SLUNG_BUILD_BENCH "Build the Google Benchmark executables" OFF)
option(SLUNG_BUILD_SIM "Build the MuJoCo simulator and the commands that use it" ON)
option(SLUNG_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(SLUNG_NATIVE "Tune for this CPU (-march=native); off gives a portable build" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

include(GNUInstallDirs)
include(cmake/SlungWarnings.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# ---- core library: Eigen only, one static library per module -------------------------------
# Modules are split so that each has its own link line and tests; slung::core bundles them.
# Each module links Eigen and the modules it uses, nothing else: SLUNG_DEPS_<module> lists them,
# and the test layering.core_includes checks that a module's files include no other module's
# headers (and nothing but Eigen and the standard library outside the core).
set(SLUNG_CORE_MODULES common model qp estimation control)
set(SLUNG_DEPS_common "")
set(SLUNG_DEPS_model common)
set(SLUNG_DEPS_qp common)
set(SLUNG_DEPS_estimation model common)
set(SLUNG_DEPS_control estimation model qp common)
set(SLUNG_CORE_TARGETS "")
foreach(module IN LISTS SLUNG_CORE_MODULES)
  file(GLOB_RECURSE module_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${module}/*.cpp)
  if(NOT module_sources)
    continue()
  endif()
  set(target slung_${module})
  add_library(${target} STATIC ${module_sources})
  add_library(slung::${module} ALIAS ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC Eigen3::Eigen)
  slung_set_warnings(${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${module})
  foreach(dep IN LISTS SLUNG_DEPS_${module})
    if(NOT TARGET slung_${dep})
      message(FATAL_ERROR "core module ${module} uses ${dep}, which is not defined before it")
    endif()
    target_link_libraries(${target} PUBLIC slung_${dep})
  endforeach()
  list(APPEND SLUNG_CORE_TARGETS ${target})
endforeach()

# The coupled 12×3 core's stage kernels also for AVX2 with FMA, taken at run time where the CPU
# has them (src/qp/ipm_kernels_avx2.hpp): the portable build stays runnable on any x86-64.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # The solver's hot functions at 64-byte boundaries, so that its timings do not move with
  # where unrelated code places them (docs/qp.md).
  target_compile_options(slung_qp PRIVATE -falign-functions=64)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/qp/ipm_kernels_avx2.cpp
    TARGET_DIRECTORY slung_qp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
endif()

add_library(slung_core INTERFACE)
add_library(slung::core ALIAS slung_core)
set_target_properties(slung_core PROPERTIES EXPORT_NAME core)
target_include_directories(slung_core INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(slung_core INTERFACE Eigen3::Eigen ${SLUNG_CORE_TARGETS})

# ---- thin layers on top ---------------------------------------------------------------------
add_subdirectory(mavlink)     # MAVLink v2 codec (standard library only), slung::mavlink
add_subdirectory(io)          # YAML loading (yaml-cpp), exported as slung::io
if(SLUNG_BUILD_SIM)
  add_subdirectory(sim)       # MuJoCo plant, scenarios, metrics (not installed)
  add_subdirectory(sweep)     # `slung sweep`: Monte-Carlo / grid evaluation on the sim (not installed)
endif()
add_subdirectory(bridge)      # MAVLink bridge to PX4 / ArduPilot (slung fly, sim --serve-mavlink)
add_subdirectory(apps/slung)  # the `slung` command-line program

if(SLUNG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SLUNG_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(cmake/SlungInstall.cmake)
