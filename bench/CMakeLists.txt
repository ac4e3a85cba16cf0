# Google Benchmark executables (option SLUNG_BUILD_BENCH). They print median/min/max per case;
# nothing here is a pass/fail test. Add one executable per module: slung_add_bench(name src...).
find_package(benchmark REQUIRED)

function(slung_add_bench name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE slung_core slung_io benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE SLUNG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  slung_set_warnings(${name})
endfunction()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_qp.cpp)
  slung_add_bench(bench_qp bench_qp.cpp)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/model_bench.cpp)
  slung_add_bench(model_bench model_bench.cpp)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/estimation_bench.cpp)
  slung_add_bench(estimation_bench estimation_bench.cpp)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mpc_bench.cpp)
  slung_add_bench(mpc_bench mpc_bench.cpp)
endif()
