# cmake --install: the command-line tools, the library (shared and static), its public headers,
# a CMake package (find_package(d3dmc)) and a pkg-config file (d3dmc.pc).
include(CMakePackageConfigHelpers)

install(TARGETS d3dmc-enc d3dmc-dec d3dmc-info d3dmc-metrics RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS d3dmc EXPORT d3dmcTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${D3DMC_STATIC_ARCHIVE} DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/api/include/d3dmc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/api/include/d3dmc/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/d3dmc)

# The Python module installs itself (python/CMakeLists.txt), where Debian's Python looks for modules.

set(D3DMC_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/d3dmc)
install(EXPORT d3dmcTargets NAMESPACE d3dmc:: DESTINATION ${D3DMC_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/d3dmcConfig.cmake.in
  ${PROJECT_BINARY_DIR}/d3dmcConfig.cmake
  INSTALL_DESTINATION ${D3DMC_CMAKE_DIR}
  PATH_VARS CMAKE_INSTALL_LIBDIR CMAKE_INSTALL_INCLUDEDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/d3dmcConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/d3dmcConfig.cmake ${PROJECT_BINARY_DIR}/d3dmcConfigVersion.cmake
  DESTINATION ${D3DMC_CMAKE_DIR})

# The prefix is the one the install is made to (cmake --install --prefix too).
set(D3DMC_PC_PREFIX "@D3DMC_PC_PREFIX@")  # kept for the second pass, at install time
configure_file(${PROJECT_SOURCE_DIR}/cmake/d3dmc.pc.in ${PROJECT_BINARY_DIR}/d3dmc.pc.in @ONLY)
install(CODE "
  set(D3DMC_PC_PREFIX \"\${CMAKE_INSTALL_PREFIX}\")
  configure_file(\"${PROJECT_BINARY_DIR}/d3dmc.pc.in\" \"${PROJECT_BINARY_DIR}/d3dmc-install.pc\" @ONLY)
  file(INSTALL \"${PROJECT_BINARY_DIR}/d3dmc-install.pc\" DESTINATION \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig\"
       RENAME d3dmc.pc)")
