include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS epobvh EXPORT epobvhTargets)
install(TARGETS epobvh_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/epobvh)
install(EXPORT epobvhTargets NAMESPACE epobvh:: DESTINATION ${config_dir})
configure_package_config_file(cmake/epobvhConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/epobvhConfig.cmake INSTALL_DESTINATION ${config_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/epobvhConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/epobvhConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/epobvhConfigVersion.cmake DESTINATION ${config_dir})
