find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: one executable, labelled "unit".
add_executable(sph_unit_tests
  unit/test_kernel.cpp
  unit/test_eos.cpp
  unit/test_viscosity.cpp
  unit/test_neighbors.cpp
  unit/test_shepard.cpp
  unit/test_probes.cpp
  unit/test_diffusion.cpp
  unit/test_mdbc.cpp
  unit/test_momentum.cpp
  unit/test_casefile.cpp
  unit/test_casefile_errors.cpp
  unit/test_case_schema.cpp
  unit/test_simulation.cpp
  unit/test_pair_terms.cpp
  unit/test_pair_passes.cpp)
target_link_libraries(sph_unit_tests PRIVATE sphfsi_options sph::sph fsi::fsi
  tomlplusplus::tomlplusplus GTest::gtest_main)
# The pair-term tests include libsph's internal headers, the case-file
# tests libfsi's reader (libfsi/src/case).
target_include_directories(sph_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/libsph/src
  ${PROJECT_SOURCE_DIR}/libfsi/src)
target_compile_definitions(sph_unit_tests PRIVATE
  SPHFSI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(sph_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# libfsi unit tests (PETSc).
add_executable(fsi_unit_tests unit/test_rigid_body.cpp unit/test_coupler.cpp unit/test_structure.cpp
  unit/test_loads_h5.cpp unit/test_checkpoint.cpp unit/test_solid.cpp unit/test_solid_mapping.cpp unit/test_external.cpp
  unit/test_structural_mesh.cpp unit/test_driver.cpp)
target_link_libraries(fsi_unit_tests PRIVATE sphfsi_options fsi::fsi PkgConfig::HDF5 OpenMP::OpenMP_CXX
  GTest::gtest_main)
target_compile_definitions(fsi_unit_tests PRIVATE SPHFSI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(fsi_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The coupler API through the installed shared library (its exports only),
# and the install test: cmake --install, the examples built against the
# installed package and run coupled (tests/install/check_install.sh).
if(SPHFSI_SHARED)
  add_executable(participant_tests unit/test_participant.cpp)
  target_link_libraries(participant_tests PRIVATE sphfsi_fsi GTest::gtest_main)
  target_compile_definitions(participant_tests PRIVATE SPHFSI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SPHFSI_COMMAND="$<TARGET_FILE:sphfsi>")
  add_dependencies(participant_tests sphfsi)
  gtest_discover_tests(participant_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
  add_test(NAME install.examples
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.sh ${PROJECT_BINARY_DIR}
      ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install-test)
  set_tests_properties(install.examples PROPERTIES LABELS "install;integration" TIMEOUT 900
    DEPENDS participant_tests)
endif()

add_subdirectory(integration)
add_subdirectory(validation)
