add_executable(sph_integration_tests
  test_hydrostatic.cpp
  test_cli_run.cpp
  test_solids.cpp
  test_load_export.cpp
  test_restart.cpp
  test_wall_boundary.cpp)
target_include_directories(sph_integration_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(sph_integration_tests PRIVATE
  sphfsi_options sph::sph fsi::fsi fmt::fmt GTest::gtest_main VTK::IOXML VTK::CommonDataModel)
target_compile_definitions(sph_integration_tests PRIVATE
  SPHFSI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SPHFSI_EXE="$<TARGET_FILE:sphfsi>")
add_dependencies(sph_integration_tests sphfsi)
# The simulations run 10-15 times slower under the sanitizers (SPHFSI_SANITIZE):
# DamBreak3D takes more than 900 s there.
if(SPHFSI_SANITIZE)
  set(integration_timeout 3600)
else()
  set(integration_timeout 900)
endif()
gtest_discover_tests(sph_integration_tests PROPERTIES LABELS integration
  TIMEOUT ${integration_timeout} DISCOVERY_TIMEOUT 60)

# Bad input on the command line: message naming file, line and key; exit 2;
# nothing written. The expected messages are listed in bad_cases/README.md.
set(bad_unknown_key "unknown_key.toml:11:1: error: unknown key 'numerics.spacng' in [numerics] (known: setup, spacing, kernel, h_factor, cfl, max_dt, shepard_every, density_diffusion, boundary, end_time); did you mean 'spacing'?")
set(bad_wrong_type "wrong_type.toml:12:11: error: key 'numerics.spacing': expected a number, got a string")
set(bad_out_of_range "out_of_range.toml:15:7: error: key 'numerics.cfl': must be in (0, 1], got 1.5: the Courant number: above 1 the explicit step is unstable")
set(bad_syntax_error "syntax_error.toml:12:10: error:")
set(bad_missing_key "missing_key.toml:10:1: error: missing key 'numerics.end_time'")
set(bad_solid_bad_mesh "solid_bad_mesh.toml:15:8: error: key 'solid[0].mesh': mesh file")
set(bad_solid_unknown_group "solid_unknown_group.toml:22:12: error: key 'solid[0].clamped': the mesh has no boundary group")
set(bad_load_mesh_unknown_body "load_mesh_unknown_body.toml:47:8: error: key 'load_mesh[0].body': no [[body]] is named \"plank\"")
foreach(name unknown_key wrong_type out_of_range syntax_error missing_key solid_bad_mesh
        solid_unknown_group load_mesh_unknown_body)
  add_test(NAME cli.bad_input.${name}
    COMMAND ${CMAKE_COMMAND}
      -DSPHFSI=$<TARGET_FILE:sphfsi>
      -DCASE=${CMAKE_CURRENT_SOURCE_DIR}/bad_cases/${name}.toml
      "-DEXPECT=${bad_${name}}"
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bad_output_${name}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_case.cmake)
  set_tests_properties(cli.bad_input.${name} PROPERTIES LABELS integration)
endforeach()
add_test(NAME cli.missing_case_file
  COMMAND ${CMAKE_COMMAND} -DSPHFSI=$<TARGET_FILE:sphfsi>
    -DCASE=${CMAKE_CURRENT_BINARY_DIR}/no_such_case.toml "-DEXPECT=no_such_case.toml"
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bad_output_missing
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_case.cmake)
set_tests_properties(cli.missing_case_file PROPERTIES LABELS integration)
add_test(NAME cli.version COMMAND $<TARGET_FILE:sphfsi> --version)
set_tests_properties(cli.version PROPERTIES LABELS integration
  PASS_REGULAR_EXPRESSION "^sphfsi ${PROJECT_VERSION}\n$")

# Every shipped case runs through `sphfsi run` for a few steps (the
# validation cases also run to their end in tests/validation/; this guards
# the rest: bench2d, bench3d, dambreak2d_fine, lobovsky3d, elastic_plate3d).
file(GLOB shipped_cases CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/data/cases/*.toml)
foreach(case ${shipped_cases})
  get_filename_component(name ${case} NAME_WE)
  add_test(NAME cases.${name}
    COMMAND ${CMAKE_COMMAND} -DSPHFSI=$<TARGET_FILE:sphfsi> -DCASE=${case} -DSTEPS=3
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/case_smoke_${name}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/check_case_runs.cmake)
  set_tests_properties(cases.${name} PROPERTIES LABELS integration TIMEOUT 600)
endforeach()
