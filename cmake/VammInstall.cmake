include(CMakePackageConfigHelpers)

set(VAMM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/vamm)
install(DIRECTORY include/vamm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/vamm/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vamm)

set(VAMM_EXPORTED vamm)
if(VAMM_HAVE_URDF)
  list(APPEND VAMM_EXPORTED vamm_urdf)
endif()
install(TARGETS ${VAMM_EXPORTED} EXPORT vammTargets)
install(EXPORT vammTargets NAMESPACE vamm:: DESTINATION ${VAMM_CMAKE_DIR})

configure_package_config_file(cmake/vammConfig.cmake.in ${PROJECT_BINARY_DIR}/vammConfig.cmake
                              INSTALL_DESTINATION ${VAMM_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/vammConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/vammConfig.cmake ${PROJECT_BINARY_DIR}/vammConfigVersion.cmake
        DESTINATION ${VAMM_CMAKE_DIR})
