# Install rules and the exported CMake package: find_package(slung) gives slung::core (Eigen
# only), slung::io (YAML loading) and slung::mavlink (the MAVLink v2 codec, standard library only).
include(CMakePackageConfigHelpers)

set(SLUNG_EXPORTED ${SLUNG_CORE_TARGETS} slung_core slung_io slung_mavlink)
install(TARGETS ${SLUNG_EXPORTED} EXPORT slungTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/slung DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY io/include/slung DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY mavlink/include/slung DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT slungTargets NAMESPACE slung:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/slung)
configure_package_config_file(cmake/slungConfig.cmake.in
  ${PROJECT_BINARY_DIR}/slungConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/slung)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/slungConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/slungConfig.cmake ${PROJECT_BINARY_DIR}/slungConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/slung)
install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/slung/config)
if(TARGET slung)
  install(TARGETS slung RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
