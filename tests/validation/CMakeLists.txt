# Validation: the shipped cases through the driver (fsi::Driver, as sphfsi
# run), their figures against the published bounds (label validation; the
# known misses, known_misses.txt, reported and not failed unless
# SPHFSI_VALIDATION_STRICT=1: scripts/validate.py), and the regression
# guards of the code's own figures (label regression: suites named
# *Regression). Both read one run of a case (tests/support/Validation.hpp).
add_executable(sph_validation_tests test_dambreak2d.cpp test_wetbed2d.cpp test_hydrostatic2d.cpp
  test_dambreak3d.cpp test_bodies.cpp test_yeh_petroff.cpp test_buchner2d.cpp
  test_elastic_solids.cpp)
target_include_directories(sph_validation_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(sph_validation_tests PRIVATE sphfsi_options sph::sph fsi::fsi
  GTest::gtest_main VTK::IOXML VTK::CommonDataModel)
target_compile_definitions(sph_validation_tests PRIVATE SPHFSI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SPHFSI_BINARY_DIR="${PROJECT_BINARY_DIR}")
gtest_discover_tests(sph_validation_tests TEST_FILTER "-*Regression*"
  PROPERTIES LABELS validation TIMEOUT 1800 DISCOVERY_TIMEOUT 60)
gtest_discover_tests(sph_validation_tests TEST_FILTER "*Regression*"
  PROPERTIES LABELS regression TIMEOUT 1800 DISCOVERY_TIMEOUT 60)
