# cmake --install: the shared libraries, the API's headers, the sphfsi
# command, the Fortran module's source, a CMake package (find_package(sphfsi
# CONFIG): sphfsi::sph, sphfsi::fsi) and a pkg-config file (sphfsi.pc).
include(CMakePackageConfigHelpers)
set(SPHFSI_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/sphfsi)

set_target_properties(sphfsi_sph sphfsi_fsi PROPERTIES INSTALL_RPATH "$ORIGIN")
install(TARGETS sphfsi_sph sphfsi_fsi EXPORT sphfsiTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS sphfsi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The fluid library's headers (all public), and the coupler API's only.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/libsph/include/sph
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  PATTERN detail EXCLUDE)  # the test hooks (sph/io/detail/FaultHooks.hpp) stay in the project
install(FILES
  ${PROJECT_SOURCE_DIR}/libfsi/include/fsi/Participant.hpp
  ${PROJECT_SOURCE_DIR}/libfsi/include/fsi/Error.hpp
  ${PROJECT_SOURCE_DIR}/libfsi/include/fsi/Coupling.hpp
  ${PROJECT_SOURCE_DIR}/libfsi/include/fsi/fsi.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fsi)
install(FILES ${PROJECT_SOURCE_DIR}/fortran/sphfsi.f90
  DESTINATION ${CMAKE_INSTALL_DATADIR}/sphfsi/fortran)

install(EXPORT sphfsiTargets NAMESPACE sphfsi:: DESTINATION ${SPHFSI_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/sphfsiConfig.cmake.in
  ${PROJECT_BINARY_DIR}/sphfsiConfig.cmake INSTALL_DESTINATION ${SPHFSI_CMAKE_DIR}
  PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/sphfsiConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/sphfsiConfig.cmake
  ${PROJECT_BINARY_DIR}/sphfsiConfigVersion.cmake DESTINATION ${SPHFSI_CMAKE_DIR})
file(RELATIVE_PATH SPHFSI_PC_TO_PREFIX /p/${CMAKE_INSTALL_LIBDIR}/pkgconfig /p)
configure_file(${PROJECT_SOURCE_DIR}/cmake/sphfsi.pc.in ${PROJECT_BINARY_DIR}/sphfsi.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/sphfsi.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
