# `cmake --install` of the library: headers, static libraries, the tool, and a CMake package (VTReconConfig.cmake)
# with imported targets VTRecon::geom, ::mesh, ::cavity, ::acoustics, ::biomech, ::viewer_offscreen, so that an
# outside project can `find_package(VTRecon)` and `target_link_libraries(app PRIVATE VTRecon::cavity)`.
# docs/cmake_package.md; tests/package builds such a project against the install tree.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(VTRECON_LIBRARY_MODULES geom mesh cavity acoustics biomech viewer_offscreen)
set(VTRECON_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/VTRecon)
foreach(m ${VTRECON_LIBRARY_MODULES})
  # The modules declare their include folder for the build tree; the installed package uses <prefix>/include.
  set_target_properties(vtrecon_${m} PROPERTIES EXPORT_NAME ${m}
    INTERFACE_INCLUDE_DIRECTORIES "$<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/${m}/include>;$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
  add_library(VTRecon::${m} ALIAS vtrecon_${m})
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/${m}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT devel)
  install(TARGETS vtrecon_${m} EXPORT VTReconTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT devel
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT devel)
endforeach()
install(TARGETS vtrecon RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tool)
install(EXPORT VTReconTargets NAMESPACE VTRecon:: DESTINATION ${VTRECON_INSTALL_CMAKEDIR} COMPONENT devel)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/VTReconConfig.cmake.in
  ${CMAKE_BINARY_DIR}/VTReconConfig.cmake INSTALL_DESTINATION ${VTRECON_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/VTReconConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/VTReconConfig.cmake ${CMAKE_BINARY_DIR}/VTReconConfigVersion.cmake
  DESTINATION ${VTRECON_INSTALL_CMAKEDIR} COMPONENT devel)
