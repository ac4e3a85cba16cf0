# Every shipped file is exercised, so a format change can never break one unnoticed. The folders
# are listed at run time (the tests) or globbed at configure time with CONFIGURE_DEPENDS (the
# plans), so a new file is covered without editing a test:
#  - scenarios/*.yaml: loaded and flown for 2 s (ShippedScenario.LoadsAndFlies/<file>);
#  - sweeps/*.yaml: expanded into every case, the first case of each group flown for 2 s with
#    each controller (ShippedSweep.LoadsAndItsCasesFly/<file>);
#  - config/*.yaml: every section loaded, every controller hovering on it for 2 s
#    (ShippedVehicle.*/<file>);
#  - plans/*.yaml: run end to end through `slung plan` (ShippedPlan.<file>).
if(TARGET slung_sim AND TARGET slung_sweep)
  set(shipped_libs slung::sweep slung::sim slung::io)
  if(TARGET slung_bridge)
    list(APPEND shipped_libs slung::bridge)
  endif()
  slung_add_gtest(slung_shipped_tests
    SOURCES shipped_scenarios_test.cpp shipped_sweeps_test.cpp shipped_vehicles_test.cpp
    LIBS ${shipped_libs})
  if(TARGET slung_bridge)
    target_compile_definitions(slung_shipped_tests PRIVATE SLUNG_HAVE_BRIDGE)
  endif()
endif()

if(TARGET slung)
  file(GLOB plan_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/plans/*.yaml)
  foreach(plan IN LISTS plan_files)
    get_filename_component(stem ${plan} NAME_WE)
    # Each test writes into its own folder of the build tree.
    add_test(NAME ShippedPlan.${stem}
      COMMAND slung plan ${plan} --out ${CMAKE_CURRENT_BINARY_DIR}/plan_out/${stem} --no-plot)
    set_tests_properties(ShippedPlan.${stem} PROPERTIES TIMEOUT 120)
  endforeach()
endif()
