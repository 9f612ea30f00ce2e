add_executable(sph_validation_tests test_dambreak2d.cpp test_wetbed2d.cpp test_yeh_petroff.cpp
  test_buchner2d.cpp test_elastic_solids.cpp)
target_include_directories(sph_validation_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(sph_validation_tests PRIVATE sphfsi_options sph::sph fsi::fsi
  GTest::gtest_main)
target_compile_definitions(sph_validation_tests PRIVATE SPHFSI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(sph_validation_tests PROPERTIES LABELS validation TIMEOUT 1200
  DISCOVERY_TIMEOUT 60)
