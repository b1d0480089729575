include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS polyhit_kernels polyhit_kernel_bodies EXPORT polyhitTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/kernels/include/polyhit
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/kernels/include/polyhit/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/polyhit)
install(EXPORT polyhitTargets NAMESPACE polyhit::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/polyhit)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/polyhitConfig.cmake.in
  ${PROJECT_BINARY_DIR}/polyhitConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/polyhit)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/polyhitConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/polyhitConfig.cmake ${PROJECT_BINARY_DIR}/polyhitConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/polyhit)
